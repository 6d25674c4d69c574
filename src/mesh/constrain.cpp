// Segment recovery in a Delaunay triangulation by edge flips (Sloan 1993) and Lawson's flips back to the constrained Delaunay triangulation, then removal of everything outside the loops (paper §4.5).
#include <cstdio>

#include "core/failure.hpp"
#include "core/predicates.hpp"
#include "mesh/work_mesh.hpp"

namespace crossblock {
namespace tri {

namespace {

struct EdgeKey {
    int32_t u, v;
};

[[noreturn]] void internal(const char* what) {
    char message[160];
    std::snprintf(message, sizeof message, "triangulate: %s (an internal error)", what);
    throw Failure(Status::internal, {}, message);
}

class Recovery {
public:
    explicit Recovery(WorkMesh& m) : m_(m), queue_(m.memory), fresh_(m.memory), lawson_(m.memory) {}

    void run() {
        m_.rebuild_vtri();
        m_.track_vtri = true;
        // Cutting a segment at an input vertex on it appends the remainder, which this loop
        // then reaches in turn.
        for (std::size_t s = 0; s < m_.segments.size(); ++s) recover(int32_t(s));
        m_.track_vtri = false;
    }

private:
    void tag_edge(int32_t u, int32_t v, int32_t s) {
        int32_t h = m_.find_edge(u, v);
        if (h < 0) internal("a recovered segment is not an edge");
        m_.tag[std::size_t(h)] = s;
        int32_t g = m_.tn[std::size_t(h)];
        if (g >= 0) m_.tag[std::size_t(g)] = s;
    }

    // Segment s now ends at c, an input vertex found on it; the rest becomes a segment of its own.
    void cut(int32_t s, int32_t c) {
        Segment rest = m_.segments[std::size_t(s)];
        rest.a = c;
        m_.segments[std::size_t(s)].b = c;
        m_.segments.push_back(rest);
        m_.flags[std::size_t(c)] |= tag_is_loop(rest.owner) ? kVertexLoop : kVertexFeature;
        // A feature's end on a loop is named by the loop, as everywhere else.
        int32_t& owner = m_.input_owner[std::size_t(c)];
        if (tag_is_loop(rest.owner) && !tag_is_loop(owner)) owner = rest.owner;
    }

    void recover(int32_t s) {
        const int32_t a = m_.segments[std::size_t(s)].a, b = m_.segments[std::size_t(s)].b;
        const Vec2 pa = m_.at(a), pb = m_.at(b);
        // Round a for the edge ab itself, an input vertex on ab, or the triangle ab leaves a by.
        const int32_t t0 = m_.vtri[std::size_t(a)];
        int32_t t = t0, first = -1, right = -1, left = -1;
        do {
            std::size_t q = 3 * std::size_t(t);
            int32_t k = m_.tv[q] == a ? 0 : m_.tv[q + 1] == a ? 1 : 2;
            int32_t x = m_.tv[q + std::size_t(next3(k))], y = m_.tv[q + std::size_t(prev3(k))];
            if (x == b || y == b) {
                tag_edge(a, b, s);
                return;
            }
            Vec2 px = m_.at(x);
            double ox = orient2d(pa, pb, px);
            if (ox == 0 && dot(px - pa, pb - pa) > 0) {
                cut(s, x);
                tag_edge(a, x, s);
                return;
            }
            if (first < 0 && ox < 0 && orient2d(pa, pb, m_.at(y)) > 0) {
                first = int32_t(q) + k;
                right = x;
                left = y;
            }
            int32_t g = m_.tn[q + std::size_t(next3(k))];
            if (g < 0) internal("an input vertex on the hull of the enclosing box");
            t = g / 3;
        } while (t != t0);
        if (first < 0) internal("no triangle round a segment's end faces the segment");

        // Walk along ab, collecting the edges it crosses, up to b or an input vertex on ab.
        queue_.clear();
        int32_t h = first, c = -1;
        for (;;) {
            queue_.push_back({right, left});
            int32_t g = m_.tn[std::size_t(h)];
            if (g < 0) internal("a segment leaves the enclosing box");
            int32_t n = g / 3, j = g - 3 * n;
            int32_t w = m_.vertex(n, j);
            if (w == b) {
                c = b;
                break;
            }
            double ow = orient2d(pa, pb, m_.at(w));
            if (ow == 0) {
                c = w;
                break;
            }
            // Triangle n is (w, left, right) from j on; ab leaves it by the edge away from w's side.
            if (ow < 0) {
                h = 3 * n + prev3(j);
                right = w;
            } else {
                h = 3 * n + next3(j);
                left = w;
            }
        }
        if (c != b) cut(s, c);
        flip_out(a, c);
        tag_edge(a, c, s);
        restore_delaunay(a, c);
    }

    // Sloan's loop: flip every edge crossing ac whose quadrilateral is convex; the others wait
    // their turn. An edge that still crosses goes back into the queue.
    void flip_out(int32_t a, int32_t c) {
        const Vec2 pa = m_.at(a), pc = m_.at(c);
        fresh_.clear();
        std::size_t head = 0;
        const std::size_t k = queue_.size();
        const std::size_t limit = 64 * k * k + 4096;
        std::size_t steps = 0;
        while (head < queue_.size()) {
            if (++steps > limit) internal("segment recovery did not end");
            EdgeKey e = queue_[head++];
            if (head > 4096 && 2 * head > queue_.size()) {
                queue_.erase(queue_.begin(), queue_.begin() + std::ptrdiff_t(head));
                head = 0;
            }
            int32_t h = m_.find_edge(e.u, e.v);
            if (h < 0) internal("a crossing edge vanished");
            int32_t g = m_.tn[std::size_t(h)];
            int32_t p1 = m_.vertex(h / 3, h % 3), p2 = m_.vertex(g / 3, g % 3);
            Vec2 q1 = m_.at(p1), q2 = m_.at(p2);
            double o1 = orient2d(q1, q2, m_.at(e.u)), o2 = orient2d(q1, q2, m_.at(e.v));
            if ((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) {
                m_.flip(h);
                double s1 = orient2d(pa, pc, q1), s2 = orient2d(pa, pc, q2);
                if ((s1 > 0 && s2 < 0) || (s1 < 0 && s2 > 0))
                    queue_.push_back({p1, p2});
                else
                    fresh_.push_back({p1, p2});
            } else {
                queue_.push_back(e);
            }
        }
    }

    void push_triangle_edges(int32_t h) {
        if (h < 0) return;
        int32_t t = h / 3;
        for (int32_t i = 0; i < 3; ++i) lawson_.push_back({m_.vertex(t, next3(i)), m_.vertex(t, prev3(i))});
    }

    // Lawson's flips over every edge of a triangle the recovery made: only those can have
    // stopped being locally Delaunay, and each flip re-examines the four edges round it.
    void restore_delaunay(int32_t a, int32_t c) {
        lawson_.clear();
        for (EdgeKey e : fresh_) {
            int32_t h = m_.find_edge(e.u, e.v);
            if (h < 0) continue;
            push_triangle_edges(h);
            push_triangle_edges(m_.tn[std::size_t(h)]);
        }
        int32_t h = m_.find_edge(a, c);
        push_triangle_edges(h);
        push_triangle_edges(m_.tn[std::size_t(h)]);
        std::size_t steps = 0;
        while (!lawson_.empty()) {
            if (++steps > (std::size_t(1) << 40)) internal("flips did not end");
            EdgeKey e = lawson_.back();
            lawson_.pop_back();
            int32_t f = m_.find_edge(e.u, e.v);
            if (f < 0 || m_.tag[std::size_t(f)] >= 0) continue;
            int32_t g = m_.tn[std::size_t(f)];
            if (g < 0) continue;
            int32_t p1 = m_.vertex(f / 3, f % 3), p2 = m_.vertex(g / 3, g % 3);
            // Triangle f/3 is (p1, u, v), counter-clockwise.
            if (incircle(m_.at(p1), m_.at(e.u), m_.at(e.v), m_.at(p2)) > 0) {
                m_.flip(f);
                lawson_.push_back({p1, e.u});
                lawson_.push_back({e.u, p2});
                lawson_.push_back({p2, e.v});
                lawson_.push_back({e.v, p1});
            }
        }
    }

    WorkMesh& m_;
    Vector<EdgeKey> queue_, fresh_, lawson_;
};

}  // namespace

void recover_segments(WorkMesh& m) { Recovery(m).run(); }

void remove_exterior(WorkMesh& m) {
    // Every triangle on the left of a loop edge (the loop's own direction) is inside, every one on
    // its right outside; from the inside ones, whatever is reached without crossing a loop is inside.
    constexpr int32_t kUnknown = 0, kInside = 1, kOutside = 2;
    const int32_t n = m.slots();
    m.mark.assign(std::size_t(n), kUnknown);
    Vector<int32_t> stack(m.memory);
    auto loop_edge = [&](std::size_t h) {
        int32_t s = m.tag[h];
        return s >= 0 && tag_is_loop(m.segments[std::size_t(s)].owner);
    };
    for (int32_t t = 0; t < n; ++t) {
        if (!m.alive(t)) continue;
        for (int32_t i = 0; i < 3; ++i) {
            std::size_t h = 3 * std::size_t(t) + std::size_t(i);
            if (!loop_edge(h)) continue;
            bool along = m.vertex(t, next3(i)) == m.segments[std::size_t(m.tag[h])].a;
            int32_t want = along ? kInside : kOutside;
            int32_t& state = m.mark[std::size_t(t)];
            if (state != kUnknown && state != want) internal("a triangle lies on both sides of the boundary");
            if (state == kUnknown && want == kInside) stack.push_back(t);
            state = want;
        }
    }
    while (!stack.empty()) {
        int32_t t = stack.back();
        stack.pop_back();
        for (int32_t i = 0; i < 3; ++i) {
            std::size_t h = 3 * std::size_t(t) + std::size_t(i);
            if (loop_edge(h)) continue;
            int32_t g = m.tn[h];
            if (g < 0) internal("the domain reaches the enclosing box");
            int32_t u = g / 3;
            int32_t& state = m.mark[std::size_t(u)];
            if (state == kOutside) internal("the inside of the domain reaches its outside");
            if (state == kUnknown) {
                state = kInside;
                stack.push_back(u);
            }
        }
    }
    for (int32_t t = 0; t < n; ++t)
        if (m.alive(t) && m.mark[std::size_t(t)] != kInside) m.free_triangle(t);
    for (int32_t t = 0; t < n; ++t) {
        if (!m.alive(t)) continue;
        for (int32_t i = 0; i < 3; ++i) {
            std::size_t h = 3 * std::size_t(t) + std::size_t(i);
            if (loop_edge(h)) m.tn[h] = -1;
        }
    }
    m.mark.assign(std::size_t(n), 0);
    m.stamp = 0;
}

}  // namespace tri
}  // namespace crossblock
