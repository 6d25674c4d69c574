// The edges of a triangle mesh and the triangles round each vertex, built once from TriMesh's adjacency.
#include "mesh/mesh_edges.hpp"

#include "core/failure.hpp"

namespace crossblock {

namespace {

// The corner of triangle t whose opposite edge joins a and b.
int32_t corner_opposite(const TriMesh& m, int32_t t, int32_t a, int32_t b) {
    for (int32_t j = 0; j < 3; ++j) {
        int32_t p = m.triangles[std::size_t(3 * t + (j + 1) % 3)];
        int32_t q = m.triangles[std::size_t(3 * t + (j + 2) % 3)];
        if ((p == a && q == b) || (p == b && q == a)) return j;
    }
    throw Failure(Status::internal, {}, "mesh edges: neighbouring triangles do not share an edge");
}

}  // namespace

MeshEdges build_mesh_edges(const TriMesh& m, std::pmr::memory_resource* memory) {
    MeshEdges e(memory);
    const int32_t nt = m.triangle_count();
    const int32_t nv = m.vertex_count();
    e.triangle_edges.assign(std::size_t(3 * nt), -1);
    // Euler: E <= 3V; reserving avoids regrowth on big meshes.
    e.edge_tags.reserve(std::size_t(nv) * 3);
    e.edge_vertices.reserve(std::size_t(nv) * 6);
    e.edge_triangles.reserve(std::size_t(nv) * 6);
    for (int32_t t = 0; t < nt; ++t) {
        for (int32_t i = 0; i < 3; ++i) {
            const std::size_t slot = std::size_t(3 * t + i);
            const int32_t a = m.triangles[std::size_t(3 * t + (i + 1) % 3)];
            const int32_t b = m.triangles[std::size_t(3 * t + (i + 2) % 3)];
            const int32_t nb = m.neighbours[slot];
            if (nb >= 0 && nb < t) {
                e.triangle_edges[slot] = e.triangle_edges[std::size_t(3 * nb + corner_opposite(m, nb, a, b))];
                continue;
            }
            const int32_t id = e.edge_count();
            e.triangle_edges[slot] = id;
            e.edge_tags.push_back(m.edge_tags[slot]);
            // t is on the left of a -> b (counter-clockwise triangles).
            e.edge_vertices.push_back(a < b ? a : b);
            e.edge_vertices.push_back(a < b ? b : a);
            e.edge_triangles.push_back(a < b ? t : nb);
            e.edge_triangles.push_back(a < b ? nb : t);
        }
    }

    e.vertex_triangle_start.assign(std::size_t(nv) + 1, 0);
    for (int32_t v : m.triangles) ++e.vertex_triangle_start[std::size_t(v) + 1];
    for (int32_t v = 0; v < nv; ++v)
        e.vertex_triangle_start[std::size_t(v) + 1] += e.vertex_triangle_start[std::size_t(v)];
    e.vertex_triangles.resize(m.triangles.size());
    std::pmr::vector<int32_t> fill(e.vertex_triangle_start.begin(), e.vertex_triangle_start.end() - 1, memory);
    for (int32_t t = 0; t < nt; ++t)
        for (int32_t i = 0; i < 3; ++i)
            e.vertex_triangles[std::size_t(fill[std::size_t(m.triangles[std::size_t(3 * t + i)])]++)] = t;
    return e;
}

}  // namespace crossblock
