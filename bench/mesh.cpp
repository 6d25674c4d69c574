// Benchmark of the whole pipeline through the public C API (include/crossblock.h): geometry text
// -> parse -> triangulate -> field -> layout -> divisions -> quad mesh -> the five output texts ->
// files in a temp folder (deleted after), on the benches' domain (bench/holes_domain.hpp: [0,4]^2
// with a 4 x 4 grid of round holes) at about 100k, 1M and 4M triangles; prints a table, asserts
// nothing.
//
// Build: make build/bench/mesh
// Run:   build/bench/mesh              100k then 1M triangles
//        build/bench/mesh 4m           100k, 1M, then 4M
//        build/bench/mesh N [N ...]    just these triangle counts (250000, 300k, 2.5m, 4e6 ...)
//        build/bench/mesh --quick      a ~5k-triangle smoke run
// Run it alone, in the foreground, e.g. `timeout 600 build/bench/mesh`: the machine's speed is
// the measurement.
//
// The size h is set from the wanted triangle count by a ~20k-triangle probe (triangles per
// area / (sqrt(3)/4 h^2)); the round holes keep the singularities few (tens, whatever h), so the
// layout stays cheap. A run whose mesh stage fails (CB_ERR_STAGE) is retried at h * 1.01, then
// h * 0.99, ... (the h used is printed). An output call that fails prints n/a and its message.
// Beside the timings the table gives each run's mesh contract figures (cb_result_mesh_figures,
// design §10): the shortest edge, the closest unjoined vertices, the largest neighbouring area
// and edge ratios, the edge lengths' p05/p50/p95 and their share within [1/sqrt 2, sqrt 2].
//
// Measured 2026-12-15 at 065bb78, `timeout 600 build/bench/mesh 4m` (about 70 s in all), the
// 2-core machine otherwise idle. ms are wall clock (CPU time the same within 1%):
//   triangles (h)              101,856 (0.016917)   1,027,094 (0.0053495)  4,117,780 (0.0026748)
//   singularities / blocks     64 / 96              64 / 100               64 / 99
//   quads (min scaled Jac.)    39,178 (0.498)       363,328 (0.511)        1,541,234 (0.452)
//   parse                      1.1                  2.3                    3.3
//   triangulate                82                   778                    3,037
//   field                      151                  1,618                  7,246
//   layout                     117                  343                    611
//   divisions                  5                    4                      5
//   mesh                       437                  14,347                 32,177
//   pipeline (parse+decompose) 793                  17,093                 43,079
//   msh text + write           37 + 11 (3.0 MB)     302 + 105 (29 MB)      1,441 + 407 (129 MB)
//   vtk                        47 + 8 (3.7 MB)      396 + 77 (35 MB)       2,187 + 294 (153 MB)
//   plot3d                     20 + 4 (1.6 MB)      146 + 25 (14 MB)       801 + 96 (59 MB)
//   connectivity               4 + 0.2              10 + 0.2               29 + 0.2
//   svg                        98 + 7 (3.0 MB)      37 + 1 (0.6 MB)        128 + 5 (1.3 MB)
//   total                      1,037                18,276                 48,789
//   arena peak B/triangle      467 (790 w/ outputs) 352 (551)              351 (548)
//   quads per second           49,439               21,256                 35,777
// The mesh stage is the bottleneck at every size (55%, 84%, 75% of the pipeline), then the
// field. Its cost per quad is 11 us at 100k, 39 us at 1M, 21 us at 4M (20 smoothing sweeps, no
// repair rounds in each): not a simple function of the size; the polish's compass searches
// (scaled Jacobians round a vertex) were most of it.
// Since issue 15 (2026-12-21, the smoother's quality cache, bounds in the sweeps, searches of
// only what a move changes; results bit for bit the same), one run each on a shared machine:
// mesh / field = 97 / 105 ms = 0.93 at 100k, 878 / 1,077 ms = 0.82 at 1M; by the CLI's report
// 4.06 / 4.81 s = 0.84 at 4.1M triangles (h 0.0027). The smoother's instructions at 70k
// triangles: 2.78 G before, 0.41 G after (callgrind).
// 2026-12-22, `build/bench/mesh 4m`, idle machine: at 731639e mesh / field = 93 / 93 ms,
// 884 / 970 ms, 4,250 / 4,094 ms (least scaled Jacobian 0.715, 0.700, 0.486); with the
// finishing rounds and the polish's later passes on the quads below 0.5 (quad_smooth.hpp),
// 90 / 96 ms = 0.93, 772 / 1,005 ms = 0.77, 4,160 / 4,179 ms = 1.00 (0.710, 0.544, 0.400).
// Later that day, two runs each back to back at 4M: d0bbeff 4,266 / 4,074 and 4,283 / 4,148
// ms (1.05, 1.03: the 1.00 above was a lucky run). The contract's close-vertex bins holding
// their members' cells (2 x 2 cells looked into, not 3 x 3, each a run of memory) and the
// smoother measuring an arc vertex's place along its arc again only once it has moved: 90 /
// 94 ms = 0.96, 771 / 967 ms = 0.80, 3,755 / 4,105 ms = 0.91 (3,581 / 4,129 = 0.87 in the
// other run); the same meshes, bit for bit.
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <time.h>    // clock_gettime: the process's CPU time
#include <unistd.h>  // mkdtemp, rmdir

#include "crossblock.h"
#include "holes_domain.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// The machine is shared: CPU time beside wall time tells a slow stage from a crowded one.
double cpu_ms() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

constexpr int kStages = 6;  // CB_STAGE_GEOMETRY .. CB_STAGE_MESH
const char* const kStageNames[kStages] = {"parse", "triangulate", "field", "layout", "divisions", "mesh"};
constexpr int kAttempts = 5;  // h, then 1% either side, 2% either side, when the pipeline fails

// The five output texts of a mesh result, by the call that makes each.
struct OutputKind {
    const char* name;
    const char* extension;
    cb_status (*make)(cb_result*, const char**, size_t*);
};
const OutputKind kOutputs[] = {
    {"msh", "msh", cb_result_msh},
    {"vtk", "vtk", cb_result_vtk},
    {"plot3d", "p3d", cb_result_plot3d},
    {"connectivity", "conn", cb_result_connectivity},
    {"svg", "svg", cb_result_svg},
};
constexpr int kOutputCount = int(sizeof kOutputs / sizeof kOutputs[0]);

struct Output {
    bool ok = false;
    std::string error;  // the call's message when it failed
    double make_ms = 0, write_ms = 0;
    size_t bytes = 0;
};

struct Run {
    double target = 0, h = 0;
    bool ok = false;
    std::string error;  // the failed call and its message
    cb_status status = CB_OK;  // of the failed call
    int attempts = 0;
    int64_t triangles = 0, singularities = 0;
    int32_t blocks = 0, quads = 0, mesh_vertices = 0;
    double min_sj = 0;
    // The mesh contract's figures (cb_result_mesh_figures): metric lengths, 1 = one target size.
    double min_edge = 0, min_vertex_distance = 0, max_area_ratio = 0, max_edge_ratio = 0;
    double edge_p05 = 0, edge_p50 = 0, edge_p95 = 0, edge_share_near = 0;
    int64_t smoothing_sweeps = -1, repair_rounds = -1;  // the report's mesh figures (-1: absent)
    double stage_ms[kStages] = {};  // the report's timings_ms
    double stage_cpu_ms[kStages] = {};  // the process's CPU time, between progress calls (parse: apart)
    double pipeline_ms = 0;         // parse + cb_decompose, wall clock
    Output outputs[kOutputCount];
    double total_ms = 0;            // pipeline, outputs and their files
    size_t pipeline_peak = 0;       // memory.arena_peak_bytes of the report, before any output
    size_t outputs_peak = 0;        // cb_context_memory's peak after every output
};

// The progress callback's record: when each stage ended, so a run that fails or is killed
// still says how far it got and where the time went.
struct Progress {
    Clock::time_point start;
    double start_cpu_ms = 0;
    double end_ms[kStages] = {}, end_cpu_ms[kStages] = {};
    int last_stage = -1;
};

int32_t on_progress(void* user, int32_t stage, double fraction) {
    Progress& p = *static_cast<Progress*>(user);
    if (fraction < 1 || stage < 0 || stage >= kStages || stage == p.last_stage) return 0;
    p.last_stage = stage;
    p.end_ms[stage] = ms_since(p.start);
    p.end_cpu_ms[stage] = cpu_ms() - p.start_cpu_ms;
    if (stage == CB_STAGE_GEOMETRY) return 0;  // validation inside cb_decompose: the parse is timed apart
    std::printf("    %-12s done at %8.1f s (%.1f s, %.1f s cpu)\n", kStageNames[stage], p.end_ms[stage] / 1e3,
                (p.end_ms[stage] - p.end_ms[stage - 1]) / 1e3, (p.end_cpu_ms[stage] - p.end_cpu_ms[stage - 1]) / 1e3);
    std::fflush(stdout);
    return 0;
}

// A number in the report: key inside the flat object named object ("timings_ms", "memory",
// "mesh": the object, not a key of that name elsewhere).
double report_number(const char* json, const char* object, const char* key, double missing) {
    const std::string text(json), name = "\"" + std::string(object) + "\":";
    size_t open = text.find(name);
    while (open != std::string::npos) {
        const size_t brace = text.find_first_not_of(" \n\t", open + name.size());
        if (brace != std::string::npos && text[brace] == '{') break;
        open = text.find(name, open + 1);
    }
    if (open == std::string::npos) return missing;
    const size_t close = text.find('}', open);
    const size_t at = text.find("\"" + std::string(key) + "\":", open);
    if (at == std::string::npos || at > close) return missing;
    return std::strtod(text.c_str() + at + std::strlen(key) + 3, nullptr);
}

std::string failure(cb_context* ctx, const char* call, cb_status s) {
    return std::string(call) + ": " + cb_status_string(s) + ": " + cb_context_errmsg(ctx);
}

// Triangles of the domain at size h (the triangulate stage only), 0 on failure.
int64_t probe_triangles(double h) {
    cb_context* ctx = nullptr;
    if (cb_context_create(nullptr, nullptr, nullptr, &ctx) != CB_OK) return 0;
    const std::string text = bench::holes_domain_text(h);
    cb_geometry* g = nullptr;
    cb_result* r = nullptr;
    cb_options options;
    cb_options_init(&options, sizeof options);
    options.until = CB_STAGE_TRIANGULATE;
    int32_t triangles = 0;
    if (cb_geometry_parse(ctx, text.data(), text.size(), "probe", CB_FORMAT_CBG, &g) == CB_OK &&
        cb_decompose(ctx, g, &options, &r) == CB_OK)
        cb_result_triangles(r, nullptr, nullptr, nullptr, &triangles);
    cb_context_destroy(ctx);
    return triangles;
}

// Writes text to path and closes it; the time is what the C library takes to hand it to the
// kernel (no fsync: the bench measures the program, not the disk).
bool write_file(const std::string& path, const char* text, size_t length) {
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return false;
    const bool ok = std::fwrite(text, 1, length, f) == length;
    return std::fclose(f) == 0 && ok;
}

// One attempt at size h: the pipeline, the outputs, their files (removed again). false and
// run.error when the pipeline itself failed.
bool attempt(Run& run, double h, const std::string& folder) {
    const double target = run.target;
    run = Run{};
    run.target = target;
    run.h = h;
    cb_context* ctx = nullptr;
    cb_status s = cb_context_create(nullptr, nullptr, nullptr, &ctx);  // the default heap callbacks
    if (s != CB_OK) {
        run.error = std::string("cb_context_create: ") + cb_status_string(s);
        run.status = s;
        return false;
    }
    const std::string text = bench::holes_domain_text(h);
    const Clock::time_point start = Clock::now();
    const double start_cpu = cpu_ms();
    cb_geometry* g = nullptr;
    cb_result* r = nullptr;
    cb_options options;
    cb_options_init(&options, sizeof options);
    Progress progress;
    options.progress = on_progress;
    options.progress_user = &progress;
    if ((s = cb_geometry_parse(ctx, text.data(), text.size(), "holes", CB_FORMAT_CBG, &g)) != CB_OK) {
        run.error = failure(ctx, "cb_geometry_parse", s);
    } else {
        const double parse_ms = ms_since(start);
        std::printf("    %-12s done at %8.1f s\n", "parse", parse_ms / 1e3);
        std::fflush(stdout);
        run.stage_cpu_ms[CB_STAGE_GEOMETRY] = cpu_ms() - start_cpu;
        progress.start = Clock::now();
        progress.start_cpu_ms = cpu_ms();
        if ((s = cb_decompose(ctx, g, &options, &r)) != CB_OK) run.error = failure(ctx, "cb_decompose", s);
    }
    run.pipeline_ms = ms_since(start);
    run.status = s;
    if (!r) {
        cb_context_destroy(ctx);
        return false;
    }

    // The report first, so its arena peak is the pipeline's, before any output text.
    const char* json = nullptr;
    size_t json_length = 0;
    if (cb_result_report(r, &json, &json_length) == CB_OK) {
        for (int stage = 0; stage < kStages; ++stage)
            run.stage_ms[stage] = report_number(json, "timings_ms", kStageNames[stage], 0);
        run.pipeline_peak = size_t(report_number(json, "memory", "arena_peak_bytes", 0));
        run.smoothing_sweeps = int64_t(report_number(json, "mesh", "smoothing_sweeps", -1));
        run.repair_rounds = int64_t(report_number(json, "mesh", "repair_rounds", -1));
    }
    for (int stage = CB_STAGE_TRIANGULATE; stage < kStages; ++stage)
        run.stage_cpu_ms[stage] = progress.end_cpu_ms[stage] - progress.end_cpu_ms[stage - 1];
    int32_t triangles = 0, singularities = 0;
    cb_result_triangles(r, nullptr, nullptr, nullptr, &triangles);
    cb_result_field_counts(r, &singularities, nullptr, nullptr);
    cb_result_layout_counts(r, nullptr, nullptr, &run.blocks, nullptr, nullptr);
    cb_result_mesh_summary(r, &run.mesh_vertices, &run.quads, nullptr, nullptr, &run.min_sj, nullptr);
    cb_result_mesh_figures(r, &run.min_edge, &run.min_vertex_distance, &run.max_area_ratio, &run.max_edge_ratio,
                           &run.edge_p05, &run.edge_p50, &run.edge_p95, &run.edge_share_near);
    run.triangles = triangles;
    run.singularities = singularities;

    for (int i = 0; i < kOutputCount; ++i) {
        Output& out = run.outputs[i];
        const char* output_text = nullptr;
        const Clock::time_point made = Clock::now();
        s = kOutputs[i].make(r, &output_text, &out.bytes);
        out.make_ms = ms_since(made);
        if (s != CB_OK) {
            out.error = failure(ctx, kOutputs[i].name, s);
            std::printf("    %-12s n/a (%s)\n", kOutputs[i].name, out.error.c_str());
            continue;
        }
        const std::string path = folder + "/holes." + kOutputs[i].extension;
        const Clock::time_point written = Clock::now();
        out.ok = write_file(path, output_text, out.bytes);
        out.write_ms = ms_since(written);
        if (!out.ok) out.error = "writing " + path + ": " + std::strerror(errno);
        std::remove(path.c_str());
        std::printf("    %-12s %.1f MB in %.1f ms, written in %.1f ms\n", kOutputs[i].name, out.bytes / 1e6,
                    out.make_ms, out.write_ms);
        std::fflush(stdout);
    }
    run.total_ms = ms_since(start);
    cb_context_memory(ctx, nullptr, &run.outputs_peak, nullptr, nullptr);
    cb_context_destroy(ctx);
    run.ok = true;
    return true;
}

// The run at the size for a wanted count; on a failure of the pipeline, h a little either side.
Run measure(double target, double h, const std::string& folder) {
    Run run;
    run.target = target;
    for (int i = 0; i < kAttempts; ++i) {
        const double step = 0.01 * ((i + 1) / 2) * (i % 2 == 1 ? 1 : -1);  // 0, +1%, -1%, +2%, -2%
        const double try_h = h * (1 + step);
        std::printf("-- target %.0f triangles, h = %.6g%s\n", target, try_h, i > 0 ? " (retry)" : "");
        std::fflush(stdout);
        const bool ok = attempt(run, try_h, folder);
        run.attempts = i + 1;
        if (ok) return run;
        std::printf("    failed: %s\n", run.error.c_str());
        if (run.status != CB_ERR_STAGE) break;  // only a stage failure depends on the exact h
    }
    return run;
}

// The table: one row per figure, one column per run.
void print_table(const std::vector<Run>& runs) {
    const int width = 14;
    auto row = [&](const char* label, auto cell) {
        std::printf("  %-26s", label);
        for (const Run& r : runs) std::printf(" %*s", width, r.ok ? cell(r).c_str() : "-");
        std::printf("\n");
    };
    auto fmt = [](const char* format, double value) {
        char s[64];
        std::snprintf(s, sizeof s, format, value);
        return std::string(s);
    };
    std::printf("\n  %-26s", "target triangles");
    for (const Run& r : runs) std::printf(" %*.0f", width, r.target);
    std::printf("\n");
    row("h", [&](const Run& r) { return fmt("%.5g", r.h); });
    row("triangles", [&](const Run& r) { return fmt("%.0f", double(r.triangles)); });
    row("singularities", [&](const Run& r) { return fmt("%.0f", double(r.singularities)); });
    row("blocks", [&](const Run& r) { return fmt("%.0f", r.blocks); });
    row("quads", [&](const Run& r) { return fmt("%.0f", r.quads); });
    row("min scaled Jacobian", [&](const Run& r) { return fmt("%.3f", r.min_sj); });
    row("min edge (metric)", [&](const Run& r) { return fmt("%.3f", r.min_edge); });
    row("min unjoined vertex dist.", [&](const Run& r) {
        return std::isfinite(r.min_vertex_distance) ? fmt("%.3f", r.min_vertex_distance) : std::string("none near");
    });
    row("max neighbour area ratio", [&](const Run& r) { return fmt("%.2f", r.max_area_ratio); });
    row("max edge ratio", [&](const Run& r) { return fmt("%.2f", r.max_edge_ratio); });
    row("edge length p05/p50/p95", [&](const Run& r) {
        char s[64];
        std::snprintf(s, sizeof s, "%.2f/%.2f/%.2f", r.edge_p05, r.edge_p50, r.edge_p95);
        return std::string(s);
    });
    row("edges in [1/sqrt2, sqrt2]", [&](const Run& r) { return fmt("%.1f%%", 100 * r.edge_share_near); });
    row("mesh smoothing sweeps", [&](const Run& r) { return fmt("%.0f", double(r.smoothing_sweeps)); });
    row("mesh repair rounds", [&](const Run& r) { return fmt("%.0f", double(r.repair_rounds)); });
    for (int stage = 0; stage < kStages; ++stage) {
        const std::string label = std::string(kStageNames[stage]) + " ms";
        row(label.c_str(), [&](const Run& r) { return fmt("%.1f", r.stage_ms[stage]); });
    }
    for (int stage = 0; stage < kStages; ++stage) {
        const std::string label = std::string(kStageNames[stage]) + " cpu ms";
        row(label.c_str(), [&](const Run& r) { return fmt("%.1f", r.stage_cpu_ms[stage]); });
    }
    row("pipeline ms (wall)", [&](const Run& r) { return fmt("%.1f", r.pipeline_ms); });
    for (int i = 0; i < kOutputCount; ++i) {
        const std::string make = std::string(kOutputs[i].name) + " text ms";
        const std::string write = std::string(kOutputs[i].name) + " write ms";
        const std::string size = std::string(kOutputs[i].name) + " MB";
        row(make.c_str(), [&](const Run& r) { return r.outputs[i].ok ? fmt("%.1f", r.outputs[i].make_ms) : "n/a"; });
        row(write.c_str(), [&](const Run& r) { return r.outputs[i].ok ? fmt("%.1f", r.outputs[i].write_ms) : "n/a"; });
        row(size.c_str(), [&](const Run& r) { return r.outputs[i].ok ? fmt("%.2f", r.outputs[i].bytes / 1e6) : "n/a"; });
    }
    row("total ms", [&](const Run& r) { return fmt("%.1f", r.total_ms); });
    row("arena peak B/triangle", [&](const Run& r) { return fmt("%.0f", double(r.pipeline_peak) / double(r.triangles)); });
    row("  with outputs B/triangle", [&](const Run& r) { return fmt("%.0f", double(r.outputs_peak) / double(r.triangles)); });
    row("arena peak MB", [&](const Run& r) { return fmt("%.1f", r.pipeline_peak / 1e6); });
    row("quads per second", [&](const Run& r) { return fmt("%.0f", r.quads / (r.pipeline_ms / 1e3)); });
    row("bottleneck stage", [&](const Run& r) {
        int worst = 0;
        for (int stage = 1; stage < kStages; ++stage)
            if (r.stage_ms[stage] > r.stage_ms[worst]) worst = stage;
        return std::string(kStageNames[worst]);
    });

    // The messages: an n/a cell or a failed run says why here.
    for (const Run& r : runs) {
        if (!r.ok) std::printf("  %.0f triangles: FAILED after %d attempt(s): %s\n", r.target, r.attempts, r.error.c_str());
        if (r.ok && r.attempts > 1) std::printf("  %.0f triangles: needed %d attempts (h moved)\n", r.target, r.attempts);
        for (int i = 0; i < kOutputCount; ++i)
            if (r.ok && !r.outputs[i].ok)
                std::printf("  %.0f triangles: %s n/a (%s)\n", r.target, kOutputs[i].name, r.outputs[i].error.c_str());
    }
    std::printf("  stage ms: the report's timings_ms (wall clock); cpu ms: the process's CPU time over the same\n"
                "  stage (from the progress callback; the machine may be shared); pipeline: parse + cb_decompose;\n"
                "  total: pipeline, every output text and its file; arena peak: the report's\n"
                "  memory.arena_peak_bytes before any output (with outputs: cb_context_memory's peak after\n"
                "  them); quads per second: quads / pipeline wall seconds; min edge ... edges in: the mesh\n"
                "  contract's figures (cb_result_mesh_figures), lengths in target sizes, the input's own short\n"
                "  edges and close vertices left out, \"none near\": no two vertices joined by no edge within\n"
                "  1/20 of a target size\n");
}

// "300000", "300k", "2.5m", "4e6": a triangle count, or 0 when the argument is none.
double parse_count(const char* arg) {
    char* end = nullptr;
    double value = std::strtod(arg, &end);
    if (end == arg) return 0;
    if (*end == 'k' || *end == 'K') value *= 1e3, ++end;
    else if (*end == 'm' || *end == 'M') value *= 1e6, ++end;
    return *end == '\0' && value >= 100 ? value : 0;
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<double> targets;
    bool add_big = false;
    for (int i = 1; i < argc; ++i) {
        const double count = parse_count(argv[i]);
        if (std::strcmp(argv[i], "--quick") == 0)
            targets.push_back(5e3);
        else if (std::strcmp(argv[i], "4m") == 0 || std::strcmp(argv[i], "4M") == 0)
            add_big = true;
        else if (count > 0)
            targets.push_back(count);
        else {
            std::printf("usage: %s [--quick | 4m | TRIANGLES ...]\n", argv[0]);
            return 2;
        }
    }
    if (targets.empty()) targets = {1e5, 1e6};
    if (add_big) targets.push_back(4e6);

    // The probe turns a wanted count into h: the triangles scale as area / (sqrt(3)/4 h^2).
    const double kEquilateral = 0.4330127018922193, kProbe = 2e4;
    const double area = bench::holes_domain_area();
    const double probe_h = std::sqrt(area / (kEquilateral * kProbe));
    const int64_t probe = probe_triangles(probe_h);
    if (probe <= 0) {
        std::printf("mesh bench: the probe triangulation failed\n");
        return 1;
    }
    const double ratio = double(probe) / kProbe;

    char folder[] = "/tmp/crossblock-mesh-bench-XXXXXX";
    if (!mkdtemp(folder)) {
        std::printf("mesh bench: cannot make a temp folder: %s\n", std::strerror(errno));
        return 1;
    }
    std::printf("mesh bench (crossblock %s): [0,4]^2 with a 4 x 4 grid of round holes (r = 0.25), uniform size h,\n"
                "  default options, the C API with the default heap allocator; outputs written to %s\n",
                cb_version_string(), folder);
    std::vector<Run> runs;
    int status = 0;
    for (double target : targets) {
        runs.push_back(measure(target, std::sqrt(ratio * area / (kEquilateral * target)), folder));
        if (!runs.back().ok) status = 1;  // the pipeline failed: nothing measured there
    }
    rmdir(folder);
    print_table(runs);
    return status;
}
