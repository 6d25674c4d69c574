// The layout stage end to end (paper §5, §7): triangulation, cross-field, traced separatrices and blocks on known shapes, on transformed copies of them and on seeded random domains with holes and features; every block four-cornered, the blocks tiling the domain, bit-identical reruns.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory_resource>
#include <optional>
#include <string>
#include <vector>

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
std::string problems(const Layout& l, double domain_area) {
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
    if (!(std::fabs(total - domain_area) <= 1e-9 * std::fabs(domain_area)))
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
    int64_t blocks = 0, lines = 0, withdrawn = 0, snaps = 0, t_junctions = 0, repairs = 0, moved = 0, dropped = 0;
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
        if (!l.blocks.empty()) min_corner = std::min(min_corner, l.min_corner_angle);
    }
    MESSAGE(runs << " random domains: " << runs - failed << " layouts, " << blocks << " blocks, " << lines
                 << " separatrices (" << withdrawn << " withdrawn, " << snaps << " narrow snaps, " << t_junctions
                 << " T-junctions); repairs: " << repairs << " merges, " << moved
                 << " moved corners; " << dropped << " built again without narrow snaps; smallest block corner " << min_corner * 180 / kPi << " degrees");
    if (!first_failure.empty()) MESSAGE(first_failure);
    if (!first_problem.empty()) MESSAGE(first_problem);
    // Never an invalid layout: a layout keeps every promise, or the stage fails naming the block.
    CHECK(invalid == 0);
    CHECK(spirals == 0);
    CHECK(failed == 0);
    // The fallback without narrow snaps is the exception.
    CHECK(dropped * 50 <= runs);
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
