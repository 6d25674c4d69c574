// Orientation of a manifold soup, breadth first from face 0, and its boundary loops (design §9):
// a Möbius strip and a surface in several pieces are refused.
#include <algorithm>
#include <cstdio>
#include <utility>

#include "geometry/surface_steps.hpp"

namespace crossblock {

namespace {

// The slot of triangle t whose edge leads to triangle u.
int32_t slot_towards(const Surface& s, int32_t t, int32_t u) {
    const int32_t* n = &s.neighbours[std::size_t(3 * t)];
    return n[0] == u ? 0 : n[1] == u ? 1 : 2;
}

// The vertex an edge of t starts from, in t's order as given.
int32_t edge_start(const Surface& s, int32_t t, int32_t slot) {
    return s.triangles[std::size_t(3 * t + (slot + 1) % 3)];
}

[[noreturn]] void fail_components(const Surface& s, const TriangleSoup& soup, const Vector<int32_t>& seeds) {
    char list[320] = "";
    std::size_t used = 0;
    const std::size_t shown = seeds.size() < 4 ? seeds.size() : 4;
    for (std::size_t k = 0; k < shown; ++k) {
        char at[96];
        const Vec3& p = s.points[std::size_t(s.triangles[std::size_t(3 * seeds[k])])];
        int n = std::snprintf(list + used, sizeof list - used, "%s%s", k ? ", " : "", point_text(p, at, sizeof at));
        if (n > 0) used = std::min(sizeof list - 1, used + std::size_t(n));
    }
    int32_t second = s.source_triangle[std::size_t(seeds[1])];
    fail_soup(soup, Status::geometry, face_where(soup, second),
              "the surface is in %d pieces (connected components), one is expected; a point on each: %s%s",
              int(seeds.size()), list, seeds.size() > shown ? ", ..." : "");
}

}  // namespace

void orient_faces(Surface& s, const TriangleSoup& soup, std::pmr::memory_resource* memory) {
    const int32_t nt = s.triangle_count();
    Vector<uint8_t> flip(std::size_t(nt), 0, memory);
    Vector<uint8_t> reached(std::size_t(nt), 0, memory);
    Vector<int32_t> queue(memory);
    Vector<int32_t> seeds(memory);  // the first face of each component
    queue.reserve(std::size_t(nt));
    for (int32_t seed = 0; seed < nt; ++seed) {
        if (reached[std::size_t(seed)]) continue;
        seeds.push_back(seed);
        reached[std::size_t(seed)] = 1;
        queue.clear();
        queue.push_back(seed);
        for (std::size_t head = 0; head < queue.size(); ++head) {
            int32_t t = queue[head];
            for (int32_t k = 0; k < 3; ++k) {
                int32_t u = s.neighbours[std::size_t(3 * t + k)];
                if (u < 0) continue;
                // Agreeing faces run their shared edge in opposite directions.
                bool same_way = edge_start(s, t, k) == edge_start(s, u, slot_towards(s, u, t));
                uint8_t want = uint8_t(flip[std::size_t(t)] ^ (same_way ? 1 : 0));
                if (!reached[std::size_t(u)]) {
                    reached[std::size_t(u)] = 1;
                    flip[std::size_t(u)] = want;
                    queue.push_back(u);
                } else if (flip[std::size_t(u)] != want) {
                    char face[64], at[96];
                    int32_t input = s.source_triangle[std::size_t(u)];
                    fail_soup(soup, Status::geometry, face_where(soup, input),
                              "the surface is not orientable (a Moebius strip?): %s, with a corner at %s, cannot "
                              "be turned to agree with all its neighbours",
                              face_name(soup, input, face, sizeof face),
                              point_text(s.points[std::size_t(s.triangles[std::size_t(3 * u)])], at, sizeof at));
                }
            }
        }
    }
    s.components = int32_t(seeds.size());
    if (seeds.size() > 1) fail_components(s, soup, seeds);
    // Turning a face swaps its corners 1 and 2, so its edges opposite them swap too.
    s.flipped_faces = 0;
    for (int32_t t = 0; t < nt; ++t) {
        if (!flip[std::size_t(t)]) continue;
        ++s.flipped_faces;
        std::swap(s.triangles[std::size_t(3 * t + 1)], s.triangles[std::size_t(3 * t + 2)]);
        std::swap(s.neighbours[std::size_t(3 * t + 1)], s.neighbours[std::size_t(3 * t + 2)]);
    }
}

void find_loops(Surface& s, std::pmr::memory_resource* memory) {
    const std::size_t nv = s.points.size();
    // On a manifold each boundary vertex starts exactly one free edge (the face on its left).
    Vector<int32_t> free_edge(nv, -1, memory);  // 3t + slot of the free edge starting there
    for (std::size_t e = 0; e < s.neighbours.size(); ++e)
        if (s.neighbours[e] < 0) free_edge[std::size_t(edge_start(s, int32_t(e / 3), int32_t(e % 3)))] = int32_t(e);
    s.vertex_flags.assign(nv, 0);
    s.loops.clear();
    for (std::size_t v = 0; v < nv; ++v) {
        if (free_edge[v] < 0 || (s.vertex_flags[v] & kSurfaceBoundary)) continue;
        const int32_t loop = int32_t(s.loops.size());
        s.loops.emplace_back(memory);
        Vector<int32_t>& path = s.loops.back().vertices;
        int32_t at = int32_t(v);
        do {
            if (path.size() > nv) throw Failure(Status::internal, {}, "surface: a boundary loop does not close");
            path.push_back(at);
            s.vertex_flags[std::size_t(at)] |= kSurfaceBoundary;
            int32_t e = free_edge[std::size_t(at)];
            if (e < 0) throw Failure(Status::internal, {}, "surface: a boundary loop breaks off");
            s.edge_tags[std::size_t(e)] = loop;
            at = s.triangles[std::size_t(3 * (e / 3) + (e % 3 + 2) % 3)];  // the edge's end
        } while (at != int32_t(v));
    }
}

}  // namespace crossblock
