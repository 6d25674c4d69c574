// The layout stage after tracing (paper §5, §7): the arc graph, its faces checked as blocks, super-block merging, the blocks recorded.
#include "layout/build_layout.hpp"

#include <utility>

#include "layout/arc_graph.hpp"
#include "layout/blocks.hpp"
#include "layout/faces.hpp"
#include "layout/sectors.hpp"
#include "layout/move_corners.hpp"
#include "layout/super_blocks.hpp"

namespace crossblock {

Layout build_layout(const Domain& domain, const TriMesh& mesh, const CrossField& field, Separatrices separatrices,
                    std::pmr::memory_resource* memory) {
    Layout layout(memory);
    layout.separatrices.lines = std::move(separatrices.lines);
    layout.separatrices.spirals_cut = separatrices.spirals_cut;
    layout.separatrices.t_junctions = separatrices.t_junctions;
    layout.separatrices.withdrawn = separatrices.withdrawn;
    layout.separatrices.narrow_snaps = separatrices.narrow_snaps;
    layout.separatrices.unpinched = separatrices.unpinched;

    build_arc_graph(domain, mesh, field, layout, memory);
    assign_sector_quarters(mesh, field, layout, memory);
    // Faces that are no blocks: first arcs whose going brings them nearer four corners, then
    // corners moved between them.
    {
        std::pmr::vector<uint8_t> arc_alive(layout.arcs.size(), 1, memory), node_alive(layout.nodes.size(), 1, memory);
        layout.repair_merges = merge_super_blocks(layout, arc_alive, node_alive, memory, true);
        compact_layout(layout, arc_alive, node_alive, memory);
    }
    layout.moved_corners = move_corners(layout, memory);
    std::pmr::vector<uint8_t> arc_alive(layout.arcs.size(), 1, memory), node_alive(layout.nodes.size(), 1, memory);
    {
        FaceSet faces = build_faces(layout, arc_alive, memory);
        require_valid_blocks(domain, layout, faces, memory);
    }
    layout.merged_arcs = merge_super_blocks(layout, arc_alive, node_alive, memory);
    compact_layout(layout, arc_alive, node_alive, memory);
    const std::pmr::vector<uint8_t> all(memory);
    FaceSet faces = build_faces(layout, all, memory);
    require_valid_blocks(domain, layout, faces, memory);
    fill_blocks(layout, faces);
    layout.blocks_valid = true;
    return layout;
}

}  // namespace crossblock
