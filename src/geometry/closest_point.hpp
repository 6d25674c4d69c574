// Closest points on a reference surface and on its curves (design §9): a bounding-volume
// hierarchy over the input triangles, and one over each loop's or feature's segments, so that
// a point the remesher creates lands on the input surface, or on the curve it belongs to.
//
// Both trees are built once in the given memory (median split on the longest axis, ties by
// index: deterministic) and then only read. A query takes an optional hint, a primitive
// expected near (the previous answer for a point that moved a little): it only bounds the
// search at the start, the answer is the true closest point either way.
#pragma once
#include <cstdint>
#include <memory_resource>

#include "core/vec3.hpp"
#include "geometry/domain.hpp"
#include "geometry/surface.hpp"

namespace crossblock {

// An axis-aligned hierarchy over primitives given by their boxes; a node is a leaf of at most
// kLeafSize primitives or two children.
class BoxTree {
public:
    static constexpr int32_t kLeafSize = 4;
    struct Node {
        Vec3 lo, hi;
        int32_t first = 0;  // leaf: its primitives order[first .. first + count); inner: right child
        int32_t count = 0;  // 0 for an inner node, whose left child is the next node
    };

    explicit BoxTree(std::pmr::memory_resource* m) : nodes_(m), order_(m) {}

    // Adds a tree over primitives [first, last) of the boxes (lo[i], hi[i]) and returns its
    // root; order() lists the primitives of each leaf.
    int32_t build(const Vector<Vec3>& lo, const Vector<Vec3>& hi, int32_t first, int32_t last,
                  std::pmr::memory_resource* scratch);

    const Vector<Node>& nodes() const { return nodes_; }
    const Vector<int32_t>& order() const { return order_; }

    // Visits the leaves' primitives nearest first while their box can hold something closer
    // than best2, the squared distance so far; visit(i) returns the squared distance of
    // primitive i (and remembers the point), best2 keeps the least.
    template <class Visit>
    void nearest(int32_t root, const Vec3& q, double& best2, Visit&& visit) const;

private:
    int32_t build_node(const Vector<Vec3>& lo, const Vector<Vec3>& hi, const Vector<Vec3>& centre, int32_t first,
                       int32_t last);
    Vector<Node> nodes_;
    Vector<int32_t> order_;  // primitive indices, each leaf's contiguous
};

// The closest point of the surface to a query: its triangle, and barycentric coordinates
// there (b[k] the weight of the triangle's corner k).
struct SurfacePoint {
    Vec3 point;
    int32_t triangle = -1;
    double b[3] = {1, 0, 0};
    double distance2 = 0;
};

class SurfaceLocator {
public:
    // The surface must outlive the locator; its triangles are copied into leaf order.
    SurfaceLocator(const Surface& surface, std::pmr::memory_resource* memory);
    SurfacePoint closest(const Vec3& q, int32_t hint = -1) const;
    // The unit normal of reference triangle t (its orientation).
    Vec3 normal(int32_t t) const { return normals_[std::size_t(t)]; }

private:
    const Surface& surface_;
    BoxTree tree_;
    Vector<Vec3> normals_;
    int32_t root_ = -1;
};

// The loops and features of a surface as polylines: curve c is loop c for c < loops.size(),
// else feature c - loops.size() (the TriMesh edge tag t maps to curve_of_tag(t)).
struct CurvePoint {
    Vec3 point;
    int32_t segment = -1;  // index into the locator's segments
    double t = 0;          // along the segment, 0 at its start
    double distance2 = 0;
};

class CurveLocator {
public:
    CurveLocator(const Surface& surface, std::pmr::memory_resource* memory);
    int32_t curve_count() const { return int32_t(roots_.size()); }
    int32_t curve_of_tag(int32_t tag) const { return tag >= 0 ? tag : loops_ + (-2 - tag); }
    // The closest point of curve c to q; hint a segment of that curve, or -1.
    CurvePoint closest(int32_t curve, const Vec3& q, int32_t hint = -1) const;
    // The segment's reference triangle (a face along it) and its end vertices.
    int32_t segment_triangle(int32_t s) const { return segment_triangle_[std::size_t(s)]; }
    int32_t segment_curve(int32_t s) const { return segment_curve_[std::size_t(s)]; }

private:
    int32_t loops_ = 0;
    BoxTree tree_;
    Vector<Vec3> a_, b_;               // per segment, its ends
    Vector<int32_t> segment_curve_;
    Vector<int32_t> segment_triangle_;
    Vector<int32_t> roots_;            // per curve; -1 for none
};

// The closest point of triangle (a, b, c) to q, with the weights of a, b, c.
Vec3 closest_on_triangle(const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c, double w[3]);
// The closest point of segment (a, b) to q, and its parameter t in [0, 1].
Vec3 closest_on_segment(const Vec3& q, const Vec3& a, const Vec3& b, double& t);

// --- template body ------------------------------------------------------------------------------

inline double box_distance2(const Vec3& q, const Vec3& lo, const Vec3& hi) {
    double dx = q.x < lo.x ? lo.x - q.x : q.x > hi.x ? q.x - hi.x : 0;
    double dy = q.y < lo.y ? lo.y - q.y : q.y > hi.y ? q.y - hi.y : 0;
    double dz = q.z < lo.z ? lo.z - q.z : q.z > hi.z ? q.z - hi.z : 0;
    return dx * dx + dy * dy + dz * dz;
}

template <class Visit>
void BoxTree::nearest(int32_t root, const Vec3& q, double& best2, Visit&& visit) const {
    if (root < 0) return;
    // Depth is O(log n) for a median split; 128 levels is far beyond any input size.
    int32_t stack[128];
    int32_t top = 0;
    stack[top++] = root;
    while (top > 0) {
        const Node& n = nodes_[std::size_t(stack[--top])];
        if (box_distance2(q, n.lo, n.hi) >= best2) continue;
        if (n.count > 0) {
            for (int32_t k = n.first; k < n.first + n.count; ++k) {
                double d2 = visit(order_[std::size_t(k)]);
                if (d2 < best2) best2 = d2;
            }
            continue;
        }
        int32_t left = int32_t(&n - nodes_.data()) + 1, right = n.first;
        const Node &l = nodes_[std::size_t(left)], &r = nodes_[std::size_t(right)];
        double dl = box_distance2(q, l.lo, l.hi), dr = box_distance2(q, r.lo, r.hi);
        // The nearer child on top of the stack: searched first, it shrinks best2 soonest.
        if (dl <= dr) {
            if (dr < best2) stack[top++] = right;
            if (dl < best2) stack[top++] = left;
        } else {
            if (dl < best2) stack[top++] = left;
            if (dr < best2) stack[top++] = right;
        }
    }
}

}  // namespace crossblock
