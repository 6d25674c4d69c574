// The layout's planar graph (paper §5, §7, Fig. 20): nodes at corners, singular points, landing points and T-junctions; arcs along the loops, the features and the separatrices, cut at those nodes.
#pragma once
#include <memory_resource>

#include "field/cross_field.hpp"
#include "geometry/domain.hpp"
#include "layout/layout.hpp"
#include "mesh/trimesh.hpp"

namespace crossblock {

// Fills layout.nodes, layout.arcs and layout.points from layout.separatrices. Nodes that
// coincide exactly are one node (the first made keeps its kind: corners, then singular
// points, landings, T-junctions). Throws Failure(Status::stage) for a loop with no node, a
// feature end that is no node, a separatrix cut at the length limit or one whose end does
// not make sense.
void build_arc_graph(const Domain& domain, const TriMesh& mesh, const CrossField& field, Layout& layout,
                     std::pmr::memory_resource* memory);

}  // namespace crossblock
