// Tests of the surface file readers (design §9): good files of every format and variant read to the right points, triangles and lines; a generated torus round-trips through each; bad input is refused with its status, its exact place (line:column, or byte for binary data) and a message that names it, with LF and CRLF line endings alike.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory_resource>
#include <string>
#include <vector>

#include "core/arena.hpp"
#include "counting_resource.hpp"
#include "geometry/limits.hpp"
#include "geometry/triangle_soup.hpp"
#include "surface_writers.hpp"

using namespace std::string_literals;
using crossblock::Failure;
using crossblock::SourceLocation;
using crossblock::Status;
using crossblock::SurfaceFormat;
using crossblock::TriangleSoup;

namespace {

struct Outcome {
    bool ok = false;
    Status status = Status::ok;
    SourceLocation where;
    std::string message;
};

const char* file_name(SurfaceFormat f) {
    switch (f) {
    case SurfaceFormat::obj: return "t.obj";
    case SurfaceFormat::off: return "t.off";
    case SurfaceFormat::ply: return "t.ply";
    case SurfaceFormat::stl: return "t.stl";
    case SurfaceFormat::msh: return "t.msh";
    }
    return "?";
}

Outcome read_into(TriangleSoup& soup, SurfaceFormat f, const std::string& bytes) {
    Outcome r;
    soup.name = file_name(f);
    try {
        crossblock::read_surface(soup, f, bytes.data(), bytes.size());
        r.ok = true;
    } catch (const Failure& e) {
        r.status = e.status();
        r.where = e.where();
        r.message = e.message();
    }
    return r;
}

Outcome read(SurfaceFormat f, const std::string& bytes) {
    TriangleSoup soup(std::pmr::new_delete_resource());
    return read_into(soup, f, bytes);
}

// A soup read from good input; the test fails with the message otherwise. Containers that
// forgot the soup's resource would throw: the default resource refuses everything meanwhile.
struct Read {
    std::pmr::monotonic_buffer_resource memory{std::pmr::new_delete_resource()};
    TriangleSoup soup{&memory};
    Outcome outcome;
    Read(SurfaceFormat f, const std::string& bytes) {
        cbtest::DefaultResourceGuard guard;
        outcome = read_into(soup, f, bytes);
    }
};

#define REQUIRE_READ(r)             \
    do {                            \
        INFO((r).outcome.message);  \
        REQUIRE((r).outcome.ok);    \
    } while (0)

using Tri = std::array<int32_t, 3>;

std::vector<Tri> triangles_of(const TriangleSoup& s) { return {s.triangles.begin(), s.triangles.end()}; }
std::vector<int32_t> line_of(const TriangleSoup& s, std::size_t i) {
    return {s.lines[i].points.begin(), s.lines[i].points.end()};
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void check_point(const TriangleSoup& s, std::size_t i, double x, double y, double z) {
    CAPTURE(i);
    REQUIRE(i < s.points.size());
    CHECK(same_bits(s.points[i].x, x));
    CHECK(same_bits(s.points[i].y, y));
    CHECK(same_bits(s.points[i].z, z));
}

// Every soup a reader returns keeps the promises of triangle_soup.hpp.
void check_soup(const TriangleSoup& s) {
    CHECK(s.point_where.size() == s.points.size());
    CHECK(s.triangle_where.size() == s.triangles.size());
    CHECK(std::size_t(s.input_faces) <= s.triangles.size());
    CHECK(s.input_faces > 0);
    for (const auto& p : s.points)
        CHECK((std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)));
    for (const auto& t : s.triangles)
        for (int32_t v : t) CHECK((v >= 0 && std::size_t(v) < s.points.size()));
    for (const auto& l : s.lines) {
        CHECK(l.points.size() >= 2);
        for (int32_t v : l.points) CHECK((v >= 0 && std::size_t(v) < s.points.size()));
    }
}

// Byte offset where 1-based line starts, counting '\n' only (as the readers do).
long long line_start(const std::string& text, int line) {
    long long offset = 0;
    for (int l = 1; l < line; ++l) {
        std::size_t nl = text.find('\n', std::size_t(offset));
        if (nl == std::string::npos) return -1;
        offset = (long long)nl + 1;
    }
    return offset;
}

std::string crlf(const std::string& text) {
    std::string out;
    for (char ch : text) out += ch == '\n' ? "\r\n" : std::string(1, ch);
    return out;
}

}  // namespace

// ---- good files -------------------------------------------------------------------------

TEST_CASE("OBJ: points, every reference form, relative indices, a convex polygon's fan and a polyline") {
    const std::string text =
        "# a unit square and a pentagon\n"
        "mtllib t.mtl\no square\ng g1\ns 1\nusemtl red\n"
        "v 0 0 0\nv 1 0 0\nv 1 1 0 1.0\nv 0 1 0 0.5 0.5 0.5\n"  // a weight, then a colour
        "vt 0 0\nvt 1 0\nvn 0 0 1\n"
        "f 1/1 2/2 3/1\n"        // v/vt
        "f -4//1 -2//1 -1//1\n"  // v//vn, relative: 1 3 4
        "v 3 0 0\nv 4 0 0\nv 4.5 1 0\nv 3.5 2 0\nv 2.5 1 0\n"
        "f 5/1/1 6/2/1 7/1/1 8/1/1 9/1/1  # v/vt/vn, a convex pentagon\n"
        "l 1 2 -8\n"  // relative again: the 9 points so far, so -8 is point 2
        "p 1\n";
    Read r(SurfaceFormat::obj, text);
    REQUIRE_READ(r);
    const TriangleSoup& s = r.soup;
    check_soup(s);
    CHECK_FALSE(s.binary);
    REQUIRE(s.points.size() == 9);
    check_point(s, 2, 1, 1, 0);
    check_point(s, 8, 2.5, 1, 0);
    CHECK(triangles_of(s) == std::vector<Tri>{{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}, {4, 7, 8}});
    CHECK(s.input_faces == 3);
    CHECK(s.triangle_where[0].line == 14);
    CHECK(s.triangle_where[4].line == 21);  // a split polygon keeps its face's place
    CHECK(s.triangle_where[4].column == 1);
    CHECK(s.point_where[8].line == 20);
    REQUIRE(s.lines.size() == 1);
    CHECK(line_of(s, 0) == std::vector<int32_t>{0, 1, 1});
    CHECK(s.lines[0].where.line == 22);
    CHECK(s.lines[0].name.empty());
}

TEST_CASE("OBJ: a quad that is not quite planar is convex in its best-fit plane and split") {
    Read r(SurfaceFormat::obj, "v 0 0 0\nv 1 0 0.1\nv 1 1 0\nv 0 1 0.1\nf 1 2 3 4\n");
    REQUIRE_READ(r);
    CHECK(triangles_of(r.soup) == std::vector<Tri>{{0, 1, 2}, {0, 2, 3}});
}

TEST_CASE("OFF: counts on the header line or the next, comments, colours after the indices") {
    for (const std::string& header : {"OFF 5 2 0\n"s, "OFF\n# counts next\n\n5 2 0\n"s, "COFF\n5 2 7\n"s}) {
        CAPTURE(header);
        bool colours = header[0] == 'C';
        std::string text = header + "0 0 0" + (colours ? " 255 0 0 255" : "") + "\n1 0 0\n1 1 0\n0 1 0\n" +
                           "0.5 0.5 1e-3  # a comment\n" + "4 0 1 2 3 255 0 0\n3 0 1 4\n";
        Read r(SurfaceFormat::off, text);
        REQUIRE_READ(r);
        check_soup(r.soup);
        REQUIRE(r.soup.points.size() == 5);
        check_point(r.soup, 4, 0.5, 0.5, 1e-3);
        CHECK(triangles_of(r.soup) == std::vector<Tri>{{0, 1, 2}, {0, 2, 3}, {0, 1, 4}});
        CHECK(r.soup.input_faces == 2);
        CHECK(r.soup.lines.empty());
    }
}

namespace {

// A PLY file exercising skipped properties, lists of several types, an extra element, and
// the faces before the vertices; `encoding` picks ASCII or a byte order.
std::string mixed_ply(cbtest::PlyEncoding e) {
    using cbtest::put;
    bool big = e == cbtest::PlyEncoding::big;
    std::string t = "ply\n";
    t += e == cbtest::PlyEncoding::ascii ? "format ascii 1.0\n"
         : big                           ? "format binary_big_endian 1.0\n"
                                         : "format binary_little_endian 1.0\n";
    t += "comment made by hand\nobj_info nothing\n"
         "element face 2\nproperty list ushort uint vertex_index\nproperty list int float weights\n"
         "element vertex 4\nproperty char flag\nproperty float x\nproperty int16 y\nproperty float64 z\n"
         "property list uint8 double extra\n"
         "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
    if (e == cbtest::PlyEncoding::ascii) {
        t += "4 0 1 2 3 2 0.5 0.25\n3 2 3 0 0\n";
        t += "1 0 0 0 0\n0 1.5 0 0 1 9.5\n1 1.5 2 0 0\n-1 0 2 -7.25 2 1 2\n";
        t += "0 1\n";
        return t;
    }
    put(t, uint16_t(4), big);
    for (uint32_t v : {0u, 1u, 2u, 3u}) put(t, v, big);
    put(t, int32_t(2), big);
    put(t, 0.5f, big);
    put(t, 0.25f, big);
    put(t, uint16_t(3), big);
    for (uint32_t v : {2u, 3u, 0u}) put(t, v, big);
    put(t, int32_t(0), big);
    struct V {
        int8_t flag;
        float x;
        int16_t y;
        double z;
        std::vector<double> extra;
    };
    for (const V& v : {V{1, 0, 0, 0, {}}, V{0, 1.5f, 0, 0, {9.5}}, V{1, 1.5f, 2, 0, {}}, V{-1, 0, 2, -7.25, {1, 2}}}) {
        put(t, v.flag, big);
        put(t, v.x, big);
        put(t, v.y, big);
        put(t, v.z, big);
        put(t, uint8_t(v.extra.size()), big);
        for (double d : v.extra) put(t, d, big);
    }
    put(t, int32_t(0), big);
    put(t, int32_t(1), big);
    return t;
}

}  // namespace

TEST_CASE("PLY: ASCII and both binary byte orders, any scalar types, skipped properties and elements, faces first") {
    for (auto e : {cbtest::PlyEncoding::ascii, cbtest::PlyEncoding::little, cbtest::PlyEncoding::big}) {
        CAPTURE(int(e));
        Read r(SurfaceFormat::ply, mixed_ply(e));
        REQUIRE_READ(r);
        const TriangleSoup& s = r.soup;
        check_soup(s);
        CHECK(s.binary == (e != cbtest::PlyEncoding::ascii));
        REQUIRE(s.points.size() == 4);
        check_point(s, 0, 0, 0, 0);
        check_point(s, 1, 1.5, 0, 0);
        check_point(s, 2, 1.5, 2, 0);
        check_point(s, 3, 0, 2, -7.25);
        CHECK(triangles_of(s) == std::vector<Tri>{{0, 1, 2}, {0, 2, 3}, {2, 3, 0}});
        CHECK(s.input_faces == 2);
        if (e == cbtest::PlyEncoding::ascii) {
            CHECK(s.triangle_where[2].line == 19);
            CHECK(s.point_where[3].line == 23);
        } else {
            // The header ends at end_header's newline; the faces come first: 2 + 16 + 4 + 8 bytes.
            long long body = (long long)mixed_ply(e).find("end_header\n") + 11;
            CHECK(s.triangle_where[0].offset == body);
            CHECK(s.triangle_where[0].line == 0);
            CHECK(s.triangle_where[2].offset == body + 30);
        }
    }
}

TEST_CASE("PLY: a face with vertex_indices of uchar and int, as most writers give it") {
    Read r(SurfaceFormat::ply,
           "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
           "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    REQUIRE_READ(r);
    CHECK(triangles_of(r.soup) == std::vector<Tri>{{0, 1, 2}});
}

TEST_CASE("STL: ASCII in any letter case with several solids, and binary whose header starts with 'solid'") {
    const std::string ascii =
        "solid one\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n"
        "  endloop\n endfacet\nendsolid one\n"
        "SOLID two\nFACET NORMAL 0 0 -1\nOUTER LOOP\nVERTEX 0 0 0\nVERTEX 0 1 0\nVERTEX -1 0 0.5\nENDLOOP\nENDFACET\n"
        "ENDSOLID\n";
    Read a(SurfaceFormat::stl, ascii);
    REQUIRE_READ(a);
    check_soup(a.soup);
    CHECK_FALSE(a.soup.binary);
    REQUIRE(a.soup.points.size() == 6);  // three new points a facet: no welding here
    check_point(a.soup, 5, -1, 0, 0.5);
    CHECK(triangles_of(a.soup) == std::vector<Tri>{{0, 1, 2}, {3, 4, 5}});
    CHECK(a.soup.triangle_where[1].line == 11);
    CHECK(a.soup.point_where[4].line == 14);

    std::string binary = "solid but binary";
    binary.resize(80, '\0');
    cbtest::put(binary, uint32_t(2), false);
    for (float f : {0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) cbtest::put(binary, f, false);
    binary += "\x01\x02"s;
    for (float f : {0.f, 0.f, 1.f, 2.f, 2.f, 2.f, 3.f, 2.f, 2.f, 2.f, 3.5f, -2.f}) cbtest::put(binary, f, false);
    binary += "\0\0"s;
    REQUIRE(binary.size() == 184);
    Read b(SurfaceFormat::stl, binary);
    REQUIRE_READ(b);
    check_soup(b.soup);
    CHECK(b.soup.binary);
    REQUIRE(b.soup.points.size() == 6);
    check_point(b.soup, 1, 1, 0, 0);
    check_point(b.soup, 5, 2, 3.5, -2);
    CHECK(triangles_of(b.soup) == std::vector<Tri>{{0, 1, 2}, {3, 4, 5}});
    CHECK(b.soup.triangle_where[1].offset == 134);
    CHECK(b.soup.point_where[4].offset == 134 + 24);
}

TEST_CASE("MSH 2.2: sparse tags in any order, triangles, a quadrangle split, line chains and their names") {
    const std::string text =
        "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n"
        "$Comments\nanything # at all\n$EndComments\n"
        "$Nodes\n5\n100 0 0 0\n7 1 0 0\n30 1 1 0\n2 0 1 0\n55 2 0.5 0\n$EndNodes\n"
        "$Elements\n8\n"
        "1 15 2 0 1 100\n"         // a point: ignored
        "2 1 2 4 1 100 7\n"        // lines 100-7-30 in physical 4: one chain
        "3 1 2 4 1 7 30\n"
        "4 1 2 4 1 2 100\n"        // does not start where the chain ends: a second line
        "5 3 2 1 1 100 7 30 2\n"   // a quadrangle
        "6 2 2 1 1 7 55 30\n"
        "7 1 2 9 2 30 55\n"        // physical 9 has no name
        "8 1 0 55 7\n"             // no tags: a chain of its own
        "$EndElements\n"
        "$NodeData\n1\n\"temperature\"\n$EndNodeData\n"
        "$PhysicalNames\n2\n1 4 \"leading # edge\"\n2 1 \"wing\"\n$EndPhysicalNames\n";
    Read r(SurfaceFormat::msh, text);
    REQUIRE_READ(r);
    const TriangleSoup& s = r.soup;
    check_soup(s);
    REQUIRE(s.points.size() == 5);
    check_point(s, 4, 2, 0.5, 0);
    CHECK(triangles_of(s) == std::vector<Tri>{{0, 1, 2}, {0, 2, 3}, {1, 4, 2}});
    CHECK(s.input_faces == 2);
    CHECK(s.triangle_where[0].line == 21);
    REQUIRE(s.lines.size() == 4);
    CHECK(line_of(s, 0) == std::vector<int32_t>{0, 1, 2});
    CHECK(std::string(s.lines[0].name) == "leading # edge");
    CHECK(s.lines[0].where.line == 18);
    CHECK(line_of(s, 1) == std::vector<int32_t>{3, 0});
    CHECK(std::string(s.lines[1].name) == "leading # edge");
    CHECK(line_of(s, 2) == std::vector<int32_t>{2, 4});
    CHECK(s.lines[2].name.empty());
    CHECK(line_of(s, 3) == std::vector<int32_t>{4, 1});
}

TEST_CASE("MSH 4.1: entities name the lines, node blocks with parametric coordinates, several element blocks") {
    const std::string text =
        "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
        "$PhysicalNames\n1\n1 5 \"inlet\"\n$EndPhysicalNames\n"
        "$Entities\n1 2 1 0\n"
        "1 0 0 0 0\n"                          // a point without physical groups
        "1 0 0 0 1 0 0 1 5 2 1 -1\n"           // curve 1: physical 5, bounded by points 1 and -1
        "2 0 0 0 1 1 0 0 0\n"                  // curve 2: none
        "1 0 0 0 1 1 0 0 2 1 2\n"              // surface 1
        "$EndEntities\n"
        "$Nodes\n2 4 1 40\n"
        "1 1 1 2\n1\n40\n0 0 0 0.0\n1 0 0 1.0\n"  // on curve 1, parametric: u follows
        "2 1 0 2\n3\n20\n1 1 0\n0 1 0\n"
        "$EndNodes\n"
        "$Elements\n3 4 1 4\n"
        "1 1 1 1\n1 1 40\n"
        "1 2 1 1\n2 3 20\n"
        "2 1 2 2\n3 1 40 3\n4 1 3 20\n"
        "$EndElements\n";
    Read r(SurfaceFormat::msh, text);
    REQUIRE_READ(r);
    const TriangleSoup& s = r.soup;
    check_soup(s);
    REQUIRE(s.points.size() == 4);
    check_point(s, 1, 1, 0, 0);
    check_point(s, 3, 0, 1, 0);
    CHECK(triangles_of(s) == std::vector<Tri>{{0, 1, 2}, {0, 2, 3}});
    REQUIRE(s.lines.size() == 2);
    CHECK(line_of(s, 0) == std::vector<int32_t>{0, 1});
    CHECK(std::string(s.lines[0].name) == "inlet");
    CHECK(line_of(s, 1) == std::vector<int32_t>{2, 3});
    CHECK(s.lines[1].name.empty());
}

// ---- a generated surface through every format ----------------------------------------------

TEST_CASE("a torus written in every format reads back to the same points, triangles and seam") {
    const cbtest::TestSurface torus = cbtest::torus(9, 7);
    const std::vector<Tri> expected = torus.triangles();
    struct Case {
        const char* name;
        SurfaceFormat format;
        std::string bytes;
        bool welded;   // one point per vertex (else three a facet: STL)
        bool floats;   // coordinates rounded to float
        bool seam;     // the format carries the seam line
    };
    const std::vector<Case> cases = {
        {"OBJ", SurfaceFormat::obj, cbtest::write_obj(torus), true, false, true},
        {"OFF", SurfaceFormat::off, cbtest::write_off(torus), true, false, false},
        {"PLY ascii", SurfaceFormat::ply, cbtest::write_ply(torus, cbtest::PlyEncoding::ascii), true, false, false},
        {"PLY little", SurfaceFormat::ply, cbtest::write_ply(torus, cbtest::PlyEncoding::little), true, false, false},
        {"PLY big", SurfaceFormat::ply, cbtest::write_ply(torus, cbtest::PlyEncoding::big), true, false, false},
        {"STL ascii", SurfaceFormat::stl, cbtest::write_stl_ascii(torus), false, false, false},
        {"STL binary", SurfaceFormat::stl, cbtest::write_stl_binary(torus), false, true, false},
        {"MSH 2.2", SurfaceFormat::msh, cbtest::write_msh2(torus), true, false, true},
        {"MSH 4.1", SurfaceFormat::msh, cbtest::write_msh4(torus), true, false, true},
    };
    for (const Case& c : cases) {
        CAPTURE(c.name);
        Read r(c.format, c.bytes);
        REQUIRE_READ(r);
        const TriangleSoup& s = r.soup;
        check_soup(s);
        REQUIRE(s.triangles.size() == expected.size());
        auto coordinate = [&](double v) { return c.floats ? double(float(v)) : v; };
        for (std::size_t t = 0; t < expected.size(); ++t) {
            CAPTURE(t);
            for (int k = 0; k < 3; ++k) {
                int32_t got = s.triangles[t][std::size_t(k)];
                if (c.welded) CHECK(got == expected[t][std::size_t(k)]);
                const auto& want = torus.points[std::size_t(expected[t][std::size_t(k)])];
                check_point(s, std::size_t(got), coordinate(want[0]), coordinate(want[1]), coordinate(want[2]));
            }
        }
        CHECK(s.points.size() == (c.welded ? torus.points.size() : 3 * expected.size()));
        if (c.seam) {
            REQUIRE(s.lines.size() == 1);
            CHECK(line_of(s, 0) == torus.seam);
            CHECK(std::string(s.lines[0].name) == (c.format == SurfaceFormat::msh ? "seam" : ""));
        } else {
            CHECK(s.lines.empty());
        }
    }
}

TEST_CASE("text files read the same with CRLF line endings, at the same lines and columns") {
    const cbtest::TestSurface torus = cbtest::torus(5, 4);
    const std::vector<std::pair<SurfaceFormat, std::string>> files = {
        {SurfaceFormat::obj, cbtest::write_obj(torus)},
        {SurfaceFormat::off, cbtest::write_off(torus)},
        {SurfaceFormat::ply, cbtest::write_ply(torus, cbtest::PlyEncoding::ascii)},
        {SurfaceFormat::stl, cbtest::write_stl_ascii(torus)},
        {SurfaceFormat::msh, cbtest::write_msh2(torus)},
        {SurfaceFormat::msh, cbtest::write_msh4(torus)},
    };
    for (const auto& file : files) {
        const SurfaceFormat format = file.first;
        const std::string& text = file.second;
        CAPTURE(text.substr(0, 20));
        Read lf(format, text), cr(format, crlf(text));
        REQUIRE_READ(lf);
        REQUIRE_READ(cr);
        const TriangleSoup &a = lf.soup, &b = cr.soup;
        REQUIRE(a.points.size() == b.points.size());
        for (std::size_t i = 0; i < a.points.size(); ++i) {
            check_point(b, i, a.points[i].x, a.points[i].y, a.points[i].z);
            CHECK(a.point_where[i].line == b.point_where[i].line);
            CHECK(a.point_where[i].column == b.point_where[i].column);
        }
        CHECK(triangles_of(a) == triangles_of(b));
        for (std::size_t i = 0; i < a.triangles.size(); ++i) {
            CHECK(a.triangle_where[i].line == b.triangle_where[i].line);
            CHECK(a.triangle_where[i].column == b.triangle_where[i].column);
        }
        REQUIRE(a.lines.size() == b.lines.size());
        for (std::size_t i = 0; i < a.lines.size(); ++i) {
            CHECK(line_of(a, i) == line_of(b, i));
            CHECK(a.lines[i].name == b.lines[i].name);
        }
    }
}

TEST_CASE("the readers draw only on the soup's resource, and a small fixed arena ends in bad_alloc, not a crash") {
    const cbtest::TestSurface torus = cbtest::torus(6, 5);
    const std::vector<std::pair<SurfaceFormat, std::string>> files = {
        {SurfaceFormat::obj, cbtest::write_obj(torus)},
        {SurfaceFormat::off, cbtest::write_off(torus)},
        {SurfaceFormat::ply, cbtest::write_ply(torus, cbtest::PlyEncoding::big)},
        {SurfaceFormat::stl, cbtest::write_stl_binary(torus)},
        {SurfaceFormat::msh, cbtest::write_msh4(torus)},
    };
    for (const auto& file : files) {
        const SurfaceFormat format = file.first;
        const std::string& bytes = file.second;
        CAPTURE(file_name(format));
        cbtest::CountingResource counted;
        {
            cbtest::DefaultResourceGuard guard;
            TriangleSoup soup(&counted);
            Outcome r = read_into(soup, format, bytes);
            INFO(r.message);
            CHECK(r.ok);
        }
        CHECK(counted.calls > 0);
        CHECK(counted.live == 0);
        // With a quarter of the bytes it took, the arena runs out part way.
        std::vector<unsigned char> buffer(counted.peak / 4 + 64);
        crossblock::Arena arena(buffer.data(), buffer.size());
        TriangleSoup soup(&arena);
        soup.name = "t";
        CHECK_THROWS_AS(crossblock::read_surface(soup, format, bytes.data(), bytes.size()), std::bad_alloc);
    }
}

// ---- bad input ----------------------------------------------------------------------------

namespace {

struct BadText {
    const char* name;
    std::string text;
    Status status;
    int line, column;
    const char* says;  // a phrase of the message: the check that fired is the one meant
};

const Status P = Status::parse, G = Status::geometry, L = Status::limit;

void check_bad_text(SurfaceFormat f, const std::vector<BadText>& table, bool with_crlf) {
    for (const BadText& row : table) {
        std::string text = with_crlf ? crlf(row.text) : row.text;
        INFO("row: ", std::string(row.name));
        INFO("text: ", text.size() > 300 ? text.substr(0, 300) + "..." : text);
        Outcome r = read(f, text);
        INFO("message: ", r.message);
        if (r.ok) {
            FAIL_CHECK("accepted");  // and go on: one run shows every wrong row
            continue;
        }
        CHECK(r.status == row.status);
        CHECK(r.where.line == row.line);
        CHECK(r.where.column == row.column);
        CHECK(r.where.offset == line_start(text, row.line) + row.column - 1);
        std::string prefix = std::string(file_name(f)) + ":" + std::to_string(row.line) + ":" +
                             std::to_string(row.column) + ": error: ";
        CHECK(r.message.compare(0, prefix.size(), prefix) == 0);
        CHECK(r.message.find(row.says) != std::string::npos);
        for (char ch : r.message) CHECK(static_cast<unsigned char>(ch) >= 0x20);
    }
}

void check_distinct(const std::vector<BadText>& table) {
    for (std::size_t i = 0; i < table.size(); ++i)
        for (std::size_t j = i + 1; j < table.size(); ++j) {
            INFO(std::string(table[i].name), " / ", std::string(table[j].name));
            CHECK(table[i].text != table[j].text);
        }
}

const std::string kSquareObj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";

std::vector<BadText> bad_obj() {
    const std::string& V = kSquareObj;  // four points: faces below start at line 5
    return {
        {"empty input", "", G, 1, 1, "no faces"},
        {"points only", V, G, 5, 1, "no faces"},
        {"unknown statement", V + "f 1 2 3\nvx 1\n", P, 6, 1, "unknown statement 'vx'"},
        {"free-form geometry", V + "curv 0 1 1 2\n", P, 5, 1, "free-form geometry ('curv')"},
        {"index 0", V + "f 1 0 3\n", P, 5, 5, "vertex index 0: OBJ indices start at 1"},
        {"index out of range", V + "f 1 2 5\n", P, 5, 7, "vertex index 5 refers to no vertex: 4 vertices so far"},
        {"index of a later vertex", "v 0 0 0\nf 1 2 3\nv 1 0 0\nv 0 1 0\n", P, 2, 5, "index 2 refers to no vertex: 1 vertices so far"},
        {"relative index too far back", V + "f -1 -2 -5\n", P, 5, 9, "relative vertex index -5 reaches before the first vertex"},
        {"index overflows int64", V + "f 1 2 99999999999999999999\n", P, 5, 7, "out of range"},
        {"index not a number", V + "f 1 2 x\n", P, 5, 7, "expected a vertex index (an integer), found 'x'"},
        {"index a decimal", V + "f 1 2.0 3\n", P, 5, 5, "found '2.0'"},
        {"texture index 0", V + "f 1/0 2/1 3/1\n", P, 5, 5, "texture coordinate index 0: OBJ"},
        {"normal index not a number", V + "f 1//a 2//1 3//1\n", P, 5, 6, "expected a normal index (an integer), found 'a'"},
        {"empty texture index", V + "f 1/ 2/ 3/\n", P, 5, 5, "expected a texture coordinate index (an integer), found ''"},
        {"a fourth part", V + "f 1/1/1/1 2 3\n", P, 5, 8, "'v', 'v/vt', 'v//vn' or 'v/vt/vn'"},
        {"short face", V + "f 1 2\n", P, 5, 1, "a face needs at least 3 vertices, found 2"},
        {"empty face", V + "f\n", P, 5, 1, "found 0"},
        {"line of one point", V + "f 1 2 3\nl 1\n", P, 6, 1, "a line needs at least 2 points, found 1"},
        {"line with normals", V + "f 1 2 3\nl 1//1 2\n", P, 6, 5, "a line's point is 'v' or 'v/vt'"},
        {"concave quad", "v 0 0 0\nv 2 0 0\nv 0.5 0.5 0\nv 0 2 0\nf 1 2 3 4\n", G, 5, 1, "not strictly convex in its plane (at its vertex 3)"},
        {"collinear polygon", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3 4\n", G, 5, 1, "lie on one line"},
        {"polygon with a repeated vertex", V + "f 1 2 2 3\n", G, 5, 1, "not strictly convex"},
        {"pentagram", "v 1 0 0\nv -0.809 0.588 0\nv 0.309 -0.951 0\nv 0.309 0.951 0\nv -0.809 -0.588 0\nf 1 2 3 4 5\n", G, 6, 1, "winds round more than once"},
        {"nan coordinate", V + "v 0 nan 0\n", P, 5, 5, "y must be a finite number, found 'nan'"},
        {"inf coordinate", V + "v 0 0 -inf\n", P, 5, 7, "z must be a finite number"},
        {"overflowing coordinate", V + "v 1e999 0 0\n", P, 5, 3, "x '1e999' is out of the range of a double"},
        {"coordinate over 1e150", V + "v 0 2e150 0\n", L, 5, 5, "y 2e+150 is over the limit of 1e150"},
        {"missing coordinate", V + "v 0 0\n", P, 5, 6, "expected z"},
        {"two colour components", V + "v 0 0 0 1 1\n", P, 5, 12, "expected the blue colour component"},
        {"eight numbers", V + "v 0 0 0 1 1 1 1\n", P, 5, 15, "unexpected '1' after 'v x y z r g b'"},
        {"bad weight", V + "v 0 0 0 w\n", P, 5, 9, "found 'w'"},
        {"control byte", V + "f 1 2 3\x01\n", P, 5, 8, "invalid byte 0x01"},
        {"line too long", V + "f 1 2 3 " + std::string(4096, ' ') + "\n", L, 5, 4097, "longer than 4096"},
    };
}

std::vector<BadText> bad_off() {
    const std::string head = "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n";  // the face goes on line 7
    return {
        {"empty input", "", P, 1, 1, "expected the header 'OFF'"},
        {"no header", "4 1 0\n", P, 1, 1, "expected the header 'OFF', found '4'"},
        {"other header", "OFFX 4 1 0\n", P, 1, 1, "found 'OFFX'"},
        {"bad prefix", "XOFF\n", P, 1, 1, "found 'XOFF'"},
        {"homogeneous", "4OFF\n", P, 1, 1, "'4OFF' is not supported"},
        {"binary", "OFF BINARY\n", P, 1, 5, "binary OFF is not supported"},
        {"no counts", "OFF\n", P, 2, 1, "the file ends where the counts"},
        {"negative count", "OFF\n-4 1 0\n", P, 2, 1, "the number of vertices must be >= 0, found -4"},
        {"count not a number", "OFF\n4 x 0\n", P, 2, 3, "expected the number of faces (an integer), found 'x'"},
        {"vertex count over the limit", "OFF 4000001 1 0\n", L, 1, 5, "over the limit of 4000000"},
        {"face count over the limit", "OFF\n3 8000001 0\n", L, 2, 3, "the number of faces 8000001 is over the limit of 8000000"},
        {"counts with junk", "OFF\n4 1 0 9\n", P, 2, 7, "unexpected '9'"},
        {"too few vertices", "OFF\n4 1 0\n0 0 0\n1 0 0\n", P, 5, 1, "the file ends after 2 of the 4 vertices"},
        {"too few faces", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", P, 7, 1, "after 1 of the 2 faces"},
        {"extra line", head + "4 0 1 2 3\n3 0 1 2\n", P, 8, 1, "unexpected '3' after the last of the 1 faces"},
        {"vertex with 4 numbers", "OFF\n3 1 0\n0 0 0 1\n", P, 3, 7, "unexpected '1' after the vertex"},
        {"vertex nan", "OFF\n3 1 0\n0 0 nan\n", P, 3, 5, "z must be a finite number"},
        {"vertex 1e999", "OFF\n3 1 0\n0 -1e999 0\n", P, 3, 3, "out of the range of a double"},
        {"vertex over 1e150", "OFF\n3 1 0\n-1e151 0 0\n", L, 3, 1, "over the limit of 1e150"},
        {"short face", head + "2 0 1\n", P, 7, 1, "a face needs at least 3 vertices, found 2"},
        {"face count zero", head + "0\n", P, 7, 1, "found 0"},
        {"index out of range", head + "4 0 1 2 4\n", P, 7, 9, "vertex index 4 is out of range: the vertices are numbered 0 to 3"},
        {"negative index", head + "3 0 -1 2\n", P, 7, 5, "vertex index -1 is out of range"},
        {"face shorter than its count", head + "4 0 1 2\n", P, 7, 8, "expected vertex 4 of the face's 4"},
        {"five colour numbers", head + "4 0 1 2 3 1 1 1 1 1\n", P, 7, 19, "unexpected '1' after the face's indices and colour"},
        {"concave face", "OFF\n4 1 0\n0 0 0\n2 0 0\n0.5 0.5 0\n0 2 0\n4 0 1 2 3\n", G, 7, 1, "not strictly convex"},
        {"zero faces", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", G, 6, 1, "no faces"},
    };
}

std::string ply_head(const char* format, const std::string& elements) {
    return "ply\nformat "s + format + " 1.0\n" + elements + "end_header\n";
}

const std::string kPlyVertex3 = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
const std::string kPlyFace1 = "element face 1\nproperty list uchar int vertex_indices\n";

std::vector<BadText> bad_ply_ascii() {
    const std::string head = ply_head("ascii", kPlyVertex3 + kPlyFace1);  // 9 lines: data from line 10
    const std::string pts = "0 0 0\n1 0 0\n0 1 0\n";                     // face on line 13
    return {
        {"empty input", "", P, 1, 1, "expected 'ply'"},
        {"not ply", "plx\n", P, 1, 1, "expected 'ply' as the first line, found 'plx'"},
        {"no format", "ply\nelement vertex 3\n", P, 2, 1, "expected 'format ascii 1.0'"},
        {"unknown format", "ply\nformat binary 1.0\n", P, 2, 8, "expected ascii, binary_little_endian or binary_big_endian"},
        {"version 2.0", "ply\nformat ascii 2.0\n", P, 2, 14, "expected the version 1.0, found '2.0'"},
        {"header ends", "ply\nformat ascii 1.0\nelement vertex 3\n", P, 4, 1, "the file ends inside the header"},
        {"unknown header line", "ply\nformat ascii 1.0\nbogus\n", P, 3, 1, "expected 'element', 'property', 'comment' or 'end_header'"},
        {"property first", "ply\nformat ascii 1.0\nproperty float x\n", P, 3, 1, "a property before any element"},
        {"unknown type", "ply\nformat ascii 1.0\nelement vertex 1\nproperty real x\n", P, 4, 10, "found 'real'"},
        {"float list count", "ply\nformat ascii 1.0\nelement face 1\nproperty list float int vertex_indices\n", P, 4, 15, "count type must be an integer type, found float"},
        {"float indices", ply_head("ascii", kPlyVertex3 + "element face 1\nproperty list uchar float vertex_indices\n"), P, 8, 1, "must be a list of an integer type"},
        {"indices not a list", ply_head("ascii", kPlyVertex3 + "element face 1\nproperty int vertex_indices\n"), P, 8, 1, "must be a list"},
        {"no vertex element", ply_head("ascii", kPlyFace1), P, 5, 1, "no 'vertex' element"},
        {"vertex without z", ply_head("ascii", "element vertex 3\nproperty float x\nproperty float y\n"), P, 3, 1, "no property 'z'"},
        {"x as a list", ply_head("ascii", "element vertex 3\nproperty list uchar float x\nproperty float y\nproperty float z\n"), P, 4, 1, "the vertex property 'x' is a list"},
        {"face without indices", ply_head("ascii", kPlyVertex3 + "element face 1\nproperty int flags\n"), P, 7, 1, "no list property 'vertex_indices'"},
        {"two index lists", ply_head("ascii", kPlyVertex3 + kPlyFace1 + "property list uchar int vertex_index\n"), P, 9, 1, "a second vertex index list in the face element"},
        {"element twice", ply_head("ascii", kPlyVertex3 + "element vertex 3\n"), P, 7, 9, "a second element 'vertex'"},
        {"property twice", ply_head("ascii", kPlyVertex3 + "property float x\n"), P, 7, 1, "a second property 'x' in the vertex element"},
        {"element without properties", ply_head("ascii", kPlyVertex3 + kPlyFace1 + "element junk 5\n"), P, 9, 1, "has 5 instances but no property"},
        {"negative count", ply_head("ascii", "element vertex -3\n"), P, 3, 16, "count must be >= 0"},
        {"vertex count over the limit", ply_head("ascii", "element vertex 4000001\n"), L, 3, 16, "vertex count 4000001 is over the limit"},
        {"face count over the limit", ply_head("ascii", kPlyVertex3 + "element face 8000001\n"), L, 7, 14, "face count 8000001 is over the limit of 8000000"},
        {"file ends in the vertices", head + "0 0 0\n1 0 0\n", P, 12, 1, "the file ends after 2 of the 3 instances of element 'vertex'"},
        {"no face element", ply_head("ascii", kPlyVertex3) + pts, G, 11, 1, "no faces: the header declares no 'face' element"},
        {"vertex nan", head + "0 0 0\n1 nan 0\n0 1 0\n", P, 11, 3, "y must be a finite number"},
        {"vertex 1e999", head + "0 0 0\n1 0 1e999\n", P, 11, 5, "out of the range of a double"},
        {"vertex over 1e150", head + "0 0 0\n1e200 0 0\n", L, 11, 1, "x 1e+200 is over the limit"},
        {"vertex with an extra value", head + "0 0 0 0\n", P, 10, 7, "unexpected '0' after the element's properties"},
        {"short face", head + pts + "2 0 1\n", P, 13, 1, "a face needs at least 3 vertices, found 2"},
        {"face shorter than its count", head + pts + "3 0 1\n", P, 13, 6, "expected item 3 of the list's 3"},
        {"index out of range", head + pts + "3 0 1 3\n", P, 13, 7, "vertex index 3 is out of range: the vertices are numbered 0 to 2"},
        {"count out of its type", head + pts + "256 0 1 2\n", P, 13, 1, "a list's count 256 is out of the range of its type, uchar"},
        {"index out of its type", ply_head("ascii", kPlyVertex3 + "element face 1\nproperty list uchar short vertex_indices\n") + pts + "3 0 1 40000\n", P, 13, 7, "a vertex index 40000 is out of the range of its type, short"},
        {"a float for an index", head + pts + "3 0 1 2.0\n", P, 13, 7, "found '2.0'"},
        {"extra data", head + pts + "3 0 1 2\n5\n", P, 14, 1, "unexpected '5' after the last element"},
        {"concave face", ply_head("ascii", "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n" + kPlyFace1) + "0 0 0\n2 0 0\n0.5 0.5 0\n0 2 0\n4 0 1 2 3\n", G, 14, 1, "not strictly convex"},
    };
}

std::vector<BadText> bad_stl_ascii() {
    const std::string facet = "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n";
    return {
        {"solid junk", "solidity\n", P, 1, 1, "expected 'solid', found 'solidity'"},
        {"no facet", "solid a\nendsolid a\n", G, 3, 1, "no faces"},
        {"no endsolid", "solid a\n" + facet, P, 9, 1, "the file ends inside the solid started at line 1: expected 'endsolid'"},
        {"unknown statement", "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nface\n", P, 9, 1, "expected 'facet' or 'endsolid', found 'face'"},
        {"no normal keyword", "solid a\nfacet 0 0 1\n", P, 2, 7, "expected 'normal' after 'facet', found '0'"},
        {"short normal", "solid a\nfacet normal 0 0\n", P, 2, 17, "expected the normal's z"},
        {"nan normal", "solid a\nfacet normal 0 nan 1\n", P, 2, 16, "the normal's y must be a finite number"},
        {"no outer loop", "solid a\nfacet normal 0 0 1\nvertex 0 0 0\n", P, 3, 1, "expected 'outer loop', found 'vertex'"},
        {"outer without loop", "solid a\nfacet normal 0 0 1\nouter\n", P, 3, 6, "expected 'loop' after 'outer'"},
        {"two vertices", "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n", P, 6, 1, "expected 'vertex x y z', found 'endloop'"},
        {"four vertices", "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nvertex 1 1 0\n", P, 7, 1, "expected 'endloop' (a facet has 3 vertices), found 'vertex'"},
        {"vertex nan", "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 nan\n", P, 4, 12, "z must be a finite number"},
        {"vertex 1e999", "solid a\nfacet normal 0 0 1\nouter loop\nvertex 1e999 0 0\n", P, 4, 8, "x '1e999' is out of the range"},
        {"vertex over 1e150", "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 1e300 0\n", L, 4, 10, "y 1e+300 is over the limit"},
        {"vertex with four numbers", "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0 0\n", P, 4, 14, "unexpected '0' after 'vertex x y z'"},
        {"truncated in a facet", "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n", P, 5, 1, "the file ends inside the facet started at line 2: expected 'vertex x y z'"},
        {"no endfacet", "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendsolid\n", P, 8, 1, "expected 'endfacet', found 'endsolid'"},
        {"junk after endsolid", "solid a\n" + facet + "endsolid a\nfacet\n", P, 10, 1, "expected 'solid' or the end of the file, found 'facet'"},
        {"control byte", "solid a\nfacet normal 0 0 1\x02\n", P, 2, 19, "invalid byte 0x02"},
    };
}

std::vector<BadText> bad_msh() {
    const std::string fmt2 = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
    const std::string fmt4 = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
    const std::string nodes2 = "$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n$EndNodes\n";  // lines 4 to 9
    const std::string elements2 = "$Elements\n1\n";                                 // element at line 12
    return {
        {"empty input", "", P, 1, 1, "expected '$MeshFormat'"},
        {"no $MeshFormat", "$Nodes\n", P, 1, 1, "expected '$MeshFormat' as the first line"},
        {"version 4.0", "$MeshFormat\n4.0 0 8\n$EndMeshFormat\n", P, 2, 1, "MSH version '4.0' is not supported (2.2 and 4.1 are)"},
        {"version 3", "$MeshFormat\n3 0 8\n", P, 2, 1, "MSH version '3' is not supported"},
        {"binary", "$MeshFormat\n4.1 1 8\n", P, 2, 5, "binary MSH is not supported"},
        {"file type 2", "$MeshFormat\n2.2 2 8\n", P, 2, 5, "the file type must be 0"},
        {"no $EndMeshFormat", "$MeshFormat\n2.2 0 8\n$Nodes\n", P, 3, 1, "expected '$EndMeshFormat', found '$Nodes'"},
        {"format line ends", "$MeshFormat\n2.2 0\n", P, 2, 6, "expected the data size"},
        {"junk between sections", fmt2 + "hello\n", P, 4, 1, "expected a section such as '$Nodes' or '$Elements', found 'hello'"},
        {"unclosed section", fmt2 + "$Comments\nhi\n", P, 6, 1, "the file ends inside the $Comments section started at line 4"},
        {"unclosed section, its name quoted", fmt2 + "$Phy\xf3\n", P, 5, 1, "inside the $Phy\\xf3 section"},
        {"no nodes, no elements", fmt2, G, 4, 1, "no faces"},
        {"node count over the limit", fmt2 + "$Nodes\n4000001\n", L, 5, 1, "the number of nodes 4000001 is over the limit of 4000000"},
        {"negative node count", fmt2 + "$Nodes\n-1\n", P, 5, 1, "must be >= 0"},
        {"too few nodes", fmt2 + "$Nodes\n3\n1 0 0 0\n2 1 0 0\n$EndNodes\n", P, 8, 1, "expected the node tag (an integer), found '$EndNodes'"},
        {"too many nodes", fmt2 + "$Nodes\n1\n1 0 0 0\n2 1 0 0\n$EndNodes\n", P, 7, 1, "expected '$EndNodes', found '2'"},
        {"file ends in nodes", fmt2 + "$Nodes\n2\n1 0 0 0\n", P, 7, 1, "the file ends inside the $Nodes section started at line 4"},
        {"node tag 0", fmt2 + "$Nodes\n1\n0 0 0 0\n$EndNodes\n", P, 6, 1, "a node tag must be >= 1, found 0"},
        {"node tag twice", fmt2 + "$Nodes\n3\n5 0 0 0\n6 1 0 0\n5 0 1 0\n$EndNodes\n", P, 8, 1, "node tag 5 is given twice (first at line 6)"},
        {"node nan", fmt2 + "$Nodes\n1\n1 0 nan 0\n$EndNodes\n", P, 6, 5, "y must be a finite number"},
        {"node 1e999", fmt2 + "$Nodes\n1\n1 1e999 0 0\n$EndNodes\n", P, 6, 3, "out of the range of a double"},
        {"node over 1e150", fmt2 + "$Nodes\n1\n1 0 0 1e151\n$EndNodes\n", L, 6, 7, "z 1e+151 is over the limit"},
        {"node with 4 coordinates", fmt2 + "$Nodes\n1\n1 0 0 0 0\n$EndNodes\n", P, 6, 9, "unexpected '0' after the node"},
        {"second $Nodes", fmt2 + nodes2 + "$Nodes\n", P, 10, 1, "a second $Nodes section"},
        {"elements before nodes", fmt2 + "$Elements\n", P, 4, 1, "the $Elements section comes before $Nodes"},
        {"unknown node", fmt2 + nodes2 + elements2 + "1 2 0 1 2 4\n$EndElements\n", P, 12, 11, "node 4 is not in the $Nodes section"},
        {"short triangle", fmt2 + nodes2 + elements2 + "1 2 0 1 2\n$EndElements\n", P, 12, 10, "expected a node tag"},
        {"long triangle", fmt2 + nodes2 + elements2 + "1 2 0 1 2 3 3\n$EndElements\n", P, 12, 13, "unexpected '3' after the element's nodes"},
        {"a tetrahedron", fmt2 + nodes2 + elements2 + "1 4 0 1 2 3 3\n$EndElements\n", P, 12, 3, "a volume element (type 4)"},
        {"second-order triangle", fmt2 + nodes2 + elements2 + "1 9 0 1 2 3 1 2 3\n$EndElements\n", P, 12, 3, "element type 9 is not supported"},
        {"too few elements", fmt2 + nodes2 + "$Elements\n2\n1 2 0 1 2 3\n$EndElements\n", P, 13, 1, "expected the element tag (an integer), found '$EndElements'"},
        {"no $EndElements", fmt2 + nodes2 + elements2 + "1 2 0 1 2 3\n", P, 13, 1, "the file ends inside the $Elements section started at line 10"},
        {"negative tag count", fmt2 + nodes2 + elements2 + "1 2 -1 1 2 3\n", P, 12, 5, "the number of tags must be >= 0"},
        {"name without quotes", fmt2 + "$PhysicalNames\n1\n1 2 wing\n$EndPhysicalNames\n", P, 6, 5, "expected the physical group's name in double quotes"},
        {"name unclosed", fmt2 + "$PhysicalNames\n1\n1 2 \"wing\n$EndPhysicalNames\n", P, 6, 5, "no closing"},
        {"text after a name", fmt2 + "$PhysicalNames\n1\n1 2 \"wing\" x\n$EndPhysicalNames\n", P, 6, 12, "unexpected text after the physical group's name"},
        {"only lines", fmt2 + nodes2 + elements2 + "1 1 0 1 2\n$EndElements\n", G, 14, 1, "no faces"},
        // 4.1
        {"4.1 block holds more nodes", fmt4 + "$Nodes\n1 1 1 1\n2 1 0 2\n", P, 6, 1, "the node blocks hold more than the 1 nodes"},
        {"4.1 blocks hold fewer nodes", fmt4 + "$Nodes\n1 2 1 2\n2 1 0 1\n1\n0 0 0\n$EndNodes\n", P, 5, 3, "the section declares 2 nodes, its blocks hold 1"},
        {"4.1 bad dimension", fmt4 + "$Nodes\n1 1 1 1\n4 1 0 1\n", P, 6, 1, "the entity dimension must be 0 to 3, found 4"},
        {"4.1 bad parametric flag", fmt4 + "$Nodes\n1 1 1 1\n2 1 2 1\n", P, 6, 5, "the parametric flag must be 0 or 1, found 2"},
        {"4.1 parametric without u", fmt4 + "$Nodes\n1 1 1 1\n1 1 1 1\n1\n0 0 0\n", P, 8, 6, "expected a parametric coordinate"},
        {"4.1 coordinates missing", fmt4 + "$Nodes\n1 2 1 2\n2 1 0 2\n1\n2\n0 0 0\n$EndNodes\n", P, 10, 1, "expected x (a number), found '$EndNodes'"},
        {"4.1 element block over the count", fmt4 + "$Nodes\n1 3 1 3\n2 1 0 3\n1\n2\n3\n0 0 0\n1 0 0\n0 1 0\n$EndNodes\n$Elements\n1 1 1 1\n2 1 2 2\n", P, 16, 1, "the element blocks hold more than the 1 elements"},
        {"4.1 entities line short", fmt4 + "$Entities\n0 1 0 0\n1 0 0 0 1 1 0 1\n", P, 6, 16, "expected a physical tag"},
        {"4.1 entities bad count", fmt4 + "$Entities\n0 -1 0 0\n", P, 5, 3, "an entity count must be >= 0"},
    };
}

}  // namespace

TEST_CASE("bad OBJ input is refused with its status, line, column and message, with LF and CRLF") {
    auto table = bad_obj();
    CHECK(table.size() >= 30);
    check_distinct(table);
    check_bad_text(SurfaceFormat::obj, table, false);
    check_bad_text(SurfaceFormat::obj, table, true);
}

TEST_CASE("bad OFF input is refused with its status, line, column and message, with LF and CRLF") {
    auto table = bad_off();
    CHECK(table.size() >= 25);
    check_distinct(table);
    check_bad_text(SurfaceFormat::off, table, false);
    check_bad_text(SurfaceFormat::off, table, true);
}

TEST_CASE("bad ASCII PLY input is refused with its status, line, column and message, with LF and CRLF") {
    auto table = bad_ply_ascii();
    CHECK(table.size() >= 30);
    check_distinct(table);
    check_bad_text(SurfaceFormat::ply, table, false);
    check_bad_text(SurfaceFormat::ply, table, true);
}

TEST_CASE("bad ASCII STL input is refused with its status, line, column and message, with LF and CRLF") {
    auto table = bad_stl_ascii();
    CHECK(table.size() >= 15);
    check_distinct(table);
    check_bad_text(SurfaceFormat::stl, table, false);
    check_bad_text(SurfaceFormat::stl, table, true);
}

TEST_CASE("bad MSH input (2.2 and 4.1) is refused with its status, line, column and message, with LF and CRLF") {
    auto table = bad_msh();
    CHECK(table.size() >= 40);
    check_distinct(table);
    check_bad_text(SurfaceFormat::msh, table, false);
    check_bad_text(SurfaceFormat::msh, table, true);
}

// ---- bad binary input ---------------------------------------------------------------------

namespace {

struct BadBytes {
    const char* name;
    SurfaceFormat format;
    std::string bytes;
    Status status;
    long long offset;
    const char* says;
};

std::string stl_binary(uint32_t declared, std::size_t facets, const std::vector<float>& first = {}) {
    std::string t(80, ' ');
    cbtest::put(t, declared, false);
    for (std::size_t f = 0; f < facets; ++f) {
        for (int k = 0; k < 12; ++k) {
            float v = f == 0 && std::size_t(k) < first.size() ? first[std::size_t(k)] : float(k % 3 == 0 ? k : 0);
            cbtest::put(t, v, false);
        }
        t += "\0\0"s;
    }
    return t;
}

// A binary PLY: three double vertices, then one face with the given count and indices.
std::string ply_binary(bool big, uint8_t count, const std::vector<int32_t>& indices, double y1 = 0) {
    std::string t = ply_head(big ? "binary_big_endian" : "binary_little_endian",
                             "element vertex 3\nproperty double x\nproperty double y\nproperty double z\n" + kPlyFace1);
    for (double c : {0.0, 0.0, 0.0, 1.0, y1, 0.0, 0.0, 1.0, 0.0}) cbtest::put(t, c, big);
    cbtest::put(t, count, big);
    for (int32_t v : indices) cbtest::put(t, v, big);
    return t;
}

std::vector<BadBytes> bad_binary() {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    // Where the vertices start: after the header, which the byte order's name makes longer or shorter.
    const long long little = (long long)ply_binary(false, 3, {}).size() - 73, big = little - 3;
    const std::string huge_head =
        ply_head("binary_little_endian", kPlyVertex3 + "element face 1\nproperty list uint int vertex_indices\n");
    return {
        {"STL shorter than a header", SurfaceFormat::stl, std::string(50, 'x'), P, 50, "ends inside the 84-byte header"},
        {"empty STL", SurfaceFormat::stl, "", P, 0, "ends inside the 84-byte header"},
        {"STL truncated in facet 2", SurfaceFormat::stl, stl_binary(3, 3).substr(0, 84 + 50 + 20), P, 154, "the file ends inside facet 2 of the 3"},
        {"STL of 0 facets", SurfaceFormat::stl, stl_binary(0, 0), G, 80, "no faces: the binary STL header declares 0 facets"},
        {"STL with bytes after its facets", SurfaceFormat::stl, stl_binary(1, 1) + "xyz", P, 134, "3 bytes after the last of the 1 facets"},
        {"STL count overflowing 32 bits of size", SurfaceFormat::stl, stl_binary(0xffffffffu, 1), P, 134, "the file ends inside facet 2 of the 4294967295"},
        {"STL nan coordinate", SurfaceFormat::stl, stl_binary(1, 1, {0, 0, 1, 0, 0, 0, 1, std::nanf(""), 0}), P, 84 + 28, "y is not a finite number"},
        {"STL infinite coordinate", SurfaceFormat::stl, stl_binary(1, 1, {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, -INFINITY}), P, 84 + 44, "z is not a finite number"},
        {"PLY vertices truncated", SurfaceFormat::ply, ply_binary(false, 3, {0, 1, 2}).substr(0, std::size_t(little + 30)), P, little + 30, "the file ends inside instance 2 of the 3 of element 'vertex'"},
        {"PLY face list truncated", SurfaceFormat::ply, ply_binary(false, 3, {0, 1}), P, little + 72 + 9, "the file ends inside instance 1 of the 1 of element 'face'"},
        {"PLY index out of range (little)", SurfaceFormat::ply, ply_binary(false, 3, {0, 1, 3}), P, little + 72 + 9, "vertex index 3 is out of range"},
        {"PLY negative index (big)", SurfaceFormat::ply, ply_binary(true, 3, {0, -1, 2}), P, big + 72 + 5, "vertex index -1 is out of range"},
        {"PLY short face", SurfaceFormat::ply, ply_binary(true, 2, {0, 1}), P, big + 72, "a face needs at least 3 vertices, found 2"},
        {"PLY nan coordinate", SurfaceFormat::ply, ply_binary(false, 3, {0, 1, 2}, nan), P, little + 32, "y is not a finite number"},
        {"PLY coordinate over 1e150", SurfaceFormat::ply, ply_binary(true, 3, {0, 1, 2}, -1e200), L, big + 32, "y -1e+200 is over the limit"},
        {"PLY bytes after the last element", SurfaceFormat::ply, ply_binary(false, 3, {0, 1, 2}) + "\n", P, little + 72 + 13, "1 bytes after the last element"},
        {"PLY list count beyond the file", SurfaceFormat::ply, huge_head + std::string(36, '\0') + "\xff\xff\xff\x7f" + std::string(8, '\0'), P,
         (long long)huge_head.size() + 36 + 4 + 8, "the file ends inside instance 1 of the 1 of element 'face'"},
    };
}

}  // namespace

TEST_CASE("bad binary input is refused with its status, its byte offset and a 'FILE: byte N' message") {
    const auto table = bad_binary();
    for (const BadBytes& row : table) {
        INFO("row: ", std::string(row.name));
        Outcome r = read(row.format, row.bytes);
        INFO("message: ", r.message);
        if (r.ok) {
            FAIL_CHECK("accepted");
            continue;
        }
        CHECK(r.status == row.status);
        CHECK(r.where.line == 0);
        CHECK(r.where.offset == row.offset);
        std::string prefix = std::string(file_name(row.format)) + ": byte " + std::to_string(row.offset) + ": error: ";
        CHECK(r.message.compare(0, prefix.size(), prefix) == 0);
        CHECK(r.message.find(row.says) != std::string::npos);
    }
}

TEST_CASE("a binary STL over the point limit is refused at its count, before reading a facet") {
    // 1333334 facets make 4000002 points: over kMaxInputVertices before welding.
    std::string t(80, ' ');
    cbtest::put(t, uint32_t(1333334), false);
    t.resize(84 + 50 * std::size_t(1333334), '\0');
    Outcome r = read(SurfaceFormat::stl, t);
    CHECK(r.status == Status::limit);
    CHECK(r.where.offset == 80);
    CHECK(r.message.find("t.stl: byte 80: error: a binary STL of 1333334 facets has 4000002 points") == 0);
}

TEST_CASE("a message without a file name says 'geometry', as for a planar domain") {
    TriangleSoup soup(std::pmr::new_delete_resource());
    const std::string text = "f 1 2 3\n";
    try {
        crossblock::read_obj(soup, text.data(), text.size());
        FAIL("accepted");
    } catch (const Failure& f) {
        CHECK(std::string(f.message()).rfind("geometry:1:3: error: ", 0) == 0);
    }
}
