// Renumbering a finished triangulation along a space-filling curve, so that the stages walking it touch memory in order.
#pragma once
#include <cstdint>
#include <memory_resource>

#include "mesh/trimesh.hpp"

namespace crossblock {

// Renumbers vertices from first_free on (those below keep their numbers: the input's) along a
// Morton curve, ties by the old number, then triangles by their lowest vertex, ties by the old
// number. Adjacency, tags and flags follow. Deterministic; scratch of about 26 bytes a triangle.
void order_for_locality(TriMesh& mesh, int32_t first_free, std::pmr::memory_resource* memory);

}  // namespace crossblock
