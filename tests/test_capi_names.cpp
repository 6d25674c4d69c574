// The names of loops and features through the C API (issue 16): set by calls on any geometry, read back by index, refused when they are no names; and cb_result_su2, read back and compared with the mesh views.
#include <doctest/doctest.h>

#include <crossblock.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "capi_context.hpp"
#include "quad_file_readers.hpp"

namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// A context that destroys itself, so a failed REQUIRE does not leak it.
using Context = cbtest::CapiContext;

std::string errmsg(cb_context* ctx) { return cb_context_errmsg(ctx); }

cb_geometry* parse_ok(cb_context* ctx, const std::string& text, const char* name) {
    cb_geometry* g = nullptr;
    const cb_status s = cb_geometry_parse(ctx, text.data(), text.size(), name, CB_FORMAT_AUTO, &g);
    INFO("message: " << cb_context_errmsg(ctx));
    REQUIRE(s == CB_OK);
    return g;
}

std::string loop_name(const cb_geometry* g, int32_t i) {
    const char* name = nullptr;
    REQUIRE(cb_geometry_loop_name(g, i, &name) == CB_OK);
    REQUIRE(name != nullptr);
    return name;
}

std::string feature_name(const cb_geometry* g, int32_t j) {
    const char* name = nullptr;
    REQUIRE(cb_geometry_feature_name(g, j, &name) == CB_OK);
    REQUIRE(name != nullptr);
    return name;
}

std::string text_of(cb_status (*write)(cb_result*, const char**, size_t*), cb_result* r) {
    const char* text = nullptr;
    size_t length = 0;
    REQUIRE(write(r, &text, &length) == CB_OK);
    REQUIRE(text != nullptr);
    CHECK(std::strlen(text) == length);
    return std::string(text, length);
}

cb_result* decompose(cb_context* ctx, cb_geometry* g, int32_t until) {
    cb_options o;
    REQUIRE(cb_options_init(&o, sizeof o) == CB_OK);
    o.until = until;
    cb_result* r = nullptr;
    INFO("message: " << cb_context_errmsg(ctx));
    REQUIRE(cb_decompose(ctx, g, &o, &r) == CB_OK);
    return r;
}

// A square hole added before the outer square, and a feature: loop 0 becomes loop 1 once validated.
cb_geometry* built_with_hole_first(cb_context* ctx) {
    cb_geometry* g = nullptr;
    REQUIRE(cb_geometry_create(ctx, &g) == CB_OK);
    const double hole[] = {1, 1, 2, 1, 2, 2, 1, 2}, outer[] = {0, 0, 4, 0, 4, 3, 0, 3}, cut[] = {2.5, 1.5, 3.5, 1.5};
    REQUIRE(cb_geometry_add_loop(g, hole, 4, nullptr) == CB_OK);
    REQUIRE(cb_geometry_add_loop(g, outer, 4, nullptr) == CB_OK);
    REQUIRE(cb_geometry_add_feature(g, cut, 2) == CB_OK);
    REQUIRE(cb_geometry_set_size(g, 0.25) == CB_OK);
    return g;
}

const char kPoly[] =
    "8 2 0 0\n0 0 0\n1 3 0\n2 3 3\n3 0 3\n4 1 1\n5 2 1\n6 2 2\n7 1 2\n"
    "8 0\n0 0 1\n1 1 2\n2 2 3\n3 3 0\n4 4 5\n5 5 6\n6 6 7\n7 7 4\n"
    "1\n0 1.5 1.5\n";

}  // namespace

TEST_CASE("capi names: named by calls in the order added, the names follow their loops through validation") {
    Context ctx;
    cb_geometry* g = built_with_hole_first(ctx);
    REQUIRE(cb_geometry_set_loop_name(g, 0, "cylinder") == CB_OK);
    REQUIRE(cb_geometry_set_loop_name(g, 1, "farfield") == CB_OK);
    REQUIRE(cb_geometry_set_feature_name(g, 0, "wake") == CB_OK);
    CHECK(errmsg(ctx).empty());
    const char* name = "untouched";
    CHECK(cb_geometry_loop_name(g, 0, &name) == CB_ERR_USAGE);  // the numbering is final once validated
    CHECK(contains(errmsg(ctx), "cb_geometry_loop_name: the geometry is not validated"));
    CHECK(std::string(name) == "untouched");

    REQUIRE(cb_geometry_validate(g) == CB_OK);
    CHECK(loop_name(g, 0) == "farfield");  // the outer loop, now first
    CHECK(loop_name(g, 1) == "cylinder");
    CHECK(feature_name(g, 0) == "wake");

    // A name changes no shape: the geometry stays validated, and a part may be renamed.
    REQUIRE(cb_geometry_set_loop_name(g, 1, "body") == CB_OK);
    REQUIRE(cb_geometry_set_loop_name(g, 1, "body") == CB_OK);  // its own name again
    int32_t loops = 0;
    CHECK(cb_geometry_counts(g, &loops, nullptr, nullptr, nullptr) == CB_OK);
    CHECK(loops == 2);
    CHECK(loop_name(g, 1) == "body");
    const char* text = nullptr;
    REQUIRE(cb_geometry_write(g, &text, nullptr) == CB_OK);
    CHECK(contains(text, "loop farfield\n"));
    CHECK(contains(text, "loop body\n"));
    CHECK(contains(text, "feature wake\n"));

    // The text written parses to the same names.
    cb_geometry* again = parse_ok(ctx, text, "again.cbg");
    CHECK(loop_name(again, 0) == "farfield");
    CHECK(loop_name(again, 1) == "body");
    CHECK(feature_name(again, 0) == "wake");
}

TEST_CASE("capi names: a part without a name is loop_<i> or feature_<j> by its validated index") {
    Context ctx;
    cb_geometry* g = built_with_hole_first(ctx);
    REQUIRE(cb_geometry_validate(g) == CB_OK);
    CHECK(loop_name(g, 0) == "loop_0");
    CHECK(loop_name(g, 1) == "loop_1");
    CHECK(feature_name(g, 0) == "feature_0");
    cb_geometry* parsed = parse_ok(ctx, "crossblock 1\nrect 0 0 4 4\ncircle 2 2 1 16 port\n", "t.cbg");
    CHECK(loop_name(parsed, 0) == "loop_0");
    CHECK(loop_name(parsed, 1) == "port");
}

TEST_CASE("capi names: no geometry, an index out of range, NULL, or what is no name is CB_ERR_USAGE, the name kept") {
    Context ctx;
    cb_geometry* g = built_with_hole_first(ctx);
    REQUIRE(cb_geometry_set_loop_name(g, 0, "wall") == CB_OK);
    CHECK(cb_geometry_set_loop_name(nullptr, 0, "a") == CB_ERR_USAGE);
    CHECK(cb_geometry_set_feature_name(nullptr, 0, "a") == CB_ERR_USAGE);
    for (int32_t bad : {-1, 2, INT32_MAX, INT32_MIN}) {
        CAPTURE(bad);
        CHECK(cb_geometry_set_loop_name(g, bad, "a") == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), "cb_geometry_set_loop_name: loop index out of range"));
    }
    CHECK(cb_geometry_set_feature_name(g, 1, "a") == CB_ERR_USAGE);
    CHECK(contains(errmsg(ctx), "cb_geometry_set_feature_name: feature index out of range"));
    CHECK(cb_geometry_set_loop_name(g, 1, nullptr) == CB_ERR_USAGE);
    CHECK(contains(errmsg(ctx), "name is NULL"));
    const struct {
        const char* name;
        const char* says;
    } refused[] = {
        {"", "starts with a letter"},        {"1a", "starts with a letter"},   {"a b", "holds only"},
        {"a\"b", "holds only"},              {"inf", "never a number"},        {"NaN", "never a number"},
        {"INFINITY", "never a number"},      {"loop_2", "without one"},        {"feature_0", "without one"},
        {"wall", "already loop 0's"},
    };
    for (const auto& r : refused) {
        CAPTURE(std::string(r.name));
        CHECK(cb_geometry_set_loop_name(g, 1, r.name) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), "cb_geometry_set_loop_name: "));
        CHECK(contains(errmsg(ctx), r.says));
        CHECK(cb_geometry_set_feature_name(g, 0, r.name) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), r.says));
    }
    // A message quotes what it refuses safely: a control byte escaped.
    CHECK(cb_geometry_set_loop_name(g, 1, "a\x01") == CB_ERR_USAGE);
    CHECK(contains(errmsg(ctx), "\\x01"));
    REQUIRE(cb_geometry_validate(g) == CB_OK);
    CHECK(loop_name(g, 1) == "wall");  // the hole, named before the refusals
    CHECK(loop_name(g, 0) == "loop_0");
    CHECK(feature_name(g, 0) == "feature_0");
    // The getters: out of range, NULL out, no geometry.
    const char* name = "untouched";
    CHECK(cb_geometry_loop_name(g, 2, &name) == CB_ERR_USAGE);
    CHECK(contains(errmsg(ctx), "cb_geometry_loop_name: loop index out of range"));
    CHECK(cb_geometry_feature_name(g, -1, &name) == CB_ERR_USAGE);
    CHECK(contains(errmsg(ctx), "cb_geometry_feature_name: feature index out of range"));
    CHECK(std::string(name) == "untouched");
    CHECK(cb_geometry_loop_name(g, 0, nullptr) == CB_ERR_USAGE);
    CHECK(contains(errmsg(ctx), "name is NULL"));
    CHECK(cb_geometry_loop_name(nullptr, 0, &name) == CB_ERR_USAGE);
    CHECK(cb_geometry_feature_name(nullptr, 0, &name) == CB_ERR_USAGE);
}

TEST_CASE("capi names: a .poly geometry named by calls is named so in every file of its mesh") {
    Context ctx;
    cb_geometry* g = parse_ok(ctx, kPoly, "hole.poly");
    CHECK(loop_name(g, 0) == "loop_0");  // .poly has no names
    REQUIRE(cb_geometry_set_loop_name(g, 0, "outer") == CB_OK);
    REQUIRE(cb_geometry_set_loop_name(g, 1, "hole") == CB_OK);
    cb_result* r = decompose(ctx, g, CB_STAGE_MESH);
    const std::string msh = text_of(cb_result_msh, r), su2 = text_of(cb_result_su2, r);
    const std::string conn = text_of(cb_result_connectivity, r), json = text_of(cb_result_report, r);
    CHECK(contains(msh, "1 1 \"outer\"\n1 2 \"hole\"\n"));
    CHECK(contains(su2, "MARKER_TAG= outer\n"));
    CHECK(contains(su2, "MARKER_TAG= hole\n"));
    CHECK(contains(conn, "-> boundary loop 0 outer\n"));
    CHECK(contains(conn, "-> boundary loop 1 hole\n"));
    CHECK(contains(json, "\"loop_names\": [\"outer\", \"hole\"], \"feature_names\": []"));
    CHECK_FALSE(contains(msh + su2 + conn, "loop_"));  // no default name left
    CHECK_FALSE(contains(json, "\"loop_0\""));
    const char* text = nullptr;
    REQUIRE(cb_geometry_write(g, &text, nullptr) == CB_OK);
    CHECK(contains(text, "loop outer\n"));
}

TEST_CASE("capi su2: CB_ERR_USAGE before the mesh stage; after it the file is the quad mesh, a marker per part") {
    Context ctx;
    cb_geometry* g = built_with_hole_first(ctx);
    REQUIRE(cb_geometry_set_feature_name(g, 0, "wake") == CB_OK);
    for (int32_t until : {CB_STAGE_GEOMETRY, CB_STAGE_TRIANGULATE, CB_STAGE_DIVISIONS}) {
        CAPTURE(until);
        cb_result* early = decompose(ctx, g, until);
        const char* text = "untouched";
        size_t length = 99;
        CHECK(cb_result_su2(early, &text, &length) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), "cb_result_su2"));
        CHECK(text == nullptr);
        CHECK(length == 99);
    }
    CHECK(cb_result_su2(nullptr, nullptr, nullptr) == CB_ERR_USAGE);

    cb_result* r = decompose(ctx, g, CB_STAGE_MESH);
    CHECK(cb_result_su2(r, nullptr, nullptr) == CB_ERR_USAGE);
    const char* bare = nullptr;
    CHECK(cb_result_su2(r, &bare, nullptr) == CB_OK);  // the length may be NULL
    const std::string text = text_of(cb_result_su2, r);
    CHECK(text == bare);
    cbtest::Su2File f;
    REQUIRE(cbtest::read_su2(text, f) == "");

    const double* xy = nullptr;
    const int32_t* quads = nullptr;
    int32_t n_vertices = 0, n_quads = 0;
    REQUIRE(cb_result_quad_mesh(r, &xy, &n_vertices, &quads, nullptr, &n_quads) == CB_OK);
    REQUIRE(f.points.size() == std::size_t(n_vertices));
    REQUIRE(f.quads.size() == std::size_t(n_quads));
    bool same = true;
    for (int32_t v = 0; v < n_vertices; ++v) same = same && f.points[std::size_t(v)][0] == xy[2 * v] && f.points[std::size_t(v)][1] == xy[2 * v + 1];
    for (int32_t q = 0; q < n_quads; ++q)
        for (int32_t k = 0; k < 4; ++k) same = same && f.quads[std::size_t(q)][std::size_t(k)] == quads[4 * q + k];
    CHECK(same);  // the shortest text that reads back: the very numbers of the views
    REQUIRE(f.markers.size() == 3);
    CHECK(f.markers[0].tag == "loop_0");
    CHECK(f.markers[1].tag == "loop_1");
    CHECK(f.markers[2].tag == "wake");
    for (const cbtest::Su2Marker& m : f.markers) CHECK(!m.lines.empty());
}
