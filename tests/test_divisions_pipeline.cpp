// The divisions stage on real layouts (paper §7, Fig. 22): geometry, triangulation, cross-field and layout, then division numbers; known shapes and their similar copies, seeded random domains, and a thin block between two nearly touching holes that collapses.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory_resource>
#include <string>
#include <vector>

#include "aerofoils.hpp"
#include "divide/divisions.hpp"
#include "division_refs.hpp"
#include "file_text.hpp"
#include "domains.hpp"
#include "geometry/metric.hpp"
#include "layout/layout_stage.hpp"
#include "layout_run.hpp"

using crossblock::ArcKind;
using crossblock::Divisions;
using crossblock::DivisionStatus;
using crossblock::Layout;
using crossblock::LayoutArc;
using crossblock::LayoutBlock;
using crossblock::Metric;
using crossblock::Vec2;

namespace {

constexpr double kPi = 3.14159265358979323846;

using Run = cbtest::DivisionsRun;

// The metric length of an arc, written from design §6 independently of arc_target: on each
// polyline piece, sqrt(t^T M t) with M = R diag(1/h1^2, 1/h2^2) R^T at the piece's middle.
double reference_target(const Layout& l, int32_t arc, const Metric& metric) {
    const LayoutArc& a = l.arcs[std::size_t(arc)];
    long double sum = 0;
    for (int32_t i = a.first; i + 1 < a.first + a.count; ++i) {
        const Vec2 p = l.points[std::size_t(i)], q = l.points[std::size_t(i + 1)];
        const double tx = q.x - p.x, ty = q.y - p.y;
        const crossblock::MetricValue m = metric.at({(p.x + q.x) / 2, (p.y + q.y) / 2});
        const double along = tx * std::cos(m.angle) + ty * std::sin(m.angle);
        const double across = -tx * std::sin(m.angle) + ty * std::cos(m.angle);
        sum += std::sqrt((long double)along * along / ((long double)m.h1 * m.h1) +
                         (long double)across * across / ((long double)m.h2 * m.h2));
    }
    return double(sum);
}

double polyline_length(const Layout& l, int32_t arc) {
    const LayoutArc& a = l.arcs[std::size_t(arc)];
    long double sum = 0;
    for (int32_t i = a.first; i + 1 < a.first + a.count; ++i)
        sum += std::hypot((long double)l.points[std::size_t(i + 1)].x - l.points[std::size_t(i)].x,
                          (long double)l.points[std::size_t(i + 1)].y - l.points[std::size_t(i)].y);
    return double(sum);
}

// Side s of block b: the arcs along it, and the sum of their division numbers.
std::vector<int32_t> side_arcs(const Layout& l, const LayoutBlock& b, int32_t s) {
    std::vector<int32_t> out;
    for (int32_t i = b.side_start[s]; i < b.side_start[s + 1]; ++i) out.push_back(l.block_arcs[std::size_t(b.first + i)] >> 1);
    return out;
}
int64_t side_sum(const Layout& l, const Divisions& d, const LayoutBlock& b, int32_t s) {
    int64_t sum = 0;
    for (int32_t e : side_arcs(l, b, s)) sum += d.n[std::size_t(e)];
    return sum;
}

struct Counts {
    int64_t arcs = 0, blocks = 0, transitions = 0, zeros = 0, collapsed = 0, nodes = 0;
    int32_t feasible = 0;
    double max_deviation = 0;
};

// What the divisions promise, as a list of problems (empty when every promise is kept).
std::string problems(const Layout& l, const Divisions& d, const Metric& metric, Counts* counts = nullptr) {
    std::string out;
    auto note = [&](const std::string& s) {
        if (out.size() < 600) out += s + "; ";
    };
    const std::size_t arcs = l.arcs.size(), blocks = l.blocks.size();
    if (d.n.size() != arcs || d.target.size() != arcs) return "per-arc vectors of the wrong size";
    if (d.transition.size() != blocks) return "per-block transition flags of the wrong size";
    if (d.status != DivisionStatus::optimal && d.status != DivisionStatus::feasible) note("status neither optimal nor feasible");
    // The problem as the stage writes it: one unknown per arc, bounds, and the layout's sides.
    std::pmr::monotonic_buffer_resource scratch;
    const crossblock::DivisionProblem p = crossblock::division_problem(l, metric, &scratch);
    if (p.segments() != int32_t(arcs) || p.blocks() != int32_t(blocks)) return "the problem does not match the layout";
    double cap = 0;
    for (std::size_t e = 0; e < arcs; ++e) cap += std::max(d.target[e], 1.0);
    cap = std::ceil(cap);
    double objective = 0, deviation = 0;
    int32_t zeros = 0;
    // Arcs between two pieces of the input: a block with loop or feature arcs on two opposite
    // sides keeps a division across them (divisions.cpp), so its other sides' arcs of a tenth
    // of a division or more are >= 1.
    std::vector<uint8_t> across_input(arcs, 0);
    for (const LayoutBlock& b : l.blocks)
        for (int32_t s = 0; s < 2; ++s) {
            auto input = [&](int32_t side) {
                for (int32_t e : side_arcs(l, b, side))
                    if (l.arcs[std::size_t(e)].kind != ArcKind::interior) return true;
                return false;
            };
            if (!input(s) || !input(s + 2)) continue;
            for (int32_t side : {s + 1, (s + 3) % 4})
                for (int32_t e : side_arcs(l, b, side)) across_input[std::size_t(e)] = 1;
        }
    // A loop under three target sizes round keeps every arc (divisions.cpp).
    std::vector<double> loop_round(l.arcs.size() + 1, 0);
    for (std::size_t e = 0; e < arcs; ++e)
        if (l.arcs[e].kind == ArcKind::boundary) loop_round[std::size_t(l.arcs[e].ref)] += d.target[e];
    // The lower bounds, by the rules of divisions.hpp: only an arc under half a division may
    // collapse, never one from a singular point to the input, and of the loops' and features'
    // arcs only one that is not between two corners
    // nor on a loop under three target sizes round; a feature all of whose arcs could collapse
    // keeps its longest.
    std::vector<int32_t> lowers(arcs, 0);
    for (std::size_t e = 0; e < arcs; ++e) {
        const double ref = reference_target(l, int32_t(e), metric);
        const bool loop = l.arcs[e].kind != ArcKind::interior;
        const bool corners = l.nodes[std::size_t(l.arcs[e].from)].kind == crossblock::NodeKind::corner &&
                             l.nodes[std::size_t(l.arcs[e].to)].kind == crossblock::NodeKind::corner;
        const bool whole = l.arcs[e].from == l.arcs[e].to ||
                           (l.arcs[e].kind == ArcKind::boundary && loop_round[std::size_t(l.arcs[e].ref)] < 3);
        auto on_input = [&](int32_t node) {
            return l.nodes[std::size_t(node)].kind == crossblock::NodeKind::corner ||
                   l.nodes[std::size_t(node)].kind == crossblock::NodeKind::landing;
        };
        const bool spans_gap = !loop && on_input(l.arcs[e].from) && on_input(l.arcs[e].to);
        auto singular = [&](int32_t node) { return l.nodes[std::size_t(node)].kind == crossblock::NodeKind::singularity; };
        const bool singular_to_input = !loop && ((singular(l.arcs[e].from) && on_input(l.arcs[e].to)) ||
                                                 (singular(l.arcs[e].to) && on_input(l.arcs[e].from)));
        lowers[e] = ref >= 0.5 || ((across_input[e] || spans_gap) && ref >= 0.1) || singular_to_input ||
                            (loop && (corners || whole))
                        ? 1
                        : 0;
    }
    for (std::size_t e = 0; e < arcs; ++e) {
        if (l.arcs[e].kind != ArcKind::feature) continue;
        bool kept = false, longest = true;
        for (std::size_t f = 0; f < arcs; ++f) {
            if (l.arcs[f].kind != ArcKind::feature || l.arcs[f].ref != l.arcs[e].ref) continue;
            kept = kept || lowers[f] > 0;
            longest = longest && (d.target[f] < d.target[e] || (d.target[f] == d.target[e] && f >= e));
        }
        if (!kept && longest) lowers[e] = 1;
    }
    for (std::size_t e = 0; e < arcs; ++e) {
        const std::string who = "arc " + std::to_string(e);
        const double t = d.target[e], ref = reference_target(l, int32_t(e), metric);
        if (!(t > 0)) note(who + ": target " + std::to_string(t));
        if (!(std::fabs(t - ref) <= 1e-9 * ref)) note(who + ": target " + std::to_string(t) + ", metric length " + std::to_string(ref));
        if (p.target[e] != t || crossblock::arc_target(l, int32_t(e), metric) != t) note(who + ": target differs from arc_target");
        if (metric.uniform()) {
            const double by_length = polyline_length(l, int32_t(e)) / metric.uniform_size();
            if (!(std::fabs(t - by_length) <= 1e-9 * by_length)) note(who + ": target is not length / h");
        }
        const int32_t lower = lowers[e];
        if (p.lower[e] != lower) note(who + ": lower bound " + std::to_string(p.lower[e]));
        if (p.upper[e] != std::max(p.lower[e], int32_t(std::min(cap, 1e9)))) note(who + ": upper bound " + std::to_string(p.upper[e]));
        if (d.n[e] < lower) note(who + (lower ? ": an arc that may not collapse has no division" : ": negative"));
        if (d.n[e] > p.upper[e]) note(who + ": above its bound");
        zeros += d.n[e] == 0;
        const double dev = std::fabs(double(d.n[e]) - t) / std::max(t, 1.0);
        objective += cbtest::ref_cost(t, d.n[e]);
        deviation = std::max(deviation, dev);
    }
    for (std::size_t b = 0; b < blocks; ++b) {
        const std::string who = "block " + std::to_string(b);
        const LayoutBlock& blk = l.blocks[b];
        for (int32_t s = 0; s < 4; ++s) {
            const std::vector<int32_t> arcs_of = side_arcs(l, blk, s);
            std::vector<int32_t> listed(p.side_segments.begin() + p.side_start[std::size_t(4 * b + s)],
                                        p.side_segments.begin() + p.side_start[std::size_t(4 * b + s + 1)]);
            if (arcs_of != listed) note(who + ": side " + std::to_string(s) + " is not the layout's");
        }
        const int64_t s0 = side_sum(l, d, blk, 0), s1 = side_sum(l, d, blk, 1), s2 = side_sum(l, d, blk, 2),
                      s3 = side_sum(l, d, blk, 3);
        if (s0 + s1 + s2 + s3 == 0) note(who + ": collapsed to a point");
        if (d.transition[b]) {
            if (std::llabs(s0 - s2) != 1 || std::llabs(s1 - s3) != 1) note(who + ": flagged transition, sides do not differ by one");
            if (!crossblock::meets_transition_template(p, int32_t(b), d.n.data())) note(who + ": meets_transition_template is false");
        } else if (s0 != s2 || s1 != s3) {
            note(who + ": sides " + std::to_string(s0) + " " + std::to_string(s1) + " " + std::to_string(s2) + " " +
                 std::to_string(s3) + " do not meet the m x n template");
        }
        if (counts) counts->collapsed += !d.transition[b] && (s0 == 0 || s1 == 0);
    }
    std::vector<int32_t> flagged;
    for (std::size_t b = 0; b < blocks; ++b)
        if (d.transition[b]) flagged.push_back(int32_t(b));
    if (flagged != std::vector<int32_t>(d.transition_blocks.begin(), d.transition_blocks.end())) note("transition_blocks differ from the flags");
    if (flagged.empty() && !crossblock::meets_grid_templates(p, d.n.data())) note("meets_grid_templates is false");
    const double recomputed = crossblock::division_objective(p, d.n.data());
    if (!(std::fabs(d.objective - recomputed) <= 1e-12 * std::max(1.0, recomputed))) note("objective is not division_objective(n)");
    if (!(std::fabs(d.objective - objective) <= 1e-9 * std::max(1.0, objective))) note("objective is not the sum of the arcs' costs");
    if (!(std::fabs(d.max_relative_deviation - deviation) <= 1e-12 * std::max(1.0, deviation)))
        note("max_relative_deviation " + std::to_string(d.max_relative_deviation) + ", recomputed " + std::to_string(deviation));
    if (d.zero_segments != zeros) note("zero_segments " + std::to_string(d.zero_segments) + ", counted " + std::to_string(zeros));
    if (!(d.bound <= d.objective + 1e-9 * std::max(1.0, d.objective))) note("bound above objective");
    if (d.status == DivisionStatus::optimal && !(std::fabs(d.bound - d.objective) <= 1e-9 * std::max(1.0, d.objective)))
        note("optimal with a gap");
    if (counts) {
        counts->arcs += int64_t(arcs);
        counts->blocks += int64_t(blocks);
        counts->transitions += int64_t(d.transition_blocks.size());
        counts->zeros += zeros;
        counts->nodes += d.nodes;
        counts->feasible += d.status == DivisionStatus::feasible;
        counts->max_deviation = std::max(counts->max_deviation, deviation);
    }
    return out;
}

using cbtest::known_shapes;
using cbtest::loop_of;
using Known = cbtest::KnownShape;

// The point halfway along an arc's polyline, by length.
Vec2 arc_middle(const Layout& l, int32_t arc) {
    const LayoutArc& a = l.arcs[std::size_t(arc)];
    const double half = polyline_length(l, arc) / 2;
    double run = 0;
    for (int32_t i = a.first; i + 1 < a.first + a.count; ++i) {
        const Vec2 p = l.points[std::size_t(i)], q = l.points[std::size_t(i + 1)];
        const double piece = std::hypot(q.x - p.x, q.y - p.y);
        if (run + piece >= half && piece > 0) {
            const double t = (half - run) / piece;
            return {p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)};
        }
        run += piece;
    }
    return l.points[std::size_t(a.first + a.count - 1)];
}

// Arcs of a similar copy matched to the original's by their middles mapped back: for each
// original arc, the copy's arc, or -1 where none lies within tol.
std::vector<int32_t> match_arcs(const Layout& original, const Layout& copy, double scale, double angle, Vec2 shift,
                                double tol) {
    const double c = std::cos(angle), s = std::sin(angle);
    std::vector<Vec2> back;
    for (int32_t e = 0; e < int32_t(copy.arcs.size()); ++e) {
        const Vec2 m = arc_middle(copy, e);
        const double x = (m.x - shift.x) / scale, y = (m.y - shift.y) / scale;
        back.push_back({c * x + s * y, -s * x + c * y});
    }
    std::vector<int32_t> match(original.arcs.size(), -1);
    for (int32_t e = 0; e < int32_t(original.arcs.size()); ++e) {
        const Vec2 m = arc_middle(original, e);
        double best = tol;
        for (int32_t f = 0; f < int32_t(back.size()); ++f) {
            const double d = std::hypot(back[std::size_t(f)].x - m.x, back[std::size_t(f)].y - m.y);
            if (d < best) best = d, match[std::size_t(e)] = f;
        }
    }
    return match;
}

}  // namespace

TEST_CASE("divisions pipeline: known shapes get optimal divisions that meet every template") {
    for (double h : {0.1, 0.05}) {
        for (const Known& k : known_shapes(h)) {
            const std::string name = k.name;
            CAPTURE(name);
            CAPTURE(h);
            Run r(cbtest::render_cbg(k.spec));
            REQUIRE_MESSAGE(r.error.empty(), r.stage << ": " << r.error);
            const Divisions& d = *r.divisions;
            CHECK(problems(*r.layout, d, *r.metric) == "");
            CHECK(d.status == DivisionStatus::optimal);
            REQUIRE(r.metric->uniform());
            // The known shapes need neither transitions nor collapses.
            CHECK(d.transition_blocks.empty());
            CHECK(d.zero_segments == 0);
        }
    }
    // The unit square at h = 0.1: one block, ten divisions a side.
    cbtest::DomainSpec square = known_shapes(0.1)[0].spec;
    Run r(cbtest::render_cbg(square));
    REQUIRE(r.error.empty());
    REQUIRE(r.layout->blocks.size() == 1);
    for (int32_t n : r.divisions->n) CHECK(n == 10);
}

TEST_CASE("divisions pipeline: rotated and scaled copies of the known shapes get the same divisions") {
    int32_t copies = 0, matched = 0;
    for (const Known& k : known_shapes(0.1)) {
        Run base(cbtest::render_cbg(k.spec));
        REQUIRE_MESSAGE(base.error.empty(), base.error);
        std::vector<int32_t> base_sorted(base.divisions->n.begin(), base.divisions->n.end());
        std::sort(base_sorted.begin(), base_sorted.end());
        for (double angle : {0.0, kPi / 6, 1.0}) {
            for (double scale : {1e-3, 0.5, 1e3}) {
                const std::string name = k.name;
                CAPTURE(name);
                CAPTURE(angle);
                CAPTURE(scale);
                const Vec2 shift{0.25 * scale, -0.5 * scale};
                Run r(cbtest::render_cbg(cbtest::transformed(k.spec, scale, angle, shift)));
                REQUIRE_MESSAGE(r.error.empty(), r.stage << ": " << r.error);
                ++copies;
                CHECK(problems(*r.layout, *r.divisions, *r.metric) == "");
                CHECK(r.divisions->status == DivisionStatus::optimal);
                REQUIRE(r.layout->arcs.size() == base.layout->arcs.size());
                // Where the layout is the original's, mapped, the same division numbers arc by
                // arc. The disk's five blocks may come out turned, and then its arcs are others.
                const std::vector<int32_t> match = match_arcs(*base.layout, *r.layout, scale, angle, shift, 1e-3);
                if (std::count(match.begin(), match.end(), -1) > 0) {
                    CHECK(name == "disk");
                    continue;
                }
                ++matched;
                for (std::size_t e = 0; e < match.size(); ++e) {
                    CAPTURE(e);
                    CHECK(r.divisions->n[std::size_t(match[e])] == base.divisions->n[e]);
                    CHECK(r.divisions->target[std::size_t(match[e])] == doctest::Approx(base.divisions->target[e]).epsilon(1e-6));
                }
                std::vector<int32_t> sorted(r.divisions->n.begin(), r.divisions->n.end());
                std::sort(sorted.begin(), sorted.end());
                CHECK(sorted == base_sorted);
                CHECK(r.divisions->objective == doctest::Approx(base.divisions->objective).epsilon(1e-6));
            }
        }
    }
    MESSAGE(copies << " similar copies, " << matched << " matched to the original arc by arc");
    CHECK(matched >= 27);
}

TEST_CASE("divisions pipeline: 200 seeded random domains with holes and features get valid divisions") {
    cbtest::Rng rng(777);
    int32_t runs = 0, failed = 0, invalid = 0, with_transitions = 0, with_zeros = 0, non_uniform = 0;
    Counts counts;
    std::string first_failure, first_problem;
    for (int k = 0; k < 200; ++k) {
        const uint64_t seed = rng.next();
        cbtest::Rng local(seed);
        cbtest::DomainSpec s = cbtest::random_pipeline_domain(local);
        Run r(cbtest::render_cbg(s));
        ++runs;
        if (!r.error.empty()) {
            ++failed;
            if (first_failure.empty()) first_failure = "seed " + std::to_string(seed) + ", " + r.stage + ": " + r.error;
            continue;
        }
        non_uniform += !r.metric->uniform();
        const Divisions& d = *r.divisions;
        const std::string p = problems(*r.layout, d, *r.metric, &counts);
        if (!p.empty()) {
            ++invalid;
            if (first_problem.empty()) first_problem = "seed " + std::to_string(seed) + ": " + p;
        }
        with_transitions += !d.transition_blocks.empty();
        with_zeros += d.zero_segments > 0;
    }
    MESSAGE(runs << " random domains (" << non_uniform << " with metric samples): " << runs - failed << " with divisions, "
                 << counts.blocks << " blocks, " << counts.arcs << " arcs; " << counts.transitions << " transition blocks in "
                 << with_transitions << " layouts; " << counts.zeros << " zero arcs in " << with_zeros << " layouts, "
                 << counts.collapsed << " blocks collapsed to a line; " << counts.feasible << " stopped by the node limit; "
                 << counts.nodes << " nodes; largest relative deviation " << counts.max_deviation);
    if (!first_failure.empty()) MESSAGE(first_failure);
    if (!first_problem.empty()) MESSAGE(first_problem);
    CHECK(failed == 0);
    CHECK(invalid == 0);
    CHECK(non_uniform > 10);
}

namespace {

// A box with two square holes side by side, `gap` apart, the right one raised by a third of
// its side: the separatrices from the holes' facing corners cross the gap, and the block
// between them, bounded by the two facing hole sides, is gap wide.
cbtest::DomainSpec two_holes(double gap, double size) {
    cbtest::DomainSpec s;
    const double side = 1, lift = side / 3, margin = 1;
    const double ax0 = margin, ax1 = margin + side, bx0 = ax1 + gap, bx1 = bx0 + side;
    const double ay0 = margin, ay1 = margin + side, by0 = ay0 + lift, by1 = ay1 + lift;
    const double W = bx1 + margin, H = by1 + margin;
    s.outer = loop_of({{0, 0}, {W, 0}, {W, H}, {0, H}});
    s.holes.push_back(loop_of({{ax0, ay0}, {ax0, ay1}, {ax1, ay1}, {ax1, ay0}}));
    s.holes.push_back(loop_of({{bx0, by0}, {bx0, by1}, {bx1, by1}, {bx1, by0}}));
    s.size = size;
    return s;
}

// Blocks whose two opposite sides (d and d + 2) are both interior arcs only, each side's
// target below `short_target`: blocks that span a narrow gap.
struct Thin {
    int32_t block, direction;
};
std::vector<Thin> thin_blocks(const Layout& l, const Divisions& d, double short_target) {
    std::vector<Thin> out;
    for (int32_t b = 0; b < int32_t(l.blocks.size()); ++b)
        for (int32_t dir = 0; dir < 2; ++dir) {
            bool thin = true;
            for (int32_t s : {dir, dir + 2}) {
                double t = 0;
                for (int32_t e : side_arcs(l, l.blocks[std::size_t(b)], s)) {
                    t += d.target[std::size_t(e)];
                    thin = thin && l.arcs[std::size_t(e)].kind == ArcKind::interior;
                }
                thin = thin && t < short_target;
            }
            if (thin) out.push_back({b, dir});
        }
    return out;
}

}  // namespace

TEST_CASE("divisions pipeline: a thin block between two nearly touching holes collapses to a line") {
    const double size = 0.25;
    SUBCASE("a gap of a fiftieth of the target size") {
        Run r(cbtest::render_cbg(two_holes(size / 50, size)));
        REQUIRE_MESSAGE(r.error.empty(), r.stage << ": " << r.error);
        const Layout& l = *r.layout;
        const Divisions& d = *r.divisions;
        CHECK(problems(l, d, *r.metric) == "");
        const std::vector<Thin> thin = thin_blocks(l, d, 0.5);
        MESSAGE(l.blocks.size() << " blocks, " << thin.size() << " spanning the gap, " << d.zero_segments << " zero arcs, "
                                << d.transition_blocks.size() << " transition blocks");
        REQUIRE(!thin.empty());
        for (const Thin& t : thin) {
            CAPTURE(t.block);
            const LayoutBlock& b = l.blocks[std::size_t(t.block)];
            // Its long sides hold the facing sides of the two holes (and the separatrices that
            // continue them across the gap's ends).
            int32_t holes_seen = 0;
            for (int32_t s : {t.direction + 1, (t.direction + 3) % 4}) {
                double length = 0;
                int32_t hole = -1;
                for (int32_t e : side_arcs(l, b, s)) {
                    const LayoutArc& a = l.arcs[std::size_t(e)];
                    if (a.kind == ArcKind::boundary && a.ref >= 1) hole = a.ref;
                    length += polyline_length(l, e);
                }
                MESSAGE("long side " << s << ": " << length << " long, on hole " << hole << ", " << side_sum(l, d, b, s)
                                     << " divisions");
                CHECK(length > 0.5);
                CHECK(hole >= 1);
                holes_seen |= hole >= 1 ? 1 << hole : 0;
            }
            CHECK(holes_seen == ((1 << 1) | (1 << 2)));
            for (int32_t s : {t.direction, t.direction + 2})
                for (int32_t e : side_arcs(l, b, s))
                    MESSAGE("short side " << s << ": arc " << e << " of length " << polyline_length(l, e) << ", target "
                                          << d.target[std::size_t(e)]);
            // Zero height: the short sides get no division, the long ones keep theirs.
            CHECK(side_sum(l, d, b, t.direction) == 0);
            CHECK(side_sum(l, d, b, t.direction + 2) == 0);
            CHECK(side_sum(l, d, b, t.direction + 1) >= 1);
            CHECK(side_sum(l, d, b, (t.direction + 3) % 4) >= 1);
            CHECK_FALSE(d.transition[std::size_t(t.block)]);
        }
        CHECK(d.zero_segments >= 2);
    }
    SUBCASE("the same holes two target sizes apart: nothing collapses") {
        Run r(cbtest::render_cbg(two_holes(2 * size, size)));
        REQUIRE_MESSAGE(r.error.empty(), r.stage << ": " << r.error);
        CHECK(problems(*r.layout, *r.divisions, *r.metric) == "");
        CHECK(thin_blocks(*r.layout, *r.divisions, 0.5).empty());
        CHECK(r.divisions->zero_segments == 0);
        // The block across the gap is there, its short sides about two divisions.
        const std::vector<Thin> gap = thin_blocks(*r.layout, *r.divisions, 3);
        REQUIRE(gap.size() == 1);
        const LayoutBlock& b = r.layout->blocks[std::size_t(gap[0].block)];
        for (int32_t s = 0; s < 4; ++s) CHECK(side_sum(*r.layout, *r.divisions, b, s) >= 1);
        CHECK(side_sum(*r.layout, *r.divisions, b, gap[0].direction) == 2);
    }
}

// A search whose LP bound cannot close the gap ends once its best divisions have stood for a
// fortieth of the node limit, not at the limit: the reproducer spent all 200,000
// nodes (52 s) on a bound that rose from 37.6 to 37.9 below its objective of 40.3.
TEST_CASE("divisions: a search whose best has stood for a fortieth of the node limit ends there") {
    const std::string text = cbtest::file_text(cbtest::aerofoil_root() + "/tests/data/cases/divisions_infeasible.cbg");
    crossblock::DivisionOptions options;
    const Run run(text, options);
    REQUIRE_MESSAGE(run.stage.empty(), run.error);
    const Divisions& d = *run.divisions;
    CHECK(d.status == DivisionStatus::feasible);
    CHECK(d.nodes < options.max_nodes / 20);
    CHECK(d.bound <= d.objective);
    // Twice the limit waits twice as long for a better solution, and finds none here.
    crossblock::DivisionOptions twice;
    twice.max_nodes = 2 * options.max_nodes;
    const Run longer(text, twice);
    REQUIRE(longer.stage.empty());
    CHECK(longer.divisions->nodes > d.nodes + options.max_nodes / 40 / 2);
    CHECK(longer.divisions->objective == doctest::Approx(d.objective).epsilon(1e-12));
    CHECK(longer.divisions->bound >= d.bound);
}
