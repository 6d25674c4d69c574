// The triangulation the stages use on a triangulated surface (design §9): for now the cleaned surface's own triangles.
#pragma once
#include <memory_resource>

#include "geometry/surface.hpp"
#include "mesh/trimesh.hpp"

namespace crossblock {

// A TriMesh of the surface's triangles as they are (a remeshing step will replace them):
// positions the 3-D points, vertices their (x, y); triangles, neighbours and edge tags copied;
// vertex flags and owners from the loops and features (a Surface corner is kVertexCorner).
// input_vertices stays empty: a surface has no planar input points. On memory. Linear time.
TriMesh surface_trimesh(const Surface& surface, std::pmr::memory_resource* memory);

}  // namespace crossblock
