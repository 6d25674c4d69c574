// From traced separatrices to the multiblock layout: the arc graph, its faces as blocks, their validity, super-block merging (paper §5, §7).
#pragma once
#include <memory_resource>

#include "field/cross_field.hpp"
#include "geometry/domain.hpp"
#include "layout/layout.hpp"
#include "mesh/trimesh.hpp"

namespace crossblock {

// Nodes: every singular point a separatrix leaves, every field corner, every landing point and
// T-junction. Arcs: the loops and features cut at the nodes on them, the separatrices cut at
// the T-junctions on them (a joined pair is one arc). Blocks: the faces of that planar graph
// inside the domain, each of which must be simply connected with exactly four corners, where
// its boundary turns by about a quarter turn (interior angle rounds to 90 degrees; 180 is a
// side vertex; anything else makes the block invalid). Then super-blocks (§7): an interior arc
// whose two blocks together make a valid block is removed, greedily in a deterministic order,
// until none can be. Throws Failure(Status::stage) naming the first invalid block (a point
// inside it and its corner count): an invalid layout is an error, never an output.
Layout build_layout(const Domain& domain, const TriMesh& mesh, const CrossField& field, Separatrices separatrices,
                    std::pmr::memory_resource* memory);

}  // namespace crossblock
