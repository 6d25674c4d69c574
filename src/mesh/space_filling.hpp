// Indices along space-filling curves (Hilbert, Morton): points close on a curve are close in the plane, which keeps walks short and memory accesses local.
#pragma once
#include <algorithm>
#include <cstdint>
#include <utility>

#include "core/vec2.hpp"

namespace crossblock {

// Position on a Hilbert curve over a 2^16 x 2^16 grid.
inline uint32_t hilbert_index(uint32_t x, uint32_t y) {
    uint32_t d = 0;
    for (uint32_t s = 1u << 15; s > 0; s >>= 1) {
        uint32_t rx = (x & s) ? 1u : 0u;
        uint32_t ry = (y & s) ? 1u : 0u;
        d += s * s * ((3u * rx) ^ ry);
        // Turn the sub-square so that the curve inside it runs the canonical way.
        if (ry == 0) {
            if (rx == 1) {
                x = ~x;
                y = ~y;
            }
            std::swap(x, y);
        }
    }
    return d;
}

// Position on a Morton (Z-order) curve over a 2^16 x 2^16 grid: the bits of x and y
// interleaved, a few instructions; as good as Hilbert for keeping neighbours in nearby cache
// lines, if not for walks.
inline uint32_t morton_index(uint32_t x, uint32_t y) {
    auto spread = [](uint32_t a) {
        uint64_t v = a;
        v = (v | (v << 16)) & 0x0000FFFF0000FFFFull;
        v = (v | (v << 8)) & 0x00FF00FF00FF00FFull;
        v = (v | (v << 4)) & 0x0F0F0F0F0F0F0F0Full;
        v = (v | (v << 2)) & 0x3333333333333333ull;
        v = (v | (v << 1)) & 0x5555555555555555ull;
        return v;
    };
    return uint32_t(spread(x) | (spread(y) << 1));
}

// Maps points of a bounding box onto the 2^16 x 2^16 grid of the curves.
struct CurveGrid {
    double x0 = 0, y0 = 0, sx = 0, sy = 0;
    CurveGrid(double min_x, double min_y, double max_x, double max_y)
        : x0(min_x), y0(min_y), sx(max_x > min_x ? 65535.0 / (max_x - min_x) : 0),
          sy(max_y > min_y ? 65535.0 / (max_y - min_y) : 0) {}
    uint32_t cell_x(Vec2 p) const { return uint32_t(std::min(65535.0, std::max(0.0, (p.x - x0) * sx))); }
    uint32_t cell_y(Vec2 p) const { return uint32_t(std::min(65535.0, std::max(0.0, (p.y - y0) * sy))); }
    uint32_t hilbert(Vec2 p) const { return hilbert_index(cell_x(p), cell_y(p)); }
    uint32_t morton(Vec2 p) const { return morton_index(cell_x(p), cell_y(p)); }
};

}  // namespace crossblock
