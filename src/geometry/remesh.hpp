// Isotropic remeshing of a surface to a target edge length (issue 17, design §9; Botsch &
// Kobbelt 2004): the triangles the later stages work on, whatever the input's slivers.
//
// How to call it (not wired into the pipeline yet):
//
//     Surface reference(memory);            // from build_surface, or domain.surface
//     Surface mesh(memory);
//     RemeshOptions o;
//     o.target_edge = domain.target_size;   // h
//     remesh_surface(mesh, reference, o, memory);
//
// `mesh` is a Surface like any other, rebuilt through build_surface: neighbours, edge tags,
// loops, features (in the reference's order), corners, angle defects, Gauss-Bonnet. The
// reference must outlive nothing: mesh keeps no pointer into it. Its vertices are the
// reference's vertices that remain, in their order (source_point as in the reference), then
// the new ones (source_point -1); source_triangle is the input triangle (the reference's
// source_triangle) of the reference triangle nearest each triangle's centroid.
//
// Each iteration splits edges longer than 4/3 h at their midpoint, collapses edges shorter than
// 4/5 h, flips edges towards valence 6 (4 on a loop), moves each vertex towards the centroid of
// its neighbours in its tangent plane, and projects it back: an interior vertex to the closest
// point of the reference surface, a loop or feature vertex to its own polyline. Corners, the
// ends and branch points of features, where a feature meets a loop, where a curve bends by more
// than 30 degrees, and the first vertex of each loop and closed feature stay where they are.
// No collapse moves a vertex off its curve, merges across a corner, or leaves a curve edge
// whose middle is further from its curve than a tenth of its length; no operation makes a
// non-manifold edge, a fold (a face turned by more than 90 degrees against what it replaces),
// or a face turned against the reference surface below it.
#pragma once
#include <cstdint>
#include <memory_resource>

#include "geometry/surface.hpp"

namespace crossblock {

struct RemeshOptions {
    double target_edge = 0;  // h > 0, in the surface's units
    int32_t iterations = 5;  // of split, collapse, flip, smooth and project
    int32_t smoothing_steps = 1;  // tangential relaxation sweeps per iteration
};

// What the remesher did and found, for reports and tests.
struct RemeshStats {
    int64_t splits = 0, collapses = 0, flips = 0, moves = 0;
    int64_t refused_collapses = 0;  // short edges kept by a guard
    int32_t pinned_vertices = 0;
};

// Remeshes reference into out, a Surface fresh from its constructor (on memory, scratch too). Throws Failure(Status::usage) for a
// target that is not a finite positive number, Failure(Status::limit) when the target would
// need more triangles than kMaxInputTriangles, std::bad_alloc when memory runs out.
// Deterministic: the same reference and options give the same mesh, bit for bit.
void remesh_surface(Surface& out, const Surface& reference, const RemeshOptions& options,
                    std::pmr::memory_resource* memory, RemeshStats* stats = nullptr);

}  // namespace crossblock
