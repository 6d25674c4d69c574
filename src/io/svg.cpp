// SVG pictures of the pipeline's stages. y grows upwards in the domain, downwards in SVG.
#include "io/svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/constants.hpp"

namespace crossblock {

namespace {

constexpr double kWidth = 800;   // pixels across the domain
constexpr double kMargin = 20;

// Maps domain coordinates onto the picture.
struct Frame {
    double x0 = 0, y1 = 0, scale = 1;
    double width = kWidth, height = kWidth;

    explicit Frame(const Domain& d) {
        double xa = HUGE_VAL, ya = HUGE_VAL, xb = -HUGE_VAL, yb = -HUGE_VAL;
        for (const Loop& l : d.loops)
            for (Vec2 p : l.points) {
                xa = std::min(xa, p.x); xb = std::max(xb, p.x);
                ya = std::min(ya, p.y); yb = std::max(yb, p.y);
            }
        double span = std::max(xb - xa, yb - ya);
        if (!(span > 0)) span = 1;
        scale = kWidth / span;
        x0 = xa;
        y1 = yb;
        width = (xb - xa) * scale + 2 * kMargin;
        height = (yb - ya) * scale + 2 * kMargin;
    }
    double x(Vec2 p) const { return kMargin + (p.x - x0) * scale; }
    double y(Vec2 p) const { return kMargin + (y1 - p.y) * scale; }
};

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

void open_picture(std::pmr::string& out, const Frame& f, const char* what, const Domain& d) {
    char buffer[256];
    std::snprintf(buffer, sizeof buffer,
                  "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
                  "viewBox=\"0 0 %.0f %.0f\">\n<title>crossblock %s: ",
                  f.width, f.height, f.width, f.height, what);
    out += buffer;
    for (char c : d.name) {
        if (c == '<') out += "&lt;";
        else if (c == '&') out += "&amp;";
        else out += c;
    }
    out += "</title>\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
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

}  // namespace

void write_geometry_svg(const Domain& d, std::pmr::string& out) {
    Frame f(d);
    open_picture(out, f, "geometry", d);
    draw_domain(out, f, d, "#e8f0fa");
    draw_corners(out, f, d);
    out += "</svg>\n";
}

void write_trimesh_svg(const Domain& d, const TriMesh& m, std::pmr::string& out) {
    Frame f(d);
    open_picture(out, f, "triangulation", d);
    draw_domain(out, f, d, "#f4f7fb");
    draw_triangles(out, f, m, "#8fa3b8");
    draw_domain(out, f, d, "none");  // the loops and features again, on top of the mesh
    draw_corners(out, f, d);
    out += "</svg>\n";
}

void write_field_svg(const Domain& d, const TriMesh& m, const CrossField& field, std::pmr::string& out) {
    Frame f(d);
    open_picture(out, f, "cross-field", d);
    draw_domain(out, f, d, "#f4f7fb");
    if (m.vertex_count() <= kFieldSvgMaxCrosses) draw_triangles(out, f, m, "#d5dde6");
    draw_domain(out, f, d, "none");
    draw_crosses(out, f, m, field);
    draw_field_corners(out, f, m, field);
    draw_singularities(out, f, field);
    out += "</svg>\n";
}

}  // namespace crossblock
