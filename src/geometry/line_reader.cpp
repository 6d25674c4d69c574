// Tokenising of line-oriented input with exact line, column and byte offset.
#include "geometry/line_reader.hpp"

#include <charconv>
#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "geometry/diagnostic.hpp"
#include "geometry/limits.hpp"

namespace crossblock {

namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// The characters from_chars should read. It is locale-independent but takes no '+', which
// C's numbers may have; one sign only, though: after a skipped '+' it would take "+-1".
struct Digits {
    const char* first;
    const char* last;
    bool two_signs;
};

Digits digits_of(const Token& t) {
    Digits d{t.text.data(), t.text.data() + t.text.size(), false};
    if (d.first < d.last && *d.first == '+') {
        ++d.first;
        d.two_signs = d.first < d.last && (*d.first == '+' || *d.first == '-');
    }
    return d;
}

}  // namespace

LineReader::LineReader(const Domain& domain, const char* text, std::size_t length)
    : domain_(&domain), text_(text), length_(length) {}

LineReader::LineReader(const char* name, const char* text, std::size_t length, Comments comments)
    : name_(name), comments_(comments), text_(text), length_(length) {}

SourceLocation LineReader::location(std::size_t pos) const {
    SourceLocation where;
    where.line = line_;
    where.column = int32_t(pos - line_start_ + 1);
    where.offset = int64_t(pos);
    return where;
}

SourceLocation LineReader::here() const {
    // Past the blanks: a value's error must point at the value, not at the space before it;
    // at the end of a CRLF line at its '\r', so that columns are those of the same line with LF.
    std::size_t pos = pos_;
    while (pos < line_end_ && is_blank(text_[pos])) ++pos;
    if (pos == line_end_ && pos > line_start_ && text_[pos - 1] == '\r') --pos;
    return location(pos);
}

SourceLocation LineReader::end_of_input() const {
    SourceLocation where;
    where.line = line_ > 0 ? line_ : 1;
    where.column = int32_t(line_end_ - line_start_ + 1);
    where.offset = int64_t(length_);
    return where;
}

void LineReader::fail_at(Status status, SourceLocation where, const char* format, ...) {
    char text[Failure::kMessageCapacity];
    va_list args;
    va_start(args, format);
    std::vsnprintf(text, sizeof text, format, args);
    va_end(args);
    if (domain_) fail_input(*domain_, status, where, "%s", text);
    fail_named(name_, status, where, "%s", text);
}

bool LineReader::next_statement() {
    for (;;) {
        if (started_ && line_end_ >= length_) return false;
        std::size_t start = started_ ? line_end_ + 1 : 0;
        started_ = true;
        line_start_ = start;
        ++line_;
        std::size_t end = start;
        bool in_comment = false;
        while (end < length_ && text_[end] != '\n') {
            unsigned char ch = static_cast<unsigned char>(text_[end]);
            if (starts_comment(char(ch))) in_comment = true;
            // Control bytes are refused outside comments: they are never part of a valid file
            // and would garble the message that quotes the line.
            if (!in_comment && ((ch < 0x20 && ch != '\t' && ch != '\r') || ch == 0x7f)) {
                line_end_ = end;
                fail_at(Status::parse, location(end), "invalid byte 0x%02x", unsigned(ch));
            }
            // The '\r' of a CRLF ending is part of the newline, which the limit excludes.
            bool crlf = ch == '\r' && (end + 1 == length_ || text_[end + 1] == '\n');
            if (end - start >= std::size_t(kMaxLineLength) && !crlf) {
                line_end_ = end;
                fail_at(Status::limit, location(end), "line longer than %d bytes",
                        int(kMaxLineLength));
            }
            ++end;
        }
        line_end_ = end;
        pos_ = start;
        if (!at_line_end()) return true;
    }
}

void LineReader::skip_blanks() {
    while (pos_ < line_end_ && is_blank(text_[pos_])) ++pos_;
}

bool LineReader::at_line_end() {
    skip_blanks();
    return pos_ >= line_end_ || starts_comment(text_[pos_]);
}

Token LineReader::next() {
    Token token;
    if (at_line_end()) {
        token.where = here();
        return token;
    }
    std::size_t start = pos_;
    while (pos_ < line_end_ && !is_blank(text_[pos_]) && !starts_comment(text_[pos_])) ++pos_;
    token.text = std::string_view(text_ + start, pos_ - start);
    token.where = location(start);
    return token;
}

Token LineReader::peek() {
    std::size_t at = pos_;
    Token token = next();
    pos_ = at;
    return token;
}

std::string_view LineReader::rest_of_line() {
    skip_blanks();
    std::size_t end = line_end_;
    if (end > pos_ && text_[end - 1] == '\r') --end;
    std::string_view rest(text_ + pos_, end - pos_);
    pos_ = line_end_;
    return rest;
}

std::size_t LineReader::next_line_offset() const {
    return line_end_ < length_ ? line_end_ + 1 : length_;
}

double LineReader::number(const char* what) {
    Token t = next();
    if (t.text.empty()) fail_at(Status::parse, t.where, "expected %s (a number)", what);
    auto [first, last, signs] = digits_of(t);
    double value = 0;
    auto [end, error] = std::from_chars(first, last, value, std::chars_format::general);
    char quoted[256];
    if (error == std::errc::result_out_of_range && !signs)
        fail_at(Status::parse, t.where, "%s '%s' is out of the range of a double", what,
                quote_token(t.text.data(), t.text.size(), quoted, sizeof quoted));
    if (error != std::errc() || end != last || first == last || signs)
        fail_at(Status::parse, t.where, "expected %s (a number), found '%s'", what,
                quote_token(t.text.data(), t.text.size(), quoted, sizeof quoted));
    if (!std::isfinite(value))
        fail_at(Status::parse, t.where, "%s must be a finite number, found '%s'", what,
                quote_token(t.text.data(), t.text.size(), quoted, sizeof quoted));
    return value;
}

int64_t LineReader::integer(const char* what, int64_t min, int64_t max) {
    Token t = next();
    if (t.text.empty()) fail_at(Status::parse, t.where, "expected %s (an integer)", what);
    auto [first, last, signs] = digits_of(t);
    int64_t value = 0;
    auto [end, error] = std::from_chars(first, last, value);
    char quoted[256];
    bool whole = error == std::errc() && end == last && first != last;
    // Name only the bound that was crossed: a caller may leave one side open.
    bool negative = first < last && *first == '-';
    if (!signs && ((error == std::errc::result_out_of_range && !negative) || (whole && value > max)))
        fail_at(Status::limit, t.where, "%s '%s' is over the limit of %lld", what,
                quote_token(t.text.data(), t.text.size(), quoted, sizeof quoted),
                static_cast<long long>(max));
    if (!signs && ((error == std::errc::result_out_of_range && negative) || (whole && value < min)))
        fail_at(Status::limit, t.where, "%s '%s' is below the limit of %lld", what,
                quote_token(t.text.data(), t.text.size(), quoted, sizeof quoted),
                static_cast<long long>(min));
    if (error != std::errc() || end != last || first == last || signs)
        fail_at(Status::parse, t.where, "expected %s (an integer), found '%s'", what,
                quote_token(t.text.data(), t.text.size(), quoted, sizeof quoted));
    return value;
}

void LineReader::expect_line_end(const char* statement) {
    if (at_line_end()) return;
    Token t = next();
    char quoted[256];
    fail_at(Status::parse, t.where, "unexpected '%s' after %s",
            quote_token(t.text.data(), t.text.size(), quoted, sizeof quoted), statement);
}

}  // namespace crossblock
