// Error messages that name the input (design §6).
#include "geometry/diagnostic.hpp"

#include <cstdarg>
#include <cstdio>

namespace crossblock {

namespace {

// Writes "name:line:column: error: ", "name: byte N: error: " (binary input, when allowed)
// or "name: error: "; returns its length.
int write_prefix(char* message, std::size_t size, const char* name, SourceLocation where,
                 bool byte_offsets) {
    if (where.line > 0)
        return std::snprintf(message, size, "%.200s:%d:%d: error: ", name, int(where.line),
                             int(where.column));
    if (byte_offsets && where.offset >= 0)
        return std::snprintf(message, size, "%.200s: byte %lld: error: ", name,
                             static_cast<long long>(where.offset));
    return std::snprintf(message, size, "%.200s: error: ", name);
}

}  // namespace

void fail_input(const Domain& domain, Status status, SourceLocation where, const char* format,
                ...) {
    const char* name = domain.name.empty() ? "geometry" : domain.name.c_str();
    char message[Failure::kMessageCapacity];
    int used = write_prefix(message, sizeof message, name, where, false);
    va_list args;
    va_start(args, format);
    std::vsnprintf(message + used, sizeof message - std::size_t(used), format, args);
    va_end(args);
    throw Failure(status, where, message);
}

void fail_named(const char* name, Status status, SourceLocation where, const char* format, ...) {
    char message[Failure::kMessageCapacity];
    int used = write_prefix(message, sizeof message, name, where, true);
    va_list args;
    va_start(args, format);
    std::vsnprintf(message + used, sizeof message - std::size_t(used), format, args);
    va_end(args);
    throw Failure(status, where, message);
}

const char* quote_token(const char* token, std::size_t length, char* out, std::size_t out_size) {
    constexpr std::size_t kMaxChars = 40;
    std::size_t o = 0;
    for (std::size_t i = 0; i < length && i < kMaxChars && o + 5 < out_size; ++i) {
        unsigned char ch = static_cast<unsigned char>(token[i]);
        if (ch >= 0x20 && ch < 0x7f) {
            out[o++] = char(ch);
        } else {
            o += std::size_t(std::snprintf(out + o, out_size - o, "\\x%02x", ch));
        }
    }
    if (length > kMaxChars && o + 4 < out_size) {
        out[o++] = '.';
        out[o++] = '.';
        out[o++] = '.';
    }
    out[o < out_size ? o : out_size - 1] = '\0';
    return out;
}

}  // namespace crossblock
