// Undoing the collapses next to a mesh's bad quads, and solving the divisions again (sound_collapses.hpp).
#include "quad/sound_collapses.hpp"

#include <optional>

#include "core/failure.hpp"

namespace crossblock {

namespace {

// Marks in `keep` the zero arcs behind the vertices of quads below `threshold`; returns how
// many arcs it marked that were not marked before.
int32_t mark_bad_collapses(const Layout& layout, const Divisions& divisions, const QuadMesh& mesh, double threshold,
                           std::pmr::vector<uint8_t>& keep, std::pmr::memory_resource* memory) {
    // The quality figures already say when no quad is below the threshold.
    if (mesh.quality.inverted == 0 && mesh.quality.min_scaled_jacobian >= threshold) return 0;
    // Which vertices are bad: a corner of a quad below the threshold.
    std::pmr::vector<uint8_t> bad(mesh.vertices.size(), 0, memory);
    bool any = false;
    for (int32_t q = 0; q < mesh.quad_count(); ++q)
        if (scaled_jacobian(mesh, q) < threshold) {
            for (int32_t k = 0; k < 4; ++k) bad[std::size_t(mesh.quads[std::size_t(4 * q + k)])] = 1;
            any = true;
        }
    if (!any) return 0;
    auto arc_vertex = [&](int32_t e, int32_t k) { return mesh.arc_vertices[std::size_t(mesh.arc_vertex_start[std::size_t(e)] + k)]; };
    auto on_bad = [&](int32_t e) {
        const int32_t n = divisions.n[std::size_t(e)];
        for (int32_t k = 0; k <= n; ++k)
            if (bad[std::size_t(arc_vertex(e, k))]) return true;
        return false;
    };
    int32_t marked = 0;
    auto mark = [&](int32_t e) {
        if (divisions.n[std::size_t(e)] != 0 || keep[std::size_t(e)]) return;
        keep[std::size_t(e)] = 1;
        ++marked;
    };
    // A zero arc's one vertex merged its two end nodes.
    for (int32_t e = 0; e < int32_t(layout.arcs.size()); ++e)
        if (divisions.n[std::size_t(e)] == 0 && on_bad(e)) mark(e);
    // A collapsed block merged its long sides' vertices: its zero arcs made that.
    for (const LayoutBlock& block : layout.blocks) {
        bool zero_side = false, touches_bad = false;
        for (int32_t i = 0; i < block.count; ++i) {
            const int32_t e = layout.block_arcs[std::size_t(block.first + i)] >> 1;
            zero_side = zero_side || divisions.n[std::size_t(e)] == 0;
            touches_bad = touches_bad || on_bad(e);
        }
        if (!zero_side || !touches_bad) continue;
        for (int32_t i = 0; i < block.count; ++i) mark(layout.block_arcs[std::size_t(block.first + i)] >> 1);
    }
    return marked;
}

}  // namespace

QuadMesh mesh_with_sound_collapses(const Layout& layout, const Metric& metric,
                                   const DivisionOptions& division_options, const MeshOptions& options,
                                   Divisions& divisions, std::pmr::memory_resource* memory) {
    QuadMesh mesh = build_quad_mesh(layout, divisions, metric, options, memory);
    std::pmr::vector<uint8_t> keep(layout.arcs.size(), 0, memory);
    int32_t restored = 0;
    for (int32_t round = 0; round < options.max_collapse_repairs; ++round) {
        const int32_t marked =
            mark_bad_collapses(layout, divisions, mesh, options.collapse_min_scaled_jacobian, keep, memory);
        if (marked == 0) break;
        // With those arcs kept, the templates may have no solution (or none within the search
        // limits): then the mesh we have is the answer.
        std::optional<Divisions> again;
        try {
            again.emplace(compute_divisions(layout, metric, division_options, memory, &keep));
        } catch (const Failure& f) {
            if (f.status() != Status::stage) throw;
            break;
        }
        QuadMesh remeshed = build_quad_mesh(layout, *again, metric, options, memory);
        const bool better = remeshed.quality.inverted < mesh.quality.inverted ||
                            (remeshed.quality.inverted == mesh.quality.inverted &&
                             remeshed.quality.min_scaled_jacobian > mesh.quality.min_scaled_jacobian);
        if (!better) break;
        restored += marked;
        divisions = std::move(*again);
        mesh = std::move(remeshed);
        mesh.repair_rounds = round + 1;
    }
    mesh.restored_arcs = restored;
    require_no_inverted_quad(mesh);
    return mesh;
}

}  // namespace crossblock
