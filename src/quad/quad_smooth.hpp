// The mesh stage's smoothing and quality (design §7): untangling, guarded Laplacian sweeps across block interfaces, vertices sliding on loops and features, scaled Jacobians.
#pragma once
#include <cstdint>
#include <memory_resource>

#include "geometry/metric.hpp"
#include "layout/layout.hpp"
#include "quad/quad_mesh.hpp"

namespace crossblock {

// The scaled Jacobian of corner k of the quad (a, b, c, d), counter-clockwise: the cross of
// its two edges over the product of their lengths; 0 for an edge of no length, so that a
// degenerate quad counts as inverted rather than giving a NaN.
double corner_scaled_jacobian(Vec2 previous, Vec2 at, Vec2 next);

struct SmoothOptions {
    int32_t max_sweeps = 20;
    // A Laplacian move must keep the worst adjacent scaled Jacobian at or above this, or not
    // lower it when it was below already: smoothing must not trade a good quad for a bad one.
    double guard = 0.3;
    // After the sweeps, vertices whose worst adjacent corner is below this are optimised
    // one by one (the target is 0.3).
    double repair_below = 0.4;
    // Then passes that raise the least scaled Jacobian round each movable vertex of a quad
    // below this, worst first, at most polish_passes of them.
    double polish_below = 0.7;
    int32_t polish_passes = 50;
    // The passes after the first take only the quads below this (in the smoother's finishing
    // rounds after the first, only those below repair_below): what they leave the least
    // quality of a mesh often is. The E387 in its box at 0.015 chord, mesh stage (field:
    // 0.31 s): 6.4 s at 0.7, 1.1 s at 0.6, 0.56 s at 0.5; the aerofoils at 0.015 chord, median
    // mesh / field 1.53 at 0.6, 1.04 at 0.5; bench/mesh at 1M triangles: least scaled
    // Jacobian 0.70, 0.60, 0.54 in 909, 805, 786 ms (field 980 ms).
    double polish_later_below = 0.5;
};

struct SmoothResult {
    int32_t sweeps = 0;
    int32_t inverted_before = 0;
    int32_t untangled = 0;  // quads inverted before that are not now
};

// Moves the mesh's interior and on_arc vertices (fixed ones stay): first untangles any
// inverted quad, then at most max_sweeps guarded Laplacian sweeps, then local repair.
// on_arc vertices stay on their Layout arc's polyline.
SmoothResult untangle_and_smooth(QuadMesh& mesh, const Layout& layout, const Metric& metric, const SmoothOptions& options,
                                 std::pmr::memory_resource* memory);

// Fills mesh.quality from the vertices as they are.
void measure_quality(QuadMesh& mesh, std::pmr::memory_resource* memory);

}  // namespace crossblock
