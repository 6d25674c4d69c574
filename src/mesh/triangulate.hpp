// The triangulate stage: constrained Delaunay triangulation of a domain, refined to quality angles and to the metric's size (paper §4.5).
#pragma once
#include <cstdint>
#include <memory_resource>

#include "geometry/domain.hpp"
#include "geometry/metric.hpp"
#include "mesh/trimesh.hpp"

namespace crossblock {

// Called now and then with the fraction done in [0, 1] (non-decreasing); return false to
// stop, which makes triangulate throw Failure(Status::cancelled).
using TriangulateProgressFn = bool (*)(void* user, double fraction);

struct TriangulateOptions {
    // Refinement aims for every angle >= this (degrees, in (0, 60)). Triangles whose small
    // angle is forced by an input angle below 60 degrees are left alone, so refinement ends.
    double min_angle_deg = 28;
    // More vertices than this (the input's included) is an error: Failure(Status::limit), at
    // once when the metric's size asks for far more, else when refinement gets there. Whatever
    // the budget, a mesh holds at most 2^28 - 1 triangles (int32 edge handles).
    int64_t max_vertices = 50000000;
    // false: the constrained Delaunay triangulation of the input points only, no refinement.
    bool refine = true;
    TriangulateProgressFn progress = nullptr;
    void* progress_user = nullptr;
};

// Triangulates a validated domain (validate_domain) so that every loop and feature segment is a
// union of mesh edges, no edge is longer than it needs to be for the metric's isotropic size
// (Metric::size_at: triangles of about that edge length) or for the curvature of smooth loops
// (curvature_size.hpp), and angles meet the bound. Every
// container of the result, and every scratch array, lives on memory; nothing else is allocated.
// The result is a deterministic function of the input. Throws Failure (Status::usage for an
// unvalidated domain or bad options, Status::limit past the vertex budget, Status::cancelled,
// Status::stage from the metric) and std::bad_alloc when memory runs out.
TriMesh triangulate(const Domain& domain, const Metric& metric, const TriangulateOptions& options,
                    std::pmr::memory_resource* memory);

}  // namespace crossblock
