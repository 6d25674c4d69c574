// Benchmark of isotropic remeshing (issue 17, geometry/remesh.hpp): an analytic surface remeshed
// to a target edge length; prints triangles in and out, time per output triangle, edge-length
// percentiles, the least angle, the largest distance of vertices and face centroids to the
// reference (a one-sided Hausdorff figure), and the arena's peak bytes per output triangle
// (the remeshing's, on top of the reference surface). Asserts nothing.
//
// Build: make build/bench/remesh     Run: build/bench/remesh [SURFACE H [ITERATIONS]] ...
// Default: the hemisphere (4 x 10 x 10 faces, unit radius) at h = 0.0075 with 3 iterations (the
// issue's CGAL comparison, about 300k output triangles), then the other analytic surfaces.
// SURFACE is one of analytic::families() or "slivers" (a quarter cylinder cut in 200 x 1 strips).
//
// Measured 2026-12-21 on the shared 2-core machine (load about 4, so times vary by 2x):
// hemisphere h 0.0075, 3 iterations: 400 -> 298,782 triangles in 1.5-2.3 s (5.1-7.8 us per
// triangle), 354 arena bytes per triangle, edges/h p5 0.77 p50 0.92 p95 1.14, least angle 19.9
// degrees (25.8 with 5 iterations). CGAL 5.5 (bench/cgal/run_remesh_cgal.sh) on the same file,
// edge length and iterations: 515,952 triangles in 12.2 s (23.7 us per triangle), least angle 17.7.
// Slivers of aspect 100 (slivers 0.02) cost 80 us and 7.7 kB per output triangle: the first
// splits overshoot the mesh 30-fold before the collapses take it back.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory_resource>
#include <string>
#include <vector>

#include "core/arena.hpp"
#include "core/constants.hpp"
#include "core/failure.hpp"
#include "geometry/closest_point.hpp"
#include "geometry/remesh.hpp"
#include "geometry/surface.hpp"
#include "geometry/vec3_math.hpp"
#include "../examples/geometries/analytic_surfaces.hpp"

namespace {

using namespace crossblock;

bool find_surface(const std::string& name, analytic::Surface& out) {
    if (name == "slivers") {
        out = analytic::quarter_cylinder(2, 200, 1);
        out.name = "slivers";
        return true;
    }
    for (analytic::Surface& s : analytic::families())
        if (s.name == name) {
            out = s;
            return true;
        }
    return false;
}

void run(const analytic::Surface& a, double h, int iterations) {
    Arena memory(nullptr, nullptr, nullptr, 0);  // the library's arena: its peak is what a context needs
    TriangleSoup soup(&memory);
    soup.name = a.name.c_str();
    for (const auto& p : a.points) soup.points.push_back({p[0], p[1], p[2]});
    for (const auto& t : a.triangles) soup.triangles.push_back({t[0], t[1], t[2]});
    Surface ref(&memory);
    build_surface(ref, soup, {}, &memory);
    const std::size_t before = memory.used();
    Surface out(&memory);
    RemeshOptions o;
    o.target_edge = h;
    o.iterations = iterations;
    RemeshStats stats;
    auto t0 = std::chrono::steady_clock::now();
    try {
        remesh_surface(out, ref, o, &memory, &stats);
    } catch (const Failure& f) {
        std::printf("%-26s h %-8g FAILED: %s\n", a.name.c_str(), h, f.message());
        return;
    }
    auto t1 = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(t1 - t0).count();
    const std::size_t bytes = memory.peak() - before;

    std::pmr::monotonic_buffer_resource scratch;
    SurfaceLocator locate(ref, &scratch);
    double vertex_far = 0, centroid_far = 0, min_angle = 180;
    for (const Vec3& p : out.points) vertex_far = std::max(vertex_far, std::sqrt(locate.closest(p).distance2));
    std::vector<double> lengths;
    int32_t turned = 0;
    for (int32_t t = 0; t < out.triangle_count(); ++t) {
        const int32_t* v = &out.triangles[std::size_t(3 * t)];
        Vec3 p[3] = {out.points[std::size_t(v[0])], out.points[std::size_t(v[1])], out.points[std::size_t(v[2])]};
        Vec3 c{(p[0].x + p[1].x + p[2].x) / 3, (p[0].y + p[1].y + p[2].y) / 3, (p[0].z + p[1].z + p[2].z) / 3};
        SurfacePoint near = locate.closest(c);
        centroid_far = std::max(centroid_far, std::sqrt(near.distance2));
        Vec3 n = space::unit(space::cross(space::sub(p[1], p[0]), space::sub(p[2], p[0])));
        turned += !(space::dot(n, locate.normal(near.triangle)) > 0);
        for (int k = 0; k < 3; ++k) {
            min_angle = std::min(min_angle, space::angle_between(space::sub(p[(k + 1) % 3], p[k]),
                                                                 space::sub(p[(k + 2) % 3], p[k])) * 180 / kPi);
            int32_t a0 = v[(k + 1) % 3], b0 = v[(k + 2) % 3];
            if (a0 < b0 || out.neighbours[std::size_t(3 * t + k)] < 0)
                lengths.push_back(space::length(space::sub(out.points[std::size_t(a0)], out.points[std::size_t(b0)])) / h);
        }
    }
    std::sort(lengths.begin(), lengths.end());
    auto pct = [&](double f) { return lengths[std::size_t(f * double(lengths.size() - 1))]; };
    std::size_t band = 0;
    for (double l : lengths) band += l >= 0.5 && l <= 1.5;
    std::printf("%-26s h %-8g it %d: %7d -> %8d tri, %7.3f s, %6.3f us/tri, %5.0f B/tri | edge/h p1 %.2f p5 %.2f "
                "p50 %.2f p95 %.2f p99 %.2f, in [0.5,1.5] %.3f | min angle %5.2f | far: vertex %.1e, centroid "
                "%.4f h | turned %d | splits %lld collapses %lld (refused %lld) flips %lld moves %lld pinned %d | "
                "chi %d loops %zu corners %zu GB %s\n",
                a.name.c_str(), h, iterations, ref.triangle_count(), out.triangle_count(), seconds,
                1e6 * seconds / out.triangle_count(), double(bytes) / out.triangle_count(), pct(0.01), pct(0.05),
                pct(0.5), pct(0.95), pct(0.99), double(band) / double(lengths.size()), min_angle, vertex_far,
                centroid_far / h, turned, (long long)stats.splits, (long long)stats.collapses,
                (long long)stats.refused_collapses, (long long)stats.flips, (long long)stats.moves,
                stats.pinned_vertices, out.euler_characteristic, out.loops.size(), out.corners.size(),
                out.gauss_bonnet_holds() ? "ok" : "BROKEN");
}

}  // namespace

int main(int argc, char** argv) {
    if (argc >= 3) {
        for (int i = 1; i + 1 < argc;) {
            analytic::Surface a;
            if (!find_surface(argv[i], a)) {
                std::fprintf(stderr, "unknown surface %s\n", argv[i]);
                return 2;
            }
            double h = std::atof(argv[i + 1]);
            int iterations = 5;
            if (i + 2 < argc && std::atoi(argv[i + 2]) > 0 && std::string(argv[i + 2]).find('.') == std::string::npos) {
                iterations = std::atoi(argv[i + 2]);
                i += 3;
            } else {
                i += 2;
            }
            run(a, h, iterations);
        }
        return 0;
    }
    run(analytic::hemisphere(), 0.0075, 3);
    run(analytic::hemisphere(), 0.0075, 5);
    for (const analytic::Surface& a : analytic::families()) run(a, 0.05, 5);
    analytic::Surface slivers;
    find_surface("slivers", slivers);
    run(slivers, 0.05, 5);
    return 0;
}
