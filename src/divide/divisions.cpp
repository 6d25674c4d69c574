// The divisions stage (paper §7): metric-length targets on the layout's arcs, the problem of its blocks, the solve, and errors that name blocks.
#include "divide/divisions.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/failure.hpp"

namespace crossblock {

double arc_target(const Layout& layout, int32_t arc, const Metric& metric) {
    const LayoutArc& a = layout.arcs[std::size_t(arc)];
    double sum = 0;
    if (layout.on_surface()) {
        // Along the arc on the surface, in space (design §9). A surface takes no metric
        // samples, grades or layers (geometry/surface.hpp): its size is uniform.
        if (!metric.uniform())
            fail(Status::not_implemented, {}, "divisions: a non-uniform size on a surface is not implemented yet");
        for (int32_t i = a.first; i + 1 < a.first + a.count; ++i) {
            const Vec3 &p = layout.space_points[std::size_t(i)], &q = layout.space_points[std::size_t(i + 1)];
            const double dx = q.x - p.x, dy = q.y - p.y, dz = q.z - p.z;
            sum += std::sqrt(dx * dx + dy * dy + dz * dz);
        }
        return sum / metric.uniform_size();
    }
    for (int32_t i = a.first; i + 1 < a.first + a.count; ++i)
        sum += metric.length(layout.points[std::size_t(i)], layout.points[std::size_t(i + 1)]);
    return sum;
}

// Below half a division an arc is thinner than the mesh can show: zero is allowed there.
// Above it a zero would cost no more than one division of error, |0 - T| / T = 1, however
// long the arc, and collapse blocks that are not thin at all: merging their corners would
// move vertices by more than the target size and fold the quads round them.
constexpr double kCollapsibleTarget = 0.5;

namespace {

// A gap narrower than this many target sizes between two pieces of the input is below what
// the mesh can show: its two sides may become one line. A wider one keeps a division across
// (a quad across it is then at most ten times thinner than its neighbours, design §10).
constexpr double kMergeableGap = 0.1;

bool on_input(const LayoutNode& node) { return node.kind == NodeKind::corner || node.kind == NodeKind::landing; }

// Whether an arc may get no division: an interior arc below half a division, unless both its
// ends are on the input and a tenth of a division apart or more (a collapse would merge them,
// two pieces of the input), or it runs from a singular point to the input; a loop or feature
// arc too (a landing beside a corner or another landing: the thin block between its separatrix
// and the loop collapses onto the loop), but not one between two corners (the input's own
// segment, however short) nor a whole loop.
// A singular point merged into its landing or corner is a mesh vertex fixed on the loop with
// the quads of a point inside round it: the loop's 180° shared three or five ways beside
// vertices that cannot move, often flat. Kept a division off the loop, it is a vertex the
// smoother moves inward. Adversarial seeds 0-1199 meeting the contract: 1118 with the
// collapse, 1125 without; the first generator's 300: 288, 292.
bool collapsible(const Layout& layout, int32_t e, double target) {
    if (!(target < kCollapsibleTarget)) return false;
    const LayoutArc& a = layout.arcs[std::size_t(e)];
    const LayoutNode& from = layout.nodes[std::size_t(a.from)];
    const LayoutNode& to = layout.nodes[std::size_t(a.to)];
    if (a.kind == ArcKind::interior) {
        const bool singular_to_input = (from.kind == NodeKind::singularity && on_input(to)) ||
                                       (to.kind == NodeKind::singularity && on_input(from));
        return !singular_to_input && (!(on_input(from) && on_input(to)) || target < kMergeableGap);
    }
    if (a.from == a.to) return false;
    return from.kind != NodeKind::corner || to.kind != NodeKind::corner;
}

bool has_input_arc(const Layout& layout, const LayoutBlock& b, int32_t side) {
    for (int32_t i = b.side_start[side]; i < b.side_start[side + 1]; ++i)
        if (layout.arcs[std::size_t(layout.block_arcs[std::size_t(b.first + i)] >> 1)].kind != ArcKind::interior) return true;
    return false;
}

// A block with loop or feature arcs on two opposite sides keeps a division between them
// where they are kMergeableGap or more apart: a collapse would merge two pieces of the input
// (the sides of a thin gap) and the mesh would follow only one of them.
void keep_input_apart(const Layout& layout, DivisionProblem& p) {
    for (const LayoutBlock& b : layout.blocks)
        for (int32_t s = 0; s < 2; ++s) {
            if (!has_input_arc(layout, b, s) || !has_input_arc(layout, b, s + 2)) continue;
            for (int32_t across : {s + 1, (s + 3) % 4})
                for (int32_t i = b.side_start[across]; i < b.side_start[across + 1]; ++i) {
                    const std::size_t e = std::size_t(layout.block_arcs[std::size_t(b.first + i)] >> 1);
                    if (p.target[e] >= kMergeableGap) p.lower[e] = std::max(p.lower[e], 1);
                }
        }
}

// No boundary is lost: every feature keeps a division (where all of a short one's arcs
// could collapse, its longest may not), and a loop under kSmallLoop target sizes round keeps
// every arc, so that it stays a polygon rather than fold into a line or a point.
constexpr double kSmallLoop = 3;

void keep_every_curve(const Layout& layout, DivisionProblem& p, std::pmr::memory_resource* memory) {
    int32_t curves = 0;
    auto curve = [](const LayoutArc& a) { return 2 * a.ref + (a.kind == ArcKind::feature); };
    for (const LayoutArc& a : layout.arcs)
        if (a.kind != ArcKind::interior) curves = std::max(curves, curve(a) + 1);
    std::pmr::vector<int32_t> longest(std::size_t(curves), -1, memory);
    std::pmr::vector<double> round(std::size_t(curves), 0, memory);
    std::pmr::vector<uint8_t> kept(std::size_t(curves), 0, memory);
    for (std::size_t e = 0; e < layout.arcs.size(); ++e) {
        const LayoutArc& a = layout.arcs[e];
        if (a.kind == ArcKind::interior) continue;
        const std::size_t c = std::size_t(curve(a));
        kept[c] |= p.lower[e] > 0;
        round[c] += p.target[e];
        if (longest[c] < 0 || p.target[e] > p.target[std::size_t(longest[c])]) longest[c] = int32_t(e);
    }
    for (std::size_t e = 0; e < layout.arcs.size(); ++e) {
        const LayoutArc& a = layout.arcs[e];
        if (a.kind == ArcKind::boundary && round[std::size_t(curve(a))] < kSmallLoop) p.lower[e] = std::max(p.lower[e], 1);
    }
    for (std::size_t c = 0; c < longest.size(); ++c)
        if (longest[c] >= 0 && !kept[c]) p.lower[std::size_t(longest[c])] = 1;
}

}  // namespace

DivisionProblem division_problem(const Layout& layout, const Metric& metric, std::pmr::memory_resource* memory) {
    DivisionProblem p(memory);
    const std::size_t n = layout.arcs.size();
    p.target.resize(n);
    p.lower.resize(n);
    p.upper.resize(n);
    double total = 0;
    for (std::size_t e = 0; e < n; ++e) {
        p.target[e] = arc_target(layout, int32_t(e), metric);
        p.lower[e] = collapsible(layout, int32_t(e), p.target[e]) ? 0 : 1;
        total += std::max(p.target[e], 1.0);
    }
    keep_input_apart(layout, p);
    keep_every_curve(layout, p, memory);
    const double cap = std::min(std::ceil(total), 1e9);
    for (std::size_t e = 0; e < n; ++e) p.upper[e] = std::max(p.lower[e], int32_t(cap));
    for (const LayoutBlock& b : layout.blocks) {
        for (int32_t s = 0; s < 4; ++s) {
            for (int32_t i = b.side_start[s]; i < b.side_start[s + 1]; ++i)
                p.side_segments.push_back(layout.block_arcs[std::size_t(b.first + i)] / 2);
            p.side_start.push_back(int32_t(p.side_segments.size()));
        }
    }
    return p;
}

namespace {

// A point to name a block by: the mean of its corners.
Vec2 block_point(const Layout& layout, const LayoutBlock& b) {
    Vec2 sum{0, 0};
    for (int32_t c : b.corners) sum = sum + layout.nodes[std::size_t(c)].at;
    return {0.25 * sum.x, 0.25 * sum.y};
}

[[noreturn]] void fail_unsolvable(const Layout& layout, const DivisionSolution& s) {
    char blocks[320];
    int used = 0;
    const std::size_t shown = std::min<std::size_t>(s.infeasible_blocks.size(), 6);
    for (std::size_t i = 0; i < shown && used < int(sizeof blocks); ++i) {
        const int32_t b = s.infeasible_blocks[i];
        const Vec2 at = block_point(layout, layout.blocks[std::size_t(b)]);
        used += std::snprintf(blocks + used, sizeof blocks - std::size_t(used), "%s%d (near %.6g, %.6g)", i ? ", " : "", b,
                              at.x, at.y);
    }
    const char* more = s.infeasible_blocks.size() > shown ? ", ..." : "";
    if (s.unproven)
        fail(Status::stage, {}, "divisions: no solution found before the search limit for the chain of %zu blocks %s%s",
             s.infeasible_blocks.size(), blocks, more);
    fail(Status::stage, {},
         "divisions: no division numbers meet the templates of the %zu blocks %s%s, even with transition blocks",
         s.infeasible_blocks.size(), blocks, more);
}

}  // namespace

Divisions compute_divisions(const Layout& layout, const Metric& metric, const DivisionOptions& options,
                            std::pmr::memory_resource* memory, const std::pmr::vector<uint8_t>* keep_divided) {
    DivisionProblem problem = division_problem(layout, metric, memory);
    if (keep_divided)
        for (std::size_t e = 0; e < problem.lower.size() && e < keep_divided->size(); ++e)
            if ((*keep_divided)[e]) problem.lower[e] = std::max(problem.lower[e], 1);
    const DivisionSolution s = solve_divisions(problem, options, memory);
    if (s.status == DivisionStatus::infeasible) fail_unsolvable(layout, s);
    Divisions d(memory);
    d.target.assign(problem.target.begin(), problem.target.end());
    d.n.assign(s.n.begin(), s.n.end());
    d.transition.assign(layout.blocks.size(), 0);
    for (int32_t b : s.transition_blocks) d.transition[std::size_t(b)] = 1;
    d.transition_blocks.assign(s.transition_blocks.begin(), s.transition_blocks.end());
    d.status = s.status;
    d.objective = s.objective;
    d.bound = s.bound;
    for (std::size_t e = 0; e < d.n.size(); ++e) {
        d.max_relative_deviation =
            std::max(d.max_relative_deviation, std::fabs(d.n[e] - d.target[e]) / std::max(d.target[e], 1.0));
        d.zero_segments += d.n[e] == 0;
    }
    d.components = s.components;
    d.nodes = s.nodes;
    d.pivots = s.pivots;
    return d;
}

}  // namespace crossblock
