// Tests of the format v1 reader and writer (design §6): every kind of bad input is refused with its exact location, good input in any spelling reads the same, and write_cbg round-trips bit for bit.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory_resource>
#include <sstream>
#include <string>
#include <vector>

#include "domains.hpp"
#include "named_parts.hpp"
#include "read_domain.hpp"
#include "geometry/domain.hpp"
#include "geometry/limits.hpp"
#include "geometry/parse.hpp"
#include "geometry/part_names.hpp"

using namespace std::string_literals;
using crossblock::Domain;
using crossblock::Failure;
using crossblock::Status;
using crossblock::Vec2;

using cbtest::Outcome;
using cbtest::read_into;

namespace {

constexpr double kPi = 3.14159265358979323846;


Outcome read(const std::string& text) {
    Domain d(std::pmr::new_delete_resource());
    return read_into(d, text);
}

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// Byte offset where 1-based line starts, counting '\n' only (as the reader does).
long long line_start(const std::string& text, int line) {
    long long offset = 0;
    for (int l = 1; l < line; ++l) {
        std::size_t nl = text.find('\n', std::size_t(offset));
        if (nl == std::string::npos) return -1;
        offset = (long long)nl + 1;
    }
    return offset;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(Vec2 a, Vec2 b) { return same_bits(a.x, b.x) && same_bits(a.y, b.y); }

// Everything the reader and the validator produce, compared bit for bit (locations excepted:
// written text has its own lines).
void require_same_domain(const Domain& a, const Domain& b) {
    REQUIRE(a.grades.size() == b.grades.size());
    for (std::size_t k = 0; k < a.grades.size(); ++k) {
        CAPTURE(k);
        CHECK(a.grades[k].name == b.grades[k].name);
        CHECK(same_bits(a.grades[k].h, b.grades[k].h));
        CHECK(same_bits(a.grades[k].rate, b.grades[k].rate));
        CHECK(a.grades[k].feature == b.grades[k].feature);
        CHECK(a.grades[k].part == b.grades[k].part);
    }
    REQUIRE(a.layers.size() == b.layers.size());
    for (std::size_t k = 0; k < a.layers.size(); ++k) {
        CAPTURE(k);
        CHECK(a.layers[k].name == b.layers[k].name);
        CHECK(same_bits(a.layers[k].h1, b.layers[k].h1));
        CHECK(same_bits(a.layers[k].rate, b.layers[k].rate));
        CHECK(same_bits(a.layers[k].thickness, b.layers[k].thickness));
        CHECK(a.layers[k].loop == b.layers[k].loop);
    }
    REQUIRE(a.loops.size() == b.loops.size());
    for (std::size_t i = 0; i < a.loops.size(); ++i) {
        CAPTURE(i);
        CHECK(a.loops[i].name == b.loops[i].name);
        CHECK(a.loops[i].named == b.loops[i].named);
        REQUIRE(a.loops[i].points.size() == b.loops[i].points.size());
        for (std::size_t k = 0; k < a.loops[i].points.size(); ++k) {
            CAPTURE(k);
            CHECK(same_bits(a.loops[i].points[k], b.loops[i].points[k]));
            CHECK(a.loops[i].marked_corner[k] == b.loops[i].marked_corner[k]);
        }
    }
    REQUIRE(a.features.size() == b.features.size());
    for (std::size_t i = 0; i < a.features.size(); ++i) {
        CHECK(a.features[i].name == b.features[i].name);
        CHECK(a.features[i].named == b.features[i].named);
        REQUIRE(a.features[i].points.size() == b.features[i].points.size());
        for (std::size_t k = 0; k < a.features[i].points.size(); ++k)
            CHECK(same_bits(a.features[i].points[k], b.features[i].points[k]));
    }
    REQUIRE(a.metric.size() == b.metric.size());
    for (std::size_t i = 0; i < a.metric.size(); ++i) {
        CHECK(same_bits(a.metric[i].at, b.metric[i].at));
        CHECK(same_bits(a.metric[i].h1, b.metric[i].h1));
        CHECK(same_bits(a.metric[i].h2, b.metric[i].h2));
        CHECK(same_bits(a.metric[i].angle_deg, b.metric[i].angle_deg));
    }
    CHECK(same_bits(a.w1, b.w1));
    CHECK(same_bits(a.w2, b.w2));
    CHECK(same_bits(a.target_size, b.target_size));
    CHECK(same_bits(a.area, b.area));
    REQUIRE(a.corners.size() == b.corners.size());
    for (std::size_t i = 0; i < a.corners.size(); ++i) {
        CHECK(a.corners[i].loop == b.corners[i].loop);
        CHECK(a.corners[i].vertex == b.corners[i].vertex);
        CHECK(a.corners[i].n == b.corners[i].n);
        CHECK(a.corners[i].added == b.corners[i].added);
        CHECK(same_bits(a.corners[i].angle, b.corners[i].angle));
    }
}

// parse -> validate -> write -> parse -> validate gives the same domain, and writing that again
// gives the same text (the writer is a fixed point after one pass).
void check_round_trip(const std::string& text) {
    Domain a(std::pmr::new_delete_resource());
    Outcome ra = read_into(a, text);
    INFO(ra.message);
    REQUIRE(ra.ok);
    std::pmr::string written(std::pmr::new_delete_resource());
    crossblock::write_cbg(a, written);
    Domain b(std::pmr::new_delete_resource());
    Outcome rb = read_into(b, std::string(written));
    INFO(written);
    INFO(rb.message);
    REQUIRE(rb.ok);
    CHECK(b.size > 0);  // the target size is written out explicitly
    require_same_domain(a, b);
    std::pmr::string again(std::pmr::new_delete_resource());
    crossblock::write_cbg(b, again);
    CHECK(again == written);
}

// --- the table of bad inputs ---

struct BadInput {
    const char* name;
    std::string text;
    Status status;
    int line, column;
    const char* says;  // a phrase of the message: the check that fired is the one meant
};

const std::string kHead = "crossblock 1\n";

std::vector<BadInput> bad_inputs() {
    const Status P = Status::parse, G = Status::geometry, L = Status::limit;
    std::vector<BadInput> t = {
        // header
        {"empty input", "", P, 1, 1, "empty input"},
        {"only comments", "# nothing here\n\n", P, 3, 1, "empty input"},
        {"missing header", "size 1\nrect 0 0 1 1\n", P, 1, 1, "expected 'crossblock 1'"},
        {"other header", "crossblok 1\nrect 0 0 1 1\n", P, 1, 1, "expected 'crossblock 1'"},
        {"other header after comments", "# a\n\n   # b\ncrossbloc 1\n", P, 4, 1, "expected 'crossblock 1'"},
        {"version 2", "crossblock 2\nrect 0 0 1 1\n", P, 1, 12, "version 2 is not supported"},
        {"version 0", "crossblock 0\n", P, 1, 12, "version 0 is not supported"},
        {"version -1", "crossblock -1\n", P, 1, 12, "version -1 is not supported"},
        {"version missing", "crossblock\nrect 0 0 1 1\n", P, 1, 11, "expected the format version"},
        {"version 1.0", "crossblock 1.0\n", P, 1, 12, "found '1.0'"},
        {"header extra token", "crossblock 1 x\n", P, 1, 14, "unexpected 'x'"},
        {"header twice", kHead + "crossblock 1\n", P, 2, 1, "may only be the first"},
        // keywords
        {"unknown keyword", kHead + "rect 0 0 1 1\npoint 1 1\n", P, 3, 1, "unknown keyword 'point'"},
        {"keywords are case sensitive", kHead + "Rect 0 0 1 1\n", P, 2, 1, "unknown keyword 'Rect'"},
        {"unknown keyword inside a loop", kHead + "loop\n  q 0 0\n", P, 3, 3, "unknown keyword 'q'"},
        // numbers: "rect 0 0 " puts the third number at column 10
        {"bad number", kHead + "rect 0 0 one 1\n", P, 2, 10, "found 'one'"},
        {"nan", kHead + "size nan\nrect 0 0 1 1\n", P, 2, 6, "finite"},
        {"inf", kHead + "rect 0 0 inf 1\n", P, 2, 10, "finite"},
        {"-infinity", kHead + "rect -infinity 0 1 1\n", P, 2, 6, "finite"},
        {"1e999 overflows", kHead + "rect 0 0 1e999 1\n", P, 2, 10, "out of the range"},
        {"+-1", kHead + "rect 0 0 +-1 1\n", P, 2, 10, "found '+-1'"},
        {"++1", kHead + "rect 0 0 ++1 1\n", P, 2, 10, "found '++1'"},
        {"lone sign", kHead + "rect 0 0 + 1\n", P, 2, 10, "found '+'"},
        {"number with trailing junk", kHead + "rect 0 0 1.5x 1\n", P, 2, 10, "found '1.5x'"},
        {"decimal comma", kHead + "size 0,5\n", P, 2, 6, "found '0,5'"},
        {"hex number", kHead + "size 0x10\n", P, 2, 6, "found '0x10'"},
        {"missing coordinate", kHead + "loop\n  p 0\n", P, 3, 6, "expected y"},
        {"missing both coordinates", kHead + "loop\n\tp\n", P, 3, 3, "expected x"},
        {"extra token", kHead + "loop\n  p 0 0 7\nend\n", P, 3, 9, "unexpected '7'"},
        {"comment glued to a number ends it", kHead + "loop\n  p 0#1\n", P, 3, 6, "expected y"},
        // blocks
        {"end without block", kHead + "rect 0 0 1 1\nend\n", P, 3, 1, "'end' without"},
        {"end with a token", kHead + "loop\np 0 0\np 1 0\np 0 1\nend loop\n", P, 6, 5, "unexpected 'loop' after 'end'"},
        {"loop with a token", kHead + "loop 3\n", P, 2, 6, "unexpected '3' after 'loop'"},
        {"unclosed loop at EOF", kHead + "size 1\nloop\n  p 0 0\n  p 1 0\n  p 0 1\n", P, 3, 1, "loop is never closed"},
        {"unclosed loop, no final newline", kHead + "  loop\n  p 0 0\n  p 1 0\n  p 0 1", P, 2, 3, "loop is never closed"},
        {"unclosed feature at EOF", kHead + "rect 0 0 1 1\nfeature\n p 0.5 0.5\n p 0.6 0.6\n# bye\n", P, 3, 1, "feature is never closed"},
        {"nested loop", kHead + "loop\n  p 0 0\n  loop\n", P, 4, 3, "'loop' inside the loop started at line 2"},
        {"feature inside loop", kHead + "loop\n  p 0 0\n  feature\n", P, 4, 3, "'feature' inside the loop"},
        {"loop inside feature", kHead + "rect 0 0 2 2\nfeature\n  p 1 1\nloop\n", P, 5, 1, "'loop' inside the feature started at line 3"},
        {"rect inside loop", kHead + "loop\n  p 0 0\nrect 0 0 1 1\n", P, 4, 1, "'rect' inside the loop"},
        {"size inside loop", kHead + "loop\n  p 0 0\n  size 1\n", P, 4, 3, "'size' inside the loop"},
        {"'c' in feature", kHead + "rect 0 0 2 2\nfeature\n  p 1 1\n  c 1.5 1\nend\n", P, 5, 3, "'c' marks a corner"},
        {"'p' outside block", kHead + "p 0 0\n", P, 2, 1, "'p' outside"},
        {"'c' outside block", kHead + "rect 0 0 1 1\n c 0 0\n", P, 3, 2, "'c' outside"},
        // values
        {"size 0", kHead + "size 0\nrect 0 0 1 1\n", G, 2, 6, "the size must be > 0"},
        {"size -1", kHead + "size -1\nrect 0 0 1 1\n", G, 2, 6, "the size must be > 0"},
        {"size -0", kHead + "size  -0\n", G, 2, 7, "the size must be > 0"},
        {"size twice", kHead + "size 1\nrect 0 0 1 1\nsize 2\n", P, 4, 1, "first at line 2"},
        {"size without value", kHead + "size\n", P, 2, 5, "expected the size"},
        {"size with two values", kHead + "size 1 2\n", P, 2, 8, "unexpected '2'"},
        {"weights negative", kHead + "weights -1 50\n", G, 2, 9, "w1 must be >= 0"},
        {"second weight negative", kHead + "weights 50 -0.5\n", G, 2, 12, "w2 must be >= 0"},
        {"weights twice", kHead + "weights 1 1\nweights 2 2\n", P, 3, 1, "weights given twice"},
        {"weights with one value", kHead + "weights 1\n", P, 2, 10, "expected w2"},
        {"circle radius 0", kHead + "circle 0 0 0\n", G, 2, 12, "the radius must be > 0"},
        {"circle negative radius", kHead + "circle 0 0 -1\n", G, 2, 12, "the radius must be > 0"},
        {"circle with 2 points", kHead + "circle 0 0 1 2\n", G, 2, 14, "at least 3 points"},
        {"circle with 0 points", kHead + "circle 0 0 1 0\n", G, 2, 14, "at least 3 points"},
        {"circle with 3.5 points", kHead + "circle 0 0 1 3.5\n", P, 2, 14, "an integer"},
        {"circle without radius", kHead + "circle 0 0\n", P, 2, 11, "expected the radius"},
        {"circle beyond the double range", kHead + "circle 1e308 0 1e308\n", G, 2, 1, "beyond the range"},
        {"circle count above the limit", kHead + "circle 0 0 1 4000001\n", L, 2, 14, "over the limit of 4000000"},
        {"circle count overflows int64", kHead + "circle 0 0 1 99999999999999999999\n", L, 2, 14, "over the limit"},
        {"circle too fine for the vertex limit", kHead + "size 1e-7\ncircle 0 0 1\n", L, 3, 1, "over the limit of 4000000"},
        {"rect zero width", kHead + "rect 1 0 1 1\n", G, 2, 1, "zero width"},
        {"rect zero height", kHead + "  rect 0 1 2 1\n", G, 2, 3, "zero height"},
        {"metric h1 0", kHead + "rect 0 0 1 1\nmetric 0.5 0.5 0 0.1 0\n", G, 3, 16, "h1 must be > 0"},
        {"metric h1 negative", kHead + "rect 0 0 1 1\nmetric 0.5 0.5 -0.1 0.1 0\n", G, 3, 16, "h1 must be > 0"},
        {"metric h2 0", kHead + "rect 0 0 1 1\nmetric 0.5 0.5 0.1 0 0\n", G, 3, 20, "h2 must be > 0"},
        {"metric without angle", kHead + "rect 0 0 1 1\nmetric 0.5 0.5 0.1 0.1\n", P, 3, 23, "expected the angle"},
        {"metric size beyond 1e150", kHead + "rect 0 0 1 1\n metric 0.5 0.5 1e151 1 0\n", G, 3, 2, "magnitude at most 1e150"},
        {"metric position beyond 1e150", kHead + "rect 0 0 1 1\nmetric -2e150 0.5 1 1 0\n", G, 3, 1, "magnitude at most 1e150"},
        {"metric angle nan", kHead + "rect 0 0 1 1\nmetric 0.5 0.5 0.1 0.1 nan\n", P, 3, 24, "finite"},
        // bytes and lines
        {"line longer than 4096 bytes", kHead + "# " + std::string(4095, 'x') + "\nrect 0 0 1 1\n", L, 2, 4097, "longer than 4096"},
        {"long line of blanks", kHead + "rect 0 0 1 1" + std::string(5000, ' ') + "\n", L, 2, 4097, "longer than 4096"},
        {"NUL byte", kHead + "rect 0 0 1\0 1\n"s, P, 2, 11, "invalid byte 0x00"},
        {"escape byte", kHead + "rect 0 0 1 1\n\x1b\n", P, 3, 1, "invalid byte 0x1b"},
        {"DEL byte", kHead + "size 1\x7f\n", P, 2, 7, "invalid byte 0x7f"},
        {"form feed", kHead + "\fsize 1\n", P, 2, 1, "invalid byte 0x0c"},
        // shapes (validate_domain)
        {"no loop at all, only a size", kHead + "size 1\n", G, 3, 1, "no loop"},
        {"no loop, no final newline", kHead + "size 1", G, 2, 7, "no loop"},
        {"no loop, only a feature", kHead + "feature\n p 0 0\n p 1 1\nend\n", G, 6, 1, "no loop"},
        {"empty loop", kHead + "loop\nend\nrect 0 0 1 1\n", G, 2, 1, "has 0 vertices"},
        {"loop with 2 points", kHead + "loop\n  p 0 0\n  p 1 0\nend\n", G, 2, 1, "has 2 vertices"},
        {"duplicate consecutive vertices", kHead + "loop\n  p 0 0\n  p 1 0\n  p 1 0\n  p 0 1\nend\n", G, 5, 3, "repeats the one before it"},
        {"duplicate spelled differently", kHead + "loop\n  p 0 0\n  p 1 0\n  p 1.0 +0e5\n  p 0 1\nend\n", G, 5, 3, "repeats the one before it"},
        {"last vertex repeating first", kHead + "loop\n  p 0 0\n  p 1 0\n  p 0 1\n  p 0 0\nend\n", G, 6, 3, "repeats its first"},
        {"fewer than 3 distinct (a b a b)", kHead + "loop\n  p 0 0\n  p 1 1\n  p 0 0\n  p 1 1\nend\n", G, 2, 1, "fewer than 3 distinct"},
        {"collinear loop", kHead + "loop\n  p 0 0\n  p 1 1\n  p 3 3\nend\n", G, 2, 1, "zero area"},
        {"collinear loop far away", kHead + "loop\n  p 1e6 1e6\n  p 3e6 1e6\n  p 2e6 1e6\nend\n", G, 2, 1, "zero area"},
        // segments 3-4 and 5-6 of (0,0) (1,1) (1,0) (0,1) cross; the later starts at line 5
        {"self-intersecting bow-tie", kHead + "loop\n  p 0 0\n  p 1 1\n  p 1 0\n  p 0 1\nend\n", G, 5, 3, "crosses its segment from line 3"},
        // (2,0) -> (1,0) runs back along (0,0) -> (2,0): the folding segment starts at line 4
        {"loop folding back on itself", kHead + "loop\n  p 0 0\n  p 2 0\n  p 1 0\n  p 1 1\nend\n", G, 4, 3, "overlaps its segment from line 3"},
        {"loop touching itself", kHead + "loop\n  p 0 0\n  p 4 0\n  p 4 4\n  p 2 0\n  p 0 4\nend\n", G, 6, 3, "touches its segment from line 3"},
        {"huge coordinate", kHead + "loop\n  p 0 0\n  p 1e200 0\n  p 0 1\nend\n", G, 4, 3, "exceeds 1e150"},
        // No size given: the circle's box made the default size overflow (fuzz_pipeline, CI).
        {"circle too large for a default size", kHead + "circle 0 0 1e308\nrect -1 -1 1 1\n", G, 2, 1, "exceeds 1e150"},
        {"two crossing loops", kHead + "rect 0 0 2 2\nrect 1 1 3 3\n", G, 3, 1, "loops cross"},
        // the triangle's first segment, from (0,0) at line 4, shares the square's corner
        {"touching loops sharing a vertex", kHead + "rect 0 0 4 4\nloop\n  p 0 0\n  p 1 1\n  p 1 2\nend\n", G, 4, 3, "loops touch"},
        // (2,0) lies on the square's bottom edge; the triangle's closing segment from line 6 ends there
        {"touching loops, vertex on an edge", kHead + "rect 0 0 4 4\nloop\n  p 2 0\n  p 3 1\n  p 1 1\nend\n", G, 6, 3, "loops touch"},
        {"hole outside outer (in the notch of an L)", kHead + "loop\n p 0 0\n p 2 0\n p 2 1\n p 1 1\n p 1 2\n p 0 2\nend\nrect 1.2 1.2 1.8 1.8\n", G, 10, 1, "lies outside the outer loop (the loop at line 2)"},
        {"two disjoint loops", kHead + "rect 0 0 1 1\nrect 3 0 5 2\n", G, 2, 1, "the loop at line 2 lies outside the outer loop (the loop at line 3)"},
        {"nested holes", kHead + "rect 0 0 10 10\nrect 1 1 9 9\nrect 2 2 3 3\n", G, 4, 1, "inside the hole the loop at line 3"},
        {"nested holes, inner first", kHead + "rect 0 0 10 10\nrect 2 2 3 3\nrect 1 1 9 9\n", G, 3, 1, "inside the hole the loop at line 4"},
        {"feature crossing boundary", kHead + "rect 0 0 4 4\nfeature\n  p 1 1\n  p 5 1\nend\n", G, 4, 3, "crosses the boundary segment from line 2"},
        {"feature crossing a hole", kHead + "rect 0 0 4 4\nrect 1 1 3 3\nfeature\n  p 0.5 2\n  p 2 2\nend\n", G, 5, 3, "crosses the boundary segment from line 3"},
        {"feature in a hole", kHead + "rect 0 0 4 4\nrect 1 1 3 3\nfeature\n  p 1.5 1.5\n  p 2.5 2.5\nend\n", G, 4, 1, "feature lies outside the domain"},
        {"feature outside", kHead + "rect 0 0 4 4\nfeature\n  p 5 5\n  p 6 6\nend\n", G, 3, 1, "feature lies outside the domain"},
        {"feature from the boundary outwards", kHead + "rect 0 0 4 4\nfeature\n  p 2 0\n  p 2 -1\nend\n", G, 3, 1, "feature lies outside the domain"},
        // the segment from (1,1) at line 4 ends at (2,0), on the boundary but not an end of the feature
        {"feature touching boundary at an interior vertex", kHead + "rect 0 0 4 4\nfeature\n  p 1 1\n  p 2 0\n  p 3 1\nend\n", G, 4, 3, "other than at an end of the feature"},
        {"feature along the boundary", kHead + "rect 0 0 4 4\nfeature\n  p 1 0\n  p 3 0\nend\n", G, 4, 3, "other than at an end of the feature"},
        {"features crossing each other", kHead + "rect 0 0 4 4\nfeature\n  p 1 1\n  p 3 3\nend\nfeature\n  p 1 3\n  p 3 1\nend\n", G, 8, 3, "crosses the feature segment from line 4"},
        {"feature folding back", kHead + "rect 0 0 4 4\nfeature\n  p 1 1\n  p 2 2\n  p 1.5 1.5\nend\n", G, 5, 3, "overlaps the feature segment from line 4"},
        {"feature with 1 point", kHead + "rect 0 0 4 4\nfeature\n  p 1 1\nend\n", G, 3, 1, "at least 2 points, found 1"},
        {"feature with repeated point", kHead + "rect 0 0 4 4\nfeature\n  p 1 1\n  p 2 2\n  p 2 2\nend\n", G, 6, 3, "feature vertex at line 6 repeats"},
        // names (issue 16): "rect 0 0 1 1 " and "circle 0 0 1 " put a name at column 14
        {"name starting with '-'", kHead + "loop -wall\n", P, 2, 6, "unexpected '-wall' after 'loop' (a name starts with a letter or '_')"},
        {"rect name that is a number", kHead + "rect 0 0 1 1 2\n", P, 2, 14, "unexpected '2' after 'rect x0 y0 x1 y1'"},
        {"name with a '$'", kHead + "rect 0 0 1 1 wall$\n", P, 2, 14, "'wall$' is not a name: a name holds only letters, digits"},
        {"feature name with a comma", kHead + "rect 0 0 4 4\nfeature cut,1\n", P, 3, 9, "'cut,1' is not a name"},
        {"name with a byte beyond ASCII", kHead + "loop w\xc3\xa9\n", P, 2, 6, "is not a name"},
        {"name inf", kHead + "rect 0 0 1 1 inf\n", P, 2, 14, "'inf' is not a name: a name is never a number"},
        {"name NaN", kHead + "loop NaN\n", P, 2, 6, "never a number"},
        {"circle named Infinity", kHead + "circle 0 0 1 Infinity\n", P, 2, 14, "never a number"},
        {"circle named inf after its count", kHead + "circle 0 0 1 8 INF\n", P, 2, 16, "never a number"},
        {"reserved name loop_3", kHead + "rect 0 0 4 4\nfeature loop_3\n", P, 3, 9, "names of the parts without one"},
        {"reserved name feature_0", kHead + "rect 0 0 1 1 feature_0\n", P, 2, 14, "names of the parts without one"},
        {"reserved name with leading zeros", kHead + "loop loop_007\n", P, 2, 6, "names of the parts without one"},
        {"name given twice", kHead + "rect 0 0 4 4 wall\nrect 1 1 2 2 wall\n", P, 3, 14, "the name 'wall' is already given at line 2, column 14"},
        {"loop and feature of one name", kHead + "loop wall\n p 0 0\n p 4 0\n p 0 4\nend\nfeature wall\n", P, 7, 9, "already given at line 2, column 6"},
        {"circle and rect of one name", kHead + "circle 0 0 9 32 hull\n  rect -1 -1 1 1   hull\n", P, 3, 20, "already given at line 2, column 17"},
        {"token after a loop's name", kHead + "loop wall x\n", P, 2, 11, "unexpected 'x' after 'loop name'"},
        {"token after a feature's name", kHead + "rect 0 0 4 4\nfeature cut 1\n", P, 3, 13, "unexpected '1' after 'feature name'"},
        {"circle count after its name", kHead + "circle 0 0 1 wall 8\n", P, 2, 19, "unexpected '8' after 'circle x y r [points] [name]'"},
        {"circle with two names", kHead + "circle 0 0 1 8 a b\n", P, 2, 18, "unexpected 'b' after 'circle x y r [points] [name]'"},
        {"rect with two names", kHead + "rect 0 0 1 1 a b\n", P, 2, 16, "unexpected 'b' after 'rect x0 y0 x1 y1 [name]'"},
        // grades (issue 16): "grade " puts the name at column 7, "grade loop_0 " H at 14, "... 0.1 " G at 18
        {"grade naming no part", kHead + "rect 0 0 1 1\ngrade wal 0.1 1.2\n", G, 3, 7, "grade 0 names 'wal', which is no loop or feature"},
        {"grade before the part, misspelt", kHead + "grade wal 0.1 1.2\nrect 0 0 1 1 wall\n", G, 2, 7, "names 'wal'"},
        {"grade on a default name a named part lacks", kHead + "rect 0 0 1 1 wall\ngrade loop_0 0.1 1.2\n", G, 3, 7, "names 'loop_0'"},
        {"grade on loop_1 without a hole", kHead + "rect 0 0 1 1\ngrade loop_0 0.1 1.2\ngrade loop_1 0.1 1.2\n", G, 4, 7, "grade 1 names 'loop_1'"},
        {"grade h 0", kHead + "rect 0 0 1 1\ngrade loop_0 0 1.2\n", G, 3, 14, "the grade's size h must be > 0"},
        {"grade h negative", kHead + "rect 0 0 1 1\ngrade loop_0 -0.1 1.2\n", G, 3, 14, "the grade's size h must be > 0"},
        {"grade h inf", kHead + "rect 0 0 1 1\ngrade loop_0 inf 1.2\n", P, 3, 14, "finite"},
        {"grade rate below 1", kHead + "rect 0 0 1 1\ngrade loop_0 0.1 0.99\n", G, 3, 18, "rate g must be >= 1, found 0.99"},
        {"grade rate nan", kHead + "rect 0 0 1 1\ngrade loop_0 0.1 nan\n", P, 3, 18, "finite"},
        {"grade rate missing", kHead + "rect 0 0 1 1\ngrade loop_0 0.1\n", P, 3, 17, "expected the grade's rate g"},
        {"grade without a name", kHead + "rect 0 0 1 1\ngrade\n", P, 3, 6, "expected the name of a loop or feature after 'grade'"},
        {"grade on a number", kHead + "rect 0 0 1 1\ngrade 3 0.1 1.2\n", P, 3, 7, "expected the name of a loop or feature, found '3'"},
        {"grade with a token after it", kHead + "rect 0 0 1 1\ngrade loop_0 0.1 1.2 x\n", P, 3, 22, "unexpected 'x' after 'grade name h g'"},
        {"grade inside a loop", kHead + "loop\n  p 0 0\n  grade loop_0 1 1\n", P, 4, 3, "'grade' inside the loop"},
    };
    return t;
}

}  // namespace

TEST_CASE("bad format v1 input is refused with its status, line, column and a file:line:col message") {
    const std::vector<BadInput> table = bad_inputs();
    CHECK(table.size() >= 35);
    for (const BadInput& row : table) {
        INFO("row: ", std::string(row.name));
        INFO("text: ", row.text.size() > 300 ? row.text.substr(0, 300) + "..." : row.text);
        Outcome r = read(row.text);
        INFO("message: ", r.message);
        if (r.ok) {
            FAIL_CHECK("accepted");  // and go on: one table run shows every wrong row
            continue;
        }
        CHECK(r.status == row.status);
        CHECK(r.where.line == row.line);
        CHECK(r.where.column == row.column);
        // The offset is the same place counted in bytes from the start.
        CHECK(r.where.offset == line_start(row.text, row.line) + row.column - 1);
        std::string prefix = "t.cbg:" + std::to_string(row.line) + ":" + std::to_string(row.column) + ": error: ";
        CHECK(r.message.compare(0, prefix.size(), prefix) == 0);
        CHECK(r.message.find(row.says) != std::string::npos);
        // One line of text: the message quotes bad bytes escaped, never raw.
        for (char ch : r.message) CHECK(static_cast<unsigned char>(ch) >= 0x20);
    }
}

TEST_CASE("with CRLF line endings every bad input is refused at the same line and column") {
    for (const BadInput& row : bad_inputs()) {
        std::string text;
        for (char ch : row.text) text += ch == '\n' ? "\r\n" : std::string(1, ch);
        INFO("row: ", std::string(row.name));
        Outcome r = read(text);
        INFO("message: ", r.message);
        if (r.ok) {
            FAIL_CHECK("accepted");
            continue;
        }
        CHECK(r.status == row.status);
        CHECK(r.where.line == row.line);
        CHECK(r.where.column == row.column);
        CHECK(r.where.offset == line_start(text, row.line) + row.column - 1);
    }
}

TEST_CASE("the table's rows are distinct inputs") {
    std::vector<BadInput> table = bad_inputs();
    for (std::size_t i = 0; i < table.size(); ++i)
        for (std::size_t j = i + 1; j < table.size(); ++j) {
            INFO(std::string(table[i].name), " / ", std::string(table[j].name));
            CHECK(table[i].text != table[j].text);
        }
}

TEST_CASE("a message quotes a bad token safely and shortly") {
    // A 200-byte token with a high byte: the message stays one bounded line.
    std::string token = "\xff" + std::string(200, 'z');
    Outcome r = read(kHead + "size " + token + "\n");
    REQUIRE_FALSE(r.ok);
    CHECK(r.status == Status::parse);
    CHECK(r.message.find("\\xff") != std::string::npos);
    CHECK(r.message.find("...") != std::string::npos);
    CHECK(r.message.size() < 200);
}

TEST_CASE("a message without a name says 'geometry'") {
    Domain d(std::pmr::new_delete_resource());
    const std::string text = "crossblock 2\n";
    try {
        crossblock::parse_cbg(d, text.data(), text.size());
        FAIL("accepted version 2");
    } catch (const Failure& f) {
        CHECK(std::string(f.message()).rfind("geometry:1:12: error: ", 0) == 0);
    }
}

TEST_CASE("lines of exactly the limit are accepted, with LF or CRLF endings") {
    // The limit counts bytes without the newline; the '\r' of CRLF belongs to the newline.
    std::string line(crossblock::kMaxLineLength, ' ');
    line.replace(0, 12, "rect 0 0 1 1");
    for (const char* eol : {"\n", "\r\n"}) {
        CAPTURE(eol);
        Outcome r = read("crossblock 1" + std::string(eol) + line + eol);
        INFO(r.message);
        CHECK(r.ok);
        Outcome longer = read("crossblock 1" + std::string(eol) + line + " " + eol);
        CHECK(longer.status == Status::limit);
        CHECK(longer.where.line == 2);
        CHECK(longer.where.column == crossblock::kMaxLineLength + 1);
    }
}

TEST_CASE("control bytes are allowed inside comments only") {
    Outcome r = read(kHead + "rect 0 0 1 1 # \0 \x1b \x7f are fine here\n"s);
    INFO(r.message);
    CHECK(r.ok);
}

// --- good input ---

struct Example {
    const char* file;
    std::size_t loops, features, metric;
    std::vector<int32_t> corner_n;  // sorted n_c of all corners
    int32_t added;                  // pi corners given to smooth holes
    double area;                    // 0: checked separately
};

TEST_CASE("the example geometries parse and validate with their expected loops and corners") {
    const double h = 0.05;
    // Circle point counts follow from the size: ceil(2 pi r / h), at least 32.
    const double hole_n = std::ceil(2 * kPi * 0.4 / h);  // 51
    const double disk_n = std::ceil(2 * kPi * 1 / 0.1);  // 63
    const std::vector<Example> examples = {
        {"square.cbg", 1, 0, 0, {1, 1, 1, 1}, 0, 1.0},
        {"lshape.cbg", 1, 0, 0, {1, 1, 1, 1, 1, 3}, 0, 3.0},
        {"square_hole.cbg", 2, 0, 0, {1, 1, 1, 1, 2}, 1,
         4.0 - 0.5 * hole_n * 0.4 * 0.4 * std::sin(2 * kPi / hole_n)},
        {"disk.cbg", 1, 0, 0, {}, 0, 0.5 * disk_n * std::sin(2 * kPi / disk_n)},
        {"naca0012.cbg", 2, 0, 0, {1, 1, 1, 1, 4}, 0, 0},
        {"feature.cbg", 1, 1, 2, {1, 1, 1, 1}, 0, 3.0},
    };
    for (const Example& e : examples) {
        CAPTURE(e.file);
        std::string text = read_file("examples/geometries/"s + e.file);
        REQUIRE_FALSE(text.empty());
        Domain d(std::pmr::new_delete_resource());
        Outcome r = read_into(d, text);
        INFO(r.message);
        REQUIRE(r.ok);
        CHECK(d.validated);
        CHECK(d.loops.size() == e.loops);
        CHECK(d.features.size() == e.features);
        CHECK(d.metric.size() == e.metric);
        std::vector<int32_t> n;
        int32_t added = 0;
        for (const auto& c : d.corners) {
            n.push_back(c.n);
            added += c.added ? 1 : 0;
            // n_c = round(angle / 90 degrees), Eq. 10
            CHECK(c.n == int32_t(std::lround(c.angle / (kPi / 2))));
        }
        std::sort(n.begin(), n.end());
        CHECK(n == e.corner_n);
        CHECK(added == e.added);
        if (e.area > 0) CHECK(d.area == doctest::Approx(e.area).epsilon(1e-12));
    }

    // Details that a count does not show.
    {
        Domain d(std::pmr::new_delete_resource());
        REQUIRE(read_into(d, read_file("examples/geometries/square_hole.cbg")).ok);
        CHECK(d.loops[1].points.size() == std::size_t(hole_n));
        // The added corner is a pi corner on the hole, whatever its geometric angle.
        for (const auto& c : d.corners)
            if (c.added) {
                CHECK(c.loop == 1);
                CHECK(c.n == 2);
                CHECK(c.angle > kPi);  // the domain side of a convex hole
            }
    }
    {
        Domain d(std::pmr::new_delete_resource());
        REQUIRE(read_into(d, read_file("examples/geometries/lshape.cbg")).ok);
        int re_entrant = 0;
        for (const auto& c : d.corners)
            if (c.n == 3) {
                ++re_entrant;
                Vec2 p = d.loops[std::size_t(c.loop)].points[std::size_t(c.vertex)];
                CHECK(p.x == 1);
                CHECK(p.y == 1);
                CHECK(c.angle == doctest::Approx(1.5 * kPi).epsilon(1e-14));
            }
        CHECK(re_entrant == 1);
    }
    {
        Domain d(std::pmr::new_delete_resource());
        REQUIRE(read_into(d, read_file("examples/geometries/disk.cbg")).ok);
        CHECK(d.loops[0].points.size() == std::size_t(disk_n));
        CHECK(d.target_size == 0.1);
        for (Vec2 p : d.loops[0].points) CHECK(std::hypot(p.x, p.y) == doctest::Approx(1).epsilon(1e-15));
    }
    {
        // The aerofoil: every point of the file is there, the trailing edge 'c' is its only corner,
        // with the domain's angle there nearly 360 degrees (the 0012's edge is about 16 degrees).
        std::string text = read_file("examples/geometries/naca0012.cbg");
        std::size_t points = 0;
        std::istringstream lines(text);
        for (std::string l; std::getline(lines, l);) {
            std::size_t k = l.find_first_not_of(" \t");
            if (k != std::string::npos && (l[k] == 'p' || l[k] == 'c') && l[k + 1] == ' ') ++points;
        }
        Domain d(std::pmr::new_delete_resource());
        REQUIRE(read_into(d, text).ok);
        CHECK(d.loops[1].points.size() == points);
        int on_aerofoil = 0;
        for (const auto& c : d.corners)
            if (c.loop == 1) {
                ++on_aerofoil;
                Vec2 p = d.loops[1].points[std::size_t(c.vertex)];
                CHECK(p.x == 1);
                CHECK(p.y == 0);
                CHECK(d.loops[1].marked_corner[std::size_t(c.vertex)] == 1);
                CHECK(c.angle * 180 / kPi > 340);
                CHECK(c.angle * 180 / kPi < 348);
            }
        CHECK(on_aerofoil == 1);
        // The box minus the section, whose area is about 0.685 * thickness * chord = 0.082.
        CHECK(15 - d.area > 0.080);
        CHECK(15 - d.area < 0.083);
    }
}

TEST_CASE("every example on disk parses, validates and round-trips") {
    int seen = 0;
    for (const auto& entry : std::filesystem::directory_iterator("examples/geometries")) {
        if (entry.path().extension() != ".cbg") continue;
        CAPTURE(entry.path().string());
        ++seen;
        check_round_trip(read_file(entry.path().string()));
    }
    CHECK(seen >= 6);
}

TEST_CASE("CRLF, tabs, comments everywhere, '+' signs and other spellings read the same") {
    const std::string plain =
        "crossblock 1\nsize 0.25\nweights 10 20\nloop\np 0 0\np 4 0\nc 4 2\np 0 2\nend\n"
        "loop\np 1 0.5\np 1 1.5\np 2 1.5\np 2 0.5\nend\n"
        "feature\np 2.5 0.5\np 3.5 1.5\nend\nmetric 3 1 0.1 0.2 30\n";
    const std::string fancy =
        "# leading comment\r\n\r\n"
        "\tcrossblock   +1 # header with a comment\r\n"
        "size\t2.5e-1\r\n"
        "  # a comment line\r\n"
        "weights +10 20.000# glued comment\r\n"
        "loop#the outer\r\n"
        "\tp +0 0.0\r\n"
        "\tp 4. -0e0\r\n"
        "   # between points\r\n"
        "\tc 4 +2\r\n"
        "\t\tp 0 2 \t \r\n"
        "end # done\r\n"
        "loop\r\np 1 .5\r\np 1 1.5\r\np 2 1.5\r\np 2 0.5\r\nend\r\n"
        "feature\r\n  p 2.5 0.5 # first\r\n  p 3.5 1.5\r\nend\r\n"
        "metric 3 1 1e-1 0.2 +30 \r\n"
        "# trailing comment without newline";
    Domain a(std::pmr::new_delete_resource()), b(std::pmr::new_delete_resource());
    Outcome ra = read_into(a, plain), rb = read_into(b, fancy);
    INFO(ra.message, " | ", rb.message);
    REQUIRE(ra.ok);
    REQUIRE(rb.ok);
    CHECK(a.size == 0.25);
    CHECK(b.size == 0.25);
    CHECK(b.w1 == 10);
    CHECK(b.w2 == 20);
    // "-0e0" is negative zero: equal to 0 for the geometry; compare values, not bits, there.
    REQUIRE(a.loops.size() == b.loops.size());
    for (std::size_t i = 0; i < a.loops.size(); ++i) {
        REQUIRE(a.loops[i].points.size() == b.loops[i].points.size());
        for (std::size_t k = 0; k < a.loops[i].points.size(); ++k) {
            CHECK(a.loops[i].points[k] == b.loops[i].points[k]);
            CHECK(a.loops[i].marked_corner[k] == b.loops[i].marked_corner[k]);
        }
    }
    REQUIRE(b.features.size() == 1);
    CHECK(b.features[0].points[1] == Vec2{3.5, 1.5});
    REQUIRE(b.metric.size() == 1);
    CHECK(b.metric[0].h1 == 0.1);
    CHECK(b.metric[0].angle_deg == 30);
    CHECK(a.area == b.area);
    CHECK(a.corners.size() == b.corners.size());
    // Locations count lines by '\n' and columns in bytes, tabs as one.
    CHECK(b.loops[0].start.line == 7);
    CHECK(b.size_where.line == 4);
    CHECK(b.size_where.column == 1);
    CHECK(b.features[0].where[0].line == 21);
    CHECK(b.features[0].where[0].column == 3);
}

TEST_CASE("orientation is normalised: outer first and counter-clockwise, holes clockwise") {
    // The hole comes first and counter-clockwise, the outer loop later and clockwise, with a 'c'.
    const std::string text =
        "crossblock 1\n"         // 1
        "loop\n"                 // 2
        "  p 1 1\n"              // 3
        "  p 2 1\n"              // 4
        "  p 2 2\n"              // 5
        "  p 1 2\n"              // 6
        "end\n"                  // 7
        "loop\n"                 // 8
        "  p 0 0\n"              // 9
        "  c 0 4\n"              // 10
        "  p 4 4\n"              // 11
        "  p 4 0\n"              // 12
        "end\n";
    Domain d(std::pmr::new_delete_resource());
    Outcome r = read_into(d, text);
    INFO(r.message);
    REQUIRE(r.ok);
    REQUIRE(d.loops.size() == 2);
    const auto outer = std::vector<Vec2>(d.loops[0].points.begin(), d.loops[0].points.end());
    const auto hole = std::vector<Vec2>(d.loops[1].points.begin(), d.loops[1].points.end());
    CHECK(cbtest::shoelace2_ld(outer) == 32);   // +2 * 16: counter-clockwise
    CHECK(cbtest::shoelace2_ld(hole) == -2);    // -2 * 1: clockwise
    CHECK(d.area == 15);
    CHECK(d.loops[0].start.line == 8);
    CHECK(d.loops[1].start.line == 2);
    // Marks and locations travel with their points when a loop is turned round.
    const Vec2 expect_outer[4] = {{0, 0}, {0, 4}, {4, 4}, {4, 0}};
    for (std::size_t k = 0; k < 4; ++k) {
        Vec2 p = d.loops[0].points[k];
        int32_t line = d.loops[0].where[k].line;
        REQUIRE(line >= 9);
        REQUIRE(line <= 12);
        CHECK(p == expect_outer[line - 9]);
        CHECK(int(d.loops[0].marked_corner[k]) == (line == 10 ? 1 : 0));
    }
    for (std::size_t k = 0; k < 4; ++k) {
        int32_t line = d.loops[1].where[k].line;
        const Vec2 expect_hole[4] = {{1, 1}, {2, 1}, {2, 2}, {1, 2}};
        REQUIRE(line >= 3);
        REQUIRE(line <= 6);
        CHECK(d.loops[1].points[k] == expect_hole[line - 3]);
    }
    // A hole's square corners are re-entrant seen from the domain: 270 degrees, n_c = 3.
    int outer_n1 = 0, hole_n3 = 0;
    for (const auto& c : d.corners) {
        if (c.loop == 0 && c.n == 1) ++outer_n1;
        if (c.loop == 1 && c.n == 3) ++hole_n3;
    }
    CHECK(outer_n1 == 4);
    CHECK(hole_n3 == 4);
    CHECK(d.corners.size() == 8);
}

namespace {

std::string loop_text(const std::vector<Vec2>& points, const std::vector<int>& marked = {}) {
    std::string t = kHead + "loop\n";
    for (std::size_t i = 0; i < points.size(); ++i) {
        bool c = std::find(marked.begin(), marked.end(), int(i)) != marked.end();
        t += c ? "  c " : "  p ";
        cbtest::put_number(t, points[i].x);
        t += ' ';
        cbtest::put_number(t, points[i].y);
        t += '\n';
    }
    return t + "end\n";
}

// A "house": a 2 x 1 box with a roof whose apex turns by apex_turn_deg; the eaves then turn by
// 90 - apex_turn_deg / 2 each.
std::vector<Vec2> house(double apex_turn_deg) {
    double rise = std::tan(apex_turn_deg / 2 * kPi / 180);
    return {{0, 0}, {2, 0}, {2, 1}, {1, 1 + rise}, {0, 1}};
}

struct Found {
    bool corner = false;
    int32_t n = -1;
    double angle = 0;
    bool added = false;
};

Found corner_at(const Domain& d, Vec2 p) {
    Found f;
    for (const auto& c : d.corners)
        if (d.loops[std::size_t(c.loop)].points[std::size_t(c.vertex)] == p) {
            f.corner = true;
            f.n = c.n;
            f.angle = c.angle;
            f.added = c.added;
        }
    return f;
}

}  // namespace

TEST_CASE("corners: n_c is the interior angle in quarter turns, 'c' forces a corner") {
    SUBCASE("90 degrees: n_c = 1, 270 degrees: n_c = 3") {
        Domain d(std::pmr::new_delete_resource());
        REQUIRE(read_into(d, loop_text({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}})).ok);
        CHECK(corner_at(d, {0, 0}).n == 1);
        CHECK(corner_at(d, {1, 1}).n == 3);
        CHECK(corner_at(d, {1, 1}).angle == doctest::Approx(1.5 * kPi).epsilon(1e-15));
    }
    SUBCASE("a 10 degree turn is no corner unless marked, and then n_c = 2") {
        Domain d(std::pmr::new_delete_resource());
        REQUIRE(read_into(d, loop_text(house(10))).ok);
        CHECK_FALSE(corner_at(d, {1, 1 + std::tan(5 * kPi / 180)}).corner);
        // The eaves turn by 85 degrees: interior 95, n_c = 1.
        CHECK(corner_at(d, {2, 1}).n == 1);
        CHECK(corner_at(d, {2, 1}).angle * 180 / kPi == doctest::Approx(95).epsilon(1e-12));
        CHECK(d.corners.size() == 4);

        Domain m(std::pmr::new_delete_resource());
        REQUIRE(read_into(m, loop_text(house(10), {3})).ok);
        Found apex = corner_at(m, {1, 1 + std::tan(5 * kPi / 180)});
        CHECK(apex.corner);
        CHECK(apex.n == 2);
        CHECK(apex.angle * 180 / kPi == doctest::Approx(170).epsilon(1e-12));
        CHECK(m.corners.size() == 5);
    }
    SUBCASE("turns either side of 45 degrees: 40 gives n_c = 2 (no corner), 50 gives n_c = 1") {
        Domain a(std::pmr::new_delete_resource()), b(std::pmr::new_delete_resource());
        REQUIRE(read_into(a, loop_text(house(40))).ok);
        REQUIRE(read_into(b, loop_text(house(50))).ok);
        CHECK_FALSE(corner_at(a, {1, 1 + std::tan(20 * kPi / 180)}).corner);  // 140 degrees
        Found apex = corner_at(b, {1, 1 + std::tan(25 * kPi / 180)});         // 130 degrees
        CHECK(apex.corner);
        CHECK(apex.n == 1);
        CHECK(apex.angle * 180 / kPi == doctest::Approx(130).epsilon(1e-12));
    }
    SUBCASE("a sharp spike gives n_c = 1 (Eq. 10 gives 0), and eaves turning only 10 degrees are smooth") {
        Domain d(std::pmr::new_delete_resource());
        REQUIRE(read_into(d, loop_text(house(160))).ok);
        Found apex = corner_at(d, {1, 1 + std::tan(80 * kPi / 180)});  // 20 degrees
        CHECK(apex.corner);
        CHECK(apex.n == 1);
        CHECK_FALSE(corner_at(d, {2, 1}).corner);  // 170 degrees
        CHECK_FALSE(corner_at(d, {0, 1}).corner);
        CHECK(d.corners.size() == 3);
    }
    SUBCASE("a straight vertex is a corner only when marked") {
        std::vector<Vec2> p = {{0, 0}, {1, 0}, {2, 0}, {2, 1}, {0, 1}};
        Domain a(std::pmr::new_delete_resource()), b(std::pmr::new_delete_resource());
        REQUIRE(read_into(a, loop_text(p)).ok);
        REQUIRE(read_into(b, loop_text(p, {1})).ok);
        CHECK_FALSE(corner_at(a, {1, 0}).corner);
        Found f = corner_at(b, {1, 0});
        CHECK(f.corner);
        CHECK(f.n == 2);
        CHECK(f.angle == doctest::Approx(kPi).epsilon(1e-15));
    }
    SUBCASE("a smooth hole gets exactly one added pi corner; a marked one does not") {
        std::string box = kHead + "rect -3 -3 3 3\nloop\n";
        std::string smooth = box, marked = box;
        for (int i = 0; i < 12; ++i) {  // a regular 12-gon: turns of 30 degrees, 210 seen from the domain
            std::string xy;
            cbtest::put_number(xy, std::cos(i * kPi / 6));
            xy += ' ';
            cbtest::put_number(xy, std::sin(i * kPi / 6));
            smooth += "  p " + xy + "\n";
            marked += (i == 5 ? "  c " : "  p ") + xy + "\n";
        }
        smooth += "end\n";
        marked += "end\n";
        Domain a(std::pmr::new_delete_resource()), b(std::pmr::new_delete_resource());
        REQUIRE(read_into(a, smooth).ok);
        REQUIRE(read_into(b, marked).ok);
        int added = 0, on_hole = 0;
        for (const auto& c : a.corners)
            if (c.loop == 1) {
                ++on_hole;
                added += c.added;
                CHECK(c.n == 2);
            }
        CHECK(on_hole == 1);
        CHECK(added == 1);
        on_hole = added = 0;
        for (const auto& c : b.corners)
            if (c.loop == 1) {
                ++on_hole;
                added += c.added;
                CHECK(c.n == 2);
                CHECK(b.loops[1].points[std::size_t(c.vertex)] ==
                      Vec2{std::cos(5 * kPi / 6), std::sin(5 * kPi / 6)});
            }
        CHECK(on_hole == 1);
        CHECK(added == 0);
    }
}

TEST_CASE("circles get their points from the size, or from the bounding box without one") {
    SUBCASE("explicit count") {
        Domain d(std::pmr::new_delete_resource());
        REQUIRE(read_into(d, kHead + "circle 1 2 3 7\n").ok);
        REQUIRE(d.loops[0].points.size() == 7);
        CHECK(d.loops[0].points[0] == Vec2{4, 2});  // the first point at angle 0
        for (Vec2 p : d.loops[0].points) CHECK(std::hypot(p.x - 1, p.y - 2) == doctest::Approx(3).epsilon(1e-15));
    }
    SUBCASE("at least 32") {
        Domain d(std::pmr::new_delete_resource());
        REQUIRE(read_into(d, kHead + "size 0.5\ncircle 0 0 1\n").ok);
        CHECK(d.loops[0].points.size() == std::size_t(crossblock::kMinCirclePoints));
    }
    SUBCASE("default size: diagonal of the circle's box / 20") {
        Domain d(std::pmr::new_delete_resource());
        REQUIRE(read_into(d, kHead + "circle 0 0 1\n").ok);
        double h = std::hypot(2.0, 2.0) / 20;
        CHECK(d.loops[0].points.size() == std::size_t(std::ceil(2 * kPi / h)));  // 45
    }
    SUBCASE("a circle given before the size still uses it") {
        Domain d(std::pmr::new_delete_resource());
        REQUIRE(read_into(d, kHead + "circle 0 0 1\nsize 0.01\n").ok);
        CHECK(d.loops[0].points.size() == std::size_t(std::ceil(2 * kPi / 0.01)));
    }
}

TEST_CASE("the default target size is the bounding box diagonal / 20, and the writer makes it explicit") {
    Domain d(std::pmr::new_delete_resource());
    REQUIRE(read_into(d, kHead + "rect 0 0 3 4\n").ok);
    CHECK(d.size == 0);
    CHECK(d.target_size == 0.25);
    std::pmr::string out(std::pmr::new_delete_resource());
    crossblock::write_cbg(d, out);
    CHECK(out.find("\nsize 0.25\n") != std::pmr::string::npos);
    check_round_trip(kHead + "rect 0 0 3 4\n");
    // grades (issue 16): before their part, on default names, on a feature, with awkward numbers
    check_round_trip(read_file("fuzz/corpus/cbg_grade.cbg"));
    // layers (issue 16): before their loop, on a default name, with a grade on the same wall
    check_round_trip(read_file("fuzz/corpus/cbg_layer.cbg"));
    check_round_trip(kHead + "grade loop_1 0.30000000000000004 1\nrect 0 0 3 4\ncircle 1 1 0.5\n");
}

TEST_CASE("round trip keeps awkward numbers bit for bit") {
    // Shortest round-trip text must survive: negative zero, subnormals, 17-digit values, huge and tiny.
    check_round_trip(kHead + "loop\n  p -0 0\n  p 0.1 -0\n  c 0.30000000000000004 0.7\nend\n");
    check_round_trip(kHead + "loop\n  p 0 0\n  p 1e-310 0\n  p 0 4.9e-324\nend\n");
    check_round_trip(kHead + "size 1e-300\nloop\n  p 1e100 1e100\n  p 1.0000000000000002e100 1e100\n  p 1e100 3e100\nend\n");
    check_round_trip(kHead + "weights 0 1e-5\nrect -1e-9 -1e-9 1e-9 3e-9\nmetric 5e-10 5e-10 1e-12 3e-12 -179.99999999999997\n");
}

TEST_CASE("round trip: 200 random domains with holes, features, marks and metric samples") {
    int checked = 0;
    for (uint64_t seed = 1; seed <= 200; ++seed) {
        CAPTURE(seed);
        cbtest::Rng rng(seed * 7919);
        cbtest::DomainSpec spec = cbtest::random_domain(rng);
        if (seed % 3 == 0) spec = cbtest::transformed(spec, std::pow(10.0, rng.uniform(-6, 6)),
                                                       rng.uniform(0, 2 * kPi), {rng.uniform(-5, 5), rng.uniform(-5, 5)});
        cbtest::RenderOptions o;
        o.reverse_loops = rng.next();
        o.outer_position = rng.between(0, int32_t(spec.holes.size()));
        o.features_first = rng.chance(0.5);
        o.comments = rng.chance(0.3);
        o.crlf = rng.chance(0.3);
        check_round_trip(cbtest::render_cbg(spec, o));
        ++checked;
    }
    CHECK(checked == 200);
}

namespace {

std::string name_of_loop(const Domain& d, int32_t i) {
    std::pmr::string out(std::pmr::new_delete_resource());
    crossblock::append_loop_name(d, i, out);
    return std::string(out);
}

std::string name_of_feature(const Domain& d, int32_t j) {
    std::pmr::string out(std::pmr::new_delete_resource());
    crossblock::append_feature_name(d, j, out);
    return std::string(out);
}

}  // namespace

TEST_CASE("names: each statement's name stays with its part, the unnamed are loop_<i> / feature_<j> in validated order") {
    // A hole first, the outer loop second and unnamed: validation moves it to loops[0], loop_0,
    // and the others keep their order behind it.
    const std::string text = kHead +
                             "size 0.2\n"
                             "circle 2 2 0.5 hole   # the hole first\n"
                             "rect 0 0 4 4\n"
                             "rect 0.5 0.5 1 1\n"
                             "loop slot\n p 3 0.5\n p 3.5 0.5\n c 3.5 1\nend\n"
                             "feature wake\n p 2.6 2\n p 3.5 2\nend\n"
                             "feature\n p 0.5 3.5\n p 1 3.5\nend\n"
                             "circle 1 3 0.3 8 port.1\n"
                             "circle 3 3 0.3\t_x-2\n"
                             "rect 1.5 0.2 2.5 0.4 Inflow\n";
    Domain d(std::pmr::new_delete_resource());
    const Outcome r = read_into(d, text);
    INFO(r.message);
    REQUIRE(r.ok);
    REQUIRE(d.loops.size() == 7);
    REQUIRE(d.features.size() == 2);
    const char* loops[] = {"loop_0", "hole", "loop_2", "slot", "port.1", "_x-2", "Inflow"};
    for (int32_t i = 0; i < 7; ++i) CHECK(name_of_loop(d, i) == loops[i]);
    CHECK_FALSE(d.loops[0].named);
    CHECK(d.loops[1].named);
    CHECK(std::string(d.loops[2].name) == "loop_2");  // validation stores the default names
    CHECK(d.loops[0].points.size() == 4);       // the outer rectangle
    CHECK(d.loops[4].points.size() == 8);       // the circle's count before its name
    CHECK(name_of_feature(d, 0) == "wake");
    CHECK(name_of_feature(d, 1) == "feature_1");
    CHECK(crossblock::has_part_names(d));
    check_round_trip(text);

    // Written out, the names are on their statements, the unnamed parts bare.
    std::pmr::string out(std::pmr::new_delete_resource());
    crossblock::write_cbg(d, out);
    const std::string written(out);
    CHECK(written.find("loop hole\n") != std::string::npos);
    CHECK(written.find("loop _x-2\n") != std::string::npos);
    CHECK(written.find("feature wake\n") != std::string::npos);
    CHECK(written.find("\nfeature\n") != std::string::npos);
    CHECK(written.find("\nloop\n") != std::string::npos);
    CHECK(written.find("loop_") == std::string::npos);  // never a default name as if given
}

TEST_CASE("names: what a name may be") {
    for (const char* good : {"wall", "_", "a.b-c_9", "Inflow", "nano", "info", "loop_", "loop_x1", "feature_a", "loop-1",
                             "Loop_1", "e5", "x1e10"})
        CHECK_MESSAGE(crossblock::name_problem(good) == nullptr, good);
    for (const char* bad : {"", "1a", "-a", ".a", "a b", "a#", "a/b", "a\"b", "inf", "INF", "Infinity", "nan", "NaN",
                            "loop_0", "loop_12", "feature_3", "loop_007"})
        CHECK_MESSAGE(crossblock::name_problem(bad) != nullptr, bad);
    CHECK(crossblock::starts_like_a_name("_a"));
    CHECK_FALSE(crossblock::starts_like_a_name("8"));
    CHECK_FALSE(crossblock::starts_like_a_name("-8"));
    CHECK_FALSE(crossblock::starts_like_a_name(".5"));
    CHECK_FALSE(crossblock::starts_like_a_name("+5"));
}

TEST_CASE("names: a domain without names has none, and its text is written as before") {
    Domain d(std::pmr::new_delete_resource());
    REQUIRE(read_into(d, kHead + "rect 0 0 4 4\ncircle 2 2 1 12\nfeature\n p 0 2\n p 1 2\nend\n").ok);
    CHECK_FALSE(crossblock::has_part_names(d));
    CHECK(name_of_loop(d, 1) == "loop_1");
    CHECK(std::string(d.loops[1].name) == "loop_1");
    CHECK(std::string(d.features[0].name) == "feature_0");
    CHECK(name_of_feature(d, 0) == "feature_0");
    std::pmr::string out(std::pmr::new_delete_resource());
    crossblock::write_cbg(d, out);
    CHECK(std::string(out).find("\nloop\n") != std::string::npos);
    CHECK(std::string(out).find("\nfeature\n") != std::string::npos);
}

TEST_CASE("round trip: 60 random domains with every loop and feature named") {
    int named_features = 0;
    for (uint64_t seed = 1; seed <= 60; ++seed) {
        CAPTURE(seed);
        cbtest::Rng rng(seed * 104729);
        const cbtest::DomainSpec spec = cbtest::random_domain(rng);
        cbtest::RenderOptions o;
        o.outer_position = rng.between(0, int32_t(spec.holes.size()));
        o.features_first = rng.chance(0.5);
        const std::string text = cbtest::with_part_names(cbtest::render_cbg(spec, o));
        Domain d(std::pmr::new_delete_resource());
        const Outcome r = read_into(d, text);
        INFO(r.message);
        REQUIRE(r.ok);
        // Every part has the name its statement gave: the outer loop's follows it to loops[0].
        const std::size_t outer_line = text.find("loop wall-" + std::to_string(o.outer_position) + "\n");
        REQUIRE(outer_line != std::string::npos);
        CHECK(std::string(d.loops[0].name) == "wall-" + std::to_string(o.outer_position));
        for (const crossblock::Loop& l : d.loops) CHECK(l.named);
        for (std::size_t j = 0; j < d.features.size(); ++j) CHECK(std::string(d.features[j].name) == "cut." + std::to_string(j));
        named_features += int(d.features.size());
        check_round_trip(text);
    }
    CHECK(named_features > 0);
}
