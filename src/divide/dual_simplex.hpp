// A dense bounded dual simplex for the LP relaxations of an IntegerProgram (paper §7's division problem).
#pragma once
#include <cstdint>
#include <memory_resource>
#include <vector>

#include "divide/integer_program.hpp"

namespace crossblock {

enum class LpStatus : uint8_t { optimal, infeasible };

// min c.x subject to A x = rhs, lo <= x <= hi, on the explicit tableau B^-1 A. Every column
// is boxed, so any basis is made dual feasible by putting each nonbasic column at the bound
// its reduced cost points to; the dual simplex then only has to restore primal feasibility.
// That is what a branch-and-bound child needs: its parent's optimal basis stays dual feasible
// when a bound moves. The start is one artificial column per row, fixed at 0, which the dual
// simplex drives out; rows that stay artificial are redundant.
// Pivoting: the leaving row is the most infeasible one; the entering column has the least
// ratio |d_j / alpha_j|, ties to the larger |alpha_j| (the exact-enough rule: never a tiny
// pivot when a sound one ties), then the lower index. After many pivots without an optimum
// the rules become Bland's (lowest index), which cannot cycle.
class DualSimplex {
public:
    DualSimplex(const IntegerProgram& program, std::pmr::memory_resource* memory);

    // Bounds of every column for the next solve().
    void set_bounds(const double* lo, const double* hi);
    // Rebuilds the tableau from A with basic[r] (a column, or -1 for row r's artificial)
    // basic; a column that has become dependent is left out, its row artificial.
    void load_basis(const int32_t* basic);
    // From the current basis; throws Failure(Status::internal) if it does not end.
    LpStatus solve();

    double objective() const;  // c.x, without the program's constant
    double value(int32_t column) const { return x_[std::size_t(column)]; }
    const int32_t* basis() const { return basic_.data(); }  // per row: a column, or -1
    int64_t pivots() const { return pivots_; }

private:
    void reset_to_artificial();
    void pivot(int32_t row, int32_t column);
    void compute_values();

    const IntegerProgram& program_;
    int32_t m_, n_;
    std::pmr::vector<double> tableau_;  // m x n, row-major: B^-1 A
    std::pmr::vector<double> beta_;     // B^-1 rhs
    std::pmr::vector<double> reduced_;  // per column: c_j - c_B B^-1 a_j
    std::pmr::vector<double> lo_, hi_, x_;
    std::pmr::vector<double> row_value_;  // per row: its basic value
    std::pmr::vector<int32_t> basic_;   // per row: its basic column, -1 for its artificial
    std::pmr::vector<int32_t> row_of_;  // per column: the row it is basic in, or -1
    std::pmr::vector<uint8_t> at_upper_;
    std::pmr::vector<int32_t> nonzero_;  // pivot(): the pivot row's nonzero columns
    int64_t pivots_ = 0;
};

}  // namespace crossblock
