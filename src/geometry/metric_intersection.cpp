// The intersection of two metrics by simultaneous reduction (issue 16; Alauzet's metric intersection).
#include "geometry/metric_intersection.hpp"

#include <algorithm>
#include <cmath>

#include "core/constants.hpp"

namespace crossblock {

namespace {

// An orthonormal eigen-decomposition of a symmetric 2 x 2 tensor: values l1 >= l2, l1's vector at angle.
struct Eigen {
    double l1, l2, angle;
};

Eigen eigen(const MetricTensor& t) {
    const double mean = 0.5 * (t.xx + t.yy), half = 0.5 * (t.xx - t.yy);
    const double r = std::hypot(half, t.xy);
    return {mean + r, mean - r, 0.5 * std::atan2(t.xy, half)};
}

// R diag(l1, l2) R^T with R the rotation by angle.
MetricTensor compose(double l1, double l2, double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    return {l1 * c * c + l2 * s * s, (l1 - l2) * c * s, l1 * s * s + l2 * c * c};
}

MetricTensor product(const MetricTensor& a, const MetricTensor& b, const MetricTensor& c) {
    // a b c, all symmetric, with a == c as used here: the product is symmetric too.
    const double bxx = b.xx * c.xx + b.xy * c.xy, bxy = b.xx * c.xy + b.xy * c.yy;
    const double byx = b.xy * c.xx + b.yy * c.xy, byy = b.xy * c.xy + b.yy * c.yy;
    return {a.xx * bxx + a.xy * byx, 0.5 * (a.xx * bxy + a.xy * byy + a.xy * bxx + a.yy * byx),
            a.xy * bxy + a.yy * byy};
}

}  // namespace

MetricTensor tensor_of(const MetricValue& m) {
    return compose(1 / (m.h1 * m.h1), 1 / (m.h2 * m.h2), m.angle);
}

MetricValue value_of(const MetricTensor& t) {
    const Eigen e = eigen(t);
    MetricValue m;
    m.h1 = 1 / std::sqrt(std::max(e.l2, 0.0));  // the smaller eigenvalue: the larger size
    m.h2 = 1 / std::sqrt(e.l1);
    double angle = e.angle + 0.5 * kPi;  // the smaller eigenvalue's vector
    if (angle > 0.5 * kPi) angle -= kPi;
    m.angle = angle;
    return m;
}

MetricValue intersect(const MetricValue& a, const MetricValue& b) {
    // In a's unit frame (A^-1/2 B A^-1/2, a's ball a circle) b is diagonalised by a rotation;
    // there the intersection keeps the larger of 1 and each of b's eigenvalues.
    const MetricTensor root = compose(1 / a.h1, 1 / a.h2, a.angle), inverse_root = compose(a.h1, a.h2, a.angle);
    const Eigen c = eigen(product(inverse_root, tensor_of(b), inverse_root));
    return value_of(product(root, compose(std::max(1.0, c.l1), std::max(1.0, c.l2), c.angle), root));
}

}  // namespace crossblock
