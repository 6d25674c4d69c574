// The triangulate stage's data: a constrained Delaunay triangle mesh of the domain as plain arrays (design §8, paper §4.5).
#pragma once
#include <cstdint>
#include <memory_resource>
#include <vector>

#include "core/vec2.hpp"
#include "core/vec3.hpp"

namespace crossblock {

// Which loop or feature an edge or a vertex belongs to, as one int32:
//   -1          none (an interior edge or vertex)
//   L >= 0      loop L of the domain (0 is the outer loop, holes follow)
//   -2 - F      feature F of the domain (F >= 0), so -2 is feature 0, -3 feature 1, ...
constexpr int32_t kNoTag = -1;
inline constexpr int32_t loop_tag(int32_t loop) { return loop; }
inline constexpr int32_t feature_tag(int32_t feature) { return -2 - feature; }
inline constexpr bool tag_is_loop(int32_t tag) { return tag >= 0; }
inline constexpr bool tag_is_feature(int32_t tag) { return tag <= -2; }
inline constexpr int32_t tag_loop(int32_t tag) { return tag; }           // when tag_is_loop
inline constexpr int32_t tag_feature(int32_t tag) { return -2 - tag; }   // when tag_is_feature

// Bits of TriMesh::vertex_flags.
constexpr uint8_t kVertexLoop = 1;        // lies on a boundary loop
constexpr uint8_t kVertexFeature = 2;     // lies on a feature
constexpr uint8_t kVertexInput = 4;       // a point of the input (loop vertex or feature point)
constexpr uint8_t kVertexCorner = 8;      // one of Domain::corners
constexpr uint8_t kVertexSmallAngle = 16; // an input vertex where two input segments meet at < 60 degrees

struct TriMesh {
    explicit TriMesh(std::pmr::memory_resource* m)
        : vertices(m), positions(m), vertex_flags(m), vertex_owner(m), triangles(m), neighbours(m),
          edge_tags(m), input_vertices(m) {}

    // Vertices: the input points first, in the order of their first appearance in the domain
    // (loops in order, then features; duplicates merged), then the vertices refinement added.
    std::pmr::vector<Vec2> vertices;
    // A triangulated surface (design §9): the 3-D points, one per vertex, and vertices holds
    // their (x, y) for writers that draw a plane. Empty for a planar mesh, whose triangles
    // alone are counter-clockwise in the plane; a surface's are oriented alike instead.
    std::pmr::vector<Vec3> positions;
    std::pmr::vector<uint8_t> vertex_flags;   // kVertex* bits
    // The loop or feature a vertex lies on, in the tag encoding above. A vertex on several
    // (a feature end on a loop, a junction of features) names the first: loops before features,
    // lower indices first; vertex_flags tells whether it is on both kinds.
    std::pmr::vector<int32_t> vertex_owner;

    // Triangles, 3 vertex indices each, counter-clockwise (exact orient2d > 0).
    std::pmr::vector<int32_t> triangles;
    // 3 per triangle: neighbours[3t + i] is the triangle across the edge opposite vertex i,
    // that is the edge from triangles[3t + (i+1)%3] to triangles[3t + (i+2)%3]; -1 where that
    // edge is on a boundary loop (only there: features have triangles on both sides).
    std::pmr::vector<int32_t> neighbours;
    // 3 per triangle, indexed like neighbours: the loop or feature that edge lies on, in the
    // tag encoding above. Both triangles of a feature edge carry the tag.
    std::pmr::vector<int32_t> edge_tags;

    // One per input point, in domain order (every loop's points, then every feature's): the
    // vertex it became. Loop points are never merged, so loop l point k is vertex
    // sum(loop sizes before l) + k; feature points may share a vertex with others.
    std::pmr::vector<int32_t> input_vertices;

    bool is_surface() const { return !positions.empty(); }
    int32_t vertex_count() const { return int32_t(vertices.size()); }
    int32_t triangle_count() const { return int32_t(triangles.size() / 3); }
};

// The corner (0, 1 or 2) of triangle t at vertex v, which must be one of its vertices.
inline int32_t corner_of(const TriMesh& m, int32_t t, int32_t v) {
    const int32_t* tri = &m.triangles[std::size_t(3 * t)];
    return tri[0] == v ? 0 : tri[1] == v ? 1 : 2;
}

}  // namespace crossblock
