// A minimal JSON writer into an arena string: the report (design §7) is its only user so far.
#pragma once
#include <cstdint>
#include <memory_resource>
#include <string>
#include <string_view>

namespace crossblock {

class JsonWriter {
public:
    explicit JsonWriter(std::pmr::string& out) : out_(out) {}

    void begin_object(const char* key = nullptr);
    void end_object();
    void begin_array(const char* key);
    void end_array();
    void string(const char* key, std::string_view value);
    void number(const char* key, double value);
    void integer(const char* key, int64_t value);
    void boolean(const char* key, bool value);

private:
    void separate(const char* key);

    std::pmr::string& out_;
    bool first_ = true;
};

}  // namespace crossblock
