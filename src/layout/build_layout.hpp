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
// inside the domain, each of which must be simply connected with exactly four corners. A
// corner is where the cross-field turns a quarter between two arcs, a side vertex where it
// goes straight on (layout/sectors.hpp counts them from the field's corners and singular
// points, so a corner need not look like 90 degrees). Faces that are not blocks are repaired
// where a repair brings them nearer four corners: an arc beside one goes when the union is
// nearer (super_blocks.hpp), then corners move between neighbours of too many and too few
// (move_corners.hpp).
// Then super-blocks (§7): an interior arc whose two blocks together make a valid block, with
// the joined sectors within 45 degrees of what they count, is removed, greedily in a
// deterministic order, until none can be. Throws Failure(Status::stage) naming the first
// invalid block (a point inside it and its corner count): an invalid layout is an error,
// never an output.
Layout build_layout(const Domain& domain, const TriMesh& mesh, const CrossField& field, Separatrices separatrices,
                    std::pmr::memory_resource* memory);

}  // namespace crossblock
