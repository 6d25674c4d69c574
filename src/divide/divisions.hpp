// The divisions stage (paper §7, Fig. 21, 22): integer division numbers on every layout arc, from metric-length targets, by exact branch and bound.
#pragma once
#include <cstdint>
#include <memory_resource>
#include <vector>

#include "divide/division_problem.hpp"
#include "geometry/metric.hpp"
#include "layout/layout.hpp"

namespace crossblock {

// A segment is a piece of a block side between two layout nodes. Layout arcs run from node
// to node with no node inside, so segment e is arc e of the Layout.
struct Divisions {
    explicit Divisions(std::pmr::memory_resource* m)
        : target(m), n(m), transition(m), transition_blocks(m) {}
    std::pmr::vector<double> target;  // per arc: its metric length, the integral of 1/h along it
    std::pmr::vector<int32_t> n;      // per arc: the division number solved for it
    std::pmr::vector<uint8_t> transition;         // per block: 1 if it has the transition template
    std::pmr::vector<int32_t> transition_blocks;  // ascending
    DivisionStatus status = DivisionStatus::optimal;  // optimal or feasible, never infeasible
    double objective = 0;      // division_objective of n
    double bound = 0;          // proved lower bound; gap = objective - bound
    double max_relative_deviation = 0;  // max over arcs of |n - target| / max(target, 1)
    int32_t zero_segments = 0;  // arcs with n = 0 (of collapsed blocks, or a landing merged into a corner)
    int32_t components = 0;     // independent chains of the templates
    int64_t nodes = 0;          // branch-and-bound nodes explored
    int64_t pivots = 0;         // simplex pivots
};

// The target of an arc: the integral over its polyline of the metric length of its tangent,
// sqrt(t^T M t) with M = R diag(1/h1^2, 1/h2^2) R^T (design §6), by the midpoint rule on each
// polyline piece; for a uniform metric, its length over h.
double arc_target(const Layout& layout, int32_t arc, const Metric& metric);

// The problem of a layout: one unknown per arc with its target, >= 0 where the arc may
// collapse (below half a division: an interior arc not joining two pieces of the input a tenth
// of a division apart or more nor a singular point to the input, or a loop or feature arc from
// a landing; never every arc of a
// feature, nor those of a loop under three divisions round, nor across a gap between two
// pieces of the input a tenth of a division wide or more), else >= 1, and at most the sum over
// all arcs of max(target, 1), rounded up: the solver needs every unknown boxed, and no optimum
// comes near that cap. docs/divisions.md says why each.
DivisionProblem division_problem(const Layout& layout, const Metric& metric, std::pmr::memory_resource* memory);

// division_problem, then solve_divisions. Infeasible (no template set satisfies a chain)
// throws Failure(Status::stage) naming the blocks of that chain, a point inside each: an
// unsolvable layout is an error, never a wrong mesh. Arcs e with keep_divided[e] != 0 (when
// given: one entry per arc) get n >= 1 even where they could collapse (the mesh stage asks
// for that where a collapse flattened its quads).
Divisions compute_divisions(const Layout& layout, const Metric& metric, const DivisionOptions& options,
                            std::pmr::memory_resource* memory, const std::pmr::vector<uint8_t>* keep_divided = nullptr);

}  // namespace crossblock
