// Isotropic remeshing (geometry/remesh.hpp; Botsch & Kobbelt 2004, as pmp-library and CGAL
// describe it): split, collapse, flip, relax and project, with guards that keep the curves,
// the corners, the topology and the orientation of the reference.
#include "geometry/remesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/constants.hpp"
#include "core/failure.hpp"
#include "geometry/closest_point.hpp"
#include "geometry/limits.hpp"
#include "geometry/remesh_mesh.hpp"
#include "geometry/triangle_soup.hpp"
#include "geometry/vec3_math.hpp"

namespace crossblock {

namespace {

using namespace space;

// A face may turn by less than 90 degrees in one operation, and must face the same side as
// the reference below it.
constexpr double kFoldCos = 0.0;
constexpr double kReferenceCos = 0.0;
// A flip may not sharpen the crease between its two faces beyond 30 degrees, or beyond what it was.
constexpr double kFlipCreaseCos = 0.8660254037844386;
// A face whose height is below this fraction of its longest edge counts as degenerate.
constexpr double kDegenerate = 1e-6;
// A curve vertex where its curve turns by more than this stays (the curve's shape is kept).
constexpr double kBendPin = kPi / 6;
// Split rounds per iteration: enough for edges 2^12 times the target.
constexpr int32_t kSplitRounds = 12;

Vec3 add(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
// unit() without hypot where the square cannot overflow or underflow (nearly always).
Vec3 unit_fast(const Vec3& a) {
    const double l2 = a.x * a.x + a.y * a.y + a.z * a.z;
    if (!(l2 > 1e-280 && l2 < 1e280)) return unit(a);
    const double s = 1 / std::sqrt(l2);
    return {a.x * s, a.y * s, a.z * s};
}
Vec3 scale(const Vec3& a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double length2(const Vec3& a) { return dot(a, a); }

class Remesher {
public:
    Remesher(const Surface& reference, const RemeshOptions& options, std::pmr::memory_resource* memory)
        : ref_(reference), memory_(memory), surface_(reference, memory), curves_(reference, memory), m_(memory),
          stamp_(memory), face_map_(memory), vertex_map_(memory), h_(options.target_edge), options_(options) {
        long2_ = (4.0 / 3.0) * h_ * (4.0 / 3.0) * h_;
        short2_ = 0.8 * h_ * 0.8 * h_;
    }

    void run(Surface& out, RemeshStats& stats);

private:
    void classify();
    void split_long_edges();
    void split_edge(int32_t a, int32_t b);
    void collapse_short_edges();
    void flip_edges();
    void relax();
    void build_output(Surface& out);

    bool can_collapse(int32_t h, bool remove_to) const;
    bool flip_improves(int32_t h) const;
    bool face_ok(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& old_normal, const Vec3& reference) const;
    Vec3 face_normal(int32_t f) const;
    Vec3 reference_normal(int32_t a, int32_t b, int32_t c) const;
    int32_t target_valence(int32_t v) const;
    void relax_vertex(int32_t v);

    const Surface& ref_;
    std::pmr::memory_resource* memory_;
    SurfaceLocator surface_;
    CurveLocator curves_;
    EditMesh m_;
    mutable Vector<int32_t> stamp_;
    Vector<int32_t> face_map_, vertex_map_;  // compact()'s scratch, kept: the arena reuses nothing
    mutable int32_t stamp_id_ = 0;
    double h_, long2_ = 0, short2_ = 0;
    RemeshOptions options_;
    RemeshStats stats_;
};

Vec3 Remesher::face_normal(int32_t f) const {
    const Vec3& a = m_.pos[std::size_t(m_.from[std::size_t(3 * f)])];
    const Vec3& b = m_.pos[std::size_t(m_.from[std::size_t(3 * f + 1)])];
    const Vec3& c = m_.pos[std::size_t(m_.from[std::size_t(3 * f + 2)])];
    return unit_fast(cross(sub(b, a), sub(c, a)));
}

// The reference's normal under a face: at its first free vertex (curve vertices sit on creases,
// where the side is ambiguous); zero when it has none.
Vec3 Remesher::reference_normal(int32_t a, int32_t b, int32_t c) const {
    for (int32_t v : {a, b, c})
        if (m_.kind[std::size_t(v)] == VertexKind::free && m_.hint[std::size_t(v)] >= 0)
            return surface_.normal(m_.hint[std::size_t(v)]);
    // All on curves: the reference under the centroid.
    const Vec3 &pa = m_.pos[std::size_t(a)], &pb = m_.pos[std::size_t(b)], &pc = m_.pos[std::size_t(c)];
    const Vec3 centre = scale(add(pa, add(pb, pc)), 1.0 / 3);
    return surface_.normal(surface_.closest(centre, m_.hint[std::size_t(a)] >= 0 && m_.kind[std::size_t(a)] == VertexKind::free ? m_.hint[std::size_t(a)] : -1).triangle);
}

bool Remesher::face_ok(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& old_normal,
                       const Vec3& reference) const {
    const Vec3 e0 = sub(p1, p0), e1 = sub(p2, p1), e2 = sub(p0, p2);
    const double longest2 = std::max(length2(e0), std::max(length2(e1), length2(e2)));
    const Vec3 n = cross(e0, sub(p2, p0));
    const double n2 = dot(n, n);
    const double twice_area = n2 > 1e-280 && n2 < 1e280 ? std::sqrt(n2) : length(n);
    if (!(twice_area > kDegenerate * longest2)) return false;
    const Vec3 u = scale(n, 1 / twice_area);
    if (!(dot(u, old_normal) > kFoldCos)) return false;
    return !(length2(reference) > 0) || dot(u, reference) > kReferenceCos;
}

int32_t Remesher::target_valence(int32_t v) const {
    if (!m_.boundary[std::size_t(v)]) return 6;
    const int32_t o = m_.origin[std::size_t(v)];
    if (m_.kind[std::size_t(v)] != VertexKind::pinned || o < 0) return 4;
    // A corner of angle a is best served by a fan of a / 60 degrees faces.
    const double angle = kPi - ref_.angle_defect[std::size_t(o)];
    return std::max(2, 1 + int32_t(std::lround(angle / (kPi / 3))));
}

// --- classification -------------------------------------------------------------------------------

void Remesher::classify() {
    const int32_t nv = m_.vertex_count();
    Vector<int32_t> count(std::size_t(nv), 0, memory_), first_tag(std::size_t(nv), -1, memory_);
    Vector<uint8_t> mixed(std::size_t(nv), 0, memory_), pin(std::size_t(nv), 0, memory_);
    for (int32_t h = 0; h < int32_t(m_.from.size()); ++h) {
        const int32_t t = m_.tag[std::size_t(h)], w = m_.twin[std::size_t(h)];
        if (t == -1 || (w >= 0 && w < h)) continue;
        for (int32_t v : {m_.from[std::size_t(h)], m_.to(h)}) {
            if (count[std::size_t(v)]++ == 0) first_tag[std::size_t(v)] = t;
            else if (first_tag[std::size_t(v)] != t) mixed[std::size_t(v)] = 1;
        }
    }
    for (const SurfaceCorner& c : ref_.corners) pin[std::size_t(c.vertex)] = 1;
    for (const SurfaceLoop& l : ref_.loops) pin[std::size_t(l.vertices[0])] = 1;
    for (const SurfaceFeature& f : ref_.features) pin[std::size_t(f.vertices[0])] = 1;
    for (int32_t v = 0; v < nv; ++v) {
        const std::size_t i = std::size_t(v);
        if (count[i] == 0) {
            m_.kind[i] = VertexKind::free;
            m_.hint[i] = m_.out[i] / 3;  // the mesh is the reference: its own face
            continue;
        }
        bool pinned = pin[i] || count[i] != 2 || mixed[i];
        if (!pinned) {
            // Where the curve bends, it stays.
            Vec3 ends[2];
            int32_t found = 0;
            auto take = [&](int32_t h, int32_t w) {
                if (m_.tag[std::size_t(h)] == first_tag[i] && found < 2) ends[found++] = m_.pos[std::size_t(w)];
            };
            m_.for_each_out(
                v,
                [&](int32_t h) {
                    take(h, m_.to(h));
                    return true;
                },
                [&](int32_t h) { take(h, m_.from[std::size_t(h)]); });
            const Vec3& p = m_.pos[i];
            pinned = found != 2 || kPi - angle_between(sub(ends[0], p), sub(ends[1], p)) > kBendPin;
        }
        if (pinned) {
            m_.kind[i] = VertexKind::pinned;
            ++stats_.pinned_vertices;
            continue;
        }
        m_.kind[i] = VertexKind::curve;
        m_.curve[i] = curves_.curve_of_tag(first_tag[i]);
        m_.hint[i] = curves_.closest(m_.curve[i], m_.pos[i]).segment;
    }
}

// --- split -------------------------------------------------------------------------------------------

// Rounds over the edges too long at each round's start, longest first (each split halves its
// edge, and may leave the edges to the far corners long: the next round takes them), until
// none is left or the round limit.
void Remesher::split_long_edges() {
    struct Long {
        double length2;
        int32_t a, b;
    };
    Vector<Long> edges(memory_);
    for (int32_t round = 0; round < kSplitRounds; ++round) {
        edges.clear();
        for (int32_t h = 0; h < int32_t(m_.from.size()); ++h) {
            const int32_t g = m_.twin[std::size_t(h)];
            if (!m_.face_alive[std::size_t(h / 3)] || (g >= 0 && g < h)) continue;  // each edge once
            const int32_t a = m_.from[std::size_t(h)], b = m_.to(h);
            const double l2 = length2(sub(m_.pos[std::size_t(b)], m_.pos[std::size_t(a)]));
            if (l2 > long2_) edges.push_back({l2, a, b});
        }
        if (edges.empty()) return;
        std::sort(edges.begin(), edges.end(), [](const Long& x, const Long& y) {
            return x.length2 != y.length2 ? x.length2 > y.length2 : x.a != y.a ? x.a < y.a : x.b < y.b;
        });
        for (const Long& e : edges) split_edge(e.a, e.b);
    }
}

// Splits edge (a, b) if it is still there (a neighbour's split may have cut it already).
void Remesher::split_edge(int32_t ea, int32_t eb) {
    int32_t h = m_.find_halfedge(ea, eb);
    if (h < 0) h = m_.find_halfedge(eb, ea);
    if (h < 0) return;
    const int32_t g = m_.twin[std::size_t(h)];
    const int32_t a = m_.from[std::size_t(h)], b = m_.to(h);
    const Vec3 pa = m_.pos[std::size_t(a)], pb = m_.pos[std::size_t(b)];
    if (m_.face_count() + 2 > kMaxInputTriangles)
        fail(Status::limit, {}, "remesh: more than %lld triangles", static_cast<long long>(kMaxInputTriangles));
    const Vec3 mid = scale(add(pa, pb), 0.5);
    const int32_t t = m_.tag[std::size_t(h)];
    Vec3 p;
    int32_t m;
    if (t != -1) {
        const int32_t c = curves_.curve_of_tag(t);
        const int32_t hint = m_.curve[std::size_t(a)] == c   ? m_.hint[std::size_t(a)]
                             : m_.curve[std::size_t(b)] == c ? m_.hint[std::size_t(b)]
                                                             : -1;
        const CurvePoint q = curves_.closest(c, mid, hint);
        p = q.point;
        m = m_.add_vertex(mid, VertexKind::curve, c, g < 0, q.segment);
    } else {
        const int32_t hint = m_.kind[std::size_t(a)] == VertexKind::free   ? m_.hint[std::size_t(a)]
                             : m_.kind[std::size_t(b)] == VertexKind::free ? m_.hint[std::size_t(b)]
                                                                           : -1;
        const SurfacePoint q = surface_.closest(mid, hint);
        p = q.point;
        m = m_.add_vertex(mid, VertexKind::free, -1, false, q.triangle);
    }
    // The halves of a face are flat; moved onto the reference they must not fold (else the
    // midpoint stays, and relaxation projects it later).
    const Vec3 n1 = face_normal(h / 3), n2 = g >= 0 ? face_normal(g / 3) : Vec3{};
    const Vec3& pc = m_.pos[std::size_t(m_.from[std::size_t(EditMesh::prev(h))])];
    bool ok = face_ok(pa, p, pc, n1, {}) && face_ok(p, pb, pc, n1, {});
    if (ok && g >= 0) {
        const Vec3& pd = m_.pos[std::size_t(m_.from[std::size_t(EditMesh::prev(g))])];
        ok = face_ok(pb, p, pd, n2, {}) && face_ok(p, pa, pd, n2, {});
    }
    if (ok) m_.pos[std::size_t(m)] = p;
    m_.split(h, m);
    ++stats_.splits;
}

// --- collapse -----------------------------------------------------------------------------------------

bool Remesher::can_collapse(int32_t h, bool remove_to) const {
    const int32_t a = m_.from[std::size_t(h)], b = m_.to(h);
    const int32_t r = remove_to ? b : a, k = remove_to ? a : b;
    const std::size_t ri = std::size_t(r);
    // The removed vertex may only slide along its own curve into the kept one.
    if (m_.kind[ri] == VertexKind::pinned) return false;
    if (m_.kind[ri] == VertexKind::curve &&
        (m_.tag[std::size_t(h)] == -1 || curves_.curve_of_tag(m_.tag[std::size_t(h)]) != m_.curve[ri]))
        return false;
    const int32_t g = m_.twin[std::size_t(h)];
    if (m_.boundary[ri] && m_.boundary[std::size_t(k)] && g >= 0) return false;  // would pinch the surface
    // Each face on the edge: its two other edges merge; at most one may be a cut, and not both
    // may be loop edges (the face would leave a dangling vertex).
    auto wing_ok = [&](int32_t e) {
        const int32_t e1 = EditMesh::next(e), e2 = EditMesh::prev(e);
        if (m_.tag[std::size_t(e1)] != -1 && m_.tag[std::size_t(e2)] != -1) return false;
        if (m_.twin[std::size_t(e1)] < 0 && m_.twin[std::size_t(e2)] < 0) return false;
        const int32_t c = m_.from[std::size_t(e2)];
        return m_.valence[std::size_t(c)] > (m_.boundary[std::size_t(c)] ? 2 : 3);
    };
    if (!wing_ok(h) || (g >= 0 && !wing_ok(g))) return false;
    const int32_t joined = m_.valence[ri] + m_.valence[std::size_t(k)] - (g >= 0 ? 4 : 3);
    if (joined < (m_.boundary[std::size_t(k)] ? 2 : 3)) return false;
    // No edge of the kept vertex may grow too long (checked first: it refuses most).
    const Vec3& pk = m_.pos[std::size_t(k)];
    bool ok = true;
    m_.for_each_out(
        r,
        [&](int32_t e) { return ok = !(length2(sub(m_.pos[std::size_t(m_.to(e))], pk)) > long2_); },
        [&](int32_t e) {
            if (length2(sub(m_.pos[std::size_t(m_.from[std::size_t(e)])], pk)) > long2_) ok = false;
        });
    if (!ok) return false;
    // Link condition: the ends share exactly the neighbours opposite the edge.
    ++stamp_id_;
    m_.for_each_out(
        r,
        [&](int32_t e) {
            stamp_[std::size_t(m_.to(e))] = stamp_id_;
            return true;
        },
        [&](int32_t e) { stamp_[std::size_t(m_.from[std::size_t(e)])] = stamp_id_; });
    int32_t shared = 0;
    m_.for_each_out(
        k,
        [&](int32_t e) {
            shared += stamp_[std::size_t(m_.to(e))] == stamp_id_;
            return true;
        },
        [&](int32_t e) { shared += stamp_[std::size_t(m_.from[std::size_t(e)])] == stamp_id_; });
    if (shared != (g >= 0 ? 2 : 1)) return false;
    // Along a curve, the new edge must follow it: its middle within a tenth of its length of the
    // curve (else a coarse target would cut arcs into chords and move the corners' angles).
    if (m_.kind[ri] == VertexKind::curve) {
        int32_t other = -1;
        auto take = [&](int32_t e, int32_t w) {
            if (w != k && m_.tag[std::size_t(e)] == m_.tag[std::size_t(h)]) other = w;
        };
        m_.for_each_out(
            r,
            [&](int32_t e) {
                take(e, m_.to(e));
                return true;
            },
            [&](int32_t e) { take(e, m_.from[std::size_t(e)]); });
        if (other >= 0) {
            const Vec3& po = m_.pos[std::size_t(other)];
            const Vec3 mid = scale(add(pk, po), 0.5);
            const CurvePoint q = curves_.closest(m_.curve[ri], mid, m_.hint[ri]);
            if (q.distance2 > 0.01 * length2(sub(po, pk))) return false;
        }
    }
    // The faces that keep r, with r at k's place, must not fold.
    const int32_t f1 = h / 3, f2 = g >= 0 ? g / 3 : -1;
    m_.for_each_out(
        r,
        [&](int32_t e) {
            const int32_t f = e / 3;
            if (f == f1 || f == f2) return true;
            const int32_t x = m_.to(e), y = m_.from[std::size_t(EditMesh::prev(e))];
            ok = face_ok(pk, m_.pos[std::size_t(x)], m_.pos[std::size_t(y)], face_normal(f), reference_normal(k, x, y));
            return ok;
        },
        [](int32_t) {});
    return ok;
}

void Remesher::collapse_short_edges() {
    if (stamp_.size() < m_.pos.size()) stamp_.resize(m_.pos.size(), 0);
    for (int32_t f = 0; f < m_.face_count(); ++f) {
        for (int32_t i = 0; i < 3 && m_.face_alive[std::size_t(f)]; ++i) {
            const int32_t h = 3 * f + i;
            const int32_t a = m_.from[std::size_t(h)], b = m_.to(h);
            if (!(length2(sub(m_.pos[std::size_t(b)], m_.pos[std::size_t(a)])) < short2_)) continue;
            // Move the freer end: a free vertex before a curve one.
            const bool first_to = m_.kind[std::size_t(b)] < m_.kind[std::size_t(a)];
            bool done = false;
            for (bool remove_to : {first_to, !first_to})
                if (can_collapse(h, remove_to)) {
                    m_.collapse(h, remove_to);
                    done = true;
                    break;
                }
            if (done) ++stats_.collapses;
            else ++stats_.refused_collapses;
        }
    }
}

// --- flip ---------------------------------------------------------------------------------------------

bool Remesher::flip_improves(int32_t h) const {
    const int32_t g = m_.twin[std::size_t(h)];
    if (g < 0 || m_.tag[std::size_t(h)] != -1) return false;
    const int32_t a = m_.from[std::size_t(h)], b = m_.to(h);
    const int32_t c = m_.from[std::size_t(EditMesh::prev(h))], d = m_.from[std::size_t(EditMesh::prev(g))];
    if (c == d) return false;
    auto low = [&](int32_t v) { return m_.valence[std::size_t(v)] <= (m_.boundary[std::size_t(v)] ? 2 : 3); };
    if (low(a) || low(b)) return false;
    auto dev = [&](int32_t v, int32_t change) {
        const int32_t e = m_.valence[std::size_t(v)] + change - target_valence(v);
        return e * e;
    };
    const int32_t before = dev(a, 0) + dev(b, 0) + dev(c, 0) + dev(d, 0);
    const int32_t after = dev(a, -1) + dev(b, -1) + dev(c, 1) + dev(d, 1);
    if (after >= before) return false;
    if (m_.find_halfedge(c, d) >= 0 || m_.find_halfedge(d, c) >= 0) return false;  // the edge exists
    const Vec3 &pa = m_.pos[std::size_t(a)], &pb = m_.pos[std::size_t(b)], &pc = m_.pos[std::size_t(c)],
               &pd = m_.pos[std::size_t(d)];
    const Vec3 n1 = face_normal(h / 3), n2 = face_normal(g / 3);
    const Vec3 ra = reference_normal(a, d, c), rb = reference_normal(b, c, d);
    if (!face_ok(pa, pd, pc, n1, ra) || !face_ok(pa, pd, pc, n2, ra)) return false;
    if (!face_ok(pb, pc, pd, n1, rb) || !face_ok(pb, pc, pd, n2, rb)) return false;
    const Vec3 m1 = unit(cross(sub(pd, pa), sub(pc, pa))), m2 = unit(cross(sub(pc, pb), sub(pd, pb)));
    return dot(m1, m2) >= std::min(dot(n1, n2), kFlipCreaseCos);
}

void Remesher::flip_edges() {
    for (int32_t h = 0; h < int32_t(m_.from.size()); ++h) {
        if (!m_.face_alive[std::size_t(h / 3)]) continue;
        const int32_t g = m_.twin[std::size_t(h)];
        if (g < h) continue;  // each inner edge once
        if (!flip_improves(h)) continue;
        m_.flip(h);
        ++stats_.flips;
    }
}

// --- relax and project -----------------------------------------------------------------------------

void Remesher::relax_vertex(int32_t v) {
    const std::size_t i = std::size_t(v);
    const VertexKind kind = m_.kind[i];
    if (kind == VertexKind::pinned) return;
    const Vec3 p = m_.pos[i];
    Vec3 target;
    int32_t hint = -1;
    if (kind == VertexKind::free) {
        // Towards the centroid of the neighbours, in the tangent plane, then onto the reference.
        Vec3 sum{}, normal{};
        int32_t n = 0;
        m_.for_each_out(
            v,
            [&](int32_t e) {
                sum = add(sum, m_.pos[std::size_t(m_.to(e))]);
                normal = add(normal, cross(sub(m_.pos[std::size_t(m_.to(e))], p),
                                           sub(m_.pos[std::size_t(m_.from[std::size_t(EditMesh::prev(e))])], p)));
                ++n;
                return true;
            },
            [&](int32_t e) {
                sum = add(sum, m_.pos[std::size_t(m_.from[std::size_t(e)])]);
                ++n;
            });
        if (n == 0) return;
        const Vec3 u = unit(normal);
        Vec3 move = sub(scale(sum, 1.0 / n), p);
        move = sub(move, scale(u, dot(move, u)));
        SurfacePoint q = surface_.closest(add(p, move), m_.hint[i]);
        target = q.point;
        hint = q.triangle;
    } else {
        // Towards the middle of its two curve neighbours, then onto its polyline.
        Vec3 ends[2];
        int32_t found = 0;
        const int32_t c = m_.curve[i];
        auto take = [&](int32_t e, int32_t w) {
            const int32_t t = m_.tag[std::size_t(e)];
            if (t != -1 && curves_.curve_of_tag(t) == c && found < 2) ends[found++] = m_.pos[std::size_t(w)];
        };
        m_.for_each_out(
            v,
            [&](int32_t e) {
                take(e, m_.to(e));
                return true;
            },
            [&](int32_t e) { take(e, m_.from[std::size_t(e)]); });
        if (found != 2) return;
        CurvePoint q = curves_.closest(c, scale(add(ends[0], ends[1]), 0.5), m_.hint[i]);
        target = q.point;
        hint = q.segment;
    }
    // Every face round v must stay unfolded with v at its new place.
    const int32_t old_hint = m_.hint[i];
    m_.hint[i] = hint;
    bool ok = true;
    m_.for_each_out(
        v,
        [&](int32_t e) {
            const int32_t x = m_.to(e), y = m_.from[std::size_t(EditMesh::prev(e))];
            ok = face_ok(target, m_.pos[std::size_t(x)], m_.pos[std::size_t(y)], face_normal(e / 3),
                         reference_normal(v, x, y));
            return ok;
        },
        [](int32_t) {});
    if (!ok) {
        m_.hint[i] = old_hint;
        return;
    }
    m_.pos[i] = target;
    ++stats_.moves;
}

void Remesher::relax() {
    for (int32_t v = 0; v < m_.vertex_count(); ++v)
        if (m_.vertex_alive[std::size_t(v)]) relax_vertex(v);
}

// --- the result as a Surface -----------------------------------------------------------------------

// The edges of a feature, walked from one end (or round from its first vertex).
void feature_line(const EditMesh& m, int32_t tag, int32_t start, int32_t end, bool closed, Vector<int32_t>& line) {
    line.clear();
    line.push_back(start);
    int32_t previous = -1, at = start;
    for (int32_t steps = 0; steps <= m.vertex_count(); ++steps) {
        int32_t next = -1;
        m.for_each_out(
            at,
            [&](int32_t e) {
                if (m.tag[std::size_t(e)] != tag || m.to(e) == previous) return true;
                next = m.to(e);
                return false;
            },
            [](int32_t) {});
        if (next < 0) fail(Status::internal, {}, "remesh: a feature breaks off at vertex %d", int(at));
        line.push_back(next);
        previous = at;
        at = next;
        if (closed ? at == start : at == end) return;
    }
    fail(Status::internal, {}, "remesh: a feature does not end");
}

void Remesher::build_output(Surface& out) {
    m_.compact(face_map_, vertex_map_);
    const int32_t nv = m_.vertex_count(), nf = m_.face_count();
    TriangleSoup soup(memory_);
    soup.name = "remeshed surface";
    soup.points.assign(m_.pos.begin(), m_.pos.end());
    soup.triangles.reserve(std::size_t(nf));
    for (int32_t f = 0; f < nf; ++f)
        soup.triangles.push_back({m_.from[std::size_t(3 * f)], m_.from[std::size_t(3 * f + 1)],
                                  m_.from[std::size_t(3 * f + 2)]});
    soup.input_faces = nf;
    // Each feature becomes a line of the soup, so that cleaning finds it again without angles.
    Vector<int32_t> vertex_of_origin(ref_.points.size(), -1, memory_);
    for (int32_t v = 0; v < nv; ++v)
        if (m_.origin[std::size_t(v)] >= 0) vertex_of_origin[std::size_t(m_.origin[std::size_t(v)])] = v;
    for (int32_t k = 0; k < int32_t(ref_.features.size()); ++k) {
        const SurfaceFeature& f = ref_.features[std::size_t(k)];
        const int32_t start = vertex_of_origin[std::size_t(f.vertices.front())];
        const int32_t end = vertex_of_origin[std::size_t(f.vertices.back())];
        if (start < 0 || (!f.closed && end < 0)) fail(Status::internal, {}, "remesh: a feature end was removed");
        soup.lines.emplace_back(memory_);
        feature_line(m_, -2 - k, start, end, f.closed, soup.lines.back().points);
    }
    SurfaceOptions o;
    o.feature_angle_deg = 0;
    try {
        build_surface(out, soup, o, memory_);
    } catch (const Failure& failure) {
        fail(Status::internal, {}, "remesh: the remeshed surface does not clean: %s", failure.message());
    }
    if (out.welded_vertices != 0 || out.flipped_faces != 0 || out.vertex_count() != nv || out.triangle_count() != nf)
        fail(Status::internal, {}, "remesh: the remeshed surface lost vertices or faces in cleaning");
    // Features and loops in the reference's order: their edge tags in out name our tags.
    const int32_t nl = int32_t(ref_.loops.size()), nfe = int32_t(ref_.features.size());
    if (int32_t(out.loops.size()) != nl || int32_t(out.features.size()) != nfe)
        fail(Status::internal, {}, "remesh: %d loops and %d features became %d and %d", int(nl), int(nfe),
             int(out.loops.size()), int(out.features.size()));
    Vector<int32_t> loop_to(std::size_t(nl), -1, memory_), feature_to(std::size_t(nfe), -1, memory_);
    for (int32_t e = 0; e < 3 * nf; ++e) {
        const int32_t t = out.edge_tags[std::size_t(e)];
        if (t == -1) continue;
        // The Surface's edge opposite corner k is our half-edge from corner k + 1.
        const int32_t ours = m_.tag[std::size_t(3 * (e / 3) + (e % 3 + 1) % 3)];
        if ((t >= 0) != (ours >= 0)) fail(Status::internal, {}, "remesh: a loop edge became a feature edge");
        if (t >= 0) loop_to[std::size_t(t)] = ours;
        else feature_to[std::size_t(-2 - t)] = -2 - ours;
    }
    Vector<SurfaceLoop> loops(memory_);
    Vector<SurfaceFeature> features(memory_);
    for (int32_t k = 0; k < nl; ++k) loops.emplace_back(memory_);
    for (int32_t k = 0; k < nfe; ++k) features.emplace_back(memory_);
    for (int32_t k = 0; k < nl; ++k) {
        const int32_t to = loop_to[std::size_t(k)];
        if (to < 0 || to >= nl || !loops[std::size_t(to)].vertices.empty())
            fail(Status::internal, {}, "remesh: the loops do not match the reference's");
        loops[std::size_t(to)].vertices.swap(out.loops[std::size_t(k)].vertices);
    }
    for (int32_t k = 0; k < nfe; ++k) {
        const int32_t to = feature_to[std::size_t(k)];
        if (to < 0 || to >= nfe || !features[std::size_t(to)].vertices.empty())
            fail(Status::internal, {}, "remesh: the features do not match the reference's");
        features[std::size_t(to)].vertices.swap(out.features[std::size_t(k)].vertices);
        features[std::size_t(to)].closed = out.features[std::size_t(k)].closed;
        features[std::size_t(to)].line = ref_.features[std::size_t(to)].line;
    }
    for (int32_t& t : out.edge_tags) {
        if (t >= 0) t = loop_to[std::size_t(t)];
        else if (t != -1) t = -2 - feature_to[std::size_t(-2 - t)];
    }
    out.loops.swap(loops);
    out.features.swap(features);
    // What the reference came from, and where each vertex and face lies on it.
    for (int32_t v = 0; v < nv; ++v) {
        const int32_t o = m_.origin[std::size_t(v)];
        out.source_point[std::size_t(v)] = o >= 0 ? ref_.source_point[std::size_t(o)] : -1;
    }
    for (int32_t f = 0; f < nf; ++f) {
        const int32_t* t = &out.triangles[std::size_t(3 * f)];
        Vec3 centre = scale(add(out.points[std::size_t(t[0])], add(out.points[std::size_t(t[1])], out.points[std::size_t(t[2])])),
                            1.0 / 3);
        int32_t hint = -1;
        for (int32_t k = 0; k < 3 && hint < 0; ++k)
            if (m_.kind[std::size_t(t[k])] == VertexKind::free) hint = m_.hint[std::size_t(t[k])];
        const int32_t r = surface_.closest(centre, hint).triangle;
        out.source_triangle[std::size_t(f)] = ref_.source_triangle[std::size_t(r)];
    }
    out.options = ref_.options;
    out.input_points = ref_.input_points;
    out.input_faces = ref_.input_faces;
    out.welded_vertices = ref_.welded_vertices;
    out.unreferenced_points = ref_.unreferenced_points;
    out.flipped_faces = ref_.flipped_faces;
    out.sharp_edges = ref_.sharp_edges;
}

void Remesher::run(Surface& out, RemeshStats& stats) {
    // Room for the expected mesh up front: the arena does not reuse what a growing vector leaves.
    const double expected = ref_.area / (0.4330127018922193 * h_ * h_);
    const std::size_t faces = std::size_t(std::max<double>(ref_.triangle_count(), 2.0 * expected)) + 16;
    const std::size_t vertices = faces / 2 + ref_.points.size() + 16;
    m_.load(ref_, faces, vertices);
    stamp_.reserve(vertices);
    stamp_.assign(m_.pos.size(), 0);
    classify();
    for (int32_t it = 0; it < options_.iterations; ++it) {

        split_long_edges();
        collapse_short_edges();
        m_.compact(face_map_, vertex_map_);
        flip_edges();
        for (int32_t s = 0; s < options_.smoothing_steps; ++s) relax();
    }
    build_output(out);
    stats = stats_;
}

}  // namespace

void remesh_surface(Surface& out, const Surface& reference, const RemeshOptions& options,
                    std::pmr::memory_resource* memory, RemeshStats* stats) {
    const double h = options.target_edge;
    if (!(h > 0) || !std::isfinite(h))
        fail(Status::usage, {}, "remesh: the target edge length must be a finite positive number, not %g", h);
    if (options.iterations < 0 || options.smoothing_steps < 0)
        fail(Status::usage, {}, "remesh: iterations and smoothing steps must be >= 0");
    if (reference.triangle_count() == 0) fail(Status::geometry, {}, "remesh: the reference surface has no triangles");
    const double expected = reference.area / (0.4330127018922193 * h * h);
    if (!(expected <= double(kMaxInputTriangles)))
        fail(Status::limit, {}, "remesh: edge length %g on area %g needs about %.3g triangles, over the limit of %lld",
             h, reference.area, expected, static_cast<long long>(kMaxInputTriangles));
    Remesher r(reference, options, memory);
    RemeshStats s;
    r.run(out, s);
    if (stats) *stats = s;
}

}  // namespace crossblock
