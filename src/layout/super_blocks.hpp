// Super-blocks (paper §7, design §1): interior arcs removed wherever the two blocks on either side together make one valid block.
#pragma once
#include <cstdint>
#include <memory_resource>
#include <vector>

#include "layout/layout.hpp"

namespace crossblock {

// Greedy passes over the interior arcs in index order until a pass merges nothing: an arc
// whose two faces are different valid blocks goes when their union (no arc on both sides,
// no node twice on its boundary) has four corners and no other turn. A landing or
// T-junction node left with two arcs of one loop or one separatrix disappears, the two
// arcs becoming one (appended; the old ones die). Returns the arcs removed.
//
// With `repair`, the arcs taken are instead those with a face on either side that is not a
// block, where the union is nearer four corners than the two faces together (|corners - 4|
// summed; a bad turn or a hole counts as far): a face of 3 corners beside one of 5 (the two
// halves of a +1/-1 pair of the field that a separatrix runs between) becomes one block, a
// lens of two arcs between the same two nodes goes into its neighbour.
int32_t merge_super_blocks(Layout& layout, std::pmr::vector<uint8_t>& arc_alive, std::pmr::vector<uint8_t>& node_alive,
                           std::pmr::memory_resource* memory, bool repair = false);

// Drops the dead arcs and nodes, renumbering the living ones in order, and packs the points.
void compact_layout(Layout& layout, const std::pmr::vector<uint8_t>& arc_alive,
                    const std::pmr::vector<uint8_t>& node_alive, std::pmr::memory_resource* memory);

}  // namespace crossblock
