// Angles and areas of the layout on a surface (see layout_geometry.hpp).
#include "layout/layout_geometry.hpp"

#include <cmath>
#include <cstddef>

#include "geometry/vec3_math.hpp"
#include "layout/faces.hpp"

namespace crossblock {

namespace {

// The index in Layout::points of point i along half-edge h.
std::size_t point_index(const Layout& layout, int32_t h, int32_t i) {
    const LayoutArc& a = layout.arcs[std::size_t(half_edge_arc(h))];
    return std::size_t(a.first + (half_edge_reversed(h) ? a.count - 1 - i : i));
}

}  // namespace

void tangent_axes(const Vec3& n, Vec3& u, Vec3& v) {
    const double ax = std::fabs(n.x), ay = std::fabs(n.y), az = std::fabs(n.z);
    const Vec3 axis = ax <= ay && ax <= az ? Vec3{1, 0, 0} : ay <= az ? Vec3{0, 1, 0} : Vec3{0, 0, 1};
    u = space::unit(space::cross(n, axis));
    v = space::cross(n, u);
}

double tangent_angle(const Vec3& n, const Vec3& d) {
    Vec3 u, v;
    tangent_axes(n, u, v);
    return std::atan2(space::dot(d, v), space::dot(d, u));
}

double turn_about(const Vec3& n, const Vec3& a, const Vec3& b) {
    return std::atan2(space::dot(n, space::cross(a, b)), space::dot(a, b));
}

Vec3 half_edge_space_point(const Layout& layout, int32_t h, int32_t i) {
    return layout.space_points[point_index(layout, h, i)];
}

Vec3 half_edge_normal(const Layout& layout, int32_t h, int32_t i) {
    return layout.point_normals[point_index(layout, h, i)];
}

}  // namespace crossblock
