// Step 3 of Alg. 1: fast marching of the eikonal distance from the boundary, each vertex given its cross by Eq. 41 as it becomes alive (paper §4.6, Alg. 2).
#include <cmath>
#include <limits>

#include "core/failure.hpp"
#include "field/angles.hpp"
#include "field/field_steps.hpp"
#include "field/min_heap.hpp"
#include "field/optimal_cross.hpp"
#include "geometry/vec3_math.hpp"

namespace crossblock {

namespace {

enum : uint8_t { kFar = 0, kBand = 1, kAlive = 2 };

double distance(Vec2 a, Vec2 b) {
    const Vec2 d = a - b;
    return std::sqrt(dot(d, d));
}

// sqrt of the squared length, not hypot: surface points lie within 1e150 (triangle_soup.hpp),
// so the squares stay finite, and this is the field's innermost loop.
double distance(const Vec3& a, const Vec3& b) {
    const Vec3 d = space::sub(a, b);
    return std::sqrt(space::dot(d, d));
}

// Distance at x3 from a linear distance field with |grad d| = 1 through (x1, d1) and (x2, d2),
// the finite-element update of fast marching on triangles. Returns infinity where the
// characteristic reaching x3 does not cross edge x1 x2 (an obtuse angle at x1 or x2, or a
// front arriving along the edge): the edge updates d1 + |x3 - x1|, d2 + |x3 - x2| hold there.
// Only the Gram matrix of a = x1 - x3 and b = x2 - x3 enters: aa, bb, ab.
double triangle_update(double aa, double bb, double ab, double d1, double d2) {
    const double det = aa * bb - ab * ab;
    if (!(det > 0)) return std::numeric_limits<double>::infinity();
    // With delta_i = d_i - d3 = g . (x_i - x3) and |g| = 1: delta^T G^-1 delta = 1, G the Gram
    // matrix of a and b. Quadratic in d3: alpha d3^2 - 2 beta d3 + gamma = 0 (all times det).
    const double alpha = aa + bb - 2 * ab;
    const double beta = d1 * (bb - ab) + d2 * (aa - ab);
    const double gamma = d1 * d1 * bb - 2 * d1 * d2 * ab + d2 * d2 * aa - det;
    const double disc = beta * beta - alpha * gamma;
    if (!(disc >= 0) || !(alpha > 0)) return std::numeric_limits<double>::infinity();
    const double d3 = (beta + std::sqrt(disc)) / alpha;
    // Upwind: -g = mu1 a + mu2 b with mu >= 0, mu = -G^-1 delta.
    const double e1 = d1 - d3, e2 = d2 - d3;
    if (bb * e1 - ab * e2 > 0 || aa * e2 - ab * e1 > 0) return std::numeric_limits<double>::infinity();
    if (d3 < d1 || d3 < d2) return std::numeric_limits<double>::infinity();
    return d3;
}

double triangle_update(Vec2 x1, double d1, Vec2 x2, double d2, Vec2 x3) {
    const Vec2 a = x1 - x3, b = x2 - x3;
    return triangle_update(dot(a, a), dot(b, b), dot(a, b), d1, d2);
}

// On a surface: the same in the triangle unfolded into the plane, which keeps its Gram matrix.
double triangle_update(const Vec3& x1, double d1, const Vec3& x2, double d2, const Vec3& x3) {
    const Vec3 a = space::sub(x1, x3), b = space::sub(x2, x3);
    return triangle_update(space::dot(a, a), space::dot(b, b), space::dot(a, b), d1, d2);
}

class Propagation {
public:
    Propagation(const TriMesh& m, const FieldTargets& targets, const FieldOptions& options, CrossField& f,
                std::pmr::memory_resource* memory)
        : m_(m), targets_(targets), options_(options), f_(f), state_(m.vertices.size(), kFar, memory),
          heap_(m.vertex_count(), memory), surface_(!f.planar) {}

    void run() {
        const int32_t nv = m_.vertex_count();
        f_.distance.assign(std::size_t(nv), std::numeric_limits<double>::infinity());
        for (int32_t v = 0; v < nv; ++v)
            if (f_.fixed[std::size_t(v)]) {
                state_[std::size_t(v)] = kAlive;
                f_.distance[std::size_t(v)] = 0;
            }
        if (surface_ && nv > 0 && heap_.empty()) {
            bool any_fixed = false;
            for (int32_t v = 0; v < nv && !any_fixed; ++v) any_fixed = f_.fixed[std::size_t(v)] != 0;
            // Fast marching needs somewhere to start: a loop or a feature.
            if (!any_fixed)
                throw Failure(Status::not_implemented, {},
                              "field: a closed surface without features is not implemented yet: the field "
                              "starts from loops and features, and this surface has none");
        }
        for (int32_t v = 0; v < nv; ++v)
            if (state_[std::size_t(v)] == kAlive) relax_from(v);
        while (!heap_.empty()) settle(heap_.pop());
        for (int32_t v = 0; v < nv; ++v)
            if (state_[std::size_t(v)] != kAlive && triangles_round(v) > 0)
                throw Failure(Status::internal, {}, "field: fast marching did not reach every vertex");
    }

private:
    int32_t triangles_round(int32_t v) const {
        return f_.edges.vertex_triangle_start[std::size_t(v) + 1] - f_.edges.vertex_triangle_start[std::size_t(v)];
    }

    // v has just become alive: its neighbours' distances may fall.
    void relax_from(int32_t v) {
        const double dv = f_.distance[std::size_t(v)];
        const int32_t begin = f_.edges.vertex_triangle_start[std::size_t(v)];
        const int32_t end = f_.edges.vertex_triangle_start[std::size_t(v) + 1];
        for (int32_t s = begin; s < end; ++s) {
            const int32_t t = f_.edges.vertex_triangles[std::size_t(s)];
            const int32_t i = corner_of(m_, t, v);
            relax_both(v, dv, m_.triangles[std::size_t(3 * t + (i + 1) % 3)], m_.triangles[std::size_t(3 * t + (i + 2) % 3)]);
        }
    }

    // The distances of a and b (a triangle's other corners) from alive v: in the plane, or on a
    // surface with lengths and triangles in space (each triangle unfolded).
    void relax_both(int32_t v, double dv, int32_t a, int32_t b) {
        if (surface_) {
            relax(m_.positions, v, dv, b, a);
            relax(m_.positions, v, dv, a, b);
        } else {
            relax(m_.vertices, v, dv, b, a);
            relax(m_.vertices, v, dv, a, b);
        }
    }

    // Lowers the distance of w from alive v, and from alive v and u together.
    template <class Point>
    void relax(const std::pmr::vector<Point>& at, int32_t v, double dv, int32_t u, int32_t w) {
        if (state_[std::size_t(w)] == kAlive) return;
        const Point& pv = at[std::size_t(v)];
        const Point& pw = at[std::size_t(w)];
        double d = dv + distance(pw, pv);
        if (state_[std::size_t(u)] == kAlive) {
            const Point& pu = at[std::size_t(u)];
            const double du = f_.distance[std::size_t(u)];
            d = std::fmin(d, std::fmin(du + distance(pw, pu), triangle_update(pv, dv, pu, du, pw)));
        }
        if (d < f_.distance[std::size_t(w)]) {
            f_.distance[std::size_t(w)] = d;
            state_[std::size_t(w)] = kBand;
            heap_.push_or_decrease(w, d);
        }
    }

    // A weighted mean of cross angles modulo pi/2, each taken nearest the most firmly held
    // one, so that the result does not depend on the order the triangles come in.
    struct Average {
        static constexpr int kMax = 32;  // more triangles round a vertex than refinement makes
        double theta[kMax], weight[kMax];
        int count = 0;
        bool empty() const { return count == 0; }
        void add(double t, double w) {
            if (count == kMax) {  // merge into the last: never reached in a quality mesh
                weight[kMax - 1] += w;
                return;
            }
            theta[count] = t;
            weight[count] = w;
            ++count;
        }
        double value() const {
            if (count == 0) return 0;
            int firm = 0;
            for (int k = 1; k < count; ++k)
                if (weight[k] > weight[firm]) firm = k;
            double sum = 0, total = 0;
            for (int k = 0; k < count; ++k) {
                sum += weight[k] * reduce_quarter(theta[k] - theta[firm]);
                total += weight[k];
            }
            return theta[firm] + sum / total;
        }
    };

    // v leaves the narrow band: it gets its cross and becomes alive, and its neighbours'
    // distances may fall; one pass over its triangles does both, as relaxing never changes
    // which vertices are alive.
    //
    // The cross: Eq. 41 in every triangle whose other two vertices are alive (the upwind
    // side), the estimates averaged with the weight each triangle holds its value by, each
    // first brought to the representative nearest the most firmly held estimate. The paper recomputes the
    // cross at each distance update from that update's triangle; now every upwind triangle is
    // known, so one evaluation over all of them does better for less.
    void settle(int32_t v) {
        const Vec2 p3 = m_.vertices[std::size_t(v)];
        const double dv = f_.distance[std::size_t(v)];
        const int32_t begin = f_.edges.vertex_triangle_start[std::size_t(v)];
        const int32_t end = f_.edges.vertex_triangle_start[std::size_t(v) + 1];
        Average average;
        for (int32_t s = begin; s < end; ++s) {
            const int32_t t = f_.edges.vertex_triangles[std::size_t(s)];
            const int32_t i = corner_of(m_, t, v);
            const int32_t v1 = m_.triangles[std::size_t(3 * t + (i + 1) % 3)];
            const int32_t v2 = m_.triangles[std::size_t(3 * t + (i + 2) % 3)];
            if (state_[std::size_t(v1)] == kAlive && state_[std::size_t(v2)] == kAlive) {
                add_estimate(v, t, i, v1, v2, p3, average);
            } else {
                relax_both(v, dv, v1, v2);
            }
        }
        if (average.empty()) {
            // Reached along edges only: take the crosses of the alive neighbours.
            for (int32_t s = begin; s < end; ++s) {
                const int32_t t = f_.edges.vertex_triangles[std::size_t(s)];
                const int32_t i = corner_of(m_, t, v);
                for (int32_t j = 1; j <= 2; ++j) {
                    const int32_t u = m_.triangles[std::size_t(3 * t + (i + j) % 3)];
                    if (state_[std::size_t(u)] != kAlive) continue;
                    average.add(f_.theta[std::size_t(u)] + transport(t, (i + 3 - j) % 3, u), 1);
                }
            }
        }
        f_.theta[std::size_t(v)] = canonical_cross(average.value());
        state_[std::size_t(v)] = kAlive;
    }

    // The frame rotation carrying a cross from vertex `from` along the edge of t opposite
    // `corner`; in the plane nothing is read.
    double transport(int32_t t, int32_t corner, int32_t from) const {
        if (f_.planar) return 0;
        return frame_rotation(f_, f_.edges.triangle_edges[std::size_t(3 * t + corner)], from);
    }

    // Eq. 41 in triangle t for its corner i (vertex v), whose other vertices v1, v2 are alive.
    void add_estimate(int32_t v, int32_t t, int32_t i, int32_t v1, int32_t v2, Vec2 p3, Average& average) const {
        // (v1, v2, v) is counter-clockwise. Edge v v2 is opposite v1, edge v v1 opposite v2.
        const double r1 = transport(t, (i + 2) % 3, v1), r2 = transport(t, (i + 1) % 3, v2);
        const double theta1 = f_.theta[std::size_t(v1)] + r1;
        const double theta2 = nearest_representative(f_.theta[std::size_t(v2)] + r2, theta1);
        double targets[3] = {0, 0, 0};
        double direction_weight = 0;
        if (targets_.has_directions) {
            targets[0] = targets_.direction[std::size_t(v1)] + r1;
            targets[1] = targets_.direction[std::size_t(v2)] + r2;
            targets[2] = targets_.direction[std::size_t(v)];
            direction_weight = options_.w2 *
                               (targets_.direction_weight[std::size_t(v1)] + targets_.direction_weight[std::size_t(v2)] +
                                targets_.direction_weight[std::size_t(v)]) / 3;
        }
        const Vec2 gradient = targets_.has_gradients ? targets_.gradient[std::size_t(t)] : Vec2{};
        if (surface_) {
            // Appendix A in the triangle unfolded into the plane with v at the origin and v1 on
            // the x axis: Eq. 41's smoothness term depends on the shape alone, and theta1,
            // theta2 have been carried into v's chart along their edges. (No metric targets on
            // a surface yet: compute_cross_field leaves them empty.)
            const Vec3 a = space::sub(m_.positions[std::size_t(v1)], m_.positions[std::size_t(v)]);
            const Vec3 b = space::sub(m_.positions[std::size_t(v2)], m_.positions[std::size_t(v)]);
            const double la = std::sqrt(space::dot(a, a)), along = space::dot(a, b) / la;
            const Vec2 x1{la, 0}, x2{along, std::sqrt(std::fmax(0.0, space::dot(b, b) - along * along))};
            CrossEstimate c = optimal_cross(x1, x2, Vec2{0, 0}, theta1, theta2, Vec2{}, targets, options_.w1, 0);
            average.add(c.theta, c.weight);
            return;
        }
        CrossEstimate c = optimal_cross(m_.vertices[std::size_t(v1)], m_.vertices[std::size_t(v2)], p3, theta1, theta2,
                                        gradient, targets, options_.w1, direction_weight);
        average.add(c.theta, c.weight);
    }

    const TriMesh& m_;
    const FieldTargets& targets_;
    const FieldOptions& options_;
    CrossField& f_;
    std::pmr::vector<uint8_t> state_;
    IndexedMinHeap heap_;
    bool surface_;  // lengths and triangles in space, crosses through the charts
};

}  // namespace

void propagate_crosses(const TriMesh& mesh, const FieldTargets& targets, const FieldOptions& options,
                       CrossField& field, std::pmr::memory_resource* memory) {
    Propagation(mesh, targets, options, field, memory).run();
}

}  // namespace crossblock
