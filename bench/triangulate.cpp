// Benchmark of the triangulate stage (paper §4.5): the unit square at a uniform size, 100k to 4M triangles; prints speed and memory, asserts nothing.
//
// Build: g++ -std=c++17 -O2 -DNDEBUG -Iinclude -Isrc src/core/*.cpp src/geometry/*.cpp src/mesh/*.cpp bench/triangulate.cpp -o /tmp/bench_triangulate
// Run:   /tmp/bench_triangulate [triangles ...]     (default 100000 1000000 4000000)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory_resource>
#include <string>

#include "core/failure.hpp"
#include "geometry/domain.hpp"
#include "geometry/metric.hpp"
#include "geometry/parse.hpp"
#include "mesh/quality.hpp"
#include "mesh/triangulate.hpp"
#include "../tests/counting_resource.hpp"

namespace {

using cbtest::CountingResource;

struct Run {
    int32_t triangles = 0, vertices = 0;
    double wall_s = 0, cpu_s = 0;
    std::size_t peak_bytes = 0;
    double min_angle = 0;
};

Run run(const crossblock::Domain& domain, double h) {
    CountingResource counting;
    crossblock::Metric metric(domain, h);
    crossblock::TriangulateOptions options;
    Run r;
    std::clock_t c0 = std::clock();
    auto w0 = std::chrono::steady_clock::now();
    {
        crossblock::TriMesh mesh = crossblock::triangulate(domain, metric, options, &counting);
        r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
        r.cpu_s = double(std::clock() - c0) / CLOCKS_PER_SEC;
        r.triangles = mesh.triangle_count();
        r.vertices = mesh.vertex_count();
        r.min_angle = crossblock::measure_quality(mesh).min_angle_deg;
    }
    r.peak_bytes = counting.peak;
    return r;
}

}  // namespace

int main(int argc, char** argv) {
    std::pmr::monotonic_buffer_resource domain_memory;
    crossblock::Domain domain(&domain_memory);
    domain.name = "unit square";
    const std::string text = "crossblock 1\nrect 0 0 1 1\n";
    try {
        crossblock::parse_cbg(domain, text.data(), text.size());
        crossblock::validate_domain(domain);
    } catch (const crossblock::Failure& f) {
        std::fprintf(stderr, "bench: %s\n", f.message());
        return 1;
    }
    double targets[16] = {1e5, 1e6, 4e6};
    int n_targets = 3;
    if (argc > 1) {
        n_targets = 0;
        for (int i = 1; i < argc && n_targets < 16; ++i) targets[n_targets++] = std::atof(argv[i]);
    }
    // Triangles per area / (sqrt(3)/4 h^2), measured once on a small mesh, turns a wanted
    // count into a size.
    const double kEquilateral = 0.4330127018922193;
    Run probe = run(domain, std::sqrt(1 / (kEquilateral * 2e4)));
    const double ratio = probe.triangles / 2e4;
    std::printf("triangulate bench: unit square, uniform size, min angle 28 deg (size calibration: %.3f x area/(0.433 h^2))\n",
                ratio);
    std::printf("%12s %10s %10s %9s %9s %14s %14s %11s %9s\n", "triangles", "vertices", "h", "wall_s",
                "cpu_s", "tri/s (wall)", "tri/s (cpu)", "bytes/tri", "min_deg");
    double previous_per = 0, previous_n = 0;
    for (int i = 0; i < n_targets; ++i) {
        double h = std::sqrt(ratio / (kEquilateral * targets[i]));
        Run r;
        try {
            r = run(domain, h);
        } catch (const crossblock::Failure& f) {
            std::printf("%12.0f failed: %s\n", targets[i], f.message());
            continue;
        }
        std::printf("%12d %10d %10.3g %9.3f %9.3f %14.0f %14.0f %11.1f %9.2f\n", r.triangles, r.vertices, h,
                    r.wall_s, r.cpu_s, r.triangles / r.wall_s, r.triangles / r.cpu_s,
                    double(r.peak_bytes) / r.triangles, r.min_angle);
        double per = r.cpu_s / r.triangles;
        if (previous_n > 0)
            std::printf("%12s cpu time per triangle x%.2f for x%.1f triangles (n log n would be x%.2f)\n", "",
                        per / previous_per, r.triangles / previous_n,
                        std::log(double(r.triangles)) / std::log(previous_n));
        previous_per = per;
        previous_n = r.triangles;
    }
    return 0;
}
