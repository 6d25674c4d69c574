// The steps of the field stage (Alg. 1 steps 2-5), each in its own file, and the targets they share.
#pragma once
#include <cstdint>
#include <memory_resource>
#include <vector>

#include "field/cross_field.hpp"

namespace crossblock {

// What the metric asks of the cross-field (§4.1), sampled on the mesh. A uniform metric asks
// nothing: the arrays stay empty and both flags false, so readers test the flags first.
struct FieldTargets {
    explicit FieldTargets(std::pmr::memory_resource* m) : direction(m), direction_weight(m), gradient(m) {}
    std::pmr::vector<double> direction;         // per vertex: theta-bar, the direction of h1
    std::pmr::vector<double> direction_weight;  // per vertex: 1 - min(h1,h2)/max(h1,h2), 0 if isotropic
    std::pmr::vector<Vec2> gradient;            // per triangle: the target gradient of theta
    bool has_directions = false, has_gradients = false;
};

// Samples the metric at every vertex. Throws Failure(Status::stage) if the metric fails.
FieldTargets compute_targets(const TriMesh& mesh, const Metric& metric, std::pmr::memory_resource* memory);

// Tangent frames, frame rotations along edges and angle defects: trivial in the plane, and
// kept so that curved surfaces fit in without changing the steps below (design §5).
void set_planar_frames(const TriMesh& mesh, CrossField& field);

// The same on a triangulated surface (mesh.positions set; design §9): area-weighted vertex
// normals, u along each vertex's first edge; vertex charts (one-ring angles scaled to make
// 2 pi, true angles on loops and features so corners stay corners); per edge the transport
// between the charts; per triangle its share of the angle defect (the chart's holonomy).
void set_surface_frames(const TriMesh& mesh, CrossField& field);

// Step 2 (§4.2): crosses on loop and feature vertices, fixed from now on; the corners (fans
// between cut edges) with their n_c; the Euler characteristic of the cut surface.
void assign_boundary_crosses(const Domain& domain, const TriMesh& mesh, CrossField& field,
                             std::pmr::memory_resource* memory);

// Step 3 (§4.6, Alg. 2 with Eq. 41): eikonal distance by fast marching from the fixed
// vertices; each vertex gets its cross when it becomes alive.
void propagate_crosses(const TriMesh& mesh, const FieldTargets& targets, const FieldOptions& options,
                       CrossField& field, std::pmr::memory_resource* memory);

// Step 4 (§4.7, Alg. 3): local minimisation of Eq. 18 by golden-section search.
void smooth_crosses(const TriMesh& mesh, const FieldOptions& options, CrossField& field,
                    std::pmr::memory_resource* memory);

// Step 5 (§4.8): Delta theta per edge (on loops and features, following the edge), Eq. 19 per triangle, Eq. 20 pair cancellation, and the
// Poincare-Hopf check. Throws Failure(Status::internal) if the check fails.
void find_singularities(const TriMesh& mesh, const FieldOptions& options, CrossField& field);

// The direction of the segment from -> to in vertex v's tangent frame (radians from its u).
double direction_in_frame(const CrossField& field, int32_t v, Vec2 from, Vec2 to);

// On a surface: the direction of edge `edge` (which v is an end of) in v's chart.
inline double edge_direction_at(const CrossField& f, int32_t v, int32_t edge) {
    const std::size_t side = f.edges.edge_vertices[std::size_t(2 * edge)] == v ? 0 : 1;
    return f.edge_direction[std::size_t(2 * edge) + side];
}

// How far vertex v's cross is from following cut edge `edge` (which v is on): in (-pi/4, pi/4].
double boundary_misfit(const TriMesh& mesh, const CrossField& field, int32_t v, int32_t edge);

// The rotation taking a cross in the frame of edge e's first vertex to the frame of its
// second (subtract it the other way).
inline double frame_rotation(const CrossField& f, int32_t edge, int32_t from_vertex) {
    if (f.planar) return 0;  // and no memory touched: the field's walks are bound by latency
    double r = f.edge_rotation[std::size_t(edge)];
    return f.edges.edge_vertices[std::size_t(2 * edge)] == from_vertex ? r : -r;
}

}  // namespace crossblock
