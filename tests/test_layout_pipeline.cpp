// The layout stage end to end (paper §5, §7): triangulation, cross-field, traced separatrices and blocks on known shapes, on transformed copies of them and on seeded random domains with holes and features; every block four-cornered, the blocks tiling the domain, bit-identical reruns.
#include <doctest/doctest.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory_resource>
#include <optional>
#include <string>
#include <vector>

#include "adversarial_domains.hpp"
#include "core/failure.hpp"
#include "domains.hpp"
#include "field/cross_field.hpp"
#include "geometry/domain.hpp"
#include "geometry/metric.hpp"
#include "layout/layout_stage.hpp"
#include "layout/faces.hpp"
#include "layout/separatrices.hpp"
#include "layout_run.hpp"
#include "mesh/triangulate.hpp"
#include "read_domain.hpp"

using crossblock::ArcKind;
using crossblock::CrossField;
using crossblock::Domain;
using crossblock::Failure;
using crossblock::Layout;
using crossblock::LayoutArc;
using crossblock::LayoutBlock;
using crossblock::NodeKind;
using crossblock::TriMesh;
using crossblock::Vec2;

namespace {

constexpr double kPi = 3.14159265358979323846;

using Run = cbtest::LayoutRun;

int32_t origin(const Layout& l, int32_t e) {
    const LayoutArc& a = l.arcs[std::size_t(e >> 1)];
    return (e & 1) ? a.to : a.from;
}
int32_t target(const Layout& l, int32_t e) {
    const LayoutArc& a = l.arcs[std::size_t(e >> 1)];
    return (e & 1) ? a.from : a.to;
}

// What a layout promises, as a list of problems (empty when it keeps every promise): arcs
// from node to node, no spiral, blocks of four distinct corners where the field turns a
// quarter and sides where it goes straight on, consecutive arcs meeting, positive areas
// that sum to the domain's.
// The blocks' area may differ from the domain's by area_tolerance (1e-9 of it when negative).
std::string problems(const Layout& l, double domain_area, double area_tolerance = -1) {
    std::string out;
    auto note = [&](const std::string& s) {
        if (out.size() < 400) out += s + "; ";
    };
    if (!l.blocks_valid) note("blocks_valid is false");
    if (l.separatrices.spirals_cut != 0) note("a spiral was cut");
    const int32_t nodes = int32_t(l.nodes.size());
    for (std::size_t a = 0; a < l.arcs.size(); ++a) {
        const LayoutArc& arc = l.arcs[a];
        if (arc.from < 0 || arc.from >= nodes || arc.to < 0 || arc.to >= nodes || arc.count < 2) {
            note("arc " + std::to_string(a) + " does not run between nodes");
            continue;
        }
        if (l.points[std::size_t(arc.first)] != l.nodes[std::size_t(arc.from)].at ||
            l.points[std::size_t(arc.first + arc.count - 1)] != l.nodes[std::size_t(arc.to)].at)
            note("arc " + std::to_string(a) + " does not start and end at its nodes");
    }
    double total = 0;
    for (std::size_t bi = 0; bi < l.blocks.size(); ++bi) {
        const LayoutBlock& b = l.blocks[bi];
        const std::string who = "block " + std::to_string(bi);
        if (b.side_start[0] != 0 || b.side_start[4] != b.count) note(who + ": sides do not cover it");
        for (int s = 0; s < 4; ++s)
            if (b.side_start[s] >= b.side_start[s + 1]) note(who + ": an empty side");
        for (int s = 0; s < 4; ++s)
            for (int t = s + 1; t < 4; ++t)
                if (b.corners[s] == b.corners[t]) note(who + ": a corner twice");
        int32_t corners = 0;
        for (int32_t i = 0; i < b.count; ++i) {
            const int32_t e = l.block_arcs[std::size_t(b.first + i)];
            const int32_t next = l.block_arcs[std::size_t(b.first + (i + 1) % b.count)];
            if (target(l, e) != origin(l, next)) note(who + ": arcs do not meet");
            const int8_t q = l.sector_quarters[std::size_t(e)];
            bool corner = false;
            for (int s = 0; s < 4; ++s) corner |= b.side_start[s] == i;
            if (corner) {
                ++corners;
                if (q != 1) note(who + ": a corner where the field does not turn a quarter");
                if (origin(l, e) != b.corners[std::find(b.side_start, b.side_start + 4, i) - b.side_start])
                    note(who + ": a side does not start at its corner");
            } else if (q != 2) {
                note(who + ": a side turns at a node inside it");
            }
        }
        if (corners != 4) note(who + ": " + std::to_string(corners) + " corners");
        if (!(b.area > 0)) note(who + ": no area");
        total += b.area;
    }
    const double tolerance = area_tolerance < 0 ? 1e-9 * std::fabs(domain_area) : area_tolerance;
    if (!(std::fabs(total - domain_area) <= tolerance))
        note("the blocks cover " + std::to_string(total) + ", the domain " + std::to_string(domain_area));
    return out;
}

using cbtest::known_shapes;
using Known = cbtest::KnownShape;

}  // namespace

TEST_CASE("layout pipeline: known shapes give their block counts at two mesh sizes") {
    for (double h : {0.1, 0.05}) {
        for (const Known& k : known_shapes(h)) {
            CAPTURE(k.name);
            CAPTURE(h);
            Run r(cbtest::render_cbg(k.spec));
            REQUIRE_MESSAGE(r.error.empty(), r.error);
            CHECK(problems(*r.layout, r.domain.area) == "");
            CHECK(r.layout->blocks.size() == k.blocks);
            // The known shapes need no repair.
            CHECK(r.layout->repair_merges == 0);
            CHECK(r.layout->moved_corners == 0);
            CHECK_FALSE(r.layout->snaps_dropped);
            CHECK(r.layout->trace_step == crossblock::SeparatrixOptions{}.step);
        }
    }
}

TEST_CASE("layout pipeline: rotated and scaled copies of the known shapes give the same blocks") {
    for (const Known& k : known_shapes(0.1)) {
        for (double angle : {kPi / 6, 1.0}) {
            for (double scale : {1e-3, 1e3}) {
                CAPTURE(k.name);
                CAPTURE(angle);
                CAPTURE(scale);
                Run r(cbtest::render_cbg(cbtest::transformed(k.spec, scale, angle, {0.25 * scale, -0.5 * scale})));
                REQUIRE_MESSAGE(r.error.empty(), r.error);
                CHECK(problems(*r.layout, r.domain.area) == "");
                CHECK(r.layout->blocks.size() == k.blocks);
            }
        }
    }
}

TEST_CASE("layout pipeline: 500 seeded random domains with holes and features give valid layouts") {
    cbtest::Rng rng(777);
    int32_t runs = 0, failed = 0, invalid = 0, spirals = 0;
    int64_t blocks = 0, lines = 0, withdrawn = 0, snaps = 0, t_junctions = 0, repairs = 0, moved = 0, dropped = 0,
            retraced = 0;
    double min_corner = kPi;
    std::string first_failure, first_problem;
    for (int k = 0; k < 500; ++k) {
        const uint64_t seed = rng.next();
        cbtest::Rng local(seed);
        cbtest::DomainSpec s = cbtest::random_pipeline_domain(local);
        Run r(cbtest::render_cbg(s));
        ++runs;
        if (!r.error.empty()) {
            ++failed;
            if (first_failure.empty()) first_failure = "seed " + std::to_string(seed) + ": " + r.error;
            continue;
        }
        const Layout& l = *r.layout;
        const std::string p = problems(l, r.domain.area);
        if (!p.empty()) {
            ++invalid;
            if (first_problem.empty()) first_problem = "seed " + std::to_string(seed) + ": " + p;
        }
        spirals += l.separatrices.spirals_cut > 0;
        blocks += int64_t(l.blocks.size());
        lines += int64_t(l.separatrices.lines.size());
        withdrawn += l.separatrices.withdrawn;
        snaps += l.separatrices.narrow_snaps;
        t_junctions += l.separatrices.t_junctions;
        repairs += l.repair_merges;
        moved += l.moved_corners;
        dropped += l.snaps_dropped;
        retraced += l.trace_step != crossblock::SeparatrixOptions{}.step;
        if (!l.blocks.empty()) min_corner = std::min(min_corner, l.min_corner_angle);
    }
    MESSAGE(runs << " random domains: " << runs - failed << " layouts, " << blocks << " blocks, " << lines
                 << " separatrices (" << withdrawn << " withdrawn, " << snaps << " narrow snaps, " << t_junctions
                 << " T-junctions); repairs: " << repairs << " merges, " << moved
                 << " moved corners; " << dropped << " built again without narrow snaps, " << retraced
                 << " at another trace step; smallest block corner " << min_corner * 180 / kPi << " degrees");
    if (!first_failure.empty()) MESSAGE(first_failure);
    if (!first_problem.empty()) MESSAGE(first_problem);
    // Never an invalid layout: a layout keeps every promise, or the stage fails naming the block.
    CHECK(invalid == 0);
    CHECK(spirals == 0);
    CHECK(failed == 0);
    // The fallbacks without narrow snaps and at other steps are the exception.
    CHECK(dropped * 50 <= runs);
    CHECK(retraced * 50 <= runs);
}

// Adversarial seeds whose traces at the first step leave a face of three corners beside one of
// five (docs/layout.md, "Other trace steps"): a step that is not the first says the first failed,
// for compute_layout returns the first layout that is valid.
TEST_CASE("layout pipeline: layouts that fail at the first trace step are traced again at others") {
    for (uint64_t seed : {106, 136, 146, 363}) {
        const cbtest::AdversarialDomain d = cbtest::adversarial_domain(seed);
        CAPTURE(d.name);
        Run r(d.text);
        REQUIRE_MESSAGE(r.error.empty(), r.error);
        CHECK(problems(*r.layout, r.domain.area) == "");
        CHECK(r.layout->trace_step != crossblock::SeparatrixOptions{}.step);
        CHECK(r.layout->trace_step > 0);
    }
}

TEST_CASE("layout pipeline: the same input gives the same layout, bit for bit") {
    cbtest::Rng rng(4242);
    for (int k = 0; k < 6; ++k) {
        cbtest::Rng local(rng.next());
        cbtest::DomainSpec s = cbtest::random_pipeline_domain(local);
        const std::string text = cbtest::render_cbg(s);
        Run a(text), b(text);
        CAPTURE(k);
        REQUIRE(a.error == b.error);
        if (!a.error.empty()) continue;
        const Layout &x = *a.layout, &y = *b.layout;
        REQUIRE(x.nodes.size() == y.nodes.size());
        REQUIRE(x.arcs.size() == y.arcs.size());
        REQUIRE(x.points.size() == y.points.size());
        REQUIRE(x.blocks.size() == y.blocks.size());
        REQUIRE(x.block_arcs.size() == y.block_arcs.size());
        CHECK(std::memcmp(x.points.data(), y.points.data(), x.points.size() * sizeof(Vec2)) == 0);
        CHECK(std::equal(x.block_arcs.begin(), x.block_arcs.end(), y.block_arcs.begin()));
        CHECK(std::equal(x.sector_quarters.begin(), x.sector_quarters.end(), y.sector_quarters.begin()));
        for (std::size_t i = 0; i < x.arcs.size(); ++i) {
            CHECK(x.arcs[i].from == y.arcs[i].from);
            CHECK(x.arcs[i].to == y.arcs[i].to);
            CHECK(x.arcs[i].ref == y.arcs[i].ref);
        }
        for (std::size_t i = 0; i < x.blocks.size(); ++i) {
            CHECK(std::memcmp(x.blocks[i].corners, y.blocks[i].corners, sizeof x.blocks[i].corners) == 0);
            CHECK(std::memcmp(&x.blocks[i].area, &y.blocks[i].area, sizeof(double)) == 0);
        }
    }
}

namespace {

// Shortest text that reads back to the same double.
std::string number(double v) {
    char buffer[32];
    auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
    return std::string(buffer, r.ptr);
}

std::string loop_text(const std::vector<Vec2>& points) {
    std::string out = "loop\n";
    for (Vec2 p : points) out += "  p " + number(p.x) + " " + number(p.y) + "\n";
    return out + "end\n";
}

// The unit square at size 0.05 with a V-shaped feature: arms from (0.3, 0.4) to the tip
// (0.6, 0.4) and from the tip 0.25 long, bent by `degrees` (the wedge between the arms).
std::string v_feature(double degrees) {
    const double a = degrees * kPi / 180;
    return "crossblock 1\nsize 0.05\nrect 0 0 1 1\nfeature\n  p 0.3 0.4\n  p 0.6 0.4\n  p " + number(0.6 - 0.25 * std::cos(a)) +
           " " + number(0.4 + 0.25 * std::sin(a)) + "\nend\n";
}

// A bar 20 x 3 sizes (size 1) with two teeth 8 tall, `width` wide, `slot` apart.
std::string comb(double width, double slot) {
    const double a = 6, b = a + width, c = b + slot, d = c + width;
    return "crossblock 1\nsize 1\n" +
           loop_text({{0, 0}, {20, 0}, {20, 3}, {d, 3}, {d, 11}, {c, 11}, {c, 3}, {b, 3}, {b, 11}, {a, 11}, {a, 3}, {0, 3}});
}

}  // namespace

TEST_CASE("layout pipeline: a sharply bent feature turns a quarter inside the bend and gives valid blocks") {
    // Eq. 10 on the reflex side alone (345 degrees: n_c = 4) left the wedge inside a bend under
    // 45 degrees with n_c = 0, a block corner where the field does not turn ("2 corners, 1 other
    // turns"). One cross serves both sides, so their n_c add up to 4: the wedge gets 1, as a sharp
    // loop corner does, and the reflex side 3.
    for (double degrees : {10.0, 15.0, 30.0, 45.0, 60.0, 90.0}) {
        CAPTURE(degrees);
        Run r(v_feature(degrees));
        REQUIRE_MESSAGE(r.error.empty(), r.error);
        CHECK(problems(*r.layout, r.domain.area) == "");
        int32_t wedge = -1, reflex = -1;
        for (const crossblock::FieldCorner& c : r.field->corners) {
            const Vec2 at = r.mesh->vertices[std::size_t(c.vertex)];
            if (at.x != 0.6 || at.y != 0.4) continue;
            if (std::fabs(c.angle - degrees * kPi / 180) < 1e-9) wedge = c.n;
            if (std::fabs(c.angle - (360 - degrees) * kPi / 180) < 1e-9) reflex = c.n;
        }
        CHECK(wedge == 1);
        CHECK(reflex == 3);
        CHECK(r.field->poincare_hopf_ok);
    }
}

TEST_CASE("layout pipeline: comb teeth narrower than a size: the lines across each tooth's base meet") {
    // The two re-entrant corners at a tooth's base each send a line across it, along the same
    // mesh edge when the tooth is an edge wide, each in the triangle on its side. Indexed apart,
    // they passed each other and made a lens ("3 corners, 1 other turns"); now they join.
    for (double width : {0.3, 0.6, 1.0, 2.0}) {
        for (double slot : {0.3, 1.0, 3.0}) {
            CAPTURE(width);
            CAPTURE(slot);
            Run r(comb(width, slot));
            REQUIRE_MESSAGE(r.error.empty(), r.error);
            CHECK(problems(*r.layout, r.domain.area) == "");
            CHECK(r.layout->blocks.size() == 5);
            int32_t joined = 0;
            for (const crossblock::Separatrix& line : r.layout->separatrices.lines)
                joined += line.end == crossblock::SeparatrixEnd::joined;
            CHECK(joined == 4);  // two pairs, one across each tooth's base
        }
    }
}

TEST_CASE("layout pipeline: two holes a fraction of a size apart give valid blocks") {
    // The shared reproducer cases/valid/layout_not_quad.cbg is the gap of 0.1 sizes.
    for (double gap : {0.05, 0.1, 0.5}) {
        CAPTURE(gap);
        const double half = gap * 0.05 / 2;
        Run r("crossblock 1\nsize 0.05\nrect 0 0 4 2\nrect 0.5 0.5 " + number(2 - half) + " 1.5\nrect " + number(2 + half) +
              " 0.5 3.5 1.5\n");
        REQUIRE_MESSAGE(r.error.empty(), r.error);
        CHECK(problems(*r.layout, r.domain.area) == "");
    }
}

namespace {

// What the blocks' area can be known to: every boundary point of a block is a few roundings of
// its largest coordinate off the loop (Steiner points and landings are interpolated), and moving
// a boundary of length P by r moves the area by at most r P.
double area_precision(const Domain& d) {
    double perimeter = 0, largest = 0;
    for (const crossblock::Loop& loop : d.loops)
        for (std::size_t i = 0; i < loop.points.size(); ++i) {
            const Vec2 a = loop.points[i], b = loop.points[(i + 1) % loop.points.size()];
            perimeter += std::hypot(b.x - a.x, b.y - a.y);
            largest = std::max({largest, std::fabs(a.x), std::fabs(a.y)});
        }
    return 1e-9 * d.area + 64 * std::numeric_limits<double>::epsilon() * largest * perimeter;
}

}  // namespace

TEST_CASE("layout pipeline: a small domain far from the origin: the blocks cover it to the precision of its points") {
    // 1e-3 across and 2e4 from the origin, a domain's points are good to 5e-9 of its size, and so
    // is its boundary as the triangulation and the landings resample it: the blocks' area was
    // 2e-9 off the domain's, over the old tolerance of 1e-9 of it.
    std::vector<std::string> texts;
    {
        const double scale = 3e-4, c = std::cos(0.5), s = std::sin(0.5);
        std::vector<Vec2> l;
        for (Vec2 p : {Vec2{0, 0}, Vec2{2, 0}, Vec2{2, 1}, Vec2{1, 1}, Vec2{1, 2}, Vec2{0, 2}})
            l.push_back({scale * (c * p.x - s * p.y) - 20715.7, scale * (s * p.x + c * p.y) - 1435.23});
        texts.push_back("crossblock 1\nsize " + number(0.05 * scale) + "\n" + loop_text(l));
    }
    texts.push_back(cbtest::adversarial_domain(77).text);  // the family's star, 1e-3 across, shifted by 2e4
    for (const std::string& text : texts) {
        CAPTURE(text);
        Run r(text);
        REQUIRE_MESSAGE(r.error.empty(), r.error);
        CHECK(problems(*r.layout, r.domain.area, area_precision(r.domain)) == "");
    }
}
