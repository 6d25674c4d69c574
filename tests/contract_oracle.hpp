// Test helper: the mesh contract of design §10 recomputed from its definition (not from quad/mesh_contract.cpp), and compared with what the library reports.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "geometry/domain.hpp"
#include "geometry/metric.hpp"
#include "quad/quad_mesh.hpp"

namespace cbtest {

using crossblock::Vec2;

namespace oracle {

inline double distance(Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

// Where on the input a point lies: (curve, point index) of an input vertex it coincides with,
// or (curve, -1 - segment) of a segment it lies on; (-1, 0) when it is on no input.
struct OnInput {
    int32_t curve = -1, at = 0;
};

inline OnInput on_input(const crossblock::Domain& d, Vec2 p, double tolerance) {
    OnInput best;
    double nearest = tolerance;
    const int32_t loops = int32_t(d.loops.size()), curves = loops + int32_t(d.features.size());
    for (int32_t c = 0; c < curves; ++c) {
        const auto& pts = c < loops ? d.loops[std::size_t(c)].points : d.features[std::size_t(c - loops)].points;
        const std::size_t n = pts.size(), pieces = c < loops ? n : n - 1;
        for (std::size_t i = 0; i < n; ++i)
            if (distance(p, pts[i]) <= tolerance) return {c, int32_t(i)};
        for (std::size_t i = 0; i < pieces; ++i) {
            const Vec2 a = pts[i], b = pts[(i + 1) % n];
            const double len2 = (b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y);
            double t = len2 > 0 ? ((p.x - a.x) * (b.x - a.x) + (p.y - a.y) * (b.y - a.y)) / len2 : 0;
            t = std::clamp(t, 0.0, 1.0);
            const double dist = distance(p, {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
            if (dist <= nearest) nearest = dist, best = {c, -1 - int32_t(i)};
        }
    }
    return best;
}

// Two vertices the input puts closer than the limit: both on the input, on pieces of it (an
// input point, or a segment) that do not meet, whatever their curves: two input vertices, the
// two sides of a gap. A feature that leaves a loop's vertex or side meets it there.
inline bool input_short(const crossblock::Domain& d, Vec2 p, Vec2 q, double tolerance) {
    const OnInput a = on_input(d, p, tolerance), b = on_input(d, q, tolerance);
    if (a.curve < 0 || b.curve < 0) return false;
    const int32_t loops = int32_t(d.loops.size());
    // A piece as a segment (a point is a segment of no length).
    auto piece = [&](const OnInput& o) {
        const auto& pts = o.curve < loops ? d.loops[std::size_t(o.curve)].points
                                          : d.features[std::size_t(o.curve - loops)].points;
        if (o.at >= 0) return std::pair<Vec2, Vec2>{pts[std::size_t(o.at)], pts[std::size_t(o.at)]};
        const std::size_t i = std::size_t(-1 - o.at);
        return std::pair<Vec2, Vec2>{pts[i], pts[(i + 1) % pts.size()]};
    };
    auto point_segment = [](Vec2 x, Vec2 s0, Vec2 s1) {
        const double len2 = (s1.x - s0.x) * (s1.x - s0.x) + (s1.y - s0.y) * (s1.y - s0.y);
        double t = len2 > 0 ? ((x.x - s0.x) * (s1.x - s0.x) + (x.y - s0.y) * (s1.y - s0.y)) / len2 : 0;
        t = std::clamp(t, 0.0, 1.0);
        return distance(x, {s0.x + t * (s1.x - s0.x), s0.y + t * (s1.y - s0.y)});
    };
    const auto [a0, a1] = piece(a);
    const auto [b0, b1] = piece(b);
    // Input pieces do not cross (validation), so they meet only where an end of one is on the other.
    const double gap = std::min({point_segment(a0, b0, b1), point_segment(a1, b0, b1), point_segment(b0, a0, a1),
                                 point_segment(b1, a0, a1)});
    return gap > tolerance;
}

// The sharpest input wedge at p: the least angle between the input directions that leave it,
// along the segments of an input vertex there, or both ways along a segment p is inside (a
// feature's end on a loop's side); 2 pi when there are fewer than two.
inline double sharpest_wedge(const crossblock::Domain& d, Vec2 p, double tolerance) {
    std::vector<double> angles;
    const int32_t loops = int32_t(d.loops.size()), curves = loops + int32_t(d.features.size());
    for (int32_t c = 0; c < curves; ++c) {
        const auto& pts = c < loops ? d.loops[std::size_t(c)].points : d.features[std::size_t(c - loops)].points;
        const std::size_t n = pts.size();
        for (std::size_t i = 0; i < n; ++i) {
            const Vec2 a = pts[i], b = pts[(i + 1) % n];
            const bool segment = c < loops || i + 1 < n;
            if (distance(p, a) <= tolerance) {
                if (segment) angles.push_back(std::atan2(b.y - p.y, b.x - p.x));
                if (c < loops || i > 0) angles.push_back(std::atan2(pts[(i + n - 1) % n].y - p.y, pts[(i + n - 1) % n].x - p.x));
            } else if (segment && distance(p, b) > tolerance) {
                // p inside the segment (a feature's end on a loop's side): both ways along it
                const Vec2 d = b - a;
                const double t = std::clamp(((p.x - a.x) * d.x + (p.y - a.y) * d.y) / (d.x * d.x + d.y * d.y), 0.0, 1.0);
                if (distance(p, Vec2{a.x + t * d.x, a.y + t * d.y}) > tolerance) continue;
                angles.push_back(std::atan2(a.y - p.y, a.x - p.x));
                angles.push_back(std::atan2(b.y - p.y, b.x - p.x));
            }
        }
    }
    if (angles.size() < 2) return 2 * 3.14159265358979323846;
    std::sort(angles.begin(), angles.end());
    double least = angles.front() + 2 * 3.14159265358979323846 - angles.back();
    for (std::size_t i = 1; i < angles.size(); ++i) least = std::min(least, angles[i] - angles[i - 1]);
    return least;
}

}  // namespace oracle

// The contract's breaches found afresh (empty when the mesh keeps it), and the library's
// figures checked against the definitions: the area ratio and edge percentiles recomputed.
inline std::string contract_problems(const crossblock::QuadMesh& m, const crossblock::Domain& d, const crossblock::Metric& metric) {
    using oracle::distance;
    std::ostringstream out;
    int32_t notes = 0;
    auto note = [&](const std::string& s) {
        if (notes++ < 6) out << s << "; ";
    };
    double scale = d.target_size;
    for (const auto& l : d.loops)
        for (Vec2 p : l.points) scale = std::max({scale, std::fabs(p.x), std::fabs(p.y)});
    const double on = 1e-9 * scale;
    const int32_t nq = m.quad_count();
    auto at = [&](int32_t q, int32_t k) { return m.vertices[std::size_t(m.quads[std::size_t(4 * q + (k + 4) % 4)])]; };
    // Edges once each, with their quads.
    std::map<std::pair<int32_t, int32_t>, std::vector<int32_t>> edges;
    for (int32_t q = 0; q < nq; ++q)
        for (int32_t k = 0; k < 4; ++k) {
            const int32_t a = m.quads[std::size_t(4 * q + k)], b = m.quads[std::size_t(4 * q + (k + 1) % 4)];
            edges[{std::min(a, b), std::max(a, b)}].push_back(q);
        }
    std::vector<double> lengths;
    double shortest = HUGE_VAL;
    for (const auto& [e, quads] : edges) {
        const Vec2 p = m.vertices[std::size_t(e.first)], q = m.vertices[std::size_t(e.second)];
        const double l = metric.length(p, q);
        lengths.push_back(l);
        if (l < 0.05 && !oracle::input_short(d, p, q, on)) {
            std::ostringstream why;
            why << "edge of metric length " << l << " at (" << p.x << ", " << p.y << ")";
            note(why.str());
        }
        if (!(l < 0.05 && oracle::input_short(d, p, q, on))) shortest = std::min(shortest, l);
    }
    // Scaled Jacobians: 0.3, or the sine of a sharper input wedge at the corner.
    for (int32_t q = 0; q < nq; ++q)
        for (int32_t k = 0; k < 4; ++k) {
            const Vec2 p = at(q, k), a = at(q, k + 1), b = at(q, k - 1);
            const double la = distance(a, p), lb = distance(b, p);
            const double sj = la > 0 && lb > 0 ? ((a.x - p.x) * (b.y - p.y) - (a.y - p.y) * (b.x - p.x)) / (la * lb) : 0;
            if (sj >= 0.3) continue;
            const double wedge = oracle::sharpest_wedge(d, p, on);
            if (wedge < 17.5 * 3.14159265358979323846 / 180 && sj >= std::sin(wedge) * (1 - 1e-6) && sj > 0) continue;
            std::ostringstream why;
            why << "corner of scaled Jacobian " << sj << " at (" << p.x << ", " << p.y << ")";
            note(why.str());
        }
    // Areas over the target cell, across every interior edge.
    std::vector<double> relative(std::size_t(nq), 0);
    for (int32_t q = 0; q < nq; ++q) {
        double area2 = 0;
        Vec2 c{0, 0};
        const Vec2 o = at(q, 0);
        for (int32_t k = 0; k < 4; ++k) {
            area2 += (at(q, k).x - o.x) * (at(q, k + 1).y - o.y) - (at(q, k + 1).x - o.x) * (at(q, k).y - o.y);
            c = {c.x + 0.25 * at(q, k).x, c.y + 0.25 * at(q, k).y};
        }
        const crossblock::MetricValue v = metric.at(c);
        relative[std::size_t(q)] = area2 / 2 / (v.h1 * v.h2);
    }
    double worst_ratio = 1;
    for (const auto& [e, quads] : edges) {
        if (quads.size() != 2) continue;
        const double a = relative[std::size_t(quads[0])], b = relative[std::size_t(quads[1])];
        worst_ratio = std::max(worst_ratio, a > 0 && b > 0 ? std::max(a / b, b / a) : HUGE_VAL);
    }
    if (worst_ratio > 10) note("neighbouring areas differ " + std::to_string(worst_ratio) + " times");
    // The library's figures, against these.
    const crossblock::MeshFigures& f = m.figures;
    if (!(std::fabs(f.max_neighbour_area_ratio - worst_ratio) <= 1e-9 * worst_ratio))
        note("max_neighbour_area_ratio " + std::to_string(f.max_neighbour_area_ratio) + ", recomputed " + std::to_string(worst_ratio));
    if (!(f.min_edge_metric_length >= shortest * (1 - 1e-12)) && shortest >= 0.05)
        note("min_edge_metric_length " + std::to_string(f.min_edge_metric_length) + " below the shortest edge " + std::to_string(shortest));
    if (!lengths.empty()) {
        std::sort(lengths.begin(), lengths.end());
        const double median = lengths[(lengths.size() - 1) / 2], next = lengths[lengths.size() / 2];
        if (f.edge_length_p50 < median - 1e-12 || f.edge_length_p50 > next + 1e-12)
            note("edge_length_p50 " + std::to_string(f.edge_length_p50) + " is not the median " + std::to_string(median));
        const auto near = std::count_if(lengths.begin(), lengths.end(),
                                        [](double l) { return l >= std::sqrt(0.5) && l <= std::sqrt(2.0); });
        if (std::fabs(f.edge_share_near_target - double(near) / double(lengths.size())) > 1e-12) note("edge_share_near_target differs");
    }
    return out.str();
}

}  // namespace cbtest
