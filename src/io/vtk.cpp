// Legacy VTK writer ("VTK File Formats", simple legacy format): an unstructured grid with cell and point data.
#include <cmath>
#include <vector>

#include "geometry/part_names.hpp"
#include "io/mesh_files.hpp"
#include "io/text.hpp"
#include "io/vtk_sections.hpp"
#include "mesh/quality.hpp"

namespace crossblock {

namespace {

// The cross as one of its four directions, u cos theta + v sin theta: a viewer's glyphs of a
// vector show the field well enough, and the other three are quarter turns of it.
void write_field_data(const TriMesh& m, const CrossField& f, std::pmr::string& out) {
    int32_t t = m.triangle_count();
    write_vtk_scalars_header("singularity_index", "int", out);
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
    write_vtk_scalars_header("distance", "double", out);
    for (int32_t v = 0; v < m.vertex_count(); ++v) {
        append_number(out, f.distance[std::size_t(v)]);
        out += '\n';
    }
}

// The title line: at most 256 characters, so the name is cut and its line breaks blanked.
void write_title(const char* what, const Domain& d, std::pmr::string& out) {
    out += "# vtk DataFile Version 3.0\n";
    out += what;
    for (std::size_t i = 0; i < d.name.size() && i < 200; ++i)
        out += d.name[i] == '\n' || d.name[i] == '\r' ? ' ' : d.name[i];
}

// The loops' and features' names as field data: an int array per part, named after it, of
// two components, its arc_kind and arc_ref, so that a viewer finds a name's arcs.
void write_part_names(const Domain& d, std::pmr::string& out) {
    const int32_t loops = int32_t(d.loops.size()), features = int32_t(d.features.size());
    out += "FIELD FieldData ";
    append_integer(out, loops + features);
    out += '\n';
    for (int32_t i = 0; i < loops + features; ++i) {
        const bool loop = i < loops;
        if (loop)
            append_loop_name(d, i, out);
        else
            append_feature_name(d, i - loops, out);
        out += " 2 1 int\n";
        append_integer(out, int32_t(loop ? ArcKind::boundary : ArcKind::feature));
        out += ' ';
        append_integer(out, loop ? i : i - loops);
        out += '\n';
    }
}

}  // namespace

void write_trimesh_vtk(const Domain& d, const TriMesh& m, const CrossField* field, std::pmr::string& out) {
    int64_t n = m.vertex_count(), t = m.triangle_count();
    write_title(field ? "crossblock cross-field of " : "crossblock triangulation of ", d, out);
    out += "\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS ";
    append_integer(out, n);
    out += " double\n";
    if (m.is_surface()) {
        for (const Vec3& p : m.positions) {  // a surface in space
            append_number(out, p.x);
            out += ' ';
            append_number(out, p.y);
            out += ' ';
            append_number(out, p.z);
            out += '\n';
        }
    } else {
        for (Vec2 p : m.vertices) append_planar_point(out, p.x, p.y);
    }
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
    out += '\n';
    write_vtk_scalars_header("min_angle_deg", "double", out);
    for (int32_t i = 0; i < int32_t(t); ++i) {
        append_number(out, triangle_min_angle_deg(m, i));
        out += '\n';
    }
    if (field) write_field_data(m, *field, out);
}

void write_layout_vtk(const Domain& d, const Layout& l, const Divisions* divisions, std::pmr::string& out) {
    std::pmr::memory_resource* m = out.get_allocator().resource();
    int64_t arcs = int64_t(l.arcs.size()), nodes = int64_t(l.nodes.size());
    // Each node's point: an end of an arc at it (the polylines start and end on their nodes).
    std::pmr::vector<int64_t> node_point(std::size_t(nodes), -1, m);
    int64_t n_points = 0;
    for (const LayoutArc& a : l.arcs) {
        if (a.count > 0) {
            if (node_point[std::size_t(a.from)] < 0) node_point[std::size_t(a.from)] = n_points;
            if (node_point[std::size_t(a.to)] < 0) node_point[std::size_t(a.to)] = n_points + a.count - 1;
        }
        n_points += a.count;
    }
    int64_t lone = 0;
    for (int64_t& p : node_point)
        if (p < 0) p = n_points + lone++;

    write_title("crossblock layout of ", d, out);
    out += "\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS ";
    append_integer(out, n_points + lone);
    out += " double\n";
    // On a surface the arcs and nodes in space, on it.
    for (const LayoutArc& a : l.arcs)
        for (int32_t k = 0; k < a.count; ++k) {
            const std::size_t i = std::size_t(a.first + k);
            if (l.on_surface()) {
                append_space_point(out, l.space_points[i].x, l.space_points[i].y, l.space_points[i].z);
                continue;
            }
            Vec2 p = l.points[i];
            append_planar_point(out, p.x, p.y);
        }
    for (std::size_t i = 0; i < l.nodes.size(); ++i) {
        if (node_point[i] < n_points) continue;
        const LayoutNode& n = l.nodes[i];
        if (l.on_surface())
            append_space_point(out, n.space_at.x, n.space_at.y, n.space_at.z);
        else
            append_planar_point(out, n.at.x, n.at.y);
    }

    out += "CELLS ";
    append_integer(out, arcs + nodes);
    out += ' ';
    append_integer(out, n_points + arcs + 2 * nodes);  // each cell: its size, then its points
    out += '\n';
    int64_t at = 0;
    for (const LayoutArc& a : l.arcs) {
        append_integer(out, a.count);
        for (int32_t k = 0; k < a.count; ++k) {
            out += ' ';
            append_integer(out, at++);
        }
        out += '\n';
    }
    for (int64_t p : node_point) {
        out += "1 ";
        append_integer(out, p);
        out += '\n';
    }
    out += "CELL_TYPES ";
    append_integer(out, arcs + nodes);
    out += '\n';
    for (int64_t i = 0; i < arcs; ++i) out += "4\n";   // VTK_POLY_LINE
    for (int64_t i = 0; i < nodes; ++i) out += "1\n";  // VTK_VERTEX
    // Where VTK and meshio both read field data as the dataset's; only for a domain with
    // names, so that one without keeps the file it always had.
    if (has_part_names(d)) write_part_names(d, out);

    out += "CELL_DATA ";
    append_integer(out, arcs + nodes);
    out += '\n';
    std::pmr::vector<int32_t> values(m);
    values.reserve(std::size_t(arcs + nodes));
    for (const LayoutArc& a : l.arcs) values.push_back(int32_t(a.kind));
    values.resize(std::size_t(arcs + nodes), -1);
    write_vtk_int_scalars("arc_kind", values, out);
    values.clear();
    for (const LayoutArc& a : l.arcs) values.push_back(a.ref);
    values.resize(std::size_t(arcs + nodes), -1);
    write_vtk_int_scalars("arc_ref", values, out);
    values.assign(std::size_t(arcs), -1);
    for (const LayoutNode& n : l.nodes) values.push_back(int32_t(n.kind));
    write_vtk_int_scalars("node_kind", values, out);
    if (!divisions) return;
    values.assign(divisions->n.begin(), divisions->n.end());
    values.resize(std::size_t(arcs + nodes), -1);
    write_vtk_int_scalars("divisions", values, out);
    write_vtk_scalars_header("target", "double", out);
    for (double t : divisions->target) {
        append_number(out, t);
        out += '\n';
    }
    for (int64_t i = 0; i < nodes; ++i) out += "-1\n";
}

}  // namespace crossblock
