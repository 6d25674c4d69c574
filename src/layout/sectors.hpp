// Quarter turns of the cross-field in the sectors round each layout node (paper §5, §7): counted from the field's own structure, not measured, so a block's corners are where the field turns.
#pragma once
#include <memory_resource>

#include "field/cross_field.hpp"
#include "layout/layout.hpp"
#include "mesh/trimesh.hpp"

namespace crossblock {

// Fills layout.sector_quarters for every arc of the layout. Round each node the sectors
// between consecutive arcs form fans: the whole turn round an interior node, which holds
// 4 + k quarters (k the node's singularity index, else 0), or the span between two loop or
// feature arcs, which holds the n_c of the field corner there (2 where the field lists none:
// the field turns with the boundary). A fan of S sectors and Q quarters gives each sector
// one quarter when S == Q, the case for every corner, singular point and landing the tracer
// makes; otherwise quarters go by angle, largest remainder first, at least one each while
// S <= Q. Sectors outside the domain get 0. On a surface a fan's first arc is matched to its
// field corner by the mesh edge it leaves along (whose chart direction is the fan's start).
void assign_sector_quarters(const TriMesh& mesh, const CrossField& field, Layout& layout,
                            std::pmr::memory_resource* memory);

// Arc a is about to be removed: each sector that ends at one of its half-edges absorbs the
// half-edge's own sector. pred_from / pred_to are the half-edges before 2a and 2a + 1 round
// their origins (counter-clockwise).
void absorb_sectors(Layout& layout, int32_t arc, int32_t pred_from, int32_t pred_to);

}  // namespace crossblock
