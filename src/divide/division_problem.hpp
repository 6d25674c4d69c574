// The integer division problem of a multiblock layout (paper §7, Fig. 21): unknowns, templates, objective.
#pragma once
#include <cstdint>
#include <memory_resource>
#include <vector>

namespace crossblock {

// One unknown N_e per segment (a piece of a block side between two layout nodes), with a
// target T_e and bounds lower <= N_e <= upper. Each block lists its four sides, side s being
// side_segments[side_start[4b + s] .. side_start[4b + s + 1]). The m x n grid template asks
// that side 0 sum to side 2 and side 1 to side 3; a transition template (below) asks less.
// Zero divisions are what lets a very thin block collapse (Fig. 22); a collapse is valid
// when every block keeps a division in at least one of its two directions (it may become a
// line, never a point), and the bounds (divisions.hpp) keep every loop and feature divided,
// so that no boundary is lost.
struct DivisionProblem {
    explicit DivisionProblem(std::pmr::memory_resource* m)
        : target(m), lower(m), upper(m), side_start(1, 0, m), side_segments(m) {}
    std::pmr::vector<double> target;
    std::pmr::vector<int32_t> lower, upper;
    std::pmr::vector<int32_t> side_start;
    std::pmr::vector<int32_t> side_segments;
    int32_t segments() const { return int32_t(target.size()); }
    int32_t blocks() const { return int32_t(side_start.size() - 1) / 4; }
};

// The objective: the sum over segments of division_cost(T_e, N_e). The paper's (after Tam
// and Armstrong) was |N_e - T_e| / T_e, linear on either side of the target: a chain of
// opposite sides then takes one of its targets whole, the shortest side's when it weighs most,
// so a block from a long side to a short one gets the short side's count on both, and cells
// on the long side many times the target size beside neighbours of the target size. Here the
// cost grows with the ratio r = N / T either way, as r + 1/r - 2 (0 at the target, the same
// for twice and half as many), so a chain of two takes about the geometric mean of their
// targets: both sides off by the same factor.
// The cost is that function at a ladder of integer corners (division_corners: 1, the
// integers round T, and T times the powers of 2), joined by straight lines, so that a linear
// program over the corners is exact; 2T at N = 0 (a collapse, below half a division).
constexpr int32_t kMaxDivisionCorners = 20;
int32_t division_corners(double target, int64_t* corners);  // ascending, distinct; returns how many
double division_cost(double target, int64_t n);
double division_objective(const DivisionProblem& problem, const int32_t* n);

// True when n meets the bounds and every block's m x n template (every block regular).
bool meets_grid_templates(const DivisionProblem& problem, const int32_t* n);

// The transition template: a block with a 3-5 singularity pair inside, the core of an edge
// dislocation. One grid line enters through one side and leaves through an adjacent one,
// so each pair of opposite sides differs by exactly one: |side0 - side2| = |side1 - side3| = 1
// (the four sides then have an even sum, as any quad mesh of a four-sided block needs).
// Its mesh is six grids round the pair: the 5-valent point W joins the 3-valent V and one
// point on each side, V one more point on each of the two longer sides. The grids' sizes
// w1 + w3 = one shorter side and w2 + w4 = the other need every side >= 2.
bool meets_transition_template(const DivisionProblem& problem, int32_t block, const int32_t* n);

enum class DivisionStatus : uint8_t {
    optimal,     // proved optimal (within 1e-9 of the bound)
    feasible,    // the node or time limit ended the search: the best found, with its gap
    infeasible,  // no solution, even with transition blocks: infeasible_blocks says where
};

struct DivisionOptions {
    int64_t max_nodes = 200000;  // branch-and-bound nodes over all components (each one's root counts even past it)
    double max_seconds = 0;      // > 0: wall-clock limit of the search
    bool transitions = true;     // where the grid templates conflict, try transition blocks
};

struct DivisionSolution {
    explicit DivisionSolution(std::pmr::memory_resource* m) : n(m), transition_blocks(m), infeasible_blocks(m) {}
    DivisionStatus status = DivisionStatus::optimal;
    std::pmr::vector<int32_t> n;                  // per segment
    std::pmr::vector<int32_t> transition_blocks;  // ascending: blocks given the transition template
    std::pmr::vector<int32_t> infeasible_blocks;  // ascending: the blocks of a chain no template set satisfies
    double objective = 0;  // division_objective of n
    double bound = 0;      // a proved lower bound on the objective (== objective when optimal)
    int64_t nodes = 0;     // branch-and-bound nodes explored, all components together
    int64_t pivots = 0;    // simplex pivots
    int32_t components = 0;  // independent sub-problems the templates split into
    bool unproven = false;   // infeasible only in that the node or time limit came before a solution
};

// Exact branch and bound over LP relaxations (divide/branch_and_bound.hpp). Minimises the
// objective over the grid templates; when they admit no solution, first minimises the
// number of transition blocks, then the objective with that many.
DivisionSolution solve_divisions(const DivisionProblem& problem, const DivisionOptions& options,
                                 std::pmr::memory_resource* memory);

}  // namespace crossblock
