// A small mixed-integer program with convex piecewise-linear integer unknowns, solved by best-bound branch and bound over dual-simplex LP relaxations (paper §7).
#pragma once
#include <cstdint>
#include <memory_resource>
#include <vector>

namespace crossblock {

// minimise constant + c.x subject to A x = rhs and lo <= x <= hi, where x are LP columns.
// Integer unknown u is base[u] plus the sum of its pieces, the columns
// [first[u], first[u] + count[u]) with lo = 0: a convex piecewise-linear cost of an integer,
// each piece one linear stretch of it, costs ascending so that an optimum fills them in order.
// Columns in no unknown are continuous (slacks).
struct IntegerProgram {
    explicit IntegerProgram(std::pmr::memory_resource* m)
        : cost(m), hi(m), column_start(1, 0, m), entry_row(m), entry_value(m), rhs(m), base(m), first(m), count(m) {}
    int32_t rows = 0;
    double constant = 0;
    std::pmr::vector<double> cost, hi;              // per column (lo is 0)
    std::pmr::vector<int32_t> column_start;         // sparse columns: entries [column_start[j], column_start[j + 1])
    std::pmr::vector<int32_t> entry_row;
    std::pmr::vector<double> entry_value;
    std::pmr::vector<double> rhs;                   // per row
    std::pmr::vector<int64_t> base;                 // per unknown
    std::pmr::vector<int32_t> first, count;         // per unknown

    int32_t columns() const { return int32_t(cost.size()); }
    int32_t unknowns() const { return int32_t(base.size()); }
    // Appends a column with the given entries; returns its index.
    int32_t add_column(double cost_of, double upper, const int32_t* rows_of, const double* values, int32_t entries);
};

struct SearchLimits {
    int64_t max_nodes = 0;  // <= 0: none
    // The search also ends once the best solution has stood for this many nodes (<= 0: never):
    // where the LP bound cannot close the gap, more nodes only raise the bound a little.
    int64_t stall_nodes = 0;
    double deadline = 0;    // seconds on steady_clock; <= 0: none
};

enum class SearchStatus : uint8_t { optimal, feasible, infeasible, limit_without_solution };

struct SearchResult {
    explicit SearchResult(std::pmr::memory_resource* m) : value(m) {}
    SearchStatus status = SearchStatus::infeasible;
    std::pmr::vector<int64_t> value;  // per unknown, when a solution was found
    double objective = 0;             // constant + c.x of it
    double bound = 0;                 // proved lower bound on the optimum
    int64_t nodes = 0, pivots = 0;
};

// Best-bound branch and bound: each node's LP is solved by the dual simplex warm-started
// from its parent's basis; an unknown with a fractional value splits the node into
// value <= floor and value >= ceil; an incumbent comes from rounding each LP solution and
// from integral LP solutions. A node whose bound is within 1e-9 of the incumbent is pruned,
// so of solutions that close the first one found in the (deterministic) search order wins.
SearchResult solve_integer_program(const IntegerProgram& program, const SearchLimits& limits,
                                   std::pmr::memory_resource* memory);

// Seconds on the steady clock, for deadlines.
double steady_seconds();

}  // namespace crossblock
