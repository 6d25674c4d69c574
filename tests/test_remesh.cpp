// Isotropic remeshing of surfaces (issue 17, geometry/remesh.hpp) and the closest-point trees it
// projects with (geometry/closest_point.hpp): on the analytic surfaces at several sizes, moved
// and scaled, the topology, loops, corners and Gauss-Bonnet of the reference are kept, every
// vertex lies on the reference, no face turns over, and the edges are near the target.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory_resource>
#include <new>
#include <random>
#include <string>
#include <vector>

#include "core/constants.hpp"
#include "core/failure.hpp"
#include "counting_resource.hpp"
#include "geometry/closest_point.hpp"
#include "geometry/remesh.hpp"
#include "geometry/surface.hpp"
#include "geometry/vec3_math.hpp"
#include "surface_soups.hpp"

using namespace crossblock;
using cbtest::Motion;

namespace {

Vec3 vsub(const Vec3& a, const Vec3& b) { return space::sub(a, b); }
double dist2(const Vec3& a, const Vec3& b) { return space::dot(vsub(a, b), vsub(a, b)); }

void build(Surface& s, const analytic::Surface& a, const Motion& m, std::pmr::memory_resource* memory,
           const SurfaceOptions& o = {}) {
    TriangleSoup soup(memory);
    cbtest::fill_soup(soup, a, m);
    build_surface(s, soup, o, memory);
}

// The figures of a remeshed surface measured against its reference.
struct Quality {
    double max_vertex_distance = 0;   // vertices to the reference (should be rounding)
    double max_centroid_distance = 0;  // face centroids to the reference: the chord error
    double within_band = 0;           // fraction of edges in [0.5 h, 1.5 h]
    double min_angle_deg = 180;
    double p05 = 0, p50 = 0, p95 = 0;  // edge length percentiles / h
    int32_t turned_faces = 0;          // against the reference below their centroid
};

Quality measure(const Surface& out, const Surface& ref, double h) {
    std::pmr::monotonic_buffer_resource memory;
    SurfaceLocator locate(ref, &memory);
    Quality q;
    for (const Vec3& p : out.points)
        q.max_vertex_distance = std::max(q.max_vertex_distance, std::sqrt(locate.closest(p).distance2));
    std::vector<double> lengths;
    for (int32_t t = 0; t < out.triangle_count(); ++t) {
        const int32_t* v = &out.triangles[std::size_t(3 * t)];
        Vec3 p[3] = {out.points[std::size_t(v[0])], out.points[std::size_t(v[1])], out.points[std::size_t(v[2])]};
        Vec3 c{(p[0].x + p[1].x + p[2].x) / 3, (p[0].y + p[1].y + p[2].y) / 3, (p[0].z + p[1].z + p[2].z) / 3};
        SurfacePoint near = locate.closest(c);
        q.max_centroid_distance = std::max(q.max_centroid_distance, std::sqrt(near.distance2));
        Vec3 n = space::unit(space::cross(vsub(p[1], p[0]), vsub(p[2], p[0])));
        if (!(space::dot(n, locate.normal(near.triangle)) > 0)) ++q.turned_faces;
        for (int k = 0; k < 3; ++k) {
            double angle = space::angle_between(vsub(p[(k + 1) % 3], p[k]), vsub(p[(k + 2) % 3], p[k]));
            q.min_angle_deg = std::min(q.min_angle_deg, angle * 180 / kPi);
            // Each inner edge once (from its lower end), loop edges always.
            int32_t a = v[(k + 1) % 3], b = v[(k + 2) % 3];
            if (a < b || out.neighbours[std::size_t(3 * t + k)] < 0)
                lengths.push_back(std::sqrt(dist2(out.points[std::size_t(a)], out.points[std::size_t(b)])) / h);
        }
    }
    std::sort(lengths.begin(), lengths.end());
    std::size_t in = 0;
    for (double l : lengths) in += l >= 0.5 && l <= 1.5;
    q.within_band = double(in) / double(lengths.size());
    auto at = [&](double f) { return lengths[std::size_t(f * double(lengths.size() - 1))]; };
    q.p05 = at(0.05), q.p50 = at(0.5), q.p95 = at(0.95);
    return q;
}

std::vector<int32_t> corner_numbers(const Surface& s) {
    std::vector<int32_t> n;
    for (const SurfaceCorner& c : s.corners) n.push_back(c.n);
    std::sort(n.begin(), n.end());
    return n;
}

// The surfaces remeshing must handle (the Moebius strip is refused before).
std::vector<analytic::Surface> remesh_families() {
    std::vector<analytic::Surface> all = analytic::families();
    return all;
}

}  // namespace

TEST_CASE("closest point: on a triangle, nothing in it is nearer, and the weights give the point") {
    std::mt19937_64 random(5);
    std::uniform_real_distribution<double> coordinate(-2, 2), unit(0, 1);
    for (int i = 0; i < 2000; ++i) {
        Vec3 a{coordinate(random), coordinate(random), coordinate(random)};
        Vec3 b{coordinate(random), coordinate(random), coordinate(random)};
        Vec3 c{coordinate(random), coordinate(random), coordinate(random)};
        Vec3 q{coordinate(random), coordinate(random), coordinate(random)};
        double w[3];
        Vec3 p = closest_on_triangle(q, a, b, c, w);
        Vec3 r{w[0] * a.x + w[1] * b.x + w[2] * c.x, w[0] * a.y + w[1] * b.y + w[2] * c.y,
               w[0] * a.z + w[1] * b.z + w[2] * c.z};
        REQUIRE(std::sqrt(dist2(r, p)) <= 1e-12 * 10);
        for (int k = 0; k < 3; ++k) REQUIRE(w[k] >= -1e-12);
        const double d = dist2(p, q);
        // Samples of the triangle, corners and edges included, are no nearer (to rounding).
        for (int j = 0; j < 200; ++j) {
            double s = unit(random), t = unit(random);
            if (j % 4 == 0) t = 0;
            if (s + t > 1) s = 1 - s, t = 1 - t;
            Vec3 x{a.x + s * (b.x - a.x) + t * (c.x - a.x), a.y + s * (b.y - a.y) + t * (c.y - a.y),
                   a.z + s * (b.z - a.z) + t * (c.z - a.z)};
            REQUIRE(dist2(x, q) >= d - 1e-12);
        }
    }
}

TEST_CASE("closest point: the box trees agree with brute force on random queries") {
    std::pmr::monotonic_buffer_resource memory;
    std::mt19937_64 random(17);
    for (const analytic::Surface& a : {analytic::torus(), analytic::cube(4), analytic::saddle(9), analytic::hemisphere(6)}) {
        CAPTURE(a.name);
        Surface s(&memory);
        build(s, a, {}, &memory);
        SurfaceLocator locate(s, &memory);
        CurveLocator curves(s, &memory);
        std::uniform_real_distribution<double> coordinate(-3, 3);
        std::uniform_int_distribution<int32_t> triangle(0, s.triangle_count() - 1);
        for (int i = 0; i < 400; ++i) {
            Vec3 q{coordinate(random), coordinate(random), coordinate(random)};
            if (i % 2) q = {q.x / 3, q.y / 3, q.z / 3};  // near the surface too
            double best = HUGE_VAL;
            for (int32_t t = 0; t < s.triangle_count(); ++t) {
                const int32_t* v = &s.triangles[std::size_t(3 * t)];
                double w[3];
                Vec3 p = closest_on_triangle(q, s.points[std::size_t(v[0])], s.points[std::size_t(v[1])],
                                             s.points[std::size_t(v[2])], w);
                best = std::min(best, dist2(p, q));
            }
            SurfacePoint found = locate.closest(q, i % 3 ? triangle(random) : -1);
            REQUIRE(found.distance2 == best);
            // The barycentric coordinates give the point back, inside the triangle.
            const int32_t* v = &s.triangles[std::size_t(3 * found.triangle)];
            Vec3 r{}, p[3] = {s.points[std::size_t(v[0])], s.points[std::size_t(v[1])], s.points[std::size_t(v[2])]};
            for (int k = 0; k < 3; ++k) {
                REQUIRE(found.b[k] >= -1e-12);
                r = {r.x + found.b[k] * p[k].x, r.y + found.b[k] * p[k].y, r.z + found.b[k] * p[k].z};
            }
            REQUIRE(std::sqrt(dist2(r, found.point)) <= 1e-12 * 4);
            for (int32_t c = 0; c < curves.curve_count(); ++c) {
                // Brute force over the curve's own polyline.
                const Vector<int32_t>& poly = c < int32_t(s.loops.size())
                                                  ? s.loops[std::size_t(c)].vertices
                                                  : s.features[std::size_t(c) - s.loops.size()].vertices;
                const bool closed = c < int32_t(s.loops.size()) || s.features[std::size_t(c) - s.loops.size()].closed;
                double curve_best = HUGE_VAL;
                const std::size_t segments = closed ? poly.size() : poly.size() - 1;
                for (std::size_t k = 0; k < segments; ++k) {
                    double t;
                    Vec3 p2 = closest_on_segment(q, s.points[std::size_t(poly[k])],
                                                 s.points[std::size_t(poly[(k + 1) % poly.size()])], t);
                    curve_best = std::min(curve_best, dist2(p2, q));
                }
                CurvePoint cp = curves.closest(c, q);
                REQUIRE(cp.distance2 == curve_best);
                REQUIRE(curves.segment_curve(cp.segment) == c);
                REQUIRE(curves.segment_triangle(cp.segment) >= 0);
            }
        }
    }
}

TEST_CASE("remesh: topology, corners, Gauss-Bonnet, closeness and edge lengths on the analytic surfaces") {
    for (const analytic::Surface& a : remesh_families()) {
        for (double h : {0.25, 0.12, 0.06}) {
            int motion_index = 0;
            for (const Motion& m : cbtest::motions()) {
                CAPTURE(a.name);
                CAPTURE(h);
                CAPTURE(motion_index);
                std::pmr::monotonic_buffer_resource memory;
                Surface ref(&memory), out(&memory);
                build(ref, a, m, &memory);
                RemeshOptions o;
                o.target_edge = h * m.scale;
                RemeshStats stats;
                remesh_surface(out, ref, o, &memory, &stats);
                REQUIRE(out.euler_characteristic == ref.euler_characteristic);
                REQUIRE(out.loops.size() == ref.loops.size());
                REQUIRE(out.features.size() == ref.features.size());
                REQUIRE(out.corners.size() == ref.corners.size());
                REQUIRE(corner_numbers(out) == corner_numbers(ref));
                for (std::size_t k = 0; k < ref.corners.size(); ++k)
                    CHECK(out.points[std::size_t(out.corners[k].vertex)].x ==
                          ref.points[std::size_t(ref.corners[k].vertex)].x);
                REQUIRE(out.gauss_bonnet_holds());
                // The curvature is the reference's: only the corners' and loops' share moves.
                CHECK(std::fabs(out.total_gaussian_curvature + out.total_boundary_turning -
                                ref.total_gaussian_curvature - ref.total_boundary_turning) < 1e-6);
                Quality q = measure(out, ref, o.target_edge);
                if (motion_index == 0)
                    MESSAGE(a.name << " h " << h << ": " << ref.triangle_count() << " -> " << out.triangle_count()
                                   << " triangles, edges/h p5 " << q.p05 << " p50 " << q.p50 << " p95 " << q.p95
                                   << ", in band " << q.within_band << ", min angle " << q.min_angle_deg
                                   << ", chord " << q.max_centroid_distance / o.target_edge << " h, collapses refused "
                                   << stats.refused_collapses);
                REQUIRE(q.max_vertex_distance <= 1e-9 * ref.bounding_diagonal);
                REQUIRE(q.turned_faces == 0);
                // The band is loose where the surface is no larger than a few edges.
                if (ref.area > 40 * o.target_edge * o.target_edge) CHECK(q.within_band >= 0.9);
                CHECK(q.min_angle_deg >= 5);
                // On the sphere pieces, every vertex is within the reference's own chord error.
                if (motion_index == 0 && (a.name == "hemisphere" || a.name == "sphere" || a.name == "sphere_octant"))
                    for (const Vec3& p : out.points) REQUIRE(std::fabs(space::length(p) - 1) < 0.02);
                ++motion_index;
            }
        }
    }
}

TEST_CASE("remesh: a target larger than the surface keeps its topology, loops and corners") {
    // The coarsest mesh the guards allow: curves keep their arcs (no chord further than a tenth
    // of its length from its curve), so the corners keep their n_c.
    for (const analytic::Surface& a : remesh_families()) {
        CAPTURE(a.name);
        std::pmr::monotonic_buffer_resource memory;
        Surface ref(&memory), out(&memory);
        build(ref, a, {}, &memory);
        RemeshOptions o;
        o.target_edge = 5;
        remesh_surface(out, ref, o, &memory);
        REQUIRE(out.euler_characteristic == ref.euler_characteristic);
        REQUIRE(out.loops.size() == ref.loops.size());
        REQUIRE(corner_numbers(out) == corner_numbers(ref));
        REQUIRE(out.gauss_bonnet_holds());
        Quality q = measure(out, ref, o.target_edge);
        REQUIRE(q.max_vertex_distance <= 1e-9 * ref.bounding_diagonal);
        // The whole torus at h = 5 is 22 faces through its tube: the guards are per vertex, and
        // the reference under a centroid may be the tube's other side.
        if (a.name != "torus") CHECK(q.turned_faces == 0);
    }
}

TEST_CASE("remesh: a feature line with free ends stays on its line, its ends stay put") {
    // The quarter cylinder (10 x 10 cells, height 2) with a line round it at z = 1 from u = 2 to
    // 8: two free ends, each a corner of the whole turn (n_c = 4).
    analytic::Surface a = analytic::quarter_cylinder(2, 10, 10);
    std::pmr::monotonic_buffer_resource memory;
    TriangleSoup soup(&memory);
    cbtest::fill_soup(soup, a);
    soup.lines.emplace_back(&memory);
    for (int32_t i = 2; i <= 8; ++i) soup.lines.back().points.push_back(i * 11 + 5);
    Surface ref(&memory);
    build_surface(ref, soup, {}, &memory);
    REQUIRE(ref.features.size() == 1);
    for (double h : {0.3, 0.1, 0.04}) {
        CAPTURE(h);
        Surface out(&memory);
        RemeshOptions o;
        o.target_edge = h;
        remesh_surface(out, ref, o, &memory);
        REQUIRE(out.features.size() == 1);
        REQUIRE(out.features[0].line == 0);
        REQUIRE(corner_numbers(out) == corner_numbers(ref));
        REQUIRE(out.gauss_bonnet_holds());
        const Vector<int32_t>& f = out.features[0].vertices;
        const Vector<int32_t>& g = ref.features[0].vertices;
        const Vec3 &f0 = out.points[std::size_t(f.front())], &f1 = out.points[std::size_t(f.back())];
        const Vec3 &g0 = ref.points[std::size_t(g.front())], &g1 = ref.points[std::size_t(g.back())];
        REQUIRE(std::min(dist2(f0, g0) + dist2(f1, g1), dist2(f0, g1) + dist2(f1, g0)) == 0);
        for (int32_t v : f) REQUIRE(std::fabs(out.points[std::size_t(v)].z - 1) < 1e-12);
        // Its edges are near the target too (the arc is 6/10 of a quarter circle).
        if (h < 0.2) CHECK(f.size() >= std::size_t(0.6 * kPi / 2 / (4.0 / 3 * h)));
        Quality q = measure(out, ref, h);
        CHECK(q.within_band >= 0.9);
        CHECK(q.turned_faces == 0);
    }
}

TEST_CASE("remesh: a sliver soup becomes isotropic") {
    // A quarter cylinder in long thin strips: the input's edges are 20 times the target one way
    // and a twentieth the other.
    std::pmr::monotonic_buffer_resource memory;
    Surface ref(&memory), out(&memory);
    build(ref, analytic::quarter_cylinder(2, 200, 1), {}, &memory);
    RemeshOptions o;
    o.target_edge = 0.1;
    remesh_surface(out, ref, o, &memory);
    Quality q = measure(out, ref, o.target_edge);
    MESSAGE("slivers: " << ref.triangle_count() << " -> " << out.triangle_count() << ", in band " << q.within_band
                        << ", min angle " << q.min_angle_deg);
    CHECK(q.within_band >= 0.9);
    CHECK(q.min_angle_deg >= 15);
    REQUIRE(out.corners.size() == 4);
    REQUIRE(out.gauss_bonnet_holds());
}

TEST_CASE("remesh: deterministic, on its arena only, refuses bad targets") {
    analytic::Surface a = analytic::torus_inside();
    std::pmr::monotonic_buffer_resource memory;
    Surface ref(&memory);
    build(ref, a, {}, &memory);
    RemeshOptions o;
    o.target_edge = 0.1;
    Surface one(&memory), two(&memory);
    {
        cbtest::DefaultResourceGuard guard;  // any container off the arena would throw
        remesh_surface(one, ref, o, &memory);
        remesh_surface(two, ref, o, &memory);
    }
    REQUIRE(one.points.size() == two.points.size());
    REQUIRE(std::equal(one.triangles.begin(), one.triangles.end(), two.triangles.begin()));
    for (std::size_t i = 0; i < one.points.size(); ++i) {
        REQUIRE(one.points[i].x == two.points[i].x);
        REQUIRE(one.points[i].y == two.points[i].y);
        REQUIRE(one.points[i].z == two.points[i].z);
    }
    for (double bad : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
        Surface s(&memory);
        o.target_edge = bad;
        try {
            remesh_surface(s, ref, o, &memory);
            FAIL("accepted a target of " << bad);
        } catch (const Failure& f) {
            CHECK(f.status() == Status::usage);
        }
    }
    {
        Surface s(&memory);
        o.target_edge = 1e-6;
        try {
            remesh_surface(s, ref, o, &memory);
            FAIL("accepted a target needing 1e12 triangles");
        } catch (const Failure& f) {
            CHECK(f.status() == Status::limit);
        }
    }
    // A small fixed buffer runs out: std::bad_alloc, not a crash.
    std::vector<unsigned char> buffer(64 * 1024);
    std::pmr::monotonic_buffer_resource small(buffer.data(), buffer.size(), std::pmr::null_memory_resource());
    Surface s(&small);
    o.target_edge = 0.05;
    CHECK_THROWS_AS(remesh_surface(s, ref, o, &small), std::bad_alloc);
}
