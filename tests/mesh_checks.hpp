// Test helper: what a quad mesh promises (design §7, §10), checked against the layout, the divisions and the domain, as a list of problems; shared by the mesh tests and the contract families.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "layout_run.hpp"
#include "quad/mesh_stage.hpp"

namespace cbtest {

using crossblock::ArcKind;
using crossblock::Divisions;
using crossblock::Layout;
using crossblock::LayoutArc;
using crossblock::LayoutBlock;
using crossblock::NodeKind;
using crossblock::QuadMesh;
using crossblock::Vec2;
using crossblock::VertexKind;

namespace mesh_checks {

constexpr double kPi = 3.14159265358979323846;

using Run = cbtest::MeshRun;

inline double length(Vec2 a, Vec2 b) { return std::hypot(b.x - a.x, b.y - a.y); }

// Where p is nearest on an arc's polyline: the distance, and the length along it from its start.
struct OnPolyline {
    double distance = HUGE_VAL, along = 0, total = 0;
};
// Where p is nearest on a polyline of points (closed: the last joins the first), as above.
template <class Points>
inline OnPolyline locate_curve(const Points& pts, bool closed, Vec2 p) {
    OnPolyline out;
    double run = 0;
    const std::size_t n = pts.size(), pieces = closed ? n : (n > 0 ? n - 1 : 0);
    for (std::size_t i = 0; i < pieces; ++i) {
        const Vec2 s = pts[i], e = pts[(i + 1) % n];
        const double dx = e.x - s.x, dy = e.y - s.y, dd = dx * dx + dy * dy;
        double t = dd > 0 ? ((p.x - s.x) * dx + (p.y - s.y) * dy) / dd : 0;
        t = std::min(1.0, std::max(0.0, t));
        const double d = std::hypot(s.x + t * dx - p.x, s.y + t * dy - p.y);
        if (d < out.distance) out.distance = d, out.along = run + t * std::sqrt(dd);
        run += std::sqrt(dd);
    }
    out.total = run;
    return out;
}

// The same on a layout arc's polyline.
inline OnPolyline locate(const Layout& l, int32_t arc, Vec2 p) {
    const LayoutArc& a = l.arcs[std::size_t(arc)];
    struct Points {
        const Vec2* first;
        std::size_t count;
        std::size_t size() const { return count; }
        Vec2 operator[](std::size_t i) const { return first[i]; }
    };
    return locate_curve(Points{l.points.data() + a.first, std::size_t(a.count)}, false, p);
}

inline int32_t side_sum(const Layout& l, const Divisions& d, const LayoutBlock& b, int32_t s) {
    int32_t sum = 0;
    for (int32_t i = b.side_start[s]; i < b.side_start[s + 1]; ++i) sum += d.n[std::size_t(l.block_arcs[std::size_t(b.first + i)] >> 1)];
    return sum;
}

inline bool collapsed(const Layout& l, const Divisions& d, int32_t b) {
    const LayoutBlock& block = l.blocks[std::size_t(b)];
    return !d.transition[std::size_t(b)] && (side_sum(l, d, block, 0) == 0 || side_sum(l, d, block, 1) == 0);
}

// The shoelace area, relative to the quad's first corner so that coordinates far from the
// origin lose nothing to rounding.
inline double quad_area(const QuadMesh& m, int32_t q) {
    const Vec2 o = m.vertices[std::size_t(m.quads[std::size_t(4 * q)])];
    double sum = 0;
    for (int32_t k = 0; k < 4; ++k) {
        const Vec2 a = m.vertices[std::size_t(m.quads[std::size_t(4 * q + k)])];
        const Vec2 b = m.vertices[std::size_t(m.quads[std::size_t(4 * q + (k + 1) % 4)])];
        sum += (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
    }
    return sum / 2;
}

}  // namespace mesh_checks

// What the mesh tests tally over a family.
struct Report {
    double min_sj = 1, mean_sj_sum = 0, min_sj_no_collapse = 1, max_collapsed_fraction = 0;
    int64_t quads = 0, meshes = 0, below_03 = 0, no_collapse = 0, no_collapse_below_03 = 0, no_collapse_irregular_mismatch = 0;
    int32_t irregular_expected = 0, irregular_found = 0, irregular_mismatch = 0, vertex_mismatch = 0;
    std::string first_irregular_note;
};

// What a quad mesh promises, as a list of problems (empty when every promise is kept).
// `exact_boundary`: every loop edge is there, once (false where a collapse merged loop sides).
inline std::string mesh_problems(const MeshRun& r, Report* report = nullptr, bool exact_boundary = true) {
    using namespace mesh_checks;
    const Layout& l = *r.layout;
    const Divisions& d = *r.divisions;
    const QuadMesh& m = *r.quads;
    std::ostringstream out;
    int32_t notes = 0;
    auto note = [&](const std::string& s) {
        if (notes++ < 6) out << s << "; ";
    };
    const std::size_t nv = m.vertices.size();
    const int32_t nq = m.quad_count();
    if (m.vertex_kind.size() != nv || m.vertex_ref.size() != nv) return "per-vertex vectors of the wrong size";
    if (m.quads.size() % 4 || m.quad_block.size() != std::size_t(nq) || m.quad_grid.size() != std::size_t(nq))
        return "per-quad vectors of the wrong size";
    double scale = 0;
    for (const Vec2& p : l.points) scale = std::max({scale, std::fabs(p.x), std::fabs(p.y)});
    const double eps = 1e-9 * std::max(scale, 1e-300);

    // Every quad: four distinct vertices, counter-clockwise, every corner turning left.
    double min_sj = nq ? 1 : 0, sum_sj = 0;
    for (int32_t q = 0; q < nq; ++q) {
        const int32_t* v = m.quads.data() + 4 * q;
        for (int32_t k = 0; k < 4; ++k)
            if (v[k] < 0 || std::size_t(v[k]) >= nv || v[k] == v[(k + 1) % 4] || v[k] == v[(k + 2) % 4])
                note("quad " + std::to_string(q) + " has a bad vertex list");
        if (!(quad_area(m, q) > 0)) note("quad " + std::to_string(q) + " has area " + std::to_string(quad_area(m, q)));
        double worst = 1;
        for (int32_t k = 0; k < 4; ++k) {
            const Vec2 a = m.vertices[std::size_t(v[(k + 3) % 4])], b = m.vertices[std::size_t(v[k])],
                       c = m.vertices[std::size_t(v[(k + 1) % 4])];
            const double e1x = c.x - b.x, e1y = c.y - b.y, e2x = a.x - b.x, e2y = a.y - b.y;
            worst = std::min(worst, (e1x * e2y - e1y * e2x) / (std::hypot(e1x, e1y) * std::hypot(e2x, e2y)));
        }
        if (!(worst > 0)) note("quad " + std::to_string(q) + " of block " + std::to_string(m.quad_block[std::size_t(q)]) +
                                " is inverted (scaled Jacobian " + std::to_string(worst) + ")");
        if (std::fabs(worst - crossblock::scaled_jacobian(m, q)) > 1e-12) note("scaled_jacobian differs from its definition");
        min_sj = std::min(min_sj, worst);
        sum_sj += worst;
        if (m.quad_block[std::size_t(q)] < 0 || collapsed(l, d, m.quad_block[std::size_t(q)]))
            note("quad " + std::to_string(q) + " in a collapsed block or none");
    }
    if (m.quality.inverted != 0) note("quality.inverted " + std::to_string(m.quality.inverted));
    if (std::fabs(m.quality.min_scaled_jacobian - min_sj) > 1e-12) note("quality.min_scaled_jacobian is not the least");
    if (nq && std::fabs(m.quality.mean_scaled_jacobian - sum_sj / nq) > 1e-9) note("quality.mean_scaled_jacobian is not the mean");

    // Each grid: ni * nj quads of its block, cell (i, j) the quad of its grid vertices.
    std::map<std::pair<int32_t, int32_t>, int32_t> quad_of;  // (grid, first vertex) -> quad
    std::vector<int32_t> per_grid(m.grids.size(), 0);
    for (int32_t q = 0; q < nq; ++q) {
        const int32_t g = m.quad_grid[std::size_t(q)];
        if (g < 0 || std::size_t(g) >= m.grids.size()) {
            note("quad of no grid");
            continue;
        }
        ++per_grid[std::size_t(g)];
        quad_of[{g, m.quads[std::size_t(4 * q)]}] = q;
    }
    int64_t cells = 0;
    for (std::size_t g = 0; g < m.grids.size(); ++g) {
        const crossblock::StructuredGrid& grid = m.grids[g];
        cells += int64_t(grid.ni) * grid.nj;
        if (per_grid[g] != grid.ni * grid.nj) note("grid " + std::to_string(g) + " has " + std::to_string(per_grid[g]) + " quads, not ni * nj");
        auto vertex = [&](int32_t i, int32_t j) { return m.grid_vertices[std::size_t(grid.first + j * (grid.ni + 1) + i)]; };
        for (int32_t j = 0; j < grid.nj; ++j)
            for (int32_t i = 0; i < grid.ni; ++i) {
                const auto it = quad_of.find({int32_t(g), vertex(i, j)});
                const int32_t want[4] = {vertex(i, j), vertex(i + 1, j), vertex(i + 1, j + 1), vertex(i, j + 1)};
                if (it == quad_of.end() || !std::equal(want, want + 4, m.quads.begin() + 4 * it->second) ||
                    m.quad_block[std::size_t(it->second)] != grid.block)
                    note("cell (" + std::to_string(i) + ", " + std::to_string(j) + ") of grid " + std::to_string(g) + " is no quad");
            }
    }
    if (cells != nq) note("the grids hold " + std::to_string(cells) + " cells, the mesh " + std::to_string(nq) + " quads");

    // Vertices keep to their kinds: on_arc ones on their arc's polyline.
    for (std::size_t v = 0; v < nv; ++v)
        if (m.vertex_kind[v] == VertexKind::on_arc) {
            const int32_t e = m.vertex_ref[v];
            if (e < 0 || std::size_t(e) >= l.arcs.size() || l.arcs[std::size_t(e)].kind == ArcKind::interior)
                note("on_arc vertex of no loop or feature arc");
            else if (locate(l, e, m.vertices[v]).distance > eps)
                note("vertex " + std::to_string(v) + " is off its arc by " + std::to_string(locate(l, e, m.vertices[v]).distance));
        }

    // Conformity: an edge has one quad (then it is a chord of a loop arc, or, beside a collapsed
    // block, of a feature arc) or two, run opposite ways.
    std::map<std::pair<int32_t, int32_t>, std::vector<int32_t>> edges;  // (low, high) -> +-(quad + 1) by direction
    for (int32_t q = 0; q < nq; ++q)
        for (int32_t k = 0; k < 4; ++k) {
            const int32_t a = m.quads[std::size_t(4 * q + k)], b = m.quads[std::size_t(4 * q + (k + 1) % 4)];
            edges[{std::min(a, b), std::max(a, b)}].push_back(a < b ? q + 1 : -(q + 1));
        }
    // A collapse (Fig. 22) makes one fixed vertex of several that met across a collapsed
    // block (at a fixed one, or their mean): off the other arcs by at most the zero arcs'
    // lengths all told.
    double merge_reach = 0;
    for (std::size_t e = 0; e < l.arcs.size(); ++e)
        if (d.n[e] == 0) merge_reach += locate(l, int32_t(e), l.points[std::size_t(l.arcs[e].first)]).total;
    auto reach = [&](int32_t v) { return m.vertex_kind[std::size_t(v)] == VertexKind::fixed ? merge_reach + eps : eps; };
    int32_t boundary_edges = 0;
    double chord_tolerance = 0;
    for (const auto& [edge, uses] : edges) {
        if (uses.size() > 2) note("an edge of " + std::to_string(uses.size()) + " quads");
        if (uses.size() == 2 && (uses[0] > 0) == (uses[1] > 0)) note("two quads run an edge the same way");
        if (uses.size() != 1) continue;
        ++boundary_edges;
        const Vec2 a = m.vertices[std::size_t(edge.first)], b = m.vertices[std::size_t(edge.second)];
        // The loop it is a chord of (a feature, beside a collapsed block, which takes the
        // quads off one side), and the length ell along it between the chord's ends. A loop,
        // not an arc: a landing slides off its arc's end onto the next arc of its loop.
        double best = HUGE_VAL, ell = 0;
        const int32_t curves = int32_t(r.domain.loops.size() + (exact_boundary ? 0 : r.domain.features.size()));
        for (int32_t c = 0; c < curves; ++c) {
            const bool closed = c < int32_t(r.domain.loops.size());
            const auto& points = closed ? r.domain.loops[std::size_t(c)].points
                                        : r.domain.features[std::size_t(c) - r.domain.loops.size()].points;
            const OnPolyline pa = locate_curve(points, closed, a), pb = locate_curve(points, closed, b);
            if (pa.distance > reach(edge.first) || pb.distance > reach(edge.second)) continue;
            double run = std::fabs(pb.along - pa.along);
            if (closed) run = std::min(run, pa.total - run);
            const double middle = locate_curve(points, closed, 0.5 * (a + b)).distance;
            if (middle < best) best = middle, ell = run;
        }
        if (best == HUGE_VAL) {
            std::ostringstream where;
            where << "an edge of one quad is on no loop" << (exact_boundary ? "" : " or feature") << ": (" << a.x << ", "
                  << a.y << ") to (" << b.x << ", " << b.y << ")";
            note(where.str());
            continue;
        }
        // The polyline between the chord's ends lies in the ellipse with foci at them and
        // major axis ell, so the area between chord and polyline is at most that ellipse's.
        const double chord = length(a, b);
        chord_tolerance += kPi / 4 * ell * std::sqrt(std::max(ell * ell - chord * chord, 0.0));
        if (reach(edge.first) > eps || reach(edge.second) > eps) chord_tolerance += merge_reach * chord;
    }
    int32_t loop_divisions = 0;
    for (std::size_t e = 0; e < l.arcs.size(); ++e) loop_divisions += l.arcs[e].kind == ArcKind::boundary ? d.n[e] : 0;
    if (exact_boundary && boundary_edges != loop_divisions)
        note(std::to_string(boundary_edges) + " edges of one quad, the loops have " + std::to_string(loop_divisions) + " divisions");

    // Coverage: the quads' areas sum to the layout's (its polylines' area) within the chords' error.
    double area = 0, layout_area = 0, collapsed_area = 0;
    for (int32_t q = 0; q < nq; ++q) area += quad_area(m, q);
    for (int32_t b = 0; b < int32_t(l.blocks.size()); ++b) {
        layout_area += l.blocks[std::size_t(b)].area;
        if (collapsed(l, d, b)) collapsed_area += l.blocks[std::size_t(b)].area;
    }
    const double tolerance = chord_tolerance + 2 * collapsed_area + 1e-9 * layout_area;
    if (!(std::fabs(area - layout_area) <= tolerance))
        note("quads cover " + std::to_string(area) + ", the layout " + std::to_string(layout_area) + ", tolerance " +
             std::to_string(tolerance));

    // Irregular vertices: interior ones of valence other than 4. Zero arcs merge layout nodes
    // into one vertex (node_vertex); a merged group of nodes contracts a disk of the layout
    // to a point, so its valence is 4 plus the indices k (valence - 4) of the singular points
    // in it: a 3-5 pair merged is regular. A group touching a loop or feature is a boundary
    // vertex and not counted. Vertices that are no layout node are regular, but for the 3-
    // and the 5-valent vertex of each transition block. So, per vertex, the valence must be the
    // expected one; and the irregular count is the interior groups whose expected valence is
    // not 4, plus two per transition block.
    std::vector<int32_t> valence(nv, 0);
    for (int32_t v : m.quads) ++valence[std::size_t(v)];
    int32_t irregular = 0;
    for (std::size_t v = 0; v < nv; ++v) irregular += m.vertex_kind[v] == VertexKind::interior && valence[v] > 0 && valence[v] != 4;
    if (irregular != m.quality.irregular_vertices) note("quality.irregular_vertices is not the count");
    if (m.node_vertex.size() != l.nodes.size()) return out.str() + "node_vertex of the wrong size";
    std::vector<uint8_t> node_on_boundary(l.nodes.size(), 0);
    for (const LayoutArc& a : l.arcs)
        if (a.kind != ArcKind::interior) node_on_boundary[std::size_t(a.from)] = node_on_boundary[std::size_t(a.to)] = 1;
    std::vector<int32_t> group_k(nv, 0), group_nodes(nv, 0);
    std::vector<uint8_t> group_boundary(nv, 0);
    for (int32_t n = 0; n < int32_t(l.nodes.size()); ++n) {
        const int32_t v = m.node_vertex[std::size_t(n)];
        if (v < 0 || std::size_t(v) >= nv) return out.str() + "node_vertex out of range";
        ++group_nodes[std::size_t(v)];
        group_boundary[std::size_t(v)] |= node_on_boundary[std::size_t(n)];
        if (l.nodes[std::size_t(n)].kind == NodeKind::singularity)
            group_k[std::size_t(v)] += r.field->singularities[std::size_t(l.nodes[std::size_t(n)].ref)].k;
    }
    for (std::size_t e = 0; e < l.arcs.size(); ++e)
        if (d.n[e] == 0 && m.node_vertex[std::size_t(l.arcs[e].from)] != m.node_vertex[std::size_t(l.arcs[e].to)])
            note("the ends of zero arc " + std::to_string(e) + " are two vertices");
    // Per transition block, its vertices of valence 3 and 5 that are no layout node.
    std::map<int32_t, std::pair<int32_t, int32_t>> transition_irregular;
    int32_t expected = 2 * int32_t(d.transition_blocks.size()), vertex_mismatch = 0;
    std::string first_vertex_note;
    for (std::size_t v = 0; v < nv; ++v) {
        // (A collapsed block may also merge interior nodes onto a loop: then the vertex is not interior.)
        if (group_boundary[v] && m.vertex_kind[v] == VertexKind::interior)
            note("vertex " + std::to_string(v) + " has a node on a loop or feature but is interior");
        if (m.vertex_kind[v] != VertexKind::interior || valence[v] == 0) continue;
        if (group_nodes[v] > 0) {
            const int32_t want = 4 + group_k[v];
            expected += want != 4;
            if (valence[v] != want && vertex_mismatch++ == 0) {
                std::ostringstream why;
                why << "vertex " << v << " at (" << m.vertices[v].x << ", " << m.vertices[v].y << ") of " << group_nodes[v]
                    << " layout nodes, sum k " << group_k[v] << ": valence " << valence[v] << ", expected " << want;
                first_vertex_note = why.str();
            }
            continue;
        }
        if (valence[v] == 4) continue;
        // Not a node: one of a transition block's two, or a mismatch.
        int32_t block = -1;
        bool one_block = true;
        for (int32_t q = 0; q < nq; ++q)
            for (int32_t k = 0; k < 4; ++k)
                if (m.quads[std::size_t(4 * q + k)] == int32_t(v)) {
                    if (block >= 0 && block != m.quad_block[std::size_t(q)]) one_block = false;
                    block = m.quad_block[std::size_t(q)];
                }
        if (one_block && block >= 0 && d.transition[std::size_t(block)] && (valence[v] == 3 || valence[v] == 5)) {
            auto& counts = transition_irregular[block];
            (valence[v] == 3 ? counts.first : counts.second) += 1;
        } else if (vertex_mismatch++ == 0) {
            std::ostringstream why;
            why << "vertex " << v << " at (" << m.vertices[v].x << ", " << m.vertices[v].y << "), no layout node: valence "
                << valence[v];
            first_vertex_note = why.str();
        }
    }
    for (int32_t b : d.transition_blocks) {
        const auto it = transition_irregular.find(b);
        if (it == transition_irregular.end() || it->second != std::make_pair(1, 1))
            note("transition block " + std::to_string(b) + " has not one 3- and one 5-valent vertex");
    }
    if (vertex_mismatch > 0) note(std::to_string(vertex_mismatch) + " vertices of other valence than expected: " + first_vertex_note);
    if (report) {
        report->min_sj = std::min(report->min_sj, min_sj);
        report->mean_sj_sum += sum_sj;
        report->quads += nq;
        report->meshes += 1;
        report->below_03 += min_sj < 0.3;
        report->max_collapsed_fraction = std::max(report->max_collapsed_fraction, collapsed_area / layout_area);
        if (d.zero_segments == 0) {
            ++report->no_collapse;
            report->min_sj_no_collapse = std::min(report->min_sj_no_collapse, min_sj);
            report->no_collapse_below_03 += min_sj < 0.3;
            report->no_collapse_irregular_mismatch += irregular != expected;
        }
        report->irregular_expected += expected;
        report->irregular_found += irregular;
        report->vertex_mismatch += vertex_mismatch;
        if (irregular != expected) {
            ++report->irregular_mismatch;
            if (report->first_irregular_note.empty())
                report->first_irregular_note = std::to_string(irregular) + " irregular vertices, expected " + std::to_string(expected) +
                                               "; zero arcs " + std::to_string(d.zero_segments) + "; " + first_vertex_note;
        }
    }
    return out.str();
}


}  // namespace cbtest
