// Legacy VTK writer ("VTK File Formats", simple legacy format): an unstructured grid with cell and point data.
#include <cmath>

#include "io/mesh_files.hpp"
#include "io/text.hpp"
#include "mesh/quality.hpp"

namespace crossblock {

namespace {

// The cross as one of its four directions, u cos theta + v sin theta: a viewer's glyphs of a
// vector show the field well enough, and the other three are quarter turns of it.
void write_field_data(const TriMesh& m, const CrossField& f, std::pmr::string& out) {
    int32_t t = m.triangle_count();
    out += "SCALARS singularity_index int 1\nLOOKUP_TABLE default\n";
    for (int32_t i = 0; i < t; ++i) {
        append_integer(out, f.triangle_k[std::size_t(i)]);
        out += '\n';
    }
    out += "POINT_DATA ";
    append_integer(out, m.vertex_count());
    out += "\nVECTORS cross double\n";
    for (int32_t v = 0; v < m.vertex_count(); ++v) {
        const TangentFrame& frame = f.frames[std::size_t(v)];
        double c = std::cos(f.theta[std::size_t(v)]), s = std::sin(f.theta[std::size_t(v)]);
        append_number(out, c * frame.u.x + s * frame.v.x);
        out += ' ';
        append_number(out, c * frame.u.y + s * frame.v.y);
        out += ' ';
        append_number(out, c * frame.u.z + s * frame.v.z);
        out += '\n';
    }
    out += "SCALARS distance double 1\nLOOKUP_TABLE default\n";
    for (int32_t v = 0; v < m.vertex_count(); ++v) {
        append_number(out, f.distance[std::size_t(v)]);
        out += '\n';
    }
}

}  // namespace

void write_trimesh_vtk(const Domain& d, const TriMesh& m, const CrossField* field, std::pmr::string& out) {
    int64_t n = m.vertex_count(), t = m.triangle_count();
    out += field ? "# vtk DataFile Version 3.0\ncrossblock cross-field of "
                 : "# vtk DataFile Version 3.0\ncrossblock triangulation of ";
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
    if (field) write_field_data(m, *field, out);
}

}  // namespace crossblock
