// Benchmark of the field stage (paper §4.6-4.8): a square with a 4 x 4 grid of circular holes, 100k to 4M triangles; prints propagation and smoothing times, singularities and n log n scaling, asserts nothing.
// Then the same on a curved surface (issue 18): the sphere octant at comparable sizes, its field
// time per triangle against the plane's (the issue asks for at most 1.5 x at 1M triangles).
//
// Build: make build/bench/field      Run: build/bench/field [triangles ...]   (default 100000 1000000 4000000)
// The target: fast marching + 3 smoothing iterations at 1M triangles in <= 1 s.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory_resource>
#include <new>
#include <string>

#include "core/failure.hpp"
#include "field/cross_field.hpp"
#include "geometry/domain.hpp"
#include "geometry/metric.hpp"
#include "geometry/parse.hpp"
#include "mesh/triangulate.hpp"
#include "geometry/surface.hpp"
#include "mesh/surface_trimesh.hpp"
#include "../tests/counting_resource.hpp"
#include "../tests/surface_soups.hpp"
#include "holes_domain.hpp"

namespace {

using cbtest::CountingResource;

constexpr int kRepeats = 3;       // field runs a mesh, the fastest reported

struct Run {
    bool ok = false;
    std::string error;
    int32_t triangles = 0, vertices = 0;
    double triangulate_s = 0, field_s = 0, propagate_ms = 0, smooth_ms = 0;
    int64_t smooth_updates = 0;
    int32_t iterations = 0, singularities = 0, plus = 0, minus = 0, cancelled = 0, corners = 0, euler = 0;
    bool poincare_hopf = false;
    std::size_t field_peak = 0;  // bytes the field stage added to the mesh's
};

// The field computed kRepeats times on the same mesh, the fastest run's times kept (this
// machine's speed drifts by a third from one minute to the next), and what it found.
void time_field(const crossblock::Domain& domain, const crossblock::TriMesh& mesh, const crossblock::Metric& metric,
                CountingResource& counting, Run& r) {
    for (int repeat = 0; repeat < kRepeats; ++repeat) {
        const std::size_t before = counting.live;
        counting.reset_peak();
        auto t2 = std::chrono::steady_clock::now();
        crossblock::CrossField field =
            crossblock::compute_cross_field(domain, mesh, metric, crossblock::FieldOptions{}, &counting);
        auto t3 = std::chrono::steady_clock::now();
        const double field_s = std::chrono::duration<double>(t3 - t2).count();
        if (repeat == 0 || field_s < r.field_s) r.field_s = field_s;
        if (repeat == 0 || field.propagate_ms + field.smooth_ms < r.propagate_ms + r.smooth_ms) {
            r.propagate_ms = field.propagate_ms;
            r.smooth_ms = field.smooth_ms;
        }
        r.field_peak = counting.peak - before;
        r.smooth_updates = field.smooth_updates;
        r.iterations = field.smooth_iterations_run;
        r.singularities = int32_t(field.singularities.size());
        r.plus = field.singularity_count(1);
        r.minus = field.singularity_count(-1);
        r.cancelled = field.cancelled_pairs;
        r.corners = int32_t(field.corners.size());
        r.euler = field.euler_characteristic;
        r.poincare_hopf = field.poincare_hopf_ok;
    }
}

// Reads a domain (read(domain, its memory)), then times make_mesh(domain, metric, counting) as
// the triangulation and the field stage on its mesh; a failure is the run's error.
template <class Read, class MakeMesh>
Run run_stages(Read read, MakeMesh make_mesh) {
    Run r;
    std::pmr::monotonic_buffer_resource domain_memory;
    crossblock::Domain domain(&domain_memory);
    try {
        read(domain, domain_memory);
        crossblock::Metric metric(domain);
        CountingResource counting;
        auto t0 = std::chrono::steady_clock::now();
        crossblock::TriMesh mesh = make_mesh(domain, metric, counting);
        auto t1 = std::chrono::steady_clock::now();
        r.triangulate_s = std::chrono::duration<double>(t1 - t0).count();
        r.triangles = mesh.triangle_count();
        r.vertices = mesh.vertex_count();
        time_field(domain, mesh, metric, counting, r);
        r.ok = true;
    } catch (const crossblock::Failure& f) {
        r.error = f.message();
    } catch (const std::bad_alloc&) {
        r.error = "out of memory";
    }
    return r;
}

Run run(double h) {
    const std::string text = bench::holes_domain_text(h);
    return run_stages(
        [&](crossblock::Domain& domain, std::pmr::memory_resource&) {
            domain.name = "square with 16 holes";
            crossblock::parse_cbg(domain, text.data(), text.size());
            crossblock::validate_domain(domain);
        },
        [](const crossblock::Domain& domain, const crossblock::Metric& metric, CountingResource& counting) {
            return crossblock::triangulate(domain, metric, crossblock::TriangulateOptions{}, &counting);
        });
}

// The sphere octant cut n times along each side (n^2 triangles), through the field stage.
Run run_surface(int n) {
    return run_stages(
        [n](crossblock::Domain& domain, std::pmr::memory_resource& memory) {
            crossblock::TriangleSoup soup(&memory);
            cbtest::fill_soup(soup, analytic::sphere_octant(n), {}, "sphere_octant.obj");
            crossblock::make_surface_domain(domain, soup, crossblock::SurfaceOptions{}, &memory);
        },
        [](const crossblock::Domain& domain, const crossblock::Metric&, CountingResource& counting) {
            return crossblock::surface_trimesh(*domain.surface, &counting);
        });
}

}  // namespace

int main(int argc, char** argv) {
    double targets[16] = {1e5, 1e6, 4e6};
    int n_targets = 3;
    if (argc > 1) {
        n_targets = 0;
        for (int i = 1; i < argc && n_targets < 16; ++i) targets[n_targets++] = std::atof(argv[i]);
    }
    // Triangles per area / (sqrt(3)/4 h^2), measured once on a small mesh, turns a wanted count
    // into a size.
    const double kEquilateral = 0.4330127018922193;
    const double area = bench::holes_domain_area();
    const double probe_h = std::sqrt(area / (kEquilateral * 2e4));
    Run probe = run(probe_h);
    if (!probe.ok) {
        std::printf("field bench: the probe run failed: %s\n", probe.error.c_str());
        return 0;
    }
    const double ratio = probe.triangles / 2e4;
    std::printf("field bench: [0,4]^2 with a 4 x 4 grid of circular holes (r = 0.25), uniform size, default options "
                "(w1 = w2 = 50, 3 smoothing iterations), field times the fastest of %d runs;\n  expected: 64 singularities of k = +1 (chi = -15, four n = 1 corners); "
                "target: propagation + smoothing <= 1 s at 1M triangles\n", kRepeats);
    std::printf("%10s %9s %8s %9s %9s %9s %9s %11s %5s %6s %5s %5s %4s %7s %11s %7s\n", "triangles", "vertices", "tri_s",
                "prop_ms", "smooth_ms", "field_ms", "sum_ms", "updates", "iter", "sing", "k=+1", "k=-1", "PH",
                "B/tri", "ms/NlogN x", "prop x");
    double base_per = 0, base_prop = 0;
    double planar_us[16] = {};  // field time per triangle, microseconds, per target
    for (int i = 0; i < n_targets; ++i) {
        const double h = std::sqrt(ratio * area / (kEquilateral * targets[i]));
        Run r = run(h);
        if (!r.ok) {
            std::printf("%10.0f failed: %s\n", targets[i], r.error.c_str());
            continue;
        }
        const double n = r.triangles;
        const double per = r.field_s / (n * std::log2(n));
        const double prop_per = r.propagate_ms / (n * std::log2(n));
        if (base_per == 0) base_per = per, base_prop = prop_per;
        planar_us[i] = r.field_s * 1e6 / n;
        std::printf("%10d %9d %8.3f %9.1f %9.1f %9.1f %9.1f %11lld %5d %6d %5d %5d %4s %7.1f %11.2f %7.2f\n", r.triangles,
                    r.vertices, r.triangulate_s, r.propagate_ms, r.smooth_ms, r.field_s * 1e3,
                    r.propagate_ms + r.smooth_ms, (long long)r.smooth_updates, r.iterations, r.singularities, r.plus,
                    r.minus, r.poincare_hopf ? "ok" : "NO", double(r.field_peak) / n, per / base_per, prop_per / base_prop);
        if (r.triangles > 700000 && r.triangles < 1400000)
            std::printf("%10s propagation + smoothing at %.2fM triangles: %.0f ms (target <= 1000 ms scaled: %.0f ms)\n", "",
                        n / 1e6, r.propagate_ms + r.smooth_ms, 1000 * n / 1e6);
    }
    std::printf("ms/NlogN x: whole field stage time per (N log2 N), prop x: propagation alone, relative to the first row\n"
                "  (1.00 = n log n scaling); sum_ms = prop_ms + smooth_ms, field_ms = the whole compute_cross_field call;\n"
                "  B/tri = peak bytes the field stage added, per triangle\n");

    std::printf("\nfield bench on a surface: the sphere octant (n^2 triangles), default options, fastest of %d runs;\n"
                "  expected: one singularity of k = -1; target: field time per triangle <= 1.5 x the plane's at 1M\n",
                kRepeats);
    std::printf("%10s %9s %9s %9s %9s %6s %5s %4s %10s %10s %7s\n", "triangles", "vertices", "prop_ms", "smooth_ms",
                "field_ms", "sing", "k=-1", "PH", "us/tri", "plane us", "ratio");
    for (int i = 0; i < n_targets; ++i) {
        const int n = std::max(2, int(std::lround(std::sqrt(targets[i]))));
        Run r = run_surface(n);
        if (!r.ok) {
            std::printf("%10d failed: %s\n", n * n, r.error.c_str());
            continue;
        }
        const double us = r.field_s * 1e6 / r.triangles;
        std::printf("%10d %9d %9.1f %9.1f %9.1f %6d %5d %4s %10.3f %10.3f %7.2f\n", r.triangles, r.vertices,
                    r.propagate_ms, r.smooth_ms, r.field_s * 1e3, r.singularities, r.minus,
                    r.poincare_hopf ? "ok" : "NO", us, planar_us[i], planar_us[i] > 0 ? us / planar_us[i] : 0.0);
    }
    std::printf("us/tri: the whole compute_cross_field call per triangle; plane us: the same on the plane's row of\n"
                "  that size above; ratio: surface / plane\n");
    return 0;
}
