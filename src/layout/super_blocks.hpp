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
int32_t merge_super_blocks(Layout& layout, std::pmr::vector<uint8_t>& arc_alive, std::pmr::vector<uint8_t>& node_alive,
                           std::pmr::memory_resource* memory);

// Drops the dead arcs and nodes, renumbering the living ones in order, and packs the points.
void compact_layout(Layout& layout, const std::pmr::vector<uint8_t>& arc_alive,
                    const std::pmr::vector<uint8_t>& node_alive, std::pmr::memory_resource* memory);

}  // namespace crossblock
