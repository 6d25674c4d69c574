// Vertex charts on a triangulated surface (design §9, paper Eq. 19): frames, discrete Levi-Civita transport along edges, the angle defect of each triangle.
#include <cmath>

#include "core/constants.hpp"
#include "core/failure.hpp"
#include "field/field_steps.hpp"
#include "geometry/vec3_math.hpp"

namespace crossblock {

namespace {

Vec3 point(const TriMesh& m, int32_t t, int32_t corner) {
    return m.positions[std::size_t(m.triangles[std::size_t(3 * t + corner)])];
}

// Triangle t's three true angles into angles[0..2], and its normal (twice the area long) added
// to its vertices' frames' n. The cross product of two edges at any corner is the same vector,
// so one serves all three: angle = atan2(|N|, e1 . e2), whatever the edges' lengths.
void measure_triangle(const TriMesh& m, int32_t t, double* angles, CrossField& f) {
    const Vec3 p[3] = {point(m, t, 0), point(m, t, 1), point(m, t, 2)};
    const Vec3 normal = space::cross(space::sub(p[1], p[0]), space::sub(p[2], p[0]));
    const double twice_area = space::length(normal);
    for (int32_t i = 0; i < 3; ++i) {
        const Vec3 a = space::sub(p[(i + 1) % 3], p[i]), b = space::sub(p[(i + 2) % 3], p[i]);
        angles[i] = std::atan2(twice_area, space::dot(a, b));
        Vec3& n = f.frames[std::size_t(m.triangles[std::size_t(3 * t + i)])].n;
        n = Vec3{n.x + normal.x, n.y + normal.y, n.z + normal.z};
    }
}

// (-pi, pi]
double wrap_angle(double a) {
    a = std::remainder(a, 2 * kPi);
    return a <= -kPi ? a + 2 * kPi : a;
}

// The triangle a vertex's walk starts from: on a loop the one whose first edge (v to the next
// corner) is on the loop, so the walk turns counter-clockwise through the whole fan; on a
// feature the first whose first edge is cut, so the ring closes on a cut; inside, the
// lowest-numbered one. Returns its corner at v through `corner`.
int32_t first_triangle(const TriMesh& m, const MeshEdges& e, int32_t v, int32_t& corner) {
    const int32_t begin = e.vertex_triangle_start[std::size_t(v)], end = e.vertex_triangle_start[std::size_t(v) + 1];
    for (int32_t s = begin; s < end; ++s) {
        const int32_t t = e.vertex_triangles[std::size_t(s)];
        const int32_t i = corner_of(m, t, v);
        if (m.neighbours[std::size_t(3 * t + (i + 2) % 3)] < 0) {
            corner = i;
            return t;
        }
    }
    for (int32_t s = begin; s < end; ++s) {
        const int32_t t = e.vertex_triangles[std::size_t(s)];
        const int32_t i = corner_of(m, t, v);
        if (edge_is_cut(m.edge_tags[std::size_t(3 * t + (i + 2) % 3)])) {
            corner = i;
            return t;
        }
    }
    const int32_t t = e.vertex_triangles[std::size_t(begin)];
    corner = corner_of(m, t, v);
    return t;
}

// Walks the one-ring of v counter-clockwise from (t, i), calling visit(t, i) on each triangle;
// stops at a loop edge or back at the start. Returns the number of triangles walked.
template <class Visit>
int32_t walk_one_ring(const TriMesh& m, const MeshEdges& e, int32_t v, int32_t t, int32_t i, Visit&& visit) {
    const int32_t count = e.vertex_triangle_start[std::size_t(v) + 1] - e.vertex_triangle_start[std::size_t(v)];
    const int32_t start = t;
    for (int32_t steps = 0;; ++steps) {
        if (steps >= count) {
            if (t == start) return steps;
            throw Failure(Status::internal, {}, "field: a vertex's one-ring does not close");
        }
        visit(t, i);
        t = m.neighbours[std::size_t(3 * t + (i + 1) % 3)];  // across edge v -> previous corner
        if (t < 0) return steps + 1;
        if (t == start) return steps + 1;
        i = corner_of(m, t, v);
    }
}

}  // namespace

void set_surface_frames(const TriMesh& m, CrossField& f) {
    const MeshEdges& e = f.edges;
    const int32_t nv = m.vertex_count(), nt = m.triangle_count();
    f.planar = false;
    f.frames.assign(std::size_t(nv), TangentFrame{});
    f.edge_direction.assign(std::size_t(2 * e.edge_count()), 0.0);
    f.corner_direction.assign(std::size_t(3 * nt), 0.0);
    f.corner_angle.assign(std::size_t(3 * nt), 0.0);
    f.angle_defect.assign(std::size_t(nt), 0.0);

    // One pass over the triangles: true angles (in corner_angle until the charts scale them)
    // and the area-weighted normals (summed in frames[].n, in triangle order).
    for (TangentFrame& frame : f.frames) frame.n = Vec3{};
    for (int32_t t = 0; t < nt; ++t) measure_triangle(m, t, &f.corner_angle[std::size_t(3 * t)], f);

    for (int32_t v = 0; v < nv; ++v) {
        if (e.vertex_triangle_start[std::size_t(v) + 1] == e.vertex_triangle_start[std::size_t(v)]) continue;
        int32_t i0 = 0;
        const int32_t t0 = first_triangle(m, e, v, i0);
        // A ring that starts on a cut (a loop or a feature) keeps its true angles.
        const bool on_cut = edge_is_cut(m.edge_tags[std::size_t(3 * t0 + (i0 + 2) % 3)]);
        double total = 0;
        walk_one_ring(m, e, v, t0, i0, [&](int32_t t, int32_t i) { total += f.corner_angle[std::size_t(3 * t + i)]; });
        // Inside, the one-ring is laid flat by scaling its angles to 2 pi: the curvature
        // becomes holonomy of the triangles. On a loop or a feature the true angles stay, and
        // the turning of the cut surface's boundary is counted by its corners (Eq. 10).
        const double scale = on_cut || !(total > 0) ? 1.0 : 2 * kPi / total;
        const int32_t start_edge = e.triangle_edges[std::size_t(3 * t0 + (i0 + 2) % 3)];
        double direction = 0;
        walk_one_ring(m, e, v, t0, i0, [&](int32_t t, int32_t i) {
            const double alpha = f.corner_angle[std::size_t(3 * t + i)];  // true, read before scaled
            const double chart = alpha * scale;
            const int32_t first = e.triangle_edges[std::size_t(3 * t + (i + 2) % 3)];  // v -> next
            const int32_t last = e.triangle_edges[std::size_t(3 * t + (i + 1) % 3)];   // v -> previous
            const std::size_t first_side = e.edge_vertices[std::size_t(2 * first)] == v ? 0 : 1;
            const std::size_t last_side = e.edge_vertices[std::size_t(2 * last)] == v ? 0 : 1;
            f.edge_direction[std::size_t(2 * first) + first_side] = direction;
            f.corner_direction[std::size_t(3 * t + i)] = direction;
            direction += chart;  // == corner_direction + corner_angle, bit for bit
            // The edge where a ring closes keeps the start's direction (2 pi apart inside; on
            // a feature corner_direction + corner_angle keeps the other side's).
            if (last != start_edge) f.edge_direction[std::size_t(2 * last) + last_side] = direction;
            f.corner_angle[std::size_t(3 * t + i)] = chart;
            f.angle_defect[std::size_t(t)] += chart - alpha;
        });
        // The frame: n the area-weighted normal, u the first edge in the tangent plane.
        TangentFrame& frame = f.frames[std::size_t(v)];
        frame.n = space::unit(frame.n);
        const Vec3 p = point(m, t0, i0);
        const Vec3 d = space::sub(point(m, t0, (i0 + 1) % 3), p);
        const double dn = space::dot(d, frame.n);
        frame.u = space::unit(Vec3{d.x - dn * frame.n.x, d.y - dn * frame.n.y, d.z - dn * frame.n.z});
        frame.v = space::cross(frame.n, frame.u);
    }

    // A direction leaving a along the edge arrives at b pointing away from b's edge to a.
    f.edge_rotation.assign(std::size_t(e.edge_count()), 0.0);
    for (int32_t k = 0; k < e.edge_count(); ++k)
        f.edge_rotation[std::size_t(k)] =
            wrap_angle(f.edge_direction[std::size_t(2 * k + 1)] + kPi - f.edge_direction[std::size_t(2 * k)]);
}

}  // namespace crossblock
