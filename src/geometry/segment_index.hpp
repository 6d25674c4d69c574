// Exact nearest-point distances to a set of segments (issue 16's grades), through a bounding-volume hierarchy.
#pragma once
#include <cstdint>
#include <memory_resource>
#include <vector>

#include "core/vec2.hpp"

namespace crossblock {

// The distance from p to the nearest point of segment ab (a point when a == b).
double point_segment_distance(Vec2 p, Vec2 a, Vec2 b);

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

private:
    struct Node {
        double x0, y0, x1, y1;  // the box of its segments
        int32_t first, count;   // a leaf: order_[first .. first + count); else count 0
        int32_t second;         // not a leaf: the second child (the first follows the node)
    };
    int32_t build_node(int32_t first, int32_t count);

    std::pmr::vector<Vec2> a_, b_;
    std::pmr::vector<int32_t> order_;  // segment indices, each leaf's together
    std::pmr::vector<Node> nodes_;
};

}  // namespace crossblock
