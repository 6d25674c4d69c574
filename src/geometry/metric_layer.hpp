// A boundary layer's part of the metric (issue 16): the sizes across a wall and their directions at a point.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory_resource>
#include <vector>

#include "core/constants.hpp"
#include "geometry/domain.hpp"
#include "geometry/segment_index.hpp"

namespace crossblock {

// The least growth of a layer's handover to the isotropic size: the rate 1.2 at which the
// triangulation relaxes its own size limits (kSizeGrading), so that a layer of rate 1 ends.
constexpr double kHandoverGrowth = 0.2;

// One layer on one loop. At a point p each wall segment s within reach sets a size across it,
// a(d_s) with d_s the distance from p to s: h1 + (g - 1) d for d < T, then linear from
// h1 + (g - 1) T to the isotropic size at p over the handover width w (below), nothing beyond.
// Which segments set one, and in which direction (docs/geometry-format.md, Layers):
// - s whose nearest point to p is inside it: across s (p is in s's strip);
// - s whose nearest point is an end where the wall goes on past it: across s still. A wall goes
//   on past a vertex where the domain is convex (its interior angle below pi), and past a
//   corner where it is reflex by a quarter turn or more (interior angle >= 5 pi / 4, n_c >= 3:
//   the cross keeps its direction round such a corner, so the layers of its two sides cross
//   there, as in an H-type grid);
// - a vertex where the domain is reflex by less (a smooth wall, n_c = 2), when p is nearest to
//   it on both its segments (in its fan): across the direction from the vertex, which turns
//   with p, as the cross turns with the wall.
// Each size enters and leaves continuously (it equals the isotropic size at the reach), and the
// directions agree where the cases meet, so the metric built from them is continuous.
// w = max(T, (isotropic size at the segment's nearest point - h1 - (g - 1) T) / max(g - 1, 0.2)):
// a stack growing at the layer's rate (at least 1.2) from the layer's last size to the wall's.
class LayerRule {
public:
    // size_bound: no less than the isotropic size anywhere on the loop.
    LayerRule(const Layer& layer, const Loop& loop, double size_bound, std::pmr::memory_resource* memory);

    double h1() const { return h1_; }
    // How far from the wall the layer can act at all (its sizes reach size_bound by then).
    double reach() const { return reach_; }

    // Calls visit(across, angle) for each size the layer sets at p, angle the wall's direction
    // (radians, modulo pi; across is perpendicular to it); isotropic is the isotropic size at p,
    // isotropic_at(q) gives it at a wall point q (asked only beyond the thickness).
    template <class IsotropicAt, class Visit>
    void for_each(Vec2 p, double isotropic, IsotropicAt&& isotropic_at, Visit&& visit) const;

private:
    double across(double d, double isotropic, double wall_isotropic) const;

    double h1_, growth_, thickness_, handover_growth_, reach_;
    SegmentIndex wall_;
    int32_t segments_;
    std::pmr::vector<uint8_t> goes_on_;  // per segment: bit 0 its first end, bit 1 its second, where the wall goes on past it
};

inline double LayerRule::across(double d, double isotropic, double wall_isotropic) const {
    if (d < thickness_) return h1_ + growth_ * d;
    const double last = h1_ + growth_ * thickness_;
    const double width = std::max(thickness_, (wall_isotropic - last) / handover_growth_);
    if (d >= thickness_ + width) return HUGE_VAL;
    return last + (d - thickness_) / width * (isotropic - last);
}

template <class IsotropicAt, class Visit>
void LayerRule::for_each(Vec2 p, double isotropic, IsotropicAt&& isotropic_at, Visit&& visit) const {
    if (!(h1_ < isotropic)) return;  // the layer's sizes only grow from h1
    wall_.for_each_within(p, reach_, [&](int32_t s, double t, double d) {
        const Vec2 a = wall_.first_end(s), b = wall_.second_end(s);
        Vec2 along = b - a;
        if (t == 0 && !(goes_on_[std::size_t(s)] & 1)) return;  // a fan: the segment before has it
        if (t == 1 && !(goes_on_[std::size_t(s)] & 2)) {
            // A smooth reflex second end: its fan, if p is nearest to it on the next segment too.
            const int32_t next = s + 1 == segments_ ? 0 : s + 1;
            const Vec2 c = wall_.second_end(next);
            if ((p.x - b.x) * (c.x - b.x) + (p.y - b.y) * (c.y - b.y) > 0) return;
            if (d > 0) along = Vec2{-(p.y - b.y), p.x - b.x};
        }
        const Vec2 q = t == 0 ? a : t == 1 ? b : Vec2{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
        const double size = across(d, isotropic, d < thickness_ ? isotropic : isotropic_at(q));
        if (!(size < isotropic)) return;
        double angle = std::atan2(along.y, along.x);
        if (angle > 0.5 * kPi) angle -= kPi;
        if (angle <= -0.5 * kPi) angle += kPi;
        visit(size, angle);
    });
}

}  // namespace crossblock
