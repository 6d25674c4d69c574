// Division numbers by branch and bound (paper §7): chains of equal sides become one unknown, independent chains are solved apart, transition blocks where the grid templates conflict (Fig. 21).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "divide/division_problem.hpp"
#include "divide/integer_program.hpp"

namespace crossblock {

namespace {

// A component's search ends once its best divisions have stood for this share of the node
// limit (5,000 nodes of the default 200,000). The reproducer tests/data/cases/
// divisions_infeasible.cbg found its best before node 100 and then spent 199,000 nodes and
// 52 s raising the bound from 37.6 to 37.9 of 40.3; of the adversarial seeds 0-599, every
// search ends within 100 nodes.
constexpr int64_t kStallShare = 40;

struct UnionFind {
    explicit UnionFind(int32_t n, std::pmr::memory_resource* m) : parent(std::size_t(n), 0, m) {
        std::iota(parent.begin(), parent.end(), 0);
    }
    int32_t find(int32_t a) {
        while (parent[std::size_t(a)] != a) a = parent[std::size_t(a)] = parent[std::size_t(parent[std::size_t(a)])];
        return a;
    }
    void join(int32_t a, int32_t b) {
        a = find(a), b = find(b);
        if (a != b) parent[std::size_t(std::max(a, b))] = std::min(a, b);  // the root is the lowest index
    }
    std::pmr::vector<int32_t> parent;
};

enum class RowKind : uint8_t { direction0, direction1, keep };

// A linear row over classes: sum of coef * N_class (+ transition or slack columns) = rhs.
struct Row {
    int32_t block;
    RowKind kind;
    int32_t first, count;  // into Formulation::entries
};

struct Entry {
    int32_t unknown;  // a class
    int32_t coef;
};

// One way of writing the problem: which blocks may be transitions, which must keep a
// direction explicitly (division_problem.hpp); classes, rows and their components.
class Formulation {
public:
    Formulation(const DivisionProblem& p, const std::pmr::vector<uint8_t>& candidate,
                const std::pmr::vector<uint8_t>& keep, std::pmr::memory_resource* m);

    const DivisionProblem& p;
    const std::pmr::vector<uint8_t>& candidate;
    std::pmr::vector<int32_t> class_of;      // per segment
    std::pmr::vector<int32_t> member_start;  // per class: segments member[member_start[c] ..]
    std::pmr::vector<int32_t> members;
    std::pmr::vector<int64_t> class_lo, class_hi;
    std::pmr::vector<Row> rows;
    std::pmr::vector<Entry> entries;
    std::pmr::vector<int32_t> component_of;  // per class
    // Per component k: its classes component_classes[class_start[k] ..], ascending, and its
    // rows component_rows[row_start[k] ..], ascending.
    std::pmr::vector<int32_t> class_start, component_classes, row_start, component_rows;
    int32_t classes = 0, components = 0;

    int32_t component_of_row(const Row& r) const { return component_of[std::size_t(entries[std::size_t(r.first)].unknown)]; }

    // The blocks of a component that may take the transition template, ascending: those
    // with both direction rows. A block whose row vanished (opposite sides of the same
    // chains) has a difference of 0 there for any N, so it can be no dislocation.
    void transition_candidates(int32_t component, std::pmr::vector<int32_t>& out) const {
        out.clear();
        int32_t previous = -1, rows_of_block = 0;
        for (int32_t i = row_start[std::size_t(component)]; i < row_start[std::size_t(component + 1)]; ++i) {
            const Row& r = rows[std::size_t(component_rows[std::size_t(i)])];
            if (!candidate[std::size_t(r.block)] || r.kind == RowKind::keep) continue;
            rows_of_block = r.block == previous ? rows_of_block + 1 : 1;
            previous = r.block;
            if (rows_of_block == 2) out.push_back(r.block);
        }
    }

    double class_cost(int32_t c, int64_t v) const {
        double f = 0;
        for (int32_t i = member_start[std::size_t(c)]; i < member_start[std::size_t(c + 1)]; ++i) {
            const double t = p.target[std::size_t(members[std::size_t(i)])];
            f += division_cost(t, v);
        }
        return f;
    }

private:
    void add_row(int32_t block, RowKind kind, const int32_t* sides, const int32_t* signs, int32_t n_sides);
};

// The corners of a class's cost within its range, with the range's ends, ascending: the
// cost is straight between them.
void class_corners(const Formulation& f, int32_t c, std::pmr::vector<double>& points) {
    const int64_t lo = f.class_lo[std::size_t(c)], hi = f.class_hi[std::size_t(c)];
    points.assign({double(lo), double(hi)});
    int64_t corners[kMaxDivisionCorners];
    for (int32_t i = f.member_start[std::size_t(c)]; i < f.member_start[std::size_t(c + 1)]; ++i) {
        const int32_t count = division_corners(f.p.target[std::size_t(f.members[std::size_t(i)])], corners);
        for (int32_t k = 0; k < count; ++k)
            if (corners[k] > lo && corners[k] < hi) points.push_back(double(corners[k]));
    }
    std::sort(points.begin(), points.end());
    points.erase(std::unique(points.begin(), points.end()), points.end());
}

Formulation::Formulation(const DivisionProblem& problem, const std::pmr::vector<uint8_t>& candidate_blocks,
                         const std::pmr::vector<uint8_t>& keep, std::pmr::memory_resource* m)
    : p(problem), candidate(candidate_blocks), class_of(m), member_start(m), members(m), class_lo(m), class_hi(m),
      rows(m), entries(m), component_of(m), class_start(m), component_classes(m), row_start(m), component_rows(m) {
    auto side = [&](int32_t b, int32_t s, int32_t& first, int32_t& count) {
        first = p.side_start[std::size_t(4 * b + s)];
        count = p.side_start[std::size_t(4 * b + s + 1)] - first;
    };
    // Opposite sides of one segment each are one unknown: the chains of the m x n grid.
    UnionFind chains(p.segments(), m);
    for (int32_t b = 0; b < p.blocks(); ++b) {
        if (candidate[std::size_t(b)]) continue;
        for (int32_t d = 0; d < 2; ++d) {
            int32_t f0, c0, f2, c2;
            side(b, d, f0, c0);
            side(b, d + 2, f2, c2);
            if (c0 == 1 && c2 == 1) chains.join(p.side_segments[std::size_t(f0)], p.side_segments[std::size_t(f2)]);
        }
    }
    class_of.assign(std::size_t(p.segments()), -1);
    std::pmr::vector<int32_t> class_of_root(std::size_t(p.segments()), -1, m);
    for (int32_t e = 0; e < p.segments(); ++e) {
        int32_t& c = class_of_root[std::size_t(chains.find(e))];
        if (c < 0) c = classes++;
        class_of[std::size_t(e)] = c;
    }
    member_start.assign(std::size_t(classes + 1), 0);
    for (int32_t c : class_of) ++member_start[std::size_t(c + 1)];
    for (int32_t c = 0; c < classes; ++c) member_start[std::size_t(c + 1)] += member_start[std::size_t(c)];
    members.resize(std::size_t(p.segments()));
    {
        std::pmr::vector<int32_t> fill(member_start.begin(), member_start.end() - 1, m);
        for (int32_t e = 0; e < p.segments(); ++e) members[std::size_t(fill[std::size_t(class_of[std::size_t(e)])]++)] = e;
    }
    class_lo.assign(std::size_t(classes), std::numeric_limits<int64_t>::min());
    class_hi.assign(std::size_t(classes), std::numeric_limits<int64_t>::max());
    for (int32_t e = 0; e < p.segments(); ++e) {
        const std::size_t c = std::size_t(class_of[std::size_t(e)]);
        class_lo[c] = std::max<int64_t>(class_lo[c], p.lower[std::size_t(e)]);
        class_hi[c] = std::min<int64_t>(class_hi[c], p.upper[std::size_t(e)]);
    }
    const int32_t plus_minus[2] = {1, -1}, plus_plus[2] = {1, 1};
    for (int32_t b = 0; b < p.blocks(); ++b) {
        for (int32_t d = 0; d < 2; ++d) {
            const int32_t sides[2] = {d, d + 2};
            add_row(b, d == 0 ? RowKind::direction0 : RowKind::direction1, sides, plus_minus, 2);
        }
        if (keep[std::size_t(b)]) {
            const int32_t sides[2] = {0, 1};
            add_row(b, RowKind::keep, sides, plus_plus, 2);
        }
    }
    // Components: classes tied by a row. A transition candidate's rows (its parity row, a
    // side row each) tie every chain on its sides, those that cancelled out of its rows too.
    UnionFind tied(classes, m);
    for (const Row& r : rows)
        for (int32_t i = r.first; i < r.first + r.count; ++i)
            tied.join(entries[std::size_t(r.first)].unknown, entries[std::size_t(i)].unknown);
    for (int32_t b = 0; b < p.blocks(); ++b) {
        if (!candidate[std::size_t(b)]) continue;
        const int32_t first = p.side_start[std::size_t(4 * b)], end = p.side_start[std::size_t(4 * b + 4)];
        for (int32_t i = first; i < end; ++i)
            tied.join(class_of[std::size_t(p.side_segments[std::size_t(first)])],
                      class_of[std::size_t(p.side_segments[std::size_t(i)])]);
    }
    component_of.assign(std::size_t(classes), -1);
    std::pmr::vector<int32_t> component_of_root(std::size_t(classes), -1, m);
    for (int32_t c = 0; c < classes; ++c) {
        int32_t& k = component_of_root[std::size_t(tied.find(c))];
        if (k < 0) k = components++;
        component_of[std::size_t(c)] = k;
    }
    auto group = [&](auto key_of, int32_t n, std::pmr::vector<int32_t>& start, std::pmr::vector<int32_t>& items) {
        start.assign(std::size_t(components + 1), 0);
        for (int32_t i = 0; i < n; ++i) ++start[std::size_t(key_of(i) + 1)];
        for (int32_t k = 0; k < components; ++k) start[std::size_t(k + 1)] += start[std::size_t(k)];
        items.resize(std::size_t(n));
        std::pmr::vector<int32_t> fill(start.begin(), start.end() - 1, m);
        for (int32_t i = 0; i < n; ++i) items[std::size_t(fill[std::size_t(key_of(i))]++)] = i;
    };
    group([&](int32_t c) { return component_of[std::size_t(c)]; }, classes, class_start, component_classes);
    group([&](int32_t r) { return component_of_row(rows[std::size_t(r)]); }, int32_t(rows.size()), row_start, component_rows);
}

// sum over the listed sides of sign * N; zero coefficients dropped. A row left with none
// (two sides of one chain) is met by any N and is no row.
void Formulation::add_row(int32_t block, RowKind kind, const int32_t* sides, const int32_t* signs, int32_t n_sides) {
    Row row{block, kind, int32_t(entries.size()), 0};
    for (int32_t k = 0; k < n_sides; ++k) {
        const int32_t s = 4 * block + sides[k];
        for (int32_t i = p.side_start[std::size_t(s)]; i < p.side_start[std::size_t(s + 1)]; ++i) {
            const int32_t c = class_of[std::size_t(p.side_segments[std::size_t(i)])];
            auto it = std::find_if(entries.begin() + row.first, entries.end(), [&](const Entry& e) { return e.unknown == c; });
            if (it != entries.end()) it->coef += signs[k];
            else entries.push_back({c, signs[k]});
        }
    }
    entries.erase(std::remove_if(entries.begin() + row.first, entries.end(), [](const Entry& e) { return e.coef == 0; }),
                  entries.end());
    row.count = int32_t(entries.size()) - row.first;
    std::sort(entries.begin() + row.first, entries.end(), [](const Entry& a, const Entry& b) { return a.unknown < b.unknown; });
    if (row.count > 0) rows.push_back(row);
}

enum class Phase : uint8_t { deviation, fewest_transitions, deviation_with_transitions };

struct ComponentResult {
    SearchStatus status = SearchStatus::infeasible;
    double objective = 0, bound = 0;
    int64_t transitions = 0;
};

// Builds one component's IntegerProgram and solves it, writing class values and the
// transition blocks' flags.
class ComponentSolver {
public:
    ComponentSolver(const Formulation& f, std::pmr::memory_resource* m)
        : f_(f), memory_(m), local_(std::size_t(f.classes), -1, m) {}

    ComponentResult solve(int32_t component, Phase phase, int64_t transitions_allowed, const SearchLimits& limits,
                          std::pmr::vector<int64_t>& class_value, std::pmr::vector<uint8_t>& transition,
                          int64_t& nodes, int64_t& pivots);

private:
    const Formulation& f_;
    std::pmr::memory_resource* memory_;
    std::pmr::vector<int32_t> local_;  // per class: its unknown in the program
};

ComponentResult ComponentSolver::solve(int32_t component, Phase phase, int64_t transitions_allowed,
                                       const SearchLimits& limits, std::pmr::vector<int64_t>& class_value,
                                       std::pmr::vector<uint8_t>& transition, int64_t& nodes, int64_t& pivots) {
    const DivisionProblem& p = f_.p;
    IntegerProgram ip(memory_);
    std::pmr::vector<int32_t> classes(f_.component_classes.begin() + f_.class_start[std::size_t(component)],
                                      f_.component_classes.begin() + f_.class_start[std::size_t(component + 1)], memory_);
    std::pmr::vector<int32_t> row_ids(f_.component_rows.begin() + f_.row_start[std::size_t(component)],
                                      f_.component_rows.begin() + f_.row_start[std::size_t(component + 1)], memory_);
    std::pmr::vector<int32_t> candidates(memory_);
    for (std::size_t u = 0; u < classes.size(); ++u) local_[std::size_t(classes[u])] = int32_t(u);
    f_.transition_candidates(component, candidates);
    const bool with_transitions = phase != Phase::deviation;
    // Rows: the component's; per candidate a parity row and four side rows; a count row.
    const int32_t n_rows = int32_t(row_ids.size());
    const int32_t n_candidates = with_transitions ? int32_t(candidates.size()) : 0;
    const int32_t first_side_row = n_rows + n_candidates;
    ip.rows = first_side_row + 4 * n_candidates + (phase == Phase::deviation_with_transitions ? 1 : 0);
    ip.rhs.assign(std::size_t(ip.rows), 0.0);
    // The (class, row, coefficient) entries of the classes' columns, then grouped by class.
    struct ClassEntry {
        int32_t unknown, row, coef;
    };
    std::pmr::vector<ClassEntry> class_entries(memory_);
    for (int32_t k = 0; k < n_rows; ++k) {
        const Row& row = f_.rows[std::size_t(row_ids[std::size_t(k)])];
        if (row.kind == RowKind::keep) ip.rhs[std::size_t(k)] = 1;
        for (int32_t i = row.first; i < row.first + row.count; ++i)
            class_entries.push_back({local_[std::size_t(f_.entries[std::size_t(i)].unknown)], k, f_.entries[std::size_t(i)].coef});
    }
    for (int32_t k = 0; k < n_candidates; ++k)
        for (int32_t side = 0; side < 4; ++side) {
            const int32_t s = 4 * candidates[std::size_t(k)] + side;
            for (int32_t i = p.side_start[std::size_t(s)]; i < p.side_start[std::size_t(s + 1)]; ++i)
                class_entries.push_back({local_[std::size_t(f_.class_of[std::size_t(p.side_segments[std::size_t(i)])])],
                                         first_side_row + 4 * k + side, 1});
        }
    std::sort(class_entries.begin(), class_entries.end(), [](const ClassEntry& a, const ClassEntry& b) {
        return a.unknown != b.unknown ? a.unknown < b.unknown : a.row < b.row;
    });
    std::pmr::vector<int32_t> class_rows_start(classes.size() + 1, 0, memory_);
    std::pmr::vector<int32_t> class_rows(memory_);
    std::pmr::vector<double> class_coefs(memory_);
    for (std::size_t i = 0; i < class_entries.size(); ++i) {
        const ClassEntry& e = class_entries[i];
        if (i > 0 && class_entries[i - 1].unknown == e.unknown && class_entries[i - 1].row == e.row) {
            class_coefs.back() += e.coef;  // a segment twice on one side
            continue;
        }
        class_rows.push_back(e.row);
        class_coefs.push_back(e.coef);
        ++class_rows_start[std::size_t(e.unknown + 1)];
    }
    for (std::size_t c = 0; c < classes.size(); ++c) class_rows_start[c + 1] += class_rows_start[c];
    const bool cost_deviation = phase != Phase::fewest_transitions;
    std::pmr::vector<double> points(memory_);
    for (std::size_t u = 0; u < classes.size(); ++u) {
        const int32_t c = classes[u];
        const int64_t lo = f_.class_lo[std::size_t(c)];
        const int32_t* rows_of = &class_rows[std::size_t(class_rows_start[u])];
        const double* coefs = &class_coefs[std::size_t(class_rows_start[u])];
        const int32_t n_entries = class_rows_start[u + 1] - class_rows_start[u];
        for (int32_t k = 0; k < n_entries; ++k) ip.rhs[std::size_t(rows_of[k])] -= coefs[k] * double(lo);
        ip.base.push_back(lo);
        ip.first.push_back(ip.columns());
        // The cost's pieces: straight between the members' corners (division_corners), so the
        // LP's cost is the cost itself at every integer; the bounds are corners too.
        class_corners(f_, c, points);
        if (cost_deviation) ip.constant += f_.class_cost(c, lo);
        for (std::size_t k = 0; k + 1 < points.size(); ++k) {
            const double length = points[k + 1] - points[k];
            const double slope = (f_.class_cost(c, int64_t(points[k + 1])) - f_.class_cost(c, int64_t(points[k]))) / length;
            ip.add_column(cost_deviation ? slope : 0.0, length, rows_of, coefs, n_entries);
        }
        ip.count.push_back(ip.columns() - ip.first.back());
    }
    // A keep row's slack: side 0 + side 1 - slack = 1.
    double room = 0;
    for (int32_t c : classes) room += 2 * double(f_.class_hi[std::size_t(c)]);
    for (int32_t k = 0; k < n_rows; ++k)
        if (f_.rows[std::size_t(row_ids[std::size_t(k)])].kind == RowKind::keep) {
            const double minus_one = -1;
            ip.add_column(0.0, room, &k, &minus_one, 1);
        }
    // A transition candidate: side0 - side2 = p1 - m1, side1 - side3 = p2 - m2, and
    // p1 - m1 - p2 + m2 = 2 t - 2 with t in [0, 2]: both differences 0, or both +-1. As a
    // transition its sides are >= 2 (division_problem.hpp): side - 2 (p + m) - slack = 0.
    std::pmr::vector<int32_t> transition_unknowns(memory_);  // p1, m1, p2, m2 per candidate
    if (with_transitions) {
        const int32_t count_row = ip.rows - 1;
        for (std::size_t k = 0; k < candidates.size(); ++k) {
            const int32_t b = candidates[k];
            const int32_t parity = n_rows + int32_t(k);
            ip.rhs[std::size_t(parity)] = -2;
            int32_t direction_row[2] = {-1, -1};
            for (int32_t r = 0; r < n_rows; ++r) {
                const Row& row = f_.rows[std::size_t(row_ids[std::size_t(r)])];
                if (row.block == b && row.kind != RowKind::keep) direction_row[row.kind == RowKind::direction0 ? 0 : 1] = r;
            }
            for (int32_t d = 0; d < 2; ++d)
                for (int32_t sign = 1; sign >= -1; sign -= 2) {  // p then m
                    int32_t at[5];
                    double value[5];
                    int32_t n = 0;
                    if (direction_row[d] >= 0) at[n] = direction_row[d], value[n++] = -sign;
                    at[n] = parity, value[n++] = d == 0 ? sign : -sign;
                    at[n] = first_side_row + 4 * int32_t(k) + d, value[n++] = -2;
                    at[n] = first_side_row + 4 * int32_t(k) + d + 2, value[n++] = -2;
                    if (phase == Phase::deviation_with_transitions) at[n] = count_row, value[n++] = 1;
                    transition_unknowns.push_back(ip.unknowns());
                    ip.base.push_back(0);
                    ip.first.push_back(ip.add_column(phase == Phase::fewest_transitions ? 0.5 : 0.0, 1.0, at, value, n));
                    ip.count.push_back(1);
                }
            const double minus_two = -2, minus_one = -1;
            ip.base.push_back(0);
            ip.first.push_back(ip.add_column(0.0, 2.0, &parity, &minus_two, 1));
            ip.count.push_back(1);
            for (int32_t side = 0; side < 4; ++side) {
                const int32_t row = first_side_row + 4 * int32_t(k) + side;
                ip.add_column(0.0, room, &row, &minus_one, 1);
            }
        }
        if (phase == Phase::deviation_with_transitions) {
            ip.rhs[std::size_t(count_row)] = double(2 * transitions_allowed);
            const double one = 1;
            ip.add_column(0.0, double(2 * transitions_allowed), &count_row, &one, 1);
        }
    }
    const SearchResult s = solve_integer_program(ip, limits, memory_);
    nodes += s.nodes;
    pivots += s.pivots;
    ComponentResult out;
    out.status = s.status;
    out.objective = s.objective;
    out.bound = s.bound;
    if (s.status != SearchStatus::optimal && s.status != SearchStatus::feasible) return out;
    for (std::size_t u = 0; u < classes.size(); ++u) class_value[std::size_t(classes[u])] = s.value[u];
    for (std::size_t k = 0; k < candidates.size() && with_transitions; ++k) {
        const int64_t d0 = s.value[std::size_t(transition_unknowns[4 * k])] - s.value[std::size_t(transition_unknowns[4 * k + 1])];
        transition[std::size_t(candidates[k])] = d0 != 0;
        out.transitions += d0 != 0;
    }
    return out;
}

// The integer that minimises one class's convex cost over its range: the best of its corners,
// the cost being straight between them. `points` is scratch, reused from chain to chain so
// that the arena is not drawn on for each.
int64_t best_lone_value(const Formulation& f, int32_t c, std::pmr::vector<double>& points) {
    class_corners(f, c, points);
    int64_t best = f.class_lo[std::size_t(c)];
    double best_cost = std::numeric_limits<double>::infinity();
    for (double v : points) {
        const double cost = f.class_cost(c, int64_t(v));
        if (cost < best_cost) best = int64_t(v), best_cost = cost;
    }
    return best;
}

}  // namespace

DivisionSolution solve_divisions(const DivisionProblem& problem, const DivisionOptions& options,
                                 std::pmr::memory_resource* memory) {
    DivisionSolution out(memory);
    const int32_t n_blocks = problem.blocks();
    std::pmr::vector<uint8_t> candidate(std::size_t(n_blocks), 0, memory), keep(std::size_t(n_blocks), 0, memory);
    std::pmr::vector<uint8_t> transition(std::size_t(n_blocks), 0, memory);
    const double deadline = options.max_seconds > 0 ? steady_seconds() + options.max_seconds : 0;
    // Each pass solves every component; a pass may find blocks that collapsed to a point
    // (then they must keep a direction) or chains with no solution (then their blocks may
    // become transitions), and the next pass writes the problem again with those.
    for (int32_t pass = 0;; ++pass) {
        Formulation f(problem, candidate, keep, memory);
        std::pmr::vector<int64_t> class_value(std::size_t(f.classes), 0, memory);
        std::fill(transition.begin(), transition.end(), 0);
        std::pmr::vector<uint8_t> component_infeasible(std::size_t(f.components), 0, memory);
        double bound = 0;
        out.status = DivisionStatus::optimal;
        ComponentSolver solver(f, memory);
        std::pmr::vector<int32_t> candidates_of_component(memory);
        std::pmr::vector<double> lone_targets(memory);
        for (int32_t k = 0; k < f.components; ++k) {
            const int32_t* classes = &f.component_classes[std::size_t(f.class_start[std::size_t(k)])];
            const int32_t n_classes = f.class_start[std::size_t(k + 1)] - f.class_start[std::size_t(k)];
            const bool has_rows = f.row_start[std::size_t(k + 1)] > f.row_start[std::size_t(k)];
            bool empty_range = false;
            for (int32_t i = 0; i < n_classes; ++i)
                empty_range = empty_range || f.class_lo[std::size_t(classes[i])] > f.class_hi[std::size_t(classes[i])];
            f.transition_candidates(k, candidates_of_component);
            const bool has_candidates = !candidates_of_component.empty();
            if (empty_range) {
                component_infeasible[std::size_t(k)] = 1;
                continue;
            }
            if (!has_rows) {  // chains no row ties to another: each one's best integer directly
                for (int32_t i = 0; i < n_classes; ++i) {
                    const int32_t c = classes[i];
                    class_value[std::size_t(c)] = best_lone_value(f, c, lone_targets);
                    bound += f.class_cost(c, class_value[std::size_t(c)]);
                }
                continue;
            }
            SearchLimits limits;
            limits.max_nodes = std::max<int64_t>(1, options.max_nodes - out.nodes);
            limits.stall_nodes = std::max<int64_t>(1, options.max_nodes / kStallShare);
            limits.deadline = deadline;
            ComponentResult result;
            if (has_candidates) {
                // Fewest transition blocks first, then the best divisions with that many.
                result = solver.solve(k, Phase::fewest_transitions, 0, limits, class_value, transition, out.nodes, out.pivots);
                if (result.status == SearchStatus::optimal || result.status == SearchStatus::feasible) {
                    const int64_t allowed = result.transitions;
                    limits.max_nodes = std::max<int64_t>(1, options.max_nodes - out.nodes);
                    result = solver.solve(k, Phase::deviation_with_transitions, allowed, limits, class_value, transition,
                                          out.nodes, out.pivots);
                }
            } else {
                result = solver.solve(k, Phase::deviation, 0, limits, class_value, transition, out.nodes, out.pivots);
            }
            if (result.status == SearchStatus::infeasible || result.status == SearchStatus::limit_without_solution) {
                component_infeasible[std::size_t(k)] = 1;
                out.unproven = out.unproven || result.status == SearchStatus::limit_without_solution;
                continue;
            }
            if (result.status == SearchStatus::feasible) out.status = DivisionStatus::feasible;
            bound += result.bound;
        }
        out.components = f.components;
        out.n.assign(std::size_t(problem.segments()), 0);
        for (int32_t e = 0; e < problem.segments(); ++e)
            out.n[std::size_t(e)] = int32_t(class_value[std::size_t(f.class_of[std::size_t(e)])]);
        // Blocks of chains without a solution: transitions next pass, or the answer. A chain
        // is bad if it is in a component without a solution or on a side one of its rows
        // came from: a chain that cancelled out of a row (side 0 = {a, b}, side 2 = {b}) is
        // as much to blame, and one of its blocks may be the best transition.
        std::pmr::vector<uint8_t> bad_class(std::size_t(f.classes), 0, memory);
        for (int32_t c = 0; c < f.classes; ++c) bad_class[std::size_t(c)] = component_infeasible[std::size_t(f.component_of[std::size_t(c)])];
        for (const Row& r : f.rows) {
            if (!component_infeasible[std::size_t(f.component_of_row(r))]) continue;
            const int32_t d = r.kind == RowKind::direction1 ? 1 : 0;
            const int32_t sides[2] = {d, r.kind == RowKind::keep ? 1 : d + 2};
            for (int32_t s : sides)
                for (int32_t i = problem.side_start[std::size_t(4 * r.block + s)]; i < problem.side_start[std::size_t(4 * r.block + s + 1)]; ++i)
                    bad_class[std::size_t(f.class_of[std::size_t(problem.side_segments[std::size_t(i)])])] = 1;
        }
        bool again = false;
        std::pmr::vector<uint8_t> in_bad_chain(std::size_t(n_blocks), 0, memory);
        for (int32_t b = 0; b < n_blocks; ++b)
            for (int32_t i = problem.side_start[std::size_t(4 * b)]; i < problem.side_start[std::size_t(4 * b + 4)]; ++i)
                if (bad_class[std::size_t(f.class_of[std::size_t(problem.side_segments[std::size_t(i)])])]) in_bad_chain[std::size_t(b)] = 1;
        const bool any_bad = std::find(in_bad_chain.begin(), in_bad_chain.end(), 1) != in_bad_chain.end();
        if (any_bad) {
            bool grew = false;
            if (options.transitions && !out.unproven)
                for (int32_t b = 0; b < n_blocks; ++b)
                    if (in_bad_chain[std::size_t(b)] && !candidate[std::size_t(b)]) candidate[std::size_t(b)] = 1, grew = true;
            if (grew) continue;
            out.status = DivisionStatus::infeasible;
            for (int32_t b = 0; b < n_blocks; ++b)
                if (in_bad_chain[std::size_t(b)]) out.infeasible_blocks.push_back(b);
            out.transition_blocks.clear();
            return out;
        }
        // Blocks that collapsed to a point must keep a direction: write them in and solve again.
        for (int32_t b = 0; b < n_blocks; ++b) {
            int64_t sum = 0;
            for (int32_t i = problem.side_start[std::size_t(4 * b)]; i < problem.side_start[std::size_t(4 * b + 4)]; ++i)
                sum += out.n[std::size_t(problem.side_segments[std::size_t(i)])];
            if (sum == 0 && !keep[std::size_t(b)]) keep[std::size_t(b)] = 1, again = true;
        }
        if (again) continue;
        out.transition_blocks.clear();
        for (int32_t b = 0; b < n_blocks; ++b)
            if (transition[std::size_t(b)]) out.transition_blocks.push_back(b);
        out.objective = division_objective(problem, out.n.data());
        out.bound = out.status == DivisionStatus::optimal ? out.objective : std::min(bound, out.objective);
        return out;
    }
}

}  // namespace crossblock
