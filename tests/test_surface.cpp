// Cleaning and topology of triangulated surfaces (issue 17, design §9): on analytic surfaces
// moved and scaled, the Euler characteristic, loops, corners (Eq. 10) and Gauss-Bonnet; welding,
// orientation, features; and every refusal with the place it names.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <memory_resource>
#include <set>
#include <string>
#include <vector>

#include "core/constants.hpp"
#include "core/failure.hpp"
#include "counting_resource.hpp"
#include "geometry/surface.hpp"
#include "geometry/surface_steps.hpp"
#include "surface_soups.hpp"

using namespace crossblock;
using cbtest::Motion;

namespace {

struct Built {
    std::pmr::monotonic_buffer_resource memory;
    TriangleSoup soup{&memory};
    Surface surface{&memory};
};

// What build_surface refused with: its status and message ("" when it did not).
struct Refusal {
    Status status = Status::ok;
    std::string message;
    SourceLocation where;
};

Refusal refusal(const TriangleSoup& soup, const SurfaceOptions& options = {}) {
    std::pmr::monotonic_buffer_resource memory;
    Surface s(&memory);
    try {
        build_surface(s, soup, options, &memory);
    } catch (const Failure& f) {
        return {f.status(), f.message(), f.where()};
    }
    return {};
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// Every shared edge is run one way by one face and the other way by the other; free edges
// are exactly those with no neighbour.
void check_consistent(const Surface& s) {
    const int32_t nt = s.triangle_count();
    for (int32_t t = 0; t < nt; ++t)
        for (int32_t k = 0; k < 3; ++k) {
            int32_t a = s.triangles[std::size_t(3 * t + (k + 1) % 3)], b = s.triangles[std::size_t(3 * t + (k + 2) % 3)];
            int32_t u = s.neighbours[std::size_t(3 * t + k)];
            if (u < 0) continue;
            bool reversed = false;
            for (int32_t j = 0; j < 3; ++j)
                reversed = reversed || (s.triangles[std::size_t(3 * u + (j + 1) % 3)] == b &&
                                        s.triangles[std::size_t(3 * u + (j + 2) % 3)] == a);
            REQUIRE(reversed);
        }
}

// Each loop edge a -> b is a free edge some face runs a -> b: the surface is on its left.
void check_loops(const Surface& s) {
    std::set<std::pair<int32_t, int32_t>> free_edges;
    for (std::size_t e = 0; e < s.neighbours.size(); ++e)
        if (s.neighbours[e] < 0) {
            std::size_t t = e / 3, k = e % 3;
            free_edges.insert({s.triangles[3 * t + (k + 1) % 3], s.triangles[3 * t + (k + 2) % 3]});
        }
    std::size_t on_loops = 0;
    for (const SurfaceLoop& l : s.loops) {
        REQUIRE(l.vertices.size() >= 3);
        on_loops += l.vertices.size();
        for (std::size_t i = 0; i < l.vertices.size(); ++i)
            CHECK(free_edges.count({l.vertices[i], l.vertices[(i + 1) % l.vertices.size()]}) == 1);
    }
    CHECK(on_loops == free_edges.size());
}

double gauss_bonnet_tolerance(const Surface& s) { return 1e-9 * 2 * kPi * std::max(1, std::abs(s.euler_characteristic)); }

std::vector<double> sorted_corner_angles(const Surface& s) {
    std::vector<double> a;
    for (const SurfaceCorner& c : s.corners) a.push_back(c.angle);
    std::sort(a.begin(), a.end());
    return a;
}

}  // namespace

TEST_CASE("surface: analytic families keep chi, loops, corners and Gauss-Bonnet, moved and scaled") {
    for (const analytic::Surface& family : analytic::families()) {
        CAPTURE(family.name);
        std::vector<double> expected = family.corner_angles;
        std::sort(expected.begin(), expected.end());
        std::vector<double> first_angles;
        double first_curvature = 0;
        for (const Motion& m : cbtest::motions()) {
            CAPTURE(m.scale);
            Built b;
            cbtest::fill_soup(b.soup, family, m);
            build_surface(b.surface, b.soup, {}, &b.memory);
            const Surface& s = b.surface;
            CHECK(s.components == 1);
            CHECK(s.euler_characteristic == family.euler_characteristic);
            CHECK(int(s.loops.size()) == family.loops);
            CHECK(s.vertex_count() == int32_t(family.points.size()));
            CHECK(s.triangle_count() == int32_t(family.triangles.size()));
            CHECK(s.welded_vertices == 0);
            CHECK(s.flipped_faces == 0);
            check_consistent(s);
            check_loops(s);
            // Gauss-Bonnet: the defects inside and the turning on the loops add up to 2 pi chi.
            CHECK(s.gauss_bonnet_error <= gauss_bonnet_tolerance(s));
            double sum = 0;
            for (double k : s.angle_defect) sum += k;
            CHECK(std::fabs(sum - 2 * kPi * s.euler_characteristic) <= gauss_bonnet_tolerance(s));
            // Corners: as many as the smooth surface has, at about its angles, n_c by Eq. 10.
            std::vector<double> angles = sorted_corner_angles(s);
            REQUIRE(angles.size() == expected.size());
            // (a corner vertex of a coarse grid on a curved surface is off by a few degrees).
            for (std::size_t i = 0; i < angles.size(); ++i) CHECK(std::fabs(angles[i] - expected[i]) < 0.08);
            for (const SurfaceCorner& c : s.corners) {
                CHECK(c.n == std::max<int32_t>(1, int32_t(std::lround(c.angle / (kPi / 2)))));
                CHECK(c.n != 2);
            }
            // Intrinsic: a rigid motion and a scale change nothing but rounding.
            if (first_angles.empty()) {
                first_angles = angles;
                first_curvature = s.total_gaussian_curvature;
            } else {
                for (std::size_t i = 0; i < angles.size(); ++i) CHECK(std::fabs(angles[i] - first_angles[i]) < 1e-9);
                CHECK(std::fabs(s.total_gaussian_curvature - first_curvature) < 1e-9);
            }
        }
    }
}

TEST_CASE("surface: a sphere octant has three corners of 90 degrees with n_c = 1; a hemisphere one loop, no corner") {
    {
        Built b;
        cbtest::fill_soup(b.soup, analytic::sphere_octant());
        build_surface(b.surface, b.soup, {}, &b.memory);
        const Surface& s = b.surface;
        CHECK(s.euler_characteristic == 1);
        REQUIRE(s.loops.size() == 1);
        REQUIRE(s.corners.size() == 3);
        std::set<std::vector<double>> where;
        for (const SurfaceCorner& c : s.corners) {
            CHECK(c.n == 1);
            CHECK(c.angle == doctest::Approx(kPi / 2).epsilon(0.01));
            const Vec3& p = s.points[std::size_t(c.vertex)];
            where.insert({std::round(p.x), std::round(p.y), std::round(p.z)});
            // The fan runs from one loop neighbour to the other.
            CHECK(c.from != c.to);
        }
        CHECK(where == std::set<std::vector<double>>{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
        // The defects and the turning add up to 2 pi (Gauss-Bonnet, chi = 1).
        CHECK(s.total_boundary_turning + s.total_gaussian_curvature == doctest::Approx(2 * kPi).epsilon(1e-12));
        CHECK(s.features.empty());
    }
    {
        Built b;
        cbtest::fill_soup(b.soup, analytic::hemisphere());
        build_surface(b.surface, b.soup, {}, &b.memory);
        CHECK(b.surface.loops.size() == 1);
        CHECK(b.surface.corners.empty());
        CHECK(b.surface.euler_characteristic == 1);
    }
}

TEST_CASE("surface: the interior angle defects approach the smooth curvature as the mesh is refined") {
    // The loops' vertices take the curvature of the half cells beside them into their turning,
    // so the interior sum misses a strip along the boundary: an error of the order of the cell.
    struct Family {
        const char* name;
        analytic::Surface (*make)(int n);
    };
    const Family families[] = {
        {"sphere_octant", [](int n) { return analytic::sphere_octant(n); }},
        {"hemisphere", [](int n) { return analytic::hemisphere(n); }},
        {"lune", [](int n) { return analytic::lune(analytic::kPi / 3, 2 * n, n); }},
        {"torus_outside", [](int n) { return analytic::torus_patch("torus_outside", -analytic::kPi / 3, analytic::kPi / 3, 2, 0.75, n, n); }},
        {"torus_inside", [](int n) { return analytic::torus_patch("torus_inside", 2 * analytic::kPi / 3, 4 * analytic::kPi / 3, 2, 0.75, n, n); }},
        {"ellipsoid_quarter", [](int n) { return analytic::ellipsoid_quarter(2, 1, 0.6, 2 * n, n); }},
    };
    for (const Family& f : families) {
        CAPTURE(std::string(f.name));
        double previous = HUGE_VAL, first = 0;
        for (int n : {8, 16, 32, 64}) {
            CAPTURE(n);
            analytic::Surface family = f.make(n);
            Built b;
            cbtest::fill_soup(b.soup, family);
            build_surface(b.surface, b.soup, {}, &b.memory);
            double error = std::fabs(b.surface.total_gaussian_curvature - family.total_curvature);
            CHECK(error < 0.7 * previous);  // about halves with the cell
            CHECK(b.surface.gauss_bonnet_error <= gauss_bonnet_tolerance(b.surface));
            if (n == 8) first = error;
            previous = error;
        }
        CHECK(previous < first / 6);  // first order: an eighth of the cell, an eighth of the error
    }
}

TEST_CASE("surface: closed surfaces are accepted: a sphere (chi 2), a torus (chi 0)") {
    for (const analytic::Surface& family : {analytic::sphere(), analytic::torus()}) {
        CAPTURE(family.name);
        Built b;
        cbtest::fill_soup(b.soup, family);
        build_surface(b.surface, b.soup, {}, &b.memory);
        CHECK(b.surface.loops.empty());
        CHECK(b.surface.corners.empty());
        CHECK(b.surface.total_boundary_turning == 0);
        CHECK(b.surface.euler_characteristic == family.euler_characteristic);
        CHECK(std::fabs(b.surface.total_gaussian_curvature - 2 * kPi * family.euler_characteristic) < 1e-9);
    }
}

TEST_CASE("surface: a flat quarter cylinder has no curvature inside, an open tube two loops") {
    Built b;
    cbtest::fill_soup(b.soup, analytic::quarter_cylinder());
    build_surface(b.surface, b.soup, {}, &b.memory);
    for (std::size_t v = 0; v < b.surface.points.size(); ++v)
        if (!(b.surface.vertex_flags[v] & kSurfaceBoundary)) CHECK(std::fabs(b.surface.angle_defect[v]) < 1e-12);
    Built t;
    cbtest::fill_soup(t.soup, analytic::open_tube());
    build_surface(t.surface, t.soup, {}, &t.memory);
    REQUIRE(t.surface.loops.size() == 2);
    CHECK(t.surface.loops[0].vertices.size() == 16);
    CHECK(t.surface.loops[1].vertices.size() == 16);
    CHECK(t.surface.euler_characteristic == 0);
}

TEST_CASE("surface: an STL soup (three points per facet) welds into the indexed surface") {
    for (const analytic::Surface& family : {analytic::sphere_octant(), analytic::torus(), analytic::cube()}) {
        CAPTURE(family.name);
        Built indexed, stl;
        cbtest::fill_soup(indexed.soup, family);
        cbtest::fill_soup(stl.soup, family, {}, "surface.stl");
        cbtest::split_like_stl(stl.soup);
        build_surface(indexed.surface, indexed.soup, {}, &indexed.memory);
        build_surface(stl.surface, stl.soup, {}, &stl.memory);
        const Surface &a = indexed.surface, &s = stl.surface;
        CHECK(s.input_points == 3 * a.triangle_count());
        CHECK(s.welded_vertices == 3 * a.triangle_count() - a.vertex_count());
        CHECK(s.vertex_count() == a.vertex_count());
        CHECK(s.euler_characteristic == a.euler_characteristic);
        CHECK(s.loops.size() == a.loops.size());
        CHECK(s.features.size() == a.features.size());
        CHECK(s.corners.size() == a.corners.size());
        CHECK(s.total_gaussian_curvature == doctest::Approx(a.total_gaussian_curvature).epsilon(1e-12));
        // The same faces in the same order, on vertices numbered by first appearance.
        for (int32_t t = 0; t < s.triangle_count(); ++t)
            for (int k = 0; k < 3; ++k) {
                const Vec3 &p = s.points[std::size_t(s.triangles[std::size_t(3 * t + k)])];
                const Vec3 &q = a.points[std::size_t(a.triangles[std::size_t(3 * t + k)])];
                CHECK((p.x == q.x && p.y == q.y && p.z == q.z));
            }
    }
}

TEST_CASE("surface: a tolerance weld closes gaps the exact weld leaves, without chaining") {
    Built b;
    cbtest::fill_soup(b.soup, analytic::sphere_octant(), {}, "gappy.stl");
    cbtest::split_like_stl(b.soup);
    // Each copy of a point moved by up to 1e-9.
    cbtest::Rng rng(17);
    for (Vec3& p : b.soup.points) {
        p.x += rng.uniform(-1e-9, 1e-9);
        p.y += rng.uniform(-1e-9, 1e-9);
    }
    Refusal exact = refusal(b.soup);
    CHECK(exact.status == Status::geometry);
    CHECK(contains(exact.message, "pieces"));
    SurfaceOptions options;
    options.weld_tolerance = 1e-7;
    build_surface(b.surface, b.soup, options, &b.memory);
    CHECK(b.surface.vertex_count() == int32_t(analytic::sphere_octant().points.size()));
    CHECK(b.surface.euler_characteristic == 1);
    CHECK(b.surface.corners.size() == 3);
    // A weld is to the first point of its cluster, so the vertex is that point, unmoved.
    for (std::size_t v = 0; v < b.surface.points.size(); ++v) {
        const Vec3& p = b.surface.points[v];
        const Vec3& q = b.soup.points[std::size_t(b.surface.source_point[v])];
        CHECK((p.x == q.x && p.y == q.y && p.z == q.z));
    }

    // No chains: points 0.6 tolerance apart in a row join the first only when within reach.
    Built row;
    row.soup.name = "row";
    for (int i = 0; i < 4; ++i) row.soup.points.push_back({0.6 * i, 0, 0});
    row.soup.points.push_back({0, 5, 0});
    row.soup.points.push_back({0, 0, 5});
    row.soup.triangles.push_back({0, 4, 5});
    row.soup.triangles.push_back({1, 4, 5});
    row.soup.triangles.push_back({2, 4, 5});
    row.soup.triangles.push_back({3, 4, 5});
    Vector<int32_t> vertex_of_point(&row.memory);
    SurfaceOptions one;
    one.weld_tolerance = 1;
    // Points 0 and 1 are within 1 of point 0, points 2 (1.2 away) and 3 are not, and 3 is 0.6
    // from 2: with chains all four would weld.
    weld_points(row.surface, row.soup, one.weld_tolerance, vertex_of_point, &row.memory);
    CHECK(vertex_of_point[0] == vertex_of_point[1]);
    CHECK(vertex_of_point[2] == vertex_of_point[3]);
    CHECK(vertex_of_point[0] != vertex_of_point[2]);
    CHECK(row.surface.welded_vertices == 2);
}

TEST_CASE("surface: points no face uses are dropped, the others keep their order") {
    Built b;
    cbtest::fill_soup(b.soup, analytic::sphere_octant());
    std::size_t n = b.soup.points.size();
    b.soup.points.push_back({9, 9, 9});
    b.soup.points.insert(b.soup.points.begin(), Vec3{7, 7, 7});
    for (auto& t : b.soup.triangles)
        for (int32_t& v : t) ++v;
    cbtest::number_lines(b.soup);
    build_surface(b.surface, b.soup, {}, &b.memory);
    CHECK(b.surface.unreferenced_points == 2);
    CHECK(b.surface.input_points == int32_t(n + 2));
    CHECK(b.surface.vertex_count() == int32_t(n));
    for (int32_t v = 0; v < b.surface.vertex_count(); ++v) CHECK(b.surface.source_point[std::size_t(v)] == v + 1);
}

TEST_CASE("surface: faces flipped at random are turned to agree with face 0") {
    for (const analytic::Surface& family : {analytic::lune(), analytic::torus(), analytic::open_tube(), analytic::cube()}) {
        for (uint64_t seed = 1; seed <= 5; ++seed) {
            CAPTURE(family.name);
            CAPTURE(seed);
            Built b;
            cbtest::fill_soup(b.soup, family);
            std::vector<uint8_t> flipped = cbtest::flip_some(b.soup, seed);
            build_surface(b.surface, b.soup, {}, &b.memory);
            check_consistent(b.surface);
            // Face 0 keeps what it was given; each other face is turned iff it differs from face 0.
            int32_t differ = 0;
            for (uint8_t f : flipped) differ += f != flipped[0];
            CHECK(b.surface.flipped_faces == differ);
            for (int k = 0; k < 3; ++k)
                CHECK(b.surface.source_point[std::size_t(b.surface.triangles[std::size_t(k)])] ==
                      b.soup.triangles[0][std::size_t(k)]);
            CHECK(b.surface.gauss_bonnet_error <= gauss_bonnet_tolerance(b.surface));
            CHECK(int(b.surface.corners.size()) == int(family.corner_angles.size()));
        }
    }
}

TEST_CASE("surface: a cube's 12 sharp edges are features; its 8 vertices 24 corners of 90 degrees") {
    const int k = 3;
    Built b;
    cbtest::fill_soup(b.soup, analytic::cube(k));
    build_surface(b.surface, b.soup, {}, &b.memory);
    const Surface& s = b.surface;
    CHECK(s.sharp_edges == 12 * k);
    REQUIRE(s.features.size() == 12);
    for (const SurfaceFeature& f : s.features) {
        CHECK(f.vertices.size() == std::size_t(k + 1));
        CHECK(!f.closed);
        CHECK(f.line == -1);
    }
    REQUIRE(s.corners.size() == 24);
    std::set<int32_t> vertices;
    for (const SurfaceCorner& c : s.corners) {
        vertices.insert(c.vertex);
        CHECK(c.n == 1);
        CHECK(c.angle == doctest::Approx(kPi / 2).epsilon(1e-12));
    }
    CHECK(vertices.size() == 8);
    // Each feature edge is tagged on both faces with its feature.
    int32_t tagged = 0;
    for (int32_t tag : s.edge_tags) tagged += tag <= -2;
    CHECK(tagged == 2 * 12 * k);
    CHECK(s.euler_characteristic == 2);
    CHECK(s.total_gaussian_curvature == doctest::Approx(4 * kPi).epsilon(1e-12));

    // feature_angle 0 turns them off, and so does one above 90 degrees.
    for (double angle : {0.0, 95.0}) {
        CAPTURE(angle);
        Built off;
        cbtest::fill_soup(off.soup, analytic::cube(k));
        SurfaceOptions o;
        o.feature_angle_deg = angle;
        build_surface(off.surface, off.soup, o, &off.memory);
        CHECK(off.surface.features.empty());
        CHECK(off.surface.corners.empty());
        CHECK(off.surface.sharp_edges == 0);
    }
}

namespace {

// The quarter cylinder's grid point (i, j): column i of 11 round, row j of 11 up.
int32_t grid_point(int i, int j) { return i * 11 + j; }

}  // namespace

TEST_CASE("surface: lines of the file are features; their ends split the fans round them") {
    SUBCASE("a line across the surface, from loop to loop, splits two boundary fans into right angles") {
        Built b;
        cbtest::fill_soup(b.soup, analytic::quarter_cylinder());
        std::vector<int32_t> line;
        for (int j = 0; j <= 10; ++j) line.push_back(grid_point(5, j));
        cbtest::add_line(b.soup, line, 500);
        build_surface(b.surface, b.soup, {}, &b.memory);
        REQUIRE(b.surface.features.size() == 1);
        CHECK(b.surface.features[0].line == 0);
        CHECK(b.surface.features[0].vertices.size() == 11);
        // The four corners of the patch and two at each end of the line.
        CHECK(b.surface.corners.size() == 8);
        for (const SurfaceCorner& c : b.surface.corners) CHECK(c.n == 1);
        CHECK(b.surface.gauss_bonnet_error <= gauss_bonnet_tolerance(b.surface));
    }
    SUBCASE("a line ending inside: its free end is one fan of the whole turn, n_c = 4") {
        Built b;
        cbtest::fill_soup(b.soup, analytic::quarter_cylinder());
        cbtest::add_line(b.soup, {grid_point(5, 3), grid_point(5, 4), grid_point(5, 5), grid_point(6, 5)}, 500);
        build_surface(b.surface, b.soup, {}, &b.memory);
        REQUIRE(b.surface.features.size() == 1);
        int32_t free_ends = 0, bends = 0;
        for (const SurfaceCorner& c : b.surface.corners) {
            if (c.n == 4) {
                ++free_ends;
                CHECK(c.angle == doctest::Approx(2 * kPi).epsilon(1e-12));  // flat: no defect
                CHECK(c.from == c.to);
            }
            bends += c.vertex == grid_point(5, 5);
        }
        CHECK(free_ends == 2);
        CHECK(bends == 2);  // the right-angle bend: 90 and 270 degrees, n_c 1 and 3
        CHECK(b.surface.corners.size() == 4 + 2 + 2);
    }
    SUBCASE("two lines end to end are two features; one round the tube is closed") {
        Built b;
        cbtest::fill_soup(b.soup, analytic::open_tube());
        // The tube's grid: 16 columns round, 7 points up each.
        std::vector<int32_t> first, second;
        for (int i = 0; i <= 8; ++i) first.push_back(i * 7 + 3);
        for (int i = 8; i <= 16; ++i) second.push_back((i % 16) * 7 + 3);
        cbtest::add_line(b.soup, first, 600);
        cbtest::add_line(b.soup, second, 601);
        build_surface(b.surface, b.soup, {}, &b.memory);
        REQUIRE(b.surface.features.size() == 2);
        CHECK(b.surface.features[0].line != b.surface.features[1].line);
        CHECK(b.surface.corners.empty());  // straight through: two fans of 180 degrees each side

        Built c;
        cbtest::fill_soup(c.soup, analytic::open_tube());
        std::vector<int32_t> round;
        for (int i = 0; i <= 16; ++i) round.push_back((i % 16) * 7 + 3);
        cbtest::add_line(c.soup, round, 600);
        build_surface(c.surface, c.soup, {}, &c.memory);
        REQUIRE(c.surface.features.size() == 1);
        CHECK(c.surface.features[0].closed);
        CHECK(c.surface.features[0].vertices.size() == 16);
        CHECK(c.surface.features[0].vertices[0] == 3);  // from its lowest vertex
    }
    SUBCASE("a line along a loop adds nothing") {
        Built b;
        cbtest::fill_soup(b.soup, analytic::quarter_cylinder());
        cbtest::add_line(b.soup, {grid_point(0, 0), grid_point(1, 0), grid_point(2, 0)}, 500);
        build_surface(b.surface, b.soup, {}, &b.memory);
        CHECK(b.surface.features.empty());
        CHECK(b.surface.corners.size() == 4);
    }
}

TEST_CASE("surface: every refusal names the element and where it is") {
    auto quarter = [](Built& b) { cbtest::fill_soup(b.soup, analytic::quarter_cylinder(), {}, "wing.obj"); };
    const int32_t points = int32_t(analytic::quarter_cylinder().points.size());
    auto face_line = [&](int32_t t) { return points + 1 + t; };  // number_lines: faces after points

    SUBCASE("no triangles") {
        Built b;
        b.soup.name = "empty.obj";
        Refusal r = refusal(b.soup);
        CHECK(r.status == Status::geometry);
        CHECK(contains(r.message, "empty.obj: error: no triangles"));
    }
    SUBCASE("a face that uses a point twice") {
        Built b;
        quarter(b);
        b.soup.triangles[7] = {3, 3, 4};
        Refusal r = refusal(b.soup);
        CHECK(r.status == Status::geometry);
        CHECK(contains(r.message, "wing.obj:" + std::to_string(face_line(7)) + ":1: error: "));
        CHECK(contains(r.message, "uses point 3 twice"));
        CHECK(r.where.line == face_line(7));
    }
    SUBCASE("a face whose corners weld into one") {
        Built b;
        quarter(b);
        b.soup.points.push_back(b.soup.points[3]);
        b.soup.point_where.push_back({999, 1, -1});
        b.soup.triangles[7] = {3, int32_t(b.soup.points.size()) - 1, 4};
        Refusal r = refusal(b.soup);
        CHECK(contains(r.message, "weld into one point"));
        CHECK(r.where.line == face_line(7));
    }
    SUBCASE("a face of zero area") {
        Built b;
        quarter(b);
        b.soup.points.push_back({0.5, 0.5, 0.5});
        b.soup.points.push_back({1, 1, 1});
        b.soup.points.push_back({2, 2, 2});
        int32_t n = int32_t(b.soup.points.size());
        b.soup.triangles.push_back({n - 3, n - 2, n - 1});
        cbtest::number_lines(b.soup);
        Refusal r = refusal(b.soup);
        CHECK(contains(r.message, "zero area"));
        CHECK(r.where.line == n + int32_t(b.soup.triangles.size()));
    }
    SUBCASE("three faces on one edge") {
        Built b;
        quarter(b);
        b.soup.points.push_back({5, 5, 5});
        int32_t n = int32_t(b.soup.points.size());
        b.soup.triangles.push_back({b.soup.triangles[0][0], b.soup.triangles[0][2], n - 1});  // the diagonal: inside
        cbtest::number_lines(b.soup);
        Refusal r = refusal(b.soup);
        CHECK(contains(r.message, "non-manifold edge, 3 faces"));
        CHECK(r.where.line == n + int32_t(b.soup.triangles.size()));
    }
    SUBCASE("the same face twice") {
        Built b;
        quarter(b);
        b.soup.triangles.push_back({b.soup.triangles[4][2], b.soup.triangles[4][1], b.soup.triangles[4][0]});
        cbtest::number_lines(b.soup);
        Refusal r = refusal(b.soup);
        // A repeated face shares each of its edges with the face it repeats and a neighbour.
        CHECK(r.status == Status::geometry);
        CHECK((contains(r.message, "repeats the face on line " + std::to_string(face_line(4))) ||
               contains(r.message, "non-manifold edge")));
    }
    SUBCASE("a lone repeated face") {
        Built b;
        b.soup.name = "twice.off";
        b.soup.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
        b.soup.triangles = {{0, 1, 2}, {0, 2, 1}};
        cbtest::number_lines(b.soup);
        Refusal r = refusal(b.soup);
        CHECK(contains(r.message, "twice.off:5:1: error: the face on line 5 repeats the face on line 4"));
    }
    SUBCASE("two surfaces touching at a vertex (a bowtie)") {
        Built b;
        b.soup.name = "bowtie.obj";
        b.soup.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
        b.soup.triangles = {{0, 1, 2}, {0, 3, 4}};
        cbtest::number_lines(b.soup);
        Refusal r = refusal(b.soup);
        CHECK(contains(r.message, "bowtie.obj:1:1: error: the vertex at (0, 0, 0) is non-manifold"));
        CHECK(contains(r.message, "2 separate fans"));
    }
    SUBCASE("a Moebius strip") {
        Built b;
        cbtest::fill_soup(b.soup, analytic::moebius_strip(), {}, "strip.obj");
        Refusal r = refusal(b.soup);
        CHECK(r.status == Status::geometry);
        CHECK(contains(r.message, "not orientable"));
        CHECK(r.where.line > 0);
    }
    SUBCASE("two pieces: the count and a point on each") {
        Built b;
        b.soup.name = "two.obj";
        b.soup.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 0, 0}, {6, 0, 0}, {5, 1, 0}};
        b.soup.triangles = {{0, 1, 2}, {3, 4, 5}};
        cbtest::number_lines(b.soup);
        Refusal r = refusal(b.soup);
        CHECK(contains(r.message, "two.obj:8:1: error: the surface is in 2 pieces"));
        CHECK(contains(r.message, "(0, 0, 0), (5, 0, 0)"));
    }
    SUBCASE("zero area: faces too small for doubles") {
        Built b;
        b.soup.name = "tiny.obj";
        b.soup.points = {{0, 0, 0}, {1e-170, 0, 0}, {0, 1e-170, 0}};
        b.soup.triangles = {{0, 1, 2}};
        Refusal r = refusal(b.soup);
        CHECK(contains(r.message, "tiny.obj: error: the surface has zero area"));
    }
    SUBCASE("a coordinate beyond 1e150") {
        Built b;
        quarter(b);
        b.soup.points[5].z = 2e150;
        Refusal r = refusal(b.soup);
        CHECK(contains(r.message, "wing.obj:6:1: error: point 5"));
        CHECK(contains(r.message, "exceeds 1e150"));
    }
    SUBCASE("a point index out of range (a soup built by calls)") {
        Built b;
        cbtest::fill_soup(b.soup, analytic::quarter_cylinder(), {}, "");
        b.soup.point_where.clear();
        b.soup.triangle_where.clear();
        b.soup.triangles[2][1] = 1000;
        Refusal r = refusal(b.soup);
        CHECK(contains(r.message, "geometry: error: triangle 2 uses point 1000"));
    }
    SUBCASE("binary input is named by byte offset") {
        Built b;
        cbtest::fill_soup(b.soup, analytic::quarter_cylinder(), {}, "wing.stl");
        cbtest::split_like_stl(b.soup);
        b.soup.triangles[3][1] = b.soup.triangles[3][0];
        Refusal r = refusal(b.soup);
        CHECK(contains(r.message, "wing.stl: byte 234: error: the face at byte 234 is degenerate"));
        CHECK(r.where.offset == 234);
    }
    SUBCASE("lines: a point on no face, a step along no edge, a repeated point") {
        Built b;
        quarter(b);
        b.soup.points.push_back({7, 7, 7});
        cbtest::add_line(b.soup, {grid_point(1, 1), int32_t(b.soup.points.size()) - 1}, 700);
        Refusal r = refusal(b.soup);
        CHECK(contains(r.message, "wing.obj:700:1: error: line 0: its point 1 at (7, 7, 7) is no vertex"));
        Built c;
        quarter(c);
        cbtest::add_line(c.soup, {grid_point(1, 1), grid_point(1, 2), grid_point(3, 2)}, 701);
        r = refusal(c.soup);
        CHECK(contains(r.message, "wing.obj:701:1: error: line 0: from its point 1 at"));
        CHECK(contains(r.message, "is no edge of the faces"));
        Built d;
        quarter(d);
        cbtest::add_line(d.soup, {grid_point(1, 1), grid_point(1, 1)}, 702);
        r = refusal(d.soup);
        CHECK(contains(r.message, "wing.obj:702:1: error: line 0: its points 0 and 1 are one vertex"));
    }
}

TEST_CASE("surface: cleaning is deterministic and uses only the memory it is given") {
    auto clean = [](const analytic::Surface& family, std::pmr::memory_resource* memory) {
        TriangleSoup soup(memory);
        cbtest::fill_soup(soup, family);
        cbtest::flip_some(soup, 3);
        Surface s(memory);
        SurfaceOptions o;
        o.weld_tolerance = 1e-12;
        build_surface(s, soup, o, memory);
        std::vector<double> out;
        for (const Vec3& p : s.points) out.insert(out.end(), {p.x, p.y, p.z});
        out.insert(out.end(), s.triangles.begin(), s.triangles.end());
        out.insert(out.end(), s.neighbours.begin(), s.neighbours.end());
        out.insert(out.end(), s.edge_tags.begin(), s.edge_tags.end());
        out.insert(out.end(), s.angle_defect.begin(), s.angle_defect.end());
        for (const SurfaceCorner& c : s.corners) out.insert(out.end(), {double(c.vertex), c.angle, double(c.n)});
        return out;
    };
    for (const analytic::Surface& family : {analytic::cube(), analytic::lune(), analytic::torus()}) {
        CAPTURE(family.name);
        cbtest::CountingResource counting;
        std::vector<double> a;
        {
            cbtest::DefaultResourceGuard guard;  // a container without the given memory throws
            a = clean(family, &counting);
        }
        CHECK(counting.calls > 0);
        std::pmr::monotonic_buffer_resource other;
        CHECK(a == clean(family, &other));
    }
}

TEST_CASE("surface: random soups give a surface that keeps every invariant, or a refusal, nothing else") {
    // Few points on a coarse grid, so that faces share edges, repeat, fold, touch and lie flat.
    int32_t built = 0, refused = 0;
    for (uint64_t seed = 1; seed <= 3000; ++seed) {
        CAPTURE(seed);
        cbtest::Rng rng(seed);
        Built b;
        if (seed % 2) {
            // A soup of random faces.
            b.soup.name = "random.obj";
            const int32_t n = rng.between(3, 9);
            for (int32_t i = 0; i < n; ++i)
                b.soup.points.push_back({double(rng.between(0, 2)), double(rng.between(0, 2)), double(rng.between(0, 1))});
            const int32_t faces = rng.between(1, 14);
            for (int32_t t = 0; t < faces; ++t)
                b.soup.triangles.push_back({rng.below(n), rng.below(n), rng.below(n)});
        } else {
            // A small valid surface with faces turned and removed at random.
            const analytic::Surface families[] = {analytic::sphere_octant(3), analytic::cube(1),
                                                  analytic::open_tube(2, 6, 2), analytic::torus(2, 0.75, 6, 4)};
            cbtest::fill_soup(b.soup, families[rng.below(4)], {}, "random.obj");
            cbtest::flip_some(b.soup, seed);
            for (int32_t k = rng.below(3); k > 0; --k)
                b.soup.triangles.erase(b.soup.triangles.begin() + rng.below(int32_t(b.soup.triangles.size())));
            if (b.soup.triangles.empty()) b.soup.triangles.push_back({0, 1, 2});
        }
        const int32_t n = int32_t(b.soup.points.size());
        if (rng.below(3) == 0) cbtest::add_line(b.soup, {rng.below(n), rng.below(n), rng.below(n)}, 99);
        cbtest::number_lines(b.soup);
        SurfaceOptions o;
        o.weld_tolerance = rng.below(4) == 0 ? 0.5 : 0;
        o.feature_angle_deg = rng.below(2) ? 60 : 0;
        try {
            build_surface(b.surface, b.soup, o, &b.memory);
        } catch (const Failure& f) {
            ++refused;
            CHECK((f.status() == Status::geometry || f.status() == Status::limit));
            CHECK(std::string(f.message()).rfind("random.obj:", 0) == 0);
            continue;
        }
        ++built;
        const Surface& s = b.surface;
        check_consistent(s);
        check_loops(s);
        CHECK(s.components == 1);
        CHECK(s.gauss_bonnet_error <= gauss_bonnet_tolerance(s));
        CHECK(s.area > 0);
        for (const SurfaceCorner& c : s.corners) {
            CHECK(c.n != 2);
            CHECK(c.n >= 1);
            CHECK(c.angle > 0);
        }
        for (const SurfaceFeature& f : s.features) CHECK(f.vertices.size() >= (f.closed ? 3u : 2u));
    }
    MESSAGE(built << " random soups built, " << refused << " refused");
    CHECK(built > 500);
    CHECK(refused > 500);
}
