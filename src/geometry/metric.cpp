// The target metric: callback, interpolated samples, or uniform size (paper §4.1, design §6).
#include "geometry/metric.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/constants.hpp"
#include "geometry/metric_intersection.hpp"

namespace crossblock {

Metric::Metric(const Domain& domain, double size_override)
    : domain_(domain), size_(size_override > 0 ? size_override : domain.target_size),
      grades_(domain.loops.get_allocator().resource()), layers_(domain.loops.get_allocator().resource()) {
    std::pmr::memory_resource* memory = domain.loops.get_allocator().resource();
    grades_.reserve(domain.grades.size());
    for (const Grade& g : domain.grades) {
        if (g.part < 0) continue;  // unresolved: validation refuses it before any metric is built
        grades_.push_back({g.h, g.rate - 1, SegmentIndex(memory)});
        SegmentIndex& index = grades_.back().part;
        if (g.feature) {
            const Vector<Vec2>& v = domain.features[std::size_t(g.part)].points;
            for (std::size_t i = 0; i + 1 < v.size(); ++i) index.add(v[i], v[i + 1]);
        } else {
            const Vector<Vec2>& v = domain.loops[std::size_t(g.part)].points;
            for (std::size_t i = 0; i < v.size(); ++i) index.add(v[i], v[(i + 1) % v.size()]);
        }
        index.build();
    }
    layers_.reserve(domain.layers.size());
    double growth = 0;
    for (const GradeField& g : grades_) growth = std::max(growth, g.growth);
    for (const Layer& l : domain.layers) {
        if (l.loop < 0) continue;  // unresolved: as a grade
        // The most the isotropic size can be on the wall, which bounds how far the layer reaches:
        // the most at its vertices, plus what the grades can grow over half its longest segment.
        const Vector<Vec2>& v = domain.loops[std::size_t(l.loop)].points;
        double most = 0, longest = 0;
        for (std::size_t i = 0; i < v.size(); ++i) {
            most = std::max(most, isotropic_size(v[i]));
            const Vec2 e = v[(i + 1) % v.size()] - v[i];
            longest = std::max(longest, std::hypot(e.x, e.y));
        }
        layers_.emplace_back(l, domain.loops[std::size_t(l.loop)], std::min(size_, most + growth * 0.5 * longest), memory);
    }
}

double Metric::grade_size(Vec2 p) const {
    double h = HUGE_VAL;
    for (const GradeField& g : grades_) {
        // A grade cannot go below its wall size, so a far index need not be asked.
        if (g.h >= h) continue;
        h = std::min(h, g.h + g.growth * g.part.distance(p));
    }
    return h;
}

double Metric::isotropic_size(Vec2 p) const { return std::min(size_, grade_size(p)); }

MetricValue Metric::at(Vec2 p) const {
    MetricValue m = unbounded_at(p);
    if (grades_.empty() && layers_.empty()) return m;
    // An isotropic bound on an anisotropic metric keeps the smaller size in each direction.
    const double h = grade_size(p);
    m.h1 = std::min(m.h1, h);
    m.h2 = std::min(m.h2, h);
    if (layers_.empty()) return m;
    const double isotropic = std::min(size_, h);
    for (std::size_t k = 0; k < layers_.size(); ++k)
        for_each_layer_size(k, p, isotropic, [&](double across, double angle) {
            if (m.h1 == m.h2) {
                // Isotropic so far: the smaller size along and across the wall, exactly.
                m = MetricValue{std::min(m.h1, isotropic), std::min(m.h1, across), angle};
            } else {
                m = intersect(m, MetricValue{isotropic, across, angle});
            }
        });
    return m;
}

MetricValue Metric::unbounded_at(Vec2 p) const {
    MetricValue m;
    if (domain_.metric_fn) {
        double h1 = 0, h2 = 0, angle_deg = 0;
        int32_t rc = domain_.metric_fn(domain_.metric_user, p.x, p.y, 0.0, &h1, &h2, &angle_deg);
        if (rc != 0 || !(h1 > 0) || !(h2 > 0) || !std::isfinite(h1) || !std::isfinite(h2) ||
            !std::isfinite(angle_deg)) {
            char message[160];
            std::snprintf(message, sizeof message,
                          "metric callback failed at (%g, %g): returned %d, h1 %g, h2 %g",
                          p.x, p.y, int(rc), h1, h2);
            throw Failure(Status::stage, {}, message);
        }
        m.h1 = h1;
        m.h2 = h2;
        m.angle = angle_deg * kPi / 180;
        return m;
    }
    if (domain_.metric.empty()) {
        m.h1 = m.h2 = size_;
        return m;
    }
    double weight_sum = 0, log_h1 = 0, log_h2 = 0, c = 0, s = 0;
    for (const MetricSample& sample : domain_.metric) {
        Vec2 d = p - sample.at;
        double r2 = dot(d, d);
        double a = 2 * sample.angle_deg * kPi / 180;
        if (r2 == 0) {  // at a sample: its own value, exactly
            m.h1 = sample.h1;
            m.h2 = sample.h2;
            m.angle = sample.angle_deg * kPi / 180;
            return m;
        }
        double w = 1 / r2;
        weight_sum += w;
        log_h1 += w * std::log(sample.h1);
        log_h2 += w * std::log(sample.h2);
        c += w * std::cos(a);
        s += w * std::sin(a);
    }
    m.h1 = std::exp(log_h1 / weight_sum);
    m.h2 = std::exp(log_h2 / weight_sum);
    m.angle = 0.5 * std::atan2(s, c);
    return m;
}

double Metric::size_at(Vec2 p) const {
    if (uniform()) return size_;
    MetricValue m = at(p);
    return m.h1 < m.h2 ? m.h1 : m.h2;
}

double Metric::length(Vec2 p, Vec2 q) const {
    const Vec2 d = q - p;
    const double plain = std::sqrt(d.x * d.x + d.y * d.y);
    if (plain == 0) return 0;
    if (uniform()) return plain / size_;
    // The sizes along and across the metric's axes at the piece's middle.
    const MetricValue m = at({0.5 * (p.x + q.x), 0.5 * (p.y + q.y)});
    const double phi = std::atan2(d.y, d.x) - m.angle;
    const double c = std::cos(phi) / m.h1, s = std::sin(phi) / m.h2;
    return plain * std::sqrt(c * c + s * s);
}

}  // namespace crossblock
