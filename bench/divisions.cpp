// Benchmark of the divisions stage (paper §7, issue 6): layouts of about 100, 1,000 and 5,000 segments from real runs (a box with a jittered grid of holes), their division problems solved by branch and bound; prints the solver's figures and the pipeline's times, asserts nothing.
//
// Build: make build/bench/divisions
// Run:   build/bench/divisions            the default cases (below), about 10 s on 2 cores
//        build/bench/divisions all        also round holes at ~5,000 segments: a minute or two more
//                                         (the layout's narrow-pair snaps take most of it)
//        build/bench/divisions round|square KX KY [H]   one box [0,KX] x [0,KY] of KX x KY holes
//        --max-seconds S (with any of them): DivisionOptions::max_seconds, else DivisionOptions{}
// The target: optimal in under 1 s at 1,000 segments.
//
// A segment is a layout arc (divide/divisions.hpp), so the counts are set by the holes, not by
// the mesh: a round hole brings about 19 arcs (its singular points' separatrices), an axis-aligned
// square hole about 10 (its four corners'; the field has no singular point). The layout of round
// holes costs more than linear time in the separatrices (at 5,000 segments, 64 s here, against
// 1.5 s for the solve), so the default ~5,000 case has square holes.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory_resource>
#include <new>
#include <string>
#include <vector>

#include "core/failure.hpp"
#include "divide/division_problem.hpp"
#include "divide/divisions.hpp"
#include "field/cross_field.hpp"
#include "geometry/domain.hpp"
#include "geometry/metric.hpp"
#include "geometry/parse.hpp"
#include "layout/layout.hpp"
#include "layout/layout_stage.hpp"
#include "mesh/triangulate.hpp"
#include "../tests/division_refs.hpp"

namespace {

using Clock = std::chrono::steady_clock;

// The solver runs kRepeats times and the fastest is kept (this machine's speed drifts); a run
// slower than kRepeatLimitMs is not repeated, to keep the bench short. The pipeline before it
// (triangulate, field, layout) runs once: it only makes the input.
constexpr int kRepeats = 3;
constexpr double kRepeatLimitMs = 5000;
constexpr double kTargetMs = 1000;  // the target at ~1,000 segments
constexpr double kPi = 3.14159265358979323846;
double g_max_seconds = 0;  // DivisionOptions::max_seconds; 0 (DivisionOptions{}) unless --max-seconds

double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// splitmix64: the same jitter with every standard library (std's distributions are not specified).
struct Jitter {
    uint64_t state;
    double next() {  // uniform in [-1, 1)
        uint64_t z = (state += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        z ^= z >> 31;
        return double(z >> 11) * (2.0 / 9007199254740992.0) - 1;
    }
};

enum class Holes { round, square };

struct Case {
    Holes holes = Holes::round;
    int kx = 0, ky = 0;  // the box [0, kx] x [0, ky], one hole per unit cell
    double h = 0.1;      // uniform target size
    int nominal = 0;     // the segment count aimed at (0: a case from the command line)
};

const char* holes_name(Holes holes) { return holes == Holes::round ? "round" : "square"; }

// A hole in each unit cell, its centre moved up to 0.12 from the cell's and its size varied:
// circles of radius 0.25 (1 +- 0.2), axis-aligned rectangles of half-sides 0.25 (1 +- 0.3).
// At most 0.445 from the cell's centre, so holes keep 0.11 apart and off the box.
std::string domain_text(const Case& c) {
    std::string text = "crossblock 1\n";
    char line[200];
    std::snprintf(line, sizeof line, "size %.17g\nrect 0 0 %d %d\n", c.h, c.kx, c.ky);
    text += line;
    Jitter jitter{uint64_t(c.kx) * 1000003u + uint64_t(c.ky) * 7919u + (c.holes == Holes::round ? 1 : 2)};
    for (int i = 0; i < c.kx; ++i)
        for (int j = 0; j < c.ky; ++j) {
            const double cx = i + 0.5 + 0.12 * jitter.next(), cy = j + 0.5 + 0.12 * jitter.next();
            if (c.holes == Holes::round) {
                const double r = 0.25 * (1 + 0.2 * jitter.next());
                const int points = std::max(32, int(std::ceil(2 * kPi * r / c.h)));
                std::snprintf(line, sizeof line, "circle %.9g %.9g %.9g %d\n", cx, cy, r, points);
            } else {
                const double a = 0.25 * (1 + 0.3 * jitter.next()), b = 0.25 * (1 + 0.3 * jitter.next());
                std::snprintf(line, sizeof line, "rect %.9g %.9g %.9g %.9g\n", cx - a, cy - b, cx + a, cy + b);
            }
            text += line;
        }
    return text;
}

struct Row {
    Case c;
    bool ok = false;
    std::string error;  // the stage that threw and its message
    // pipeline
    int32_t triangles = 0, blocks = 0, segments = 0;
    bool blocks_valid = false;
    double triangulate_ms = 0, field_ms = 0, layout_ms = 0;
    // divisions
    int runs = 0;
    double problem_ms = 0, solve_ms = 0, divisions_ms = 0;
    crossblock::DivisionStatus status = crossblock::DivisionStatus::optimal;
    double objective = 0, bound = 0, max_dev = 0;
    int64_t nodes = 0, pivots = 0;
    int32_t components = 0, transitions = 0, zero = 0, infeasible = 0;
    bool templates_ok = false;  // every block meets its template and every segment its bounds
    std::string mismatch;       // repeats or compute_divisions disagreeing with the solve
};

const char* status_name(crossblock::DivisionStatus s) {
    switch (s) {
        case crossblock::DivisionStatus::optimal: return "optimal";
        case crossblock::DivisionStatus::feasible: return "feasible";
        case crossblock::DivisionStatus::infeasible: return "infeasible";
    }
    return "?";
}

// The solution checked from scratch, against the tests' references: bounds, then each block's
// grid or transition template.
bool check_templates(const crossblock::DivisionProblem& p, const crossblock::DivisionSolution& s) {
    return int32_t(s.n.size()) == p.segments() && cbtest::ref_bounds(p, s.n.data()) &&
           cbtest::ref_unmet_block(p, s.n.data(), s.transition_blocks) == -1;
}

Row run(const Case& c) {
    Row r;
    r.c = c;
    std::pmr::monotonic_buffer_resource memory;  // domain, mesh, field, layout
    crossblock::Domain domain(&memory);
    domain.name = "box with a grid of holes";
    const std::string text = domain_text(c);
    const char* stage = "geometry";
    try {
        crossblock::parse_cbg(domain, text.data(), text.size());
        crossblock::validate_domain(domain);
        crossblock::Metric metric(domain);
        stage = "triangulate";
        Clock::time_point t0 = Clock::now();
        crossblock::TriMesh mesh = crossblock::triangulate(domain, metric, crossblock::TriangulateOptions{}, &memory);
        r.triangulate_ms = ms_since(t0);
        r.triangles = mesh.triangle_count();
        stage = "field";
        crossblock::FieldOptions field_options;  // the domain's own Eq. 14 weights, as the pipeline
        field_options.w1 = domain.w1;
        field_options.w2 = domain.w2;
        t0 = Clock::now();
        crossblock::CrossField field = crossblock::compute_cross_field(domain, mesh, metric, field_options, &memory);
        r.field_ms = ms_since(t0);
        stage = "layout";
        t0 = Clock::now();
        crossblock::Layout layout =
            crossblock::compute_layout(domain, mesh, field, metric, crossblock::SeparatrixOptions{}, &memory);
        r.layout_ms = ms_since(t0);
        r.segments = int32_t(layout.arcs.size());
        r.blocks = int32_t(layout.blocks.size());
        r.blocks_valid = layout.blocks_valid;

        std::printf("  %-6s %2d x %-2d holes: %d segments, %d blocks; solving ...\n", holes_name(c.holes), c.kx, c.ky,
                    r.segments, r.blocks);
        std::fflush(stdout);
        crossblock::DivisionOptions options{};
        options.max_seconds = g_max_seconds;
        for (int repeat = 0; repeat < kRepeats; ++repeat) {
            // A fresh arena per run: a monotonic resource frees nothing until it dies.
            std::pmr::monotonic_buffer_resource arena;
            stage = "division_problem";
            Clock::time_point t1 = Clock::now();
            crossblock::DivisionProblem problem = crossblock::division_problem(layout, metric, &arena);
            const double problem_ms = ms_since(t1);
            stage = "solve_divisions";
            Clock::time_point t2 = Clock::now();
            crossblock::DivisionSolution s = crossblock::solve_divisions(problem, options, &arena);
            const double solve_ms = ms_since(t2);
            if (repeat == 0 || problem_ms < r.problem_ms) r.problem_ms = problem_ms;
            if (repeat == 0 || solve_ms < r.solve_ms) r.solve_ms = solve_ms;
            ++r.runs;
            int32_t zero = 0;
            for (int32_t v : s.n) zero += v == 0;
            if (repeat == 0) {
                r.status = s.status;
                r.objective = s.objective;
                r.bound = s.bound;
                r.nodes = s.nodes;
                r.pivots = s.pivots;
                r.components = s.components;
                r.transitions = int32_t(s.transition_blocks.size());
                r.infeasible = int32_t(s.infeasible_blocks.size());
                r.zero = zero;
                r.templates_ok = s.status != crossblock::DivisionStatus::infeasible && check_templates(problem, s);
                const double recomputed = crossblock::division_objective(problem, s.n.data());
                if (s.status != crossblock::DivisionStatus::infeasible && std::fabs(recomputed - s.objective) > 1e-6)
                    r.mismatch += "objective != division_objective(n); ";
            } else if (s.status != r.status || s.objective != r.objective || s.nodes != r.nodes) {
                r.mismatch += "a repeat solved differently; ";
            }
            if (repeat == 0) {
                std::printf("    first solve: %s, objective %.4f, bound %.4f, %lld nodes, %lld pivots, %.1f ms\n",
                            status_name(s.status), s.objective, s.bound, (long long)s.nodes, (long long)s.pivots,
                            solve_ms);
                std::fflush(stdout);
            }
            if (solve_ms + problem_ms > kRepeatLimitMs) break;
        }
        if (r.status != crossblock::DivisionStatus::infeasible) {
            for (int repeat = 0; repeat < r.runs; ++repeat) {
                std::pmr::monotonic_buffer_resource arena;
                stage = "compute_divisions";
                Clock::time_point t3 = Clock::now();
                crossblock::Divisions d = crossblock::compute_divisions(layout, metric, options, &arena);
                const double ms = ms_since(t3);
                if (repeat == 0 || ms < r.divisions_ms) r.divisions_ms = ms;
                if (repeat == 0) {
                    r.max_dev = d.max_relative_deviation;
                    if (d.status != r.status || d.objective != r.objective || d.zero_segments != r.zero ||
                        int32_t(d.transition_blocks.size()) != r.transitions)
                        r.mismatch += "compute_divisions != solve_divisions; ";
                }
            }
        }
        r.ok = true;
    } catch (const crossblock::Failure& f) {
        r.error = std::string(stage) + ": " + f.message();
    } catch (const std::bad_alloc&) {
        r.error = std::string(stage) + ": out of memory";
    } catch (const std::exception& e) {
        r.error = std::string(stage) + ": " + e.what();
    }
    return r;
}

std::string case_name(const Case& c) {
    char s[64];
    std::snprintf(s, sizeof s, "%s %dx%d", holes_name(c.holes), c.kx, c.ky);
    return s;
}

void print_tables(const std::vector<Row>& rows) {
    std::printf("\npipeline (each stage run once, h = target size):\n");
    std::printf("  %-13s %5s %9s %6s %7s %6s %10s %8s %9s %s\n", "case", "h", "triangles", "blocks", "segments", "valid",
                "triangul.", "field", "layout", "ms");
    for (const Row& r : rows) {
        if (!r.ok && r.segments == 0) {
            std::printf("  %-13s failed: %s\n", case_name(r.c).c_str(), r.error.c_str());
            continue;
        }
        std::printf("  %-13s %5.3g %9d %6d %8d %6s %10.1f %8.1f %9.1f\n", case_name(r.c).c_str(), r.c.h, r.triangles,
                    r.blocks, r.segments, r.blocks_valid ? "yes" : "NO", r.triangulate_ms, r.field_ms, r.layout_ms);
    }
    std::printf("\ndivisions (DivisionOptions{}; times the fastest of the runs; gap = objective - bound):\n");
    std::printf("  %-13s %8s %6s %5s %-10s %10s %10s %8s %7s %8s %5s %5s %6s %8s %9s %9s %4s %s\n", "case", "segments",
                "blocks", "comps", "status", "objective", "bound", "gap", "nodes", "pivots", "trans", "zero", "maxdev",
                "prob ms", "solve ms", "total ms", "runs", "check");
    for (const Row& r : rows) {
        if (!r.ok) {
            if (r.segments > 0) std::printf("  %-13s failed: %s\n", case_name(r.c).c_str(), r.error.c_str());
            continue;
        }
        std::printf("  %-13s %8d %6d %5d %-10s %10.4f %10.4f %8.2g %7lld %8lld %5d %5d %6.3f %8.3f %9.2f %9.2f %4d %s\n",
                    case_name(r.c).c_str(), r.segments, r.blocks, r.components, status_name(r.status), r.objective,
                    r.bound, r.objective - r.bound, (long long)r.nodes, (long long)r.pivots, r.transitions, r.zero,
                    r.max_dev, r.problem_ms, r.solve_ms, r.divisions_ms, r.runs,
                    r.status == crossblock::DivisionStatus::infeasible ? "infeasible"
                    : r.templates_ok                                  ? "ok"
                                                                      : "TEMPLATES NOT MET");
        if (!r.mismatch.empty()) std::printf("  %-13s   warning: %s\n", "", r.mismatch.c_str());
    }
    std::printf("  total ms = compute_divisions (targets, problem, solve); prob ms = division_problem alone;\n"
                "  maxdev = max |n - target| / max(target, 1); check = bounds and every block's template re-checked\n");
}

}  // namespace

int main(int argc, char** argv) {
    // --max-seconds S (anywhere): a wall-clock limit on each solve, else DivisionOptions{}.
    for (int i = 1; i + 1 < argc; ++i)
        if (std::strcmp(argv[i], "--max-seconds") == 0) {
            g_max_seconds = std::atof(argv[i + 1]);
            for (int j = i; j + 2 <= argc; ++j) argv[j] = argv[j + 2];
            argc -= 2;
            break;
        }
    std::vector<Case> cases;
    bool all = false;
    if (argc >= 4) {
        Case c;
        c.holes = std::strcmp(argv[1], "square") == 0 ? Holes::square : Holes::round;
        c.kx = std::atoi(argv[2]);
        c.ky = std::atoi(argv[3]);
        if (argc >= 5) c.h = std::atof(argv[4]);
        if (c.kx < 1 || c.ky < 1 || !(c.h > 0)) {
            std::printf("usage: %s [--max-seconds S] [all | round|square KX KY [H]]\n", argv[0]);
            return 2;
        }
        cases.push_back(c);
    } else {
        all = argc >= 2 && std::strcmp(argv[1], "all") == 0;
        // Sizes picked from measured runs: ~19 arcs a round hole, ~10 a square one.
        cases.push_back({Holes::round, 2, 2, 0.1, 100});
        cases.push_back({Holes::square, 3, 3, 0.1, 100});
        cases.push_back({Holes::round, 7, 7, 0.1, 1000});
        cases.push_back({Holes::square, 10, 10, 0.1, 1000});
        cases.push_back({Holes::square, 22, 23, 0.1, 5000});
        if (all) cases.push_back({Holes::round, 16, 16, 0.1, 5000});
    }
    std::printf("divisions bench: box [0,KX] x [0,KY], one jittered hole per unit cell (round: r = 0.25 (1 +- 0.2);\n"
                "  square: half-sides 0.25 (1 +- 0.3); centres +- 0.12), uniform size h, default options at every stage;\n"
                "  solve_divisions timed %d times (once when a run takes over %.0f s), the fastest kept\n",
                kRepeats, kRepeatLimitMs / 1000);
    const Clock::time_point start = Clock::now();
    std::vector<Row> rows;
    for (const Case& c : cases) {
        rows.push_back(run(c));
        if (!rows.back().ok) std::printf("  %s failed: %s\n", case_name(c).c_str(), rows.back().error.c_str());
    }
    print_tables(rows);

    // The target: every case near 1,000 segments (within a factor 1.5) optimal in under 1 s.
    int status = 0;
    bool any = false, met = true;
    for (const Row& r : rows) {
        if (!r.ok) status = 1;  // a throw: the bench measured nothing there
        if (!r.ok || r.segments < 667 || r.segments > 1500) continue;
        any = true;
        const bool optimal = r.status == crossblock::DivisionStatus::optimal;
        const bool ok = optimal && r.solve_ms < kTargetMs;
        met = met && ok;
        std::printf("target at %d segments (%s): %s, solve %.1f ms, compute_divisions %.1f ms -> %s\n", r.segments,
                    case_name(r.c).c_str(), status_name(r.status), r.solve_ms, r.divisions_ms,
                    ok ? (r.divisions_ms < kTargetMs ? "met" : "met by the solve (not with targets)") : "NOT met");
    }
    if (any)
        std::printf("target (optimal in < 1 s at ~1,000 segments): %s\n", met ? "met" : "NOT met");
    else
        std::printf("target (optimal in < 1 s at ~1,000 segments): no case near 1,000 segments\n");
    for (const Row& r : rows)
        if (r.ok && r.status != crossblock::DivisionStatus::optimal)
            std::printf("note: %s at %d segments is %s (gap %.3g)\n", case_name(r.c).c_str(), r.segments,
                        status_name(r.status), r.objective - r.bound);
    if (!all && argc < 4)
        std::printf("(round holes at ~5,000 segments: `%s all`, a minute or two more, mostly the layout)\n",
                    argv[0]);
    std::printf("bench total %.1f s\n", ms_since(start) / 1000);
    return status;
}
