// The benches' domain: the square [0, 4]^2 with a 4 x 4 grid of circular holes (r = 0.25), as format v1 text at a target size, so every bench measures the same meshes.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace bench {

constexpr int kGrid = 4;          // holes per side
constexpr double kSide = 4;       // the square [0, 4]^2
constexpr double kRadius = 0.25;  // each hole, centred in its unit cell

// The domain at target size h: circles with enough points for h.
inline std::string holes_domain_text(double h) {
    std::string text = "crossblock 1\n";
    char line[160];
    std::snprintf(line, sizeof line, "size %.17g\nrect 0 0 %g %g\n", h, kSide, kSide);
    text += line;
    const int points = std::max(32, int(std::ceil(2 * 3.14159265358979323846 * kRadius / h)));
    for (int i = 0; i < kGrid; ++i)
        for (int j = 0; j < kGrid; ++j) {
            std::snprintf(line, sizeof line, "circle %g %g %g %d\n", (kSide / kGrid) * (i + 0.5),
                          (kSide / kGrid) * (j + 0.5), kRadius, points);
            text += line;
        }
    return text;
}

inline double holes_domain_area() {
    return kSide * kSide - kGrid * kGrid * 3.14159265358979323846 * kRadius * kRadius;
}

}  // namespace bench
