// Triangulated surfaces through the C API (issue 17): cb_geometry_from_triangles, loading by
// extension, the context's surface options, the surface views and report, the stages not there
// yet, and memory: every fixed buffer gives the surface or a clean CB_ERR_NOMEM.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "capi_context.hpp"
#include "../examples/geometries/analytic_surfaces.hpp"
#include "crossblock.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

using Context = cbtest::CapiContext;

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }
std::string errmsg(cb_context* ctx) { return cb_context_errmsg(ctx); }

// The surface as the arrays cb_geometry_from_triangles takes.
struct Arrays {
    std::vector<double> xyz;
    std::vector<int32_t> triangles;
    int32_t nv() const { return int32_t(xyz.size() / 3); }
    int32_t nt() const { return int32_t(triangles.size() / 3); }
};

Arrays arrays_of(const analytic::Surface& s) {
    Arrays a;
    for (const auto& p : s.points) a.xyz.insert(a.xyz.end(), p.begin(), p.end());
    for (const auto& t : s.triangles) a.triangles.insert(a.triangles.end(), t.begin(), t.end());
    return a;
}

cb_status from(cb_context* ctx, const Arrays& a, cb_geometry** g) {
    return cb_geometry_from_triangles(ctx, a.xyz.data(), a.nv(), a.triangles.data(), a.nt(), g);
}

cb_geometry* from_ok(cb_context* ctx, const Arrays& a) {
    cb_geometry* g = nullptr;
    cb_status s = from(ctx, a, &g);
    INFO("message: " << errmsg(ctx));
    REQUIRE(s == CB_OK);
    REQUIRE(g != nullptr);
    return g;
}

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    REQUIRE_MESSAGE(in.good(), path);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string report_of(cb_context* ctx, cb_geometry* g) {
    cb_options o;
    cb_options_init(&o, sizeof o);
    o.until = CB_STAGE_GEOMETRY;
    cb_result* r = nullptr;
    REQUIRE(cb_decompose(ctx, g, &o, &r) == CB_OK);
    const char* json = nullptr;
    REQUIRE(cb_result_report(r, &json, nullptr) == CB_OK);
    return json;
}

// Everything the surface views give, for comparing two geometries.
struct SurfaceView {
    int32_t nv = -1, nt = -1, chi = 0, input_faces = 0, welded = 0, loops = 0, features = 0, corners = 0;
    double curvature = 0, turning = 0, area = 0;
    std::vector<double> xyz, defects, corner_angles;
    std::vector<int32_t> triangles, neighbours, tags, loop_vertices, corner_vertices;

    bool operator==(const SurfaceView& o) const {
        return nv == o.nv && nt == o.nt && chi == o.chi && input_faces == o.input_faces && welded == o.welded &&
               loops == o.loops && features == o.features && corners == o.corners && curvature == o.curvature &&
               turning == o.turning && area == o.area && xyz == o.xyz && defects == o.defects &&
               corner_angles == o.corner_angles && triangles == o.triangles && neighbours == o.neighbours &&
               tags == o.tags && loop_vertices == o.loop_vertices && corner_vertices == o.corner_vertices;
    }
};

SurfaceView view_of(const cb_geometry* g) {
    SurfaceView v;
    REQUIRE(cb_geometry_surface_summary(g, &v.nv, &v.nt, &v.chi, &v.input_faces, &v.welded, &v.curvature,
                                        &v.turning) == CB_OK);
    REQUIRE(cb_geometry_counts(g, &v.loops, &v.features, &v.corners, nullptr) == CB_OK);
    REQUIRE(cb_geometry_measures(g, &v.area, nullptr) == CB_OK);
    const double *xyz = nullptr, *defects = nullptr;
    const int32_t *tri = nullptr, *nb = nullptr, *tags = nullptr;
    REQUIRE(cb_geometry_surface_mesh(g, &xyz, &tri, &nb, &tags) == CB_OK);
    REQUIRE(cb_geometry_surface_curvature(g, &defects) == CB_OK);
    v.xyz.assign(xyz, xyz + 3 * v.nv);
    v.defects.assign(defects, defects + v.nv);
    v.triangles.assign(tri, tri + 3 * v.nt);
    v.neighbours.assign(nb, nb + 3 * v.nt);
    v.tags.assign(tags, tags + 3 * v.nt);
    for (int32_t l = 0; l < v.loops; ++l) {
        const int32_t* vertices = nullptr;
        int32_t n = 0;
        REQUIRE(cb_geometry_surface_loop(g, l, &vertices, &n) == CB_OK);
        v.loop_vertices.insert(v.loop_vertices.end(), vertices, vertices + n);
        v.loop_vertices.push_back(-1);
    }
    for (int32_t c = 0; c < v.corners; ++c) {
        int32_t vertex = -1, n_c = 0;
        double angle = 0;
        REQUIRE(cb_geometry_surface_corner(g, c, &vertex, nullptr, nullptr, &angle, &n_c) == CB_OK);
        v.corner_vertices.push_back(vertex);
        v.corner_angles.push_back(angle);
    }
    return v;
}

}  // namespace

TEST_CASE("capi surface: cb_geometry_from_triangles gives the surface and its views") {
    Context ctx;
    const analytic::Surface octant = analytic::sphere_octant();
    cb_geometry* g = from_ok(ctx, arrays_of(octant));
    int32_t is_surface = -1;
    CHECK(cb_geometry_is_surface(g, &is_surface) == CB_OK);
    CHECK(is_surface == 1);

    int32_t nv = 0, nt = 0, chi = 0, input_faces = 0, welded = -1;
    double curvature = 0, turning = 0;
    REQUIRE(cb_geometry_surface_summary(g, &nv, &nt, &chi, &input_faces, &welded, &curvature, &turning) == CB_OK);
    CHECK(nv == int32_t(octant.points.size()));
    CHECK(nt == int32_t(octant.triangles.size()));
    CHECK(chi == 1);
    CHECK(input_faces == nt);
    CHECK(welded == 0);
    CHECK(curvature + turning == doctest::Approx(2 * kPi).epsilon(1e-12));

    const double* xyz = nullptr;
    const int32_t *tri = nullptr, *nb = nullptr, *tags = nullptr;
    REQUIRE(cb_geometry_surface_mesh(g, &xyz, &tri, &nb, &tags) == CB_OK);
    for (int32_t i = 0; i < nv; ++i)
        for (int d = 0; d < 3; ++d) CHECK(xyz[3 * i + d] == octant.points[std::size_t(i)][std::size_t(d)]);
    int32_t free_edges = 0, loop_tags = 0;
    for (int32_t e = 0; e < 3 * nt; ++e) {
        free_edges += nb[e] < 0;
        loop_tags += tags[e] == 0;
        CHECK((nb[e] < 0) == (tags[e] == 0));  // one loop, no feature
    }
    CHECK(free_edges == 36);
    CHECK(loop_tags == 36);

    int32_t loops = 0, features = -1, corners = 0, samples = -1;
    REQUIRE(cb_geometry_counts(g, &loops, &features, &corners, &samples) == CB_OK);
    CHECK(loops == 1);
    CHECK(features == 0);
    CHECK(corners == 3);
    CHECK(samples == 0);
    const int32_t* loop = nullptr;
    int32_t n = 0;
    REQUIRE(cb_geometry_surface_loop(g, 0, &loop, &n) == CB_OK);
    CHECK(n == 36);
    CHECK(loop[0] == 0);  // from its lowest vertex
    for (int32_t c = 0; c < corners; ++c) {
        int32_t vertex = -1, from = -1, to = -1, n_c = 0;
        double angle = 0;
        REQUIRE(cb_geometry_surface_corner(g, c, &vertex, &from, &to, &angle, &n_c) == CB_OK);
        CHECK(n_c == 1);
        CHECK(angle == doctest::Approx(90).epsilon(0.05));
        CHECK((vertex >= 0 && vertex < nv && from >= 0 && to >= 0 && from != to));
    }
    const double* defects = nullptr;
    REQUIRE(cb_geometry_surface_curvature(g, &defects) == CB_OK);
    double sum = 0;
    for (int32_t i = 0; i < nv; ++i) sum += defects[i];
    CHECK(sum == doctest::Approx(2 * kPi).epsilon(1e-12));
    const int32_t *point = nullptr, *triangle = nullptr;
    REQUIRE(cb_geometry_surface_origin(g, &point, &triangle) == CB_OK);
    for (int32_t i = 0; i < nv; ++i) CHECK(point[i] == i);
    for (int32_t t = 0; t < nt; ++t) CHECK(triangle[t] == t);

    double area = 0, size = 0;
    REQUIRE(cb_geometry_measures(g, &area, &size) == CB_OK);
    CHECK(area == doctest::Approx(kPi / 2).epsilon(0.02));
    CHECK(size == doctest::Approx(std::sqrt(3.0) / 20));  // the box (0..1)^3's diagonal / 20
    CHECK(cb_geometry_set_size(g, 0.05) == CB_OK);
    REQUIRE(cb_geometry_measures(g, nullptr, &size) == CB_OK);
    CHECK(size == 0.05);

    // Indices out of range, and the planar views, are usage errors naming the call.
    CHECK(cb_geometry_surface_loop(g, 1, &loop, &n) == CB_ERR_USAGE);
    CHECK(contains(errmsg(ctx), "cb_geometry_surface_loop: index 1 out of range: the surface has 1 loops"));
    CHECK(cb_geometry_surface_corner(g, 3, nullptr, nullptr, nullptr, nullptr, nullptr) == CB_ERR_USAGE);
    CHECK(cb_geometry_surface_feature(g, 0, nullptr, nullptr, nullptr) == CB_ERR_USAGE);
    const double* xy = nullptr;
    CHECK(cb_geometry_loop(g, 0, &xy, &n) == CB_ERR_USAGE);
    CHECK(contains(errmsg(ctx), "cb_geometry_loop: the geometry is a triangulated surface"));
    CHECK(cb_geometry_feature(g, 0, &xy, &n) == CB_ERR_USAGE);
    CHECK(cb_geometry_corner(g, 0, nullptr, nullptr, nullptr, nullptr) == CB_ERR_USAGE);
    const double square[] = {0, 0, 1, 0, 1, 1};
    CHECK(cb_geometry_add_loop(g, square, 3, nullptr) == CB_ERR_USAGE);
    CHECK(contains(errmsg(ctx), "cb_geometry_add_loop: the geometry is a triangulated surface"));
    CHECK(cb_geometry_add_feature(g, square, 2) == CB_ERR_USAGE);
    CHECK(cb_geometry_add_metric(g, 0, 0, 1, 1, 0) == CB_ERR_USAGE);
    CHECK(cb_geometry_validate(g) == CB_OK);
    const char* text = "x";
    CHECK(cb_geometry_write(g, &text, nullptr) == CB_ERR_NOT_IMPLEMENTED);
    CHECK(text == nullptr);

    // A planar geometry has no surface views.
    const char* cbg = "crossblock 1\nrect 0 0 1 1\n";
    cb_geometry* planar = nullptr;
    REQUIRE(cb_geometry_parse(ctx, cbg, std::strlen(cbg), "square.cbg", CB_FORMAT_AUTO, &planar) == CB_OK);
    CHECK(cb_geometry_is_surface(planar, &is_surface) == CB_OK);
    CHECK(is_surface == 0);
    CHECK(cb_geometry_surface_summary(planar, &nv, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr) == CB_ERR_USAGE);
    CHECK(contains(errmsg(ctx), "the geometry is planar"));
    CHECK(cb_geometry_surface_mesh(planar, &xyz, nullptr, nullptr, nullptr) == CB_ERR_USAGE);
    CHECK(cb_geometry_is_surface(nullptr, &is_surface) == CB_ERR_USAGE);
    CHECK(cb_geometry_is_surface(g, nullptr) == CB_ERR_USAGE);
}

TEST_CASE("capi surface: the geometry stage runs and reports; the later stages say they are not there yet") {
    Context ctx;
    cb_geometry* g = from_ok(ctx, arrays_of(analytic::cube()));
    std::string report = report_of(ctx, g);
    CHECK(contains(report, "\"input\": \"geometry\""));
    CHECK(contains(report, "\"geometry\": {\"loops\": 0, \"holes\": 0, \"features\": 12, \"corners\": 24, "
                           "\"metric_samples\": 0, \"area\": "));
    CHECK(contains(report, "\"surface\": {\"vertices\": 56, \"triangles\": 108, \"loops\": 0, \"features\": 12, "
                           "\"corners\": 24, \"chi\": 2, \"components\": 1, \"total_gaussian_curvature\": "));
    for (const char* key : {"\"input_faces\": 108", "\"welded_vertices\": 0", "\"sharp_edges\": 36",
                            "\"gauss_bonnet_ok\": true", "\"feature_angle_deg\": 60", "\"weld_tolerance\": 0"})
        CHECK_MESSAGE(contains(report, key), key);
    CHECK(!contains(report, "\"triangulation\""));

    cb_options o;
    cb_options_init(&o, sizeof o);
    {
        o.until = CB_STAGE_MESH;
        cb_result* r = reinterpret_cast<cb_result*>(&o);
        CHECK(cb_decompose(ctx, g, &o, &r) == CB_ERR_NOT_IMPLEMENTED);
        CHECK(r == nullptr);
        CHECK(contains(errmsg(ctx), "geometry: error: the mesh stage on a triangulated surface is not implemented yet"));
    }
    o.until = CB_STAGE_GEOMETRY;
    cb_result* r = nullptr;
    REQUIRE(cb_decompose(ctx, g, &o, &r) == CB_OK);
    const char* svg = "x";
    CHECK(cb_result_svg(r, &svg, nullptr) == CB_ERR_NOT_IMPLEMENTED);
    CHECK(svg == nullptr);
    CHECK(contains(errmsg(ctx), "an SVG picture of a triangulated surface is not implemented yet"));
    const char* msh = nullptr;
    CHECK(cb_result_msh(r, &msh, nullptr) == CB_ERR_USAGE);  // no mesh before the triangulate stage
    int32_t stage = -1;
    CHECK(cb_result_stage(r, &stage) == CB_OK);
    CHECK(stage == CB_STAGE_GEOMETRY);

    // The same input in another context gives the same report, timings and memory aside.
    Context other;
    std::string again = report_of(other, from_ok(other, arrays_of(analytic::cube())));
    auto cut = [](const std::string& s) { return s.substr(0, s.find("\"timings_ms\"")); };
    CHECK(cut(again) == cut(report));
}

TEST_CASE("capi surface: cb_geometry_from_triangles refuses bad arguments and bad surfaces") {
    Context ctx;
    Arrays a = arrays_of(analytic::quarter_cylinder());
    cb_geometry* g = reinterpret_cast<cb_geometry*>(&a);
    CHECK(cb_geometry_from_triangles(ctx, nullptr, a.nv(), a.triangles.data(), a.nt(), &g) == CB_ERR_USAGE);
    CHECK(g == nullptr);
    CHECK(cb_geometry_from_triangles(ctx, a.xyz.data(), a.nv(), nullptr, a.nt(), &g) == CB_ERR_USAGE);
    CHECK(cb_geometry_from_triangles(ctx, a.xyz.data(), -1, a.triangles.data(), a.nt(), &g) == CB_ERR_USAGE);
    CHECK(cb_geometry_from_triangles(ctx, a.xyz.data(), a.nv(), a.triangles.data(), a.nt(), nullptr) == CB_ERR_USAGE);
    CHECK(cb_geometry_from_triangles(nullptr, a.xyz.data(), a.nv(), a.triangles.data(), a.nt(), &g) == CB_ERR_USAGE);

    CHECK(cb_geometry_from_triangles(ctx, a.xyz.data(), a.nv(), a.triangles.data(), 0, &g) == CB_ERR_GEOMETRY);
    CHECK(contains(errmsg(ctx), "geometry: error: no triangles"));
    CHECK(cb_geometry_from_triangles(ctx, a.xyz.data(), 5000000, a.triangles.data(), a.nt(), &g) == CB_ERR_LIMIT);

    Arrays out_of_range = a;
    out_of_range.triangles[4] = a.nv();
    CHECK(from(ctx, out_of_range, &g) == CB_ERR_GEOMETRY);
    CHECK(errmsg(ctx) == "geometry: error: triangle 1 uses point " + std::to_string(a.nv()) + ", but there are " +
                             std::to_string(a.nv()) + " points");
    CHECK(g == nullptr);
    Arrays nan = a;
    nan.xyz[7] = std::nan("");
    CHECK(from(ctx, nan, &g) == CB_ERR_GEOMETRY);
    CHECK(contains(errmsg(ctx), "geometry: error: point 2 at (1, nan, 0.4): a coordinate is not finite"));

    // The cleaning's refusals, named by triangle index and point.
    Arrays bowtie;
    bowtie.xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0};
    bowtie.triangles = {0, 1, 2, 0, 3, 4};
    CHECK(from(ctx, bowtie, &g) == CB_ERR_GEOMETRY);
    CHECK(contains(errmsg(ctx), "geometry: error: the vertex at (0, 0, 0) is non-manifold"));
    Arrays fin;
    fin.xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1};
    fin.triangles = {0, 1, 2, 0, 1, 3, 0, 1, 4};
    CHECK(from(ctx, fin, &g) == CB_ERR_GEOMETRY);
    CHECK(contains(errmsg(ctx), "geometry: error: triangle 2 is the third face on the edge"));
    int32_t line = -1, column = -1;
    int64_t offset = 0;
    CHECK(cb_context_error_location(ctx, &line, &column, &offset) == CB_OK);
    CHECK((line == 0 && column == 0 && offset == -1));
    CHECK(from(ctx, arrays_of(analytic::moebius_strip()), &g) == CB_ERR_GEOMETRY);
    CHECK(contains(errmsg(ctx), "not orientable"));
    // And the context is fine afterwards.
    CHECK(from(ctx, a, &g) == CB_OK);
}

TEST_CASE("capi surface: the context's surface options weld and find features for every later load") {
    Context ctx;
    CHECK(cb_context_set_surface_options(ctx, -1, 60) == CB_ERR_USAGE);
    CHECK(cb_context_set_surface_options(ctx, HUGE_VAL, 60) == CB_ERR_USAGE);
    CHECK(cb_context_set_surface_options(ctx, 0, 181) == CB_ERR_USAGE);
    CHECK(cb_context_set_surface_options(ctx, 0, std::nan("")) == CB_ERR_USAGE);
    CHECK(cb_context_set_surface_options(nullptr, 0, 60) == CB_ERR_USAGE);

    // An STL-like soup whose copies of a point differ in the last digits.
    const analytic::Surface octant = analytic::sphere_octant();
    Arrays split;
    for (std::size_t t = 0; t < octant.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) {
            const auto& p = octant.points[std::size_t(octant.triangles[t][std::size_t(k)])];
            split.xyz.insert(split.xyz.end(), {p[0] + 1e-12 * double(k), p[1], p[2]});
            split.triangles.push_back(int32_t(split.triangles.size()));
        }
    cb_geometry* g = nullptr;
    CHECK(from(ctx, split, &g) == CB_ERR_GEOMETRY);  // copies weld only where equal: fans torn apart
    CHECK(contains(errmsg(ctx), "geometry: error: "));
    REQUIRE(cb_context_set_surface_options(ctx, 1e-9, 60) == CB_OK);
    g = from_ok(ctx, split);
    int32_t nv = 0, welded = 0;
    CHECK(cb_geometry_surface_summary(g, &nv, nullptr, nullptr, nullptr, &welded, nullptr, nullptr) == CB_OK);
    CHECK(nv == int32_t(octant.points.size()));
    CHECK(welded == split.nv() - nv);
    CHECK(contains(report_of(ctx, g), "\"weld_tolerance\": 1e-09"));

    // Kept across a reset; the feature angle turns the cube's edges off.
    CHECK(cb_context_reset(ctx) == CB_OK);
    REQUIRE(cb_context_set_surface_options(ctx, 1e-9, 0) == CB_OK);
    g = from_ok(ctx, arrays_of(analytic::cube()));
    int32_t features = -1, corners = -1;
    CHECK(cb_geometry_counts(g, nullptr, &features, &corners, nullptr) == CB_OK);
    CHECK(features == 0);
    CHECK(corners == 0);
    CHECK(cb_context_reset(ctx) == CB_OK);
    g = from_ok(ctx, split);  // the tolerance is still there
}

TEST_CASE("capi surface: OBJ and OFF files load by extension and parse by format to the same surface") {
    Context ctx;
    struct Case {
        const char* file;
        int32_t format;
        analytic::Surface (*make)();
    };
    const Case cases[] = {{"sphere_octant.obj", CB_FORMAT_OBJ, [] { return analytic::sphere_octant(); }},
                          {"hemisphere.off", CB_FORMAT_OFF, [] { return analytic::hemisphere(); }},
                          {"cube.obj", CB_FORMAT_OBJ, [] { return analytic::cube(); }},
                          {"ellipsoid_quarter.off", CB_FORMAT_OFF, [] { return analytic::ellipsoid_quarter(); }}};
    for (const Case& c : cases) {
        CAPTURE(std::string(c.file));
        const std::string path = std::string("examples/geometries/") + c.file;
        cb_geometry* loaded = nullptr;
        REQUIRE_MESSAGE(cb_geometry_load(ctx, path.c_str(), &loaded) == CB_OK, errmsg(ctx));
        const std::string text = read_text(path);
        cb_geometry* parsed = nullptr;
        REQUIRE(cb_geometry_parse(ctx, text.data(), text.size(), c.file, c.format, &parsed) == CB_OK);
        cb_geometry* automatic = nullptr;
        REQUIRE(cb_geometry_parse(ctx, text.data(), text.size(), c.file, CB_FORMAT_AUTO, &automatic) == CB_OK);
        cb_geometry* built = from_ok(ctx, arrays_of(c.make()));
        SurfaceView v = view_of(loaded);
        CHECK(v == view_of(parsed));
        CHECK(v == view_of(automatic));
        CHECK(v == view_of(built));  // the files hold the generator's doubles exactly
        CHECK(contains(report_of(ctx, loaded), std::string("\"input\": \"") + path + "\""));
        // A loaded surface, like any parsed geometry, cannot be changed.
        CHECK(cb_geometry_set_size(loaded, 0.1) == CB_ERR_USAGE);
    }
    // A bad surface file: the message and the location name the face.
    const char* obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 0 0 -1\nf 1 2 3\nf 1 2 4\nf 1 2 5\n";
    cb_geometry* g = nullptr;
    CHECK(cb_geometry_parse(ctx, obj, std::strlen(obj), "fin.obj", CB_FORMAT_AUTO, &g) == CB_ERR_GEOMETRY);
    CHECK(contains(errmsg(ctx), "fin.obj:8:1: error: the face on line 8 is the third face on the edge"));
    int32_t line = 0, column = 0;
    CHECK(cb_context_error_location(ctx, &line, &column, nullptr) == CB_OK);
    CHECK((line == 8 && column == 1));
    CHECK(cb_geometry_parse(ctx, obj, std::strlen(obj), "fin", 8, &g) == CB_ERR_USAGE);  // no such format
}

TEST_CASE("capi surface: a binary STL parses by its format, its facets welded, its errors at byte offsets") {
    const analytic::Surface octant = analytic::sphere_octant();
    std::string stl(80, ' ');
    auto put_u32 = [&](uint32_t v) {
        for (int i = 0; i < 4; ++i) stl.push_back(char((v >> (8 * i)) & 0xff));
    };
    auto put_f32 = [&](double d) {
        float f = float(d);
        uint32_t bits;
        std::memcpy(&bits, &f, 4);
        put_u32(bits);
    };
    put_u32(uint32_t(octant.triangles.size()));
    for (const auto& t : octant.triangles) {
        for (int i = 0; i < 3; ++i) put_f32(0);
        for (int k : t)
            for (int d = 0; d < 3; ++d) put_f32(octant.points[std::size_t(k)][std::size_t(d)]);
        stl.push_back(0);
        stl.push_back(0);
    }
    Context ctx;
    cb_geometry* g = nullptr;
    REQUIRE_MESSAGE(cb_geometry_parse(ctx, stl.data(), stl.size(), "octant.stl", CB_FORMAT_AUTO, &g) == CB_OK,
                    errmsg(ctx));
    SurfaceView v = view_of(g);
    CHECK(v.nv == int32_t(octant.points.size()));
    CHECK(v.welded == 3 * v.nt - v.nv);
    CHECK(v.corners == 3);
    CHECK(v.chi == 1);
    // Facet 5 with two equal corners: named by its byte offset.
    std::string bad = stl;
    const std::size_t facet = 84 + 50 * 5;
    std::memcpy(&bad[facet + 24], &bad[facet + 12], 12);
    CHECK(cb_geometry_parse(ctx, bad.data(), bad.size(), "octant.stl", CB_FORMAT_STL, &g) == CB_ERR_GEOMETRY);
    CHECK(contains(errmsg(ctx), "octant.stl: byte " + std::to_string(facet) + ": error: "));
    int64_t offset = -1;
    CHECK(cb_context_error_location(ctx, nullptr, nullptr, &offset) == CB_OK);
    CHECK(offset == int64_t(facet));
}

TEST_CASE("capi surface: every fixed buffer gives the surface or a clean CB_ERR_NOMEM") {
    const Arrays a = arrays_of(analytic::lune());
    const std::string obj = read_text("examples/geometries/sphere_octant.obj");
    for (int input = 0; input < 2; ++input) {
        CAPTURE(input);
        auto make = [&](cb_context* ctx, cb_geometry** g) {
            return input == 0 ? from(ctx, a, g)
                              : cb_geometry_parse(ctx, obj.data(), obj.size(), "octant.obj", CB_FORMAT_AUTO, g);
        };
        SurfaceView expected;
        {
            Context big;
            cb_geometry* g = nullptr;
            REQUIRE(make(big, &g) == CB_OK);
            expected = view_of(g);
        }
        std::size_t success = 0;
        int failures = 0;
        for (std::size_t size = 2048; size < (std::size_t(1) << 22) && success == 0; size += 64) {
            std::unique_ptr<unsigned char[]> buffer(new unsigned char[size]);
            cb_context* ctx = nullptr;
            if (cb_context_create_fixed(buffer.get(), size, &ctx) != CB_OK) continue;
            cb_geometry* g = nullptr;
            cb_status s = make(ctx, &g);
            if (s == CB_OK) {
                success = size;
                CHECK(view_of(g) == expected);
            } else {
                ++failures;
                CHECK(s == CB_ERR_NOMEM);
                CHECK(g == nullptr);
                std::size_t failed = 0;
                CHECK(cb_context_memory(ctx, nullptr, nullptr, nullptr, &failed) == CB_OK);
                CHECK(failed > 0);
                CHECK(cb_context_reset(ctx) == CB_OK);
            }
            cb_context_destroy(ctx);
        }
        CHECK(success > 0);
        CHECK(failures > 0);
        for (std::size_t size = success; size < success + 8192; size += 1021) {
            std::unique_ptr<unsigned char[]> buffer(new unsigned char[size]);
            cb_context* ctx = nullptr;
            REQUIRE(cb_context_create_fixed(buffer.get(), size, &ctx) == CB_OK);
            cb_geometry* g = nullptr;
            CHECK(make(ctx, &g) == CB_OK);
            cb_context_destroy(ctx);
        }
    }
}
