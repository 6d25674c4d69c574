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

// What starts a comment: '#' in format v1, .poly, OBJ and OFF; nothing in PLY, STL and MSH,
// where a '#' may be part of a name.
enum class Comments { hash, none };

// Reads statements one line at a time. Every error is thrown with the location of the
// offending token: through fail_input for a domain, fail_named for any other named input.
class LineReader {
public:
    LineReader(const Domain& domain, const char* text, std::size_t length);  // '#' comments
    // name: non-null, and alive as long as the reader.
    LineReader(const char* name, const char* text, std::size_t length, Comments comments);

    // Moves to the next line holding a token; false at the end of the input.
    bool next_statement();
    // The next token on the current line, or an empty token at its end.
    Token next();
    // The token next() would give, left to be read.
    Token peek();
    bool at_line_end();
    // Where the next token would start (or the end of the line).
    SourceLocation here() const;

    double number(const char* what);                    // a finite number
    int64_t integer(const char* what, int64_t min, int64_t max);
    void expect_line_end(const char* statement);        // nothing may follow a statement
    SourceLocation end_of_input() const;
    // The rest of the current line from its next token (a CRLF ending's '\r' left out);
    // the line is used up.
    std::string_view rest_of_line();
    // Where the line after the current one starts (the length, at the end of the input).
    std::size_t next_line_offset() const;

    [[noreturn]] void fail_at(Status status, SourceLocation where, const char* format, ...)
#if defined(__GNUC__)
        __attribute__((format(printf, 4, 5)))
#endif
        ;

private:
    void skip_blanks();
    bool starts_comment(char c) const { return comments_ == Comments::hash && c == '#'; }
    SourceLocation location(std::size_t pos) const;

    const Domain* domain_ = nullptr;  // messages through fail_input, else fail_named(name_)
    const char* name_ = nullptr;
    Comments comments_ = Comments::hash;
    const char* text_;
    std::size_t length_;
    std::size_t line_start_ = 0;  // of the current line
    std::size_t line_end_ = 0;    // newline (or end) of the current line, comment included
    std::size_t pos_ = 0;
    int32_t line_ = 0;
    bool started_ = false;
};

}  // namespace crossblock
