// Walking a straight segment across a triangle mesh, triangle to triangle by the edges it crosses, stopping on cut edges (separatrix tracing, paper §5.1).
#pragma once
#include <cstdint>
#include <memory_resource>
#include <vector>

#include "core/vec2.hpp"
#include "field/cross_field.hpp"
#include "layout/trace_chart.hpp"
#include "mesh/mesh_edges.hpp"
#include "mesh/trimesh.hpp"

namespace crossblock {

struct SegmentWalk {
    int32_t triangle = -1;  // where the walk ended: the triangle holding the end, or the one whose cut edge it hit
    bool hit_cut = false;   // stopped on a loop or feature edge (or at a vertex on one)
    int32_t edge = -1;      // the MeshEdges edge hit, when hit_cut
    double edge_param = 0;  // along that edge, first -> second vertex; 0 or 1 at a vertex
    double s = 1;           // how far along p -> q the walk went (1: reached q)
    Vec2 end;               // q, or the landing point exactly on the edge (in the walk's chart)
    PlacedTriangle placed;  // `triangle` as the walk's chart has it (in the plane: as the mesh has it)
};

// Walks p -> q from triangle (which holds p, up to rounding). Appends every triangle it passes
// to passed (if given), and all triangles round a vertex it passes exactly through. A pass
// through a vertex continues in the triangle round it whose wedge holds the direction (a
// deterministic nudge); through a vertex on a loop or feature it stops there.
// Throws Failure(Status::internal) if the walk does not end. A planar mesh's walk: walk_in_chart
// from triangle's own chart.
SegmentWalk walk_segment(const TriMesh& mesh, const MeshEdges& edges, int32_t triangle, Vec2 p, Vec2 q,
                         std::pmr::vector<int32_t>* passed);

// The same walk in a chart (layout/trace_chart.hpp), on a plane or a surface: p and q in start's
// chart, each triangle entered unfolded next to the last, so the segment is straight in the chart
// (a geodesic on the surface), and `end` is in that chart. Through a vertex on a surface the
// wedge holding the heading is found in the vertex chart of field (design §9), so field must be
// given on a surface; in the plane it is not read.
SegmentWalk walk_in_chart(const TriMesh& mesh, const MeshEdges& edges, const CrossField* field,
                          const PlacedTriangle& start, Vec2 p, Vec2 q, std::pmr::vector<int32_t>* passed);

// The point on edge e (first -> second vertex) nearest x, as a param clamped to [0, 1].
double edge_param_of(const TriMesh& mesh, const MeshEdges& edges, int32_t e, Vec2 x);
Vec2 edge_point(const TriMesh& mesh, const MeshEdges& edges, int32_t e, double param);

}  // namespace crossblock
