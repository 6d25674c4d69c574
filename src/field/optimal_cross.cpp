// Eq. 41 (paper App. A): setting dE/dtheta3 = 0 for the linear triangle, with E of Eq. 14.
#include "field/optimal_cross.hpp"

#include "field/angles.hpp"

namespace crossblock {

namespace {

// Gradient of the barycentric coordinate of the node opposite edge p -> q (counter-clockwise
// triangle): the edge's left normal over twice the area.
Vec2 barycentric_gradient(Vec2 p, Vec2 q, double twice_area) {
    return Vec2{-(q.y - p.y) / twice_area, (q.x - p.x) / twice_area};
}

}  // namespace

CrossEstimate optimal_cross(Vec2 x1, Vec2 x2, Vec2 x3, double theta1, double theta2, Vec2 gradient,
                            const double targets[3], double w1, double direction_weight) {
    const double twice_area = cross(x2 - x1, x3 - x1);
    const double area = 0.5 * twice_area;
    const Vec2 g1 = barycentric_gradient(x2, x3, twice_area);
    const Vec2 g2 = barycentric_gradient(x3, x1, twice_area);
    const Vec2 g3 = barycentric_gradient(x1, x2, twice_area);

    // E_smoo + w1 E_grad: (1 + 2 w1) A (sum_j (gL_j . gL_3) theta_j) - 2 w1 A (gL_3 . g) = 0
    // (Eq. 34 and 36, using sum_j gL_j = 0).
    const double smooth = (1 + 2 * w1) * area;
    double numerator = -smooth * (dot(g1, g3) * theta1 + dot(g2, g3) * theta2) + 2 * w1 * area * dot(g3, gradient);
    double denominator = smooth * dot(g3, g3);
    if (direction_weight > 0) {
        // Eq. 40: w2 (theta1 + theta2 + 2 theta3 - tbar1 - tbar2 - 2 tbar3) / 6, each target
        // taken as the representative nearest the estimate without it.
        double estimate = numerator / denominator;
        double t1 = nearest_representative(targets[0], estimate);
        double t2 = nearest_representative(targets[1], estimate);
        double t3 = nearest_representative(targets[2], estimate);
        numerator += direction_weight / 6 * (t1 + t2 + 2 * t3 - theta1 - theta2);
        denominator += direction_weight / 3;
    }
    return CrossEstimate{numerator / denominator, denominator};
}

}  // namespace crossblock
