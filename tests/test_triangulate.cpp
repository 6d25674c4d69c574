// Property tests of the triangulator (paper §4.5): over seeded families of random and degenerate domains, scaled and rotated, the mesh is a valid, conforming, constrained Delaunay, well-shaped, well-sized triangulation of exactly the domain.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory_resource>
#include <string>
#include <vector>

#include "core/failure.hpp"
#include "core/predicates.hpp"
#include "counting_resource.hpp"
#include "domains.hpp"
#include "geometry/domain.hpp"
#include "geometry/metric.hpp"
#include "geometry/parse.hpp"
#include "mesh/quality.hpp"
#include "mesh/triangulate.hpp"

using crossblock::Domain;
using crossblock::Failure;
using crossblock::Metric;
using crossblock::Status;
using crossblock::TriangulateOptions;
using crossblock::TriMesh;
using crossblock::Vec2;
using cbtest::DomainSpec;
using cbtest::FeatureSpec;
using cbtest::LoopSpec;
using cbtest::Rng;

namespace {

constexpr long double kPiL = 3.141592653589793238462643383279502884L;

bool read_domain(Domain& d, const std::string& text, std::string* error = nullptr) {
    d.name = "t.cbg";
    try {
        crossblock::parse_cbg(d, text.data(), text.size());
        crossblock::validate_domain(d);
        return true;
    } catch (const Failure& f) {
        if (error) *error = f.message();
        return false;
    }
}

LoopSpec loop_of(std::vector<Vec2> points) {
    LoopSpec l;
    l.points = std::move(points);
    l.corner.assign(l.points.size(), 0);
    return l;
}

FeatureSpec feature_of(std::vector<Vec2> points) {
    FeatureSpec f;
    f.points = std::move(points);
    return f;
}

std::vector<Vec2> rectangle(double x0, double y0, double x1, double y1) {
    return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

// --- an independent reading of the input: segments cut at the input points on them, and the
// input angles at every input point, from the domain itself ---

struct InputSegment {
    int32_t a, b;   // mesh vertices (through TriMesh::input_vertices)
    int32_t owner;  // tag encoding
};

long double angle_between(Vec2 u, Vec2 v) {
    long double ux = u.x, uy = u.y, vx = v.x, vy = v.y;
    return std::atan2(std::fabs(ux * vy - uy * vx), ux * vx + uy * vy);
}

// Crossing number against one loop, with exact orientation signs.
bool inside_loop(Vec2 p, const crossblock::Vector<Vec2>& poly) {
    bool inside = false;
    std::size_t n = poly.size();
    for (std::size_t i = 0; i < n; ++i) {
        Vec2 a = poly[i], b = poly[(i + 1) % n];
        if ((a.y > p.y) != (b.y > p.y)) {
            int o = crossblock::orient2d_sign(a, b, p);
            if ((b.y > a.y) ? o > 0 : o < 0) inside = !inside;
        }
    }
    return inside;
}

bool inside_domain(Vec2 p, const Domain& d) {
    if (!inside_loop(p, d.loops[0].points)) return false;
    for (std::size_t l = 1; l < d.loops.size(); ++l)
        if (inside_loop(p, d.loops[l].points)) return false;
    return true;
}

struct Problems {
    int64_t arrays = 0, inputs = 0, inverted = 0, asymmetric = 0, duplicate_edges = 0, tags = 0;
    int64_t unrecovered = 0, stray = 0, not_delaunay = 0, flags = 0, small_angle_flags = 0;
    int64_t bad_angles = 0, long_edges = 0, exempt = 0;
    long double area = 0;
    double worst_angle = 180;  // smallest angle outside the exempt triangles
    std::string first;
    void note(int64_t& counter, const std::string& what) {
        if (counter++ == 0 && first.empty()) first = what;
    }
    int64_t total() const {
        return arrays + inputs + inverted + asymmetric + duplicate_edges + tags + unrecovered + stray +
               not_delaunay + flags + small_angle_flags + bad_angles + long_edges;
    }
};

// Everything the issue promises of a mesh, checked from the domain and the mesh alone.
Problems check_mesh(const Domain& d, const Metric& metric, const TriMesh& m, double min_angle_deg,
                    bool refined) {
    Problems p;
    const int32_t nv = m.vertex_count(), nt = m.triangle_count();
    if (m.triangles.size() != 3 * std::size_t(nt) || m.neighbours.size() != m.triangles.size() ||
        m.edge_tags.size() != m.triangles.size() || m.vertex_flags.size() != std::size_t(nv) ||
        m.vertex_owner.size() != std::size_t(nv)) {
        p.note(p.arrays, "array sizes");
        return p;
    }
    for (int32_t v : m.triangles)
        if (v < 0 || v >= nv) {
            p.note(p.arrays, "vertex index out of range");
            return p;
        }
    auto V = [&](int32_t t, int32_t i) { return m.triangles[3 * std::size_t(t) + std::size_t((i % 3 + 3) % 3)]; };
    auto P = [&](int32_t v) { return m.vertices[std::size_t(v)]; };

    // Input points come back bit for bit, and each maps to a vertex flagged as input.
    std::vector<Vec2> input_points;
    for (const auto& l : d.loops) input_points.insert(input_points.end(), l.points.begin(), l.points.end());
    for (const auto& f : d.features) input_points.insert(input_points.end(), f.points.begin(), f.points.end());
    if (m.input_vertices.size() != input_points.size()) {
        p.note(p.arrays, "input_vertices size");
        return p;
    }
    std::vector<char> is_input(static_cast<std::size_t>(nv), 0);
    for (std::size_t i = 0; i < input_points.size(); ++i) {
        int32_t v = m.input_vertices[i];
        if (v < 0 || v >= nv || !(P(v) == input_points[i])) {
            p.note(p.inputs, "input point moved or unmapped");
            return p;
        }
        is_input[std::size_t(v)] = 1;
    }

    // Orientation, exactly.
    for (int32_t t = 0; t < nt; ++t)
        if (crossblock::orient2d(P(V(t, 0)), P(V(t, 1)), P(V(t, 2))) <= 0)
            p.note(p.inverted, "triangle " + std::to_string(t) + " not counter-clockwise");

    // Every directed edge once; neighbours symmetric; tags alike on both sides; -1 only on loops.
    std::vector<uint64_t> directed;
    directed.reserve(3 * std::size_t(nt));
    for (int32_t t = 0; t < nt; ++t)
        for (int32_t i = 0; i < 3; ++i)
            directed.push_back((uint64_t(uint32_t(V(t, i + 1))) << 32) | uint32_t(V(t, i + 2)));
    std::sort(directed.begin(), directed.end());
    if (std::adjacent_find(directed.begin(), directed.end()) != directed.end())
        p.note(p.duplicate_edges, "a directed edge appears twice (mesh not a manifold)");
    for (int32_t t = 0; t < nt; ++t) {
        for (int32_t i = 0; i < 3; ++i) {
            const std::size_t h = 3 * std::size_t(t) + std::size_t(i);
            const int32_t a = V(t, i + 1), b = V(t, i + 2), n = m.neighbours[h], tag = m.edge_tags[h];
            bool reverse = std::binary_search(directed.begin(), directed.end(),
                                              (uint64_t(uint32_t(b)) << 32) | uint32_t(a));
            if (n < 0) {
                if (n != -1 || reverse || !crossblock::tag_is_loop(tag))
                    p.note(p.asymmetric, "a -1 neighbour off the boundary");
                continue;
            }
            if (n >= nt) {
                p.note(p.asymmetric, "neighbour out of range");
                continue;
            }
            int32_t j = -1;
            for (int32_t k = 0; k < 3; ++k)
                if (V(n, k + 1) == b && V(n, k + 2) == a) j = k;
            if (j < 0 || m.neighbours[3 * std::size_t(n) + std::size_t(j)] != t) {
                p.note(p.asymmetric, "neighbours not symmetric");
                continue;
            }
            if (m.edge_tags[3 * std::size_t(n) + std::size_t(j)] != tag) p.note(p.tags, "tags differ across an edge");
            if (crossblock::tag_is_loop(tag)) p.note(p.tags, "a loop edge with a neighbour");
            if (tag != -1 && !crossblock::tag_is_loop(tag) &&
                !(crossblock::tag_is_feature(tag) && crossblock::tag_feature(tag) < int32_t(d.features.size())))
                p.note(p.tags, "a tag that names nothing");
            if (crossblock::tag_is_loop(tag) && tag >= int32_t(d.loops.size())) p.note(p.tags, "loop tag out of range");
            // Locally Delaunay, by the exact in-circle test, wherever the edge is free.
            if (tag == -1 && crossblock::incircle(P(V(t, 0)), P(V(t, 1)), P(V(t, 2)), P(V(n, j))) > 0)
                p.note(p.not_delaunay, "an unconstrained edge is not locally Delaunay");
        }
    }

    // Area.
    for (int32_t t = 0; t < nt; ++t) {
        Vec2 a = P(V(t, 0)), b = P(V(t, 1)), c = P(V(t, 2));
        p.area += 0.5L * (((long double)b.x - a.x) * ((long double)c.y - a.y) -
                          ((long double)b.y - a.y) * ((long double)c.x - a.x));
    }

    // Input segments, cut at input points lying on them (T-junctions, feature ends on loops).
    std::vector<InputSegment> raw;
    std::size_t base = 0;
    for (std::size_t l = 0; l < d.loops.size(); ++l) {
        std::size_t n = d.loops[l].points.size();
        for (std::size_t k = 0; k < n; ++k)
            raw.push_back({m.input_vertices[base + k], m.input_vertices[base + (k + 1) % n], int32_t(l)});
        base += n;
    }
    for (std::size_t f = 0; f < d.features.size(); ++f) {
        std::size_t n = d.features[f].points.size();
        for (std::size_t k = 0; k + 1 < n; ++k)
            raw.push_back({m.input_vertices[base + k], m.input_vertices[base + k + 1], crossblock::feature_tag(int32_t(f))});
        base += n;
    }
    std::vector<int32_t> inputs;
    for (int32_t v = 0; v < nv; ++v)
        if (is_input[std::size_t(v)]) inputs.push_back(v);
    std::vector<InputSegment> segs;
    for (const InputSegment& s : raw) {
        Vec2 a = P(s.a), b = P(s.b);
        std::vector<std::pair<long double, int32_t>> on;
        for (int32_t v : inputs) {
            if (v == s.a || v == s.b) continue;
            Vec2 q = P(v);
            if (crossblock::orient2d(a, b, q) != 0) continue;
            if (dot(q - a, b - a) <= 0 || dot(q - b, a - b) <= 0) continue;
            on.push_back({(long double)dot(q - a, b - a), v});
        }
        std::sort(on.begin(), on.end());
        int32_t from = s.a;
        for (auto& o : on) {
            segs.push_back({from, o.second, s.owner});
            from = o.second;
        }
        segs.push_back({from, s.b, s.owner});
    }

    // Tagged edges, undirected, once each.
    struct TaggedEdge {
        int32_t u, v, tag;
        bool used;
    };
    std::vector<TaggedEdge> tagged;
    std::vector<std::vector<int32_t>> at(static_cast<std::size_t>(nv));
    std::vector<char> on_loop(static_cast<std::size_t>(nv), 0), on_feature(std::size_t(nv), 0);
    for (int32_t t = 0; t < nt; ++t)
        for (int32_t i = 0; i < 3; ++i) {
            int32_t tag = m.edge_tags[3 * std::size_t(t) + std::size_t(i)];
            if (tag == -1) continue;
            int32_t a = V(t, i + 1), b = V(t, i + 2);
            for (int32_t w : {a, b}) (crossblock::tag_is_loop(tag) ? on_loop : on_feature)[std::size_t(w)] = 1;
            int32_t n = m.neighbours[3 * std::size_t(t) + std::size_t(i)];
            if (n >= 0 && a > b) continue;  // the other side adds it
            at[std::size_t(a)].push_back(int32_t(tagged.size()));
            at[std::size_t(b)].push_back(int32_t(tagged.size()));
            tagged.push_back({a, b, tag, false});
        }

    // Each cut segment is a chain of edges with its tag, from one end to the other, through
    // vertices on it; every tagged edge belongs to exactly one chain.
    std::vector<std::vector<int32_t>> segments_at(static_cast<std::size_t>(nv));  // chain-interior vertices
    for (std::size_t s = 0; s < segs.size(); ++s) {
        const InputSegment& g = segs[s];
        Vec2 a = P(g.a), b = P(g.b);
        long double lx = (long double)b.x - a.x, ly = (long double)b.y - a.y;
        long double l2 = lx * lx + ly * ly, length = std::sqrt(l2);
        int32_t cur = g.a;
        long double tcur = 0;
        int32_t steps = 0;
        bool ok = true;
        while (cur != g.b) {
            int32_t best = -1;
            long double tbest = 2;
            for (int32_t e : at[std::size_t(cur)]) {
                const TaggedEdge& te = tagged[std::size_t(e)];
                if (te.tag != g.owner) continue;
                int32_t x = te.u == cur ? te.v : te.u;
                Vec2 q = P(x);
                long double qx = (long double)q.x - a.x, qy = (long double)q.y - a.y;
                long double t = (qx * lx + qy * ly) / l2;
                long double off = std::fabs(qx * ly - qy * lx) / length;
                if (off <= 1e-9L * length && t > tcur && t < tbest) {
                    best = e;
                    tbest = t;
                }
            }
            if (best < 0 || ++steps > nv) {
                ok = false;
                break;
            }
            TaggedEdge& te = tagged[std::size_t(best)];
            if (te.used) p.note(p.stray, "a tagged edge in two chains");
            te.used = true;
            cur = te.u == cur ? te.v : te.u;
            tcur = tbest;
            if (cur != g.b) segments_at[std::size_t(cur)].push_back(int32_t(s));
        }
        if (!ok) p.note(p.unrecovered, "an input segment is not a chain of its edges");
    }
    for (const TaggedEdge& te : tagged)
        if (!te.used) p.note(p.stray, "a tagged edge on no input segment");

    // Flags and owners.
    for (int32_t v = 0; v < nv; ++v) {
        uint8_t f = m.vertex_flags[std::size_t(v)];
        int32_t owner = m.vertex_owner[std::size_t(v)];
        bool ok = bool(f & crossblock::kVertexLoop) == bool(on_loop[std::size_t(v)]) &&
                  bool(f & crossblock::kVertexFeature) == bool(on_feature[std::size_t(v)]) &&
                  bool(f & crossblock::kVertexInput) == bool(is_input[std::size_t(v)]);
        if (on_loop[std::size_t(v)]) ok = ok && crossblock::tag_is_loop(owner) && owner < int32_t(d.loops.size());
        else if (on_feature[std::size_t(v)]) ok = ok && crossblock::tag_is_feature(owner);
        else ok = ok && owner == -1;
        if (!ok) p.note(p.flags, "vertex flags or owner wrong at vertex " + std::to_string(v));
    }
    {
        std::vector<std::size_t> loop_start(1, 0);
        for (const auto& l : d.loops) loop_start.push_back(loop_start.back() + l.points.size());
        int32_t flagged = 0;
        for (int32_t v = 0; v < nv; ++v)
            if (m.vertex_flags[std::size_t(v)] & crossblock::kVertexCorner) ++flagged;
        for (const auto& c : d.corners)
            if (!(m.vertex_flags[std::size_t(m.input_vertices[loop_start[std::size_t(c.loop)] + std::size_t(c.vertex)])] &
                  crossblock::kVertexCorner))
                p.note(p.flags, "a corner not flagged");
        if (flagged != int32_t(d.corners.size())) p.note(p.flags, "corner flag count");
    }

    // Input angles: at each input point, the wedges between consecutive cut segments that lie in
    // the domain (probed just inside the bisector).
    std::vector<std::vector<int32_t>> spokes(static_cast<std::size_t>(nv));
    for (std::size_t s = 0; s < segs.size(); ++s) {
        spokes[std::size_t(segs[s].a)].push_back(int32_t(s));
        spokes[std::size_t(segs[s].b)].push_back(int32_t(s));
    }
    std::vector<char> small_apex(static_cast<std::size_t>(nv), 0);
    for (int32_t z : inputs) {
        auto& list = spokes[std::size_t(z)];
        if (list.size() < 2) continue;
        Vec2 pz = P(z);
        struct Dir {
            long double angle;
            Vec2 unit;
            double length;
        };
        std::vector<Dir> dirs;
        for (int32_t s : list) {
            int32_t o = segs[std::size_t(s)].a == z ? segs[std::size_t(s)].b : segs[std::size_t(s)].a;
            Vec2 q = P(o) - pz;
            double len = std::hypot(q.x, q.y);
            dirs.push_back({std::atan2((long double)q.y, (long double)q.x), {q.x / len, q.y / len}, len});
        }
        std::sort(dirs.begin(), dirs.end(), [](const Dir& x, const Dir& y) { return x.angle < y.angle; });
        long double smallest = 10, nearest60 = 10;
        for (std::size_t j = 0; j < dirs.size(); ++j) {
            const Dir& u = dirs[j];
            const Dir& w = dirs[(j + 1) % dirs.size()];
            long double wedge = w.angle - u.angle;
            if (wedge <= 0) wedge += 2 * kPiL;
            long double mid = u.angle + wedge / 2;
            double eps = 1e-6 * std::min(u.length, w.length);
            Vec2 probe{pz.x + eps * double(std::cos(mid)), pz.y + eps * double(std::sin(mid))};
            if (!inside_domain(probe, d)) continue;
            smallest = std::min(smallest, wedge);
            nearest60 = std::min(nearest60, std::fabs(wedge - kPiL / 3));
        }
        small_apex[std::size_t(z)] = smallest < kPiL / 3;
        bool flagged = m.vertex_flags[std::size_t(z)] & crossblock::kVertexSmallAngle;
        if (nearest60 > 1e-9L && flagged != bool(small_apex[std::size_t(z)]))
            p.note(p.small_angle_flags, "small-angle flag disagrees at vertex " + std::to_string(z));
    }
    for (int32_t v = 0; v < nv; ++v)
        if (!is_input[std::size_t(v)] && (m.vertex_flags[std::size_t(v)] & crossblock::kVertexSmallAngle))
            p.note(p.small_angle_flags, "small-angle flag on a refinement vertex");

    // Angles. Exempt: triangles touching a small input angle, that is with a vertex at its apex
    // or with two vertices on two different segments that meet at such an apex at < 60 degrees.
    auto shares_small_apex = [&](int32_t u, int32_t w) {
        for (int32_t s1 : segments_at[std::size_t(u)])
            for (int32_t s2 : segments_at[std::size_t(w)]) {
                if (s1 == s2) continue;
                const InputSegment& x = segs[std::size_t(s1)];
                const InputSegment& y = segs[std::size_t(s2)];
                for (int32_t z : {x.a, x.b}) {
                    if (z != y.a && z != y.b) continue;
                    if (!small_apex[std::size_t(z)]) continue;
                    Vec2 dx = P(x.a == z ? x.b : x.a) - P(z), dy = P(y.a == z ? y.b : y.a) - P(z);
                    if (angle_between(dx, dy) < kPiL / 3 + 1e-12L) return true;
                }
            }
        return false;
    };
    const long double bound = min_angle_deg * kPiL / 180;
    for (int32_t t = 0; t < nt && refined; ++t) {
        int32_t a = V(t, 0), b = V(t, 1), c = V(t, 2);
        long double worst = std::min({angle_between(P(b) - P(a), P(c) - P(a)),
                                      angle_between(P(c) - P(b), P(a) - P(b)),
                                      angle_between(P(a) - P(c), P(b) - P(c))});
        if (worst >= bound - 1e-9L) continue;
        bool exempt = small_apex[std::size_t(a)] || small_apex[std::size_t(b)] || small_apex[std::size_t(c)] ||
                      shares_small_apex(a, b) || shares_small_apex(b, c) || shares_small_apex(c, a);
        if (exempt) {
            ++p.exempt;
            continue;
        }
        p.worst_angle = std::min(p.worst_angle, double(worst * 180 / kPiL));
        p.note(p.bad_angles, "triangle " + std::to_string(t) + " has an angle of " +
                                 std::to_string(double(worst * 180 / kPiL)) + " degrees");
    }

    // Sizes: no edge longer than twice the metric's size at its ends.
    if (refined) {
        std::vector<double> h(static_cast<std::size_t>(nv));
        for (int32_t v = 0; v < nv; ++v) h[std::size_t(v)] = metric.size_at(P(v));
        for (int32_t t = 0; t < nt; ++t)
            for (int32_t i = 0; i < 3; ++i) {
                int32_t a = V(t, i + 1), b = V(t, i + 2);
                Vec2 e = P(b) - P(a);
                double limit = 2 * std::min(h[std::size_t(a)], h[std::size_t(b)]);
                if (std::hypot(e.x, e.y) > limit) p.note(p.long_edges, "an edge longer than twice the size");
            }
    }
    return p;
}

struct Outcome {
    bool ok = false;
    Status status = Status::ok;
    std::string message;
    Problems problems;
    int32_t triangles = 0, vertices = 0;
};

Outcome mesh_and_check(const Domain& d, const TriangulateOptions& o, double size_override = 0) {
    Outcome r;
    Metric metric(d, size_override);
    std::pmr::monotonic_buffer_resource arena;
    try {
        TriMesh m = crossblock::triangulate(d, metric, o, &arena);
        r.ok = true;
        r.triangles = m.triangle_count();
        r.vertices = m.vertex_count();
        r.problems = check_mesh(d, metric, m, o.min_angle_deg, o.refine);
    } catch (const Failure& f) {
        r.status = f.status();
        r.message = f.message();
    }
    return r;
}

// All the checks at once, naming the first problem found.
void require_clean(const Outcome& r, const Domain& d) {
    INFO(r.message);
    REQUIRE(r.ok);
    const Problems& p = r.problems;
    INFO(p.first);
    CHECK(p.total() == 0);
    long double area = d.area;
    CHECK(std::fabs(p.area - area) <= 1e-9L * area);
}

DomainSpec random_small_spec(Rng& rng) {
    DomainSpec s = cbtest::random_domain(rng);
    // Keep the family's meshes small: the sizes stay within a factor of 10 of the domain.
    if (s.size > 0) s.size = std::max(s.size, 0.05);
    for (auto& ms : s.metric) {
        ms.h1 = std::max(ms.h1, 0.04);
        ms.h2 = std::max(ms.h2, 0.04);
    }
    return s;
}

DomainSpec random_similar(Rng& rng, const DomainSpec& s) {
    double scale = std::pow(10.0, rng.uniform(-6, 6));
    double angle = rng.uniform(0, 2 * cbtest::kTestPi);
    Vec2 shift{scale * rng.uniform(-10, 10), scale * rng.uniform(-10, 10)};
    return cbtest::transformed(s, scale, angle, shift);
}

}  // namespace

TEST_CASE("triangulate: 1000 random domains with holes and features, scaled 1e-6..1e6 and rotated, give valid refined meshes") {
    Rng rng(20240601);
    int32_t meshed = 0, exempt = 0;
    int64_t triangles = 0;
    for (int32_t k = 0; k < 1000; ++k) {
        uint64_t seed = rng.next();
        Rng local(seed);
        DomainSpec spec = random_similar(local, random_small_spec(local));
        Domain d(std::pmr::new_delete_resource());
        std::string error;
        bool valid = read_domain(d, cbtest::render_cbg(spec), &error);
        CAPTURE(seed);
        CAPTURE(error);
        REQUIRE(valid);
        TriangulateOptions o;
        Outcome r = mesh_and_check(d, o);
        require_clean(r, d);
        if (r.ok) ++meshed;
        exempt += int32_t(r.problems.exempt);
        triangles += r.triangles;
    }
    CHECK(meshed == 1000);
    MESSAGE("1000 random domains: " << triangles << " triangles, " << exempt
                                    << " triangles exempt from the angle bound by small input angles");
}

TEST_CASE("triangulate: random rectilinear domains with holes, every size alike, the count near area / (0.433 h^2)") {
    Rng rng(77);
    for (int32_t k = 0; k < 60; ++k) {
        uint64_t seed = rng.next();
        Rng local(seed);
        DomainSpec spec = (k % 2) ? cbtest::random_rect_domain(local) : cbtest::random_skyline_domain(local);
        spec = random_similar(local, spec);
        Domain d(std::pmr::new_delete_resource());
        REQUIRE(read_domain(d, cbtest::render_cbg(spec)));
        double extent = 0;
        for (Vec2 q : d.loops[0].points)
            extent = std::max(extent, std::hypot(q.x - d.loops[0].points[0].x, q.y - d.loops[0].points[0].y));
        double h = extent * local.uniform(0.01, 0.03);
        TriangulateOptions o;
        Outcome r = mesh_and_check(d, o, h);
        CAPTURE(seed);
        require_clean(r, d);
        double expected = d.area / (0.4330127018922193 * h * h);
        CAPTURE(expected);
        CAPTURE(r.triangles);
        CHECK(r.triangles >= 0.5 * expected);
        CHECK(r.triangles <= 2.0 * expected);
    }
}

TEST_CASE("triangulate: random domains at a fine uniform size, the count within a factor 2 of area / (0.433 h^2)") {
    Rng rng(4242);
    double worst_low = 10, worst_high = 0;
    for (int32_t k = 0; k < 40; ++k) {
        uint64_t seed = rng.next();
        Rng local(seed);
        cbtest::RandomDomainOptions ro;
        ro.max_metric = 0;
        DomainSpec spec = cbtest::random_domain(local, ro);
        spec.size = local.uniform(0.015, 0.03);
        spec = random_similar(local, spec);
        Domain d(std::pmr::new_delete_resource());
        REQUIRE(read_domain(d, cbtest::render_cbg(spec)));
        TriangulateOptions o;
        Outcome r = mesh_and_check(d, o);
        CAPTURE(seed);
        require_clean(r, d);
        double h = d.target_size;
        double ratio = r.triangles / (d.area / (0.4330127018922193 * h * h));
        worst_low = std::min(worst_low, ratio);
        worst_high = std::max(worst_high, ratio);
        CHECK(ratio >= 0.5);
        CHECK(ratio <= 2.0);
    }
    MESSAGE("triangle count / (area / (0.433 h^2)) in [" << worst_low << ", " << worst_high << "]");
}

TEST_CASE("triangulate: collinear input points on loops and features") {
    Rng rng(5);
    for (int32_t k = 0; k < 40; ++k) {
        DomainSpec s;
        // A square with every side cut into collinear pieces, a hole likewise, and a feature
        // that runs straight through several collinear points.
        auto subdivided = [](Vec2 lo, Vec2 hi, int32_t per_side) {
            std::vector<Vec2> out;
            Vec2 corners[4] = {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}};
            for (int32_t c = 0; c < 4; ++c)
                for (int32_t j = 0; j < per_side; ++j)
                    out.push_back(corners[c] + (double(j) / per_side) * (corners[(c + 1) % 4] - corners[c]));
            return out;
        };
        s.outer = loop_of(subdivided({0, 0}, {4, 4}, rng.between(1, 7)));
        s.holes.push_back(loop_of(subdivided({2.5, 2.5}, {3.25, 3.25}, rng.between(1, 5))));
        int32_t pieces = rng.between(2, 6);
        std::vector<Vec2> f;
        for (int32_t j = 0; j <= pieces; ++j) f.push_back({0.5 + 1.5 * j / pieces, 0.5 + 1.5 * j / pieces});
        s.features.push_back(feature_of(f));
        s.size = rng.uniform(0.1, 0.6);
        s = random_similar(rng, s);
        Domain d(std::pmr::new_delete_resource());
        std::string error;
        bool valid = read_domain(d, cbtest::render_cbg(s), &error);
        CAPTURE(error);
        REQUIRE(valid);
        require_clean(mesh_and_check(d, TriangulateOptions{}), d);
    }
}

TEST_CASE("triangulate: cocircular grids of features, refined and as a bare constrained Delaunay triangulation") {
    for (int32_t n : {2, 3, 5, 8}) {
        for (bool refine : {false, true}) {
            CAPTURE(n);
            CAPTURE(refine);
            DomainSpec s;
            s.outer = loop_of(rectangle(0, 0, n, n));
            // Horizontal and vertical features through every grid point: they cross only at
            // shared vertices, and every four neighbouring points are cocircular.
            for (int32_t i = 1; i < n; ++i) {
                std::vector<Vec2> row, column;
                for (int32_t j = 0; j <= n; ++j) {
                    row.push_back({double(j), double(i)});
                    column.push_back({double(i), double(j)});
                }
                s.features.push_back(feature_of(row));
                s.features.push_back(feature_of(column));
            }
            s.size = 0.35;
            Domain d(std::pmr::new_delete_resource());
            REQUIRE(read_domain(d, cbtest::render_cbg(s)));
            TriangulateOptions o;
            o.refine = refine;
            Outcome r = mesh_and_check(d, o);
            require_clean(r, d);
            if (!refine) CHECK(r.triangles == 2 * n * n);
        }
    }
    // Regular polygons: all vertices on one circle, holes concentric.
    Rng rng(9);
    for (int32_t k = 0; k < 30; ++k) {
        DomainSpec s;
        int32_t sides = rng.between(3, 40);
        s.outer = cbtest::star_loop(rng, {0, 0}, 1, 1, sides, true);
        if (sides > 4 && rng.chance(0.7))
            s.holes.push_back(cbtest::star_loop(rng, {0, 0}, 0.5, 0.5, rng.between(3, 30), true));
        s.size = rng.uniform(0.05, 0.5);
        s = random_similar(rng, s);
        Domain d(std::pmr::new_delete_resource());
        REQUIRE(read_domain(d, cbtest::render_cbg(s)));
        for (bool refine : {false, true}) {
            TriangulateOptions o;
            o.refine = refine;
            require_clean(mesh_and_check(d, o), d);
        }
    }
}

TEST_CASE("triangulate: very thin domains and slivers between holes and the boundary") {
    Rng rng(11);
    for (int32_t k = 0; k < 30; ++k) {
        DomainSpec s;
        double thickness = std::pow(10.0, rng.uniform(-4, -1.5));
        s.outer = loop_of(rectangle(0, 0, 1, thickness));
        s.size = rng.uniform(0.02, 0.2);
        if (k % 3 == 1) {
            // A thin strip bent at a gentle angle, and a feature along it.
            s.outer = loop_of({{0, 0}, {1, 0}, {2, 0.3}, {2, 0.3 + thickness}, {1, thickness}, {0, thickness}});
            s.features.push_back(feature_of({{0.25, thickness / 2}, {0.75, thickness / 2}}));
        } else if (k % 3 == 2) {
            // A square hole leaving only a thin gap to the outer boundary.
            s.outer = loop_of(rectangle(0, 0, 1, 1));
            double g = thickness;
            s.holes.push_back(loop_of(rectangle(g, g, 1 - 0.3, 1 - 0.3)));
        }
        s = random_similar(rng, s);
        Domain d(std::pmr::new_delete_resource());
        std::string error;
        REQUIRE(read_domain(d, cbtest::render_cbg(s), &error));
        require_clean(mesh_and_check(d, TriangulateOptions{}), d);
    }
}

TEST_CASE("triangulate: features touching the boundary at their ends, and T-junctions of features") {
    Rng rng(13);
    for (int32_t k = 0; k < 60; ++k) {
        DomainSpec s;
        s.outer = loop_of(rectangle(0, 0, 2, 2));
        s.holes.push_back(loop_of(rectangle(1.2, 1.2, 1.6, 1.6)));
        // On dyadic points of the line y = x - 0.25 every orientation is exact, so the T below is
        // exactly on the first feature's first segment.
        double q = std::round(rng.uniform(0.3, 0.8) * 64) / 64;
        Vec2 a{0.25, 0}, b{0.25 + q, q};
        Vec2 on{0.25 + q / 2, q / 2};
        // From the middle of the bottom side, to a corner of the outer loop... : a feature
        // starting on the boundary, another sharing its vertex b and ending in a corner of the
        // outer loop, a third ending on the first (a T), starting on the right side.
        s.features.push_back(feature_of({a, b, {1.2, 1.4}}));
        s.features.push_back(feature_of({b, {0, 2}}));
        s.features.push_back(feature_of({{2, std::round(rng.uniform(0.1, 0.3) * 64) / 64}, on}));
        // A feature ending exactly in a corner of the hole.
        s.features.push_back(feature_of({{1.9, 1.9}, {1.6, 1.6}}));
        s.size = rng.uniform(0.08, 0.4);
        DomainSpec moved = rng.chance(0.5) ? random_similar(rng, s) : s;
        Domain d(std::pmr::new_delete_resource());
        std::string error;
        bool valid = read_domain(d, cbtest::render_cbg(moved), &error);
        CAPTURE(error);
        CAPTURE(k);
        if (!valid) {
            // Rounding by the similarity can move the T point off its segment; then it is a
            // crossing the validator refuses, and the untransformed case still runs below.
            Domain plain(std::pmr::new_delete_resource());
            REQUIRE(read_domain(plain, cbtest::render_cbg(s), &error));
            require_clean(mesh_and_check(plain, TriangulateOptions{}), plain);
            continue;
        }
        require_clean(mesh_and_check(d, TriangulateOptions{}), d);
    }
}

TEST_CASE("triangulate: small input angles (spikes, fans of features) end, and only their triangles stay below the bound") {
    Rng rng(17);
    for (int32_t k = 0; k < 60; ++k) {
        DomainSpec s;
        double spike = rng.uniform(0.5, 20) * cbtest::kTestPi / 180;  // half-angle of the tip
        // A triangle-ish loop with a sharp tip, a sharp notch on the other side, and a fan of
        // features from one boundary point at small angles.
        std::vector<Vec2> outer = {{0, 0}, {3, 0}, {3, 1}, {3 + 2 * std::cos(spike), 1 + 2 * std::sin(spike)},
                                   {3, 1 + 4 * std::sin(spike)}, {3, 3}, {1.5, 3}, {1.5 - 0.05, 1.5}, {1.4, 3}, {0, 3}};
        s.outer = loop_of(outer);
        int32_t fan = rng.between(1, 4);
        double step = rng.uniform(2, 15) * cbtest::kTestPi / 180;
        for (int32_t j = 0; j < fan; ++j) {
            double a = 0.3 + j * step;
            s.features.push_back(feature_of({{0, 0}, {1.2 * std::cos(a), 1.2 * std::sin(a)}}));
        }
        s.size = rng.uniform(0.1, 0.5);
        DomainSpec moved = random_similar(rng, s);
        Domain d(std::pmr::new_delete_resource());
        std::string error;
        REQUIRE(read_domain(d, cbtest::render_cbg(moved), &error));
        Outcome r = mesh_and_check(d, TriangulateOptions{});
        CAPTURE(k);
        require_clean(r, d);
        CHECK(r.problems.exempt > 0);
    }
}

TEST_CASE("triangulate: segments that cross many edges of the points' Delaunay triangulation") {
    // Short features strewn close above and below a long one, and a hole's long side between them:
    // the Delaunay triangulation of the points joins them across, and recovery must flip all of
    // that away and then restore the constrained Delaunay property.
    Rng rng(31);
    for (int32_t k = 0; k < 60; ++k) {
        DomainSpec s;
        s.outer = loop_of(rectangle(0, 0, 10, 2));
        s.holes.push_back(loop_of({{0.5, 1.5}, {9.5, 1.5}, {5, 1.52}}));
        s.features.push_back(feature_of({{0.5, 0.5}, {9.5, 0.5}}));
        int32_t n = rng.between(5, 40);
        for (int32_t j = 0; j < n; ++j) {
            double x = 0.6 + 8.8 * (j + rng.uniform(0.1, 0.9)) / n;
            double up = rng.chance(0.5) ? 1 : -1;
            double y0 = 0.5 + up * rng.uniform(0.001, 0.05), y1 = y0 + up * rng.uniform(0.001, 0.1);
            s.features.push_back(feature_of({{x, y0}, {x + rng.uniform(-0.05, 0.05), y1}}));
            if (rng.chance(0.5)) {
                double yb = 1.5 - rng.uniform(0.001, 0.1);
                s.features.push_back(feature_of({{x + 0.02, yb}, {x + 0.03, yb - 0.05}}));
            }
        }
        s.size = rng.uniform(0.2, 1.0);
        s = random_similar(rng, s);
        Domain d(std::pmr::new_delete_resource());
        std::string error;
        bool valid = read_domain(d, cbtest::render_cbg(s), &error);
        CAPTURE(error);
        REQUIRE(valid);
        for (bool refine : {false, true}) {
            TriangulateOptions o;
            o.refine = refine;
            require_clean(mesh_and_check(d, o), d);
        }
    }
}

TEST_CASE("triangulate: other angle bounds hold too") {
    Rng rng(19);
    for (double bound : {10.0, 20.0, 25.0, 33.0}) {
        for (int32_t k = 0; k < 40; ++k) {
            Rng local(rng.next());
            DomainSpec s = random_similar(local, random_small_spec(local));
            Domain d(std::pmr::new_delete_resource());
            REQUIRE(read_domain(d, cbtest::render_cbg(s)));
            TriangulateOptions o;
            o.min_angle_deg = bound;
            CAPTURE(bound);
            require_clean(mesh_and_check(d, o), d);
        }
    }
}

TEST_CASE("triangulate: bare constrained Delaunay triangulations of random domains") {
    Rng rng(23);
    for (int32_t k = 0; k < 200; ++k) {
        Rng local(rng.next());
        DomainSpec s = random_similar(local, cbtest::random_domain(local));
        Domain d(std::pmr::new_delete_resource());
        REQUIRE(read_domain(d, cbtest::render_cbg(s)));
        TriangulateOptions o;
        o.refine = false;
        Outcome r = mesh_and_check(d, o);
        require_clean(r, d);
        // Only the input points, and by Euler 2V - B - 2 + 2H triangles (B of them on the H + 1 loops).
        int32_t points = 0;
        for (const auto& l : d.loops) points += int32_t(l.points.size());
        for (const auto& f : d.features) points += int32_t(f.points.size());
        CHECK(r.vertices == points);
        int32_t boundary = 0;
        for (const auto& l : d.loops) boundary += int32_t(l.points.size());
        int32_t holes = int32_t(d.loops.size()) - 1;
        CHECK(r.triangles == 2 * r.vertices - boundary - 2 + 2 * holes);
    }
}

TEST_CASE("triangulate: the same input gives a bit-identical mesh, on any memory") {
    Rng rng(29);
    for (int32_t k = 0; k < 20; ++k) {
        Rng local(rng.next());
        DomainSpec s = random_similar(local, random_small_spec(local));
        Domain d(std::pmr::new_delete_resource());
        REQUIRE(read_domain(d, cbtest::render_cbg(s)));
        Metric metric(d);
        std::pmr::monotonic_buffer_resource a;
        std::pmr::unsynchronized_pool_resource b;
        TriMesh x = crossblock::triangulate(d, metric, TriangulateOptions{}, &a);
        TriMesh y = crossblock::triangulate(d, metric, TriangulateOptions{}, &b);
        REQUIRE(x.vertices.size() == y.vertices.size());
        CHECK(std::memcmp(x.vertices.data(), y.vertices.data(), x.vertices.size() * sizeof(Vec2)) == 0);
        CHECK(x.triangles == y.triangles);
        CHECK(x.neighbours == y.neighbours);
        CHECK(x.edge_tags == y.edge_tags);
        CHECK(x.vertex_flags == y.vertex_flags);
        CHECK(x.vertex_owner == y.vertex_owner);
        CHECK(x.input_vertices == y.input_vertices);
    }
}

using cbtest::CountingResource;
using cbtest::DefaultResourceGuard;

TEST_CASE("triangulate: all memory comes from the resource given, and the mesh lives there") {
    Domain d(std::pmr::new_delete_resource());
    REQUIRE(read_domain(d, "crossblock 1\nsize 0.02\nrect 0 0 1 1\ncircle 0.5 0.5 0.2\nfeature\n p 0.1 0.1\n p 0.3 0.2\nend\n"));
    Metric metric(d);
    CountingResource counting;
    {
        DefaultResourceGuard guard;
        TriMesh m = crossblock::triangulate(d, metric, TriangulateOptions{}, &counting);
        CHECK(m.triangle_count() > 1000);
        CHECK(m.triangles.get_allocator().resource() == &counting);
        CHECK(m.vertices.get_allocator().resource() == &counting);
        CHECK(counting.calls > 0);
        // What is live now is the mesh itself; the peak is the run's working set.
        CHECK(counting.peak < 400 * std::size_t(m.triangle_count()));
    }
    CHECK(counting.live == 0);
}

TEST_CASE("triangulate: the vertex budget, cancellation, progress and bad arguments") {
    Domain d(std::pmr::new_delete_resource());
    REQUIRE(read_domain(d, "crossblock 1\nsize 0.01\nrect 0 0 1 1\n"));
    Metric metric(d);
    std::pmr::monotonic_buffer_resource arena;
    SUBCASE("a budget far too small is Status::limit, before any refinement") {
        TriangulateOptions o;
        o.max_vertices = 1000;
        try {
            crossblock::triangulate(d, metric, o, &arena);
            FAIL("no failure");
        } catch (const Failure& f) {
            CHECK(f.status() == Status::limit);
            CHECK(std::strstr(f.message(), "far over the vertex budget of 1000") != nullptr);
        }
    }
    SUBCASE("a budget used up during refinement is Status::limit too") {
        TriangulateOptions o;
        o.max_vertices = 8000;  // the mesh needs about 11800
        try {
            crossblock::triangulate(d, metric, o, &arena);
            FAIL("no failure");
        } catch (const Failure& f) {
            CHECK(f.status() == Status::limit);
            CHECK(std::strstr(f.message(), "vertex budget of 8000 is used up") != nullptr);
        }
        o.max_vertices = 13000;
        CHECK(crossblock::triangulate(d, metric, o, &arena).vertex_count() <= 13000);
    }
    SUBCASE("progress is reported, non-decreasing, ending at 1") {
        struct Seen {
            std::vector<double> fractions;
        } seen;
        TriangulateOptions o;
        o.progress_user = &seen;
        o.progress = [](void* user, double f) {
            static_cast<Seen*>(user)->fractions.push_back(f);
            return true;
        };
        crossblock::triangulate(d, metric, o, &arena);
        REQUIRE(seen.fractions.size() >= 3);
        CHECK(std::is_sorted(seen.fractions.begin(), seen.fractions.end()));
        CHECK(seen.fractions.front() >= 0);
        CHECK(seen.fractions.back() == 1.0);
    }
    SUBCASE("returning false cancels") {
        int calls = 0;
        TriangulateOptions o;
        o.progress_user = &calls;
        o.progress = [](void* user, double f) { return ++*static_cast<int*>(user) < 3 && f < 2; };
        try {
            crossblock::triangulate(d, metric, o, &arena);
            FAIL("no failure");
        } catch (const Failure& f) {
            CHECK(f.status() == Status::cancelled);
            CHECK(calls == 3);
        }
    }
    SUBCASE("bad options and an unvalidated domain are Status::usage") {
        TriangulateOptions o;
        o.min_angle_deg = 60;
        CHECK_THROWS_AS(crossblock::triangulate(d, metric, o, &arena), Failure);
        Domain raw(std::pmr::new_delete_resource());
        const std::string text = "crossblock 1\nrect 0 0 1 1\n";
        crossblock::parse_cbg(raw, text.data(), text.size());
        try {
            crossblock::triangulate(raw, metric, TriangulateOptions{}, &arena);
            FAIL("no failure");
        } catch (const Failure& f) {
            CHECK(f.status() == Status::usage);
        }
    }
}

TEST_CASE("triangulate: graded meshes follow a metric with samples") {
    Domain d(std::pmr::new_delete_resource());
    REQUIRE(read_domain(d, "crossblock 1\nsize 0.2\nrect 0 0 2 1\ncircle 1.5 0.5 0.1\nmetric 0.3 0.5 0.01 0.02 0\nmetric 1.8 0.9 0.15 0.15 0\n"));
    Outcome r = mesh_and_check(d, TriangulateOptions{});
    require_clean(r, d);
    // Much finer near the fine sample than a uniform mesh at the coarse size would be.
    CHECK(r.triangles > 3 * int32_t(d.area / (0.433 * 0.15 * 0.15)));
}
