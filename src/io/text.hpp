// Numbers into text, shortest round-trip form and independent of the C locale: for every writer.
#pragma once
#include <charconv>
#include <cstdint>
#include <initializer_list>
#include <memory_resource>
#include <string>

namespace crossblock {

inline void append_number(std::pmr::string& out, double v) {
    char buffer[32];
    auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
    out.append(buffer, result.ptr);
}

inline void append_integer(std::pmr::string& out, int64_t v) {
    char buffer[24];
    auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
    out.append(buffer, result.ptr);
}

// Integers separated by spaces, then a newline: a line of the MSH files.
inline void append_integer_line(std::pmr::string& out, std::initializer_list<int64_t> values) {
    bool first = true;
    for (int64_t v : values) {
        if (!first) out += ' ';
        first = false;
        append_integer(out, v);
    }
    out += '\n';
}

// "x y 0\n": a point of the plane as the 3-D files want it.
inline void append_planar_point(std::pmr::string& out, double x, double y) {
    append_number(out, x);
    out += ' ';
    append_number(out, y);
    out += " 0\n";
}

// "x y z\n": a point in space.
inline void append_space_point(std::pmr::string& out, double x, double y, double z) {
    append_number(out, x);
    out += ' ';
    append_number(out, y);
    out += ' ';
    append_number(out, z);
    out += '\n';
}

}  // namespace crossblock
