// Legacy VTK writer ("VTK File Formats", simple legacy format): an unstructured grid with cell data.
#include "io/mesh_files.hpp"
#include "io/text.hpp"
#include "mesh/quality.hpp"

namespace crossblock {

void write_trimesh_vtk(const Domain& d, const TriMesh& m, std::pmr::string& out) {
    int64_t n = m.vertex_count(), t = m.triangle_count();
    out += "# vtk DataFile Version 3.0\ncrossblock triangulation of ";
    // The title is one line of at most 256 characters.
    for (std::size_t i = 0; i < d.name.size() && i < 200; ++i)
        out += d.name[i] == '\n' || d.name[i] == '\r' ? ' ' : d.name[i];
    out += "\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS ";
    append_integer(out, n);
    out += " double\n";
    for (Vec2 p : m.vertices) append_planar_point(out, p.x, p.y);
    out += "CELLS ";
    append_integer(out, t);
    out += ' ';
    append_integer(out, 4 * t);
    out += '\n';
    for (int64_t i = 0; i < t; ++i) {
        out += '3';
        for (int k = 0; k < 3; ++k) {
            out += ' ';
            append_integer(out, m.triangles[3 * i + k]);
        }
        out += '\n';
    }
    out += "CELL_TYPES ";
    append_integer(out, t);
    out += '\n';
    for (int64_t i = 0; i < t; ++i) out += "5\n";  // VTK_TRIANGLE
    out += "CELL_DATA ";
    append_integer(out, t);
    out += "\nSCALARS min_angle_deg double 1\nLOOKUP_TABLE default\n";
    for (int32_t i = 0; i < int32_t(t); ++i) {
        append_number(out, triangle_min_angle_deg(m, i));
        out += '\n';
    }
}

}  // namespace crossblock
