// SVG picture of the quad mesh: quads in their blocks' colours, block boundaries, loops and features, irregular vertices.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "io/groups.hpp"
#include "io/svg.hpp"
#include "io/svg_picture.hpp"

namespace crossblock {

namespace {

// Above this many quads only the blocks' outlines are drawn: a picture of every quad would be
// tens of megabytes that no viewer shows usefully.
constexpr int32_t kMaxDrawnQuads = 200000;

using Frame = SvgFrame;

void put_point(std::pmr::string& out, const char* format, const Frame& f, Vec2 p) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, format, f.x(p), f.y(p));
    out += buffer;
}

// Each quad a polygon in its block's colour, block by block (a group per block carries the
// colour, so a quad costs only its points).
void draw_quads(std::pmr::string& out, const Frame& f, const QuadMesh& m, const Groups& block_quads) {
    out += "<g stroke=\"#6f7b88\" stroke-width=\"0.4\" stroke-linejoin=\"round\">\n";
    for (int32_t b = 0; b + 1 < int32_t(block_quads.start.size()); ++b) {
        if (block_quads.size(b) == 0) continue;
        char colour[8], buffer[96];
        svg_block_colour(int32_t(b), colour);
        std::snprintf(buffer, sizeof buffer, "<g fill=\"%s\"><title>block %d, %d quads</title>\n", colour, int(b),
                      int(block_quads.size(b)));
        out += buffer;
        for (int32_t i = block_quads.start[std::size_t(b)]; i < block_quads.start[std::size_t(b) + 1]; ++i) {
            const int32_t* q = m.quads.data() + 4 * std::size_t(block_quads.order[std::size_t(i)]);
            out += "<polygon points=\"";
            for (int k = 0; k < 4; ++k) put_point(out, k == 0 ? "%.2f,%.2f" : " %.2f,%.2f", f, m.vertices[std::size_t(q[k])]);
            out += "\"/>\n";
        }
        out += "</g>\n";
    }
    out += "</g>\n";
}

// Each block that has quads as one polygon through the mesh vertices of its arcs.
void draw_block_outlines(std::pmr::string& out, const Frame& f, const Layout& l, const QuadMesh& m,
                         const Groups& block_quads) {
    for (int32_t b = 0; b < int32_t(l.blocks.size()); ++b) {
        const int32_t quads = block_quads.size(b);
        if (quads == 0) continue;
        const LayoutBlock& block = l.blocks[std::size_t(b)];
        char colour[8], buffer[96];
        svg_block_colour(b, colour);
        out += "<polygon fill=\"";
        out += colour;
        out += "\" stroke=\"none\" points=\"";
        int32_t previous = -1;
        for (int32_t e = 0; e < block.count; ++e) {
            const int32_t entry = l.block_arcs[std::size_t(block.first + e)], arc = entry >> 1;
            const int32_t from = m.arc_vertex_start[std::size_t(arc)], to = m.arc_vertex_start[std::size_t(arc) + 1];
            for (int32_t k = 0; k + 1 < to - from; ++k) {  // the last is the next entry's first
                const int32_t v = m.arc_vertices[std::size_t((entry & 1) ? to - 1 - k : from + k)];
                if (v == previous) continue;
                put_point(out, previous < 0 ? "%.2f,%.2f" : " %.2f,%.2f", f, m.vertices[std::size_t(v)]);
                previous = v;
            }
        }
        std::snprintf(buffer, sizeof buffer, "\"><title>block %d, %d quads</title></polygon>\n", int(b), int(quads));
        out += buffer;
    }
}

// The arcs wanted(arc) picks as one path, a subpath per arc through its mesh vertices: the
// block boundaries exactly where the quads' edges are.
template <class Wanted>
void draw_arcs(std::pmr::string& out, const Frame& f, const Layout& l, const QuadMesh& m, Wanted&& wanted,
               const char* stroke) {
    out += "<path fill=\"none\" ";
    out += stroke;
    out += " stroke-linejoin=\"round\" stroke-linecap=\"round\" d=\"";
    for (int32_t a = 0; a < int32_t(l.arcs.size()); ++a) {
        if (!wanted(l.arcs[std::size_t(a)])) continue;
        const int32_t from = m.arc_vertex_start[std::size_t(a)], to = m.arc_vertex_start[std::size_t(a) + 1];
        if (to - from < 2) continue;  // no division: a point, nothing to draw
        for (int32_t k = from; k < to; ++k)
            put_point(out, k == from ? "M%.2f %.2f" : "L%.2f %.2f", f, m.vertices[std::size_t(m.arc_vertices[std::size_t(k)])]);
    }
    out += "\"/>\n";
}

// Interior vertices of valence other than 4 (a vertex of no quad is unused, not irregular):
// 3 blue, 5 red, others black.
void draw_irregular_vertices(std::pmr::string& out, const Frame& f, const QuadMesh& m, const Vector<int32_t>& valence) {
    char buffer[192];
    for (std::size_t v = 0; v < m.vertices.size(); ++v) {
        const int32_t n = valence[v];
        if (m.vertex_kind[v] != VertexKind::interior || n == 0 || n == 4) continue;
        const char* colour = n == 3 ? "#1f77b4" : n == 5 ? "#d62728" : "#000000";
        std::snprintf(buffer, sizeof buffer,
                      "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"3.5\" fill=\"%s\" stroke=\"white\" stroke-width=\"0.8\">"
                      "<title>vertex %zu, valence %d</title></circle>\n",
                      f.x(m.vertices[v]), f.y(m.vertices[v]), colour, v, int(n));
        out += buffer;
    }
}

}  // namespace

void write_quadmesh_svg(const Domain& d, const Layout& l, const QuadMesh& m, std::pmr::string& out) {
    std::pmr::memory_resource* r = out.get_allocator().resource();
    Vector<int32_t> valence(m.vertices.size(), 0, r);
    for (int32_t v : m.quads) ++valence[std::size_t(v)];
    const Groups block_quads =
        group_by(m.quad_count(), int32_t(l.blocks.size()), [&](int32_t q) { return m.quad_block[std::size_t(q)]; }, r);
    const bool outlines_only = m.quad_count() > kMaxDrawnQuads;

    Frame f(d);
    char title[96];
    std::snprintf(title, sizeof title, "quad mesh, %d quads%s", int(m.quad_count()),
                  outlines_only ? ", too many to draw each: the blocks' outlines only" : "");
    open_svg_picture(out, f, title, d);
    if (outlines_only) draw_block_outlines(out, f, l, m, block_quads);
    else draw_quads(out, f, m, block_quads);
    auto on_domain = [](const LayoutArc& a) { return a.kind == ArcKind::boundary || a.kind == ArcKind::feature; };
    draw_arcs(out, f, l, m, [&](const LayoutArc& a) { return !on_domain(a); }, "stroke=\"#2a2a2a\" stroke-width=\"1.1\"");
    draw_arcs(out, f, l, m, on_domain, "stroke=\"#000000\" stroke-width=\"2\"");
    draw_irregular_vertices(out, f, m, valence);
    out += "</svg>\n";
}

}  // namespace crossblock
