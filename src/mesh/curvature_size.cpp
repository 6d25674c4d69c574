// Curvature-limited sizes at the smooth points of loops (paper §4.5: "node spacing ... in proportion to the edge curvature").
#include "mesh/curvature_size.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/constants.hpp"

namespace crossblock {

namespace {


double length(Vec2 a) { return std::hypot(a.x, a.y); }

// The turning at b of the path a -> b -> c, in [0, pi].
double turning(Vec2 a, Vec2 b, Vec2 c) {
    Vec2 in = b - a, out = c - b;
    return std::fabs(std::atan2(cross(in, out), dot(in, out)));
}

}  // namespace

std::pmr::vector<double> curvature_sizes(const Domain& domain, double scale, std::pmr::memory_resource* memory) {
    std::size_t total = 0;
    for (const Loop& l : domain.loops) total += l.points.size();
    std::pmr::vector<double> sizes(total, std::numeric_limits<double>::infinity(), memory);
    std::pmr::vector<std::size_t> loop_start(domain.loops.size(), 0, memory);
    for (std::size_t l = 1; l < domain.loops.size(); ++l)
        loop_start[l] = loop_start[l - 1] + domain.loops[l - 1].points.size();
    // A Domain corner is a kink, not a sample of a curve.
    std::pmr::vector<uint8_t> corner(total, 0, memory);
    for (const Corner& c : domain.corners) corner[loop_start[std::size_t(c.loop)] + std::size_t(c.vertex)] = 1;

    for (std::size_t l = 0; l < domain.loops.size(); ++l) {
        const Vector<Vec2>& p = domain.loops[l].points;
        const std::size_t n = p.size();
        for (std::size_t i = 0; i < n; ++i) {
            const std::size_t at = loop_start[l] + i;
            if (corner[at]) continue;
            const Vec2 a = p[(i + n - 1) % n], b = p[i], c = p[(i + 1) % n];
            const double turn = turning(a, b, c);
            if (!(turn > 0)) continue;
            const double before = length(b - a), after = length(c - b);
            const double radius = 0.5 * (before + after) / turn;
            sizes[at] = scale * std::max(kCurvatureFraction * radius, std::min(before, after));
        }
    }
    return sizes;
}

}  // namespace crossblock
