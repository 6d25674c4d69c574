// The steps of cleaning a triangle soup into a Surface (geometry/surface.hpp), in the order
// build_surface runs them, and the messages that name the soup's elements.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory_resource>

#include "core/failure.hpp"
#include "geometry/surface.hpp"

namespace crossblock {

// --- messages (surface_messages.cpp) ---------------------------------------------------------

// Throws a Failure whose message starts with the soup's name and the location: "wing.obj:7:1:
// error: ...", "wing.stl: byte 284: error: ..." or "geometry: error: ...".
[[noreturn]] void fail_soup(const TriangleSoup& soup, Status status, SourceLocation where,
                            const char* format, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

SourceLocation face_where(const TriangleSoup& soup, int32_t input_triangle);
SourceLocation point_where(const TriangleSoup& soup, int32_t input_point);
SourceLocation line_where(const TriangleSoup& soup, int32_t line);
// "the face on line 12", "the face at byte 284" or "triangle 7": the input's own numbering.
const char* face_name(const TriangleSoup& soup, int32_t input_triangle, char* out, std::size_t size);
// "(x, y, z)" with 9 significant digits.
const char* point_text(const Vec3& p, char* out, std::size_t size);

// --- the steps ---------------------------------------------------------------------------------

// Refuses an empty soup and coordinates beyond the limit on the points faces use
// (surface_topology.cpp).
void check_soup(const TriangleSoup& soup);

// Merges equal points, or with tolerance > 0 points within it of a first one (weld.cpp):
// fills surface.points and source_point (in the order of the points' input indices), the
// counts of welded and unreferenced points, and vertex_of_point (-1: no face uses it).
void weld_points(Surface& surface, const TriangleSoup& soup, double tolerance,
                 Vector<int32_t>& vertex_of_point, std::pmr::memory_resource* memory);

// The faces on the welded vertices, refusing degenerate ones (surface_topology.cpp).
void copy_faces(Surface& surface, const TriangleSoup& soup, const Vector<int32_t>& vertex_of_point);

// neighbours from the shared edges; refuses non-manifold edges, repeated faces and
// non-manifold vertices. Returns the number of edges (surface_topology.cpp).
int32_t connect_faces(Surface& surface, const TriangleSoup& soup, std::pmr::memory_resource* memory);

// Orients every face like face 0, breadth first; refuses a non-orientable surface and more
// than one connected component (surface_orientation.cpp).
void orient_faces(Surface& surface, const TriangleSoup& soup, std::pmr::memory_resource* memory);

// The boundary loops from the free edges, their edges tagged (surface_orientation.cpp).
void find_loops(Surface& surface, std::pmr::memory_resource* memory);

// Feature edges (sharp ones and the soup's lines) chained into polylines, their edges tagged
// (surface_features.cpp).
void find_features(Surface& surface, const TriangleSoup& soup, const Vector<int32_t>& vertex_of_point,
                   double feature_angle_deg, std::pmr::memory_resource* memory);

// Each triangle's angles (3 per triangle, in corner order), the area, the angle defects and
// their totals, chi and the Gauss-Bonnet residue (surface_curvature.cpp).
void measure_curvature(Surface& surface, int32_t edge_count, Vector<double>& corner_angles);

// The fans between cut edges round loop and feature vertices whose n_c is not 2
// (surface_corners.cpp).
void find_corners(Surface& surface, const Vector<double>& corner_angles, std::pmr::memory_resource* memory);

}  // namespace crossblock
