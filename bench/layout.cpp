// Benchmark of the layout (paper §5, §7): separatrix tracing and build_layout (graph, faces, super-block merging) on the bench/field domain, a square with a 4 x 4 grid of circular holes, 100k and 1M triangles; prints times per separatrix and against the field's, asserts nothing.
//
// Build: make build/bench/layout      Run: build/bench/layout [triangles]   (default 100000 then 1000000)
// The target: at 1M triangles the layout (tracing + build_layout) takes less time than
// the cross-field that feeds it.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory_resource>
#include <new>
#include <optional>
#include <string>
#include <utility>

#include "core/failure.hpp"
#include "field/cross_field.hpp"
#include "geometry/domain.hpp"
#include "geometry/metric.hpp"
#include "geometry/parse.hpp"
#include "layout/build_layout.hpp"
#include "layout/layout.hpp"
#include "layout/separatrices.hpp"
#include "mesh/triangulate.hpp"
#include "../tests/counting_resource.hpp"
#include "holes_domain.hpp"

namespace {

using cbtest::CountingResource;
using Clock = std::chrono::steady_clock;

// This machine's speed drifts by about a third from one minute to the next, so every timed
// step runs kRepeats times and the fastest is kept: the least disturbed run, not an average
// of disturbances. The field gets the same treatment, or the ratio would favour the layout.
constexpr int kRepeats = 3;

double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

struct Run {
    bool ok = false;
    std::string error;  // the stage that threw and its message
    int32_t triangles = 0;
    double h = 0, triangulate_ms = 0, field_ms = 0, trace_ms = 0, build_ms = 0;
    int32_t separatrices = 0, withdrawn = 0, narrow_snaps = 0, t_junctions = 0, spirals_cut = 0;
    int32_t blocks = 0, merged_arcs = 0;
    bool blocks_valid = false;
    std::size_t layout_peak = 0;  // bytes the layout's arena took from the heap, the largest run's
};

// Triangulates the domain at size h; with_layout also computes the field and times the layout.
Run run(double h, bool with_layout) {
    Run r;
    r.h = h;
    std::pmr::monotonic_buffer_resource domain_memory;
    crossblock::Domain domain(&domain_memory);
    domain.name = "square with 16 holes";
    const std::string text = bench::holes_domain_text(h);
    const char* stage = "geometry";
    try {
        crossblock::parse_cbg(domain, text.data(), text.size());
        crossblock::validate_domain(domain);
        crossblock::Metric metric(domain);
        CountingResource counting;  // mesh and field: the layout's memory is counted apart
        stage = "triangulate";
        Clock::time_point t0 = Clock::now();
        crossblock::TriMesh mesh = crossblock::triangulate(domain, metric, crossblock::TriangulateOptions{}, &counting);
        r.triangulate_ms = ms_since(t0);
        r.triangles = mesh.triangle_count();
        if (!with_layout) {
            r.ok = true;
            return r;
        }

        // The field options the pipeline would use: the domain's own Eq. 14 weights.
        crossblock::FieldOptions field_options;
        field_options.w1 = domain.w1;
        field_options.w2 = domain.w2;
        stage = "field";
        std::optional<crossblock::CrossField> field;
        for (int repeat = 0; repeat < kRepeats; ++repeat) {
            field.reset();  // the previous run's memory back before the next one takes its own
            Clock::time_point t1 = Clock::now();
            field.emplace(crossblock::compute_cross_field(domain, mesh, metric, field_options, &counting));
            const double ms = ms_since(t1);
            if (repeat == 0 || ms < r.field_ms) r.field_ms = ms;
        }

        for (int repeat = 0; repeat < kRepeats; ++repeat) {
            // Both calls allocate from the resource they are given and a monotonic resource
            // frees nothing until it dies: a fresh one per run keeps memory from growing run
            // after run, and its upstream's peak is then exactly what one layout took.
            CountingResource layout_counting;
            std::pmr::monotonic_buffer_resource arena(&layout_counting);
            stage = "trace_separatrices";
            Clock::time_point t2 = Clock::now();
            crossblock::Separatrices seps =
                crossblock::trace_separatrices(mesh, *field, crossblock::SeparatrixOptions{}, &arena);
            const double trace_ms = ms_since(t2);
            r.separatrices = int32_t(seps.lines.size());
            r.withdrawn = seps.withdrawn;
            r.narrow_snaps = seps.narrow_snaps;
            r.t_junctions = seps.t_junctions;
            r.spirals_cut = seps.spirals_cut;
            stage = "build_layout";
            Clock::time_point t3 = Clock::now();
            crossblock::Layout layout = crossblock::build_layout(domain, mesh, *field, std::move(seps), &arena);
            const double build_ms = ms_since(t3);
            if (repeat == 0 || trace_ms < r.trace_ms) r.trace_ms = trace_ms;
            if (repeat == 0 || build_ms < r.build_ms) r.build_ms = build_ms;
            r.blocks = int32_t(layout.blocks.size());
            r.merged_arcs = layout.merged_arcs;
            r.blocks_valid = layout.blocks_valid;
            r.layout_peak = std::max(r.layout_peak, layout_counting.peak);
        }
        r.ok = true;
    } catch (const crossblock::Failure& f) {
        r.error = std::string(stage) + ": " + f.message();
    } catch (const std::bad_alloc&) {
        r.error = std::string(stage) + ": out of memory";
    }
    return r;
}

void print(const Run& r) {
    const double n = r.triangles;
    const double per_sep = r.separatrices > 0 ? 1e3 / r.separatrices : 0;  // ms -> us per separatrix
    const double layout_ms = r.trace_ms + r.build_ms;
    std::printf("  triangles                   %d (h = %.4g; triangulate %.0f ms)\n", r.triangles, r.h,
                r.triangulate_ms);
    std::printf("  field                       %.1f ms\n", r.field_ms);
    std::printf("  separatrices traced         %d (withdrawn %d, narrow_snaps %d, t_junctions %d, spirals cut %d)\n",
                r.separatrices, r.withdrawn, r.narrow_snaps, r.t_junctions, r.spirals_cut);
    std::printf("  tracing                     %.2f ms, %.2f us per separatrix\n", r.trace_ms, r.trace_ms * per_sep);
    std::printf("  layout (graph+faces+merge)  %.2f ms, %.2f us per separatrix\n", r.build_ms, r.build_ms * per_sep);
    std::printf("  blocks                      %d (merged arcs %d, %s)\n", r.blocks, r.merged_arcs,
                r.blocks_valid ? "valid" : "NOT valid");
    std::printf("  layout total (trace+build)  %.2f ms, %.2f us per separatrix\n", layout_ms, layout_ms * per_sep);
    std::printf("  ratio layout/field          %.3f\n", r.field_ms > 0 ? layout_ms / r.field_ms : 0.0);
    std::printf("  layout faster than field:   %s\n", layout_ms < r.field_ms ? "yes" : "no");
    std::printf("  layout arena peak           %.2f MB, %.1f B/triangle\n", double(r.layout_peak) / 1e6,
                n > 0 ? double(r.layout_peak) / n : 0.0);
}

}  // namespace

int main(int argc, char** argv) {
    double targets[2] = {1e5, 1e6};
    int n_targets = 2;
    if (argc > 1) {
        targets[0] = std::atof(argv[1]);
        n_targets = 1;
    }
    // Triangles per area / (sqrt(3)/4 h^2), measured once on a small mesh, turns a wanted count
    // into a size (as in bench/field).
    const double kEquilateral = 0.4330127018922193;
    const double area = bench::holes_domain_area();
    Run probe = run(std::sqrt(area / (kEquilateral * 2e4)), false);
    if (!probe.ok) {
        std::printf("layout bench: the probe run failed: %s\n", probe.error.c_str());
        return 1;
    }
    const double ratio = probe.triangles / 2e4;
    std::printf("layout bench: [0,4]^2 with a 4 x 4 grid of circular holes (r = 0.25), uniform size, default field and\n"
                "  separatrix options; every time the fastest of %d runs; target: layout total < field\n",
                kRepeats);
    int status = 0;
    for (int i = 0; i < n_targets; ++i) {
        const double h = std::sqrt(ratio * area / (kEquilateral * targets[i]));
        std::printf("-- target %.0f triangles\n", targets[i]);
        std::fflush(stdout);
        Run r = run(h, true);
        if (!r.ok) {
            // A failure of the pipeline is the one thing that fails the bench: it measured nothing.
            std::printf("  failed: %s\n", r.error.c_str());
            status = 1;
            continue;
        }
        print(r);
    }
    std::printf("layout arena peak: what the fresh monotonic arena of one trace + build took from the heap\n"
                "  (its chunks, so up to about twice the bytes actually asked for)\n");
    return status;
}
