// SVG pictures of the pipeline's stages. y grows upwards in the domain, downwards in SVG.
#include "io/svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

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
                      f.x(p), f.y(p), corner_colour(c.n), int(c.n), c.angle * 180 / 3.14159265358979323846,
                      c.added ? " (added to a smooth hole)" : "");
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
    // Each edge once: from the triangle with the lower index, or the only one.
    out += "<path fill=\"none\" stroke=\"#8fa3b8\" stroke-width=\"0.5\" d=\"";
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
    draw_domain(out, f, d, "none");  // the loops and features again, on top of the mesh
    draw_corners(out, f, d);
    out += "</svg>\n";
}

}  // namespace crossblock
