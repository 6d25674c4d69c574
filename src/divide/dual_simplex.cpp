// A dense bounded dual simplex (Dantzig's method run on the dual; Chvatal ch. 10 is the textbook picture).
#include "divide/dual_simplex.hpp"

#include <algorithm>
#include <cmath>

#include "core/failure.hpp"

namespace crossblock {

namespace {
constexpr double kPivotTolerance = 1e-9;
constexpr int64_t kRecomputeEvery = 64;  // pivots between values computed afresh
double feasibility_tolerance(double bound) { return 1e-9 * (1 + std::fabs(bound)); }
}  // namespace

DualSimplex::DualSimplex(const IntegerProgram& program, std::pmr::memory_resource* memory)
    : program_(program), m_(program.rows), n_(program.columns()),
      tableau_(std::size_t(m_) * std::size_t(n_), 0.0, memory), beta_(std::size_t(m_), 0.0, memory),
      reduced_(std::size_t(n_), 0.0, memory), lo_(std::size_t(n_), 0.0, memory), hi_(program.hi, memory),
      x_(std::size_t(n_), 0.0, memory), row_value_(std::size_t(m_), 0.0, memory), basic_(std::size_t(m_), -1, memory), row_of_(std::size_t(n_), -1, memory),
      at_upper_(std::size_t(n_), 0, memory), nonzero_(memory) {
    nonzero_.reserve(std::size_t(n_));
    reset_to_artificial();
}

void DualSimplex::reset_to_artificial() {
    std::fill(tableau_.begin(), tableau_.end(), 0.0);
    for (int32_t j = 0; j < n_; ++j)
        for (int32_t k = program_.column_start[std::size_t(j)]; k < program_.column_start[std::size_t(j + 1)]; ++k)
            tableau_[std::size_t(program_.entry_row[std::size_t(k)]) * std::size_t(n_) + std::size_t(j)] +=
                program_.entry_value[std::size_t(k)];
    std::copy(program_.rhs.begin(), program_.rhs.end(), beta_.begin());
    std::copy(program_.cost.begin(), program_.cost.end(), reduced_.begin());
    std::fill(basic_.begin(), basic_.end(), -1);
    std::fill(row_of_.begin(), row_of_.end(), -1);
}

void DualSimplex::set_bounds(const double* lo, const double* hi) {
    std::copy(lo, lo + n_, lo_.begin());
    std::copy(hi, hi + n_, hi_.begin());
}

void DualSimplex::load_basis(const int32_t* basic) {
    reset_to_artificial();
    for (int32_t r = 0; r < m_; ++r) {
        const int32_t j = basic[r];
        if (j < 0) continue;
        int32_t best = -1;
        double best_abs = kPivotTolerance;
        for (int32_t i = 0; i < m_; ++i) {
            const double a = std::fabs(tableau_[std::size_t(i) * std::size_t(n_) + std::size_t(j)]);
            if (basic_[std::size_t(i)] < 0 && a > best_abs) best = i, best_abs = a;
        }
        if (best >= 0) pivot(best, j);
    }
}

void DualSimplex::pivot(int32_t row, int32_t column) {
    const std::size_t n = std::size_t(n_);
    double* pivot_row = &tableau_[std::size_t(row) * n];
    const double inverse = 1.0 / pivot_row[column];
    // Only the pivot row's nonzeros change the others: the tableau stays sparse for long.
    nonzero_.clear();
    for (std::size_t j = 0; j < n; ++j)
        if (pivot_row[j] != 0) pivot_row[j] *= inverse, nonzero_.push_back(int32_t(j));
    pivot_row[column] = 1.0;
    beta_[std::size_t(row)] *= inverse;
    for (int32_t i = 0; i < m_; ++i) {
        if (i == row) continue;
        double* other = &tableau_[std::size_t(i) * n];
        const double factor = other[column];
        if (factor == 0) continue;
        for (int32_t j : nonzero_) other[j] -= factor * pivot_row[j];
        other[column] = 0.0;
        beta_[std::size_t(i)] -= factor * beta_[std::size_t(row)];
    }
    const double d = reduced_[std::size_t(column)];
    if (d != 0)
        for (int32_t j : nonzero_) reduced_[std::size_t(j)] -= d * pivot_row[j];
    reduced_[std::size_t(column)] = 0.0;
    const int32_t leaving = basic_[std::size_t(row)];
    if (leaving >= 0) row_of_[std::size_t(leaving)] = -1;
    basic_[std::size_t(row)] = column;
    row_of_[std::size_t(column)] = row;
    ++pivots_;
}

// Nonbasic columns sit at a bound; each row's basic value (a column's, or its artificial's)
// is what the row leaves for it.
void DualSimplex::compute_values() {
    for (int32_t j = 0; j < n_; ++j)
        if (row_of_[std::size_t(j)] < 0) x_[std::size_t(j)] = at_upper_[std::size_t(j)] ? hi_[std::size_t(j)] : lo_[std::size_t(j)];
    for (int32_t r = 0; r < m_; ++r) {
        const double* row = &tableau_[std::size_t(r) * std::size_t(n_)];
        double v = beta_[std::size_t(r)];
        for (int32_t j = 0; j < n_; ++j)
            if (row_of_[std::size_t(j)] < 0 && x_[std::size_t(j)] != 0) v -= row[j] * x_[std::size_t(j)];
        row_value_[std::size_t(r)] = v;
        if (basic_[std::size_t(r)] >= 0) x_[std::size_t(basic_[std::size_t(r)])] = v;
    }
}

LpStatus DualSimplex::solve() {
    // Dual feasibility: each nonbasic column at the bound its reduced cost points to.
    for (int32_t j = 0; j < n_; ++j)
        if (row_of_[std::size_t(j)] < 0) at_upper_[std::size_t(j)] = reduced_[std::size_t(j)] < 0 ? 1 : 0;
    const int64_t bland_after = pivots_ + 20 * int64_t(m_ + n_) + 100;
    const int64_t give_up = bland_after + 200 * int64_t(m_ + n_) + 1000;
    const std::size_t n = std::size_t(n_);
    compute_values();
    for (int64_t since_values = 0;; ++since_values) {
        if (since_values == kRecomputeEvery) compute_values(), since_values = 0;  // against drift
        const bool bland = pivots_ >= bland_after;
        // The leaving row: a basic value off its box (an artificial's box is [0, 0]).
        int32_t leave = -1;
        double worst = 0, leave_value = 0, leave_lo = 0, leave_hi = 0;
        for (int32_t r = 0; r < m_; ++r) {
            const int32_t j = basic_[std::size_t(r)];
            const double v = row_value_[std::size_t(r)];
            const double lo = j >= 0 ? lo_[std::size_t(j)] : 0, hi = j >= 0 ? hi_[std::size_t(j)] : 0;
            double off = 0;
            if (v < lo - feasibility_tolerance(lo)) off = lo - v;
            else if (v > hi + feasibility_tolerance(hi)) off = v - hi;
            if (off <= 0) continue;
            if (bland ? leave < 0 : off > worst) {
                worst = off, leave = r, leave_value = v, leave_lo = lo, leave_hi = hi;
                if (bland) break;
            }
        }
        if (leave < 0) return LpStatus::optimal;
        const bool rise = leave_value < leave_lo;  // the leaving value must go up to its lower bound
        const double* row = &tableau_[std::size_t(leave) * n];
        int32_t enter = -1;
        double best_ratio = 0, best_alpha = 0;
        for (int32_t j = 0; j < n_; ++j) {
            if (row_of_[std::size_t(j)] >= 0 || hi_[std::size_t(j)] <= lo_[std::size_t(j)]) continue;
            const double alpha = row[j];
            if (std::fabs(alpha) <= kPivotTolerance) continue;
            // x_B(leave) = beta - alpha x_j: a column at its lower bound can only rise.
            const bool up = !at_upper_[std::size_t(j)];
            const bool helps = rise ? (up ? alpha < 0 : alpha > 0) : (up ? alpha > 0 : alpha < 0);
            if (!helps) continue;
            const double d = up ? std::max(0.0, reduced_[std::size_t(j)]) : std::max(0.0, -reduced_[std::size_t(j)]);
            const double ratio = d / std::fabs(alpha);
            const bool better = enter < 0 || ratio < best_ratio - 1e-12 ||
                                (!bland && ratio <= best_ratio + 1e-12 && std::fabs(alpha) > best_alpha * (1 + 1e-9));
            if (better) enter = j, best_ratio = ratio, best_alpha = std::fabs(alpha);
        }
        if (enter < 0) return LpStatus::infeasible;
        // The step: the entering column moves until the leaving value reaches its bound.
        const double step = (leave_value - (rise ? leave_lo : leave_hi)) / row[enter];
        for (int32_t r = 0; r < m_; ++r) {
            const double alpha = tableau_[std::size_t(r) * n + std::size_t(enter)];
            if (alpha == 0) continue;
            row_value_[std::size_t(r)] -= alpha * step;
            if (basic_[std::size_t(r)] >= 0) x_[std::size_t(basic_[std::size_t(r)])] = row_value_[std::size_t(r)];
        }
        const int32_t leaving = basic_[std::size_t(leave)];
        if (leaving >= 0) {
            at_upper_[std::size_t(leaving)] = rise ? 0 : 1;
            x_[std::size_t(leaving)] = rise ? leave_lo : leave_hi;
        }
        x_[std::size_t(enter)] += step;
        row_value_[std::size_t(leave)] = x_[std::size_t(enter)];
        pivot(leave, enter);
        if (pivots_ > give_up)
            fail(Status::internal, {}, "divisions: the dual simplex did not end after %lld pivots (%d rows, %d columns)",
                 static_cast<long long>(pivots_), m_, n_);
    }
}

double DualSimplex::objective() const {
    double z = 0;
    for (int32_t j = 0; j < n_; ++j) z += program_.cost[std::size_t(j)] * x_[std::size_t(j)];
    return z;
}

}  // namespace crossblock
