// Exact nearest-point distances to a set of segments (issue 16's grades), through a bounding-volume hierarchy.
#pragma once
#include <cmath>
#include <cstdint>
#include <memory_resource>
#include <vector>

#include "core/vec2.hpp"

namespace crossblock {

// The distance from p to the nearest point of segment ab (a point when a == b).
double point_segment_distance(Vec2 p, Vec2 a, Vec2 b);

// Where on the indexed segments p is nearest (issue 16's layers need the wall's direction there).
struct NearestOnSegments {
    double distance = HUGE_VAL;  // the same number as SegmentIndex::distance
    Vec2 point{0, 0};            // the nearest point
    Vec2 tangent{0, 0};          // its segment, b - a, as added
    bool at_end = false;         // the nearest point is an end of its segment (a vertex)
    int32_t segment = -1;        // in the order added; -1 when empty
};

// Built once from its segments, then queried: the least distance from a point to any of them,
// the same number brute force gives (the same formula on the same segments). The segments are
// split in halves by their middles along the longer side of their box, recursively, each node
// keeping the box of its segments; a query descends the nearer child first and skips a node
// whose box is no closer than the best distance found, so it looks at O(log n) nodes on the
// curves grades name, wherever the point is (a grid of buckets would search ever more empty
// cells far from a fine loop).
class SegmentIndex {
public:
    explicit SegmentIndex(std::pmr::memory_resource* memory);
    void add(Vec2 a, Vec2 b);  // before build()
    void build();
    bool empty() const { return a_.empty(); }
    double distance(Vec2 p) const;  // +inf when empty
    // The nearest point itself; of segments equally near, the one the search meets first
    // (the same on every run).
    NearestOnSegments nearest(Vec2 p) const;
    // Calls visit(segment, t, distance) for every segment nearer p than r (t in [0, 1] the
    // parameter of its nearest point from its first end), in the tree's order: the same on every run.
    template <class Visit>
    void for_each_within(Vec2 p, double r, Visit&& visit) const;
    Vec2 first_end(int32_t segment) const { return a_[std::size_t(segment)]; }
    Vec2 second_end(int32_t segment) const { return b_[std::size_t(segment)]; }

private:
    struct Node {
        double x0, y0, x1, y1;  // the box of its segments
        int32_t first, count;   // a leaf: order_[first .. first + count); else count 0
        int32_t second;         // not a leaf: the second child (the first follows the node)
    };
    int32_t build_node(int32_t first, int32_t count);
    // The least-distance segment, by the search of distance(): -1 when empty.
    int32_t nearest_segment(Vec2 p, double& distance) const;

    std::pmr::vector<Vec2> a_, b_;
    std::pmr::vector<int32_t> order_;  // segment indices, each leaf's together
    std::pmr::vector<Node> nodes_;
};

// The parameter of p's nearest point on ab, in [0, 1] (0 when a == b).
double nearest_parameter(Vec2 p, Vec2 a, Vec2 b);

template <class Visit>
void SegmentIndex::for_each_within(Vec2 p, double r, Visit&& visit) const {
    if (nodes_.empty() || !(r > 0)) return;
    const double r2 = r * r;
    int32_t stack[64];
    int32_t top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& node = nodes_[std::size_t(stack[--top])];
        const double dx = p.x < node.x0 ? node.x0 - p.x : p.x > node.x1 ? p.x - node.x1 : 0;
        const double dy = p.y < node.y0 ? node.y0 - p.y : p.y > node.y1 ? p.y - node.y1 : 0;
        if (dx * dx + dy * dy >= r2) continue;
        if (node.count > 0) {
            for (int32_t k = node.first; k < node.first + node.count; ++k) {
                const int32_t s = order_[std::size_t(k)];
                const Vec2 a = a_[std::size_t(s)], b = b_[std::size_t(s)];
                const double t = nearest_parameter(p, a, b);
                const double d = std::hypot(p.x - (a.x + t * (b.x - a.x)), p.y - (a.y + t * (b.y - a.y)));
                if (d < r) visit(s, t, d);
            }
            continue;
        }
        // The first child follows its parent; the second is pushed first so the first is met first.
        stack[top++] = node.second;
        stack[top++] = int32_t(&node - nodes_.data()) + 1;
    }
}

}  // namespace crossblock
