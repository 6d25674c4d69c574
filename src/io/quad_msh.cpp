// Gmsh MSH 4.1 ASCII writer of the block-structured quad mesh: a surface per block, a curve per loop and feature.
#include <algorithm>
#include <cmath>

#include "io/quad_files.hpp"
#include "io/curve_edges.hpp"
#include "io/groups.hpp"
#include "io/msh_sections.hpp"
#include "io/text.hpp"

namespace crossblock {

namespace {

constexpr int kLine = 1, kQuad = 3;  // MSH element types

}  // namespace

void write_quadmesh_msh(const Domain& d, const Layout& l, const QuadMesh& m, std::pmr::string& out) {
    std::pmr::memory_resource* r = out.get_allocator().resource();
    const int32_t loops = int32_t(d.loops.size()), curves = loops + int32_t(d.features.size());
    const int32_t blocks = int32_t(l.blocks.size());

    // Curve c + 1 is loop c, or feature c - loops; surface b + 1 is block b (its physical too).
    const Groups curve_arcs = arcs_by_curve(l, loops, curves, r);
    const Groups block_quads = group_by(m.quad_count(), blocks, [&](int32_t q) { return m.quad_block[std::size_t(q)]; }, r);
    auto quads_of = [&](int32_t b) { return block_quads.size(b); };
    Vector<int32_t> curve_lines(std::size_t(curves), 0, r);
    for (int32_t c = 0; c < curves; ++c) curve_edges(m, curve_arcs, c, [&](int32_t, int32_t) { ++curve_lines[std::size_t(c)]; });
    int32_t surfaces = 0;
    for (int32_t b = 0; b < blocks; ++b) surfaces += quads_of(b) > 0;

    out += "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";

    out += "$PhysicalNames\n";
    append_integer(out, curves + surfaces);
    out += '\n';
    write_msh_curve_names(d, out);
    for (int32_t b = 0; b < blocks; ++b) {
        if (quads_of(b) == 0) continue;
        out += "2 ";
        append_integer(out, b + 1);
        out += " \"block_";
        append_integer(out, b);
        out += "\"\n";
    }
    out += "$EndPhysicalNames\n";

    out += "$Entities\n";
    append_integer_line(out, {0, curves, surfaces, 0});
    write_msh_curve_entities(d, out);
    for (int32_t b = 0; b < blocks; ++b) {
        if (quads_of(b) == 0) continue;
        MshBox box;
        for (int32_t i = block_quads.start[std::size_t(b)]; i < block_quads.start[std::size_t(b) + 1]; ++i)
            for (int k = 0; k < 4; ++k)
                box.add(m.vertices[std::size_t(m.quads[4 * std::size_t(block_quads.order[std::size_t(i)]) + std::size_t(k)])]);
        append_integer(out, b + 1);
        out += ' ';
        box.put(out);
        append_integer_line(out, {1, b + 1, 0});  // one physical tag; the bounding curves are not needed to read the mesh
    }
    out += "$EndEntities\n";

    // Every node in one entity block, the first surface's (or the first curve's when no block
    // has quads): a reader needs no more to place the elements.
    int32_t node_dim = 0, node_entity = 0;
    for (int32_t b = 0; b < blocks && node_dim == 0; ++b)
        if (quads_of(b) > 0) node_dim = 2, node_entity = b + 1;
    if (node_dim == 0 && curves > 0) node_dim = 1, node_entity = 1;
    const int64_t n = int64_t(m.vertices.size());
    const bool nodes_written = n > 0 && node_dim > 0;
    out += "$Nodes\n";
    append_integer_line(out, {nodes_written ? 1 : 0, nodes_written ? n : 0, nodes_written ? 1 : 0, nodes_written ? n : 0});
    if (nodes_written) {
        append_integer_line(out, {node_dim, node_entity, 0, n});
        for (int64_t i = 1; i <= n; ++i) append_integer_line(out, {i});
        for (Vec2 p : m.vertices) append_planar_point(out, p.x, p.y);
    }
    out += "$EndNodes\n";

    int64_t element_blocks = surfaces, count = m.quad_count();
    for (int32_t lines : curve_lines) {
        element_blocks += lines > 0;
        count += lines;
    }
    out += "$Elements\n";
    append_integer_line(out, {element_blocks, count, count > 0 ? 1 : 0, count});
    int64_t tag = 0;
    for (int32_t c = 0; c < curves; ++c) {
        if (curve_lines[std::size_t(c)] == 0) continue;
        append_integer_line(out, {1, c + 1, kLine, curve_lines[std::size_t(c)]});
        curve_edges(m, curve_arcs, c, [&](int32_t a, int32_t b) { append_integer_line(out, {++tag, a + 1, b + 1}); });
    }
    for (int32_t b = 0; b < blocks; ++b) {
        if (quads_of(b) == 0) continue;
        append_integer_line(out, {2, b + 1, kQuad, quads_of(b)});
        for (int32_t i = block_quads.start[std::size_t(b)]; i < block_quads.start[std::size_t(b) + 1]; ++i) {
            const int32_t* q = m.quads.data() + 4 * std::size_t(block_quads.order[std::size_t(i)]);
            append_integer_line(out, {++tag, q[0] + 1, q[1] + 1, q[2] + 1, q[3] + 1});
        }
    }
    out += "$EndElements\n";
}

}  // namespace crossblock
