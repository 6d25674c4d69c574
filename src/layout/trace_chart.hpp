// Triangles laid out in 2-D charts for tracing (paper §5.1, design §9 Tracing): a triangle's own chart, its neighbour unfolded across their edge, the way between chart and space; in the plane every chart is the plane itself.
#pragma once
#include <cstdint>

#include "core/vec2.hpp"
#include "core/vec3.hpp"
#include "field/cross_field.hpp"
#include "mesh/trimesh.hpp"

namespace crossblock {

// Triangle `triangle` laid out in a chart: p[i] is its corner i there. A walk keeps one chart
// from its start and lays each triangle it enters next to the last (the strip unfolded flat),
// so its straight segment is a straight line in the chart and a geodesic on the surface.
struct PlacedTriangle {
    int32_t triangle = -1;
    Vec2 p[3];
};

// Triangle t in its own chart. In the plane: the mesh's coordinates, so that every planar
// triangle shares one chart and nothing is computed. On a surface: t moved rigidly into the
// plane, corner 0 at the origin and corner 1 on the positive x axis.
PlacedTriangle own_chart(const TriMesh& mesh, int32_t t);

// Triangle `next`, a neighbour of from.triangle, in from's chart: the two shared corners where
// from has them, the third across the shared edge at its true distances (the edge's unfolding,
// a rotation about the edge). In the plane: own_chart(next), which is the same thing exactly.
PlacedTriangle unfold_across(const TriMesh& mesh, const PlacedTriangle& from, int32_t next);

// The point of the surface at chart point x of pt (barycentric in pt, the same weights on the
// triangle in space). The chart point itself in the plane.
Vec3 chart_to_space(const TriMesh& mesh, const PlacedTriangle& pt, Vec2 x);

// Point x of space in pt's chart: its projection onto pt's plane. A point of the plane as it is.
Vec2 space_to_chart(const TriMesh& mesh, const PlacedTriangle& pt, const Vec3& x);

// The unit vector of space along chart direction `angle` (radians) in pt's chart; in the plane
// (cos, sin, 0).
Vec3 chart_direction_in_space(const TriMesh& mesh, const PlacedTriangle& pt, double angle);

// The angle of chart direction `angle` of `from` in chart `to` of the same triangle: the two
// charts differ by a rotation (and a shift). In the plane both are the plane: angle itself.
double carry_direction(const PlacedTriangle& from, const PlacedTriangle& to, double angle);

// Vertex v's cross at corner i of pt, in pt's chart, on the branch nearest direction `near`
// (radians in pt's chart). On a surface the cross is read in v's vertex chart, whose angles
// round v are the triangles' scaled to make 2 pi: the heading goes into that chart at the
// corner's scale, the nearest of the cross's four directions is taken there and brought back
// (design §9: a triangle's crosses expressed in its unfolded frame). In the plane field.theta
// itself, whatever near is (the caller picks the branch).
double cross_in_chart(const TriMesh& mesh, const CrossField& field, const PlacedTriangle& pt, int32_t i, double near);

// The corner of pt at vertex v (which must be one of its vertices).
inline int32_t placed_corner(const TriMesh& mesh, const PlacedTriangle& pt, int32_t v) {
    return corner_of(mesh, pt.triangle, v);
}

}  // namespace crossblock
