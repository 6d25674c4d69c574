// Features of a surface (paper §6, design §9): edges sharper than the feature angle and the
// lines the file gives, chained into polylines that end at feature ends, branch points, the
// boundary, or where one line meets another.
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>

#include "core/constants.hpp"
#include "geometry/surface_steps.hpp"
#include "geometry/vec3_math.hpp"

namespace crossblock {

namespace {

struct Edge {
    int32_t lo, hi;  // vertices, lo < hi
    int32_t side;    // 3t + slot of a face side along it
};

bool edge_before(const Edge& a, const Edge& b) {
    if (a.lo != b.lo) return a.lo < b.lo;
    if (a.hi != b.hi) return a.hi < b.hi;
    return a.side < b.side;
}

struct FeatureEdge {
    int32_t lo, hi;
    int32_t side;
    int32_t line;  // soup line, -1 for a sharp edge
};

// Lines before sharp edges, lower lines first: where both claim an edge the line keeps it.
bool feature_before(const FeatureEdge& a, const FeatureEdge& b) {
    if (a.lo != b.lo) return a.lo < b.lo;
    if (a.hi != b.hi) return a.hi < b.hi;
    return (a.line >= 0 ? a.line : INT_MAX) < (b.line >= 0 ? b.line : INT_MAX);
}

int32_t vertex_at(const Surface& s, int32_t side, int32_t k) {
    return s.triangles[std::size_t(3 * (side / 3) + (side % 3 + k) % 3)];
}

Vec3 face_normal(const Surface& s, int32_t t) {
    const int32_t* v = &s.triangles[std::size_t(3 * t)];
    const Vec3 &a = s.points[std::size_t(v[0])], &b = s.points[std::size_t(v[1])], &c = s.points[std::size_t(v[2])];
    // Unit edges first: no underflow on tiny faces, no overflow on huge ones.
    return space::unit(space::cross(space::unit(space::sub(b, a)), space::unit(space::sub(c, a))));
}

void add_sharp_edges(const Surface& s, double feature_angle_deg, Vector<FeatureEdge>& out) {
    if (!(feature_angle_deg > 0)) return;
    const double limit = feature_angle_deg * kPi / 180;
    for (int32_t e = 0; e < int32_t(s.neighbours.size()); ++e) {
        int32_t t = e / 3, u = s.neighbours[std::size_t(e)];
        if (u < t) continue;  // free edges, and each shared edge once
        if (space::angle_between(face_normal(s, t), face_normal(s, u)) <= limit) continue;
        int32_t a = vertex_at(s, e, 1), b = vertex_at(s, e, 2);
        out.push_back({std::min(a, b), std::max(a, b), e, -1});
    }
}

void add_line_edges(const Surface& s, const TriangleSoup& soup, const Vector<int32_t>& vertex_of_point,
                    std::pmr::memory_resource* memory, Vector<FeatureEdge>& out) {
    if (soup.lines.empty()) return;
    Vector<Edge> edges(memory);
    edges.reserve(s.triangles.size());
    for (int32_t e = 0; e < int32_t(s.triangles.size()); ++e) {
        int32_t a = vertex_at(s, e, 1), b = vertex_at(s, e, 2);
        edges.push_back({std::min(a, b), std::max(a, b), e});
    }
    std::sort(edges.begin(), edges.end(), edge_before);
    char at[96], other[96];
    for (int32_t l = 0; l < int32_t(soup.lines.size()); ++l) {
        const Vector<int32_t>& pts = soup.lines[std::size_t(l)].points;
        SourceLocation where = line_where(soup, l);
        if (pts.size() < 2)
            fail_soup(soup, Status::geometry, where, "line %d has %d point(s); a line needs at least 2", int(l),
                      int(pts.size()));
        int32_t previous = -1;
        for (std::size_t k = 0; k < pts.size(); ++k) {
            int32_t p = pts[k];
            int32_t v = p >= 0 && std::size_t(p) < vertex_of_point.size() ? vertex_of_point[std::size_t(p)] : -1;
            if (v < 0) {
                if (p >= 0 && std::size_t(p) < soup.points.size())
                    fail_soup(soup, Status::geometry, where,
                              "line %d: its point %d at %s is no vertex of any face: a feature line must "
                              "run along the faces' edges",
                              int(l), int(k), point_text(soup.points[std::size_t(p)], at, sizeof at));
                fail_soup(soup, Status::geometry, where, "line %d: its point %d uses point %d, which does not exist",
                          int(l), int(k), int(p));
            }
            if (k > 0) {
                if (v == previous)
                    fail_soup(soup, Status::geometry, where,
                              "line %d: its points %d and %d are one vertex (after welding) at %s", int(l),
                              int(k - 1), int(k), point_text(s.points[std::size_t(v)], at, sizeof at));
                Edge key{std::min(v, previous), std::max(v, previous), -1};
                auto it = std::lower_bound(edges.begin(), edges.end(), key, edge_before);
                if (it == edges.end() || it->lo != key.lo || it->hi != key.hi)
                    fail_soup(soup, Status::geometry, where,
                              "line %d: from its point %d at %s to the next at %s is no edge of the faces: "
                              "a feature line must run along the faces' edges",
                              int(l), int(k - 1), point_text(s.points[std::size_t(previous)], at, sizeof at),
                              point_text(s.points[std::size_t(v)], other, sizeof other));
                // Along a loop it adds nothing: the loop is a cut already.
                if (s.neighbours[std::size_t(it->side)] >= 0) out.push_back({key.lo, key.hi, it->side, l});
            }
            previous = v;
        }
    }
}

// Feature edges by vertex, as a compressed table.
struct Incidence {
    explicit Incidence(std::pmr::memory_resource* m) : start(m), edges(m) {}
    Vector<int32_t> start;  // vertex v's edges are edges[start[v] .. start[v + 1])
    Vector<int32_t> edges;
    int32_t degree(int32_t v) const { return start[std::size_t(v) + 1] - start[std::size_t(v)]; }
};

Incidence incidence(std::size_t nv, const Vector<FeatureEdge>& f, std::pmr::memory_resource* memory) {
    Incidence in(memory);
    in.start.assign(nv + 1, 0);
    for (const FeatureEdge& e : f) {
        ++in.start[std::size_t(e.lo) + 1];
        ++in.start[std::size_t(e.hi) + 1];
    }
    for (std::size_t v = 0; v < nv; ++v) in.start[v + 1] += in.start[v];
    in.edges.assign(2 * f.size(), -1);
    Vector<int32_t> fill(in.start.begin(), in.start.end() - 1, memory);
    for (int32_t i = 0; i < int32_t(f.size()); ++i) {
        in.edges[std::size_t(fill[std::size_t(f[std::size_t(i)].lo)]++)] = i;
        in.edges[std::size_t(fill[std::size_t(f[std::size_t(i)].hi)]++)] = i;
    }
    return in;
}

// Tags both faces' sides of feature edge e with feature number `feature`.
void tag_edge(Surface& s, const FeatureEdge& e, int32_t feature) {
    const int32_t tag = -2 - feature;
    int32_t t = e.side / 3, u = s.neighbours[std::size_t(e.side)];
    s.edge_tags[std::size_t(e.side)] = tag;
    for (int32_t k = 0; k < 3; ++k)
        if (s.neighbours[std::size_t(3 * u + k)] == t) s.edge_tags[std::size_t(3 * u + k)] = tag;
}

class Chainer {
public:
    Chainer(Surface& s, const Vector<FeatureEdge>& f, std::pmr::memory_resource* memory)
        : s_(s), f_(f), in_(incidence(s.points.size(), f, memory)), used_(f.size(), 0, memory) {}

    void run() {
        const int32_t nv = s_.vertex_count();
        for (int32_t v = 0; v < nv; ++v) {
            if (in_.degree(v) == 0 || !is_end(v)) continue;
            for (int32_t k = in_.start[std::size_t(v)]; k < in_.start[std::size_t(v) + 1]; ++k)
                if (!used_[std::size_t(in_.edges[std::size_t(k)])]) walk(v, in_.edges[std::size_t(k)], false);
        }
        // What is left are closed chains; each starts at its lowest vertex (f_ is sorted by lo).
        for (int32_t i = 0; i < int32_t(f_.size()); ++i)
            if (!used_[std::size_t(i)]) walk(f_[std::size_t(i)].lo, i, true);
    }

private:
    // A chain ends at a vertex that is no plain interior point of one line or sharp crease.
    bool is_end(int32_t v) const {
        if (in_.degree(v) != 2 || (s_.vertex_flags[std::size_t(v)] & kSurfaceBoundary)) return true;
        const int32_t* e = &in_.edges[std::size_t(in_.start[std::size_t(v)])];
        return f_[std::size_t(e[0])].line != f_[std::size_t(e[1])].line;
    }

    int32_t other_end(int32_t e, int32_t v) const {
        const FeatureEdge& fe = f_[std::size_t(e)];
        return fe.lo == v ? fe.hi : fe.lo;
    }

    void walk(int32_t from, int32_t edge, bool closed) {
        const int32_t feature = int32_t(s_.features.size());
        s_.features.emplace_back(s_.features.get_allocator().resource());
        SurfaceFeature& chain = s_.features.back();
        chain.closed = closed;
        chain.line = f_[std::size_t(edge)].line;
        chain.vertices.push_back(from);
        int32_t at = from;
        for (;;) {
            used_[std::size_t(edge)] = 1;
            tag_edge(s_, f_[std::size_t(edge)], feature);
            at = other_end(edge, at);
            if (closed ? at == from : is_end(at)) break;
            chain.vertices.push_back(at);
            const int32_t* e = &in_.edges[std::size_t(in_.start[std::size_t(at)])];
            edge = e[0] == edge ? e[1] : e[0];  // degree 2 at a vertex inside a chain
        }
        if (!closed) chain.vertices.push_back(at);
        for (int32_t v : chain.vertices) s_.vertex_flags[std::size_t(v)] |= kSurfaceFeature;
    }

    Surface& s_;
    const Vector<FeatureEdge>& f_;
    Incidence in_;
    Vector<uint8_t> used_;
};

}  // namespace

void find_features(Surface& s, const TriangleSoup& soup, const Vector<int32_t>& vertex_of_point,
                   double feature_angle_deg, std::pmr::memory_resource* memory) {
    Vector<FeatureEdge> f(memory);
    add_line_edges(s, soup, vertex_of_point, memory, f);
    add_sharp_edges(s, feature_angle_deg, f);
    std::sort(f.begin(), f.end(), feature_before);
    f.erase(std::unique(f.begin(), f.end(),
                        [](const FeatureEdge& a, const FeatureEdge& b) { return a.lo == b.lo && a.hi == b.hi; }),
            f.end());
    s.sharp_edges = 0;
    for (const FeatureEdge& e : f) s.sharp_edges += e.line < 0;
    s.features.clear();
    Chainer(s, f, memory).run();
}

}  // namespace crossblock
