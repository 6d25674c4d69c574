// Measures of a TriMesh: triangle angles and areas (paper §4.5, "reasonable angles and smoothly varying sizes").
#include "mesh/quality.hpp"

#include <algorithm>
#include <cmath>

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

}  // namespace

double triangle_min_angle_deg(const TriMesh& mesh, int32_t t) {
    Corners k = corners(mesh, t);
    double a = angle(k.b - k.a, k.c - k.a), b = angle(k.c - k.b, k.a - k.b), c = angle(k.a - k.c, k.b - k.c);
    return std::min(a, std::min(b, c)) * kDegrees;
}

double triangle_area(const TriMesh& mesh, int32_t t) {
    Corners k = corners(mesh, t);
    return 0.5 * cross(k.b - k.a, k.c - k.a);
}

TriMeshQuality measure_quality(const TriMesh& mesh) {
    TriMeshQuality q;
    const int32_t n = mesh.triangle_count();
    if (n == 0) return q;
    q.min_angle_deg = 180;
    for (int32_t t = 0; t < n; ++t) {
        Corners k = corners(mesh, t);
        double a = angle(k.b - k.a, k.c - k.a), b = angle(k.c - k.b, k.a - k.b), c = angle(k.a - k.c, k.b - k.c);
        q.min_angle_deg = std::min(q.min_angle_deg, std::min(a, std::min(b, c)) * kDegrees);
        q.max_angle_deg = std::max(q.max_angle_deg, std::max(a, std::max(b, c)) * kDegrees);
        q.area += 0.5 * cross(k.b - k.a, k.c - k.a);
    }
    return q;
}

}  // namespace crossblock
