// Gmsh MSH 4.1 ASCII writer (the format of Gmsh's reference manual, "MSH file format" version 4.1).
#include <algorithm>
#include <cmath>

#include "io/mesh_files.hpp"
#include "io/msh_sections.hpp"
#include "io/text.hpp"

namespace crossblock {

namespace {

constexpr int kLine = 1, kTriangle = 2;  // MSH element types

// One line element: an edge on a loop or a feature, as the curve entity it belongs to.
struct TaggedEdge {
    int32_t curve;  // 1-based entity tag: loops first, then features
    int32_t a, b;
};

// Loop and feature edges, each once, in the direction that has the domain on its left,
// grouped by curve (a counting sort: std::stable_sort would take a buffer from the heap).
Vector<TaggedEdge> tagged_edges(const Domain& d, const TriMesh& m, std::pmr::memory_resource* r) {
    int32_t loops = int32_t(d.loops.size());
    int32_t curves = loops + int32_t(d.features.size());
    Vector<TaggedEdge> found(r);
    for (int32_t t = 0; t < m.triangle_count(); ++t) {
        for (int i = 0; i < 3; ++i) {
            int32_t tag = m.edge_tags[3 * t + i];
            if (tag == kNoTag) continue;
            int32_t other = m.neighbours[3 * t + i];
            if (other >= 0 && other < t) continue;  // a feature edge: written from one side
            int32_t curve = tag_is_loop(tag) ? tag_loop(tag) + 1 : loops + tag_feature(tag) + 1;
            found.push_back({curve, m.triangles[3 * t + (i + 1) % 3], m.triangles[3 * t + (i + 2) % 3]});
        }
    }
    Vector<int64_t> start(std::size_t(curves) + 2, 0, r);
    for (const TaggedEdge& e : found) ++start[std::size_t(e.curve) + 1];
    for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
    Vector<TaggedEdge> edges(found.size(), TaggedEdge{}, r);
    for (const TaggedEdge& e : found) edges[std::size_t(start[std::size_t(e.curve)]++)] = e;
    return edges;
}

}  // namespace

void write_trimesh_msh(const Domain& d, const TriMesh& m, std::pmr::string& out) {
    std::pmr::memory_resource* r = out.get_allocator().resource();
    int32_t loops = int32_t(d.loops.size()), features = int32_t(d.features.size());
    int32_t curves = loops + features;

    out += "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";

    out += "$PhysicalNames\n";
    append_integer(out, curves + 1);
    out += '\n';
    write_msh_curve_names(d, out);
    out += "2 1 \"domain\"\n$EndPhysicalNames\n";

    out += "$Entities\n";
    append_integer_line(out, {0, curves, 1, 0});
    write_msh_curve_entities(d, out);
    out += "1 ";
    msh_box(d.loops[0].points).put(out);
    out += "1 1 ";
    append_integer(out, loops);
    for (int32_t i = 0; i < loops; ++i) {
        out += ' ';
        append_integer(out, i + 1);
    }
    out += "\n$EndEntities\n";

    // Every node in the surface's block: a reader needs no more to place the elements.
    int64_t n = m.vertex_count();
    out += "$Nodes\n";
    append_integer_line(out, {1, n, n > 0 ? 1 : 0, n});
    append_integer_line(out, {2, 1, 0, n});
    for (int64_t i = 1; i <= n; ++i) append_integer_line(out, {i});
    for (Vec2 p : m.vertices) append_planar_point(out, p.x, p.y);
    out += "$EndNodes\n";

    Vector<TaggedEdge> edges = tagged_edges(d, m, r);
    int64_t blocks = 1, count = int64_t(edges.size()) + m.triangle_count();
    for (std::size_t i = 0; i < edges.size(); ++i)
        if (i == 0 || edges[i].curve != edges[i - 1].curve) ++blocks;
    out += "$Elements\n";
    append_integer_line(out, {blocks, count, count > 0 ? 1 : 0, count});
    int64_t tag = 0;
    for (std::size_t i = 0; i < edges.size();) {
        std::size_t j = i;
        while (j < edges.size() && edges[j].curve == edges[i].curve) ++j;
        append_integer_line(out, {1, edges[i].curve, kLine, int64_t(j - i)});
        for (; i < j; ++i) append_integer_line(out, {++tag, edges[i].a + 1, edges[i].b + 1});
    }
    append_integer_line(out, {2, 1, kTriangle, m.triangle_count()});
    for (int32_t t = 0; t < m.triangle_count(); ++t)
        append_integer_line(out, {++tag, m.triangles[3 * t] + 1, m.triangles[3 * t + 1] + 1,
                       m.triangles[3 * t + 2] + 1});
    out += "$EndElements\n";
}

}  // namespace crossblock
