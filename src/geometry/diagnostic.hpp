// Error messages that name the input: "name.cbg:7:5: error: ..." (design §6).
#pragma once
#include "core/failure.hpp"
#include "geometry/domain.hpp"

namespace crossblock {

// Throws a Failure whose message starts with the input's name and, for text input with a
// known location, its line and column.
[[noreturn]] void fail_input(const Domain& domain, Status status, SourceLocation where,
                             const char* format, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

// The same for any named input (a surface file): at a line, "name:7:5: error: ..."; at a
// byte offset only (line 0, offset >= 0: binary input), "name: byte 84: error: ..."; at
// neither, "name: error: ...".
[[noreturn]] void fail_named(const char* name, Status status, SourceLocation where,
                             const char* format, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

// Copies at most max_chars of a token into out, escaping bytes that are not printable ASCII,
// so a message can quote bad input safely.
const char* quote_token(const char* token, std::size_t length, char* out, std::size_t out_size);

}  // namespace crossblock
