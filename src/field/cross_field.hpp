// The field stage's data: a cross per vertex, its singularities and its corners (paper §4, design §1 and §5).
#pragma once
#include <cstdint>
#include <memory_resource>
#include <vector>

#include "core/vec2.hpp"
#include "core/vec3.hpp"
#include "geometry/domain.hpp"
#include "geometry/metric.hpp"
#include "mesh/mesh_edges.hpp"
#include "mesh/trimesh.hpp"

namespace crossblock {

// A vertex's tangent plane: the cross angle is measured from u towards v; n = u x v is the
// surface normal. In the plane every frame is (x, y, z).
struct TangentFrame {
    Vec3 u{1, 0, 0}, v{0, 1, 0}, n{0, 0, 1};
};

// A singular triangle (Eq. 19): the paper's k, valence - 4, so k = -1 is a 3-valent node.
struct Singularity {
    int32_t triangle = -1;
    int32_t k = 0;
    Vec3 at;  // the triangle's centroid, where the layout stage puts the singular point (§5.1)
};

// One fan of triangles round a vertex on a loop or a feature, between two cut edges: a corner
// of the surface cut open along its loops and features (paper §4.2). A loop vertex has one; a
// point inside a feature two; a feature end one, of angle 2 pi.
struct FieldCorner {
    int32_t vertex = -1;
    double angle = 0;         // radians, inside the domain
    double start = 0;         // direction of the fan's first edge (radians from the frame's u);
                              // the fan turns counter-clockwise from there by angle
    int32_t n = 2;            // n_c: how many quarter turns the cross makes across the fan;
                              // Eq. 10, round(angle / (pi/2)), wherever one cross can honour it;
                              // at least 1 in every fan of a feature vertex where one cross can
                              // (a sharp bend's wedge gets 1, its reflex side 3: they add to 4)
    int32_t domain_corner = -1;  // index into Domain::corners, or -1
};

struct FieldOptions {
    double w1 = 50, w2 = 50;        // Eq. 14 weights: target size gradient, target direction
    int32_t smooth_iterations = 3;  // Alg. 3 iterations (0: none)
    double smooth_threshold = 0.01; // Alg. 3: a change of xi above this re-activates a node
    bool cancel_pairs = true;       // Eq. 20 on adjacent +1/-1 triangles
};

struct CrossField {
    explicit CrossField(std::pmr::memory_resource* m)
        : edges(m), frames(m), theta(m), fixed(m), distance(m), edge_rotation(m), edge_direction(m),
          edge_delta(m), corner_direction(m), corner_angle(m), angle_defect(m), triangle_k(m), singularities(m), corners(m) {}

    MeshEdges edges;

    // Per vertex.
    std::pmr::vector<TangentFrame> frames;
    std::pmr::vector<double> theta;     // cross angle in the vertex frame, in [0, pi/2)
    std::pmr::vector<uint8_t> fixed;    // 1 on loops and features: set by the boundary, kept
    std::pmr::vector<double> distance;  // eikonal distance to the nearest loop or feature (Alg. 2)

    // Per edge (MeshEdges order, first -> second vertex).
    std::pmr::vector<double> edge_rotation;  // the frame rotation along the edge (parallel
                                             // transport); 0 in the plane
    bool planar = true;                      // every frame the same: edge_rotation all 0
    // On a surface only (empty in the plane), 2 per edge: the edge's direction in its first
    // vertex's chart, then in its second's (radians from u; design §9's vertex charts).
    std::pmr::vector<double> edge_direction;
    // Delta theta of §4.8: on interior edges the smallest rotation, in (-pi/4, pi/4], unless
    // Eq. 20 moved it by pi/2; on loop and feature edges the change in the cross's misfit to
    // the edge (boundary_misfit), in (-pi/2, pi/2), which is what the fans' n_c count.
    std::pmr::vector<double> edge_delta;

    // Per triangle.
    // On a surface only, 3 per triangle: the direction of corner i's first edge (to corner
    // i + 1) in its vertex's chart, and the corner's angle there (the true angle on a loop or
    // feature, scaled so the one-ring makes 2 pi elsewhere). The corner's last edge is at
    // direction + angle: at a feature vertex this differs from edge_direction on the one
    // cut edge where the ring closes, as the two sides of a cut are two edges of the cut surface.
    std::pmr::vector<double> corner_direction;
    std::pmr::vector<double> corner_angle;
    std::pmr::vector<double> angle_defect;   // integral of K over the triangle; 0 in the plane
    std::pmr::vector<int8_t> triangle_k;     // Eq. 19 index, 0 in a regular triangle

    std::pmr::vector<Singularity> singularities;  // in triangle order
    // The fans whose n_c is not 2, and every fan at a Domain corner (so the pi corner of a
    // smooth hole is here): where separatrices leave the boundary (n_c - 1 of them).
    std::pmr::vector<FieldCorner> corners;

    int32_t euler_characteristic = 0;  // of the surface cut open along its features
    // -sum k + sum over every fan (2 - n_c) == 4 chi, checked on the result (design §5).
    bool poincare_hopf_ok = false;
    int32_t cancelled_pairs = 0;       // Eq. 20 applications
    int32_t smooth_iterations_run = 0;
    int64_t smooth_updates = 0;        // local optimisations Alg. 3 made
    double propagate_ms = 0, smooth_ms = 0;

    int32_t singularity_count(int32_t k) const {
        int32_t c = 0;
        for (const Singularity& s : singularities) c += s.k == k;
        return c;
    }
};

// The field stage (Alg. 1 steps 2-5) on the triangulation of a validated domain (its corners
// say where Eq. 10 applies). Every container lives on memory. Deterministic.
// Throws Failure(Status::stage) if the metric fails, Failure(Status::internal) if
// Poincare-Hopf does not hold, std::bad_alloc when memory runs out.
CrossField compute_cross_field(const Domain& domain, const TriMesh& mesh, const Metric& metric,
                               const FieldOptions& options, std::pmr::memory_resource* memory);

}  // namespace crossblock
