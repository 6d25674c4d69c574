// The layout stage (paper §5, §7): the separatrices traced, then the blocks they cut; when a narrow-block snap leaves a face that is no block, the same without snaps.
#pragma once
#include <memory_resource>

#include "field/cross_field.hpp"
#include "geometry/domain.hpp"
#include "geometry/metric.hpp"
#include "layout/layout.hpp"
#include "layout/separatrices.hpp"
#include "mesh/trimesh.hpp"

namespace crossblock {

// trace_separatrices, unpinch_singularities (layout/unpinch.hpp: metric sizes say how short a
// landing is), then build_layout. A narrow-block snap (SeparatrixOptions::narrow)
// improves a layout, the disk's 5 blocks rather than 6, but it can also cut the only tie
// of a hole's cluster of arcs to the rest and leave a face on both sides of an arc. So when
// build_layout fails with Status::stage, the traces are made again with narrow = 0 and that
// layout is the result (Layout::snaps_dropped); if it fails too, its Failure goes on.
// On 500 seeded random domains (tests/test_layout_pipeline.cpp) the first try gives 497
// layouts, and the second gives the other 3.
Layout compute_layout(const Domain& domain, const TriMesh& mesh, const CrossField& field, const Metric& metric,
                      const SeparatrixOptions& options, std::pmr::memory_resource* memory);

}  // namespace crossblock
