// The edges of a triangle mesh and the triangles round each vertex: the topology the field and layout stages walk.
#pragma once
#include <cstdint>
#include <memory_resource>
#include <vector>

#include "mesh/trimesh.hpp"

namespace crossblock {

struct MeshEdges {
    explicit MeshEdges(std::pmr::memory_resource* m)
        : edge_vertices(m), edge_triangles(m), edge_tags(m), triangle_edges(m),
          vertex_triangle_start(m), vertex_triangles(m) {}

    // 2 per edge: its vertices, lower index first, so an edge has one direction everyone agrees on.
    std::pmr::vector<int32_t> edge_vertices;
    // 2 per edge: the triangle on its left (travelling first -> second vertex) and on its right;
    // -1 where there is none (a boundary loop edge has exactly one of them).
    std::pmr::vector<int32_t> edge_triangles;
    // 1 per edge: TriMesh's tag (kNoTag, a loop, a feature).
    std::pmr::vector<int32_t> edge_tags;
    // 3 per triangle, indexed like TriMesh::neighbours (entry 3t+i is the edge opposite vertex i).
    std::pmr::vector<int32_t> triangle_edges;
    // Triangles round vertex v: vertex_triangles[vertex_triangle_start[v] .. start[v+1]), in
    // increasing triangle index (not in angular order).
    std::pmr::vector<int32_t> vertex_triangle_start;
    std::pmr::vector<int32_t> vertex_triangles;

    int32_t edge_count() const { return int32_t(edge_tags.size()); }
};

// Builds the edges in a deterministic order (by triangle, then by corner). Linear time.
MeshEdges build_mesh_edges(const TriMesh& mesh, std::pmr::memory_resource* memory);

// An edge that cuts the surface: it lies on a loop or a feature, so crosses on either side
// are fixed and fans round a vertex stop there.
inline bool edge_is_cut(int32_t tag) { return tag != kNoTag; }

// Calls visit(edge, other) for each cut edge at vertex v, `other` its far end; an edge comes
// once per triangle round v that it borders (twice inside a feature).
template <class Visit>
void for_each_cut_edge_at(const MeshEdges& e, int32_t v, Visit visit) {
    for (int32_t k = e.vertex_triangle_start[std::size_t(v)]; k < e.vertex_triangle_start[std::size_t(v) + 1]; ++k) {
        const int32_t t = e.vertex_triangles[std::size_t(k)];
        for (int32_t i = 0; i < 3; ++i) {
            const int32_t edge = e.triangle_edges[3 * std::size_t(t) + std::size_t(i)];
            if (!edge_is_cut(e.edge_tags[std::size_t(edge)])) continue;
            const int32_t a = e.edge_vertices[2 * std::size_t(edge)], b = e.edge_vertices[2 * std::size_t(edge) + 1];
            if (a == v || b == v) visit(edge, a == v ? b : a);
        }
    }
}

}  // namespace crossblock
