// Legacy VTK writer of the quad mesh: an unstructured grid of VTK_QUAD cells with their block, grid and quality.
#include "io/quad_files.hpp"
#include "io/text.hpp"
#include "io/vtk_sections.hpp"
#include "quad/mesh_stage.hpp"

namespace crossblock {

namespace {

constexpr int kVtkQuad = 9;

}  // namespace

void write_quadmesh_vtk(const QuadMesh& m, std::pmr::string& out) {
    const int64_t n = int64_t(m.vertices.size()), q = m.quad_count();
    out += "# vtk DataFile Version 3.0\ncrossblock quad mesh\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS ";
    append_integer(out, n);
    out += " double\n";
    for (Vec2 p : m.vertices) append_planar_point(out, p.x, p.y);

    out += "CELLS ";
    append_integer(out, q);
    out += ' ';
    append_integer(out, 5 * q);  // each cell: its size, then its four points
    out += '\n';
    for (int64_t i = 0; i < q; ++i) {
        out += '4';
        for (int k = 0; k < 4; ++k) {
            out += ' ';
            append_integer(out, m.quads[std::size_t(4 * i + k)]);
        }
        out += '\n';
    }
    out += "CELL_TYPES ";
    append_integer(out, q);
    out += '\n';
    for (int64_t i = 0; i < q; ++i) {
        append_integer(out, kVtkQuad);
        out += '\n';
    }

    out += "CELL_DATA ";
    append_integer(out, q);
    out += '\n';
    write_vtk_int_scalars("block", m.quad_block, out);
    write_vtk_int_scalars("grid", m.quad_grid, out);
    write_vtk_scalars_header("scaled_jacobian", "double", out);
    for (int32_t i = 0; i < int32_t(q); ++i) {
        append_number(out, scaled_jacobian(m, i));
        out += '\n';
    }

    out += "POINT_DATA ";
    append_integer(out, n);
    out += '\n';
    write_vtk_int_scalars("vertex_kind", m.vertex_kind, out);  // VertexKind: 0 interior, 1 on_arc, 2 fixed
}

}  // namespace crossblock
