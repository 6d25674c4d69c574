// Separatrix tracing (paper §5.1, §7): seeds from trace_seeds, straight walks from trace_walk, Heun steps in the interpolated cross, all fronts advanced together by arc length.
#include "layout/separatrices.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <queue>
#include <utility>

#include "core/failure.hpp"
#include "field/angles.hpp"
#include "layout/trace_seeds.hpp"
#include "layout/trace_walk.hpp"

namespace crossblock {

namespace {

inline Vec2 pv(const TriMesh& m, int32_t v) { return m.vertices[std::size_t(v)]; }
inline double norm(Vec2 a) { return std::sqrt(dot(a, a)); }
inline Vec2 unit(double a) { return {std::cos(a), std::sin(a)}; }

double mean_edge(const TriMesh& m, int32_t t) {
    const Vec2 a = pv(m, m.triangles[3 * std::size_t(t)]), b = pv(m, m.triangles[3 * std::size_t(t) + 1]),
               c = pv(m, m.triangles[3 * std::size_t(t) + 2]);
    return (norm(b - a) + norm(c - b) + norm(a - c)) / 3;
}

// The cross of a regular triangle at x: each vertex's representative nearest the heading,
// interpolated barycentrically (clamped to the triangle); the angle nearest the heading.
double cross_direction(const TriMesh& m, const CrossField& f, int32_t t, Vec2 x, double heading) {
    const int32_t v0 = m.triangles[3 * std::size_t(t)], v1 = m.triangles[3 * std::size_t(t) + 1],
                  v2 = m.triangles[3 * std::size_t(t) + 2];
    const Vec2 a = pv(m, v0), b = pv(m, v1), c = pv(m, v2);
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
    const double t0 = nearest_representative(f.theta[std::size_t(v0)], heading);
    const double t1 = nearest_representative(f.theta[std::size_t(v1)], heading);
    const double t2 = nearest_representative(f.theta[std::size_t(v2)], heading);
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

struct Front {
    Vec2 pos;
    int32_t triangle = -1;
    double heading = 0;  // radians
    double step = 0;     // the last step length
    bool done = false;
    int64_t steps = 0;
};

struct IndexEntry {
    int32_t line, segment, next;
};

class Tracer {
public:
    Tracer(const TriMesh& mesh, const CrossField& field, const SeparatrixOptions& options, std::pmr::memory_resource* memory)
        : m_(mesh), f_(field), o_(options), mem_(memory), out_(memory), fronts_(memory), head_(memory),
          entries_(memory), passed_(memory), scratch_(memory) {}

    Separatrices run() {
        const int32_t nt = m_.triangle_count();
        head_.assign(std::size_t(nt), -1);
        double xmin = HUGE_VAL, xmax = -HUGE_VAL, ymin = HUGE_VAL, ymax = -HUGE_VAL;
        for (const Vec2& v : m_.vertices) {
            xmin = std::min(xmin, v.x);
            xmax = std::max(xmax, v.x);
            ymin = std::min(ymin, v.y);
            ymax = std::max(ymax, v.y);
        }
        max_length_ = o_.max_length * 2 * ((xmax - xmin) + (ymax - ymin));
        double min_edge = HUGE_VAL;
        for (int32_t t = 0; t < nt; ++t) min_edge = std::min(min_edge, mean_edge(m_, t));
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
            line.points.push_back(s.at);
            out_.lines.push_back(std::move(line));
            Front fr;
            fr.pos = s.at;
            fr.triangle = s.triangle;
            fr.heading = s.direction;
            fr.done = s.triangle < 0;
            fronts_.push_back(fr);
        }
        using Key = std::pair<double, int32_t>;
        std::priority_queue<Key, std::pmr::vector<Key>, std::greater<Key>> queue{std::greater<Key>{}, std::pmr::vector<Key>(mem_)};
        for (std::size_t i = 0; i < fronts_.size(); ++i)
            if (!fronts_[i].done) queue.push({0.0, int32_t(i)});
        while (!queue.empty()) {
            const int32_t a = queue.top().second;
            queue.pop();
            if (fronts_[std::size_t(a)].done) continue;
            step(a);
            if (!fronts_[std::size_t(a)].done) queue.push({out_.lines[std::size_t(a)].length, a});
        }
        for (const Separatrix& l : out_.lines) {
            out_.spirals_cut += l.end == SeparatrixEnd::length_limit;
            out_.t_junctions += l.end == SeparatrixEnd::t_junction;
        }
        return std::move(out_);
    }

private:
    int32_t singularity_of(int32_t t) const {
        auto it = std::lower_bound(f_.singularities.begin(), f_.singularities.end(), t,
                                   [](const Singularity& s, int32_t tri) { return s.triangle < tri; });
        if (it == f_.singularities.end() || it->triangle != t) return -1;
        return int32_t(it - f_.singularities.begin());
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

    // Appends x to line a as a regular point of the path (registered for the others).
    void append(int32_t a, Vec2 x) {
        Separatrix& l = out_.lines[std::size_t(a)];
        l.length += norm(x - l.points.back());
        l.points.push_back(x);
        register_segment(a, int32_t(l.points.size()) - 2);
    }

    void step(int32_t a) {
        Front& fr = fronts_[std::size_t(a)];
        Separatrix& line = out_.lines[std::size_t(a)];
        if (++fr.steps > max_steps_)
            fail(Status::internal, SourceLocation{}, "separatrix %d did not end after %lld steps", int(a),
                 (long long)fr.steps);
        const int32_t t = fr.triangle;
        const Vec2 p = fr.pos;
        const double h = o_.step * mean_edge(m_, t);
        double dir = fr.heading;
        if (f_.triangle_k[std::size_t(t)] == 0) {
            const double d1 = cross_direction(m_, f_, t, p, fr.heading);
            const SegmentWalk pre = walk_segment(m_, f_.edges, t, p, p + h * unit(d1), nullptr);
            const double d2 = f_.triangle_k[std::size_t(pre.triangle)] == 0
                                  ? cross_direction(m_, f_, pre.triangle, pre.end, d1)
                                  : d1;
            dir = d1 + 0.5 * reduce_quarter(d2 - d1);
        }
        const Vec2 q = p + h * unit(dir);
        if (!(norm(q - p) > 0))
            fail(Status::internal, SourceLocation{}, "separatrix %d cannot advance at (%g, %g)", int(a), p.x, p.y);
        passed_.clear();
        const SegmentWalk w = walk_segment(m_, f_.edges, t, p, q, &passed_);
        const Vec2 end = w.end;  // q, or the landing point on a cut edge
        const Vec2 seg = end - p;
        const double seg2 = dot(seg, seg);

        // (b) capture by a singular triangle the step passes through.
        int32_t capture = -1;
        double capture_u = HUGE_VAL;
        {
            int32_t last = -1;
            for (int32_t tri : passed_) {
                if (tri == last || f_.triangle_k[std::size_t(tri)] == 0) continue;
                last = tri;
                const int32_t s = singularity_of(tri);
                if (s < 0) continue;
                const Vec2 c{f_.singularities[std::size_t(s)].at.x, f_.singularities[std::size_t(s)].at.y};
                const double radius = o_.capture * mean_edge(m_, tri);
                if (line.source == SeparatrixSource::singularity && line.source_index == s &&
                    line.length <= 4 * radius)
                    continue;
                double u = seg2 > 0 ? dot(c - p, seg) / seg2 : 0.0;
                u = std::min(1.0, std::max(0.0, u));
                if (norm(p + u * seg - c) < radius && (u < capture_u || (u == capture_u && s < capture))) {
                    capture_u = u;
                    capture = s;
                }
            }
        }
        if (capture >= 0) {
            const Vec2 c{f_.singularities[std::size_t(capture)].at.x, f_.singularities[std::size_t(capture)].at.y};
            append(a, c);
            line.end = SeparatrixEnd::singularity;
            line.end_ref = capture;
            fr.done = true;
            return;
        }

        // (c) the first crossing of another path (or this one's, but its last two segments).
        int32_t hit_line = -1, hit_segment = -1;
        double hit_u = HUGE_VAL, hit_v = 0;
        const int32_t own_points = int32_t(line.points.size());
        int32_t join_line = -1;
        double join_u = HUGE_VAL;
        const double join_radius = 2 * o_.capture * mean_edge(m_, t);
        {
            int32_t last = -1;
            for (int32_t tri : passed_) {
                if (tri == last) continue;
                last = tri;
                for (int32_t k = head_[std::size_t(tri)]; k >= 0; k = entries_[std::size_t(k)].next) {
                    const IndexEntry& e = entries_[std::size_t(k)];
                    if (e.line == a && e.segment >= own_points - 3) continue;
                    const Separatrix& other = out_.lines[std::size_t(e.line)];
                    if (e.segment + 1 >= int32_t(other.points.size())) continue;  // cut away by a join
                    const Front& of = fronts_[std::size_t(e.line)];
                    if (e.line != a && !of.done && e.segment + 2 == int32_t(other.points.size()) &&
                        dot(unit(dir), unit(of.heading)) < -0.5 && seg2 > 0) {
                        // Head-on with a moving front that the step passes close by: joined at its tip.
                        const Vec2 tip = other.points.back();
                        const double u = dot(tip - p, seg) / seg2;
                        if (u > 1e-9 && u <= 1 && norm(p + u * seg - tip) < join_radius &&
                            (u < join_u || (u == join_u && e.line < join_line))) {
                            join_u = u;
                            join_line = e.line;
                        }
                    }
                    double u, v;
                    if (!segments_cross(p, end, other.points[std::size_t(e.segment)],
                                        other.points[std::size_t(e.segment) + 1], u, v))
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
        if (join_line >= 0 && join_u <= hit_u) {
            // Both end at the midpoint of the other's tip and this step's nearest point to it.
            Separatrix& other = out_.lines[std::size_t(join_line)];
            Front& of = fronts_[std::size_t(join_line)];
            const Vec2 tip = other.points.back();
            Vec2 meet = 0.5 * (tip + (p + join_u * seg));
            scratch_.clear();
            const SegmentWalk back = walk_segment(m_, f_.edges, of.triangle, tip, meet, &scratch_);
            passed_.clear();
            const SegmentWalk here = walk_segment(m_, f_.edges, t, p, meet, &passed_);
            if (back.hit_cut || here.hit_cut || !(norm(meet - tip) > 0)) {
                meet = tip;
                passed_.clear();
                walk_segment(m_, f_.edges, t, p, meet, &passed_);
            } else {
                passed_.swap(scratch_);
                other.length += norm(meet - tip);
                other.points.push_back(meet);
                register_segment(join_line, int32_t(other.points.size()) - 2);
                passed_.swap(scratch_);
            }
            append(a, meet);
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
            const Vec2 oa = other.points[std::size_t(hit_segment)], ob = other.points[std::size_t(hit_segment) + 1];
            const Vec2 x = oa + hit_v * (ob - oa);
            Front& of = fronts_[std::size_t(hit_line)];
            const double reach = 1.5 * std::max(h, of.step);
            if (hit_line != a && !of.done && norm(other.points.back() - x) <= reach &&
                dot(unit(dir), unit(of.heading)) < -0.5) {
                join(a, hit_line, hit_segment, hit_v, x);
                return;
            }
            append(a, x);
            line.end = SeparatrixEnd::t_junction;
            line.end_ref = hit_line;
            line.end_segment = hit_segment;
            line.end_param = hit_v;
            fr.done = true;
            return;
        }

        // (a) a loop or feature edge.
        if (w.hit_cut) {
            append(a, end);
            line.end = SeparatrixEnd::boundary;
            line.end_ref = w.edge;
            line.end_param = w.edge_param;
            fr.done = true;
            return;
        }

        append(a, q);
        fr.pos = q;
        fr.triangle = w.triangle;
        fr.heading = dir;
        fr.step = h;
        // (d) a spiral.
        if (line.length > max_length_) {
            line.end = SeparatrixEnd::length_limit;
            fr.done = true;
        }
    }

    // Line a ran head-on into the moving front b at x on b's segment: b is cut back to x and
    // both end there. T-junctions on b's discarded tip move onto its new last segment.
    void join(int32_t a, int32_t b, int32_t segment, double v, Vec2 x) {
        Separatrix& lb = out_.lines[std::size_t(b)];
        lb.points.resize(std::size_t(segment) + 1);
        lb.points.push_back(x);
        lb.length = 0;
        for (std::size_t i = 1; i < lb.points.size(); ++i) lb.length += norm(lb.points[i] - lb.points[i - 1]);
        for (std::size_t i = 0; i < out_.lines.size(); ++i) {
            Separatrix& l = out_.lines[i];
            if (l.end != SeparatrixEnd::t_junction || l.end_ref != b || l.end_segment < segment) continue;
            if (l.end_segment == segment && l.end_param <= v) {
                l.end_param = v > 0 ? l.end_param / v : 0.0;
            } else {
                l.end_segment = segment;
                const Vec2 oa = lb.points[std::size_t(segment)], d = x - oa;
                const double d2 = dot(d, d);
                double u = d2 > 0 ? dot(l.points.back() - oa, d) / d2 : 0.0;
                l.end_param = std::min(1.0, std::max(0.0, u));
            }
            l.end_param = std::min(1.0, std::max(0.0, l.end_param));
            const Vec2 oa = lb.points[std::size_t(segment)];
            l.points.back() = oa + l.end_param * (x - oa);
        }
        append(a, x);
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
    double max_length_ = 0;
    int64_t max_steps_ = 0;
};

}  // namespace

Separatrices trace_separatrices(const TriMesh& mesh, const CrossField& field, const SeparatrixOptions& options,
                                std::pmr::memory_resource* memory) {
    Tracer tracer(mesh, field, options, memory);
    return tracer.run();
}

}  // namespace crossblock
