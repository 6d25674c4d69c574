// The faces of a welded soup and how they meet (design §9): degenerate faces, edges shared by
// more than two faces, repeated faces and vertices whose faces make no single fan are refused.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/predicates.hpp"
#include "geometry/limits.hpp"
#include "geometry/surface_steps.hpp"

namespace crossblock {

void check_soup(const TriangleSoup& soup) {
    if (soup.triangles.empty())
        fail_soup(soup, Status::geometry, {}, "no triangles: a surface needs at least one face");
    if (int64_t(soup.triangles.size()) > kMaxInputTriangles)
        fail_soup(soup, Status::limit, {}, "%lld triangles, over the limit of %lld",
                  static_cast<long long>(soup.triangles.size()), static_cast<long long>(kMaxInputTriangles));
    const int32_t n = int32_t(soup.points.size());
    for (std::size_t t = 0; t < soup.triangles.size(); ++t)
        for (int32_t p : soup.triangles[t]) {
            char face[64];
            if (p < 0 || p >= n)
                fail_soup(soup, Status::geometry, face_where(soup, int32_t(t)),
                          "%s uses point %d, but there are %d points (numbered from 0)",
                          face_name(soup, int32_t(t), face, sizeof face), int(p), int(n));
            const Vec3& q = soup.points[std::size_t(p)];
            if (!(std::fabs(q.x) <= kMaxInputCoordinate && std::fabs(q.y) <= kMaxInputCoordinate &&
                  std::fabs(q.z) <= kMaxInputCoordinate)) {
                char at[96];
                std::snprintf(at, sizeof at, "(%g, %g, %g)", q.x, q.y, q.z);
                fail_soup(soup, Status::geometry, point_where(soup, p),
                          "point %d at %s: a coordinate is not finite or exceeds 1e150", int(p), at);
            }
        }
}

namespace {

// Exactly collinear in space: the three projections onto the coordinate planes are.
bool collinear(const Vec3& a, const Vec3& b, const Vec3& c) {
    return orient2d_sign({a.x, a.y}, {b.x, b.y}, {c.x, c.y}) == 0 &&
           orient2d_sign({a.y, a.z}, {b.y, b.z}, {c.y, c.z}) == 0 &&
           orient2d_sign({a.z, a.x}, {b.z, b.x}, {c.z, c.x}) == 0;
}

}  // namespace

void copy_faces(Surface& s, const TriangleSoup& soup, const Vector<int32_t>& vertex_of_point) {
    s.triangles.clear();
    s.source_triangle.clear();
    s.triangles.reserve(3 * soup.triangles.size());
    s.source_triangle.reserve(soup.triangles.size());
    char face[64], at[96];
    for (std::size_t t = 0; t < soup.triangles.size(); ++t) {
        const auto& in = soup.triangles[t];
        int32_t v[3];
        for (int k = 0; k < 3; ++k) v[k] = vertex_of_point[std::size_t(in[std::size_t(k)])];
        for (int k = 0; k < 3; ++k) {
            int j = (k + 1) % 3;
            if (v[k] != v[j]) continue;
            SourceLocation where = face_where(soup, int32_t(t));
            face_name(soup, int32_t(t), face, sizeof face);
            point_text(s.points[std::size_t(v[k])], at, sizeof at);
            if (in[std::size_t(k)] == in[std::size_t(j)])
                fail_soup(soup, Status::geometry, where, "%s is degenerate: it uses point %d twice, at %s", face,
                          int(in[std::size_t(k)]), at);
            fail_soup(soup, Status::geometry, where,
                      "%s is degenerate: two of its corners weld into one point at %s", face, at);
        }
        const Vec3 &a = s.points[std::size_t(v[0])], &b = s.points[std::size_t(v[1])], &c = s.points[std::size_t(v[2])];
        if (collinear(a, b, c))
            fail_soup(soup, Status::geometry, face_where(soup, int32_t(t)),
                      "%s is degenerate: its corners lie on one line (zero area), the first at %s",
                      face_name(soup, int32_t(t), face, sizeof face), point_text(a, at, sizeof at));
        s.triangles.insert(s.triangles.end(), v, v + 3);
        s.source_triangle.push_back(int32_t(t));
    }
}

namespace {

// A face's side: the edge opposite corner `slot`, from corner slot + 1 to slot + 2.
struct Side {
    int32_t lo, hi;  // its vertices, lo < hi
    int32_t face, slot;
};

bool side_before(const Side& a, const Side& b) {
    if (a.lo != b.lo) return a.lo < b.lo;
    if (a.hi != b.hi) return a.hi < b.hi;
    if (a.face != b.face) return a.face < b.face;
    return a.slot < b.slot;
}

// Sorted as side_before says: a counting sort by the lower vertex, then each vertex's few
// sides by comparison (a plain sort of a mesh's sides meets patterns that slow it down).
void sort_sides(Vector<Side>& sides, std::size_t vertex_count, std::pmr::memory_resource* memory) {
    Vector<int32_t> start(vertex_count + 1, 0, memory);
    for (const Side& e : sides) ++start[std::size_t(e.lo) + 1];
    for (std::size_t v = 0; v < vertex_count; ++v) start[v + 1] += start[v];
    Vector<Side> sorted(sides.size(), Side{}, memory);
    Vector<int32_t> fill(start.begin(), start.end() - 1, memory);
    for (const Side& e : sides) sorted[std::size_t(fill[std::size_t(e.lo)]++)] = e;
    for (std::size_t v = 0; v < vertex_count; ++v)
        std::sort(sorted.begin() + start[v], sorted.begin() + start[v + 1],
                  [](const Side& a, const Side& b) { return side_before(a, b); });
    sides.swap(sorted);
}

int32_t find_root(Vector<int32_t>& parent, int32_t x) {
    while (parent[std::size_t(x)] != x) {
        parent[std::size_t(x)] = parent[std::size_t(parent[std::size_t(x)])];  // path halving
        x = parent[std::size_t(x)];
    }
    return x;
}

void join(Vector<int32_t>& parent, int32_t a, int32_t b) {
    a = find_root(parent, a);
    b = find_root(parent, b);
    if (a < b) parent[std::size_t(b)] = a;
    else if (b < a) parent[std::size_t(a)] = b;
}

int32_t corner_at(const Surface& s, int32_t t, int32_t v) {
    const int32_t* tri = &s.triangles[std::size_t(3 * t)];
    return 3 * t + (tri[0] == v ? 0 : tri[1] == v ? 1 : 2);
}

// Refuses a vertex whose faces make more than one fan: the corners round it, joined across the
// edges at it that two faces share, must form a single group.
void check_fans(const Surface& s, const TriangleSoup& soup, Vector<int32_t>& corner_group) {
    const std::size_t nv = s.points.size();
    Vector<int32_t> first_group(nv, -1, corner_group.get_allocator().resource());
    for (std::size_t c = 0; c < s.triangles.size(); ++c) {
        int32_t v = s.triangles[c];
        int32_t g = find_root(corner_group, int32_t(c));
        int32_t& first = first_group[std::size_t(v)];
        if (first < 0) first = g;
        if (first == g) continue;
        // Count the fans for the message.
        int32_t fans = 0;
        Vector<int32_t> seen(corner_group.get_allocator().resource());
        for (std::size_t k = 0; k < s.triangles.size(); ++k) {
            if (s.triangles[k] != v) continue;
            int32_t r = find_root(corner_group, int32_t(k));
            if (std::find(seen.begin(), seen.end(), r) == seen.end()) {
                seen.push_back(r);
                ++fans;
            }
        }
        char at[96];
        fail_soup(soup, Status::geometry, point_where(soup, s.source_point[std::size_t(v)]),
                  "the vertex at %s is non-manifold: the faces round it make %d separate fans "
                  "(surfaces that touch at a point)",
                  point_text(s.points[std::size_t(v)], at, sizeof at), int(fans));
    }
}

}  // namespace

int32_t connect_faces(Surface& s, const TriangleSoup& soup, std::pmr::memory_resource* memory) {
    const int32_t nt = s.triangle_count();
    Vector<Side> sides(memory);
    sides.reserve(std::size_t(3 * nt));
    for (int32_t t = 0; t < nt; ++t)
        for (int32_t k = 0; k < 3; ++k) {
            int32_t a = s.triangles[std::size_t(3 * t + (k + 1) % 3)], b = s.triangles[std::size_t(3 * t + (k + 2) % 3)];
            sides.push_back({std::min(a, b), std::max(a, b), t, k});
        }
    sort_sides(sides, s.points.size(), memory);
    s.neighbours.assign(std::size_t(3 * nt), -1);
    s.edge_tags.assign(std::size_t(3 * nt), -1);
    Vector<int32_t> corner_group(std::size_t(3 * nt), 0, memory);
    for (int32_t c = 0; c < 3 * nt; ++c) corner_group[std::size_t(c)] = c;
    int32_t edges = 0;
    char face[64], other[64], a[96], b[96];
    for (std::size_t i = 0; i < sides.size();) {
        std::size_t j = i;
        while (j < sides.size() && sides[j].lo == sides[i].lo && sides[j].hi == sides[i].hi) ++j;
        ++edges;
        const Side &p = sides[i];
        if (j - i > 2) {
            const Side& third = sides[i + 2];
            int32_t input = s.source_triangle[std::size_t(third.face)];
            fail_soup(soup, Status::geometry, face_where(soup, input),
                      "%s is the third face on the edge from %s to %s: an edge of a surface has at "
                      "most two faces (non-manifold edge, %d faces)",
                      face_name(soup, input, face, sizeof face), point_text(s.points[std::size_t(p.lo)], a, sizeof a),
                      point_text(s.points[std::size_t(p.hi)], b, sizeof b), int(j - i));
        }
        if (j - i == 2) {
            const Side& q = sides[i + 1];
            // Two faces with the same three vertices: the same face twice.
            if (s.triangles[std::size_t(3 * p.face + p.slot)] == s.triangles[std::size_t(3 * q.face + q.slot)]) {
                int32_t input = s.source_triangle[std::size_t(q.face)];
                fail_soup(soup, Status::geometry, face_where(soup, input), "%s repeats %s: the same three vertices",
                          face_name(soup, input, face, sizeof face),
                          face_name(soup, s.source_triangle[std::size_t(p.face)], other, sizeof other));
            }
            s.neighbours[std::size_t(3 * p.face + p.slot)] = q.face;
            s.neighbours[std::size_t(3 * q.face + q.slot)] = p.face;
            for (int32_t v : {p.lo, p.hi}) join(corner_group, corner_at(s, p.face, v), corner_at(s, q.face, v));
        }
        i = j;
    }
    check_fans(s, soup, corner_group);
    return edges;
}

}  // namespace crossblock
