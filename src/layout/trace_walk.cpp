// Walking a straight segment across the triangulation (see trace_walk.hpp).
#include "layout/trace_walk.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "core/failure.hpp"
#include "core/constants.hpp"
#include "geometry/vec3_math.hpp"

namespace crossblock {

namespace {

constexpr double kTie = 1e-10;  // along the segment (fractions of it): two exits this close meet at a vertex
constexpr int64_t kMaxWalk = int64_t(1) << 22;
constexpr double kAlong = 1e-9;  // sines (and offsets, in edge lengths) below this: a segment along an edge

inline int32_t tv(const TriMesh& m, int32_t t, int32_t i) { return m.triangles[3 * std::size_t(t) + std::size_t(i % 3)]; }
inline Vec2 pv(const TriMesh& m, int32_t v) { return m.vertices[std::size_t(v)]; }

// The cut edge at vertex w with the lowest index, and the param (0 or 1) of w on it.
bool cut_edge_at(const MeshEdges& edges, int32_t w, int32_t& edge, double& param) {
    edge = -1;
    for_each_cut_edge_at(edges, w, [&](int32_t e, int32_t) {
        if (edge < 0 || e < edge) {
            edge = e;
            param = edges.edge_vertices[2 * std::size_t(e)] == w ? 0.0 : 1.0;
        }
    });
    return edge >= 0;
}

// A segment p + s d that runs along an edge of triangle t (within rounding) lies in the
// triangle across that edge as much as in t: both get it. Otherwise two traces running along
// one mesh edge from its two ends, each in the triangle on its side (a line across the base
// of a tooth one edge wide, say), are indexed apart and never see each other.
void push_with_along(const TriMesh& mesh, const PlacedTriangle& pt, Vec2 p, Vec2 d, std::pmr::vector<int32_t>* passed) {
    if (!passed) return;
    const int32_t t = pt.triangle;
    passed->push_back(t);
    const double dd = dot(d, d);
    for (int32_t i = 0; i < 3; ++i) {
        const int32_t u = mesh.neighbours[3 * std::size_t(t) + std::size_t(i)];
        if (u < 0) continue;
        const Vec2 a = pt.p[(i + 1) % 3], b = pt.p[(i + 2) % 3];
        const Vec2 e = b - a;
        const double ee = dot(e, e), off = cross(e, p - a), turn = cross(e, d);
        // Squared: |off| <= kAlong |e|^2 and |turn| <= kAlong |e| |d|, without roots.
        if (off * off <= kAlong * kAlong * ee * ee && turn * turn <= kAlong * kAlong * ee * dd) passed->push_back(u);
    }
}

// Where the walk through vertex w goes on, heading d (in the chart of `from`, which has w at
// its corner `corner`): the triangle round w whose corner wedge holds d, placed in the walk's
// chart. In the plane the wedges are the triangles' own (the first that holds d in index order,
// or the nearest miss). On a surface the wedge is found in w's vertex chart (design §9), whose
// angles round w add to 2 pi where the triangles' do not (curvature), so the heading's angle
// from from's first edge at w is carried into that chart, and the chosen triangle is laid in
// the walk's chart with d at the same place in its wedge: the line goes on, never dropped.
// chosen.triangle < 0 when no triangle round w takes it.
PlacedTriangle wedge_at_vertex(const TriMesh& mesh, const MeshEdges& edges, const CrossField* field,
                               const PlacedTriangle& from, int32_t w, Vec2 d) {
    PlacedTriangle chosen;
    const int32_t begin = edges.vertex_triangle_start[std::size_t(w)], end = edges.vertex_triangle_start[std::size_t(w) + 1];
    if (!mesh.is_surface() || !field || field->planar) {
        const Vec2 pw = pv(mesh, w);
        double chosen_score = -HUGE_VAL;
        for (int32_t k = begin; k < end; ++k) {
            const int32_t u = edges.vertex_triangles[std::size_t(k)];
            int32_t j = 0;
            while (j < 3 && tv(mesh, u, j) != w) ++j;
            const Vec2 a = pv(mesh, tv(mesh, u, j + 1)) - pw, b = pv(mesh, tv(mesh, u, j + 2)) - pw;
            const double la = std::sqrt(dot(a, a)), lb = std::sqrt(dot(b, b)), ld = std::sqrt(dot(d, d));
            const double score = std::min(cross(a, d) / (la * ld), cross(d, b) / (lb * ld));
            if (score > chosen_score) {
                chosen_score = score;
                chosen.triangle = u;
            }
            if (score >= 0) break;  // the first wedge that holds the direction
        }
        if (chosen.triangle >= 0) chosen = own_chart(mesh, chosen.triangle);
        return chosen;
    }
    const CrossField& f = *field;
    const int32_t i = corner_of(mesh, from.triangle, w);
    const Vec2 pw = from.p[i], first = from.p[(i + 1) % 3] - pw;
    const double heading = std::atan2(d.y, d.x);
    // The heading in w's chart: straight on from where the walk came in. The way back (-d)
    // lies in from's corner, so its chart direction is exact there (its true angle from from's
    // first edge, laid off at the chart's scale in that corner); straight on is half a turn
    // from it in the chart, which splits w's angle defect evenly between the two sides.
    const double true_from = std::atan2(std::fabs(cross(first, from.p[(i + 2) % 3] - pw)), dot(first, from.p[(i + 2) % 3] - pw));
    const std::size_t slot = 3 * std::size_t(from.triangle) + std::size_t(i);
    const double scale_from = true_from > 0 ? f.corner_angle[slot] / true_from : 1.0;
    const double back = std::remainder(heading + kPi - std::atan2(first.y, first.x), 2 * kPi);
    const double in_chart = f.corner_direction[slot] + scale_from * back + kPi;
    double chosen_score = -HUGE_VAL, chosen_offset = 0;
    int32_t chosen_corner = 0;
    for (int32_t k = begin; k < end; ++k) {
        const int32_t u = edges.vertex_triangles[std::size_t(k)];
        const int32_t j = corner_of(mesh, u, w);
        const std::size_t us = 3 * std::size_t(u) + std::size_t(j);
        const double offset = std::remainder(in_chart - f.corner_direction[us], 2 * kPi);
        const double score = std::min(offset, f.corner_angle[us] - offset);
        if (score > chosen_score) {
            chosen_score = score;
            chosen.triangle = u;
            chosen_corner = j;
            chosen_offset = offset;
        }
        if (score >= 0) break;
    }
    if (chosen.triangle < 0) return chosen;
    const std::size_t us = 3 * std::size_t(chosen.triangle) + std::size_t(chosen_corner);
    const Vec3 x = mesh.positions[std::size_t(w)];
    const Vec3 a = space::sub(mesh.positions[std::size_t(tv(mesh, chosen.triangle, chosen_corner + 1))], x);
    const Vec3 b = space::sub(mesh.positions[std::size_t(tv(mesh, chosen.triangle, chosen_corner + 2))], x);
    const double true_u = space::angle_between(a, b);
    const double scale_u = f.corner_angle[us] > 0 ? true_u / f.corner_angle[us] : 1.0;
    const double along = heading - std::min(std::max(chosen_offset, 0.0), f.corner_angle[us]) * scale_u;
    const double la = space::length(a), lb = space::length(b);
    chosen.p[chosen_corner] = pw;
    chosen.p[(chosen_corner + 1) % 3] = pw + la * Vec2{std::cos(along), std::sin(along)};
    chosen.p[(chosen_corner + 2) % 3] = pw + lb * Vec2{std::cos(along + true_u), std::sin(along + true_u)};
    return chosen;
}

// The param along edge e (first -> second vertex) of chart point x, with e's ends placed as
// triangle pt has them.
double placed_edge_param(const TriMesh& mesh, const MeshEdges& edges, const PlacedTriangle& pt, int32_t e, Vec2 x) {
    const Vec2 a = pt.p[corner_of(mesh, pt.triangle, edges.edge_vertices[2 * std::size_t(e)])];
    const Vec2 b = pt.p[corner_of(mesh, pt.triangle, edges.edge_vertices[2 * std::size_t(e) + 1])];
    const Vec2 d = b - a;
    const double l2 = dot(d, d);
    double t = l2 > 0 ? dot(x - a, d) / l2 : 0.0;
    return std::min(1.0, std::max(0.0, t));
}

Vec2 placed_edge_point(const TriMesh& mesh, const MeshEdges& edges, const PlacedTriangle& pt, int32_t e, double param) {
    const Vec2 a = pt.p[corner_of(mesh, pt.triangle, edges.edge_vertices[2 * std::size_t(e)])];
    const Vec2 b = pt.p[corner_of(mesh, pt.triangle, edges.edge_vertices[2 * std::size_t(e) + 1])];
    if (param <= 0) return a;
    if (param >= 1) return b;
    return a + param * (b - a);
}

}  // namespace

double edge_param_of(const TriMesh& mesh, const MeshEdges& edges, int32_t e, Vec2 x) {
    const Vec2 a = pv(mesh, edges.edge_vertices[2 * std::size_t(e)]);
    const Vec2 b = pv(mesh, edges.edge_vertices[2 * std::size_t(e) + 1]);
    const Vec2 d = b - a;
    const double l2 = dot(d, d);
    double t = l2 > 0 ? dot(x - a, d) / l2 : 0.0;
    return std::min(1.0, std::max(0.0, t));
}

Vec2 edge_point(const TriMesh& mesh, const MeshEdges& edges, int32_t e, double param) {
    const Vec2 a = pv(mesh, edges.edge_vertices[2 * std::size_t(e)]);
    const Vec2 b = pv(mesh, edges.edge_vertices[2 * std::size_t(e) + 1]);
    if (param <= 0) return a;
    if (param >= 1) return b;
    return a + param * (b - a);
}

SegmentWalk walk_segment(const TriMesh& mesh, const MeshEdges& edges, int32_t triangle, Vec2 p, Vec2 q,
                         std::pmr::vector<int32_t>* passed) {
    return walk_in_chart(mesh, edges, nullptr, own_chart(mesh, triangle), p, q, passed);
}

SegmentWalk walk_in_chart(const TriMesh& mesh, const MeshEdges& edges, const CrossField* field,
                          const PlacedTriangle& start, Vec2 p, Vec2 q, std::pmr::vector<int32_t>* passed) {
    SegmentWalk r;
    const Vec2 d = q - p;
    PlacedTriangle pt = start;
    int32_t entry = -1;
    double s_cur = 0;
    push_with_along(mesh, pt, p, d, passed);
    for (int64_t iter = 0; iter < kMaxWalk; ++iter) {
        const int32_t t = pt.triangle;
        int32_t best = -1, second = -1;
        double s_best = HUGE_VAL, s_second = HUGE_VAL;
        for (int32_t i = 0; i < 3; ++i) {
            if (i == entry) continue;
            const Vec2 a = pt.p[(i + 1) % 3], b = pt.p[(i + 2) % 3];
            const Vec2 e = b - a;
            const double den = cross(e, d);
            if (!(den < 0)) continue;  // moving inwards or along it
            double s = cross(e, p - a) / -den;
            if (s < s_cur) s = s_cur;
            if (s < s_best) {
                second = best;
                s_second = s_best;
                best = i;
                s_best = s;
            } else if (s < s_second) {
                second = i;
                s_second = s;
            }
        }
        if (best < 0 || s_best >= 1) {
            r.triangle = t;
            r.placed = pt;
            r.s = 1;
            r.end = q;
            return r;
        }
        if (second >= 0 && s_second - s_best <= kTie) {
            // Through (or within rounding of) the vertex the two edges share.
            const int32_t corner = 3 - best - second;
            const int32_t w = tv(mesh, t, corner);
            const Vec2 pw = pt.p[corner];
            if (mesh.vertex_flags[std::size_t(w)] & (kVertexLoop | kVertexFeature)) {
                int32_t e = -1;
                double param = 0;
                if (cut_edge_at(edges, w, e, param)) {
                    r.triangle = t;
                    r.placed = pt;
                    r.hit_cut = true;
                    r.edge = e;
                    r.edge_param = param;
                    r.s = s_best;
                    r.end = pw;
                    return r;
                }
            }
            if (passed)
                for (int32_t k = edges.vertex_triangle_start[std::size_t(w)];
                     k < edges.vertex_triangle_start[std::size_t(w) + 1]; ++k)
                    passed->push_back(edges.vertex_triangles[std::size_t(k)]);
            const PlacedTriangle chosen = wedge_at_vertex(mesh, edges, field, pt, w, d);
            if (chosen.triangle < 0 || chosen.triangle == t) {
                // No better triangle: leave by the first edge as if there were no tie.
                second = -1;
            } else {
                pt = chosen;
                entry = -1;
                s_cur = s_best;
                continue;
            }
        }
        const std::size_t slot = 3 * std::size_t(t) + std::size_t(best);
        if (edge_is_cut(mesh.edge_tags[slot]) || mesh.neighbours[slot] < 0) {
            const int32_t e = edges.triangle_edges[slot];
            r.triangle = t;
            r.placed = pt;
            r.hit_cut = true;
            r.edge = e;
            r.s = s_best;
            r.edge_param = placed_edge_param(mesh, edges, pt, e, p + s_best * d);
            r.end = placed_edge_point(mesh, edges, pt, e, r.edge_param);
            return r;
        }
        const int32_t next = mesh.neighbours[slot];
        int32_t j = -1;
        for (int32_t k = 0; k < 3; ++k)
            if (mesh.neighbours[3 * std::size_t(next) + std::size_t(k)] == t) j = k;
        pt = unfold_across(mesh, pt, next);
        entry = j;
        s_cur = s_best;
        push_with_along(mesh, pt, p, d, passed);
    }
    fail(Status::internal, SourceLocation{}, "separatrix walk did not end (triangle %d)", int(start.triangle));
}

}  // namespace crossblock
