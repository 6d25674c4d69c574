// Triangles laid out in 2-D charts for tracing (see trace_chart.hpp).
#include "layout/trace_chart.hpp"

#include <cmath>
#include <cstddef>

#include "core/constants.hpp"
#include "field/angles.hpp"
#include "geometry/vec3_math.hpp"

namespace crossblock {

namespace {

inline const Vec3& position(const TriMesh& m, int32_t t, int32_t i) {
    return m.positions[std::size_t(m.triangles[3 * std::size_t(t) + std::size_t(i)])];
}

// x - a in pt's chart, given the chart's unit axes in space (ex, ey) at corner 0.
struct ChartAxes {
    Vec3 origin, ex, ey;
};

// The chart's axes in space: corner 0 maps to chart p[0], and chart axes x, y to ex, ey.
// Solved from the placed edges 0->1 and 0->2 and their vectors in space, so the axes are
// right for any rigid placement (own_chart's, or one unfolded along a walk).
ChartAxes axes_of(const TriMesh& m, const PlacedTriangle& pt) {
    const Vec3 e1 = space::sub(position(m, pt.triangle, 1), position(m, pt.triangle, 0));
    const Vec3 e2 = space::sub(position(m, pt.triangle, 2), position(m, pt.triangle, 0));
    const Vec2 c1 = pt.p[1] - pt.p[0], c2 = pt.p[2] - pt.p[0];
    // [e1 e2] = [ex ey] [c1 c2]: [ex ey] = [e1 e2] [c1 c2]^-1.
    const double det = cross(c1, c2);
    ChartAxes a;
    a.origin = position(m, pt.triangle, 0);
    if (!(det != 0)) return a;
    const double i00 = c2.y / det, i01 = -c2.x / det, i10 = -c1.y / det, i11 = c1.x / det;
    a.ex = Vec3{e1.x * i00 + e2.x * i10, e1.y * i00 + e2.y * i10, e1.z * i00 + e2.z * i10};
    a.ey = Vec3{e1.x * i01 + e2.x * i11, e1.y * i01 + e2.y * i11, e1.z * i01 + e2.z * i11};
    return a;
}

}  // namespace

PlacedTriangle own_chart(const TriMesh& m, int32_t t) {
    PlacedTriangle pt;
    pt.triangle = t;
    if (!m.is_surface()) {
        for (int32_t i = 0; i < 3; ++i) pt.p[i] = m.vertices[std::size_t(m.triangles[3 * std::size_t(t) + std::size_t(i)])];
        return pt;
    }
    const Vec3 e1 = space::sub(position(m, t, 1), position(m, t, 0));
    const Vec3 e2 = space::sub(position(m, t, 2), position(m, t, 0));
    const double l1 = space::length(e1);
    pt.p[0] = Vec2{0, 0};
    pt.p[1] = Vec2{l1, 0};
    pt.p[2] = l1 > 0 ? Vec2{space::dot(e1, e2) / l1, space::length(space::cross(e1, e2)) / l1} : Vec2{};
    return pt;
}

PlacedTriangle unfold_across(const TriMesh& m, const PlacedTriangle& from, int32_t next) {
    if (!m.is_surface()) return own_chart(m, next);
    PlacedTriangle pt;
    pt.triangle = next;
    const int32_t* nt = &m.triangles[3 * std::size_t(next)];
    const int32_t* ft = &m.triangles[3 * std::size_t(from.triangle)];
    int32_t free_corner = -1;
    for (int32_t j = 0; j < 3; ++j) {
        int32_t k = 0;
        while (k < 3 && ft[k] != nt[j]) ++k;
        if (k < 3)
            pt.p[j] = from.p[k];
        else
            free_corner = j;
    }
    if (free_corner < 0) return from;  // not a neighbour: nothing to unfold
    // Counter-clockwise in next, the free corner lies left of the edge from its successor to
    // its predecessor, at its true distances from them.
    const int32_t ja = (free_corner + 1) % 3, jb = (free_corner + 2) % 3;
    const Vec3 a = m.positions[std::size_t(nt[ja])], b = m.positions[std::size_t(nt[jb])];
    const Vec3 x = m.positions[std::size_t(nt[free_corner])];
    const Vec3 ab = space::sub(b, a), ax = space::sub(x, a);
    const double l = space::length(ab);
    const Vec2 e = pt.p[jb] - pt.p[ja];
    const double le = std::sqrt(dot(e, e));
    if (!(l > 0) || !(le > 0)) return own_chart(m, next);
    const double along = space::dot(ax, ab) / l, off = space::length(space::cross(ab, ax)) / l;
    const Vec2 u = (1 / le) * e, left{-u.y, u.x};
    pt.p[free_corner] = pt.p[ja] + along * u + off * left;
    return pt;
}

Vec3 chart_to_space(const TriMesh& m, const PlacedTriangle& pt, Vec2 x) {
    if (!m.is_surface()) return Vec3{x.x, x.y, 0};
    const double area = cross(pt.p[1] - pt.p[0], pt.p[2] - pt.p[0]);
    if (!(area != 0)) return position(m, pt.triangle, 0);
    const double w0 = cross(pt.p[1] - x, pt.p[2] - x) / area, w1 = cross(pt.p[2] - x, pt.p[0] - x) / area;
    const double w2 = 1 - w0 - w1;
    const Vec3 &a = position(m, pt.triangle, 0), &b = position(m, pt.triangle, 1), &c = position(m, pt.triangle, 2);
    return Vec3{w0 * a.x + w1 * b.x + w2 * c.x, w0 * a.y + w1 * b.y + w2 * c.y, w0 * a.z + w1 * b.z + w2 * c.z};
}

Vec2 space_to_chart(const TriMesh& m, const PlacedTriangle& pt, const Vec3& x) {
    if (!m.is_surface()) return Vec2{x.x, x.y};
    const ChartAxes a = axes_of(m, pt);
    const Vec3 d = space::sub(x, a.origin);
    // Least squares for d = s ex + r ey (the axes are orthonormal for a rigid placement).
    return pt.p[0] + Vec2{space::dot(d, a.ex), space::dot(d, a.ey)};
}

Vec3 chart_direction_in_space(const TriMesh& m, const PlacedTriangle& pt, double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    if (!m.is_surface()) return Vec3{c, s, 0};
    const ChartAxes a = axes_of(m, pt);
    return Vec3{c * a.ex.x + s * a.ey.x, c * a.ex.y + s * a.ey.y, c * a.ex.z + s * a.ey.z};
}

double carry_direction(const PlacedTriangle& from, const PlacedTriangle& to, double angle) {
    const Vec2 a = from.p[1] - from.p[0], b = to.p[1] - to.p[0];
    if (a == b) return angle;  // one chart (always so in the plane)
    return angle + (std::atan2(b.y, b.x) - std::atan2(a.y, a.x));
}

double cross_in_chart(const TriMesh& m, const CrossField& f, const PlacedTriangle& pt, int32_t i, double near) {
    const int32_t v = m.triangles[3 * std::size_t(pt.triangle) + std::size_t(i)];
    if (f.planar) return f.theta[std::size_t(v)];
    // v's chart turns the corner's true angle into corner_angle: a direction at `off` from
    // the corner's first edge in the triangle is at off * scale in the chart. The cross is
    // read in the chart on the branch nearest the heading, and brought back by that scale.
    const std::size_t slot = 3 * std::size_t(pt.triangle) + std::size_t(i);
    const Vec2 e = pt.p[(i + 1) % 3] - pt.p[i], g = pt.p[(i + 2) % 3] - pt.p[i];
    const double first = std::atan2(e.y, e.x), true_angle = std::atan2(std::fabs(cross(e, g)), dot(e, g));
    const double scale = true_angle > 0 && f.corner_angle[slot] > 0 ? f.corner_angle[slot] / true_angle : 1.0;
    const double near_in_chart = f.corner_direction[slot] + scale * std::remainder(near - first, 2 * kPi);
    const double branch = nearest_representative(f.theta[std::size_t(v)], near_in_chart);
    return first + (branch - f.corner_direction[slot]) / scale;
}

}  // namespace crossblock
