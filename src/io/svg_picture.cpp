// The frame, header and block colours every SVG picture shares (svg_picture.hpp).
#include "io/svg_picture.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace crossblock {

SvgFrame::SvgFrame(const Domain& d) {
    double xa = HUGE_VAL, ya = HUGE_VAL, xb = -HUGE_VAL, yb = -HUGE_VAL;
    for (const Loop& l : d.loops)
        for (Vec2 p : l.points) {
            xa = std::min(xa, p.x); xb = std::max(xb, p.x);
            ya = std::min(ya, p.y); yb = std::max(yb, p.y);
        }
    double span = std::max(xb - xa, yb - ya);
    if (!(span > 0)) span = 1;
    scale = kSvgWidth / span;
    x0 = xa;
    y1 = yb;
    width = (xb - xa) * scale + 2 * kSvgMargin;
    height = (yb - ya) * scale + 2 * kSvgMargin;
}

void open_svg_picture(std::pmr::string& out, const SvgFrame& f, const char* title, const Domain& d) {
    char buffer[256];
    std::snprintf(buffer, sizeof buffer,
                  "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
                  "viewBox=\"0 0 %.0f %.0f\">\n<title>crossblock ",
                  f.width, f.height, f.width, f.height);
    out += buffer;
    out += title;
    out += ": ";
    for (char c : d.name) {
        if (c == '<') out += "&lt;";
        else if (c == '&') out += "&amp;";
        else out += c;
    }
    out += "</title>\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
}

// Hues a golden angle apart never repeat, and any few consecutive blocks (often neighbours)
// get far-apart hues.
void svg_block_colour(int32_t i, char (&hex)[8]) {
    double h = std::fmod(137.50776405003785 * i, 360.0) / 60.0;  // sector of the colour wheel
    double s = 0.65, l = 0.82;
    double c = (1 - std::fabs(2 * l - 1)) * s, x = c * (1 - std::fabs(std::fmod(h, 2.0) - 1)), m = l - c / 2;
    double rgb[3] = {0, 0, 0};
    int sector = int(h) % 6;
    const int order[6][3] = {{0, 1, 2}, {1, 0, 2}, {2, 0, 1}, {2, 1, 0}, {1, 2, 0}, {0, 2, 1}};
    const double parts[3] = {c, x, 0};
    for (int k = 0; k < 3; ++k) rgb[k] = parts[order[sector][k]];
    std::snprintf(hex, sizeof hex, "#%02x%02x%02x", int(std::lround((rgb[0] + m) * 255)),
                  int(std::lround((rgb[1] + m) * 255)), int(std::lround((rgb[2] + m) * 255)));
}

}  // namespace crossblock
