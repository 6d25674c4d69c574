// SVG pictures of the pipeline's stages. y grows upwards in the domain, downwards in SVG.
#include "io/svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/constants.hpp"
#include "io/svg_picture.hpp"

namespace crossblock {

namespace {

constexpr double kLabelSize = kSvgWidth / 80;  // font size of the division labels: small, still readable

using Frame = SvgFrame;

void put(std::pmr::string& out, const char* format, double a, double b) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, format, a, b);
    out += buffer;
}

void polyline(std::pmr::string& out, const Frame& f, const Vector<Vec2>& points, bool closed) {
    for (std::size_t i = 0; i < points.size(); ++i)
        put(out, i == 0 ? "M%.2f %.2f" : "L%.2f %.2f", f.x(points[i]), f.y(points[i]));
    if (closed) out += 'Z';
}

// Colours by n_c: sharp (0, 1) red and orange, flat (2) grey, re-entrant (3, 4) blue, purple.
const char* corner_colour(int32_t n) {
    static const char* const colours[] = {"#d62728", "#ff7f0e", "#7f7f7f", "#1f77b4", "#9467bd"};
    return colours[std::clamp(n, 0, 4)];
}

// Loops (filled, holes left empty), then features over them.
void draw_domain(std::pmr::string& out, const Frame& f, const Domain& d, const char* fill) {
    out += "<path fill=\"";
    out += fill;
    out += "\" fill-rule=\"evenodd\" stroke=\"#1a1a1a\" stroke-width=\"1.5\" d=\"";
    for (const Loop& l : d.loops) polyline(out, f, l.points, true);
    out += "\"/>\n";
    for (const Feature& feature : d.features) {
        out += "<path fill=\"none\" stroke=\"#2ca02c\" stroke-width=\"2\" d=\"";
        polyline(out, f, feature.points, false);
        out += "\"/>\n";
    }
}

void draw_corners(std::pmr::string& out, const Frame& f, const Domain& d) {
    char buffer[256];
    for (const Corner& c : d.corners) {
        Vec2 p = d.loops[c.loop].points[c.vertex];
        std::snprintf(buffer, sizeof buffer,
                      "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"4\" fill=\"%s\"><title>corner n_c=%d, "
                      "%.1f deg%s</title></circle>\n",
                      f.x(p), f.y(p), corner_colour(c.n), int(c.n), c.angle * 180 / kPi,
                      c.added ? " (added to a smooth hole)" : "");
        out += buffer;
    }
}

// Each edge once: from the triangle with the lower index, or the only one.
void draw_triangles(std::pmr::string& out, const Frame& f, const TriMesh& m, const char* colour) {
    out += "<path fill=\"none\" stroke=\"";
    out += colour;
    out += "\" stroke-width=\"0.5\" d=\"";
    for (int32_t t = 0; t < m.triangle_count(); ++t) {
        for (int i = 0; i < 3; ++i) {
            int32_t other = m.neighbours[3 * t + i];
            if (other >= 0 && other < t) continue;
            Vec2 a = m.vertices[m.triangles[3 * t + (i + 1) % 3]];
            Vec2 b = m.vertices[m.triangles[3 * t + (i + 2) % 3]];
            put(out, "M%.2f %.2f", f.x(a), f.y(a));
            put(out, "L%.2f %.2f", f.x(b), f.y(b));
        }
    }
    out += "\"/>\n";
}

// The mean length of the edges at v, from the triangles round it (each interior edge is met
// twice, which weighs them all alike).
double local_edge_length(const TriMesh& m, const MeshEdges& e, int32_t v) {
    double sum = 0;
    int32_t count = 0;
    for (int32_t i = e.vertex_triangle_start[std::size_t(v)]; i < e.vertex_triangle_start[std::size_t(v) + 1]; ++i) {
        int32_t t = e.vertex_triangles[std::size_t(i)];
        for (int j = 0; j < 3; ++j) {
            int32_t w = m.triangles[std::size_t(3 * t + j)];
            if (w == v) continue;
            Vec2 a = m.vertices[std::size_t(v)] - m.vertices[std::size_t(w)];
            sum += std::sqrt(dot(a, a));
            ++count;
        }
    }
    return count ? sum / count : 0;
}

// Two perpendicular strokes per vertex, arms 0.35 of the local edge length: neighbouring
// crosses never touch. A large mesh gets every k-th vertex only, so the file stays small.
void draw_crosses(std::pmr::string& out, const Frame& f, const TriMesh& m, const CrossField& field) {
    int32_t n = m.vertex_count();
    int32_t step = (n + kFieldSvgMaxCrosses - 1) / kFieldSvgMaxCrosses;
    if (step < 1) step = 1;
    out += "<path fill=\"none\" stroke=\"#3a3a3a\" stroke-width=\"0.8\" d=\"";
    for (int32_t v = 0; v < n; v += step) {
        const TangentFrame& frame = field.frames[std::size_t(v)];
        double arm = 0.35 * local_edge_length(m, field.edges, v);
        double c = std::cos(field.theta[std::size_t(v)]), s = std::sin(field.theta[std::size_t(v)]);
        // The cross's two directions, projected on the plane of the picture.
        Vec2 a{c * frame.u.x + s * frame.v.x, c * frame.u.y + s * frame.v.y};
        Vec2 b{-s * frame.u.x + c * frame.v.x, -s * frame.u.y + c * frame.v.y};
        Vec2 p = m.vertices[std::size_t(v)];
        for (Vec2 d : {a, b}) {
            Vec2 from = p - arm * d, to = p + arm * d;
            put(out, "M%.2f %.2f", f.x(from), f.y(from));
            put(out, "L%.2f %.2f", f.x(to), f.y(to));
        }
    }
    out += "\"/>\n";
}

// k = -1 (3-valent) blue, k = +1 (5-valent) red, anything else purple.
const char* singularity_colour(int32_t k) {
    return k == -1 ? "#1f77b4" : k == 1 ? "#d62728" : "#9467bd";
}

void draw_singularities(std::pmr::string& out, const Frame& f, const CrossField& field) {
    char buffer[256];
    for (const Singularity& s : field.singularities) {
        Vec2 p{s.at.x, s.at.y};
        std::snprintf(buffer, sizeof buffer,
                      "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"5\" fill=\"%s\" stroke=\"white\" "
                      "stroke-width=\"1\"><title>singularity k=%d (%d-valent), triangle %d</title></circle>\n",
                      f.x(p), f.y(p), singularity_colour(s.k), int(s.k), int(s.k + 4), int(s.triangle));
        out += buffer;
    }
}

void draw_field_corners(std::pmr::string& out, const Frame& f, const TriMesh& m, const CrossField& field) {
    char buffer[256];
    for (const FieldCorner& c : field.corners) {
        Vec2 p = m.vertices[std::size_t(c.vertex)];
        std::snprintf(buffer, sizeof buffer,
                      "<rect x=\"%.2f\" y=\"%.2f\" width=\"8\" height=\"8\" fill=\"%s\"><title>corner "
                      "n_c=%d, %.1f deg, vertex %d</title></rect>\n",
                      f.x(p) - 4, f.y(p) - 4, corner_colour(c.n), int(c.n),
                      c.angle * 180 / kPi, int(c.vertex));
        out += buffer;
    }
}

// The arc's points in the direction a block entry (2 * arc + reversed) runs it, the last left
// out: it is the next entry's first.
void block_entry_points(std::pmr::string& out, const Frame& f, const Layout& l, int32_t entry) {
    const LayoutArc& a = l.arcs[std::size_t(entry >> 1)];
    bool reversed = (entry & 1) != 0;
    char buffer[48];
    for (int32_t k = 0; k + 1 < a.count; ++k) {
        Vec2 p = l.points[std::size_t(a.first + (reversed ? a.count - 1 - k : k))];
        std::snprintf(buffer, sizeof buffer, "%.2f,%.2f ", f.x(p), f.y(p));
        out += buffer;
    }
}

// A block's boundary as the points of a <polygon>.
void block_points(std::pmr::string& out, const Frame& f, const Layout& l, const LayoutBlock& block) {
    for (int32_t e = 0; e < block.count; ++e)
        block_entry_points(out, f, l, l.block_arcs[std::size_t(block.first + e)]);
    if (out.back() == ' ') out.pop_back();
}

void draw_blocks(std::pmr::string& out, const Frame& f, const Layout& l) {
    char buffer[160];
    for (std::size_t b = 0; b < l.blocks.size(); ++b) {
        const LayoutBlock& block = l.blocks[b];
        char colour[8];
        svg_block_colour(int32_t(b), colour);
        out += "<polygon fill=\"";
        out += colour;
        out += "\" stroke=\"none\" points=\"";
        block_points(out, f, l, block);
        std::snprintf(buffer, sizeof buffer, "\"><title>block %zu, area %.6g, corners %d %d %d %d</title></polygon>\n",
                      b, block.area, int(block.corners[0]), int(block.corners[1]), int(block.corners[2]),
                      int(block.corners[3]));
        out += buffer;
    }
}

// The arcs wanted(arc index) picks, as one path of the given stroke attributes: a subpath per arc.
template <class Wanted>
void draw_arcs(std::pmr::string& out, const Frame& f, const Layout& l, Wanted&& wanted, const char* stroke) {
    out += "<path fill=\"none\" ";
    out += stroke;
    out += " stroke-linejoin=\"round\" d=\"";
    for (std::size_t i = 0; i < l.arcs.size(); ++i) {
        if (!wanted(i)) continue;
        const LayoutArc& a = l.arcs[i];
        for (int32_t k = 0; k < a.count; ++k) {
            Vec2 p = l.points[std::size_t(a.first + k)];
            put(out, k == 0 ? "M%.2f %.2f" : "L%.2f %.2f", f.x(p), f.y(p));
        }
    }
    out += "\"/>\n";
}

// The transition blocks over their fills: hatched, outlined thick, and their group titled with
// their indices, so a reader finds them where the grid templates gave way.
void draw_transition_blocks(std::pmr::string& out, const Frame& f, const Layout& l, const Divisions& d) {
    if (d.transition_blocks.empty()) return;
    out += "<defs><pattern id=\"transition-hatch\" width=\"8\" height=\"8\" patternUnits=\"userSpaceOnUse\" "
           "patternTransform=\"rotate(45)\"><path d=\"M0 0V8\" stroke=\"#6a3d9a\" stroke-width=\"1.5\"/>"
           "</pattern></defs>\n<g fill=\"url(#transition-hatch)\" stroke=\"#6a3d9a\" stroke-width=\"3.5\" "
           "stroke-linejoin=\"round\"><title>transition blocks (a 3-5 singularity pair inside each):";
    char buffer[96];
    for (int32_t b : d.transition_blocks) {
        std::snprintf(buffer, sizeof buffer, " %d", int(b));
        out += buffer;
    }
    out += "</title>\n";
    for (int32_t b : d.transition_blocks) {
        out += "<polygon points=\"";
        block_points(out, f, l, l.blocks[std::size_t(b)]);
        std::snprintf(buffer, sizeof buffer, "\"><title>transition block %d</title></polygon>\n", int(b));
        out += buffer;
    }
    out += "</g>\n";
}

// The point halfway along an arc's polyline, by length, where its label goes, and the unit
// direction of the arc there.
struct ArcMiddle {
    Vec2 at, along;
};

ArcMiddle arc_middle(const Layout& l, const LayoutArc& a) {
    const Vec2* p = l.points.data() + a.first;
    auto piece = [&](int32_t k) { return std::sqrt(dot(p[k + 1] - p[k], p[k + 1] - p[k])); };
    double left = 0;
    for (int32_t k = 0; k + 1 < a.count; ++k) left += piece(k);
    left *= 0.5;
    for (int32_t k = 0; k + 1 < a.count; ++k) {
        double length = piece(k);
        if (length > 0 && left <= length)
            return {p[k] + (left / length) * (p[k + 1] - p[k]), (1 / length) * (p[k + 1] - p[k])};
        left -= length;
    }
    return {p[a.count - 1], {0, 0}};
}

// Each arc's "(target, n)" at its middle, as the paper's Fig. 22 writes them; a white halo
// keeps the text readable over the block colours and the lines. A loop's label moves into
// the domain (on the arc's left) by its own extent across the arc, so that none is cut off
// at the picture's edge.
void draw_division_labels(std::pmr::string& out, const Frame& f, const Layout& l, const Divisions& d) {
    char buffer[256];
    std::snprintf(buffer, sizeof buffer,
                  "<g font-family=\"sans-serif\" font-size=\"%.1f\" text-anchor=\"middle\" "
                  "dominant-baseline=\"central\" fill=\"#1a1a1a\" stroke=\"white\" stroke-width=\"%.1f\" "
                  "stroke-linejoin=\"round\" paint-order=\"stroke\">\n",
                  kLabelSize, kLabelSize / 4);
    out += buffer;
    for (std::size_t i = 0; i < l.arcs.size(); ++i) {
        if (l.arcs[i].count < 1) continue;
        char label[48];
        int chars = std::snprintf(label, sizeof label, "(%.1f, %d)", d.target[i], int(d.n[i]));
        ArcMiddle m = arc_middle(l, l.arcs[i]);
        double x = f.x(m.at), y = f.y(m.at);
        if (l.arcs[i].kind == ArcKind::boundary) {
            // The left normal (-along.y, along.x) in the picture, whose y runs downwards.
            double nx = -m.along.y, ny = -m.along.x;
            double half_width = 0.3 * kLabelSize * chars, half_height = 0.6 * kLabelSize;
            double shift = std::fabs(nx) * half_width + std::fabs(ny) * half_height + 0.3 * kLabelSize;
            x += shift * nx;
            y += shift * ny;
        }
        std::snprintf(buffer, sizeof buffer, "<text x=\"%.2f\" y=\"%.2f\">%s<title>arc %zu: target %.4g, n %d</title></text>\n",
                      x, y, label, i, d.target[i], int(d.n[i]));
        out += buffer;
    }
    out += "</g>\n";
}

void draw_layout_nodes(std::pmr::string& out, const Frame& f, const CrossField& field, const Layout& l) {
    char buffer[256];
    for (std::size_t i = 0; i < l.nodes.size(); ++i) {
        const LayoutNode& n = l.nodes[i];
        double x = f.x(n.at), y = f.y(n.at);
        if (n.kind == NodeKind::singularity) {
            int32_t k = field.singularities[std::size_t(n.ref)].k;
            std::snprintf(buffer, sizeof buffer,
                          "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"5\" fill=\"%s\" stroke=\"white\" "
                          "stroke-width=\"1\"><title>node %zu: singularity %d, k=%d</title></circle>\n",
                          x, y, singularity_colour(k), i, int(n.ref), int(k));
        } else if (n.kind == NodeKind::corner) {
            int32_t nc = field.corners[std::size_t(n.ref)].n;
            std::snprintf(buffer, sizeof buffer,
                          "<rect x=\"%.2f\" y=\"%.2f\" width=\"6\" height=\"6\" fill=\"%s\"><title>node %zu: "
                          "corner %d, n_c=%d</title></rect>\n",
                          x - 3, y - 3, corner_colour(nc), i, int(n.ref), int(nc));
        } else {
            // Landings and T-junctions, and whatever else the layout puts inside a side.
            const char* what = n.kind == NodeKind::landing      ? "landing of separatrix"
                               : n.kind == NodeKind::t_junction ? "T-junction of separatrix"
                                                                : "node, ref";
            std::snprintf(buffer, sizeof buffer,
                          "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"3\" fill=\"white\" stroke=\"#1a1a1a\" "
                          "stroke-width=\"1\"><title>node %zu: %s %d</title></circle>\n",
                          x, y, i, what, int(n.ref));
        }
        out += buffer;
    }
}

}  // namespace

void write_geometry_svg(const Domain& d, std::pmr::string& out) {
    Frame f(d);
    open_svg_picture(out, f, "geometry", d);
    draw_domain(out, f, d, "#e8f0fa");
    draw_corners(out, f, d);
    out += "</svg>\n";
}

void write_trimesh_svg(const Domain& d, const TriMesh& m, std::pmr::string& out) {
    Frame f(d);
    open_svg_picture(out, f, "triangulation", d);
    draw_domain(out, f, d, "#f4f7fb");
    draw_triangles(out, f, m, "#8fa3b8");
    draw_domain(out, f, d, "none");  // the loops and features again, on top of the mesh
    draw_corners(out, f, d);
    out += "</svg>\n";
}

void write_field_svg(const Domain& d, const TriMesh& m, const CrossField& field, std::pmr::string& out) {
    Frame f(d);
    open_svg_picture(out, f, "cross-field", d);
    draw_domain(out, f, d, "#f4f7fb");
    if (m.vertex_count() <= kFieldSvgMaxCrosses) draw_triangles(out, f, m, "#d5dde6");
    draw_domain(out, f, d, "none");
    draw_crosses(out, f, m, field);
    draw_field_corners(out, f, m, field);
    draw_singularities(out, f, field);
    out += "</svg>\n";
}

void write_layout_svg(const Domain& d, const TriMesh&, const CrossField& field, const Layout& l,
                      const Divisions* divisions, std::pmr::string& out) {
    Frame f(d);
    open_svg_picture(out, f, divisions ? "divisions" : "layout", d);
    draw_blocks(out, f, l);
    if (divisions) draw_transition_blocks(out, f, l, *divisions);
    // An arc of no division (a collapsed thin block) is drawn dashed, whatever it lies on.
    auto collapsed = [&](std::size_t i) { return divisions && divisions->n[i] == 0; };
    auto on_domain = [&](std::size_t i) {
        return l.arcs[i].kind == ArcKind::boundary || l.arcs[i].kind == ArcKind::feature;
    };
    draw_arcs(out, f, l, [&](std::size_t i) { return !on_domain(i) && !collapsed(i); },
              "stroke=\"#404040\" stroke-width=\"1.2\"");
    draw_arcs(out, f, l, [&](std::size_t i) { return on_domain(i) && !collapsed(i); },
              "stroke=\"#000000\" stroke-width=\"2.5\"");
    if (divisions && divisions->zero_segments > 0)
        draw_arcs(out, f, l, collapsed, "stroke=\"#404040\" stroke-width=\"1.2\" stroke-dasharray=\"5 4\"");
    if (divisions) draw_division_labels(out, f, l, *divisions);
    draw_layout_nodes(out, f, field, l);
    out += "</svg>\n";
}

}  // namespace crossblock
