// The PLOT3D grid and block connectivity files (design §7, docs/connectivity.md): read back strictly, they give the grids' points, and every grid side's edges once, paired with coinciding points or on the loop they name, by number and by its name if it has one.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory_resource>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "core/failure.hpp"
#include "counting_resource.hpp"
#include "domains.hpp"
#include "io/quad_files.hpp"
#include "layout_run.hpp"
#include "named_parts.hpp"
#include "plot3d_reader.hpp"
#include "quad/mesh_stage.hpp"

using crossblock::ArcKind;
using crossblock::Divisions;
using crossblock::Domain;
using crossblock::Layout;
using crossblock::QuadMesh;
using crossblock::StructuredGrid;
using crossblock::Vec2;
using crossblock::VertexKind;
using cbtest::ConnectivityEntry;
using cbtest::Plot3dGrid;

namespace {

// What the files of one mesh held, summed over many.
struct Figures {
    int64_t meshes = 0, grids = 0, points = 0, inexact_points = 0, entries = 0, grid_runs = 0, loop_runs = 0,
            feature_runs = 0, lone_feature_runs = 0, loop_edges = 0, reversed_runs = 0, named_runs = 0;
    double max_relative_error = 0, max_loop_distance = 0, max_free_loop_distance = 0;  // free: not a fixed vertex
};

double segment_distance(Vec2 p, Vec2 a, Vec2 b) {
    const double dx = b.x - a.x, dy = b.y - a.y, dd = dx * dx + dy * dy;
    double t = dd > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / dd : 0;
    t = std::min(1.0, std::max(0.0, t));
    return std::hypot(a.x + t * dx - p.x, a.y + t * dy - p.y);
}

template <class Points>
double polyline_distance(Vec2 p, const Points& points, bool closed) {
    double best = HUGE_VAL;
    const std::size_t n = points.size();
    for (std::size_t k = 0; k + (closed ? 0 : 1) < n; ++k) best = std::min(best, segment_distance(p, points[k], points[(k + 1) % n]));
    return best;
}

// The point t (1-based) along side s (1..4) of a grid of pi x pj points: its index in points[].
std::size_t side_point(int32_t pi, int32_t pj, int32_t side, int32_t t) {
    int32_t i = 0, j = 0;
    switch (side) {
        case 1: i = t, j = 1; break;
        case 2: i = pi, j = t; break;
        case 3: i = t, j = pj; break;
        default: i = 1, j = t; break;
    }
    return std::size_t(j - 1) * std::size_t(pi) + std::size_t(i - 1);
}

// The mesh vertex at the same place of mesh.grids[g].
int32_t side_vertex(const QuadMesh& m, int32_t g, int32_t side, int32_t t) {
    const StructuredGrid& grid = m.grids[std::size_t(g)];
    return m.grid_vertices[std::size_t(grid.first) + side_point(grid.ni + 1, grid.nj + 1, side, t)];
}

int32_t side_edges(const Plot3dGrid& g, int32_t side) { return (side % 2 == 1 ? g.points_i : g.points_j) - 1; }

// Writes both files of a mesh, reads them back and checks every promise; the problems, empty if none.
std::string file_problems(const Domain& domain, const Layout& layout, const QuadMesh& m, Figures& fig) {
    std::ostringstream out;
    int32_t notes = 0;
    auto note = [&](const std::string& s) {
        if (notes++ < 6) out << s << "; ";
    };

    // Both writers take all their memory from the string's resource: the default one refuses.
    cbtest::CountingResource counting;
    std::pmr::string plot3d_text(&counting), connectivity_text(&counting);
    try {
        cbtest::DefaultResourceGuard guard;
        crossblock::write_plot3d(m, plot3d_text);
        crossblock::write_connectivity(domain, layout, m, connectivity_text);
    } catch (const crossblock::Failure& f) {
        return std::string("a writer failed: ") + f.message();
    } catch (const std::bad_alloc&) {
        return "a writer used the default memory resource";
    }
    ++fig.meshes;

    // PLOT3D: the dimensions and points of every grid, in order.
    std::vector<Plot3dGrid> grids;
    if (std::string e = cbtest::read_plot3d(std::string(plot3d_text), grids); !e.empty()) return "PLOT3D: " + e;
    if (grids.size() != m.grids.size()) return "PLOT3D has " + std::to_string(grids.size()) + " grids, the mesh " + std::to_string(m.grids.size());
    fig.grids += int64_t(grids.size());
    for (std::size_t g = 0; g < grids.size(); ++g) {
        const StructuredGrid& sg = m.grids[g];
        if (grids[g].points_i != sg.ni + 1 || grids[g].points_j != sg.nj + 1) {
            note("PLOT3D grid " + std::to_string(g + 1) + " has other dimensions");
            continue;
        }
        for (std::size_t k = 0; k < grids[g].points.size(); ++k) {
            const Vec2 want = m.vertices[std::size_t(m.grid_vertices[std::size_t(sg.first) + k])], got = grids[g].points[k];
            const double scale = std::max({1.0, std::fabs(want.x), std::fabs(want.y)});
            const double error = std::max(std::fabs(got.x - want.x), std::fabs(got.y - want.y)) / scale;
            fig.max_relative_error = std::max(fig.max_relative_error, error);
            fig.inexact_points += got.x != want.x || got.y != want.y;
            ++fig.points;
            if (!(error <= 1e-12)) note("PLOT3D grid " + std::to_string(g + 1) + " point " + std::to_string(k) + " is off");
        }
    }
    if (notes) return out.str();

    // Connectivity: syntax, then every promise of docs/connectivity.md.
    int32_t grid_count = 0;
    std::vector<ConnectivityEntry> entries;
    if (std::string e = cbtest::read_connectivity(std::string(connectivity_text), grid_count, entries); !e.empty())
        return "connectivity: " + e;
    if (grid_count != int32_t(grids.size())) return "connectivity says " + std::to_string(grid_count) + " grids";
    fig.entries += int64_t(entries.size());

    double scale = 0;
    for (const Vec2& p : layout.points) scale = std::max({scale, std::fabs(p.x), std::fabs(p.y)});
    const double eps = 1e-9 * std::max(scale, 1e-300);
    // A collapse merges fixed vertices across a zero arc, to one of them or their mean: off
    // the others' curves by at most the zero arcs' lengths all told.
    // The mesh's own division numbers (arc_vertices): the mesh stage may re-solve the divisions.
    auto mesh_divisions = [&](std::size_t e) { return m.arc_vertex_start[e + 1] - m.arc_vertex_start[e] - 1; };
    int32_t zero_arcs = 0;
    for (std::size_t e = 0; e < layout.arcs.size(); ++e) zero_arcs += mesh_divisions(e) == 0;
    double merge_reach = 0;
    for (std::size_t e = 0; e < layout.arcs.size(); ++e)
        if (mesh_divisions(e) == 0)
            for (int32_t k = layout.arcs[e].first; k + 1 < layout.arcs[e].first + layout.arcs[e].count; ++k)
                merge_reach += std::hypot(layout.points[std::size_t(k + 1)].x - layout.points[std::size_t(k)].x,
                                          layout.points[std::size_t(k + 1)].y - layout.points[std::size_t(k)].y);
    auto reach = [&](int32_t v) { return m.vertex_kind[std::size_t(v)] == VertexKind::fixed ? merge_reach + eps : eps; };

    // The mesh edges on features (of the mesh, not of the file): a grid-grid run on one says so.
    std::map<std::pair<int32_t, int32_t>, int32_t> feature_of;
    for (std::size_t e = 0; e < layout.arcs.size(); ++e)
        if (layout.arcs[e].kind == ArcKind::feature)
            for (int32_t k = m.arc_vertex_start[e]; k + 1 < m.arc_vertex_start[e + 1]; ++k) {
                const int32_t a = m.arc_vertices[std::size_t(k)], b = m.arc_vertices[std::size_t(k + 1)];
                feature_of.emplace(std::make_pair(std::min(a, b), std::max(a, b)), layout.arcs[e].ref);
            }

    std::vector<std::vector<int32_t>> covered(grids.size() * 4);  // per (grid, side): entries per edge
    for (std::size_t g = 0; g < grids.size(); ++g)
        for (int32_t s = 1; s <= 4; ++s) covered[4 * g + std::size_t(s - 1)].assign(std::size_t(side_edges(grids[g], s)), 0);
    using Key = std::tuple<int32_t, int32_t, int32_t, int32_t, int32_t, int32_t, int32_t, int32_t, int32_t>;
    std::set<Key> grid_entries;
    int64_t loop_run_edges = 0, lone_feature_edges = 0;
    for (const ConnectivityEntry& e : entries) {
        const std::string at = "line " + std::to_string(e.line) + ": ";
        const Plot3dGrid& grid = grids[std::size_t(e.grid_index - 1)];
        if (e.last > side_edges(grid, e.side) + 1) {
            note(at + "beyond its side");
            continue;
        }
        for (int32_t t = e.first; t < e.last; ++t) ++covered[4 * std::size_t(e.grid_index - 1) + std::size_t(e.side - 1)][std::size_t(t - 1)];
        const int32_t length = e.last - e.first;
        // The loop or feature a run names is named after its number exactly when it has a name.
        const bool names_loop = e.kind == ConnectivityEntry::on_loop;
        const int32_t part = names_loop ? e.loop : e.feature;
        if (part >= 0 && std::size_t(part) < (names_loop ? domain.loops.size() : domain.features.size())) {
            const bool named = names_loop ? domain.loops[std::size_t(part)].named : domain.features[std::size_t(part)].named;
            const std::string own(named ? (names_loop ? domain.loops[std::size_t(part)].name : domain.features[std::size_t(part)].name)
                                        : std::pmr::string());
            if (e.name != own) note(at + "names its part '" + e.name + "', not '" + own + "'");
            fig.named_runs += !e.name.empty();
        } else if (!e.name.empty()) {
            note(at + "a name without a loop or feature");
        }
        if (e.kind == ConnectivityEntry::to_grid) {
            ++fig.grid_runs;
            fig.feature_runs += e.feature >= 0;
            fig.reversed_runs += e.other_first > e.other_last;
            const Plot3dGrid& other = grids[std::size_t(e.other_grid - 1)];
            const int32_t step = e.other_last > e.other_first ? 1 : -1;
            if (std::abs(e.other_last - e.other_first) != length ||
                std::max(e.other_first, e.other_last) > side_edges(other, e.other_side) + 1) {
                note(at + "the partner run has another length or leaves its side");
                continue;
            }
            for (int32_t t = 0; t <= length; ++t) {
                const int32_t here = e.first + t, there = e.other_first + step * t;
                const Vec2 a = grid.points[side_point(grid.points_i, grid.points_j, e.side, here)];
                const Vec2 b = other.points[side_point(other.points_i, other.points_j, e.other_side, there)];
                if (a.x != b.x || a.y != b.y) {
                    note(at + "point " + std::to_string(here) + " is not the partner's point " + std::to_string(there));
                    break;
                }
                if (side_vertex(m, e.grid_index - 1, e.side, here) != side_vertex(m, e.other_grid - 1, e.other_side, there)) {
                    note(at + "point " + std::to_string(here) + " is another mesh vertex than the partner's");
                    break;
                }
                if (t < length) {
                    const int32_t a_id = side_vertex(m, e.grid_index - 1, e.side, here);
                    const int32_t b_id = side_vertex(m, e.grid_index - 1, e.side, here + 1);
                    const auto f = feature_of.find({std::min(a_id, b_id), std::max(a_id, b_id)});
                    if ((f == feature_of.end() ? -1 : f->second) != e.feature) {
                        note(at + "edge " + std::to_string(here) + " is on feature " +
                             std::to_string(f == feature_of.end() ? -1 : f->second) + ", the run says " + std::to_string(e.feature));
                        break;
                    }
                }
                if (e.feature >= 0) {
                    const int32_t v = side_vertex(m, e.grid_index - 1, e.side, here);
                    if (std::size_t(e.feature) >= domain.features.size() ||
                        polyline_distance(a, domain.features[std::size_t(e.feature)].points, false) > reach(v)) {
                        note(at + "a point off feature " + std::to_string(e.feature));
                        break;
                    }
                }
            }
            grid_entries.insert({e.grid_index, e.side, e.first, e.last, e.other_grid, e.other_side, e.other_first, e.other_last,
                                 e.feature});
        } else {
            const bool loop = e.kind == ConnectivityEntry::on_loop;
            const int32_t curve = loop ? e.loop : e.feature;
            if (loop ? std::size_t(curve) >= domain.loops.size() : std::size_t(curve) >= domain.features.size()) {
                note(at + "no such loop or feature");
                continue;
            }
            (loop ? fig.loop_runs : fig.lone_feature_runs) += 1;
            (loop ? loop_run_edges : lone_feature_edges) += length;
            for (int32_t t = e.first; t <= e.last; ++t) {
                const Vec2 p = grid.points[side_point(grid.points_i, grid.points_j, e.side, t)];
                const double d = loop ? polyline_distance(p, domain.loops[std::size_t(curve)].points, true)
                                      : polyline_distance(p, domain.features[std::size_t(curve)].points, false);
                const int32_t v = side_vertex(m, e.grid_index - 1, e.side, t);
                fig.max_loop_distance = std::max(fig.max_loop_distance, d);
                if (m.vertex_kind[std::size_t(v)] != VertexKind::fixed) fig.max_free_loop_distance = std::max(fig.max_free_loop_distance, d);
                if (d > reach(v)) {
                    note(at + "point " + std::to_string(t) + " is " + std::to_string(d) + " off its curve");
                    break;
                }
            }
        }
    }
    for (std::size_t k = 0; k < covered.size(); ++k)
        for (std::size_t t = 0; t < covered[k].size(); ++t)
            if (covered[k][t] != 1) {
                note("edge " + std::to_string(t + 1) + " of grid " + std::to_string(k / 4 + 1) + " side " + std::to_string(k % 4 + 1) +
                     " is in " + std::to_string(covered[k][t]) + " entries");
                break;
            }
    // Runs are maximal: two runs that meet on a side do not continue one partner the same way.
    for (std::size_t k = 0; k + 1 < entries.size(); ++k) {
        const ConnectivityEntry &a = entries[k], &b = entries[k + 1];
        if (a.grid_index != b.grid_index || a.side != b.side || a.last != b.first || a.kind != b.kind || a.feature != b.feature)
            continue;
        const bool same_partner =
            a.kind == ConnectivityEntry::to_grid
                ? a.other_grid == b.other_grid && a.other_side == b.other_side && a.other_last == b.other_first &&
                      (a.other_last > a.other_first) == (b.other_last > b.other_first)
                : a.loop == b.loop;
        if (same_partner) note("lines " + std::to_string(a.line) + " and " + std::to_string(b.line) + " are one run");
    }
    for (const Key& k : grid_entries) {
        const auto [g, s, i1, i2, g2, s2, k1, k2, f] = k;
        const Key mirror = k1 < k2 ? Key{g2, s2, k1, k2, g, s, i1, i2, f} : Key{g2, s2, k2, k1, g, s, i2, i1, f};
        if (!grid_entries.count(mirror)) note("grid " + std::to_string(g) + " side " + std::to_string(s) + " run " + std::to_string(i1) + " has no mirror");
    }

    // The boundary edges against the mesh itself: loop edges that some quad has, and edges
    // of one quad (on a loop, or on a feature seen from one side).
    std::map<std::pair<int32_t, int32_t>, int32_t> quad_edges;
    for (int32_t q = 0; q < m.quad_count(); ++q)
        for (int32_t k = 0; k < 4; ++k) {
            const int32_t a = m.quads[std::size_t(4 * q + k)], b = m.quads[std::size_t(4 * q + (k + 1) % 4)];
            ++quad_edges[{std::min(a, b), std::max(a, b)}];
        }
    std::set<std::pair<int32_t, int32_t>> on_loops;
    int64_t loop_divisions = 0;
    for (std::size_t e = 0; e < layout.arcs.size(); ++e) {
        if (layout.arcs[e].kind != ArcKind::boundary) continue;
        loop_divisions += mesh_divisions(e);
        for (int32_t k = m.arc_vertex_start[e]; k + 1 < m.arc_vertex_start[e + 1]; ++k) {
            const int32_t a = m.arc_vertices[std::size_t(k)], b = m.arc_vertices[std::size_t(k + 1)];
            if (quad_edges.count({std::min(a, b), std::max(a, b)})) on_loops.insert({std::min(a, b), std::max(a, b)});
        }
    }
    int64_t one_quad_edges = 0;
    for (const auto& [edge, uses] : quad_edges) one_quad_edges += uses == 1;
    fig.loop_edges += loop_run_edges;
    if (loop_run_edges != int64_t(on_loops.size()))
        note(std::to_string(loop_run_edges) + " boundary loop edges, the mesh has " + std::to_string(on_loops.size()) + " on loops");
    if (zero_arcs == 0 && loop_run_edges != loop_divisions)
        note(std::to_string(loop_run_edges) + " boundary loop edges, the loop arcs have " + std::to_string(loop_divisions) + " divisions");
    if (loop_run_edges + lone_feature_edges != one_quad_edges)
        note(std::to_string(loop_run_edges + lone_feature_edges) + " boundary edges, " + std::to_string(one_quad_edges) + " edges of one quad");
    if (zero_arcs == 0 && lone_feature_edges != 0) note("a feature seen from one side without a collapse");
    return out.str();
}

std::string message(const Figures& f) {
    std::ostringstream s;
    s << f.meshes << " meshes, " << f.grids << " grids, " << f.points << " points (" << f.inexact_points
      << " not bit-exact, max relative error " << f.max_relative_error << "), " << f.entries << " entries: " << f.grid_runs
      << " grid-grid (" << f.reversed_runs << " reversed, " << f.feature_runs << " on features), " << f.loop_runs
      << " on loops (" << f.loop_edges << " edges, max distance " << f.max_loop_distance << ", of a vertex not fixed "
      << f.max_free_loop_distance << "), " << f.lone_feature_runs
      << " on one side of a feature; " << f.named_runs << " name their part";
    return s.str();
}

}  // namespace

TEST_CASE("plot3d: the unit square is one grid with four boundary runs, written as the format says") {
    cbtest::DomainSpec spec;
    spec.outer = cbtest::loop_of({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
    spec.size = 0.25;
    cbtest::MeshRun r(cbtest::render_cbg(spec));
    REQUIRE_MESSAGE(r.error.empty(), r.stage << ": " << r.error);
    const QuadMesh& m = *r.quads;
    REQUIRE(m.grids.size() == 1);
    const int32_t ni = m.grids[0].ni, nj = m.grids[0].nj;
    std::pmr::string text;
    crossblock::write_connectivity(r.domain, *r.layout, m, text);
    const std::string i = std::to_string(ni + 1), j = std::to_string(nj + 1);
    CHECK(std::string(text) == "# crossblock block connectivity 1\n1\n"
                               "1 1 1 " + i + " -> boundary loop 0\n1 2 1 " + j + " -> boundary loop 0\n"
                               "1 3 1 " + i + " -> boundary loop 0\n1 4 1 " + j + " -> boundary loop 0\n");
    std::pmr::string grid;
    crossblock::write_plot3d(m, grid);
    CHECK(std::string(grid).rfind("1\n" + i + " " + j + "\n", 0) == 0);
    Figures fig;
    CHECK(file_problems(r.domain, *r.layout, m, fig) == "");
}

TEST_CASE("plot3d: an edge of no other grid and on no loop is an internal error, not a file") {
    cbtest::DomainSpec spec;
    spec.outer = cbtest::loop_of({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}});
    spec.size = 0.25;
    cbtest::MeshRun r(cbtest::render_cbg(spec));
    REQUIRE_MESSAGE(r.error.empty(), r.stage << ": " << r.error);
    QuadMesh broken = *r.quads;
    std::fill(broken.arc_vertex_start.begin(), broken.arc_vertex_start.end(), 0);  // no loop arc has an edge
    std::pmr::string text;
    bool failed = false;
    try {
        crossblock::write_connectivity(r.domain, *r.layout, broken, text);
    } catch (const crossblock::Failure& f) {
        failed = true;
        CHECK(f.status() == crossblock::Status::internal);
        CHECK(std::string(f.message()).find("on no loop") != std::string::npos);
    }
    CHECK(failed);
}

TEST_CASE("plot3d: the known shapes' files read back to their grids and pair coinciding points") {
    Figures fig;
    for (const cbtest::KnownShape& shape : cbtest::known_shapes(0.2)) {
        CAPTURE(shape.name);
        cbtest::MeshRun r(cbtest::render_cbg(shape.spec));
        REQUIRE_MESSAGE(r.error.empty(), r.stage << ": " << r.error);
        const int64_t runs_before = fig.grid_runs;
        CHECK(file_problems(r.domain, *r.layout, *r.quads, fig) == "");
        // More than one grid: some side is shared, so some run names another grid.
        if (r.quads->grids.size() > 1) CHECK(fig.grid_runs > runs_before);
    }
    CHECK(fig.meshes == 4);
    MESSAGE("known shapes: " << message(fig));
}

TEST_CASE("plot3d: a hand-made transition block's six grids are connected to each other") {
    Figures fig;
    for (const std::vector<int32_t>& sides : std::vector<std::vector<int32_t>>{{4, 3, 3, 2}, {2, 4, 3, 3}, {9, 3, 8, 4}}) {
        CAPTURE(sides[0]);
        CAPTURE(sides[1]);
        cbtest::DomainSpec spec;
        spec.outer = cbtest::loop_of({{0, 0}, {2, 0}, {2, 1}, {0, 1}});
        spec.size = 0.25;
        cbtest::DivisionsRun r(cbtest::render_cbg(spec));
        REQUIRE_MESSAGE(r.error.empty(), r.stage << ": " << r.error);
        const Layout& l = *r.layout;
        REQUIRE(l.blocks.size() == 1);
        Divisions& d = *r.divisions;
        const crossblock::LayoutBlock& b = l.blocks[0];
        for (int32_t s = 0; s < 4; ++s) {
            REQUIRE(b.side_start[s + 1] - b.side_start[s] == 1);
            d.n[std::size_t(l.block_arcs[std::size_t(b.first + b.side_start[s])] >> 1)] = sides[std::size_t(s)];
        }
        d.transition.assign(1, 1);
        d.transition_blocks.assign(1, 0);
        const QuadMesh m = crossblock::compute_quad_mesh(l, d, *r.metric, crossblock::MeshOptions{}, &r.arena);
        REQUIRE(m.grids.size() == 6);
        const int64_t runs_before = fig.grid_runs;
        CHECK(file_problems(r.domain, l, m, fig) == "");
        // Six patches round two interior vertices: every patch meets at least two others.
        CHECK(fig.grid_runs - runs_before >= 12);
    }
    MESSAGE("transition blocks: " << message(fig));
}

TEST_CASE("plot3d: 120 seeded random domains' files read back to their grids and pair coinciding points") {
    cbtest::Rng rng(31337);
    Figures fig;
    int32_t runs = 0, failed = 0, invalid = 0, collapsed = 0;
    std::string failures, problems;
    for (int k = 0; k < 120; ++k) {
        const uint64_t seed = rng.next();
        cbtest::Rng local(seed);
        cbtest::MeshRun r(cbtest::render_cbg(cbtest::random_pipeline_domain(local)));
        ++runs;
        if (!r.error.empty()) {
            if (++failed <= 4) failures += "seed " + std::to_string(seed) + ", " + r.stage + ": " + r.error + "\n";
            continue;
        }
        collapsed += r.divisions->zero_segments > 0;
        const std::string p = file_problems(r.domain, *r.layout, *r.quads, fig);
        if (!p.empty() && ++invalid <= 4) problems += "seed " + std::to_string(seed) + ": " + p + "\n";
    }
    MESSAGE("random domains: " << runs << " runs, " << failed << " failed before the files, " << collapsed
                               << " with a collapse; " << message(fig) << "\n" << failures);
    CHECK_MESSAGE(invalid == 0, problems);
    // The mesh contract (design §10) refuses some meshes of this family; tests/test_quad_mesh.cpp
    // counts and bounds those. The files need enough meshes that pass: 80%.
    CHECK_MESSAGE(failed * 100 <= runs * 20, failures);
    CHECK(fig.meshes == runs - failed);
    CHECK(fig.grid_runs > 0);
    CHECK(fig.loop_runs > 0);
}

namespace {

// The unnamed domain's connectivity with each loop and feature number followed by the part's
// name, as docs/connectivity.md says a named domain's reads.
std::string with_names_after_numbers(const std::string& text, const Domain& named) {
    std::istringstream in(text);
    std::string line, out;
    while (std::getline(in, line)) {
        std::vector<std::string> t;
        std::istringstream words(line);
        for (std::string w; words >> w;) t.push_back(w);
        if (t.size() == 8 && t[5] == "boundary")
            line += " " + std::string(t[6] == "loop" ? named.loops[std::stoul(t[7])].name : named.features[std::stoul(t[7])].name);
        else if (t.size() == 12 && t[10] == "feature")
            line += " " + std::string(named.features[std::stoul(t[11])].name);
        out += line + "\n";
    }
    return out;
}

}  // namespace

TEST_CASE("plot3d: a run on a named loop or feature names it, and the file is otherwise the unnamed one") {
    std::vector<std::string> texts;
    for (const cbtest::KnownShape& shape : cbtest::known_shapes(0.2)) texts.push_back(cbtest::render_cbg(shape.spec));
    cbtest::Rng rng(4242);
    for (int k = 0; k < 16; ++k) {
        cbtest::Rng local(rng.next());
        texts.push_back(cbtest::render_cbg(cbtest::random_pipeline_domain(local)));
    }
    Figures fig;
    int32_t compared = 0;
    for (const std::string& text : texts) {
        cbtest::MeshRun plain(text), named(cbtest::with_part_names(text));
        REQUIRE(plain.error == named.error);
        if (!plain.quads) continue;
        std::pmr::string a, b;
        crossblock::write_connectivity(plain.domain, *plain.layout, *plain.quads, a);
        crossblock::write_connectivity(named.domain, *named.layout, *named.quads, b);
        CHECK(std::string(b) == with_names_after_numbers(std::string(a), named.domain));
        CHECK(file_problems(named.domain, *named.layout, *named.quads, fig) == "");
        ++compared;
    }
    CHECK(compared >= 14);
    CHECK(fig.named_runs == fig.loop_runs + fig.lone_feature_runs + fig.feature_runs);
    CHECK(fig.feature_runs > 0);
    MESSAGE("named domains: " << message(fig));
}
