// Best-bound branch and bound over dual-simplex relaxations, for the division problem (paper §7).
#include "divide/integer_program.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <queue>

#include "divide/dual_simplex.hpp"

namespace crossblock {

double steady_seconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

int32_t IntegerProgram::add_column(double cost_of, double upper, const int32_t* rows_of, const double* values,
                                   int32_t entries) {
    cost.push_back(cost_of);
    hi.push_back(upper);
    for (int32_t k = 0; k < entries; ++k) {
        entry_row.push_back(rows_of[k]);
        entry_value.push_back(values[k]);
    }
    column_start.push_back(int32_t(entry_row.size()));
    return columns() - 1;
}

namespace {

constexpr double kIntegral = 1e-7;  // an unknown this near an integer is that integer

double prune_tolerance(double incumbent) { return 1e-9 * std::max(1.0, std::fabs(incumbent)); }

// A node is its parent plus one bound on one unknown; its LP bound is its parent's.
struct Node {
    int32_t parent = -1;
    int32_t unknown = -1;
    int64_t lo = 0, hi = 0;  // the unknown's new range
    double bound = -std::numeric_limits<double>::infinity();
    int32_t basis = -1;      // slot of the parent's final basis, -1 at the root
};

struct OpenNode {
    double bound;
    int32_t id;
    // Least bound first; of equal bounds the newest, so that a dive goes on from the
    // tableau it just left.
    bool operator<(const OpenNode& o) const { return bound != o.bound ? bound > o.bound : id < o.id; }
};

class Search {
public:
    Search(const IntegerProgram& p, const SearchLimits& limits, std::pmr::memory_resource* m)
        : p_(p), limits_(limits), lp_(p, m), nodes_(m), bases_(m), basis_users_(m), free_bases_(m),
          open_(std::less<OpenNode>(), std::pmr::vector<OpenNode>(m)), lo_(m), hi_(m), range_lo_(m), range_hi_(m),
          value_(m), residual_(std::size_t(p.rows), 0.0, m), is_piece_(std::size_t(p.columns()), 0, m), result_(m) {}

    SearchResult run();

private:
    void node_ranges(int32_t id);
    void column_bounds();
    bool try_incumbent(const int64_t* values);
    int32_t store_basis();
    void release_basis(int32_t slot);

    const IntegerProgram& p_;
    SearchLimits limits_;
    DualSimplex lp_;
    std::pmr::vector<Node> nodes_;
    std::pmr::vector<int32_t> bases_;        // slots of p_.rows basic columns each
    std::pmr::vector<int32_t> basis_users_;  // per slot: open children still to use it
    std::pmr::vector<int32_t> free_bases_;
    std::priority_queue<OpenNode, std::pmr::vector<OpenNode>> open_;
    std::pmr::vector<double> lo_, hi_;              // per column, of the node at hand
    std::pmr::vector<int64_t> range_lo_, range_hi_; // per unknown, of the node at hand
    std::pmr::vector<int64_t> value_;
    std::pmr::vector<double> residual_;    // try_incumbent's per row
    std::pmr::vector<uint8_t> is_piece_;   // try_incumbent's per column
    SearchResult result_;
    double incumbent_ = std::numeric_limits<double>::infinity();
    int64_t incumbent_node_ = 0;  // the node count when incumbent_ was last improved
};

// An unknown's range at a node: the tightest of the bounds on the path to the root.
void Search::node_ranges(int32_t id) {
    for (int32_t u = 0; u < p_.unknowns(); ++u) {
        range_lo_[std::size_t(u)] = p_.base[std::size_t(u)];
        double span = 0;
        for (int32_t k = 0; k < p_.count[std::size_t(u)]; ++k) span += p_.hi[std::size_t(p_.first[std::size_t(u)] + k)];
        range_hi_[std::size_t(u)] = p_.base[std::size_t(u)] + int64_t(std::floor(span + kIntegral));
    }
    for (; id >= 0; id = nodes_[std::size_t(id)].parent) {
        const Node& n = nodes_[std::size_t(id)];
        if (n.unknown < 0) continue;
        range_lo_[std::size_t(n.unknown)] = std::max(range_lo_[std::size_t(n.unknown)], n.lo);
        range_hi_[std::size_t(n.unknown)] = std::min(range_hi_[std::size_t(n.unknown)], n.hi);
    }
}

// lo <= base + sum of pieces <= hi, as bounds on the pieces: those below lo full, those
// above hi empty. With costs ascending that loses no optimum of the sum-constrained LP.
void Search::column_bounds() {
    std::fill(lo_.begin(), lo_.end(), 0.0);
    std::copy(p_.hi.begin(), p_.hi.end(), hi_.begin());
    for (int32_t u = 0; u < p_.unknowns(); ++u) {
        double start = double(p_.base[std::size_t(u)]);
        for (int32_t k = 0; k < p_.count[std::size_t(u)]; ++k) {
            const std::size_t j = std::size_t(p_.first[std::size_t(u)] + k);
            const double length = p_.hi[j];
            lo_[j] = std::clamp(double(range_lo_[std::size_t(u)]) - start, 0.0, length);
            hi_[j] = std::clamp(double(range_hi_[std::size_t(u)]) - start, 0.0, length);
            start += length;
        }
    }
}

// Integer values of the unknowns are a solution if every row can be met, a row's continuous
// column (a slack, at most one per row) taking up what the unknowns leave.
bool Search::try_incumbent(const int64_t* values) {
    std::pmr::vector<double>& residual = residual_;
    std::copy(p_.rhs.begin(), p_.rhs.end(), residual.begin());
    std::fill(is_piece_.begin(), is_piece_.end(), 0);
    double z = p_.constant;
    for (int32_t u = 0; u < p_.unknowns(); ++u) {
        double left = double(values[u] - p_.base[std::size_t(u)]);
        for (int32_t k = 0; k < p_.count[std::size_t(u)]; ++k) {
            const std::size_t j = std::size_t(p_.first[std::size_t(u)] + k);
            const double x = std::clamp(left, 0.0, p_.hi[j]);
            left -= x;
            is_piece_[j] = 1;
            z += p_.cost[j] * x;
            for (int32_t e = p_.column_start[j]; e < p_.column_start[j + 1]; ++e)
                residual[std::size_t(p_.entry_row[std::size_t(e)])] -= p_.entry_value[std::size_t(e)] * x;
        }
        if (left > kIntegral) return false;
    }
    for (int32_t j = 0; j < p_.columns(); ++j) {
        if (is_piece_[std::size_t(j)]) continue;
        const int32_t e = p_.column_start[std::size_t(j)];  // a slack: one entry
        const std::size_t row = std::size_t(p_.entry_row[std::size_t(e)]);
        const double x = residual[row] / p_.entry_value[std::size_t(e)];
        if (x < -kIntegral || x > p_.hi[std::size_t(j)] + kIntegral) return false;
        z += p_.cost[std::size_t(j)] * x;
        residual[row] = 0;
    }
    for (double r : residual)
        if (std::fabs(r) > kIntegral) return false;
    if (z >= incumbent_ - prune_tolerance(incumbent_)) return false;
    incumbent_ = z;
    incumbent_node_ = result_.nodes;
    result_.value.assign(values, values + p_.unknowns());
    return true;
}

int32_t Search::store_basis() {
    int32_t slot;
    if (!free_bases_.empty()) slot = free_bases_.back(), free_bases_.pop_back();
    else {
        slot = int32_t(basis_users_.size());
        basis_users_.push_back(0);
        bases_.resize(bases_.size() + std::size_t(p_.rows));
    }
    std::copy(lp_.basis(), lp_.basis() + p_.rows, bases_.begin() + std::ptrdiff_t(slot) * p_.rows);
    basis_users_[std::size_t(slot)] = 2;
    return slot;
}

void Search::release_basis(int32_t slot) {
    if (slot >= 0 && --basis_users_[std::size_t(slot)] == 0) free_bases_.push_back(slot);
}

SearchResult Search::run() {
    lo_.resize(std::size_t(p_.columns()));
    hi_.resize(std::size_t(p_.columns()));
    range_lo_.resize(std::size_t(p_.unknowns()));
    range_hi_.resize(std::size_t(p_.unknowns()));
    value_.resize(std::size_t(p_.unknowns()));
    nodes_.push_back(Node{});
    open_.push({nodes_[0].bound, 0});
    int32_t last_solved = -1;  // the node whose final tableau the simplex holds
    bool stopped = false;
    double open_bound = std::numeric_limits<double>::infinity();
    while (!open_.empty()) {
        const OpenNode top = open_.top();
        if (top.bound >= incumbent_ - prune_tolerance(incumbent_)) break;  // best-bound: nothing left can win
        const bool stalled = limits_.stall_nodes > 0 && incumbent_ < std::numeric_limits<double>::infinity() &&
                             result_.nodes - incumbent_node_ >= limits_.stall_nodes;
        if ((limits_.max_nodes > 0 && result_.nodes >= limits_.max_nodes) || stalled ||
            (limits_.deadline > 0 && steady_seconds() > limits_.deadline)) {
            stopped = true;
            open_bound = top.bound;
            break;
        }
        open_.pop();
        const Node node = nodes_[std::size_t(top.id)];
        ++result_.nodes;
        node_ranges(top.id);
        column_bounds();
        if (node.parent >= 0 && node.parent != last_solved)
            lp_.load_basis(&bases_[std::size_t(node.basis) * std::size_t(p_.rows)]);
        release_basis(node.basis);
        lp_.set_bounds(lo_.data(), hi_.data());
        last_solved = top.id;
        if (lp_.solve() == LpStatus::infeasible) continue;
        const double z = p_.constant + lp_.objective();
        if (z >= incumbent_ - prune_tolerance(incumbent_)) continue;
        // The most fractional unknown splits the node; ties go to the lower index.
        int32_t split = -1;
        double split_value = 0, most = kIntegral;
        for (int32_t u = 0; u < p_.unknowns(); ++u) {
            double v = double(p_.base[std::size_t(u)]);
            for (int32_t k = 0; k < p_.count[std::size_t(u)]; ++k) v += lp_.value(p_.first[std::size_t(u)] + k);
            value_[std::size_t(u)] = int64_t(std::llround(v));
            const double fraction = std::fabs(v - std::round(v));
            if (fraction > most + 1e-12) split = u, split_value = v, most = fraction;
        }
        if (split < 0) {  // integral: a solution
            try_incumbent(value_.data());
            continue;
        }
        try_incumbent(value_.data());  // the rounded LP solution, if it happens to fit
        const int32_t slot = store_basis();
        const int64_t down = int64_t(std::floor(split_value));
        for (int side = 0; side < 2; ++side) {
            Node child;
            child.parent = top.id;
            child.unknown = split;
            child.lo = side == 0 ? range_lo_[std::size_t(split)] : down + 1;
            child.hi = side == 0 ? down : range_hi_[std::size_t(split)];
            child.bound = z;
            child.basis = slot;
            nodes_.push_back(child);
            open_.push({z, int32_t(nodes_.size() - 1)});
        }
    }
    result_.pivots = lp_.pivots();
    const bool found = incumbent_ < std::numeric_limits<double>::infinity();
    result_.objective = found ? incumbent_ : 0;
    if (stopped) {
        result_.status = found ? SearchStatus::feasible : SearchStatus::limit_without_solution;
        result_.bound = std::min(open_bound, found ? incumbent_ : open_bound);
    } else {
        result_.status = found ? SearchStatus::optimal : SearchStatus::infeasible;
        result_.bound = found ? incumbent_ : 0;
    }
    return std::move(result_);
}

}  // namespace

SearchResult solve_integer_program(const IntegerProgram& program, const SearchLimits& limits,
                                   std::pmr::memory_resource* memory) {
    Search search(program, limits, memory);
    return search.run();
}

}  // namespace crossblock
