// The layout stage's data: nodes, arcs and four-sided blocks of the multiblock decomposition (paper §5, §7, design §1).
#pragma once
#include <cstdint>
#include <memory_resource>
#include <vector>

#include "core/vec2.hpp"
#include "core/vec3.hpp"
#include "layout/separatrices.hpp"

namespace crossblock {

enum class NodeKind : uint8_t {
    singularity,  // a singular point; ref: CrossField::singularities index
    corner,       // a field corner (a boundary vertex where the cross turns); ref: CrossField::corners index
    landing,      // where a separatrix ends on a loop or feature; ref: Separatrices::lines index
    t_junction,   // where a separatrix ends on another; ref: Separatrices::lines index of the one that stopped
};

struct LayoutNode {
    Vec2 at;  // on a surface the (x, y) of space_at
    NodeKind kind = NodeKind::singularity;
    int32_t ref = -1;
    Vec3 space_at;  // on a surface: the node in space, and the surface's unit normal there
    Vec3 normal;    // (the plane of its rotation order); zero in the plane
};

enum class ArcKind : uint8_t {
    boundary,  // a piece of loop ref, the domain on its left
    feature,   // a piece of feature ref
    interior,  // a piece of separatrix ref
};

// A polyline between two nodes, points[first .. first + count) of the Layout, from node `from`
// to node `to`; no node lies inside it.
struct LayoutArc {
    int32_t from = -1, to = -1;
    ArcKind kind = ArcKind::interior;
    int32_t ref = -1;
    int32_t first = 0, count = 0;
};

// A block: a face of the arc graph that is a topological quad. Its boundary, counter-clockwise,
// is block_arcs[first .. first + count): each entry 2 * arc + (1 if the arc is run from `to`
// to `from`). corners[s] is the node where side s begins; side s runs through the entries
// [side_start[s], side_start[s + 1]) (offsets from first; side_start[4] == count). A node
// inside a side (a T-junction, a landing point) is a side vertex, not a corner.
struct LayoutBlock {
    int32_t first = 0, count = 0;
    int32_t corners[4] = {-1, -1, -1, -1};
    int32_t side_start[5] = {0, 0, 0, 0, 0};
    double area = 0;
};

struct Layout {
    explicit Layout(std::pmr::memory_resource* m)
        : separatrices(m), nodes(m), arcs(m), points(m), space_points(m), point_normals(m), sector_quarters(m),
          blocks(m), block_arcs(m) {}
    Separatrices separatrices;
    std::pmr::vector<LayoutNode> nodes;
    std::pmr::vector<LayoutArc> arcs;
    std::pmr::vector<Vec2> points;
    // On a surface, one per point: the point in space (points holds its (x, y)) and the
    // surface's unit normal there. Empty in the plane. Every angle of the layout on a surface
    // is measured in the tangent plane these give (layout/layout_geometry.hpp).
    std::pmr::vector<Vec3> space_points;
    std::pmr::vector<Vec3> point_normals;
    bool on_surface() const { return !space_points.empty(); }
    // Per half-edge h (faces.hpp): the quarter turns the cross-field makes across the sector
    // from h counter-clockwise to the next half-edge round its origin. A block corner is a
    // sector of one quarter, a side vertex one of two (layout/sectors.hpp).
    std::pmr::vector<int8_t> sector_quarters;
    std::pmr::vector<LayoutBlock> blocks;
    std::pmr::vector<int32_t> block_arcs;
    int32_t merged_arcs = 0;   // interior arcs removed by super-block merging (§7, issue 1)
    int32_t repair_merges = 0; // arcs removed between two faces that were no blocks, one block together
    int32_t moved_corners = 0; // corners moved between faces of too many and too few (layout/move_corners.hpp)
    double min_corner_angle = 0;  // radians: the smallest block corner, as drawn (a quality figure)
    bool snaps_dropped = false; // built from traces without narrow-block snaps (layout/layout_stage.hpp)
    double trace_step = 0;      // the SeparatrixOptions::step it was traced with (layout/layout_stage.hpp)
    bool blocks_valid = false; // every block four-cornered and simply connected, areas summing to the domain's
};

}  // namespace crossblock
