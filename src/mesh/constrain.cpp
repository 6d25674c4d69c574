// Segment recovery in a Delaunay triangulation by edge flips (Sloan 1993) and Lawson's flips back to the constrained Delaunay triangulation, then removal of everything outside the loops (paper §4.5).
#include <algorithm>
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
    void constrain_edge(int32_t u, int32_t v) {
        int32_t h = m_.find_edge(u, v);
        if (h < 0) internal("a recovered segment is not an edge");
        m_.set_constrained(h);
        int32_t g = m_.twin(h);
        if (g >= 0) m_.set_constrained(g);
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
            const int32_t q = 3 * t;
            int32_t k = m_.apex(q) == a ? 0 : m_.apex(q + 1) == a ? 1 : 2;
            int32_t x = m_.apex(q + next3(k)), y = m_.apex(q + prev3(k));
            if (x == b || y == b) {
                constrain_edge(a, b);
                return;
            }
            Vec2 px = m_.at(x);
            double ox = orient2d(pa, pb, px);
            if (ox == 0 && dot(px - pa, pb - pa) > 0) {
                cut(s, x);
                constrain_edge(a, x);
                return;
            }
            if (first < 0 && ox < 0 && orient2d(pa, pb, m_.at(y)) > 0) {
                first = q + k;
                right = x;
                left = y;
            }
            int32_t g = m_.twin(q + next3(k));
            if (g < 0) internal("an input vertex on the hull of the enclosing box");
            t = g / 3;
        } while (t != t0);
        if (first < 0) internal("no triangle round a segment's end faces the segment");

        // Walk along ab, collecting the edges it crosses, up to b or an input vertex on ab.
        queue_.clear();
        int32_t h = first, c = -1;
        for (;;) {
            queue_.push_back({right, left});
            int32_t g = m_.twin(h);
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
        constrain_edge(a, c);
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
            int32_t p1 = m_.apex(h), p2 = m_.apex(m_.twin(h));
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
            push_triangle_edges(m_.twin(h));
        }
        int32_t h = m_.find_edge(a, c);
        push_triangle_edges(h);
        push_triangle_edges(m_.twin(h));
        std::size_t steps = 0;
        while (!lawson_.empty()) {
            if (++steps > (std::size_t(1) << 40)) internal("flips did not end");
            EdgeKey e = lawson_.back();
            lawson_.pop_back();
            int32_t f = m_.find_edge(e.u, e.v);
            if (f < 0 || m_.constrained(f)) continue;
            int32_t g = m_.twin(f);
            if (g < 0) continue;
            int32_t p1 = m_.apex(f), p2 = m_.apex(g);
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
    m.index_segments();
    // Every triangle on the left of a loop edge (the loop's own direction) is inside, every one on
    // its right outside; from the inside ones, whatever is reached without crossing a loop is inside.
    constexpr int32_t kUnknown = 0, kInside = 1, kOutside = 2;
    const int32_t n = m.slots();
    std::fill(m.mark.begin(), m.mark.begin() + n, kUnknown);
    Vector<int32_t> stack(m.memory);
    // 0: not on a loop; 1: on a loop, this triangle inside; 2: on a loop, this triangle outside.
    auto loop_side = [&](int32_t h) {
        if (!m.constrained(h)) return 0;
        const Segment& s = m.segments[std::size_t(m.segment_of(m.origin(h), m.dest(h)))];
        if (!tag_is_loop(s.owner)) return 0;
        return m.origin(h) == s.a ? 1 : 2;
    };
    for (int32_t t = 0; t < n; ++t) {
        if (!m.alive(t)) continue;
        for (int32_t i = 0; i < 3; ++i) {
            int32_t side = loop_side(3 * t + i);
            if (side == 0) continue;
            int32_t want = side == 1 ? kInside : kOutside;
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
            int32_t h = 3 * t + i;
            if (loop_side(h) != 0) continue;
            int32_t g = m.twin(h);
            if (g < 0) internal("the domain reaches the enclosing box");
            int32_t& state = m.mark[std::size_t(g / 3)];
            if (state == kOutside) internal("the inside of the domain reaches its outside");
            if (state == kUnknown) {
                state = kInside;
                stack.push_back(g / 3);
            }
        }
    }
    for (int32_t t = 0; t < n; ++t)
        if (m.alive(t) && m.mark[std::size_t(t)] != kInside) m.free_triangle(t);
    for (int32_t t = 0; t < n; ++t) {
        if (!m.alive(t)) continue;
        for (int32_t i = 0; i < 3; ++i)
            if (loop_side(3 * t + i) != 0) m.set_twin(3 * t + i, -1, true);
    }
    std::fill(m.mark.begin(), m.mark.begin() + n, 0);
    m.stamp = 0;
}

}  // namespace tri
}  // namespace crossblock
