// Reader of STL surfaces, ASCII and binary (design §9): every facet brings 3 new points.
#include <cstdint>
#include <cstring>
#include <string_view>

#include "geometry/limits.hpp"
#include "geometry/soup_builder.hpp"

namespace crossblock {

namespace {

using ll = long long;

constexpr std::size_t kHeaderBytes = 84;  // 80 free bytes, then the facet count
constexpr std::size_t kFacetBytes = 50;   // normal, 3 vertices (12 floats), 2 attribute bytes

uint32_t little_uint32(const unsigned char* p) {
    return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

float little_float(const unsigned char* p) {
    uint32_t bits = little_uint32(p);
    float value;
    std::memcpy(&value, &bits, sizeof value);
    return value;
}

SourceLocation at_byte(std::size_t offset) {
    SourceLocation where;
    where.offset = int64_t(offset);
    return where;
}

// ASCII STL keywords are lower case; some writers use capitals.
bool same_word(std::string_view text, const char* word) {
    std::size_t n = std::strlen(word);
    if (text.size() != n) return false;
    for (std::size_t i = 0; i < n; ++i) {
        char c = text[i];
        if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
        if (c != word[i]) return false;
    }
    return true;
}

bool starts_with_solid(const char* data, std::size_t length) {
    std::size_t i = 0;
    while (i < length && (data[i] == ' ' || data[i] == '\t' || data[i] == '\r' || data[i] == '\n')) ++i;
    return length - i >= 5 && same_word(std::string_view(data + i, 5), "solid");
}

void read_binary(SoupBuilder& out, TriangleSoup& soup, const unsigned char* data, uint32_t facets) {
    if (int64_t(facets) > kMaxInputTriangles || 3 * int64_t(facets) > kMaxInputVertices)
        out.fail(Status::limit, at_byte(80),
                 "a binary STL of %lld facets has %lld points before welding, over the limit of %lld",
                 ll(facets), 3 * ll(facets), ll(kMaxInputVertices));
    soup.binary = true;
    // The size was checked against the count: every record is there.
    soup.points.reserve(3 * std::size_t(facets));
    soup.point_where.reserve(3 * std::size_t(facets));
    soup.triangles.reserve(facets);
    soup.triangle_where.reserve(facets);
    static const char* const kAxis[3] = {"x", "y", "z"};
    for (std::size_t f = 0; f < facets; ++f) {
        std::size_t record = kHeaderBytes + f * kFacetBytes;
        int32_t corner[3];
        for (std::size_t k = 0; k < 3; ++k) {
            std::size_t at = record + 12 + 12 * k;  // past the normal, which is not used
            double c[3];
            for (std::size_t a = 0; a < 3; ++a) {
                c[a] = double(little_float(data + at + 4 * a));
                out.check_coordinate(c[a], kAxis[a], at_byte(at + 4 * a));
            }
            corner[k] = out.add_point({c[0], c[1], c[2]}, at_byte(at));
        }
        out.add_face(corner, 3, at_byte(record));
    }
    out.finish(at_byte(80), "the binary STL header declares 0 facets");
}

class AsciiStl {
public:
    AsciiStl(SoupBuilder& out, const char* data, std::size_t length)
        : out_(out), in_(out.name(), data, length, Comments::none) {}

    void read() {
        in_.next_statement();  // there is one: the text starts with "solid"
        Token first = in_.next();
        if (!same_word(first.text, "solid")) unexpected(first, "'solid'");
        solid(first);
        for (;;) {
            if (!in_.next_statement())
                in_.fail_at(Status::parse, in_.end_of_input(),
                            "the file ends inside the solid started at line %d: expected 'endsolid'",
                            int(solid_at_.line));
            Token t = in_.next();
            if (same_word(t.text, "facet")) {
                facet(t);
            } else if (same_word(t.text, "endsolid")) {
                in_.rest_of_line();  // the solid's name again, or nothing
                if (!in_.next_statement()) break;
                Token next = in_.next();
                if (!same_word(next.text, "solid")) unexpected(next, "'solid' or the end of the file");
                solid(next);  // some writers put several solids in one file
            } else {
                unexpected(t, "'facet' or 'endsolid'");
            }
        }
        out_.finish(in_.end_of_input(), "the solid has no facet");
    }

private:
    [[noreturn]] void unexpected(const Token& t, const char* expected) {
        in_.fail_at(Status::parse, t.where, "expected %s, found '%s'", expected, Quoted(t.text).text);
    }

    void solid(const Token& t) {
        solid_at_ = t.where;
        in_.rest_of_line();  // its name
    }

    // The next statement must start with `word`.
    Token statement(const char* word, const char* shown) {
        if (!in_.next_statement())
            in_.fail_at(Status::parse, in_.end_of_input(),
                        "the file ends inside the facet started at line %d: expected %s", int(facet_at_.line), shown);
        Token t = in_.next();
        if (!same_word(t.text, word)) unexpected(t, shown);
        return t;
    }

    void facet(const Token& t) {
        facet_at_ = t.where;
        Token normal = in_.next();
        if (!same_word(normal.text, "normal")) unexpected(normal, "'normal' after 'facet'");
        // The normal is not used (the cleaning step orients the faces), but it must be numbers.
        in_.number("the normal's x");
        in_.number("the normal's y");
        in_.number("the normal's z");
        in_.expect_line_end("'facet normal nx ny nz'");
        statement("outer", "'outer loop'");
        Token loop = in_.next();
        if (!same_word(loop.text, "loop")) unexpected(loop, "'loop' after 'outer'");
        in_.expect_line_end("'outer loop'");
        int32_t corner[3];
        for (int32_t& c : corner) {
            Token v = statement("vertex", "'vertex x y z'");
            Vec3 p;
            p.x = out_.read_coordinate(in_, "x");
            p.y = out_.read_coordinate(in_, "y");
            p.z = out_.read_coordinate(in_, "z");
            in_.expect_line_end("'vertex x y z'");
            c = out_.add_point(p, v.where);
        }
        statement("endloop", "'endloop' (a facet has 3 vertices)");
        in_.expect_line_end("'endloop'");
        statement("endfacet", "'endfacet'");
        in_.expect_line_end("'endfacet'");
        out_.add_face(corner, 3, t.where);
    }

    SoupBuilder& out_;
    LineReader in_;
    SourceLocation solid_at_, facet_at_;
};

}  // namespace

// Binary by its size, 84 + 50 n with n the count at byte 80: a binary header may well start
// with "solid" too. Neither binary nor starting with "solid": refused as binary, at the byte
// where it falls short of (or runs past) the size its count gives.
void read_stl(TriangleSoup& soup, const char* data, std::size_t length) {
    SoupBuilder out(soup);
    const auto* bytes = reinterpret_cast<const unsigned char*>(data);
    uint64_t facets = length >= kHeaderBytes ? little_uint32(bytes + 80) : 0;
    uint64_t expected = kHeaderBytes + kFacetBytes * facets;
    if (length >= kHeaderBytes && expected == length) return read_binary(out, soup, bytes, uint32_t(facets));
    if (starts_with_solid(data, length)) return AsciiStl(out, data, length).read();
    if (length < kHeaderBytes)
        out.fail(Status::parse, at_byte(length),
                 "the file ends inside the 84-byte header of a binary STL (and it is no ASCII STL, which "
                 "starts with 'solid')");
    if (length < expected)
        out.fail(Status::parse, at_byte(length),
                 "the file ends inside facet %lld of the %lld its binary STL header declares (and it is no "
                 "ASCII STL, which starts with 'solid')",
                 ll((length - kHeaderBytes) / kFacetBytes + 1), ll(facets));
    out.fail(Status::parse, at_byte(std::size_t(expected)),
             "%lld bytes after the last of the %lld facets its binary STL header declares (and it is no "
             "ASCII STL, which starts with 'solid')",
             ll(length - expected), ll(facets));
}

}  // namespace crossblock
