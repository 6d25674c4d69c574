// Closest points on a surface's triangles and curves through box trees (geometry/closest_point.hpp).
#include "geometry/closest_point.hpp"

#include <algorithm>
#include <cmath>

#include "core/failure.hpp"
#include "geometry/vec3_math.hpp"

namespace crossblock {

namespace {

Vec3 min3(const Vec3& a, const Vec3& b) { return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)}; }
Vec3 max3(const Vec3& a, const Vec3& b) { return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)}; }
double axis(const Vec3& p, int k) { return k == 0 ? p.x : k == 1 ? p.y : p.z; }
Vec3 lerp(const Vec3& a, const Vec3& b, double t) {
    return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.z + t * (b.z - a.z)};
}

}  // namespace

int32_t BoxTree::build(const Vector<Vec3>& lo, const Vector<Vec3>& hi, int32_t first, int32_t last,
                       std::pmr::memory_resource* scratch) {
    if (first >= last) return -1;
    if (order_.size() < hi.size()) order_.resize(hi.size(), -1);
    Vector<Vec3> centre(lo.size(), Vec3{}, scratch);
    for (int32_t i = first; i < last; ++i) {
        const Vec3 &a = lo[std::size_t(i)], &b = hi[std::size_t(i)];
        centre[std::size_t(i)] = {0.5 * a.x + 0.5 * b.x, 0.5 * a.y + 0.5 * b.y, 0.5 * a.z + 0.5 * b.z};
        order_[std::size_t(i)] = i;
    }
    nodes_.reserve(nodes_.size() + std::size_t(2 * (last - first) / kLeafSize + 2));
    return build_node(lo, hi, centre, first, last);
}

int32_t BoxTree::build_node(const Vector<Vec3>& lo, const Vector<Vec3>& hi, const Vector<Vec3>& centre,
                            int32_t first, int32_t last) {
    const int32_t at = int32_t(nodes_.size());
    nodes_.push_back(Node{});
    Vec3 blo = lo[std::size_t(order_[std::size_t(first)])], bhi = hi[std::size_t(order_[std::size_t(first)])];
    Vec3 clo = centre[std::size_t(order_[std::size_t(first)])], chi = clo;
    for (int32_t k = first; k < last; ++k) {
        int32_t i = order_[std::size_t(k)];
        blo = min3(blo, lo[std::size_t(i)]);
        bhi = max3(bhi, hi[std::size_t(i)]);
        clo = min3(clo, centre[std::size_t(i)]);
        chi = max3(chi, centre[std::size_t(i)]);
    }
    nodes_[std::size_t(at)].lo = blo;
    nodes_[std::size_t(at)].hi = bhi;
    if (last - first <= kLeafSize) {
        nodes_[std::size_t(at)].first = first;
        nodes_[std::size_t(at)].count = last - first;
        return at;
    }
    // Split at the median of the centres along the longest axis of their spread.
    const double ex = chi.x - clo.x, ey = chi.y - clo.y, ez = chi.z - clo.z;
    const int k = ex >= ey && ex >= ez ? 0 : ey >= ez ? 1 : 2;
    const int32_t mid = first + (last - first) / 2;
    std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + last,
                     [&](int32_t a, int32_t b) {
                         double ca = axis(centre[std::size_t(a)], k), cb = axis(centre[std::size_t(b)], k);
                         return ca < cb || (ca == cb && a < b);  // a total order: the same tree every run
                     });
    build_node(lo, hi, centre, first, mid);
    int32_t right = build_node(lo, hi, centre, mid, last);
    nodes_[std::size_t(at)].first = right;
    nodes_[std::size_t(at)].count = 0;
    return at;
}

// The Voronoi regions of the triangle's corners, edges and inside, tested in turn with dot
// products of the edge vectors (the classic construction; no division until the answer).
Vec3 closest_on_triangle(const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c, double w[3]) {
    using namespace space;
    const Vec3 ab = sub(b, a), ac = sub(c, a), aq = sub(q, a);
    const double d1 = dot(ab, aq), d2 = dot(ac, aq);
    if (d1 <= 0 && d2 <= 0) {
        w[0] = 1, w[1] = 0, w[2] = 0;
        return a;
    }
    const Vec3 bq = sub(q, b);
    const double d3 = dot(ab, bq), d4 = dot(ac, bq);
    if (d3 >= 0 && d4 <= d3) {
        w[0] = 0, w[1] = 1, w[2] = 0;
        return b;
    }
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        const double t = d1 / (d1 - d3);
        w[0] = 1 - t, w[1] = t, w[2] = 0;
        return lerp(a, b, t);
    }
    const Vec3 cq = sub(q, c);
    const double d5 = dot(ab, cq), d6 = dot(ac, cq);
    if (d6 >= 0 && d5 <= d6) {
        w[0] = 0, w[1] = 0, w[2] = 1;
        return c;
    }
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        const double t = d2 / (d2 - d6);
        w[0] = 1 - t, w[1] = 0, w[2] = t;
        return lerp(a, c, t);
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
        const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        w[0] = 0, w[1] = 1 - t, w[2] = t;
        return lerp(b, c, t);
    }
    // Inside: va, vb, vc are proportional to the weights of a, b, c.
    const double s = 1 / (va + vb + vc);
    const double u = vb * s, v = vc * s;
    w[0] = 1 - u - v, w[1] = u, w[2] = v;
    return {a.x + u * ab.x + v * ac.x, a.y + u * ab.y + v * ac.y, a.z + u * ab.z + v * ac.z};
}

Vec3 closest_on_segment(const Vec3& q, const Vec3& a, const Vec3& b, double& t) {
    using namespace space;
    const Vec3 ab = sub(b, a);
    const double l2 = dot(ab, ab);
    t = l2 > 0 ? std::clamp(dot(sub(q, a), ab) / l2, 0.0, 1.0) : 0.0;
    return lerp(a, b, t);
}

// --- the surface --------------------------------------------------------------------------------

SurfaceLocator::SurfaceLocator(const Surface& s, std::pmr::memory_resource* memory)
    : surface_(s), tree_(memory), normals_(memory) {
    const int32_t nt = s.triangle_count();
    Vector<Vec3> lo(std::size_t(nt), Vec3{}, memory), hi(std::size_t(nt), Vec3{}, memory);
    normals_.resize(std::size_t(nt));
    for (int32_t t = 0; t < nt; ++t) {
        const int32_t* v = &s.triangles[std::size_t(3 * t)];
        const Vec3 &a = s.points[std::size_t(v[0])], &b = s.points[std::size_t(v[1])], &c = s.points[std::size_t(v[2])];
        lo[std::size_t(t)] = min3(a, min3(b, c));
        hi[std::size_t(t)] = max3(a, max3(b, c));
        normals_[std::size_t(t)] = space::unit(space::cross(space::sub(b, a), space::sub(c, a)));
    }
    root_ = tree_.build(lo, hi, 0, nt, memory);
}

SurfacePoint SurfaceLocator::closest(const Vec3& q, int32_t hint) const {
    SurfacePoint best;
    best.distance2 = HUGE_VAL;
    auto visit = [&](int32_t t) {
        const int32_t* v = &surface_.triangles[std::size_t(3 * t)];
        double w[3];
        Vec3 p = closest_on_triangle(q, surface_.points[std::size_t(v[0])], surface_.points[std::size_t(v[1])],
                                     surface_.points[std::size_t(v[2])], w);
        Vec3 d = space::sub(p, q);
        double d2 = space::dot(d, d);
        // Ties to the lower triangle, among those searched.
        if (d2 < best.distance2 || (d2 == best.distance2 && t < best.triangle)) {
            best.point = p;
            best.triangle = t;
            best.b[0] = w[0], best.b[1] = w[1], best.b[2] = w[2];
            best.distance2 = d2;
        }
        return d2;
    };
    double bound = HUGE_VAL;
    if (hint >= 0 && hint < surface_.triangle_count()) bound = visit(hint);
    // Boxes at exactly the bound may hold a tie with a lower index: search them too.
    bound = std::nextafter(bound, HUGE_VAL);
    tree_.nearest(root_, q, bound, visit);
    return best;
}

// --- the curves --------------------------------------------------------------------------------

CurveLocator::CurveLocator(const Surface& s, std::pmr::memory_resource* memory)
    : loops_(int32_t(s.loops.size())), tree_(memory), a_(memory), b_(memory), segment_curve_(memory),
      segment_triangle_(memory), roots_(memory) {
    // The face along each cut edge, by its ends (lower first).
    struct Side {
        int32_t lo, hi, face;
    };
    Vector<Side> sides(memory);
    for (std::size_t e = 0; e < s.edge_tags.size(); ++e) {
        if (s.edge_tags[e] == -1) continue;
        int32_t t = int32_t(e / 3), k = int32_t(e % 3);
        int32_t u = s.triangles[std::size_t(3 * t + (k + 1) % 3)], v = s.triangles[std::size_t(3 * t + (k + 2) % 3)];
        sides.push_back({std::min(u, v), std::max(u, v), t});
    }
    auto before = [](const Side& x, const Side& y) {
        return x.lo != y.lo ? x.lo < y.lo : x.hi != y.hi ? x.hi < y.hi : x.face < y.face;
    };
    std::sort(sides.begin(), sides.end(), before);
    auto face_of = [&](int32_t u, int32_t v) {
        Side key{std::min(u, v), std::max(u, v), -1};
        auto it = std::lower_bound(sides.begin(), sides.end(), key, before);
        return it != sides.end() && it->lo == key.lo && it->hi == key.hi ? it->face : -1;
    };
    auto add_curve = [&](const Vector<int32_t>& vertices, bool closed, int32_t curve) {
        const std::size_t n = vertices.size();
        const std::size_t segments = closed ? n : n - 1;
        for (std::size_t i = 0; i < segments && n >= 2; ++i) {
            int32_t u = vertices[i], v = vertices[(i + 1) % n];
            a_.push_back(s.points[std::size_t(u)]);
            b_.push_back(s.points[std::size_t(v)]);
            segment_curve_.push_back(curve);
            segment_triangle_.push_back(face_of(u, v));
        }
    };
    int32_t curve = 0;
    for (const SurfaceLoop& l : s.loops) add_curve(l.vertices, true, curve++);
    for (const SurfaceFeature& f : s.features) add_curve(f.vertices, f.closed, curve++);
    const int32_t ns = int32_t(a_.size());
    Vector<Vec3> lo(std::size_t(ns), Vec3{}, memory), hi(std::size_t(ns), Vec3{}, memory);
    for (int32_t i = 0; i < ns; ++i) {
        lo[std::size_t(i)] = min3(a_[std::size_t(i)], b_[std::size_t(i)]);
        hi[std::size_t(i)] = max3(a_[std::size_t(i)], b_[std::size_t(i)]);
    }
    // Segments are grouped by curve: a tree per curve over its range.
    roots_.assign(std::size_t(curve), -1);
    for (int32_t first = 0; first < ns;) {
        int32_t last = first;
        while (last < ns && segment_curve_[std::size_t(last)] == segment_curve_[std::size_t(first)]) ++last;
        roots_[std::size_t(segment_curve_[std::size_t(first)])] = tree_.build(lo, hi, first, last, memory);
        first = last;
    }
}

CurvePoint CurveLocator::closest(int32_t curve, const Vec3& q, int32_t hint) const {
    CurvePoint best;
    best.distance2 = HUGE_VAL;
    if (curve < 0 || curve >= curve_count())
        fail(Status::internal, {}, "closest point: curve %d does not exist", int(curve));
    auto visit = [&](int32_t i) {
        double t;
        Vec3 p = closest_on_segment(q, a_[std::size_t(i)], b_[std::size_t(i)], t);
        Vec3 d = space::sub(p, q);
        double d2 = space::dot(d, d);
        if (d2 < best.distance2 || (d2 == best.distance2 && i < best.segment)) {
            best.point = p;
            best.segment = i;
            best.t = t;
            best.distance2 = d2;
        }
        return d2;
    };
    double bound = HUGE_VAL;
    if (hint >= 0 && hint < int32_t(a_.size()) && segment_curve_[std::size_t(hint)] == curve) bound = visit(hint);
    bound = std::nextafter(bound, HUGE_VAL);
    tree_.nearest(roots_[std::size_t(curve)], q, bound, visit);
    return best;
}

}  // namespace crossblock
