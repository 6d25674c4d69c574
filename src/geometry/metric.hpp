// The target metric of a domain (paper §4.1, design §6): sizes h1, h2 and the direction of h1 anywhere.
#pragma once
#include "geometry/domain.hpp"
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
    bool uniform() const { return !domain_.metric_fn && domain_.metric.empty() && grades_.empty(); }
    double uniform_size() const { return size_; }

    // The least of every grade at p (+inf without grades).
    double grade_size(Vec2 p) const;

private:
    MetricValue unbounded_at(Vec2 p) const;  // callback, samples or uniform: before the grades

    struct GradeField {
        double h, growth;  // growth = rate - 1
        SegmentIndex part;
    };
    const Domain& domain_;
    double size_;
    std::pmr::vector<GradeField> grades_;
};

}  // namespace crossblock
