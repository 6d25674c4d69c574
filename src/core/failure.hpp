// The one exception type the library throws internally; capi.cpp turns it into a status.
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/status.hpp"

namespace crossblock {

// Where in an input text something was found. line == 0 means "not from a text"
// (geometry built through API calls), and messages then name loop and vertex instead.
struct SourceLocation {
    int32_t line = 0;     // 1-based
    int32_t column = 0;   // 1-based, in bytes
    int64_t offset = -1;  // 0-based byte offset of the token
};

// Holds its message in place so that reporting an error needs no allocation of its own.
class Failure {
public:
    static constexpr std::size_t kMessageCapacity = 512;

    Failure(Status status, SourceLocation where, const char* message);

    Status status() const { return status_; }
    const SourceLocation& where() const { return where_; }
    const char* message() const { return message_; }

private:
    Status status_;
    SourceLocation where_;
    char message_[kMessageCapacity];
};

// Formats printf-style into a Failure and throws it.
[[noreturn]] void fail(Status status, SourceLocation where, const char* format, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

}  // namespace crossblock
