// Validation of a domain (design §6) with exact orientation tests, and its corners (paper §4.2 Eq. 10, §7).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/constants.hpp"
#include "core/predicates.hpp"
#include "geometry/diagnostic.hpp"
#include "geometry/limits.hpp"
#include "geometry/part_names.hpp"

namespace crossblock {

namespace {

// Products of coordinates must not overflow, or the exact tests lose their meaning (crossblock.h).
constexpr double kMaxCoordinate = 1e150;

enum class Owner : int32_t { loop, feature };

struct Segment {
    Owner owner;
    int32_t index;   // loop or feature
    int32_t first;   // its first point; the segment runs to the next
    Vec2 a, b;
    double xmin, xmax, ymin, ymax;
};

enum class Contact { none, touch, cross, overlap };

bool on_closed_segment(Vec2 p, Vec2 a, Vec2 b) {
    return orient2d_sign(a, b, p) == 0 && std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) &&
           std::min(a.y, b.y) <= p.y && p.y <= std::max(a.y, b.y);
}

// How two closed segments meet, decided by exact orientation signs only.
Contact contact(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
    int o1 = orient2d_sign(a, b, c), o2 = orient2d_sign(a, b, d);
    int o3 = orient2d_sign(c, d, a), o4 = orient2d_sign(c, d, b);
    if (o1 * o2 < 0 && o3 * o4 < 0) return Contact::cross;
    if (o1 == 0 && o2 == 0) {
        // Collinear: compare the extents along the dominant axis.
        bool use_x = std::fabs(b.x - a.x) >= std::fabs(b.y - a.y);
        double s0 = use_x ? a.x : a.y, s1 = use_x ? b.x : b.y;
        double t0 = use_x ? c.x : c.y, t1 = use_x ? d.x : d.y;
        if (s0 > s1) std::swap(s0, s1);
        if (t0 > t1) std::swap(t0, t1);
        double lo = std::max(s0, t0), hi = std::min(s1, t1);
        if (lo < hi) return Contact::overlap;
        return lo == hi ? Contact::touch : Contact::none;
    }
    if (on_closed_segment(c, a, b) || on_closed_segment(d, a, b) || on_closed_segment(a, c, d) ||
        on_closed_segment(b, c, d))
        return Contact::touch;
    return Contact::none;
}

enum class Side { outside, inside, boundary };

// Exact crossing-number test against one closed polygon.
Side locate(Vec2 p, const Vector<Vec2>& poly) {
    bool inside = false;
    std::size_t n = poly.size();
    for (std::size_t i = 0; i < n; ++i) {
        Vec2 a = poly[i], b = poly[(i + 1) % n];
        if (on_closed_segment(p, a, b)) return Side::boundary;
        if ((a.y > p.y) != (b.y > p.y)) {
            int o = orient2d_sign(a, b, p);
            if ((b.y > a.y) ? o > 0 : o < 0) inside = !inside;
        }
    }
    return inside ? Side::inside : Side::outside;
}

// scale, a power of two, keeps the products of tiny coordinate differences from underflowing.
double shoelace(const Vector<Vec2>& poly, double scale = 1) {
    double sum = 0;
    std::size_t n = poly.size();
    Vec2 o = poly[0];  // relative to a vertex, for accuracy far from the origin
    for (std::size_t i = 1; i + 1 < n; ++i)
        sum += cross(scale * (poly[i] - o), scale * (poly[i + 1] - o));
    return 0.5 * sum;
}

// v scaled by a power of two (exactly, so its direction is kept) to a largest component in
// [0.5, 1): products of the edge vectors of a tiny loop would underflow and read as 0 or 180 degrees.
Vec2 unit_exponent(Vec2 v) {
    int e = 0;
    std::frexp(std::max(std::fabs(v.x), std::fabs(v.y)), &e);
    return {std::ldexp(v.x, -e), std::ldexp(v.y, -e)};
}

// The angle at b inside a loop a -> b -> c with the domain on its left, in (0, 2 pi):
// measured between the two edges leaving b, so a needle-sharp spike keeps its tiny angle
// instead of losing it in pi minus a turn close to pi.
double interior_angle_at(Vec2 a, Vec2 b, Vec2 c) {
    Vec2 next = unit_exponent(c - b), previous = unit_exponent(a - b);
    double angle = std::atan2(cross(next, previous), dot(next, previous));
    return angle > 0 ? angle : angle + 2 * kPi;
}

int sign_of(double a, double b) { return (a > b) - (a < b); }

// Orientation of a simple polygon, exactly: the turn at its lowest-leftmost vertex.
int orientation(const Vector<Vec2>& poly) {
    std::size_t n = poly.size(), k = 0;
    for (std::size_t i = 1; i < n; ++i)
        if (poly[i].y < poly[k].y || (poly[i].y == poly[k].y && poly[i].x < poly[k].x)) k = i;
    return orient2d_sign(poly[(k + n - 1) % n], poly[k], poly[(k + 1) % n]);
}

class Validator {
public:
    explicit Validator(Domain& d) : d_(d), m_(d.loops.get_allocator().resource()) {}

    void run() {
        check_values();
        for (std::size_t i = 0; i < d_.loops.size(); ++i) check_loop(int32_t(i));
        for (std::size_t i = 0; i < d_.features.size(); ++i) check_feature(int32_t(i));
        check_intersections();
        int32_t outer = check_nesting();
        check_features_inside(outer);
        normalise(outer);
        name_unnamed_parts();
        resolve_grades();
        resolve_layers();
        find_corners();
        d_.target_size = d_.size > 0 ? d_.size : default_size(d_);
        d_.validated = true;
    }

private:
    // --- naming things in messages: lines for text input, indices for built geometry ---
    const char* loop_name(int32_t loop, char* out, std::size_t size) const {
        if (d_.from_text)
            std::snprintf(out, size, "the loop at line %d", int(d_.loops[loop].start.line));
        else
            std::snprintf(out, size, "loop %d", int(loop));
        return out;
    }

    const char* point_name(Owner owner, int32_t index, int32_t point, char* out,
                           std::size_t size) const {
        const auto& where = owner == Owner::loop ? d_.loops[index].where : d_.features[index].where;
        const char* kind = owner == Owner::loop ? "loop" : "feature";
        if (d_.from_text)
            std::snprintf(out, size, "line %d", int(where[point].line));
        else
            std::snprintf(out, size, "%s %d vertex %d", kind, int(index), int(point));
        return out;
    }

    SourceLocation point_where(Owner owner, int32_t index, int32_t point) const {
        const auto& where = owner == Owner::loop ? d_.loops[index].where : d_.features[index].where;
        return point < int32_t(where.size()) ? where[point] : SourceLocation{};
    }

    // --- the checks ---
    void check_values() {
        if (d_.loops.empty())
            fail_input(d_, Status::geometry, {}, "no loop: a domain needs an outer boundary loop");
        if (!(d_.size >= 0) || !std::isfinite(d_.size))
            fail_input(d_, Status::geometry, d_.size_where, "the size must be > 0");
        if (!(d_.w1 >= 0) || !(d_.w2 >= 0) || !std::isfinite(d_.w1) || !std::isfinite(d_.w2))
            fail_input(d_, Status::geometry, {}, "weights must be finite and >= 0");
        int64_t vertices = 0;
        for (const Loop& l : d_.loops) vertices += int64_t(l.points.size());
        for (const Feature& f : d_.features) vertices += int64_t(f.points.size());
        if (vertices > kMaxInputVertices)
            fail_input(d_, Status::limit, {}, "%lld vertices, over the limit of %lld",
                       static_cast<long long>(vertices), static_cast<long long>(kMaxInputVertices));
        for (std::size_t i = 0; i < d_.metric.size(); ++i) {
            const MetricSample& s = d_.metric[i];
            // The header bounds metric positions and sizes like coordinates; any finite angle will do.
            bool bounded = std::fabs(s.at.x) <= kMaxCoordinate && std::fabs(s.at.y) <= kMaxCoordinate &&
                           s.h1 <= kMaxCoordinate && s.h2 <= kMaxCoordinate && std::isfinite(s.angle_deg);
            if (!bounded || !(s.h1 > 0) || !(s.h2 > 0))
                fail_input(d_, Status::geometry, s.where,
                           "metric sample %d needs values of magnitude at most 1e150 and sizes h1, h2 > 0",
                           int(i));
        }
        for (std::size_t i = 0; i < d_.loops.size(); ++i)
            for (std::size_t k = 0; k < d_.loops[i].points.size(); ++k)
                check_finite(Owner::loop, int32_t(i), int32_t(k));
        for (std::size_t i = 0; i < d_.features.size(); ++i)
            for (std::size_t k = 0; k < d_.features[i].points.size(); ++k)
                check_finite(Owner::feature, int32_t(i), int32_t(k));
    }

    void check_finite(Owner owner, int32_t index, int32_t point) {
        Vec2 p = owner == Owner::loop ? d_.loops[index].points[point] : d_.features[index].points[point];
        char at[96];
        // The parser takes any finite number, so the statement that gave the point is named.
        if (!(std::fabs(p.x) <= kMaxCoordinate) || !(std::fabs(p.y) <= kMaxCoordinate))
            fail_input(d_, Status::geometry, point_where(owner, index, point),
                       "vertex at %s: a coordinate is not finite or exceeds 1e150",
                       point_name(owner, index, point, at, sizeof at));
    }

    void check_loop(int32_t li) {
        const Loop& loop = d_.loops[li];
        const auto& p = loop.points;
        std::size_t n = p.size();
        char name[96], at[96];
        if (n < 3)
            fail_input(d_, Status::geometry, loop.start, "%s has %d vertices; a loop needs at least 3",
                       loop_name(li, name, sizeof name), int(n));
        for (std::size_t i = 0; i < n; ++i) {
            std::size_t j = (i + 1) % n;
            if (p[i] == p[j]) {
                if (j == 0)
                    fail_input(d_, Status::geometry, point_where(Owner::loop, li, int32_t(i)),
                               "the last vertex of %s repeats its first; loops close by themselves",
                               loop_name(li, name, sizeof name));
                fail_input(d_, Status::geometry, point_where(Owner::loop, li, int32_t(j)),
                           "vertex at %s repeats the one before it",
                           point_name(Owner::loop, li, int32_t(j), at, sizeof at));
            }
        }
        bool collinear = true;
        for (std::size_t i = 2; i < n && collinear; ++i)
            if (orient2d_sign(p[0], p[1], p[i]) != 0) collinear = false;
        if (!collinear) return;
        // On one line: either too few distinct points, or a loop folded flat.
        bool two_points = true;
        for (std::size_t i = 2; i < n && two_points; ++i) two_points = p[i] == p[0] || p[i] == p[1];
        if (two_points)
            fail_input(d_, Status::geometry, loop.start,
                       "%s has fewer than 3 distinct vertices", loop_name(li, name, sizeof name));
        fail_input(d_, Status::geometry, loop.start,
                   "%s has zero area: all its vertices lie on one line",
                   loop_name(li, name, sizeof name));
    }

    void check_feature(int32_t fi) {
        const Feature& f = d_.features[fi];
        char at[96];
        if (f.points.size() < 2)
            fail_input(d_, Status::geometry, f.start, "a feature needs at least 2 points, found %d",
                       int(f.points.size()));
        for (std::size_t i = 1; i < f.points.size(); ++i)
            if (f.points[i] == f.points[i - 1])
                fail_input(d_, Status::geometry, point_where(Owner::feature, fi, int32_t(i)),
                           "feature vertex at %s repeats the one before it",
                           point_name(Owner::feature, fi, int32_t(i), at, sizeof at));
    }

    int32_t point_count(Owner o, int32_t i) const {
        return int32_t(o == Owner::loop ? d_.loops[i].points.size() : d_.features[i].points.size());
    }

    // Consecutive segments of one loop or feature share a vertex by construction.
    bool follows(const Segment& s, const Segment& t) const {
        return s.owner == t.owner && s.index == t.index &&
               (s.first + 1) % point_count(s.owner, s.index) == t.first;
    }

    // A free end of a feature: its first or last point.
    bool feature_end(const Segment& f, Vec2 p) const {
        int32_t last = point_count(Owner::feature, f.index) - 1;
        return (f.first == 0 && p == f.a) || (f.first + 1 == last && p == f.b);
    }

    // Feature meets boundary: allowed only where a free end of the feature lies on it.
    bool feature_touch_allowed(const Segment& f, const Segment& l) const {
        for (Vec2 p : {l.a, l.b})
            if (on_closed_segment(p, f.a, f.b) && !feature_end(f, p)) return false;
        for (Vec2 p : {f.a, f.b})
            if (on_closed_segment(p, l.a, l.b) && !feature_end(f, p)) return false;
        return true;
    }

    void check_pair(const Segment& s, const Segment& t) {
        bool forward = follows(s, t);
        if (forward || follows(t, s)) {
            // They share a vertex; they must not fold back onto each other.
            Vec2 shared = forward ? s.b : s.a;
            Vec2 p = forward ? s.a : s.b;
            Vec2 q = forward ? t.b : t.a;
            // Collinear edges run the same way where their differences agree in sign on an axis;
            // comparing signs, unlike a dot product, cannot underflow.
            bool same_way = sign_of(p.x, shared.x) * sign_of(q.x, shared.x) > 0 ||
                            sign_of(p.y, shared.y) * sign_of(q.y, shared.y) > 0;
            if (orient2d_sign(shared, p, q) == 0 && same_way)
                report(s, t, Contact::overlap);
            return;
        }
        Contact c = contact(s.a, s.b, t.a, t.b);
        if (c == Contact::none) return;
        if (s.owner == Owner::feature && t.owner == Owner::feature && s.index != t.index &&
            c == Contact::touch)
            return;  // features may meet at a vertex: a junction of alignment lines
        if (c == Contact::touch && s.owner != t.owner) {
            const Segment& f = s.owner == Owner::feature ? s : t;
            const Segment& l = s.owner == Owner::feature ? t : s;
            if (feature_touch_allowed(f, l)) return;
        }
        report(s, t, c);
    }

    [[noreturn]] void report(const Segment& s, const Segment& t, Contact c) {
        // Name the later statement first: that is where the reader's eye should go.
        const Segment& late = later(s, t) ? s : t;
        const Segment& early = later(s, t) ? t : s;
        char a[96], b[96];
        point_name(late.owner, late.index, late.first, a, sizeof a);
        point_name(early.owner, early.index, early.first, b, sizeof b);
        const char* how = c == Contact::cross ? "crosses" : c == Contact::overlap ? "overlaps" : "touches";
        SourceLocation where = point_where(late.owner, late.index, late.first);
        if (late.owner == Owner::loop && early.owner == Owner::loop) {
            if (late.index == early.index)
                fail_input(d_, Status::geometry, where,
                           "loop is not simple: its segment from %s %s its segment from %s", a,
                           how, b);
            fail_input(d_, Status::geometry, where,
                       "loops %s: the segment from %s %s the segment from %s",
                       c == Contact::touch ? "touch" : "cross", a, how, b);
        }
        if (late.owner == Owner::feature && early.owner == Owner::feature)
            fail_input(d_, Status::geometry, where,
                       "feature segment from %s %s the feature segment from %s%s", a, how, b,
                       c == Contact::cross ? " (give both a common vertex where they meet)" : "");
        const Segment& f = late.owner == Owner::feature ? late : early;
        char fn[96], ln[96];
        point_name(f.owner, f.index, f.first, fn, sizeof fn);
        const Segment& l = late.owner == Owner::loop ? late : early;
        point_name(l.owner, l.index, l.first, ln, sizeof ln);
        fail_input(d_, Status::geometry, where,
                   c == Contact::cross ? "feature segment from %s crosses the boundary segment from %s"
                                       : "feature segment from %s meets the boundary segment from %s "
                                         "other than at an end of the feature",
                   fn, ln);
    }

    bool later(const Segment& s, const Segment& t) const {
        SourceLocation ws = point_where(s.owner, s.index, s.first);
        SourceLocation wt = point_where(t.owner, t.index, t.first);
        if (ws.offset != wt.offset) return ws.offset > wt.offset;
        if (s.owner != t.owner) return s.owner == Owner::feature;
        if (s.index != t.index) return s.index > t.index;
        return s.first > t.first;
    }

    // Sweep in x: each segment meets only those whose x-extent is still open.
    void check_intersections() {
        Vector<Segment> segments(m_);
        std::size_t total = 0;
        for (const Loop& l : d_.loops) total += l.points.size();
        for (const Feature& f : d_.features) total += f.points.size() - 1;
        segments.reserve(total);
        auto add = [&](Owner o, int32_t index, int32_t first, Vec2 a, Vec2 b) {
            segments.push_back({o, index, first, a, b, std::min(a.x, b.x), std::max(a.x, b.x),
                                std::min(a.y, b.y), std::max(a.y, b.y)});
        };
        for (std::size_t i = 0; i < d_.loops.size(); ++i) {
            const auto& p = d_.loops[i].points;
            for (std::size_t k = 0; k < p.size(); ++k)
                add(Owner::loop, int32_t(i), int32_t(k), p[k], p[(k + 1) % p.size()]);
        }
        for (std::size_t i = 0; i < d_.features.size(); ++i) {
            const auto& p = d_.features[i].points;
            for (std::size_t k = 0; k + 1 < p.size(); ++k)
                add(Owner::feature, int32_t(i), int32_t(k), p[k], p[k + 1]);
        }
        Vector<int32_t> order(m_);
        order.resize(segments.size());
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = int32_t(i);
        std::sort(order.begin(), order.end(), [&](int32_t a, int32_t b) {
            return segments[a].xmin != segments[b].xmin ? segments[a].xmin < segments[b].xmin : a < b;
        });
        Vector<int32_t> active(m_);
        for (int32_t si : order) {
            const Segment& s = segments[si];
            std::size_t keep = 0;
            for (int32_t ti : active) {
                const Segment& t = segments[ti];
                if (t.xmax < s.xmin) continue;  // closed for good
                active[keep++] = ti;
                if (t.ymax < s.ymin || s.ymax < t.ymin) continue;
                if (si < ti) check_pair(s, t); else check_pair(t, s);
            }
            active.resize(keep);
            active.push_back(si);
        }
    }

    // The outer loop contains every other; holes contain no loop.
    int32_t check_nesting() {
        int32_t outer = 0;
        double best = -1;
        // One power of two for all loops, from the domain's extent: comparable areas that do not
        // underflow however small the domain is.
        double x0 = HUGE_VAL, y0 = HUGE_VAL, x1 = -HUGE_VAL, y1 = -HUGE_VAL;
        for (const Loop& l : d_.loops)
            for (Vec2 p : l.points) {
                x0 = std::min(x0, p.x); y0 = std::min(y0, p.y);
                x1 = std::max(x1, p.x); y1 = std::max(y1, p.y);
            }
        int e = 0;
        std::frexp(std::max(x1 - x0, y1 - y0), &e);
        const double scale = std::ldexp(1.0, -e);
        for (std::size_t i = 0; i < d_.loops.size(); ++i) {
            double a = std::fabs(shoelace(d_.loops[i].points, scale));
            if (a > best) { best = a; outer = int32_t(i); }
        }
        char a[96], b[96];
        for (std::size_t i = 0; i < d_.loops.size(); ++i) {
            if (int32_t(i) == outer) continue;
            Vec2 p = d_.loops[i].points[0];
            if (locate(p, d_.loops[outer].points) != Side::inside)
                fail_input(d_, Status::geometry, d_.loops[i].start,
                           "%s lies outside the outer loop (%s); holes must lie inside it",
                           loop_name(int32_t(i), a, sizeof a), loop_name(outer, b, sizeof b));
            for (std::size_t j = 0; j < d_.loops.size(); ++j) {
                if (j == i || int32_t(j) == outer) continue;
                if (locate(p, d_.loops[j].points) == Side::inside)
                    fail_input(d_, Status::geometry, d_.loops[i].start,
                               "%s lies inside the hole %s; nested holes are not allowed",
                               loop_name(int32_t(i), a, sizeof a), loop_name(int32_t(j), b, sizeof b));
            }
        }
        return outer;
    }

    Side locate_in_domain(Vec2 p, int32_t outer) const {
        Side s = locate(p, d_.loops[outer].points);
        if (s != Side::inside) return s;
        for (std::size_t j = 0; j < d_.loops.size(); ++j) {
            if (int32_t(j) == outer) continue;
            Side h = locate(p, d_.loops[j].points);
            if (h == Side::boundary) return h;
            if (h == Side::inside) return Side::outside;
        }
        return Side::inside;
    }

    // No feature crosses a boundary (checked), so one point off the boundary tells where it is.
    void check_features_inside(int32_t outer) {
        for (std::size_t i = 0; i < d_.features.size(); ++i) {
            const auto& p = d_.features[i].points;
            Side side = Side::boundary;
            if (p.size() > 2) side = locate_in_domain(p[1], outer);
            for (std::size_t k = 0; k < p.size() && side == Side::boundary; k += p.size() - 1)
                side = locate_in_domain(p[k], outer);
            if (side == Side::boundary) side = locate_in_domain(0.5 * (p[0] + p[1]), outer);
            if (side == Side::outside)
                fail_input(d_, Status::geometry, d_.features[i].start,
                           "feature lies outside the domain (outside the outer loop or in a hole)");
        }
    }

    // Outer loop first and counter-clockwise, holes clockwise: the domain lies on the left.
    void normalise(int32_t outer) {
        if (outer != 0) std::rotate(d_.loops.begin(), d_.loops.begin() + outer, d_.loops.begin() + outer + 1);
        double area = 0;
        for (std::size_t i = 0; i < d_.loops.size(); ++i) {
            Loop& l = d_.loops[i];
            int want = i == 0 ? 1 : -1;
            if (orientation(l.points) != want) {
                std::reverse(l.points.begin(), l.points.end());
                std::reverse(l.marked_corner.begin(), l.marked_corner.end());
                std::reverse(l.where.begin(), l.where.end());
            }
            area += shoelace(l.points);
        }
        d_.area = area;
    }

    // The default names follow the validated order, which every output shows (issue 16).
    void name_unnamed_parts() {
        for (std::size_t i = 0; i < d_.loops.size(); ++i)
            if (!d_.loops[i].named) {
                d_.loops[i].name.clear();
                append_loop_name(d_, int32_t(i), d_.loops[i].name);
            }
        for (std::size_t j = 0; j < d_.features.size(); ++j)
            if (!d_.features[j].named) {
                d_.features[j].name.clear();
                append_feature_name(d_, int32_t(j), d_.features[j].name);
            }
    }

    // Each grade names a part by the name every output gives it, its own or loop_<i> /
    // feature_<j> in the validated order, so it is looked up only now (issue 16).
    void resolve_grades() {
        for (std::size_t k = 0; k < d_.grades.size(); ++k) {
            Grade& g = d_.grades[k];
            char quoted[256];
            quote_token(g.name.data(), g.name.size(), quoted, sizeof quoted);
            if (!(g.h > 0) || !(g.h <= kMaxCoordinate) || !(g.rate >= 1) || !std::isfinite(g.rate))
                fail_input(d_, Status::geometry, g.where, "grade %d on '%s' needs a size h > 0 and a rate g >= 1, both finite",
                           int(k), quoted);
            g.part = -1;
            for (std::size_t i = 0; i < d_.loops.size() && g.part < 0; ++i)
                if (d_.loops[i].name == g.name) g.feature = false, g.part = int32_t(i);
            for (std::size_t j = 0; j < d_.features.size() && g.part < 0; ++j)
                if (d_.features[j].name == g.name) g.feature = true, g.part = int32_t(j);
            if (g.part < 0)
                fail_input(d_, Status::geometry, g.where, "grade %d names '%s', which is no loop or feature", int(k),
                           quoted);
        }
    }

    // A layer names a loop as a grade names a part; a feature's name is refused, since a layer
    // grows from a wall on one side of it (issue 16).
    void resolve_layers() {
        for (std::size_t k = 0; k < d_.layers.size(); ++k) {
            Layer& l = d_.layers[k];
            char quoted[256];
            quote_token(l.name.data(), l.name.size(), quoted, sizeof quoted);
            if (!(l.h1 > 0) || !(l.h1 <= kMaxCoordinate) || !(l.rate >= 1) || !std::isfinite(l.rate) ||
                !(l.thickness > 0) || !(l.thickness <= kMaxCoordinate))
                fail_input(d_, Status::geometry, l.where,
                           "layer %d on '%s' needs a first height h1 > 0, a rate g >= 1 and a thickness t > 0, all finite",
                           int(k), quoted);
            l.loop = -1;
            for (std::size_t i = 0; i < d_.loops.size() && l.loop < 0; ++i)
                if (d_.loops[i].name == l.name) l.loop = int32_t(i);
            if (l.loop >= 0) continue;
            for (std::size_t j = 0; j < d_.features.size(); ++j)
                if (d_.features[j].name == l.name)
                    fail_input(d_, Status::geometry, l.where,
                               "layer %d names '%s', a feature: a boundary layer grows from a loop", int(k), quoted);
            fail_input(d_, Status::geometry, l.where, "layer %d names '%s', which is no loop", int(k), quoted);
        }
    }

    void find_corners() {
        d_.corners.clear();
        for (std::size_t li = 0; li < d_.loops.size(); ++li) {
            const Loop& l = d_.loops[li];
            std::size_t n = l.points.size(), count = 0, sharpest = 0;
            double sharpest_angle = kPi;
            for (std::size_t i = 0; i < n; ++i) {
                double angle = interior_angle_at(l.points[(i + n - 1) % n], l.points[i],
                                                 l.points[(i + 1) % n]);
                // Eq. 10, but at least one quarter: below 45 degrees it gives 0, a cusp no
                // four-sided block can have; one quarter makes it an acute block corner.
                int32_t nc = std::max<int32_t>(1, int32_t(std::lround(angle / (kPi / 2))));
                if (std::fabs(angle - kPi) > std::fabs(sharpest_angle - kPi)) {
                    sharpest_angle = angle;
                    sharpest = i;
                }
                if (nc == 2 && !l.marked_corner[i]) continue;
                d_.corners.push_back({int32_t(li), int32_t(i), angle, nc, false});
                ++count;
            }
            if (count == 0 && li > 0) {
                // A smooth hole gets one pi corner so no separatrix spirals round it (paper §7).
                d_.corners.push_back({int32_t(li), int32_t(sharpest), sharpest_angle, 2, true});
            }
        }
    }

    Domain& d_;
    std::pmr::memory_resource* m_;
};

}  // namespace

double default_size(const Domain& d) {
    double x0 = HUGE_VAL, y0 = HUGE_VAL, x1 = -HUGE_VAL, y1 = -HUGE_VAL;
    auto grow = [&](Vec2 p) {
        x0 = std::min(x0, p.x); y0 = std::min(y0, p.y);
        x1 = std::max(x1, p.x); y1 = std::max(y1, p.y);
    };
    for (const Loop& l : d.loops) for (Vec2 p : l.points) grow(p);
    for (const Feature& f : d.features) for (Vec2 p : f.points) grow(p);
    if (x0 > x1) return 0;
    return std::hypot(x1 - x0, y1 - y0) / 20;
}

void validate_domain(Domain& domain) { Validator(domain).run(); }

}  // namespace crossblock
