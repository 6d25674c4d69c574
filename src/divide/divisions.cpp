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
    for (int32_t i = a.first; i + 1 < a.first + a.count; ++i) {
        const Vec2 p = layout.points[std::size_t(i)], q = layout.points[std::size_t(i + 1)];
        const Vec2 d = q - p;
        const double length = std::sqrt(d.x * d.x + d.y * d.y);
        if (length == 0) continue;
        if (metric.uniform()) {
            sum += length / metric.uniform_size();
            continue;
        }
        // sqrt(t^T M t) at the piece's middle: the sizes across and along the metric's axes.
        const MetricValue m = metric.at({0.5 * (p.x + q.x), 0.5 * (p.y + q.y)});
        const double phi = std::atan2(d.y, d.x) - m.angle;
        const double c = std::cos(phi) / m.h1, s = std::sin(phi) / m.h2;
        sum += length * std::sqrt(c * c + s * s);
    }
    return sum;
}

// Below half a division an arc is thinner than the mesh can show: zero is allowed there.
// Above it a zero would cost no more than one division of error, |0 - T| / T = 1, however
// long the arc, and collapse blocks that are not thin at all: merging their corners would
// move vertices by more than the target size and fold the quads round them.
constexpr double kCollapsibleTarget = 0.5;

DivisionProblem division_problem(const Layout& layout, const Metric& metric, std::pmr::memory_resource* memory) {
    DivisionProblem p(memory);
    const std::size_t n = layout.arcs.size();
    p.target.resize(n);
    p.lower.resize(n);
    p.upper.resize(n);
    double total = 0;
    for (std::size_t e = 0; e < n; ++e) {
        p.target[e] = arc_target(layout, int32_t(e), metric);
        p.lower[e] = layout.arcs[e].kind == ArcKind::interior && p.target[e] < kCollapsibleTarget ? 0 : 1;
        total += std::max(p.target[e], 1.0);
    }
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
            std::max(d.max_relative_deviation, std::fabs(d.n[e] - d.target[e]) * division_weight(d.target[e]));
        d.zero_segments += d.n[e] == 0;
    }
    d.components = s.components;
    d.nodes = s.nodes;
    d.pivots = s.pivots;
    return d;
}

}  // namespace crossblock
