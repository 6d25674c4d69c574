// Separatrices of a cross-field traced over its triangulation: stars at singularities, corner directions, simultaneous fronts that stop on boundaries and on each other, narrow pairs snapped (paper §5.1, §7).
#pragma once
#include <cstdint>
#include <memory_resource>
#include <vector>

#include "core/vec2.hpp"
#include "core/vec3.hpp"
#include "field/cross_field.hpp"
#include "mesh/trimesh.hpp"

namespace crossblock {

// Where a separatrix leaves from.
enum class SeparatrixSource : uint8_t {
    singularity,  // CrossField::singularities[source]: one of its k + 4 star directions (Eq. 22)
    corner,       // CrossField::corners[source]: one of its n_c - 1 directions into the fan
};

// Why a separatrix stopped.
enum class SeparatrixEnd : uint8_t {
    boundary,     // on a loop or feature edge: MeshEdges edge end_ref, at end_param along it
                  // (0 at its first vertex, 1 at its second); exactly at a mesh vertex the
                  // param is 0 or 1
    singularity,  // at CrossField::singularities[end_ref], snapped there as one side of a
                  // narrow block (SeparatrixOptions::narrow): the last point is its centre
    joined,       // met separatrix end_ref head-on, front to front: the two are one arc, and
                  // the last point of each is the same point (where the paths cross, or, when
                  // a step passes within SeparatrixOptions::join of the other's tip, the midpoint
                  // of that tip and the step's nearest point to it)
    t_junction,   // ran into separatrix end_ref at its segment end_segment (points
                  // [end_segment], [end_segment + 1]), end_param along it: partial contiguity
    length_limit, // longer than SeparatrixOptions::max_length: a spiral, cut (counted)
    withdrawn,    // ran along a loop, a feature or another separatrix and met it at under
                  // SeparatrixOptions::shallow_landing (in the continuous field it is that
                  // curve), or gave way to a trace snapped onto its singular point: no arc of
                  // the layout; points holds only its start, and the traces that had stopped
                  // on it went on
};

struct Separatrix {
    explicit Separatrix(std::pmr::memory_resource* m) : points(m), space_points(m), space_triangles(m) {}
    SeparatrixSource source = SeparatrixSource::singularity;
    int32_t source_index = -1;
    double direction = 0;           // of the first step, radians (on a surface in the start
                                    // triangle's own chart, layout/trace_chart.hpp)
    SeparatrixEnd end = SeparatrixEnd::boundary;
    int32_t end_ref = -1;
    int32_t end_segment = -1;
    double end_param = 0;
    std::pmr::vector<Vec2> points;  // from the start (the singular point or the corner vertex) to the end
    // On a surface the path is in space instead (points stays empty): each point on the
    // surface, where a step of the walk ended (design §9).
    std::pmr::vector<Vec3> space_points;
    // On a surface, one per space point: the triangle it lies in (or on an edge of), so that
    // later stages know the surface there without searching.
    std::pmr::vector<int32_t> space_triangles;
    double length = 0;
};

struct SeparatrixOptions {
    double step = 0.25;          // integration step, times the local mean edge length
    double narrow = 1.5;         // a trace passing a singular point closer than this, times its
                                 // triangle's mean edge length, while one of its separatrices
                                 // passes as close to the trace's start, is snapped onto it
    double join = 1.0;           // two fronts head-on that pass closer than this, times the mean
                                 // edge length, are one separatrix (paper §7, narrow blocks)
    double max_length = 8;       // times the perimeter of the domain's bounding box
    double shallow_landing = 0.7853981633974483;  // radians: meeting a boundary or another
                                                  // line at a smaller angle withdraws the trace
};

struct Separatrices {
    explicit Separatrices(std::pmr::memory_resource* m) : lines(m) {}
    std::pmr::vector<Separatrix> lines;  // in start order: singularities by index and star
                                         // direction, then corners by index and direction
    int32_t spirals_cut = 0;             // lines that ended at length_limit
    int32_t t_junctions = 0;
    int32_t withdrawn = 0;               // lines that ended withdrawn
    int32_t narrow_snaps = 0;            // narrow blocks closed: lines snapped onto a singular point
    int32_t unpinched = 0;               // singular points moved out of sharp wedges (layout/unpinch.hpp)
};

// Traces every separatrix of the field (the stage's data in field/cross_field.hpp). All fronts
// advance together in arc length, one step at a time, the shortest front first (ties by index),
// so which one stops at a meeting depends on the geometry, not on the order of emission. Then
// narrow pairs are snapped one at a time; the traces a snap or a withdrawal sets going again
// advance from where they stood, after the others have finished.
// On a surface (mesh.is_surface()) the same tracer runs with its points in space: each step in
// the own chart of the triangle it starts in (the crosses expressed there, the walk unfolding
// the triangles it enters), the tests between paths in one triangle's chart.
// Deterministic; every container lives on memory. Throws Failure(Status::internal) if a
// trace leaves the mesh, std::bad_alloc when memory runs out.
Separatrices trace_separatrices(const TriMesh& mesh, const CrossField& field, const SeparatrixOptions& options,
                                std::pmr::memory_resource* memory);

}  // namespace crossblock
