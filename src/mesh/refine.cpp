// Delaunay refinement (Ruppert 1995, Shewchuk 1997) with Üngör's off-centres, concentric-shell segment splitting and Shewchuk's small-angle exemption, driven by the metric's size (paper §4.5).
#include <cmath>
#include <initializer_list>
#include <cstdio>

#include "core/constants.hpp"
#include "core/failure.hpp"
#include "core/predicates.hpp"
#include "mesh/work_mesh.hpp"

namespace crossblock {
namespace tri {

namespace {


// A triangle is too big when its circumradius exceeds kSizeRatio * h, and a segment piece when
// it is longer than kSegmentRatio * h. Refinement stops with circumradii between about half and
// all of that bound, and these values make the mean edge about h, so that a uniform size h gives
// close to area / (sqrt(3)/4 h^2) triangles (measured by bench/triangulate.cpp and the tests).
constexpr double kSizeRatio = 0.78;
constexpr double kSegmentRatio = 1.0;

// Priority classes, each a stack. The highest holds triangles with a bad angle (mended first,
// while their neighbourhood is in cache); then the much too big (circumradius over 16 times the
// bound), by octaves of R^2 / (kSizeRatio h)^2, the biggest first, so that the coarse levels are
// laid down evenly; last, one class for all the others. That last class does nearly all the work,
// and as a stack it refines one neighbourhood after another: twice as fast at a million
// triangles as any order that jumps about, for the same mesh quality and count.
constexpr int32_t kBuckets = 64;
constexpr int32_t kSkinny = kBuckets - 1;
constexpr int32_t kCoarseOctave = 8;
constexpr double kCoarse = 256;  // 2^kCoarseOctave

// Shewchuk's exemption for the triangles small input angles force: a skinny triangle whose
// shortest edge joins two segment vertices, on two segments meeting at an input vertex at
// less than 60 degrees, about equally far from it (on the same or a neighbouring shell), is left.
constexpr double kShellRatio = 1.5;

struct SegmentItem {
    int32_t h, u, v;
};

inline bool encroaches(Vec2 a, Vec2 b, Vec2 p) { return dot(a - p, b - p) < 0; }
inline double min2(double a, double b) { return b < a ? b : a; }

class Refiner {
public:
    Refiner(WorkMesh& m, const SizeField& size, const TriangulateOptions& o, Progress& progress,
            double area)
        : m_(m), size_(size), progress_(progress), buckets_(m.memory), segments_(m.memory),
          pending_(m.memory), vh_(m.memory) {
        const double theta = o.min_angle_deg * kPi / 180;
        const double beta = 1 / (2 * std::sin(theta));
        beta2_ = beta * beta;
        // Üngör: put the new vertex where the shortest edge would see it under the bound angle;
        // a little nearer (0.95), so that the triangle it makes is clearly good.
        off_ = 0.95 * 0.5 / std::tan(theta / 2);
        alpha2_ = kSizeRatio * kSizeRatio;
        gamma2_ = kSegmentRatio * kSegmentRatio;
        budget_ = o.max_vertices;
        buckets_.resize(kBuckets);
        if (!size_.uniform()) {
            vh_.resize(m_.xy.size());
            for (std::size_t v = 0; v < m_.xy.size(); ++v)
                vh_[v] = std::size_t(v) < std::size_t(m_.input_count)
                             ? min2(size_.at(m_.xy[v]), size_.input_cap(int32_t(v))) : 0;
        }
        // Room for the whole mesh at once, so that nothing is copied as it grows (on the arena a
        // moved-from block is not given back).
        const double estimate = estimate_triangles(area);
        // Far beyond the budget is an error now rather than after minutes of refinement.
        if (0.5 * estimate > 3.0 * double(o.max_vertices)) {
            char message[240];
            std::snprintf(message, sizeof message,
                          "triangulate: the size asks for about %.3g vertices, far over the vertex "
                          "budget of %lld; give a larger size or raise max_vertices",
                          0.5 * estimate, static_cast<long long>(o.max_vertices));
            throw Failure(Status::limit, {}, message);
        }
        const double triangles = std::fmin(estimate, 2.0 * double(o.max_vertices));
        const double have = double(m_.live);
        const std::size_t want = std::size_t(1.08 * triangles + 1.1 * have) + 16;
        m_.reserve(want / 2 + m_.xy.size(), want);
        if (!size_.uniform()) vh_.reserve(want / 2 + m_.xy.size());
        estimate_ = std::fmax(1.0, 0.5 * triangles);
    }

    RefineStats run() {
        for (int32_t t = 0; t < m_.slots(); ++t) {
            if (!m_.alive(t)) continue;
            for (int32_t i = 0; i < 3; ++i) {
                int32_t h = 3 * t + i;
                if (m_.constrained(h) && segment_wants_split(h))
                    segments_.push_back({h, m_.origin(h), m_.dest(h)});
            }
            push(t);
        }
        for (;;) {
            drain_segments();
            int32_t t = pop();
            if (t < 0) break;
            if (!m_.alive(t)) continue;
            if (classify(t) < 0) continue;
            split_triangle(t);
        }
        return stats_;
    }

private:
    // --- measures ---

    double vertex_size(int32_t v) const { return vh_[std::size_t(v)]; }

    // The bucket of a triangle that needs splitting, or -1.
    int32_t classify(int32_t t) {
        const int32_t* r = m_.tv.data() + 3 * std::size_t(t);
        const int32_t i0 = r[0], i1 = r[1], i2 = r[2];
        const Vec2 a = m_.xy[std::size_t(i0)], b = m_.xy[std::size_t(i1)], c = m_.xy[std::size_t(i2)];
        const Vec2 ab = b - a, bc = c - b, ca = a - c;
        const double l2 = dot(ab, ab), l0 = dot(bc, bc), l1 = dot(ca, ca);
        const double area2 = cross(ab, c - a);
        // R^2 = l0 l1 l2 / (4 area2^2) with area2 twice the area; compared without dividing.
        const double den = 4 * area2 * area2;
        const double prod = l0 * l1 * l2;
        double h;
        if (size_.uniform()) {
            h = size_.uniform_size();
        } else {
            h = min2(vertex_size(i0), min2(vertex_size(i1), vertex_size(i2)));
            // The vertices may all sit where the metric is coarse while it is fine inside.
            if (!(prod > alpha2_ * h * h * den)) h = min2(h, size_.at((1.0 / 3) * (a + b + c)));
        }
        const double lmin = min2(l0, min2(l1, l2));
        const bool skinny = prod > beta2_ * lmin * den;
        const double limit = alpha2_ * h * h * den;
        if (skinny) {
            if (prod > limit) return kSkinny;
            int32_t u, v;
            if (lmin == l0) { u = i1; v = i2; }
            else if (lmin == l1) { u = i2; v = i0; }
            else { u = i0; v = i1; }
            if (lost_cause(u, v)) {
                ++stats_.lost_causes;
                return -1;
            }
            return kSkinny;
        }
        if (!(prod > limit)) return -1;
        if (!(prod > kCoarse * limit)) return 0;
        int32_t octave = std::ilogb(prod / limit) - kCoarseOctave + 1;
        return octave < 1 ? 1 : octave > kSkinny - 1 ? kSkinny - 1 : octave;
    }

    bool lost_cause(int32_t u, int32_t v) const {
        if ((m_.flags[std::size_t(u)] | m_.flags[std::size_t(v)]) & kVertexInput) return false;
        const int32_t su = m_.vseg[std::size_t(u)], sv = m_.vseg[std::size_t(v)];
        if (su < 0 || sv < 0 || su == sv) return false;
        const Segment& s = m_.segments[std::size_t(su)];
        const Segment& r = m_.segments[std::size_t(sv)];
        int32_t z = -1;
        if (s.a == r.a || s.a == r.b) z = s.a;
        else if (s.b == r.a || s.b == r.b) z = s.b;
        if (z < 0 || !(m_.flags[std::size_t(z)] & kVertexSmallAngle)) return false;
        const Vec2 pz = m_.at(z), du = m_.at(u) - pz, dv = m_.at(v) - pz;
        const double lu = dot(du, du), lv = dot(dv, dv);
        if (lu > kShellRatio * kShellRatio * lv || lv > kShellRatio * kShellRatio * lu) return false;
        const double d = dot(du, dv);
        return d > 0 && 4 * d * d > lu * lv;  // the angle at z is below 60 degrees
    }

    bool segment_wants_split(int32_t h) const {
        const int32_t u = m_.origin(h), v = m_.dest(h);
        const Vec2 pu = m_.at(u), pv = m_.at(v);
        if (encroaches(pu, pv, m_.at(m_.apex(h)))) return true;
        const int32_t g = m_.twin(h);
        if (g >= 0 && encroaches(pu, pv, m_.at(m_.apex(g)))) return true;
        const double hs = size_.uniform() ? size_.uniform_size()
                                          : min2(vertex_size(u), vertex_size(v));
        const Vec2 d = pv - pu;
        return dot(d, d) > gamma2_ * hs * hs;
    }

    // --- queues ---

    void push(int32_t t) {
        int32_t b = classify(t);
        if (b < 0) return;
        buckets_[std::size_t(b)].push_back(t);
        if (b > top_) top_ = b;
    }

    int32_t pop() {
        while (top_ >= 0) {
            Vector<int32_t>& q = buckets_[std::size_t(top_)];
            if (!q.empty()) {
                int32_t t = q.back();
                q.pop_back();
                return t;
            }
            --top_;
        }
        return -1;
    }

    void drain_segments() {
        while (!segments_.empty()) {
            SegmentItem s = segments_.back();
            segments_.pop_back();
            if (still_there(s) && segment_wants_split(s.h)) split_segment(s.h);
        }
    }

    bool still_there(const SegmentItem& s) const {
        return m_.alive(WorkMesh::tri_of(s.h)) && m_.constrained(s.h) && m_.origin(s.h) == s.u &&
               m_.dest(s.h) == s.v;
    }

    // --- insertion ---

    // The size of a new vertex at p among `parents` (the vertices of what it splits).
    double new_vertex_size(Vec2 p, std::initializer_list<int32_t> parents) const {
        double h = size_.at(p);
        if (size_.graded())
            for (int32_t q : parents) {
                const Vec2 d = p - m_.at(q);
                h = min2(h, vertex_size(q) + kSizeGrading * std::sqrt(dot(d, d)));
            }
        return h;
    }

    int32_t add_vertex(Vec2 p, uint8_t f, int32_t seg, std::initializer_list<int32_t> parents) {
        if (int64_t(m_.xy.size()) - 4 >= budget_) {
            char message[200];
            std::snprintf(message, sizeof message,
                          "triangulate: the vertex budget of %lld is used up; raise max_vertices, "
                          "or give a larger size or a smaller minimum angle",
                          static_cast<long long>(budget_));
            throw Failure(Status::limit, {}, message);
        }
        int32_t v = m_.add_vertex(p, f, seg);
        if (!size_.uniform()) vh_.push_back(new_vertex_size(p, parents));
        if ((++inserted_ & 1023) == 0 && progress_.active())
            progress_.report(0.1 + 0.9 * min2(0.99, double(inserted_) / estimate_));
        return v;
    }

    void after_fill(bool check_segments) {
        for (int32_t t : m_.created) {
            push(t);
            if (!check_segments) continue;
            for (int32_t i = 0; i < 3; ++i) {
                int32_t h = 3 * t + i;
                if (m_.constrained(h) && segment_wants_split(h))
                    segments_.push_back({h, m_.origin(h), m_.dest(h)});
            }
        }
    }

    // Where a segment piece uv is split: its midpoint, unless exactly one end is an input vertex
    // at an acute input angle. Then the point goes on the circle round that vertex whose radius
    // is the power of two in (L/3, 2L/3] (concentric shells), so that the pieces along all the
    // segments meeting there are cut at the same distances and stop encroaching on each other.
    Vec2 segment_split_point(int32_t u, int32_t v) const {
        const Vec2 pu = m_.at(u), pv = m_.at(v);
        const bool au = (m_.flags[std::size_t(u)] & (kVertexInput | kVertexAcute)) == (kVertexInput | kVertexAcute);
        const bool av = (m_.flags[std::size_t(v)] & (kVertexInput | kVertexAcute)) == (kVertexInput | kVertexAcute);
        const bool iu = m_.flags[std::size_t(u)] & kVertexInput, iv = m_.flags[std::size_t(v)] & kVertexInput;
        if ((au && !iv) || (av && !iu)) {
            const Vec2 apex = au && !iv ? pu : pv, other = au && !iv ? pv : pu;
            const Vec2 d = other - apex;
            const double length = std::sqrt(dot(d, d));
            int exponent = 0;
            std::frexp(2 * length / 3, &exponent);  // 2L/3 = f 2^e, f in [0.5, 1)
            const double radius = std::ldexp(1.0, exponent - 1);
            return apex + (radius / length) * d;
        }
        return pu + 0.5 * (pv - pu);
    }

    bool split_segment(int32_t h) {
        const int32_t t = WorkMesh::tri_of(h);
        const int32_t u = m_.origin(h), v = m_.dest(h);
        const int32_t s = m_.segment_of(u, v);
        const Vec2 p = segment_split_point(u, v);
        if (p == m_.at(u) || p == m_.at(v)) {
            ++stats_.given_up;
            return false;
        }
        // The point is on uv only up to rounding; both triangles of uv must still hold it in
        // their circumcircles (they always do unless one is absurdly flat).
        if (!in_circle(t, p)) {
            ++stats_.given_up;
            return false;
        }
        const int32_t g = m_.twin(h);
        if (g >= 0 && !in_circle(WorkMesh::tri_of(g), p)) {
            ++stats_.given_up;
            return false;
        }
        if (m_.grow_cavity(p, t, h, false) != CavityStatus::ok) {
            ++stats_.given_up;
            return false;
        }
        const Segment& seg = m_.segments[std::size_t(s)];
        int32_t w = add_vertex(p, tag_is_loop(seg.owner) ? kVertexLoop : kVertexFeature, s, {u, v});
        m_.fill_cavity(w, u, v);
        ++stats_.segment_splits;
        after_fill(true);
        return true;
    }

    bool in_circle(int32_t t, Vec2 p) const {
        const int32_t* r = m_.tv.data() + 3 * std::size_t(t);
        return incircle(m_.at(r[0]), m_.at(r[1]), m_.at(r[2]), p) > 0;
    }

    void split_triangle(int32_t t) {
        const int32_t* r = m_.tv.data() + 3 * std::size_t(t);
        int32_t i0 = r[0], i1 = r[1], i2 = r[2];
        // Rotate so that (i0, i1) is the shortest edge: the circumcentre is computed relative to
        // it (the most accurate choice) and the off-centre lies on its bisector.
        {
            const Vec2 a = m_.at(i0), b = m_.at(i1), c = m_.at(i2);
            const double l2 = dot(b - a, b - a), l0 = dot(c - b, c - b), l1 = dot(a - c, a - c);
            if (l0 < l2 && l0 <= l1) {
                int32_t x = i0; i0 = i1; i1 = i2; i2 = x;
            } else if (l1 < l2 && l1 < l0) {
                int32_t x = i2; i2 = i1; i1 = i0; i0 = x;
            }
        }
        const Vec2 p0 = m_.at(i0);
        const Vec2 d1 = m_.at(i1) - p0, d2 = m_.at(i2) - p0;
        const double e1 = dot(d1, d1), e2 = dot(d2, d2);
        const double det = 2 * cross(d1, d2);
        Vec2 centre{(d2.y * e1 - d1.y * e2) / det, (d1.x * e2 - d2.x * e1) / det};
        const Vec2 mid = 0.5 * d1;
        const Vec2 w = centre - mid;
        const double far2 = dot(w, w), off2 = off_ * off_ * e1;
        if (far2 > off2) centre = mid + std::sqrt(off2 / far2) * w;
        const Vec2 p = p0 + centre;

        if (!in_circle(t, p)) {
            ++stats_.given_up;
            return;
        }
        CavityStatus status = m_.grow_cavity(p, t, -1, true);
        if (status == CavityStatus::failed) {
            ++stats_.given_up;
            return;
        }
        if (status == CavityStatus::encroaches) {
            // Ruppert: a point that would encroach on segments is not inserted; the segments are
            // split instead, and the triangle (if it survives) is tried again.
            ++stats_.rejected;
            pending_.clear();
            for (int32_t h : m_.encroached) {
                pending_.push_back({h, m_.origin(h), m_.dest(h)});
            }
            bool any = false;
            for (std::size_t k = 0; k < pending_.size(); ++k) {
                SegmentItem item = pending_[k];
                if (still_there(item) && split_segment(item.h)) any = true;
            }
            if (any) {
                drain_segments();
                if (m_.alive(t)) push(t);
            } else {
                ++stats_.given_up;
            }
            return;
        }
        int32_t v = add_vertex(p, 0, -1, {i0, i1, i2});
        m_.fill_cavity(v, -1, -1);
        ++stats_.triangle_splits;
        after_fill(false);
    }

    // Triangles of edge h number about area / (sqrt(3)/4 h^2): for a metric that varies, summed
    // over a regular subdivision of the current triangles, with at least about a thousand samples.
    double estimate_triangles(double area) const {
        constexpr double kEquilateral = 0.4330127018922193;
        if (size_.uniform()) {
            const double h = size_.uniform_size();
            return area / (kEquilateral * h * h);
        }
        int32_t level = 0;
        for (int64_t samples = m_.live; samples < 1024 && level < 5; samples *= 4) ++level;
        const int32_t k = 1 << level;
        const double third = 1.0 / 3, piece = 1.0 / (double(k) * double(k));
        double triangles = 0;
        for (int32_t t = 0; t < m_.slots(); ++t) {
            if (!m_.alive(t)) continue;
            const Vec2 a = m_.at(m_.vertex(t, 0)), b = m_.at(m_.vertex(t, 1)), c = m_.at(m_.vertex(t, 2));
            const Vec2 ab = b - a, ac = c - a;
            const double weight = 0.5 * cross(ab, ac) * piece / kEquilateral;
            // The centroids of the k^2 similar pieces: k(k+1)/2 upright ones, k(k-1)/2 upside down.
            for (int32_t i = 0; i < k; ++i)
                for (int32_t j = 0; i + j < k; ++j) {
                    for (int32_t down = 0; down < 2; ++down) {
                        if (down && i + j + 1 >= k) continue;
                        const double off = down ? 2 * third : third;
                        const Vec2 q = a + ((i + off) / k) * ab + ((j + off) / k) * ac;
                        const double h = size_.at(q);
                        triangles += weight / (h * h);
                    }
                }
        }
        return triangles;
    }

    WorkMesh& m_;
    const SizeField& size_;
    Progress& progress_;
    Vector<Vector<int32_t>> buckets_;
    int32_t top_ = -1;
    Vector<SegmentItem> segments_;
    Vector<SegmentItem> pending_;
    Vector<double> vh_;  // the size at each vertex (non-uniform metrics only)
    double beta2_ = 0, off_ = 0, alpha2_ = 0, gamma2_ = 0;
    int64_t budget_ = 0;
    int64_t inserted_ = 0;
    double estimate_ = 1;
    RefineStats stats_;
};

}  // namespace

RefineStats refine(WorkMesh& m, const SizeField& size, const TriangulateOptions& options,
                   Progress& progress, double area) {
    Refiner r(m, size, options, progress, area);
    return r.run();
}

}  // namespace tri
}  // namespace crossblock
