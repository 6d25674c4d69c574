// SU2 native mesh writer of the quad mesh (SU2's "Mesh File" documentation, the .su2 format): quads, points, a marker per loop and feature.
#include "geometry/part_names.hpp"
#include "io/curve_edges.hpp"
#include "io/quad_files.hpp"
#include "io/text.hpp"

namespace crossblock {

namespace {

constexpr int kSu2Line = 3, kSu2Quad = 9;  // SU2 numbers its element types as VTK does

}  // namespace

void write_su2(const Domain& d, const Layout& l, const QuadMesh& m, std::pmr::string& out) {
    std::pmr::memory_resource* r = out.get_allocator().resource();
    const int32_t loops = int32_t(d.loops.size()), curves = loops + int32_t(d.features.size());
    const int64_t quads = m.quad_count(), points = int64_t(m.vertices.size());

    // Each element and point ends with its index, which SU2 takes as given and ignores.
    out += "NDIME= 2\nNELEM= ";
    append_integer(out, quads);
    out += '\n';
    for (int64_t q = 0; q < quads; ++q) {
        const int32_t* v = m.quads.data() + 4 * q;
        append_integer_line(out, {kSu2Quad, v[0], v[1], v[2], v[3], q});
    }
    out += "NPOIN= ";
    append_integer(out, points);
    out += '\n';
    for (int64_t i = 0; i < points; ++i) {
        const Vec2 p = m.vertices[std::size_t(i)];
        append_number(out, p.x);
        out += ' ';
        append_number(out, p.y);
        out += ' ';
        append_integer(out, i);
        out += '\n';
    }

    // A marker for every loop and feature, even one whose edges all collapsed: the solver's
    // configuration names each part, and may count on finding it.
    const Groups curve_arcs = arcs_by_curve(l, loops, curves, r);
    out += "NMARK= ";
    append_integer(out, curves);
    out += '\n';
    for (int32_t c = 0; c < curves; ++c) {
        out += "MARKER_TAG= ";
        if (c < loops)
            append_loop_name(d, c, out);
        else
            append_feature_name(d, c - loops, out);
        int64_t edges = 0;
        curve_edges(m, curve_arcs, c, [&](int32_t, int32_t) { ++edges; });
        out += "\nMARKER_ELEMS= ";
        append_integer(out, edges);
        out += '\n';
        curve_edges(m, curve_arcs, c, [&](int32_t a, int32_t b) { append_integer_line(out, {kSu2Line, a, b}); });
    }
}

}  // namespace crossblock
