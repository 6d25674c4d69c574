// Welding of a soup's points (design §9): an STL gives every facet three points of its own.
// Equal points always merge; with a tolerance, each point joins the first earlier point that
// kept its place and lies within the tolerance (no chains: a merged point draws no others).
#include <algorithm>
#include <cmath>

#include "geometry/surface_steps.hpp"
#include "geometry/vec3_math.hpp"

namespace crossblock {

namespace {

// Which points a face uses: the others are dropped before welding, so they merge nothing.
Vector<uint8_t> referenced_points(const TriangleSoup& soup, std::pmr::memory_resource* memory) {
    Vector<uint8_t> used(soup.points.size(), 0, memory);
    for (const auto& t : soup.triangles)
        for (int32_t p : t) used[std::size_t(p)] = 1;
    return used;
}

// representative[p] = the lowest-numbered used point equal to p.
void weld_exact(const TriangleSoup& soup, const Vector<uint8_t>& used, Vector<int32_t>& representative,
                std::pmr::memory_resource* memory) {
    Vector<int32_t> order(memory);
    for (std::size_t p = 0; p < soup.points.size(); ++p)
        if (used[p]) order.push_back(int32_t(p));
    const auto& pts = soup.points;
    // Lexicographic with the index last, so equal points sort lowest index first. -0 == 0.
    std::sort(order.begin(), order.end(), [&](int32_t a, int32_t b) {
        const Vec3 &p = pts[std::size_t(a)], &q = pts[std::size_t(b)];
        if (p.x != q.x) return p.x < q.x;
        if (p.y != q.y) return p.y < q.y;
        if (p.z != q.z) return p.z < q.z;
        return a < b;
    });
    for (std::size_t i = 0; i < order.size();) {
        std::size_t j = i;
        const Vec3& first = pts[std::size_t(order[i])];
        while (j < order.size() && pts[std::size_t(order[j])].x == first.x &&
               pts[std::size_t(order[j])].y == first.y && pts[std::size_t(order[j])].z == first.z) {
            representative[std::size_t(order[j])] = order[i];
            ++j;
        }
        i = j;
    }
}

struct CellPoint {
    int64_t cx, cy, cz;
    int32_t point;
};

bool cell_before(const CellPoint& a, const CellPoint& b) {
    if (a.cx != b.cx) return a.cx < b.cx;
    if (a.cy != b.cy) return a.cy < b.cy;
    if (a.cz != b.cz) return a.cz < b.cz;
    return a.point < b.point;
}

// A grid hash without hashing: points sorted by cell, cells found by binary search. Cells are
// 1.5 tolerances wide, so two points within the tolerance lie in neighbouring cells even when
// the divisions round.
void weld_within(const TriangleSoup& soup, const Vector<uint8_t>& used, double tolerance,
                 Vector<int32_t>& representative, std::pmr::memory_resource* memory) {
    const auto& pts = soup.points;
    Vec3 low{HUGE_VAL, HUGE_VAL, HUGE_VAL};
    for (std::size_t p = 0; p < pts.size(); ++p)
        if (used[p]) {
            low.x = std::min(low.x, pts[p].x);
            low.y = std::min(low.y, pts[p].y);
            low.z = std::min(low.z, pts[p].z);
        }
    const double cell = 1.5 * tolerance;
    // Beyond 2^62 cells an axis is clamped: far points then share a cell, which costs time only.
    auto cell_of = [&](double x, double from) {
        double c = std::floor((x - from) / cell);
        return c < 4.6e18 ? int64_t(c) : int64_t(4600000000000000000LL);
    };
    Vector<CellPoint> grid(memory);
    for (std::size_t p = 0; p < pts.size(); ++p)
        if (used[p])
            grid.push_back({cell_of(pts[p].x, low.x), cell_of(pts[p].y, low.y), cell_of(pts[p].z, low.z),
                            int32_t(p)});
    std::sort(grid.begin(), grid.end(), cell_before);
    Vector<uint8_t> kept(pts.size(), 0, memory);  // a point that stayed: later ones may join it
    // In input order, so the first of a cluster is the one that stays.
    Vector<int32_t> place(pts.size(), -1, memory);  // the point's entry in grid
    for (std::size_t k = 0; k < grid.size(); ++k) place[std::size_t(grid[k].point)] = int32_t(k);
    for (std::size_t p = 0; p < pts.size(); ++p) {
        if (!used[p]) continue;
        const CellPoint& me = grid[std::size_t(place[p])];
        int32_t best = -1;
        // The three cells along z of a column are next to each other in the order.
        for (int64_t dx = -1; dx <= 1; ++dx)
            for (int64_t dy = -1; dy <= 1; ++dy) {
                CellPoint key{me.cx + dx, me.cy + dy, me.cz - 1, -1};
                auto it = std::lower_bound(grid.begin(), grid.end(), key, cell_before);
                for (; it != grid.end() && it->cx == key.cx && it->cy == key.cy && it->cz <= me.cz + 1; ++it) {
                    int32_t q = it->point;
                    if (!kept[std::size_t(q)] || (best >= 0 && q >= best)) continue;
                    if (space::length(space::sub(pts[p], pts[std::size_t(q)])) <= tolerance) best = q;
                }
            }
        if (best >= 0) {
            representative[p] = best;
        } else {
            representative[p] = int32_t(p);
            kept[p] = 1;
        }
    }
}

}  // namespace

void weld_points(Surface& surface, const TriangleSoup& soup, double tolerance, Vector<int32_t>& vertex_of_point,
                 std::pmr::memory_resource* memory) {
    const std::size_t n = soup.points.size();
    Vector<uint8_t> used = referenced_points(soup, memory);
    Vector<int32_t> representative(n, -1, memory);
    if (tolerance > 0)
        weld_within(soup, used, tolerance, representative, memory);
    else
        weld_exact(soup, used, representative, memory);
    // Vertices in the order of their first point: a soup that needs no weld keeps its numbers
    // (but for the points it does not use).
    vertex_of_point.assign(n, -1);
    std::size_t kept = 0;
    for (std::size_t p = 0; p < n; ++p) kept += used[p] && std::size_t(representative[p]) == p;
    surface.points.clear();
    surface.source_point.clear();
    surface.points.reserve(kept);
    surface.source_point.reserve(kept);
    int32_t referenced = 0;
    for (std::size_t p = 0; p < n; ++p) {
        if (!used[p]) continue;
        ++referenced;
        std::size_t r = std::size_t(representative[p]);
        if (r == p) {
            vertex_of_point[p] = int32_t(surface.points.size());
            surface.points.push_back(soup.points[p]);
            surface.source_point.push_back(int32_t(p));
        } else {
            vertex_of_point[p] = vertex_of_point[r];  // r < p: numbered already
        }
    }
    surface.input_points = int32_t(n);
    surface.welded_vertices = referenced - int32_t(surface.points.size());
    surface.unreferenced_points = int32_t(n) - referenced;
}

}  // namespace crossblock
