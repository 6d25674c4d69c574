// What every SVG picture shares: the frame from domain to picture coordinates, the header, the block colours.
#pragma once
#include <cstdint>
#include <memory_resource>
#include <string>

#include "core/vec2.hpp"
#include "geometry/domain.hpp"

namespace crossblock {

constexpr double kSvgWidth = 800;  // pixels across the domain: every picture alike, so that they overlay
constexpr double kSvgMargin = 20;

// Maps domain coordinates onto the picture (y grows upwards in the domain, downwards in SVG).
struct SvgFrame {
    double x0 = 0, y1 = 0, scale = 1;
    double width = kSvgWidth, height = kSvgWidth;

    explicit SvgFrame(const Domain& d);
    double x(Vec2 p) const { return kSvgMargin + (p.x - x0) * scale; }
    double y(Vec2 p) const { return kSvgMargin + (y1 - p.y) * scale; }
};

// The <svg> element with its size, the title "crossblock <title>: <domain name>", and a
// white background.
void open_svg_picture(std::pmr::string& out, const SvgFrame& f, const char* title, const Domain& d);

// Block i's light fill colour as "#rrggbb": hues a golden angle apart (neighbours differ).
void svg_block_colour(int32_t i, char (&hex)[8]);

}  // namespace crossblock
