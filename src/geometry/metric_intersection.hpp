// The intersection of two metrics (issue 16: samples, grades and layers together), by simultaneous reduction.
#pragma once
#include "geometry/metric.hpp"

namespace crossblock {

// A metric as its symmetric tensor M = R diag(1/h1^2, 1/h2^2) R^T: [[xx, xy], [xy, yy]].
struct MetricTensor {
    double xx = 0, xy = 0, yy = 0;
};

MetricTensor tensor_of(const MetricValue& m);
// h1 >= h2 (the larger size first) along angle in (-pi/2, pi/2].
MetricValue value_of(const MetricTensor& t);

// The largest metric whose unit ball lies in both unit balls: in the basis that makes both
// diagonal, the larger eigenvalue of each. So in each direction its size is at most both,
// and where one metric is isotropic the result keeps the smaller size along the other's axes.
MetricValue intersect(const MetricValue& a, const MetricValue& b);

}  // namespace crossblock
