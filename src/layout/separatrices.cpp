// Separatrix tracing (paper §5.1, §7): seeds from trace_seeds, straight walks from trace_walk, Heun steps in the interpolated cross, all fronts advanced together by arc length; one tracer for the plane (points in it) and a surface (points in space, each step in its triangle's chart).
#include "layout/separatrices.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <queue>
#include <type_traits>
#include <utility>

#include "core/constants.hpp"
#include "core/failure.hpp"
#include "field/angles.hpp"
#include "geometry/vec3_math.hpp"
#include "layout/trace_chart.hpp"
#include "layout/trace_seeds.hpp"
#include "layout/trace_walk.hpp"

namespace crossblock {

namespace {

// The vector algebra the tracer needs for points in space, as Vec2 has it in the plane.
inline Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator*(double s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(const Vec3& a, const Vec3& b) { return space::dot(a, b); }

inline double norm(Vec2 a) { return std::sqrt(dot(a, a)); }
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
inline Vec2 unit(double a) { return {std::cos(a), std::sin(a)}; }

// The angle in [0, pi/2] between the lines along a and b.
inline double line_angle(Vec2 a, Vec2 b) { return std::atan2(std::fabs(cross(a, b)), std::fabs(dot(a, b))); }
inline double line_angle(const Vec3& a, const Vec3& b) {
    return std::atan2(space::length(space::cross(a, b)), std::fabs(dot(a, b)));
}

// A path point of the plane or of space: vertex v, a point of space, a chart point and back.
template <class P> P vertex_point(const TriMesh& m, int32_t v);
template <> Vec2 vertex_point<Vec2>(const TriMesh& m, int32_t v) { return m.vertices[std::size_t(v)]; }
template <> Vec3 vertex_point<Vec3>(const TriMesh& m, int32_t v) { return m.positions[std::size_t(v)]; }
template <class P> P from_space(const Vec3& x);
template <> Vec2 from_space<Vec2>(const Vec3& x) { return Vec2{x.x, x.y}; }
template <> Vec3 from_space<Vec3>(const Vec3& x) { return x; }
inline Vec2 to_chart(const TriMesh&, const PlacedTriangle&, Vec2 x) { return x; }  // the plane is every chart
inline Vec2 to_chart(const TriMesh& m, const PlacedTriangle& pt, const Vec3& x) { return space_to_chart(m, pt, x); }
template <class P> P from_chart(const TriMesh& m, const PlacedTriangle& pt, Vec2 x);
template <> Vec2 from_chart<Vec2>(const TriMesh&, const PlacedTriangle&, Vec2 x) { return x; }
template <> Vec3 from_chart<Vec3>(const TriMesh& m, const PlacedTriangle& pt, Vec2 x) { return chart_to_space(m, pt, x); }
// The unit vector along chart direction `angle` of pt, as a path vector.
template <class P> P way(const TriMesh& m, const PlacedTriangle& pt, double angle);
template <> Vec2 way<Vec2>(const TriMesh&, const PlacedTriangle&, double angle) { return unit(angle); }
template <> Vec3 way<Vec3>(const TriMesh& m, const PlacedTriangle& pt, double angle) {
    return chart_direction_in_space(m, pt, angle);
}
// Line l's path: its points in the plane, or in space on a surface.
inline std::pmr::vector<Vec2>& path_of(Separatrix& l, Vec2*) { return l.points; }
inline std::pmr::vector<Vec3>& path_of(Separatrix& l, Vec3*) { return l.space_points; }
inline const std::pmr::vector<Vec2>& path_of(const Separatrix& l, Vec2*) { return l.points; }
inline const std::pmr::vector<Vec3>& path_of(const Separatrix& l, Vec3*) { return l.space_points; }

template <class P>
double mean_edge(const TriMesh& m, int32_t t) {
    const P a = vertex_point<P>(m, m.triangles[3 * std::size_t(t)]), b = vertex_point<P>(m, m.triangles[3 * std::size_t(t) + 1]),
            c = vertex_point<P>(m, m.triangles[3 * std::size_t(t) + 2]);
    return (norm(b - a) + norm(c - b) + norm(a - c)) / 3;
}

// The cross of a regular triangle at chart point x of pt: each vertex's representative nearest
// the heading, interpolated barycentrically (clamped to the triangle); the angle nearest the
// heading. Angles in pt's chart (trace_chart.hpp: the crosses in the unfolded triangle).
double cross_direction(const TriMesh& m, const CrossField& f, const PlacedTriangle& pt, Vec2 x, double heading) {
    const Vec2 a = pt.p[0], b = pt.p[1], c = pt.p[2];
    const double area = cross(b - a, c - a);
    double w0 = cross(b - x, c - x) / area, w1 = cross(c - x, a - x) / area, w2 = cross(a - x, b - x) / area;
    w0 = std::max(0.0, w0);
    w1 = std::max(0.0, w1);
    w2 = std::max(0.0, w2);
    const double sum = w0 + w1 + w2;
    if (!(sum > 0)) {
        w0 = w1 = w2 = 1.0 / 3;
    } else {
        w0 /= sum;
        w1 /= sum;
        w2 /= sum;
    }
    const double t0 = nearest_representative(cross_in_chart(m, f, pt, 0, heading), heading);
    const double t1 = nearest_representative(cross_in_chart(m, f, pt, 1, heading), heading);
    const double t2 = nearest_representative(cross_in_chart(m, f, pt, 2, heading), heading);
    return nearest_representative(w0 * t0 + w1 * t1 + w2 * t2, heading);
}

// Segment p + u (q - p) against a + v (b - a); true with u, v in [0, 1] where they cross.
bool segments_cross(Vec2 p, Vec2 q, Vec2 a, Vec2 b, double& u, double& v) {
    const Vec2 r = q - p, s = b - a, w = a - p;
    const double den = cross(r, s);
    if (den == 0) return false;  // parallel: a touch along a line is left to the next step
    u = cross(w, s) / den;
    v = cross(w, r) / den;
    return u >= 0 && u <= 1 && v >= 0 && v <= 1;
}

struct IndexEntry {
    int32_t line, segment, next;
};

// P is Vec2 in the plane and Vec3 on a surface: the type of the path points. Every test
// between paths is made in one triangle's chart (trace_chart.hpp), which in the plane is the
// plane itself, so the planar tracer is this one with nothing moved between charts.
template <class P>
class Tracer {
    struct Front {
        P pos;
        int32_t triangle = -1;
        double heading = 0;  // radians, in the triangle's own chart
        P way;               // the heading as a path vector (comparable between fronts)
        double step = 0;     // the last step length
        bool done = false;
        int64_t steps = 0;
    };

public:
    Tracer(const TriMesh& mesh, const CrossField& field, const SeparatrixOptions& options, std::pmr::memory_resource* memory)
        : m_(mesh), f_(field), o_(options), mem_(memory), out_(memory), fronts_(memory), head_(memory),
          entries_(memory), passed_(memory), scratch_(memory), tail_(memory), first_way_(memory),
          tail_triangles_(memory) {}

    Separatrices run() {
        const int32_t nt = m_.triangle_count();
        head_.assign(std::size_t(nt), -1);
        max_length_ = o_.max_length * 2 * box_extent();
        double min_edge = HUGE_VAL;
        for (int32_t t = 0; t < nt; ++t) min_edge = std::min(min_edge, mean_edge<P>(m_, t));
        const double min_step = o_.step * min_edge;
        if (!(min_step > 0) || !(max_length_ > 0)) {
            if (f_.singularities.empty() && f_.corners.empty()) return std::move(out_);
        }
        max_steps_ = int64_t(std::min(1e9, 2 * max_length_ / std::max(min_step, 1e-300))) + 10000;

        std::pmr::vector<SeparatrixSeed> seeds(mem_);
        separatrix_seeds(m_, f_, seeds);
        for (const SeparatrixSeed& s : seeds) {
            Separatrix line(mem_);
            line.source = s.source_kind == 0 ? SeparatrixSource::singularity : SeparatrixSource::corner;
            line.source_index = s.source_index;
            line.direction = s.direction;
            const P at = start_point(s);
            push_point(line, at, s.triangle);
            out_.lines.push_back(std::move(line));
            Front fr;
            fr.pos = at;
            fr.triangle = s.triangle;
            fr.heading = s.direction;
            if (s.triangle >= 0) fr.way = way<P>(m_, own_chart(m_, s.triangle), s.direction);
            first_way_.push_back(fr.way);
            fr.done = s.triangle < 0;
            fronts_.push_back(fr);
        }
        for (std::size_t i = 0; i < fronts_.size(); ++i)
            if (!fronts_[i].done) queue_.push({0.0, int32_t(i)});
        do {
            while (!queue_.empty()) {
                const int32_t a = queue_.top().second;
                queue_.pop();
                if (fronts_[std::size_t(a)].done) continue;
                step(a);
                if (!fronts_[std::size_t(a)].done) queue_.push({out_.lines[std::size_t(a)].length, a});
            }
        } while (snap_narrow_pair());
        for (const Separatrix& l : out_.lines) {
            out_.spirals_cut += l.end == SeparatrixEnd::length_limit;
            out_.t_junctions += l.end == SeparatrixEnd::t_junction;
            out_.withdrawn += l.end == SeparatrixEnd::withdrawn;
            out_.narrow_snaps += l.end == SeparatrixEnd::singularity;
        }
        return std::move(out_);
    }

private:
    static constexpr bool is_space = std::is_same<P, Vec3>::value;

    std::pmr::vector<P>& path(Separatrix& l) const { return path_of(l, static_cast<P*>(nullptr)); }
    const std::pmr::vector<P>& path(const Separatrix& l) const { return path_of(l, static_cast<P*>(nullptr)); }

    P start_point(const SeparatrixSeed& s) const;

    // Half the perimeter of the mesh's bounding box (in space: the sum of its three sides).
    double box_extent() const;

    // The walk from path point p to path point q, both in (or by) triangle t, in t's chart.
    SegmentWalk walk_points(int32_t t, const P& p, const P& q, std::pmr::vector<int32_t>* passed) const {
        const PlacedTriangle pt = own_chart(m_, t);
        return walk_in_chart(m_, f_.edges, &f_, pt, to_chart(m_, pt, p), to_chart(m_, pt, q), passed);
    }

    void register_segment(int32_t line, int32_t segment) {
        int32_t last = -1;
        for (int32_t t : passed_) {
            if (t == last) continue;
            last = t;
            entries_.push_back({line, segment, head_[std::size_t(t)]});
            head_[std::size_t(t)] = int32_t(entries_.size() - 1);
        }
    }

    // Line l's path grows by x, which lies in (or on the edge of) triangle `triangle`; on a
    // surface the triangle is kept beside it (Separatrix::space_triangles).
    void push_point(Separatrix& l, const P& x, int32_t triangle) {
        path(l).push_back(x);
        if (is_space) l.space_triangles.push_back(triangle);
    }
    void resize_path(Separatrix& l, std::size_t n) {
        path(l).resize(n);
        if (is_space) l.space_triangles.resize(n);
    }

    // Appends x (in triangle `triangle`) to line a as a regular point of the path (registered
    // for the others).
    void append(int32_t a, const P& x, int32_t triangle) {
        Separatrix& l = out_.lines[std::size_t(a)];
        l.length += norm(x - path(l).back());
        push_point(l, x, triangle);
        register_segment(a, int32_t(path(l).size()) - 2);
    }

    void step(int32_t a) {
        Front& fr = fronts_[std::size_t(a)];
        Separatrix& line = out_.lines[std::size_t(a)];
        if (++fr.steps > max_steps_)
            fail(Status::internal, SourceLocation{}, "separatrix %d did not end after %lld steps", int(a),
                 (long long)fr.steps);
        const int32_t t = fr.triangle;
        const P p = fr.pos;
        const double h = o_.step * mean_edge<P>(m_, t);
        // The step is made in t's own chart: a Heun step in the crosses expressed there, the
        // walk unfolding the triangles it enters into that chart.
        const PlacedTriangle chart = own_chart(m_, t);
        const Vec2 c = to_chart(m_, chart, p);
        double dir = fr.heading;
        if (f_.triangle_k[std::size_t(t)] == 0) {
            const double d1 = cross_direction(m_, f_, chart, c, fr.heading);
            const SegmentWalk pre = walk_in_chart(m_, f_.edges, &f_, chart, c, c + h * unit(d1), nullptr);
            const double d2 = f_.triangle_k[std::size_t(pre.triangle)] == 0
                                  ? cross_direction(m_, f_, pre.placed, pre.end, d1)
                                  : d1;
            dir = d1 + 0.5 * reduce_quarter(d2 - d1);
        }
        const Vec2 qc = c + h * unit(dir);
        if (!(norm(qc - c) > 0))
            fail(Status::internal, SourceLocation{}, "separatrix %d cannot advance at (%g, %g)", int(a), p.x, p.y);
        const P step_way = way<P>(m_, chart, dir);
        passed_.clear();
        const SegmentWalk w = walk_in_chart(m_, f_.edges, &f_, chart, c, qc, &passed_);
        const P end = from_chart<P>(m_, w.placed, w.end);  // the step's end, or the landing point on a cut edge
        const Vec2 end_c = to_chart(m_, chart, end);
        const P seg = end - p;
        const double seg2 = dot(seg, seg);

        // (b) the first crossing of another path (or this one's, but its last two segments).
        int32_t hit_line = -1, hit_segment = -1;
        double hit_u = HUGE_VAL, hit_v = 0;
        const int32_t own_points = int32_t(path(line).size());
        int32_t join_line = -1;
        double join_u = HUGE_VAL;
        const double join_radius = o_.join * mean_edge<P>(m_, t);
        {
            int32_t last = -1;
            for (int32_t tri : passed_) {
                if (tri == last) continue;
                last = tri;
                for (int32_t k = head_[std::size_t(tri)]; k >= 0; k = entries_[std::size_t(k)].next) {
                    const IndexEntry& e = entries_[std::size_t(k)];
                    if (e.line == a && e.segment >= own_points - 3) continue;
                    const Separatrix& other = out_.lines[std::size_t(e.line)];
                    if (e.segment + 1 >= int32_t(path(other).size())) continue;  // cut away by a join
                    const Front& of = fronts_[std::size_t(e.line)];
                    if (e.line != a && !of.done && e.segment + 2 == int32_t(path(other).size()) &&
                        dot(step_way, of.way) < -0.5 && seg2 > 0) {
                        // Head-on with a moving front that the step passes close by: joined at its tip.
                        const P tip = path(other).back();
                        const double u = dot(tip - p, seg) / seg2;
                        if (u > 1e-9 && u <= 1 && norm(p + u * seg - tip) < join_radius &&
                            (u < join_u || (u == join_u && e.line < join_line))) {
                            join_u = u;
                            join_line = e.line;
                        }
                    }
                    double u, v;
                    if (!segments_cross(c, end_c, to_chart(m_, chart, path(other)[std::size_t(e.segment)]),
                                        to_chart(m_, chart, path(other)[std::size_t(e.segment) + 1]), u, v))
                        continue;
                    if (u < 1e-9) continue;  // where this step starts: passed already
                    if (u < hit_u || (u == hit_u && (e.line < hit_line || (e.line == hit_line && e.segment < hit_segment)))) {
                        hit_u = u;
                        hit_v = v;
                        hit_line = e.line;
                        hit_segment = e.segment;
                    }
                }
            }
        }
        // Both end at the midpoint of the other's tip and this step's nearest point to it, or
        // at the tip, whichever the two reach without leaving the domain or crossing another
        // path; if neither, there is no join.
        bool at_midpoint = false;
        if (join_line >= 0 && join_u <= hit_u) {
            const P tip = path(out_.lines[std::size_t(join_line)]).back();
            const int32_t tip_triangle = fronts_[std::size_t(join_line)].triangle;
            const P mid = 0.5 * (tip + (p + join_u * seg));
            at_midpoint = norm(mid - tip) > 0 && clear_path(t, p, mid, a, join_line) &&
                          clear_path(tip_triangle, tip, mid, a, join_line);
            if (!at_midpoint && !clear_path(t, p, tip, a, join_line)) join_line = -1;
        }
        if (join_line >= 0 && join_u <= hit_u) {
            Separatrix& other = out_.lines[std::size_t(join_line)];
            const P tip = path(other).back();
            P meet = tip;
            if (at_midpoint) {
                meet = 0.5 * (tip + (p + join_u * seg));
                passed_.clear();
                const int32_t there =
                    walk_points(fronts_[std::size_t(join_line)].triangle, tip, meet, &passed_).triangle;
                other.length += norm(meet - tip);
                push_point(other, meet, there);
                register_segment(join_line, int32_t(path(other).size()) - 2);
            }
            passed_.clear();
            append(a, meet, walk_points(t, p, meet, &passed_).triangle);
            line.end = SeparatrixEnd::joined;
            line.end_ref = join_line;
            other.end = SeparatrixEnd::joined;
            other.end_ref = a;
            fr.done = true;
            fronts_[std::size_t(join_line)].done = true;
            return;
        }
        if (hit_line >= 0) {
            Separatrix& other = out_.lines[std::size_t(hit_line)];
            const P oa = path(other)[std::size_t(hit_segment)], ob = path(other)[std::size_t(hit_segment) + 1];
            const P x = oa + hit_v * (ob - oa);
            Front& of = fronts_[std::size_t(hit_line)];
            const double reach = 1.5 * std::max(h, of.step);
            if (hit_line != a && !of.done && norm(path(other).back() - x) <= reach &&
                dot(step_way, of.way) < -0.5) {
                join(a, hit_line, hit_segment, hit_v, x, w.triangle);
                return;
            }
            if (runs_along(a, hit_line, hit_segment, x, 2 * mean_edge<P>(m_, t))) {
                withdraw(a);
                return;
            }
            append(a, x, w.triangle);  // x lies on this step, a part of a triangle away at most
            line.end = SeparatrixEnd::t_junction;
            line.end_ref = hit_line;
            line.end_segment = hit_segment;
            line.end_param = hit_v;
            fr.done = true;
            return;
        }

        // (a) a loop or feature edge.
        if (w.hit_cut) {
            if (seg2 > 0 && landing_angle(w.edge, seg) < o_.shallow_landing) {
                withdraw(a);
                return;
            }
            append(a, end, w.triangle);
            line.end = SeparatrixEnd::boundary;
            line.end_ref = w.edge;
            line.end_param = w.edge_param;
            fr.done = true;
            return;
        }

        append(a, end, w.triangle);
        fr.pos = end;
        fr.triangle = w.triangle;
        // The heading carried from the walk's chart into the new triangle's own.
        const PlacedTriangle there = own_chart(m_, w.triangle);
        fr.heading = carry_direction(w.placed, there, dir);
        fr.way = way<P>(m_, there, fr.heading);
        fr.step = h;
        // (c) a spiral.
        if (line.length > max_length_) {
            line.end = SeparatrixEnd::length_limit;
            fr.done = true;
        }
    }

    // The nearest point of line l's path to x: its distance, and where (segment, param).
    double distance_to_path(const Separatrix& l, const P& x, int32_t& segment, double& param) const {
        double best = HUGE_VAL;
        for (std::size_t i = 0; i + 1 < path(l).size(); ++i) {
            const P a = path(l)[i], d = path(l)[i + 1] - a;
            const double d2 = dot(d, d);
            const double u = d2 > 0 ? std::min(1.0, std::max(0.0, dot(x - a, d) / d2)) : 0.0;
            const double r = norm(a + u * d - x);
            if (r < best) best = r, segment = int32_t(i), param = u;
        }
        return best;
    }

    // Narrow blocks (paper §7, issue 2): a trace a that passes a singular point s closer than
    // SeparatrixOptions::narrow, while a separatrix b of s passes as close to a's start, runs
    // side by side with b: they are one field line. a is cut where it comes nearest s and goes
    // straight to it, b gives way, and the traces that had stopped on either part go on. One pair at
    // a time, singularities and lines in index order; false when there is none.
    bool snap_narrow_pair() {
        const int32_t lines = int32_t(out_.lines.size());
        for (int32_t s = 0; s < int32_t(f_.singularities.size()); ++s) {
            const Singularity& sing = f_.singularities[std::size_t(s)];
            const P c = from_space<P>(sing.at);
            const double reach = o_.narrow * mean_edge<P>(m_, sing.triangle);
            for (int32_t a = 0; a < lines; ++a) {
                const Separatrix& la = out_.lines[std::size_t(a)];
                if (la.end == SeparatrixEnd::withdrawn || la.end == SeparatrixEnd::joined || path(la).size() < 2)
                    continue;
                if (la.source == SeparatrixSource::singularity && la.source_index == s) continue;
                if (la.end == SeparatrixEnd::singularity) continue;  // a snap is final
                // Side by side for a while: not a trace that starts next to s (from a corner
                // s hugs, say). Two singular points may be closer.
                const double apart = la.source == SeparatrixSource::singularity ? 2.5 * reach : 3 * reach;
                if (!(norm(path(la).front() - c) > apart)) continue;
                int32_t segment = -1;
                double param = 0;
                if (!(distance_to_path(la, c, segment, param) < reach)) continue;
                const P past = path(la)[std::size_t(segment) + 1] - path(la)[std::size_t(segment)];
                int32_t partner = -1;
                double nearest = reach;
                for (int32_t b = 0; b < lines; ++b) {
                    const Separatrix& lb = out_.lines[std::size_t(b)];
                    if (b == a || lb.source != SeparatrixSource::singularity || lb.source_index != s ||
                        lb.end == SeparatrixEnd::withdrawn || lb.end == SeparatrixEnd::joined ||
                        lb.end == SeparatrixEnd::singularity)
                        continue;
                    int32_t seg_b;
                    double param_b;
                    // Head-on: b leaves s the way a comes past it.
                    if (!(dot(past, first_way_[std::size_t(b)]) < -std::cos(kPi / 4) * norm(past))) continue;
                    const double r = distance_to_path(lb, path(la).front(), seg_b, param_b);
                    if (r < nearest && side_by_side(la, segment, lb, 2 * reach)) nearest = r, partner = b;
                }
                if (partner < 0 || !splice(a, partner, segment, reach)) continue;
                return true;
            }
        }
        return false;
    }

    // The straight walk from p (in triangle t) to q stays in the domain and crosses no path but
    // those of lines a and b.
    bool clear_path(int32_t t, const P& p, const P& q, int32_t a, int32_t b) {
        scratch_.clear();
        const SegmentWalk w = walk_points(t, p, q, &scratch_);
        const PlacedTriangle chart = own_chart(m_, t);
        const Vec2 pc = to_chart(m_, chart, p), qc = to_chart(m_, chart, q);
        if (w.hit_cut) return false;
        for (int32_t tri : scratch_) {
            for (int32_t k = head_[std::size_t(tri)]; k >= 0; k = entries_[std::size_t(k)].next) {
                const IndexEntry& e = entries_[std::size_t(k)];
                if (e.line == a || e.line == b) continue;
                const Separatrix& other = out_.lines[std::size_t(e.line)];
                if (e.segment + 1 >= int32_t(path(other).size())) continue;
                double u, v;
                if (segments_cross(pc, qc, to_chart(m_, chart, path(other)[std::size_t(e.segment)]),
                                   to_chart(m_, chart, path(other)[std::size_t(e.segment) + 1]), u, v) &&
                    u > 1e-9)
                    return false;
            }
        }
        return true;
    }

    // Every point of a up to point `last` lies within `gap` of b's path.
    bool side_by_side(const Separatrix& a, int32_t last, const Separatrix& b, double gap) const {
        int32_t segment;
        double param;
        for (int32_t i = 0; i <= last; ++i)
            if (!(distance_to_path(b, path(a)[std::size_t(i)], segment, param) < gap)) return false;
        return true;
    }

    // Line a, which passes b's singular point after its point `passed`, takes b's way into
    // it: a up to its point nearest b's point j (the first 2 x reach out), a short step
    // across, then b's path back to the singular point, so a arrives along b's star direction.
    // b withdraws. False, changing nothing, when the step across is long or crosses a path.
    bool splice(int32_t a, int32_t b, int32_t passed, double reach) {
        const Separatrix& lb = out_.lines[std::size_t(b)];
        const P c = path(lb).front();
        std::size_t j = 1;
        while (j + 1 < path(lb).size() && norm(path(lb)[j] - c) < 2 * reach) ++j;
        const Separatrix& la = out_.lines[std::size_t(a)];
        std::size_t i = 0;
        for (std::size_t k = 1; k <= std::size_t(passed); ++k)
            if (norm(path(la)[k] - path(lb)[j]) < norm(path(la)[i] - path(lb)[j])) i = k;
        if (!(norm(path(la)[i] - path(lb)[j]) < 2 * reach)) return false;
        // The walk out along b's first j segments gives the triangle of b's point j.
        int32_t t = f_.singularities[std::size_t(lb.source_index)].triangle;
        for (std::size_t k = 0; k < j; ++k) t = walk_points(t, path(lb)[k], path(lb)[k + 1], nullptr).triangle;
        if (!clear_path(t, path(lb)[j], path(la)[i], a, b)) return false;

        const int32_t s = lb.source_index;
        tail_.assign(path(lb).begin(), path(lb).begin() + std::ptrdiff_t(j) + 1);
        if (is_space) tail_triangles_.assign(lb.space_triangles.begin(), lb.space_triangles.begin() + std::ptrdiff_t(j) + 1);
        withdraw(b);
        Separatrix& l = out_.lines[std::size_t(a)];
        resize_path(l, i + 1);
        for (std::size_t k = j + 1; k-- > 0;) push_point(l, tail_[k], is_space ? tail_triangles_[k] : -1);
        // The new segments go into the index, walked out from the singular triangle.
        t = f_.singularities[std::size_t(s)].triangle;
        for (std::size_t k = 0; k < j; ++k) {
            passed_.clear();
            t = walk_points(t, tail_[k], tail_[k + 1], &passed_).triangle;
            register_segment(a, int32_t(i + j - k));
        }
        passed_.clear();
        walk_points(t, tail_[j], path(l)[i], &passed_);
        register_segment(a, int32_t(i));
        l.length = 0;
        for (std::size_t k = 1; k < path(l).size(); ++k) l.length += norm(path(l)[k] - path(l)[k - 1]);
        l.end = SeparatrixEnd::singularity;
        l.end_ref = s;
        l.end_segment = -1;
        l.end_param = 0;
        fronts_[std::size_t(a)].done = true;
        resume_stopped_on(a, int32_t(i));
        return true;
    }

    // Line a, about to stop at x on segment `segment` of line b, meets b at under
    // SeparatrixOptions::shallow_landing: both measured as chords `span` long, so a join's
    // jog in b does not pass for a crossing. Then a runs along b: they are one field line.
    bool runs_along(int32_t a, int32_t b, int32_t segment, const P& x, double span) const {
        const auto& pb = path(out_.lines[std::size_t(b)]);
        std::size_t back = std::size_t(segment), ahead = std::size_t(segment) + 1;
        while (back > 0 && norm(pb[back] - x) < span) --back;
        while (ahead + 1 < pb.size() && norm(pb[ahead] - x) < span) ++ahead;
        const auto& pa = path(out_.lines[std::size_t(a)]);
        std::size_t from = pa.size() - 1;
        while (from > 0 && norm(pa[from] - x) < span) --from;
        const P along = pb[ahead] - pb[back], in = x - pa[from];
        if (!(dot(along, along) > 0) || !(dot(in, in) > 0)) return false;
        return line_angle(along, in) < o_.shallow_landing;
    }

    // The angle in [0, pi/2] between a step along d and mesh edge e.
    double landing_angle(int32_t e, const P& d) const {
        const P t = vertex_point<P>(m_, f_.edges.edge_vertices[2 * std::size_t(e)]) -
                    vertex_point<P>(m_, f_.edges.edge_vertices[2 * std::size_t(e) + 1]);
        return line_angle(t, d);
    }

    // Line a ran along a boundary or another line into it: it goes, and every trace that
    // stopped on it goes on.
    void withdraw(int32_t a) {
        Separatrix& line = out_.lines[std::size_t(a)];
        resize_path(line, 1);  // its index entries are stale from now on
        line.length = 0;
        line.end = SeparatrixEnd::withdrawn;
        fronts_[std::size_t(a)].done = true;
        resume_stopped_on(a, 0);
    }

    // Traces that stopped on line a at segment `from` or later step back and go on.
    void resume_stopped_on(int32_t a, int32_t from) {
        for (int32_t i = 0; i < int32_t(out_.lines.size()); ++i) {
            Separatrix& l = out_.lines[std::size_t(i)];
            if (l.end != SeparatrixEnd::t_junction || l.end_ref != a || l.end_segment < from) continue;
            // The front still stands where its last step began.
            l.length -= norm(path(l).back() - path(l)[path(l).size() - 2]);
            resize_path(l, path(l).size() - 1);
            l.end = SeparatrixEnd::boundary;
            l.end_ref = l.end_segment = -1;
            l.end_param = 0;
            fronts_[std::size_t(i)].done = false;
            queue_.push({l.length, i});
            resume_stopped_on(i, int32_t(path(l).size()) - 1);
        }
    }

    // Line a ran head-on into the moving front b at x on b's segment: b is cut back to x and
    // both end there. T-junctions on b's discarded tip move onto its new last segment.
    void join(int32_t a, int32_t b, int32_t segment, double v, const P& x, int32_t triangle) {
        Separatrix& lb = out_.lines[std::size_t(b)];
        resize_path(lb, std::size_t(segment) + 1);
        push_point(lb, x, triangle);
        lb.length = 0;
        for (std::size_t i = 1; i < path(lb).size(); ++i) lb.length += norm(path(lb)[i] - path(lb)[i - 1]);
        for (std::size_t i = 0; i < out_.lines.size(); ++i) {
            Separatrix& l = out_.lines[i];
            if (l.end != SeparatrixEnd::t_junction || l.end_ref != b || l.end_segment < segment) continue;
            if (l.end_segment == segment && l.end_param <= v) {
                l.end_param = v > 0 ? l.end_param / v : 0.0;
            } else {
                l.end_segment = segment;
                const P oa = path(lb)[std::size_t(segment)], d = x - oa;
                const double d2 = dot(d, d);
                double u = d2 > 0 ? dot(path(l).back() - oa, d) / d2 : 0.0;
                l.end_param = std::min(1.0, std::max(0.0, u));
            }
            l.end_param = std::min(1.0, std::max(0.0, l.end_param));
            const P oa = path(lb)[std::size_t(segment)];
            path(l).back() = oa + l.end_param * (x - oa);
        }
        append(a, x, triangle);
        Separatrix& la = out_.lines[std::size_t(a)];
        la.end = SeparatrixEnd::joined;
        la.end_ref = b;
        lb.end = SeparatrixEnd::joined;
        lb.end_ref = a;
        fronts_[std::size_t(a)].done = true;
        fronts_[std::size_t(b)].done = true;
    }

    const TriMesh& m_;
    const CrossField& f_;
    SeparatrixOptions o_;
    std::pmr::memory_resource* mem_;
    Separatrices out_;
    std::pmr::vector<Front> fronts_;
    std::pmr::vector<int32_t> head_;
    std::pmr::vector<IndexEntry> entries_;
    std::pmr::vector<int32_t> passed_;
    std::pmr::vector<int32_t> scratch_;
    std::pmr::vector<P> tail_;       // a partner's path, while a snap splices it
    std::pmr::vector<P> first_way_;  // per line, the direction of its first step
    std::pmr::vector<int32_t> tail_triangles_;  // on a surface, tail_'s triangles
    using Key = std::pair<double, int32_t>;
    std::priority_queue<Key, std::pmr::vector<Key>, std::greater<Key>> queue_{std::greater<Key>{},
                                                                           std::pmr::vector<Key>(mem_)};
    double max_length_ = 0;
    int64_t max_steps_ = 0;
};

template <>
Vec2 Tracer<Vec2>::start_point(const SeparatrixSeed& s) const { return s.at; }
template <>
Vec3 Tracer<Vec3>::start_point(const SeparatrixSeed& s) const { return s.space_at; }

template <>
double Tracer<Vec2>::box_extent() const {
    double xmin = HUGE_VAL, xmax = -HUGE_VAL, ymin = HUGE_VAL, ymax = -HUGE_VAL;
    for (const Vec2& v : m_.vertices) {
        xmin = std::min(xmin, v.x);
        xmax = std::max(xmax, v.x);
        ymin = std::min(ymin, v.y);
        ymax = std::max(ymax, v.y);
    }
    return (xmax - xmin) + (ymax - ymin);
}
template <>
double Tracer<Vec3>::box_extent() const {
    double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (const Vec3& v : m_.positions) {
        const double c[3] = {v.x, v.y, v.z};
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], c[k]), hi[k] = std::max(hi[k], c[k]);
    }
    return (hi[0] - lo[0]) + (hi[1] - lo[1]) + (hi[2] - lo[2]);
}

}  // namespace

Separatrices trace_separatrices(const TriMesh& mesh, const CrossField& field, const SeparatrixOptions& options,
                                std::pmr::memory_resource* memory) {
    if (mesh.is_surface()) return Tracer<Vec3>(mesh, field, options, memory).run();
    return Tracer<Vec2>(mesh, field, options, memory).run();
}

}  // namespace crossblock
