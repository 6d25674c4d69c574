// The target metric of a domain (paper §4.1, design §6): sizes h1, h2 and the direction of h1 anywhere.
#pragma once
#include "geometry/domain.hpp"
#include "geometry/metric_layer.hpp"
#include "geometry/segment_index.hpp"

namespace crossblock {

struct MetricValue {
    double h1 = 0, h2 = 0;  // target sizes along angle and across it
    double angle = 0;       // direction of h1, radians, meaningful modulo pi
};

// Evaluates the domain's metric: the caller's callback if set, else the samples
// interpolated, else uniform and isotropic at the target size. Interpolation is Shepard's
// inverse-square-distance weighting of log h1, log h2 and of the doubled angle (so that
// directions a half-turn apart agree); it reproduces every sample at its own point.
// The domain's grades (issue 16) then bound both sizes: h1, h2 <= H + (G - 1) d, d the exact
// distance to the graded part, found through an index of its segments built here.
// Its layers (issue 16) are intersected last: each size a layer sets (LayerRule: H1 + (G - 1) d
// across the nearest wall, handed over to the isotropic size beyond d = T) is a metric of the
// isotropic size along the wall and that size across it (docs/geometry-format.md, Layers).
class Metric {
public:
    // size_override > 0 replaces the domain's target size (an option of cb_decompose).
    Metric(const Domain& domain, double size_override = 0);

    // Throws Failure(Status::stage) if the callback fails or returns sizes that are not > 0.
    MetricValue at(Vec2 p) const;
    // The isotropic size a triangulator should aim for: the smaller of h1 and h2.
    double size_at(Vec2 p) const;
    // The metric length of the straight piece pq, sqrt(t^T M t) at its middle times its
    // length (length / size when uniform): the one measure of targets, arc points and the
    // mesh contract.
    double length(Vec2 p, Vec2 q) const;
    bool uniform() const {
        return !domain_.metric_fn && domain_.metric.empty() && grades_.empty() && layers_.empty();
    }
    double uniform_size() const { return size_; }

    // The least of every grade at p (+inf without grades).
    double grade_size(Vec2 p) const;
    // The isotropic size at p: the least of the size and every grade. A layer's along-wall size.
    double isotropic_size(Vec2 p) const;

    // Layer k's sizes at p (issue 16), given the isotropic size there: visit(across, angle)
    // for each, angle the wall's direction (see LayerRule). Metric::at intersects them.
    std::size_t layer_count() const { return layers_.size(); }
    template <class Visit>
    void for_each_layer_size(std::size_t k, Vec2 p, double isotropic, Visit&& visit) const {
        layers_[k].for_each(p, isotropic, [this](Vec2 q) { return isotropic_size(q); }, visit);
    }

private:
    MetricValue unbounded_at(Vec2 p) const;  // callback, samples or uniform: before the grades

    struct GradeField {
        double h, growth;  // growth = rate - 1
        SegmentIndex part;
    };
    const Domain& domain_;
    double size_;
    std::pmr::vector<GradeField> grades_;
    std::pmr::vector<LayerRule> layers_;
};

}  // namespace crossblock
