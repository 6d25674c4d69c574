// The layout stage (paper §5, §7): the separatrices traced, then the blocks they cut; when a narrow-block snap leaves a face that is no block, the same without snaps, and then at other trace steps.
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
// build_layout fails with Status::stage, the traces are made again with narrow = 0
// (Layout::snaps_dropped). On 500 seeded random domains (tests/test_layout_pipeline.cpp) the
// first try gives 497 layouts, and the second gives the other 3.
// When both fail, the same two at other trace steps (0.8, 0.7 and 1.2 times options.step;
// Layout::trace_step): where two traces of one singular point end on a third line a step
// apart, which of them stops first, and so which side of the other each face lies on, can
// turn on the step, and a face of three corners beside one of five is left. If every try
// fails, the first try's Failure goes on.
Layout compute_layout(const Domain& domain, const TriMesh& mesh, const CrossField& field, const Metric& metric,
                      const SeparatrixOptions& options, std::pmr::memory_resource* memory);

}  // namespace crossblock
