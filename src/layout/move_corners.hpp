// A repair for faces the traces leave with n != 4 corners: a corner moved, at a node two such faces share, from the one with too many to the one with too few (beyond the paper).
#pragma once
#include <memory_resource>

#include "layout/layout.hpp"

namespace crossblock {

// Where the cross-field is inconsistent at the scale of the mesh (a cancelled +1/-1 pair of
// Eq. 20 with a separatrix between the two, a cross turning a quarter within an edge or two
// of a corner), the quarter turns counted round a node (layout/sectors.hpp) can fall on the
// wrong side: one face gets 5 corners and a face beside it 3. At every node where a face of
// more than four corners turns a quarter and a face of fewer goes straight on (both simply
// connected, every turn one or two quarters), the quarter moves to the latter. The node's
// sectors still add up to its total. Nodes and sectors in index order. Returns the corners
// moved.
int32_t move_corners(Layout& layout, std::pmr::memory_resource* memory);

}  // namespace crossblock
