// A bounding-volume hierarchy over segments: exact nearest distances, nearer child first, far boxes skipped.
#include "geometry/segment_index.hpp"

#include <algorithm>
#include <cmath>

namespace crossblock {

namespace {

constexpr int32_t kLeafSize = 4;

// Squared distance from p to the box (0 inside).
double box_distance2(Vec2 p, double x0, double y0, double x1, double y1) {
    const double dx = p.x < x0 ? x0 - p.x : p.x > x1 ? p.x - x1 : 0;
    const double dy = p.y < y0 ? y0 - p.y : p.y > y1 ? p.y - y1 : 0;
    return dx * dx + dy * dy;
}

}  // namespace

double nearest_parameter(Vec2 p, Vec2 a, Vec2 b) {
    const Vec2 ab = b - a, ap = p - a;
    const double l2 = dot(ab, ab);
    const double t = l2 > 0 ? dot(ap, ab) / l2 : 0;
    return t < 0 ? 0 : t > 1 ? 1 : t;
}

double point_segment_distance(Vec2 p, Vec2 a, Vec2 b) {
    const double t = nearest_parameter(p, a, b);
    const Vec2 ab = b - a;
    return std::hypot(p.x - (a.x + t * ab.x), p.y - (a.y + t * ab.y));
}

SegmentIndex::SegmentIndex(std::pmr::memory_resource* memory)
    : a_(memory), b_(memory), order_(memory), nodes_(memory) {}

void SegmentIndex::add(Vec2 a, Vec2 b) {
    a_.push_back(a);
    b_.push_back(b);
}

void SegmentIndex::build() {
    const int32_t n = int32_t(a_.size());
    order_.resize(std::size_t(n));
    for (int32_t s = 0; s < n; ++s) order_[std::size_t(s)] = s;
    nodes_.clear();
    nodes_.reserve(std::size_t(2 * (n / kLeafSize + 1)));
    if (n > 0) build_node(0, n);
}

int32_t SegmentIndex::build_node(int32_t first, int32_t count) {
    const int32_t at = int32_t(nodes_.size());
    Node node{HUGE_VAL, HUGE_VAL, -HUGE_VAL, -HUGE_VAL, first, count, -1};
    for (int32_t k = first; k < first + count; ++k) {
        const std::size_t s = std::size_t(order_[std::size_t(k)]);
        node.x0 = std::min({node.x0, a_[s].x, b_[s].x});
        node.y0 = std::min({node.y0, a_[s].y, b_[s].y});
        node.x1 = std::max({node.x1, a_[s].x, b_[s].x});
        node.y1 = std::max({node.y1, a_[s].y, b_[s].y});
    }
    nodes_.push_back(node);
    if (count <= kLeafSize) return at;
    // Halves by the segments' middles along the box's longer side; ties by index, so that
    // the tree, and the order segments are met in, is the same on every run.
    const bool along_x = node.x1 - node.x0 >= node.y1 - node.y0;
    auto middle = [&](int32_t s) {
        return along_x ? a_[std::size_t(s)].x + b_[std::size_t(s)].x : a_[std::size_t(s)].y + b_[std::size_t(s)].y;
    };
    auto begin = order_.begin() + first;
    const int32_t half = count / 2;
    std::nth_element(begin, begin + half, begin + count, [&](int32_t u, int32_t v) {
        const double mu = middle(u), mv = middle(v);
        return mu < mv || (mu == mv && u < v);
    });
    nodes_[std::size_t(at)].count = 0;
    build_node(first, half);
    const int32_t second = build_node(first + half, count - half);
    nodes_[std::size_t(at)].second = second;
    return at;
}

double SegmentIndex::distance(Vec2 p) const {
    double d = HUGE_VAL;
    nearest_segment(p, d);
    return d;
}

NearestOnSegments SegmentIndex::nearest(Vec2 p) const {
    NearestOnSegments out;
    out.segment = nearest_segment(p, out.distance);
    if (out.segment < 0) return out;
    const Vec2 a = a_[std::size_t(out.segment)], b = b_[std::size_t(out.segment)];
    const double t = nearest_parameter(p, a, b);
    out.tangent = b - a;
    out.point = {a.x + t * out.tangent.x, a.y + t * out.tangent.y};
    out.at_end = t == 0 || t == 1;
    return out;
}

int32_t SegmentIndex::nearest_segment(Vec2 p, double& distance) const {
    double best = HUGE_VAL, best2 = HUGE_VAL;
    int32_t found = -1;
    distance = best;
    if (nodes_.empty()) return found;
    // Depth at most log2(n / kLeafSize) + 1 since halves are split evenly: 64 is plenty.
    int32_t stack[64];
    double stack_d2[64];
    int32_t top = 0;
    stack[top] = 0;
    stack_d2[top++] = 0;
    while (top > 0) {
        --top;
        if (stack_d2[top] >= best2) continue;
        int32_t at = stack[top];
        for (;;) {
            const Node& node = nodes_[std::size_t(at)];
            if (node.count > 0) {
                for (int32_t k = node.first; k < node.first + node.count; ++k) {
                    const std::size_t s = std::size_t(order_[std::size_t(k)]);
                    const double d = point_segment_distance(p, a_[s], b_[s]);
                    if (d < best) best = d, best2 = d * d, found = int32_t(s);
                }
                break;
            }
            const int32_t u = at + 1, v = node.second;
            const Node &nu = nodes_[std::size_t(u)], &nv = nodes_[std::size_t(v)];
            const double du = box_distance2(p, nu.x0, nu.y0, nu.x1, nu.y1);
            const double dv = box_distance2(p, nv.x0, nv.y0, nv.x1, nv.y1);
            const int32_t near = du <= dv ? u : v, far = du <= dv ? v : u;
            const double near_d2 = std::min(du, dv), far_d2 = std::max(du, dv);
            if (far_d2 < best2) {
                stack[top] = far;
                stack_d2[top++] = far_d2;
            }
            if (near_d2 >= best2) break;
            at = near;
        }
    }
    distance = best;
    return found;
}

}  // namespace crossblock
