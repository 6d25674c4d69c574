// The optimum cross at the free node of a triangle whose other two crosses are known (paper App. A, Eq. 41).
#pragma once
#include "core/vec2.hpp"

namespace crossblock {

struct CrossEstimate {
    double theta = 0;   // the minimiser of Eq. 14 over the triangle
    double weight = 0;  // d2E/dtheta3^2: how firmly the triangle holds theta there
};

// Triangle x1, x2, x3 counter-clockwise; theta1 and theta2 already brought to one
// representative. gradient: the target gradient of theta over the triangle (§4.1).
// targets: theta-bar at the three nodes, direction_weight: w2 times the triangle's anisotropy
// (0 ignores targets). Derived again from Eq. 32-40 rather than copied from Eq. 41 as printed,
// whose direction terms have lost a factor of two in the denominator and a sign.
CrossEstimate optimal_cross(Vec2 x1, Vec2 x2, Vec2 x3, double theta1, double theta2, Vec2 gradient,
                            const double targets[3], double w1, double direction_weight);

}  // namespace crossblock
