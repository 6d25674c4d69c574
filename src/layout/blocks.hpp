// Blocks from faces (paper §5, §7): every face of the domain must be a simply connected topological quad, and together they must cover the domain.
#pragma once
#include <memory_resource>

#include "geometry/domain.hpp"
#include "layout/faces.hpp"
#include "layout/layout.hpp"

namespace crossblock {

// Throws Failure(Status::stage) naming the first face (in cycle order) that is not a valid
// block, with its corner count and a point inside it, or the area the blocks miss.
void require_valid_blocks(const Domain& domain, const Layout& layout, const FaceSet& faces,
                          std::pmr::memory_resource* memory);

// Fills layout.blocks and layout.block_arcs from faces that are all valid blocks: each
// starts at the corner with the lowest node index.
void fill_blocks(Layout& layout, const FaceSet& faces);

}  // namespace crossblock
