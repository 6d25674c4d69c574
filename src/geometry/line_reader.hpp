// Splits line-oriented input into whitespace-separated tokens with exact locations.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "geometry/domain.hpp"

namespace crossblock {

struct Token {
    std::string_view text;
    SourceLocation where;
};

// Reads statements one line at a time; '#' starts a comment. Every error is thrown
// through fail_input with the location of the offending token.
class LineReader {
public:
    LineReader(const Domain& domain, const char* text, std::size_t length);

    // Moves to the next line holding a token; false at the end of the input.
    bool next_statement();
    // The next token on the current line, or an empty token at its end.
    Token next();
    bool at_line_end();
    // Where the next token would start (or the end of the line).
    SourceLocation here() const;

    double number(const char* what);                    // a finite number
    int64_t integer(const char* what, int64_t min, int64_t max);
    void expect_line_end(const char* statement);        // nothing may follow a statement
    SourceLocation end_of_input() const;

    [[noreturn]] void fail_at(Status status, SourceLocation where, const char* format, ...)
#if defined(__GNUC__)
        __attribute__((format(printf, 4, 5)))
#endif
        ;

private:
    void skip_blanks();
    SourceLocation location(std::size_t pos) const;

    const Domain& domain_;
    const char* text_;
    std::size_t length_;
    std::size_t line_start_ = 0;  // of the current line
    std::size_t line_end_ = 0;    // newline (or end) of the current line, comment included
    std::size_t pos_ = 0;
    int32_t line_ = 0;
    bool started_ = false;
};

}  // namespace crossblock
