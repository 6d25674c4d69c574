// A boundary layer's wall, indexed, with whether it goes on past each of its vertices (issue 16).
#include "geometry/metric_layer.hpp"

#include <algorithm>
#include <cmath>

namespace crossblock {

LayerRule::LayerRule(const Layer& layer, const Loop& loop, double size_bound, std::pmr::memory_resource* memory)
    : h1_(layer.h1), growth_(layer.rate - 1), thickness_(layer.thickness),
      handover_growth_(std::max(layer.rate - 1, kHandoverGrowth)), wall_(memory), segments_(0), goes_on_(memory) {
    const double last = h1_ + growth_ * thickness_;
    reach_ = thickness_ + std::max(thickness_, (size_bound - last) / handover_growth_);
    const Vector<Vec2>& v = loop.points;
    const std::size_t n = v.size();
    segments_ = int32_t(n);
    goes_on_.assign(n, 0);
    // Validated loops keep the domain on their left (the outer loop anticlockwise, holes
    // clockwise): the turn at a vertex, left positive, is pi minus the domain's interior angle.
    auto goes_on = [&](std::size_t i) {
        const Vec2 a = v[(i + n - 1) % n], b = v[i], c = v[(i + 1) % n];
        const Vec2 in = b - a, out = c - b;
        const double turn = std::atan2(cross(in, out), dot(in, out));
        return turn > 0 || turn <= -0.25 * kPi;
    };
    for (std::size_t i = 0; i < n; ++i) {
        wall_.add(v[i], v[(i + 1) % n]);
        goes_on_[i] = uint8_t((goes_on(i) ? 1 : 0) | (goes_on((i + 1) % n) ? 2 : 0));
    }
    wall_.build();
}

}  // namespace crossblock
