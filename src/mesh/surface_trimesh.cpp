// A TriMesh from a cleaned Surface: the same vertices and triangles, the 3-D points kept (design §9).
#include "mesh/surface_trimesh.hpp"

namespace crossblock {

namespace {

// The owner order of TriMesh::vertex_owner: loops before features, lower indices first.
bool owns_before(int32_t tag, int32_t other) {
    if (other == kNoTag) return true;
    if (tag_is_loop(tag) != tag_is_loop(other)) return tag_is_loop(tag);
    return tag_is_loop(tag) ? tag_loop(tag) < tag_loop(other) : tag_feature(tag) < tag_feature(other);
}

}  // namespace

TriMesh surface_trimesh(const Surface& s, std::pmr::memory_resource* memory) {
    TriMesh m(memory);
    const std::size_t nv = s.points.size();
    m.positions.assign(s.points.begin(), s.points.end());
    m.vertices.resize(nv);
    for (std::size_t v = 0; v < nv; ++v) m.vertices[v] = Vec2{s.points[v].x, s.points[v].y};
    m.triangles.assign(s.triangles.begin(), s.triangles.end());
    m.neighbours.assign(s.neighbours.begin(), s.neighbours.end());
    m.edge_tags.assign(s.edge_tags.begin(), s.edge_tags.end());

    m.vertex_flags.assign(nv, 0);
    m.vertex_owner.assign(nv, kNoTag);
    const std::size_t nt = std::size_t(s.triangle_count());
    for (std::size_t t = 0; t < nt; ++t)
        for (std::size_t i = 0; i < 3; ++i) {
            const int32_t tag = s.edge_tags[3 * t + i];
            if (tag == kNoTag) continue;
            const uint8_t bits = uint8_t(tag_is_loop(tag) ? kVertexLoop : kVertexFeature);
            for (std::size_t j = 1; j <= 2; ++j) {
                const std::size_t v = std::size_t(s.triangles[3 * t + (i + j) % 3]);
                m.vertex_flags[v] |= uint8_t(bits | kVertexInput);
                if (owns_before(tag, m.vertex_owner[v])) m.vertex_owner[v] = tag;
            }
        }
    for (const SurfaceCorner& c : s.corners) m.vertex_flags[std::size_t(c.vertex)] |= kVertexCorner;
    return m;
}

}  // namespace crossblock
