// Index along a Hilbert curve: points close on the curve are close in the plane, which keeps walks short and memory accesses local.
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

// Maps points of a bounding box onto the 2^16 grid of hilbert_index.
struct HilbertGrid {
    double x0 = 0, y0 = 0, sx = 0, sy = 0;
    HilbertGrid(double min_x, double min_y, double max_x, double max_y)
        : x0(min_x), y0(min_y), sx(max_x > min_x ? 65535.0 / (max_x - min_x) : 0),
          sy(max_y > min_y ? 65535.0 / (max_y - min_y) : 0) {}
    uint32_t index(Vec2 p) const {
        uint32_t hx = uint32_t(std::min(65535.0, std::max(0.0, (p.x - x0) * sx)));
        uint32_t hy = uint32_t(std::min(65535.0, std::max(0.0, (p.y - y0) * sy)));
        return hilbert_index(hx, hy);
    }
};

}  // namespace crossblock
