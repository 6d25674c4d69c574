// A minimal JSON writer: strings escaped per RFC 8259, numbers in shortest round-trip form.
#include "io/json.hpp"
#include "io/text.hpp"

#include <cmath>
#include <cstdio>

namespace crossblock {

namespace {

void quote(std::pmr::string& out, std::string_view s) {
    out += '"';
    for (char ch : s) {
        unsigned char c = static_cast<unsigned char>(ch);
        if (c == '"' || c == '\\') {
            out += '\\';
            out += ch;
        } else if (c < 0x20) {
            char buffer[8];
            std::snprintf(buffer, sizeof buffer, "\\u%04x", unsigned(c));
            out += buffer;
        } else {
            out += ch;
        }
    }
    out += '"';
}

}  // namespace

void JsonWriter::separate(const char* key) {
    if (!first_) out_ += ", ";
    first_ = false;
    if (key) {
        quote(out_, key);
        out_ += ": ";
    }
}

void JsonWriter::begin_object(const char* key) {
    separate(key);
    out_ += '{';
    first_ = true;
}

void JsonWriter::end_object() {
    out_ += '}';
    first_ = false;
}

void JsonWriter::begin_array(const char* key) {
    separate(key);
    out_ += '[';
    first_ = true;
}

void JsonWriter::end_array() {
    out_ += ']';
    first_ = false;
}

void JsonWriter::string(const char* key, std::string_view value) {
    separate(key);
    quote(out_, value);
}

void JsonWriter::number(const char* key, double value) {
    separate(key);
    if (!std::isfinite(value)) {  // JSON has no inf or nan
        out_ += "null";
        return;
    }
    append_number(out_, value);
}

void JsonWriter::integer(const char* key, int64_t value) {
    separate(key);
    append_integer(out_, value);
}

void JsonWriter::boolean(const char* key, bool value) {
    separate(key);
    out_ += value ? "true" : "false";
}

}  // namespace crossblock
