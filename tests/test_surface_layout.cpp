// Separatrices and blocks on curved triangulated surfaces (issue 19, design §9): traces walked in
// unfolded triangles, their points on the surface; the blocks the layout stage cuts, counted on
// analytic families at two resolutions, moved and scaled; the divisions' targets along the
// arcs in space; the C API up to divisions, and the mesh stage refused.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory_resource>
#include <string>
#include <vector>

#include "core/constants.hpp"
#include "core/failure.hpp"
#include "crossblock.h"
#include "divide/divisions.hpp"
#include "field/cross_field.hpp"
#include "geometry/metric.hpp"
#include "geometry/surface.hpp"
#include "layout/layout_stage.hpp"
#include "layout/trace_chart.hpp"
#include "layout/trace_walk.hpp"
#include "mesh/surface_trimesh.hpp"
#include "surface_capi_run.hpp"
#include "surface_runs.hpp"
#include "surface_soups.hpp"

using namespace crossblock;
using cbtest::Motion;
using cbtest::SurfaceLayout;

namespace {

struct Family {
    std::string name;
    std::function<analytic::Surface(int)> make;  // at a resolution n
    int fewest, most;                            // the blocks the issue asks for
};

std::vector<Family> families() {
    using analytic::kPi;
    return {
        {"sphere_octant", [](int n) { return analytic::sphere_octant(n); }, 3, 3},
        {"spherical_triangle_120", [](int n) {
             return analytic::spherical_triangle("spherical_triangle_120", {1, 0, 0}, {-0.5, std::sqrt(3.0) / 2, 0},
                                                 {0, 0, 1}, n);
         }, 3, 3},
        {"hemisphere", [](int n) { return analytic::hemisphere(n / 2); }, 5, 5},
        {"lune_90", [](int n) { return analytic::lune(kPi / 2, 2 * n, n); }, 1, 4},
        {"quarter_cylinder", [](int n) { return analytic::quarter_cylinder(2, n, n); }, 1, 1},
        {"saddle", [](int n) { return analytic::saddle(n); }, 1, 1},
        {"torus_outside", [](int n) {
             return analytic::torus_patch("torus_outside", -kPi / 3, kPi / 3, 2, 0.75, n, n);
         }, 1, 1},
        {"torus_inside", [](int n) {
             return analytic::torus_patch("torus_inside", 2 * kPi / 3, 4 * kPi / 3, 2, 0.75, n, n);
         }, 1, 1},
        // Features: the cube cut open along its edges, six squares of four right corners.
        {"cube", [](int n) { return analytic::cube(n / 4); }, 6, 6},
    };
}

double distance(const Vec3& a, const Vec3& b) { return std::hypot(a.x - b.x, a.y - b.y, a.z - b.z); }

}  // namespace

TEST_CASE("surface layout: the blocks the field's singularities and corners cut, at two resolutions, moved and scaled") {
    // At hemisphere(4) and hemisphere(7) the field's four singular points sit off their
    // symmetric places in the unmoved copy and two of its separatrices pass each other (T-
    // junctions, 7 blocks): the resolutions here are the ones that resolve the hemisphere.
    for (const Family& family : families())
        for (int n : {20, 32})
            for (const Motion& motion : cbtest::motions()) {
                CAPTURE(family.name);
                CAPTURE(n);
                CAPTURE(motion.scale);
                SurfaceLayout run(family.make(n), motion);
                const Layout& l = run.layout;
                CHECK(l.blocks_valid);
                CHECK(l.on_surface());
                CHECK(int32_t(l.blocks.size()) >= family.fewest);
                CHECK(int32_t(l.blocks.size()) <= family.most);
                CHECK(l.separatrices.spirals_cut == 0);
                // Every block four distinct corners, each where the field turns a quarter.
                for (const LayoutBlock& b : l.blocks) {
                    for (int s = 0; s < 4; ++s) {
                        CHECK(b.corners[s] >= 0);
                        for (int t = 0; t < s; ++t) CHECK(b.corners[s] != b.corners[t]);
                        const int32_t h = l.block_arcs[std::size_t(b.first + b.side_start[s])];
                        CHECK(l.sector_quarters[std::size_t(h)] == 1);
                    }
                    CHECK(b.area > 0);
                }
                // Every arc counted in both directions by the blocks, or once beside a loop.
                std::vector<int> uses(l.arcs.size(), 0);
                for (int32_t h : l.block_arcs) ++uses[std::size_t(h / 2)];
                for (std::size_t a = 0; a < l.arcs.size(); ++a)
                    CHECK(uses[a] == (l.arcs[a].kind == ArcKind::boundary ? 1 : 2));
                CHECK(l.space_points.size() == l.points.size());
                CHECK(l.point_normals.size() == l.points.size());
            }
}

TEST_CASE("surface layout: separatrices are walked on the surface, in space, and end where a layout needs them") {
    for (const char* name : {"sphere_octant", "hemisphere"})
        for (int n : {20, 32})
            for (const Motion& motion : cbtest::motions()) {
                CAPTURE(name);
                CAPTURE(n);
                const analytic::Surface s =
                    std::string(name) == "hemisphere" ? analytic::hemisphere(n / 2) : analytic::sphere_octant(n);
                SurfaceLayout run(s, motion);
                const Vec3 centre = motion.apply({0, 0, 0});
                // Each point lies on a triangle of the unit sphere: within its chord's sag inside it.
                const double sag = 0.01;
                int32_t lines = 0;
                for (const Separatrix& line : run.layout.separatrices.lines) {
                    CHECK(line.points.empty());  // the plane's points: none on a surface
                    REQUIRE_FALSE(line.space_points.empty());
                    if (line.end == SeparatrixEnd::withdrawn) continue;
                    ++lines;
                    CHECK(line.end != SeparatrixEnd::length_limit);
                    for (const Vec3& p : line.space_points) {
                        const double r = distance(p, centre) / motion.scale;
                        CHECK(r <= 1 + 1e-9);
                        CHECK(r >= 1 - sag);
                    }
                    // The path's length is the sum of its steps in space.
                    double length = 0;
                    for (std::size_t i = 1; i < line.space_points.size(); ++i)
                        length += distance(line.space_points[i], line.space_points[i - 1]);
                    CHECK(line.length == doctest::Approx(length).epsilon(1e-9));
                }
                CHECK(lines >= 3);
            }
}

TEST_CASE("surface layout: the sphere octant's three separatrices land at the middles of its three sides") {
    // By the octant's symmetry the field's lines from its centre run along the great circles
    // through the middle of each side: a trace that turned its heading wrongly between charts
    // lands elsewhere.
    const double c = 1 / std::sqrt(2.0);
    const analytic::Point middles[3] = {{c, c, 0}, {0, c, c}, {c, 0, c}};
    for (int n : {20, 32})
        for (const Motion& motion : cbtest::motions()) {
            CAPTURE(n);
            SurfaceLayout run(analytic::sphere_octant(n), motion);
            const auto& lines = run.layout.separatrices.lines;
            REQUIRE(lines.size() == 3);
            bool landed[3] = {false, false, false};
            for (const Separatrix& line : lines) {
                CHECK(line.end == SeparatrixEnd::boundary);
                const Vec3 end = line.space_points.back();
                for (int k = 0; k < 3; ++k)
                    if (distance(end, motion.apply(middles[k])) / motion.scale < 0.05) landed[k] = true;
            }
            for (int k = 0; k < 3; ++k) CHECK(landed[k]);
        }
}

TEST_CASE("surface layout: a walk unfolds the triangles it crosses: round a cylinder at one height") {
    // A quarter cylinder is flat: unfolded, a straight walk across the generators is a circle
    // round the axis, at the height it started, and as long as the arc it spans.
    for (const Motion& motion : cbtest::motions()) {
        std::pmr::monotonic_buffer_resource memory;
        Domain domain{&memory};
        TriangleSoup soup(&memory);
        cbtest::fill_soup(soup, analytic::quarter_cylinder(2, 12, 8), motion, "cylinder.obj");
        make_surface_domain(domain, soup, SurfaceOptions{}, &memory);
        const TriMesh mesh = surface_trimesh(*domain.surface, &memory);
        Metric metric(domain, 0);
        const CrossField field = compute_cross_field(domain, mesh, metric, FieldOptions{}, &memory);
        // The cylinder's axis and a start: the mean of a triangle near the middle.
        const Vec3 axis_lo = motion.apply({0, 0, 0}), axis_hi = motion.apply({0, 0, 1});
        const Vec3 axis{axis_hi.x - axis_lo.x, axis_hi.y - axis_lo.y, axis_hi.z - axis_lo.z};
        auto height = [&](const Vec3& p) {
            return ((p.x - axis_lo.x) * axis.x + (p.y - axis_lo.y) * axis.y + (p.z - axis_lo.z) * axis.z) /
                   (motion.scale * motion.scale);
        };
        // The triangle nearest the middle of the patch.
        const Vec3 middle = motion.apply({std::cos(analytic::kPi / 4), std::sin(analytic::kPi / 4), 1});
        int32_t start = -1;
        double nearest = HUGE_VAL;
        for (int32_t t = 0; t < mesh.triangle_count(); ++t) {
            Vec3 c{};
            for (int i = 0; i < 3; ++i) {
                const Vec3& q = mesh.positions[std::size_t(mesh.triangles[std::size_t(3 * t + i)])];
                c = Vec3{c.x + q.x / 3, c.y + q.y / 3, c.z + q.z / 3};
            }
            if (distance(c, middle) < nearest) nearest = distance(c, middle), start = t;
        }
        REQUIRE(start >= 0);
        const PlacedTriangle chart = own_chart(mesh, start);
        const Vec2 p = (1.0 / 3) * (chart.p[0] + chart.p[1] + chart.p[2]);
        const Vec3 from = chart_to_space(mesh, chart, p);
        // The chart direction across the generators: perpendicular to the axis in the chart.
        const Vec2 up = space_to_chart(mesh, chart, Vec3{from.x + axis.x * 1e-3, from.y + axis.y * 1e-3, from.z + axis.z * 1e-3}) - p;
        const Vec2 across{up.y, -up.x};
        const double across_length = std::sqrt(dot(across, across));
        for (double sign : {1.0, -1.0}) {
            const Vec2 q = p + (sign * 0.6 * motion.scale / across_length) * across;
            const SegmentWalk w = walk_in_chart(mesh, field.edges, &field, chart, p, q, nullptr);
            REQUIRE_FALSE(w.hit_cut);
            const Vec3 to = chart_to_space(mesh, w.placed, w.end);
            CHECK(w.placed.triangle != start);
            CHECK(height(to) == doctest::Approx(height(from)).epsilon(1e-9));
            // On the surface: as far from the axis as a point of its triangles can be.
            const double r = std::sqrt(std::pow(distance(to, axis_lo), 2) - std::pow(height(to) * motion.scale, 2)) /
                             motion.scale;
            CHECK(r <= 1 + 1e-9);
            CHECK(r >= std::cos(analytic::kPi / 24) - 1e-9);
        }
    }
}

TEST_CASE("surface layout: a walk aimed through a vertex goes on there, straight, on the surface") {
    // From each triangle's centroid through its corners: the walk meets the vertex exactly,
    // takes the wedge that holds its heading in the vertex chart, and goes on. A geodesic of
    // length L on the unit sphere has the chord 2 sin(L / 2); a walk bent at the vertex, or
    // stopped there, ends nearer its start.
    for (const Motion& motion : cbtest::motions()) {
        std::pmr::monotonic_buffer_resource memory;
        Domain domain{&memory};
        TriangleSoup soup(&memory);
        cbtest::fill_soup(soup, analytic::hemisphere(12), motion, "hemisphere.obj");
        make_surface_domain(domain, soup, SurfaceOptions{}, &memory);
        const TriMesh mesh = surface_trimesh(*domain.surface, &memory);
        Metric metric(domain, 0);
        const CrossField field = compute_cross_field(domain, mesh, metric, FieldOptions{}, &memory);
        const Vec3 centre = motion.apply({0, 0, 0});
        int32_t walks = 0;
        for (int32_t t = 0; t < mesh.triangle_count(); ++t) {
            const PlacedTriangle chart = own_chart(mesh, t);
            const Vec2 p = (1.0 / 3) * (chart.p[0] + chart.p[1] + chart.p[2]);
            const Vec3 from = chart_to_space(mesh, chart, p);
            for (int32_t i = 0; i < 3; ++i) {
                const int32_t v = mesh.triangles[std::size_t(3 * t + i)];
                if (mesh.vertex_flags[std::size_t(v)] & kVertexLoop) continue;
                const Vec2 q = p + 3.0 * (chart.p[i] - p);
                const double length = 3 * std::sqrt(dot(chart.p[i] - p, chart.p[i] - p)) / motion.scale;
                std::pmr::vector<int32_t> passed(&memory);
                const SegmentWalk w = walk_in_chart(mesh, field.edges, &field, chart, p, q, &passed);
                if (w.hit_cut) continue;  // ran to the rim
                const Vec3 to = chart_to_space(mesh, w.placed, w.end);
                const double chord = distance(to, from) / motion.scale;
                CHECK(chord > 0.98 * 2 * std::sin(length / 2));
                CHECK(distance(to, centre) / motion.scale == doctest::Approx(1).epsilon(0.01));
                // Every triangle round the vertex was passed.
                const MeshEdges& e = field.edges;
                for (int32_t k = e.vertex_triangle_start[std::size_t(v)]; k < e.vertex_triangle_start[std::size_t(v) + 1]; ++k)
                    CHECK(std::find(passed.begin(), passed.end(), e.vertex_triangles[std::size_t(k)]) != passed.end());
                ++walks;
            }
        }
        CHECK(walks > 100);
    }
}

TEST_CASE("surface layout: unfolding keeps every length of the triangle it lays out") {
    const analytic::Surface s = analytic::hemisphere(6);
    std::pmr::monotonic_buffer_resource memory;
    Domain domain{&memory};
    TriangleSoup soup(&memory);
    cbtest::fill_soup(soup, s, cbtest::motions()[2], "hemisphere.obj");
    make_surface_domain(domain, soup, SurfaceOptions{}, &memory);
    const TriMesh mesh = surface_trimesh(*domain.surface, &memory);
    for (int32_t t = 0; t < mesh.triangle_count(); ++t) {
        const PlacedTriangle own = own_chart(mesh, t);
        for (int32_t i = 0; i < 3; ++i) {
            const int32_t u = mesh.neighbours[std::size_t(3 * t + i)];
            if (u < 0) continue;
            const PlacedTriangle next = unfold_across(mesh, own, u);
            for (int32_t a = 0; a < 3; ++a) {
                const Vec2 d = next.p[(a + 1) % 3] - next.p[a];
                const double chart_length = std::sqrt(dot(d, d));
                const double space_length = distance(mesh.positions[std::size_t(mesh.triangles[std::size_t(3 * u + a)])],
                                                     mesh.positions[std::size_t(mesh.triangles[std::size_t(3 * u + (a + 1) % 3)])]);
                CHECK(chart_length == doctest::Approx(space_length).epsilon(1e-12));
            }
            // Laid across the edge, not folded back over t: counter-clockwise in the chart.
            CHECK(cross(next.p[1] - next.p[0], next.p[2] - next.p[0]) > 0);
            // A point of the chart goes to space and back.
            const Vec2 x = (1.0 / 3) * (next.p[0] + next.p[1] + next.p[2]);
            const Vec2 back = space_to_chart(mesh, next, chart_to_space(mesh, next, x));
            CHECK(std::hypot(back.x - x.x, back.y - x.y) < 1e-9 * 250);
        }
    }
}

TEST_CASE("surface layout: an open tube, with no corner and no separatrix, is refused as not implemented (its seam)") {
    for (int n : {16, 24}) {
        Status status = Status::ok;
        std::string message;
        try {
            SurfaceLayout run(analytic::open_tube(2, 2 * n, n / 2), Motion{});
        } catch (const Failure& failure) {
            status = failure.status();
            message = failure.message();
        }
        CHECK(status == Status::not_implemented);
        CHECK(message.find("the seam") != std::string::npos);
    }
}

TEST_CASE("surface layout: the divisions' targets are lengths along the arcs in space over the size") {
    // The quarter cylinder of radius 1 and height 2: one block, its sides two generators of
    // length 2 and two quarter circles of length pi / 2 (their chords a little shorter).
    for (const Motion& motion : cbtest::motions()) {
        SurfaceLayout run(analytic::quarter_cylinder(2, 24, 12), motion);
        REQUIRE(run.layout.blocks.size() == 1);
        const Metric& metric = *run.metric;
        const double size = metric.uniform_size();
        REQUIRE(size > 0);
        int straight = 0, round = 0;
        for (int32_t a = 0; a < int32_t(run.layout.arcs.size()); ++a) {
            const double length = arc_target(run.layout, a, metric) * size / motion.scale;
            if (std::fabs(length - 2) < 1e-9) ++straight;
            if (std::fabs(length - analytic::kPi / 2) < 2e-3) ++round;
        }
        CHECK(straight == 2);
        CHECK(round == 2);
        const Divisions d = compute_divisions(run.layout, metric, DivisionOptions{}, &run.memory);
        CHECK(d.status == DivisionStatus::optimal);
    }
}

TEST_CASE("surface layout: through the C API to the divisions stage; nodes in space; the mesh stage refused") {
    cbtest::SurfaceCapiRun run(analytic::hemisphere(12), CB_STAGE_DIVISIONS);
    cb_result* r = run.result;
    int32_t nodes = 0, arcs = 0, blocks = 0;
    REQUIRE(cb_result_layout_counts(r, &nodes, &arcs, &blocks, nullptr, nullptr) == CB_OK);
    CHECK(blocks == 5);
    // The nodes on the unit hemisphere, z >= 0, in space.
    for (int32_t i = 0; i < nodes; ++i) {
        double x = 0, y = 0, z = -1;
        REQUIRE(cb_result_layout_node(r, i, nullptr, &x, &y, &z, nullptr) == CB_OK);
        CHECK(z >= -1e-12);
        CHECK(std::sqrt(x * x + y * y + z * z) == doctest::Approx(1).epsilon(0.01));
    }
    int32_t n_points = 0, kind = -1;
    CHECK(cb_result_layout_arc(r, 0, &kind, nullptr, nullptr, nullptr, nullptr, &n_points) == CB_OK);
    CHECK(n_points >= 2);
    const double* points = nullptr;
    CHECK(cb_result_layout_arc(r, 0, nullptr, nullptr, nullptr, nullptr, &points, nullptr) == CB_ERR_NOT_IMPLEMENTED);
    const char* json = nullptr;
    REQUIRE(cb_result_report(r, &json, nullptr) == CB_OK);
    const std::string report(json);
    CHECK(report.find("\"blocks_valid\": true") != std::string::npos);
    CHECK(report.find("\"divisions\": {") != std::string::npos);
    run.check_mesh_refused();
}
