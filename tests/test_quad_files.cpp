// The quad mesh's files (design §7, issues 7 and 16): MSH 4.1, legacy VTK and SU2 written, read back by strict readers and compared with the mesh, names included; the SVG picture's elements counted.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory_resource>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "counting_resource.hpp"
#include "domains.hpp"
#include "io/quad_files.hpp"
#include "io/svg.hpp"
#include "layout_run.hpp"
#include "named_parts.hpp"
#include "quad/mesh_stage.hpp"
#include "quad_file_readers.hpp"
#include "read_domain.hpp"

using crossblock::ArcKind;
using crossblock::Domain;
using crossblock::Layout;
using crossblock::QuadMesh;
using crossblock::Vec2;
using crossblock::VertexKind;
using cbtest::Su2Marker;

namespace {

constexpr int32_t kSvgMaxDrawnQuads = 200000;  // quad_svg.cpp: above it only the blocks' outlines are drawn

// The four files of one mesh, written into memory that counts its use, while the default
// resource refuses everything: a writer that took scratch memory from anywhere but its
// string's resource throws.
struct Files {
    cbtest::CountingResource counting;
    std::string msh, vtk, svg, su2;
    std::size_t allocations = 0;

    Files(const Domain& d, const Layout& l, const QuadMesh& m) {
        std::pmr::string msh_out(&counting), vtk_out(&counting), svg_out(&counting), su2_out(&counting);
        {
            cbtest::DefaultResourceGuard guard;
            crossblock::write_quadmesh_msh(d, l, m, msh_out);
            crossblock::write_quadmesh_vtk(m, vtk_out);
            crossblock::write_quadmesh_svg(d, l, m, svg_out);
            crossblock::write_su2(d, l, m, su2_out);
        }
        allocations = counting.calls;
        msh.assign(msh_out.begin(), msh_out.end());
        vtk.assign(vtk_out.begin(), vtk_out.end());
        svg.assign(svg_out.begin(), svg_out.end());
        su2.assign(su2_out.begin(), su2_out.end());
    }
};

// The domain's extent: the scale of the tolerances.
double extent(const Domain& d) {
    double xa = HUGE_VAL, ya = HUGE_VAL, xb = -HUGE_VAL, yb = -HUGE_VAL;
    for (const crossblock::Loop& l : d.loops)
        for (Vec2 p : l.points) {
            xa = std::min(xa, p.x); xb = std::max(xb, p.x);
            ya = std::min(ya, p.y); yb = std::max(yb, p.y);
        }
    return std::max({xb - xa, yb - ya, std::fabs(xa), std::fabs(xb), std::fabs(ya), std::fabs(yb)});
}

double distance_to_polyline(Vec2 p, const crossblock::Vector<Vec2>& points, bool closed) {
    double best = HUGE_VAL;
    const std::size_t n = points.size(), pieces = closed ? n : n - 1;
    for (std::size_t i = 0; i < pieces; ++i) best = std::min(best, cbtest::segment_distance(p, points[i], points[(i + 1) % n]));
    return best;
}

// A point of a file against a vertex: to 1e-12 of the domain's extent, and z = 0.
bool same_point(const std::array<double, 3>& got, Vec2 want, double scale) {
    return std::fabs(got[0] - want.x) <= 1e-12 * scale && std::fabs(got[1] - want.y) <= 1e-12 * scale && got[2] == 0;
}

std::array<int64_t, 4> quad_nodes(const QuadMesh& m, int32_t q, int64_t base) {
    std::array<int64_t, 4> n{};
    for (int k = 0; k < 4; ++k) n[std::size_t(k)] = m.quads[4 * std::size_t(q) + std::size_t(k)] + base;
    return n;
}

using cbtest::feature_group;
using cbtest::loop_group;

// Lines of one curve, as node-tag pairs.
using Lines = std::vector<std::pair<int64_t, int64_t>>;

// Whether lines, taken as undirected, are all one connected piece.
bool connected(const Lines& lines) {
    std::map<int64_t, std::vector<int64_t>> around;
    for (auto [a, b] : lines) {
        around[a].push_back(b);
        around[b].push_back(a);
    }
    std::set<int64_t> reached{lines.front().first};
    std::vector<int64_t> todo{lines.front().first};
    while (!todo.empty()) {
        const int64_t v = todo.back();
        todo.pop_back();
        for (int64_t w : around[v])
            if (reached.insert(w).second) todo.push_back(w);
    }
    return reached.size() == around.size();
}

// A loop's lines: one closed walk (as many lines leave each vertex as reach it, all of them
// connected; a walk, not a simple cycle, because a collapsed neck makes a loop meet itself),
// no line twice, running with the loop's orientation: the domain on its left, so the signed
// area has the polygon's sign.
std::string loop_chain_problems(const Lines& lines, const crossblock::Vector<Vec2>& polygon, const QuadMesh& m) {
    std::map<int64_t, int32_t> balance;
    std::set<std::pair<int64_t, int64_t>> seen;
    double area2 = 0;
    for (auto [a, b] : lines) {
        if (!seen.insert({a, b}).second) return "a line twice";
        ++balance[a];
        --balance[b];
        const Vec2 p = m.vertices[std::size_t(a - 1)], q = m.vertices[std::size_t(b - 1)];
        area2 += p.x * q.y - q.x * p.y;
    }
    for (const auto& [v, excess] : balance)
        if (excess != 0) return "the lines do not close at vertex " + std::to_string(v - 1);
    if (!connected(lines)) return "the lines are more than one closed chain";
    double polygon2 = 0;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
        const Vec2 p = polygon[i], q = polygon[(i + 1) % polygon.size()];
        polygon2 += p.x * q.y - q.x * p.y;
    }
    if ((area2 > 0) != (polygon2 > 0)) return "the chain runs against the loop";
    return {};
}

// A feature's lines: one open chain (no vertex of more than two lines, two ends), no line twice.
std::string feature_chain_problems(const Lines& lines) {
    std::map<int64_t, std::vector<int64_t>> around;
    std::set<std::pair<int64_t, int64_t>> seen;
    for (auto [a, b] : lines) {
        if (!seen.insert({std::min(a, b), std::max(a, b)}).second) return "a line twice";
        around[a].push_back(b);
        around[b].push_back(a);
    }
    int32_t ends = 0;
    for (const auto& [v, others] : around) {
        if (others.size() > 2) return "a vertex of more than two lines";
        ends += others.size() == 1;
    }
    if (ends != 2) return "not one open chain: " + std::to_string(ends) + " ends";
    if (!connected(lines)) return "the lines are not connected";
    return {};
}

// What the checks met, over all the meshes they saw.
struct CheckStats {
    int64_t merged_vertices = 0;  // vertices a collapse made of several, let off the on-the-curve check
    int64_t gap_lines = 0;        // loop lines along a collapsed gap between two loops' pieces, of no quad
};

// Vertices a collapse made of several (Fig. 22): of two layout nodes or more, or inside two
// arcs or more (the long sides of a collapsed block). The mesh stage puts them at the mean of
// their members, which may lie off the loop or feature by the collapsed block's width.
std::vector<bool> merged_vertices(const QuadMesh& m, CheckStats& stats) {
    std::vector<int32_t> nodes(m.vertices.size(), 0), inside(m.vertices.size(), 0);
    for (int32_t v : m.node_vertex) ++nodes[std::size_t(v)];
    for (std::size_t e = 0; e + 1 < m.arc_vertex_start.size(); ++e)
        for (int32_t k = m.arc_vertex_start[e] + 1; k + 1 < m.arc_vertex_start[e + 1]; ++k) ++inside[std::size_t(m.arc_vertices[std::size_t(k)])];
    std::vector<bool> merged(m.vertices.size(), false);
    for (std::size_t v = 0; v < merged.size(); ++v) {
        merged[v] = nodes[v] + inside[v] >= 2;
        stats.merged_vertices += merged[v];
    }
    return merged;
}

std::string msh_problems(const Domain& d, const Layout& l, const QuadMesh& m, const std::string& text, CheckStats& stats) {
    cbtest::MshFile f;
    const std::string read = cbtest::read_msh(text, f);
    if (!read.empty()) return "MSH does not read: " + read;
    const double scale = extent(d);

    if (f.nodes.size() != m.vertices.size()) return "MSH: " + std::to_string(f.nodes.size()) + " nodes for " +
                                                      std::to_string(m.vertices.size()) + " vertices";
    for (std::size_t v = 0; v < m.vertices.size(); ++v) {
        auto it = f.nodes.find(int64_t(v) + 1);
        if (it == f.nodes.end() || !same_point(it->second, m.vertices[v], scale))
            return "MSH: node " + std::to_string(v + 1) + " is not vertex " + std::to_string(v);
    }
    for (std::size_t i = 0; i < f.elements.size(); ++i)
        if (f.elements[i].tag != int64_t(i) + 1) return "MSH: element tags are not consecutive from 1";

    // The physical groups: a curve per loop and feature, a surface per block that has quads.
    std::vector<int32_t> block_quads(l.blocks.size(), 0);
    for (int32_t b : m.quad_block) ++block_quads[std::size_t(b)];
    std::size_t surfaces = 0;
    for (std::size_t b = 0; b < l.blocks.size(); ++b) {
        if (block_quads[b] == 0) continue;
        ++surfaces;
        auto it = f.physical_names.find("block_" + std::to_string(b));
        if (it == f.physical_names.end() || it->second.first != 2) return "MSH: no surface group block_" + std::to_string(b);
    }
    // A curve's group is named as its loop or feature: its own name, else loop_<i> / feature_<j>.
    std::map<std::string, int32_t> loop_named, feature_named;
    for (std::size_t i = 0; i < d.loops.size(); ++i) {
        loop_named[loop_group(d, i)] = int32_t(i);
        auto it = f.physical_names.find(loop_group(d, i));
        if (it == f.physical_names.end() || it->second.first != 1) return "MSH: no curve group " + loop_group(d, i);
    }
    for (std::size_t j = 0; j < d.features.size(); ++j) {
        feature_named[feature_group(d, j)] = int32_t(j);
        auto it = f.physical_names.find(feature_group(d, j));
        if (it == f.physical_names.end() || it->second.first != 1) return "MSH: no curve group " + feature_group(d, j);
    }
    if (f.physical_names.size() != surfaces + d.loops.size() + d.features.size()) return "MSH: other physical groups";

    // The quads: in quad order within each block, the blocks in order; each in its block's group.
    std::vector<int32_t> expected;
    for (std::size_t b = 0; b < l.blocks.size(); ++b)
        for (int32_t q = 0; q < m.quad_count(); ++q)
            if (m.quad_block[std::size_t(q)] == int32_t(b)) expected.push_back(q);
    std::vector<const cbtest::MshElement*> quads;
    std::map<std::string, std::multiset<std::array<int64_t, 4>>> group_quads;
    std::map<int32_t, Lines> loop_lines, feature_lines;
    for (const cbtest::MshElement& e : f.elements) {
        const std::string group = f.physical_of(e.entity_dim, e.entity_tag);
        if (e.type == 3 && e.entity_dim == 2) {
            quads.push_back(&e);
            group_quads[group].insert({e.nodes[0], e.nodes[1], e.nodes[2], e.nodes[3]});
        } else if (e.type == 1 && e.entity_dim == 1) {
            const auto loop = loop_named.find(group), feature = feature_named.find(group);
            if (loop != loop_named.end()) loop_lines[loop->second].push_back({e.nodes[0], e.nodes[1]});
            else if (feature != feature_named.end()) feature_lines[feature->second].push_back({e.nodes[0], e.nodes[1]});
            else return "MSH: a line in group '" + group + "'";
        } else {
            return "MSH: an element of type " + std::to_string(e.type) + " on an entity of dimension " + std::to_string(e.entity_dim);
        }
    }
    if (quads.size() != expected.size()) return "MSH: " + std::to_string(quads.size()) + " quads for " + std::to_string(expected.size());
    for (std::size_t i = 0; i < quads.size(); ++i) {
        const int32_t q = expected[i];
        const std::array<int64_t, 4> want = quad_nodes(m, q, 1);
        if (!std::equal(want.begin(), want.end(), quads[i]->nodes.begin()))
            return "MSH: quad element " + std::to_string(i) + " is not quad " + std::to_string(q);
        if (f.physical_of(2, quads[i]->entity_tag) != "block_" + std::to_string(m.quad_block[std::size_t(q)]))
            return "MSH: quad " + std::to_string(q) + " is not in its block's group";
    }
    for (std::size_t b = 0; b < l.blocks.size(); ++b) {
        std::multiset<std::array<int64_t, 4>> want;
        for (int32_t q = 0; q < m.quad_count(); ++q)
            if (m.quad_block[std::size_t(q)] == int32_t(b)) want.insert(quad_nodes(m, q, 1));
        if (group_quads["block_" + std::to_string(b)] != want) return "MSH: group block_" + std::to_string(b) + " is not its quads";
    }

    // The lines: on their loop or feature; a loop's one closed chain with the domain on its
    // left, and together exactly the quads' boundary edges; a feature's one open chain of quad edges.
    const double near = 1e-9 * scale;
    const std::vector<bool> merged = merged_vertices(m, stats);
    std::set<std::pair<int64_t, int64_t>> quad_edges, boundary_edges, loop_edges;
    for (int32_t q = 0; q < m.quad_count(); ++q)
        for (int k = 0; k < 4; ++k) {
            const std::array<int64_t, 4> n = quad_nodes(m, q, 1);
            quad_edges.insert({n[std::size_t(k)], n[std::size_t((k + 1) % 4)]});
        }
    for (auto [a, b] : quad_edges)
        if (!quad_edges.count({b, a})) boundary_edges.insert({a, b});
    for (const auto& [loop, lines] : loop_lines) {
        if (loop >= int32_t(d.loops.size())) return "MSH: lines of a loop the domain has not";
        const auto& polygon = d.loops[std::size_t(loop)].points;
        for (auto [a, b] : lines) {
            for (int64_t v : {a, b})
                if (!merged[std::size_t(v - 1)] && distance_to_polyline(m.vertices[std::size_t(v - 1)], polygon, true) > near)
                    return "MSH: a line of " + loop_group(d, std::size_t(loop)) + " leaves it at vertex " + std::to_string(v - 1);
            if (!loop_edges.insert({a, b}).second) return "MSH: a loop line twice";
        }
        const std::string chain = loop_chain_problems(lines, polygon, m);
        if (!chain.empty()) return "MSH: " + loop_group(d, std::size_t(loop)) + ": " + chain;
    }
    if (loop_lines.size() != d.loops.size()) return "MSH: a loop without lines";
    // Every boundary edge of the quads is a loop line; a loop line that is no quad edge either
    // way lies in a collapsed gap between two pieces of loop, whose lines run both ways.
    for (auto e : boundary_edges)
        if (!loop_edges.count(e)) return "MSH: a boundary edge of the quads on no loop";
    for (auto [a, b] : loop_edges) {
        if (boundary_edges.count({a, b})) continue;
        if (quad_edges.count({a, b}) || quad_edges.count({b, a}) || !loop_edges.count({b, a}))
            return "MSH: a loop line between quads, or along a collapsed gap one way only";
        ++stats.gap_lines;
    }
    for (const auto& [feature, lines] : feature_lines) {
        if (feature >= int32_t(d.features.size())) return "MSH: lines of a feature the domain has not";
        for (auto [a, b] : lines) {
            for (int64_t v : {a, b})
                if (!merged[std::size_t(v - 1)] &&
                    distance_to_polyline(m.vertices[std::size_t(v - 1)], d.features[std::size_t(feature)].points, false) > near)
                    return "MSH: a line of " + feature_group(d, std::size_t(feature)) + " leaves it";
            if (!quad_edges.count({a, b}) && !quad_edges.count({b, a})) return "MSH: a feature line that is no quad edge";
        }
        const std::string chain = feature_chain_problems(lines);
        if (!chain.empty()) return "MSH: " + feature_group(d, std::size_t(feature)) + ": " + chain;
    }
    if (feature_lines.size() != d.features.size()) return "MSH: a feature without lines";
    return {};
}

std::string vtk_problems(const Domain& d, const QuadMesh& m, const std::string& text) {
    cbtest::VtkFile f;
    const std::string read = cbtest::read_vtk(text, f);
    if (!read.empty()) return "VTK does not read: " + read;
    const double scale = extent(d);
    if (f.points.size() != m.vertices.size()) return "VTK: another number of points";
    for (std::size_t v = 0; v < m.vertices.size(); ++v)
        if (!same_point(f.points[v], m.vertices[v], scale)) return "VTK: point " + std::to_string(v) + " is not its vertex";
    if (f.cells.size() != std::size_t(m.quad_count())) return "VTK: another number of cells";
    for (int32_t q = 0; q < m.quad_count(); ++q) {
        const std::array<int64_t, 4> want = quad_nodes(m, q, 0);
        const auto& cell = f.cells[std::size_t(q)];
        if (cell.size() != 4 || !std::equal(want.begin(), want.end(), cell.begin())) return "VTK: cell " + std::to_string(q) + " is not its quad";
        if (f.cell_types[std::size_t(q)] != 9) return "VTK: a cell not of type 9";
    }
    for (const char* name : {"block", "grid", "scaled_jacobian"})
        if (!f.cell_data.count(name)) return std::string("VTK: no cell data ") + name;
    if (!f.point_data.count("vertex_kind")) return "VTK: no point data vertex_kind";
    if (f.data_type["block"] != "int" || f.data_type["grid"] != "int" || f.data_type["vertex_kind"] != "int" ||
        f.data_type["scaled_jacobian"] != "double")
        return "VTK: an array of another type";
    if (f.cell_data.size() != 3 || f.point_data.size() != 1) return "VTK: other arrays";
    for (int32_t q = 0; q < m.quad_count(); ++q) {
        const std::size_t i = std::size_t(q);
        if (f.cell_data["block"][i] != m.quad_block[i] || f.cell_data["grid"][i] != m.quad_grid[i])
            return "VTK: the block or grid of cell " + std::to_string(q);
        const double sj = f.cell_data["scaled_jacobian"][i];
        if (!(std::fabs(sj - crossblock::scaled_jacobian(m, q)) <= 1e-12) || !(sj > 0))
            return "VTK: the scaled Jacobian of cell " + std::to_string(q) + ": " + std::to_string(sj);
    }
    for (std::size_t v = 0; v < m.vertices.size(); ++v)
        if (f.point_data["vertex_kind"][v] != double(int(m.vertex_kind[v]))) return "VTK: the kind of vertex " + std::to_string(v);
    return {};
}

// The SU2 file against the mesh: the points are the vertices; the elements the quads, in
// order, counter-clockwise; a marker per loop, then per feature, tagged with the part's name.
// A loop marker's lines lie on its loop, and all of them together are the quads' boundary
// edges, each once, run as its quad runs it (the domain on the left); a line of no quad lies
// in a collapsed gap between two pieces of loop, and its reverse is then a line too. A feature
// marker's lines lie on the feature and are quad edges.
std::string su2_problems(const Domain& d, const QuadMesh& m, const std::string& text) {
    cbtest::Su2File f;
    const std::string read = cbtest::read_su2(text, f);
    if (!read.empty()) return "SU2 does not read: " + read;
    const double scale = extent(d);
    if (f.points.size() != m.vertices.size()) return "SU2: another number of points";
    for (std::size_t v = 0; v < m.vertices.size(); ++v)
        if (!same_point({f.points[v][0], f.points[v][1], 0}, m.vertices[v], scale)) return "SU2: point " + std::to_string(v) + " is not its vertex";
    if (f.quads.size() != std::size_t(m.quad_count())) return "SU2: another number of elements";
    std::set<std::pair<int64_t, int64_t>> quad_edges, boundary_edges;
    for (int32_t q = 0; q < m.quad_count(); ++q) {
        const std::array<int64_t, 4> want = quad_nodes(m, q, 0), got = f.quads[std::size_t(q)];
        if (got != want) return "SU2: element " + std::to_string(q) + " is not its quad";
        double area2 = 0;
        for (std::size_t k = 0; k < 4; ++k) {
            const auto& a = f.points[std::size_t(got[k])];
            const auto& b = f.points[std::size_t(got[(k + 1) % 4])];
            area2 += a[0] * b[1] - b[0] * a[1];
            quad_edges.insert({got[k], got[(k + 1) % 4]});
        }
        if (!(area2 > 0)) return "SU2: element " + std::to_string(q) + " is not counter-clockwise";
    }
    for (auto [a, b] : quad_edges)
        if (!quad_edges.count({b, a})) boundary_edges.insert({a, b});

    const std::size_t loops = d.loops.size();
    if (f.markers.size() != loops + d.features.size()) return "SU2: not a marker per loop and feature";
    for (std::size_t c = 0; c < f.markers.size(); ++c) {
        const std::string want = c < loops ? loop_group(d, c) : feature_group(d, c - loops);
        if (f.markers[c].tag != want) return "SU2: marker " + std::to_string(c) + " is " + f.markers[c].tag + ", not " + want;
    }
    CheckStats unused;
    const std::vector<bool> merged = merged_vertices(m, unused);
    const double near = 1e-9 * scale;
    auto on = [&](int64_t v, const crossblock::Vector<Vec2>& polyline, bool closed) {
        return merged[std::size_t(v)] || distance_to_polyline(m.vertices[std::size_t(v)], polyline, closed) <= near;
    };
    std::set<std::pair<int64_t, int64_t>> loop_edges;
    for (std::size_t c = 0; c < f.markers.size(); ++c) {
        const Su2Marker& marker = f.markers[c];
        const bool loop = c < loops;
        const auto& polyline = loop ? d.loops[c].points : d.features[c - loops].points;
        if (marker.lines.empty()) return "SU2: marker " + marker.tag + " has no lines";
        std::set<std::pair<int64_t, int64_t>> own;
        for (auto [a, b] : marker.lines) {
            if (!on(a, polyline, loop) || !on(b, polyline, loop)) return "SU2: a line of " + marker.tag + " leaves it";
            if (!own.insert({std::min(a, b), std::max(a, b)}).second && !loop) return "SU2: a line of " + marker.tag + " twice";
            if (loop && !loop_edges.insert({a, b}).second) return "SU2: a loop line twice";
            if (!loop && !quad_edges.count({a, b}) && !quad_edges.count({b, a})) return "SU2: a line of " + marker.tag + " is no quad edge";
        }
    }
    for (auto e : boundary_edges)
        if (!loop_edges.count(e)) return "SU2: a boundary edge of the quads in no loop marker";
    for (auto [a, b] : loop_edges) {
        if (boundary_edges.count({a, b})) continue;
        if (quad_edges.count({a, b}) || quad_edges.count({b, a}) || !loop_edges.count({b, a}))
            return "SU2: a loop line between quads, against its quad, or along a collapsed gap one way only";
    }
    return {};
}

std::size_t occurrences(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
    return n;
}

std::string svg_problems(const QuadMesh& m, const std::string& text) {
    if (text.compare(0, 4, "<svg") != 0) return "SVG: does not start with <svg";
    if (text.size() < 7 || text.compare(text.size() - 7, 7, "</svg>\n") != 0) return "SVG: does not end with </svg>";
    const std::string tags = cbtest::svg_tags_balanced(text);
    if (!tags.empty()) return "SVG: " + tags;
    const std::size_t polygons = occurrences(text, "<polygon");
    if (m.quad_count() <= kSvgMaxDrawnQuads) {
        if (polygons != std::size_t(m.quad_count())) return "SVG: " + std::to_string(polygons) + " polygons for the quads";
    } else {
        std::set<int32_t> blocks(m.quad_block.begin(), m.quad_block.end());
        if (polygons != blocks.size()) return "SVG: " + std::to_string(polygons) + " polygons for the blocks' outlines";
        if (occurrences(text, "outlines only") != 1) return "SVG: the title does not say the quads are left out";
    }
    if (occurrences(text, "<circle") != std::size_t(m.quality.irregular_vertices))
        return "SVG: " + std::to_string(occurrences(text, "<circle")) + " dots for " +
               std::to_string(m.quality.irregular_vertices) + " irregular vertices";
    return {};
}

std::string file_problems(const Domain& d, const Layout& l, const QuadMesh& m, const Files& files, CheckStats& stats) {
    std::string p = msh_problems(d, l, m, files.msh, stats);
    if (p.empty()) p = vtk_problems(d, m, files.vtk);
    if (p.empty()) p = svg_problems(m, files.svg);
    if (p.empty()) p = su2_problems(d, m, files.su2);
    return p;
}

}  // namespace

TEST_CASE("quad files: the known shapes' MSH, VTK, SVG and SU2 read back as their meshes") {
    CheckStats stats;
    for (double h : {0.1, 0.05}) {
        for (const cbtest::KnownShape& k : cbtest::known_shapes(h)) {
            const std::string name = k.name;
            CAPTURE(name);
            CAPTURE(h);
            cbtest::MeshRun r(cbtest::render_cbg(k.spec));
            REQUIRE_MESSAGE(r.error.empty(), r.stage << ": " << r.error);
            const Files files(r.domain, *r.layout, *r.quads);
            CHECK(files.allocations > 0);
            CHECK(file_problems(r.domain, *r.layout, *r.quads, files, stats) == "");
            MESSAGE(name << " h " << h << ": " << r.quads->quad_count() << " quads, " << r.quads->vertices.size()
                         << " vertices; MSH " << files.msh.size() << " bytes, VTK " << files.vtk.size() << ", SVG "
                         << files.svg.size());
        }
    }
}

TEST_CASE("quad files: 100 seeded random domains' MSH, VTK, SVG and SU2 read back as their meshes") {
    cbtest::Rng rng(20240607);
    int32_t runs = 0, failed = 0, checked = 0, with_features = 0, with_holes = 0;
    int64_t quads = 0, largest = 0;
    std::string failures, problems;
    CheckStats stats;
    for (int k = 0; k < 100; ++k) {
        const uint64_t seed = rng.next();
        cbtest::Rng local(seed);
        const cbtest::DomainSpec spec = cbtest::random_pipeline_domain(local);
        cbtest::MeshRun r(cbtest::render_cbg(spec));
        ++runs;
        if (!r.quads) {
            // A failure is skipped only with its message, and counted (an open bug of the mesh stage).
            REQUIRE_MESSAGE(!r.error.empty(), "seed " << seed << ": no mesh and no message");
            ++failed;
            failures += "seed " + std::to_string(seed) + " (" + r.stage + "): " + r.error + "\n";
            continue;
        }
        ++checked;
        with_features += !spec.features.empty();
        with_holes += !spec.holes.empty();
        quads += r.quads->quad_count();
        largest = std::max<int64_t>(largest, r.quads->quad_count());
        const Files files(r.domain, *r.layout, *r.quads);
        const std::string p = file_problems(r.domain, *r.layout, *r.quads, files, stats);
        if (!p.empty()) problems += "seed " + std::to_string(seed) + ": " + p + "\n";
    }
    MESSAGE(runs << " random domains, " << checked << " meshes checked (" << with_holes << " with holes, " << with_features
                 << " with features), " << quads << " quads, the largest " << largest << "; " << failed
                 << " runs failed before the files; " << stats.merged_vertices
                 << " vertices merged by collapses were let off the on-the-curve check, " << stats.gap_lines
                 << " loop lines lie in collapsed gaps\n" << failures);
    CHECK(problems == "");
    CHECK(checked >= 40);
    // The mesh contract (design §10) refuses some meshes of this family; tests/test_quad_mesh.cpp
    // counts and bounds those. The files need enough meshes that pass: 80%.
    CHECK(failed * 100 <= runs * 20);
}

namespace {

// A unit square as one block, by hand: an n x n grid of squares, the layout's four boundary
// arcs through its sides. Big enough (n = 450) for the picture to leave the quads out.
struct SquareGrid {
    std::pmr::monotonic_buffer_resource arena;
    Domain domain{&arena};
    Layout layout{&arena};
    QuadMesh mesh{&arena};

    explicit SquareGrid(int32_t n) {
        const cbtest::Outcome read = cbtest::read_into(domain, "crossblock 1\nloop\n p 0 0\n p 1 0\n p 1 1\n p 0 1\nend\n");
        REQUIRE_MESSAGE(read.ok, read.message);
        const Vec2 corners[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        for (int32_t s = 0; s < 4; ++s) {
            layout.nodes.push_back({corners[s], crossblock::NodeKind::corner, s, {}, {}});
            layout.points.push_back(corners[s]);
            layout.points.push_back(corners[(s + 1) % 4]);
            layout.arcs.push_back({s, (s + 1) % 4, ArcKind::boundary, 0, 2 * s, 2});
            layout.block_arcs.push_back(2 * s);
        }
        crossblock::LayoutBlock block;
        block.count = 4;
        for (int32_t s = 0; s < 4; ++s) block.corners[s] = s, block.side_start[s + 1] = s + 1;
        block.area = 1;
        layout.blocks.push_back(block);

        auto at = [n](int32_t i, int32_t j) { return j * (n + 1) + i; };
        for (int32_t j = 0; j <= n; ++j)
            for (int32_t i = 0; i <= n; ++i) {
                mesh.vertices.push_back({double(i) / n, double(j) / n});
                const bool edge_i = i == 0 || i == n, edge_j = j == 0 || j == n;
                mesh.vertex_kind.push_back(edge_i && edge_j ? VertexKind::fixed : edge_i || edge_j ? VertexKind::on_arc : VertexKind::interior);
                mesh.vertex_ref.push_back(-1);
                mesh.grid_vertices.push_back(at(i, j));
            }
        for (int32_t j = 0; j < n; ++j)
            for (int32_t i = 0; i < n; ++i) {
                for (int32_t v : {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)}) mesh.quads.push_back(v);
                mesh.quad_block.push_back(0);
                mesh.quad_grid.push_back(0);
            }
        for (int32_t s = 0; s < 4; ++s) mesh.node_vertex.push_back(at(s == 1 || s == 2 ? n : 0, s >= 2 ? n : 0));
        // The sides from corner s to corner s + 1, counter-clockwise.
        mesh.arc_vertex_start.push_back(0);
        for (int32_t s = 0; s < 4; ++s) {
            for (int32_t k = 0; k <= n; ++k) {
                const int32_t v = s == 0 ? at(k, 0) : s == 1 ? at(n, k) : s == 2 ? at(n - k, n) : at(0, n - k);
                mesh.arc_vertices.push_back(v);
            }
            mesh.arc_vertex_start.push_back(int32_t(mesh.arc_vertices.size()));
        }
        mesh.grids.push_back({0, 0, n, n, 0});
        mesh.quality.min_scaled_jacobian = mesh.quality.mean_scaled_jacobian = 1;
    }
};

}  // namespace

TEST_CASE("quad files: a mesh of more quads than the picture draws gets the blocks' outlines, and its files still read back") {
    CheckStats stats;
    SquareGrid big(450);
    REQUIRE(big.mesh.quad_count() > kSvgMaxDrawnQuads);
    const Files files(big.domain, big.layout, big.mesh);
    CHECK(file_problems(big.domain, big.layout, big.mesh, files, stats) == "");
    CHECK(occurrences(files.svg, "<polygon") == 1);
    CHECK(files.svg.size() < 200000);  // the outline, arcs and frame: nothing per quad
    MESSAGE(big.mesh.quad_count() << " quads: MSH " << files.msh.size() << " bytes, VTK " << files.vtk.size() << ", SVG "
                                  << files.svg.size());

    SquareGrid small(12);
    const Files small_files(small.domain, small.layout, small.mesh);
    CHECK(file_problems(small.domain, small.layout, small.mesh, small_files, stats) == "");
    CHECK(occurrences(small_files.svg, "<polygon") == 144);
}

TEST_CASE("quad files: the readers and the checks refuse files that are wrong") {
    SquareGrid grid(3);
    const Domain& d = grid.domain;
    const Layout& l = grid.layout;
    const QuadMesh& m = grid.mesh;
    const Files files(d, l, m);
    CheckStats stats;
    REQUIRE(file_problems(d, l, m, files, stats) == "");
    auto replaced = [](std::string text, const std::string& from, const std::string& to) {
        const std::size_t at = text.find(from);
        REQUIRE(at != std::string::npos);
        return text.replace(at, from.size(), to);
    };
    cbtest::MshFile msh;
    cbtest::VtkFile vtk;

    SUBCASE("MSH text that is not well formed") {
        CHECK(cbtest::read_msh(files.msh.substr(0, files.msh.size() / 2), msh) != "");
        CHECK(cbtest::read_msh(replaced(files.msh, "$EndNodes", "$EndNode"), msh) != "");
        CHECK(cbtest::read_msh(replaced(files.msh, "4.1 0 8", "4.0 0 8"), msh) != "");
        CHECK(cbtest::read_msh(replaced(files.msh, "$Nodes\n1 16", "$Nodes\n1 17"), msh) != "");
        CHECK(cbtest::read_msh(replaced(files.msh, "\n0.3333333333333333 0 0\n", "\n0.33x 0 0\n"), msh) != "");
        CHECK(cbtest::read_msh(replaced(files.msh, "\"loop_0\"", "loop_0"), msh) != "");
        CHECK(cbtest::read_msh(files.msh + "junk\n", msh) != "");
        CHECK(cbtest::read_msh(replaced(files.msh, " 1 2 6 5\n", " 1 2 6 99\n"), msh) != "");  // a node not in $Nodes
    }
    SUBCASE("MSH text that reads but is not the mesh") {
        CHECK(msh_problems(d, l, m, replaced(files.msh, "\n0.3333333333333333 0 0\n", "\n0.33333333333 0 0\n"), stats) != "");
        CHECK(msh_problems(d, l, m, replaced(files.msh, " 1 2 6 5\n", " 2 6 5 1\n"), stats) != "");
        CHECK(msh_problems(d, l, m, replaced(files.msh, "\"block_0\"", "\"block_1\""), stats) != "");
    }
    SUBCASE("VTK text that is not well formed") {
        CHECK(cbtest::read_vtk(files.vtk.substr(0, files.vtk.size() - 5), vtk) != "");
        CHECK(cbtest::read_vtk(replaced(files.vtk, "CELLS 9 45", "CELLS 9 44"), vtk) != "");
        CHECK(cbtest::read_vtk(replaced(files.vtk, "CELL_DATA 9", "CELL_DATA 8"), vtk) != "");
        CHECK(cbtest::read_vtk(replaced(files.vtk, "LOOKUP_TABLE default\n0\n", "LOOKUP_TABLE default\n0.5\n"), vtk) != "");
        CHECK(cbtest::read_vtk(replaced(files.vtk, "ASCII", "BINARY"), vtk) != "");
        CHECK(cbtest::read_vtk(files.vtk + "VECTORS v double\n", vtk) != "");
    }
    SUBCASE("VTK text that reads but is not the mesh") {
        CHECK(vtk_problems(d, m, replaced(files.vtk, "\n9\n", "\n5\n")) != "");
        CHECK(vtk_problems(d, m, replaced(files.vtk, "SCALARS block int 1\nLOOKUP_TABLE default\n0\n",
                                          "SCALARS block int 1\nLOOKUP_TABLE default\n1\n")) != "");
        CHECK(vtk_problems(d, m, replaced(files.vtk, "\n4 0 1 5 4\n", "\n4 0 1 5 6\n")) != "");
    }
    SUBCASE("SVG that is not the picture") {
        CHECK(svg_problems(m, files.svg.substr(0, files.svg.size() - 7)) != "");
        CHECK(svg_problems(m, replaced(files.svg, "<polygon", "<polygon><polygon")) != "");
        CHECK(cbtest::svg_tags_balanced("<svg><g></svg>") != "");
        CHECK(cbtest::svg_tags_balanced("<svg><g/></svg><x/>") != "");
        CHECK(cbtest::svg_tags_balanced("<svg><g/></svg>") == "");
    }
}

namespace {

// text with `from`, which it holds exactly once, replaced by `to`; "" when it is not once there.
std::string replaced_once(const std::string& text, const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    if (at == std::string::npos || text.find(from, at + 1) != std::string::npos) return "";
    std::string out = text;
    return out.replace(at, from.size(), to);
}

// The same domain with and without names (issue 16): the named files read back with the names,
// and are the unnamed files with each default name replaced by the part's, byte for byte.
std::string naming_problems(const std::string& text, CheckStats& stats, int32_t& compared) {
    cbtest::MeshRun plain(text), named(cbtest::with_part_names(text));
    if (plain.error != named.error) return "names changed the outcome: " + plain.error + " / " + named.error;
    if (!plain.quads) return {};  // refused either way, by the mesh contract: not the files' business
    const Domain& d = named.domain;
    for (const crossblock::Loop& l : d.loops)
        if (!l.named) return "a loop without its name";
    const Files a(plain.domain, *plain.layout, *plain.quads), b(d, *named.layout, *named.quads);
    if (std::string p = file_problems(d, *named.layout, *named.quads, b, stats); !p.empty()) return p;
    std::string msh = a.msh, su2 = a.su2;
    for (std::size_t i = 0; i < d.loops.size(); ++i) {
        msh = replaced_once(msh, "\"loop_" + std::to_string(i) + "\"", "\"" + loop_group(d, i) + "\"");
        su2 = replaced_once(su2, "MARKER_TAG= loop_" + std::to_string(i) + "\n", "MARKER_TAG= " + loop_group(d, i) + "\n");
    }
    for (std::size_t j = 0; j < d.features.size(); ++j) {
        msh = replaced_once(msh, "\"feature_" + std::to_string(j) + "\"", "\"" + feature_group(d, j) + "\"");
        su2 = replaced_once(su2, "MARKER_TAG= feature_" + std::to_string(j) + "\n", "MARKER_TAG= " + feature_group(d, j) + "\n");
    }
    if (msh != b.msh) return "the named MSH is not the unnamed one with the names";
    if (su2 != b.su2) return "the named SU2 is not the unnamed one with the names";
    if (a.vtk != b.vtk || a.svg != b.svg) return "names changed the VTK or SVG file";
    ++compared;
    return {};
}

}  // namespace

TEST_CASE("quad files: named loops and features are the MSH groups and SU2 markers, and change nothing else") {
    CheckStats stats;
    int32_t compared = 0, with_features = 0;
    for (const cbtest::KnownShape& k : cbtest::known_shapes(0.1)) {
        CAPTURE(k.name);
        CHECK(naming_problems(cbtest::render_cbg(k.spec), stats, compared) == "");
    }
    cbtest::Rng rng(20260416);
    std::string problems;
    for (int k = 0; k < 24; ++k) {
        const uint64_t seed = rng.next();
        cbtest::Rng local(seed);
        const cbtest::DomainSpec spec = cbtest::random_pipeline_domain(local);
        with_features += !spec.features.empty();
        const std::string p = naming_problems(cbtest::render_cbg(spec), stats, compared);
        if (!p.empty()) problems += "seed " + std::to_string(seed) + ": " + p + "\n";
    }
    CHECK(problems == "");
    CHECK(compared >= 4 + 16);
    CHECK(with_features > 0);
    MESSAGE(compared << " meshes compared with and without names, " << with_features << " random domains with features");
}

TEST_CASE("quad files: the SU2 reader and checks refuse files that are wrong") {
    SquareGrid grid(3);
    const Files files(grid.domain, grid.layout, grid.mesh);
    REQUIRE(su2_problems(grid.domain, grid.mesh, files.su2) == "");
    // The one block's file, as the format says: the first element and point, the marker.
    CHECK(files.su2.rfind("NDIME= 2\nNELEM= 9\n9 0 1 5 4 0\n", 0) == 0);
    CHECK(files.su2.find("\nNPOIN= 16\n0 0 0\n0.3333333333333333 0 1\n") != std::string::npos);
    CHECK(files.su2.find("\nNMARK= 1\nMARKER_TAG= loop_0\nMARKER_ELEMS= 12\n3 0 1\n") != std::string::npos);
    cbtest::Su2File su2;
    auto broken = [&](const std::string& from, const std::string& to) {
        const std::string text = replaced_once(files.su2, from, to);
        REQUIRE(!text.empty());
        return text;
    };
    // Not well formed.
    CHECK(cbtest::read_su2(files.su2.substr(0, files.su2.size() / 2), su2) != "");
    CHECK(cbtest::read_su2(broken("NDIME= 2", "NDIME= 3"), su2) != "");
    CHECK(cbtest::read_su2(broken("NELEM= 9", "NELEM= 10"), su2) != "");
    CHECK(cbtest::read_su2(broken("\n9 0 1 5 4 0\n", "\n9 0 1 5 4 1\n"), su2) != "");   // an index out of place
    CHECK(cbtest::read_su2(broken("\n9 0 1 5 4 0\n", "\n5 0 1 5 0\n"), su2) != "");     // a triangle
    CHECK(cbtest::read_su2(broken("\n0 0 0\n", "\n0 0 0 0\n"), su2) != "");
    CHECK(cbtest::read_su2(broken("MARKER_ELEMS= 12", "MARKER_ELEMS= 13"), su2) != "");
    CHECK(cbtest::read_su2(broken("\n3 0 1\n", "\n3 0 16\n"), su2) != "");               // a point NPOIN has not
    CHECK(cbtest::read_su2(files.su2 + "junk\n", su2) != "");
    // Reads, but is not the mesh.
    CHECK(su2_problems(grid.domain, grid.mesh, broken("\n9 0 1 5 4 0\n", "\n9 0 4 5 1 0\n")) != "");  // clockwise
    CHECK(su2_problems(grid.domain, grid.mesh, broken("\n0.3333333333333333 0 1\n", "\n0.33333333333 0 1\n")) != "");
    CHECK(su2_problems(grid.domain, grid.mesh, broken("MARKER_TAG= loop_0", "MARKER_TAG= wall")) != "");
    CHECK(su2_problems(grid.domain, grid.mesh, broken("\n3 0 1\n", "\n3 1 0\n")) != "");  // against its quad
    CHECK(su2_problems(grid.domain, grid.mesh, broken("MARKER_ELEMS= 12\n3 0 1\n", "MARKER_ELEMS= 11\n")) != "");
}
