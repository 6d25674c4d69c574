// Measures of a TriMesh: triangle angles and areas (paper §4.5, "reasonable angles and smoothly varying sizes").
#include "mesh/quality.hpp"

#include <algorithm>
#include <cmath>

#include "geometry/vec3_math.hpp"

namespace crossblock {

namespace {

constexpr double kDegrees = 57.29577951308232;

struct Corners {
    Vec2 a, b, c;
};

Corners corners(const TriMesh& mesh, int32_t t) {
    const std::size_t q = 3 * std::size_t(t);
    return {mesh.vertices[std::size_t(mesh.triangles[q])], mesh.vertices[std::size_t(mesh.triangles[q + 1])],
            mesh.vertices[std::size_t(mesh.triangles[q + 2])]};
}

// The angle between u and v, by atan2 of cross and dot: accurate for small angles too.
double angle(Vec2 u, Vec2 v) { return std::atan2(std::fabs(cross(u, v)), dot(u, v)); }

// A surface triangle (mesh.positions) in space: its three angles, and its area.
struct SpaceTriangle {
    double a = 0, b = 0, c = 0, area = 0;
};

SpaceTriangle space_triangle(const TriMesh& mesh, int32_t t) {
    const std::size_t q = 3 * std::size_t(t);
    const Vec3& p = mesh.positions[std::size_t(mesh.triangles[q])];
    const Vec3& r = mesh.positions[std::size_t(mesh.triangles[q + 1])];
    const Vec3& s = mesh.positions[std::size_t(mesh.triangles[q + 2])];
    SpaceTriangle k;
    k.a = space::angle_between(space::sub(r, p), space::sub(s, p));
    k.b = space::angle_between(space::sub(s, r), space::sub(p, r));
    k.c = space::angle_between(space::sub(p, s), space::sub(r, s));
    k.area = 0.5 * space::length(space::cross(space::sub(r, p), space::sub(s, p)));
    return k;
}

}  // namespace

double triangle_min_angle_deg(const TriMesh& mesh, int32_t t) {
    if (mesh.is_surface()) {
        SpaceTriangle k = space_triangle(mesh, t);
        return std::min(k.a, std::min(k.b, k.c)) * kDegrees;
    }
    Corners k = corners(mesh, t);
    double a = angle(k.b - k.a, k.c - k.a), b = angle(k.c - k.b, k.a - k.b), c = angle(k.a - k.c, k.b - k.c);
    return std::min(a, std::min(b, c)) * kDegrees;
}

double triangle_area(const TriMesh& mesh, int32_t t) {
    if (mesh.is_surface()) return space_triangle(mesh, t).area;
    Corners k = corners(mesh, t);
    return 0.5 * cross(k.b - k.a, k.c - k.a);
}

TriMeshQuality measure_quality(const TriMesh& mesh) {
    TriMeshQuality q;
    const int32_t n = mesh.triangle_count();
    if (n == 0) return q;
    q.min_angle_deg = 180;
    for (int32_t t = 0; t < n; ++t) {
        if (mesh.is_surface()) {
            SpaceTriangle k = space_triangle(mesh, t);
            q.min_angle_deg = std::min(q.min_angle_deg, std::min(k.a, std::min(k.b, k.c)) * kDegrees);
            q.max_angle_deg = std::max(q.max_angle_deg, std::max(k.a, std::max(k.b, k.c)) * kDegrees);
            q.area += k.area;
            continue;
        }
        Corners k = corners(mesh, t);
        double a = angle(k.b - k.a, k.c - k.a), b = angle(k.c - k.b, k.a - k.b), c = angle(k.a - k.c, k.b - k.c);
        q.min_angle_deg = std::min(q.min_angle_deg, std::min(a, std::min(b, c)) * kDegrees);
        q.max_angle_deg = std::max(q.max_angle_deg, std::max(a, std::max(b, c)) * kDegrees);
        q.area += 0.5 * cross(k.b - k.a, k.c - k.a);
    }
    return q;
}

}  // namespace crossblock
