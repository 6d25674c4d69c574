// Corners of a surface cut open along its loops and features (paper §4.2, Eq. 10; design §5):
// round a vertex on a cut, each fan of faces between two cut edges has an intrinsic angle, the
// sum of its triangle angles, and n_c = round(angle / (pi/2)), at least 1. A fan at a loop vertex
// is the surface's angle there; a feature through a vertex splits its turn in two fans; a feature's
// free end has one fan of the whole turn (2 pi minus the angle defect: n_c = 4 where flat, paper
// §6: a feature is a collapsed hole); where a feature meets a loop it splits the loop's fan.
#include <algorithm>
#include <cmath>

#include "core/constants.hpp"
#include "geometry/surface_steps.hpp"

namespace crossblock {

namespace {

bool is_cut(const Surface& s, int32_t side) { return s.edge_tags[std::size_t(side)] != -1; }

int32_t vertex_of_corner(const Surface& s, int32_t t, int32_t k) {
    return s.triangles[std::size_t(3 * t + (k % 3))];
}

int32_t corner_index(const Surface& s, int32_t t, int32_t v) {
    const int32_t* tri = &s.triangles[std::size_t(3 * t)];
    return tri[0] == v ? 0 : tri[1] == v ? 1 : 2;
}

}  // namespace

void find_corners(Surface& s, const Vector<double>& corner_angles, std::pmr::memory_resource* memory) {
    const std::size_t nv = s.points.size();
    const int32_t nt = s.triangle_count();
    // The faces round each vertex, in triangle order.
    Vector<int32_t> start(nv + 1, 0, memory);
    for (int32_t v : s.triangles) ++start[std::size_t(v) + 1];
    for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
    Vector<int32_t> faces(s.triangles.size(), -1, memory);
    Vector<int32_t> fill(start.begin(), start.end() - 1, memory);
    for (int32_t t = 0; t < nt; ++t)
        for (int32_t k = 0; k < 3; ++k) faces[std::size_t(fill[std::size_t(vertex_of_corner(s, t, k))]++)] = t;

    s.corners.clear();
    constexpr double kQuarterTurn = kPi / 2;
    for (int32_t v = 0; v < int32_t(nv); ++v) {
        if (!(s.vertex_flags[std::size_t(v)] & (kSurfaceBoundary | kSurfaceFeature))) continue;
        const int32_t count = start[std::size_t(v) + 1] - start[std::size_t(v)];
        // A fan starts at the face whose side leaving v (counter-clockwise first) is cut.
        for (int32_t j = start[std::size_t(v)]; j < start[std::size_t(v) + 1]; ++j) {
            int32_t t = faces[std::size_t(j)], k = corner_index(s, t, v);
            if (!is_cut(s, 3 * t + (k + 2) % 3)) continue;
            SurfaceCorner c;
            c.vertex = v;
            c.from = vertex_of_corner(s, t, k + 1);
            for (int32_t steps = 0;; ++steps) {
                if (steps >= count) throw Failure(Status::internal, {}, "surface: a fan round a vertex does not close");
                c.angle += corner_angles[std::size_t(3 * t + k)];
                int32_t closing = 3 * t + (k + 1) % 3;  // the side arriving at v
                if (is_cut(s, closing)) {
                    c.to = vertex_of_corner(s, t, k + 2);
                    break;
                }
                t = s.neighbours[std::size_t(closing)];
                k = corner_index(s, t, v);
            }
            c.n = std::max<int32_t>(1, int32_t(std::lround(c.angle / kQuarterTurn)));
            if (c.n != 2) s.corners.push_back(c);
        }
    }
}

}  // namespace crossblock
