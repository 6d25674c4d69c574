/*
 * The C API from C (design §3): crossblock.h compiles as strict C99 and a C program can drive
 * the library end to end over a fixed static buffer. Run: c_api examples/geometries
 */
#include "crossblock.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int passed = 0;
static int failed = 0;

/* Counts every check; prints only the failures, with their line. */
#define CHECK(cond)                                                          \
    do {                                                                     \
        if (cond) {                                                          \
            ++passed;                                                        \
        } else {                                                             \
            ++failed;                                                        \
            fprintf(stderr, "c_api.c:%d: check failed: %s\n", __LINE__, #cond); \
        }                                                                    \
    } while (0)

/* A buffer the caller owns: no heap is used by a fixed context. */
static unsigned char arena_buffer[1 << 20];

static const char square_with_hole[] =
    "crossblock 1\n"
    "# a 2 x 2 square with a square hole\n"
    "size 0.25\n"
    "rect 0 0 2 2\n"
    "loop\n"
    "  p 0.5 0.5\n"
    "  p 1.5 0.5\n"
    "  p 1.5 1.5\n"
    "  p 0.5 1.5\n"
    "end\n";

static const char bad_text[] =
    "crossblock 1\n"
    "loop\n"
    "  p 0 zero\n"
    "end\n";

/* The example geometries, in the folder given on the command line. */
static const char* const example_names[] = {"square.cbg", "disk.cbg", "lshape.cbg",
                                            "square_hole.cbg", "naca0012.cbg", "feature.cbg"};
static const size_t example_count = sizeof example_names / sizeof example_names[0];

static int starts_with(const char* s, const char* prefix) {
    return strncmp(s, prefix, strlen(prefix)) == 0;
}

/* Names of loops and features: from the text, by calls, read back; a name that is none refused. */
static void test_names(cb_context* ctx) {
    static const char named[] = "crossblock 1\nrect 0 0 4 4 farfield\ncircle 2 2 1 24\n";
    static const double outer[] = {0, 0, 2, 0, 2, 2, 0, 2};
    cb_geometry* g = NULL;
    const char* name = NULL;
    CHECK(cb_geometry_parse(ctx, named, strlen(named), "named.cbg", CB_FORMAT_CBG, &g) == CB_OK);
    if (g) {
        CHECK(cb_geometry_loop_name(g, 0, &name) == CB_OK && name != NULL && strcmp(name, "farfield") == 0);
        CHECK(cb_geometry_loop_name(g, 1, &name) == CB_OK && name != NULL && strcmp(name, "loop_1") == 0);
        CHECK(cb_geometry_set_loop_name(g, 1, "cylinder") == CB_OK);
        CHECK(cb_geometry_loop_name(g, 1, &name) == CB_OK && name != NULL && strcmp(name, "cylinder") == 0);
        CHECK(cb_geometry_set_loop_name(g, 1, "farfield") == CB_ERR_USAGE);
        CHECK(strstr(cb_context_errmsg(ctx), "already loop 0's") != NULL);
        CHECK(cb_geometry_set_loop_name(g, 1, "nan") == CB_ERR_USAGE);
        CHECK(cb_geometry_feature_name(g, 0, &name) == CB_ERR_USAGE); /* it has no feature */
    }
    g = NULL;
    CHECK(cb_geometry_create(ctx, &g) == CB_OK);
    if (g) {
        CHECK(cb_geometry_add_loop(g, outer, 4, NULL) == CB_OK);
        CHECK(cb_geometry_set_loop_name(g, 0, "box") == CB_OK);
        CHECK(cb_geometry_set_feature_name(g, 0, "cut") == CB_ERR_USAGE);
        CHECK(cb_geometry_validate(g) == CB_OK);
        CHECK(cb_geometry_loop_name(g, 0, &name) == CB_OK && name != NULL && strcmp(name, "box") == 0);
    }
}

/* A triangulated surface from C arrays: a unit square of two triangles, to the geometry stage. */
static void test_surface(cb_context* ctx) {
    static const double xyz[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    static const int32_t triangles[] = {0, 1, 2, 0, 2, 3};
    static const int32_t bad[] = {0, 1, 2, 0, 2, 4};
    cb_geometry* g = NULL;
    cb_result* r = NULL;
    cb_options options;
    const int32_t* loop = NULL;
    const char* json = NULL;
    int32_t is_surface = 0, nv = 0, chi = 0, corners = 0, n = 0, n_c = 0;
    double angle = 0;
    CHECK(cb_context_set_surface_options(ctx, 0, 60) == CB_OK);
    CHECK(cb_geometry_from_triangles(ctx, xyz, 4, bad, 2, &g) == CB_ERR_GEOMETRY);
    CHECK(g == NULL);
    CHECK(starts_with(cb_context_errmsg(ctx), "geometry: error: triangle 1 uses point 4"));
    CHECK(cb_geometry_from_triangles(ctx, xyz, 4, triangles, 2, &g) == CB_OK);
    if (!g) return;
    CHECK(cb_geometry_is_surface(g, &is_surface) == CB_OK && is_surface == 1);
    CHECK(cb_geometry_surface_summary(g, &nv, NULL, &chi, NULL, NULL, NULL, NULL) == CB_OK);
    CHECK(nv == 4 && chi == 1);
    CHECK(cb_geometry_counts(g, NULL, NULL, &corners, NULL) == CB_OK && corners == 4);
    CHECK(cb_geometry_surface_corner(g, 0, NULL, NULL, NULL, &angle, &n_c) == CB_OK);
    CHECK(angle > 89.999 && angle < 90.001 && n_c == 1);
    CHECK(cb_geometry_surface_loop(g, 0, &loop, &n) == CB_OK && n == 4 && loop[0] == 0);
    cb_options_init(&options, sizeof options);
    CHECK(cb_decompose(ctx, g, &options, &r) == CB_ERR_NOT_IMPLEMENTED); /* the mesh stage */
    options.until = CB_STAGE_GEOMETRY;
    CHECK(cb_decompose(ctx, g, &options, &r) == CB_OK);
    CHECK(cb_result_report(r, &json, NULL) == CB_OK && json != NULL && strstr(json, "\"chi\": 1") != NULL);
}

static void test_parse_and_views(cb_context* ctx) {
    cb_geometry* g = NULL;
    int32_t loops = -1, features = -1, corners = -1, metric = -1;
    double area = 0, size = 0;
    const double* xy = NULL;
    int32_t n = 0;
    int32_t i;
    double twice_area = 0;

    CHECK(cb_geometry_parse(ctx, square_with_hole, sizeof square_with_hole - 1, "hole.cbg",
                            CB_FORMAT_AUTO, &g) == CB_OK);
    CHECK(g != NULL);
    if (!g) return;
    CHECK(strcmp(cb_context_errmsg(ctx), "") == 0);
    CHECK(cb_geometry_counts(g, &loops, &features, &corners, &metric) == CB_OK);
    CHECK(loops == 2);
    CHECK(features == 0);
    CHECK(corners == 8); /* four convex outside, four re-entrant on the hole */
    CHECK(metric == 0);
    CHECK(cb_geometry_measures(g, &area, &size) == CB_OK);
    CHECK(area == 3.0);
    CHECK(size == 0.25);

    /* The outer loop comes first and runs counter-clockwise. */
    CHECK(cb_geometry_loop(g, 0, &xy, &n) == CB_OK);
    CHECK(n == 4);
    for (i = 0; i < n; ++i) {
        int32_t j = (i + 1) % n;
        twice_area += xy[2 * i] * xy[2 * j + 1] - xy[2 * j] * xy[2 * i + 1];
    }
    CHECK(twice_area == 8.0);
    CHECK(cb_geometry_loop(g, 2, &xy, &n) == CB_ERR_USAGE);
}

static void test_decompose_and_report(cb_context* ctx) {
    cb_geometry* g = NULL;
    cb_result* r = NULL;
    cb_options options;
    int32_t stage = -1;
    const char* json = NULL;
    const char* svg = NULL;
    size_t length = 0;

    CHECK(cb_geometry_parse(ctx, square_with_hole, sizeof square_with_hole - 1, "hole.cbg",
                            CB_FORMAT_CBG, &g) == CB_OK);
    CHECK(cb_options_init(&options, sizeof options) == CB_OK);
    CHECK(options.struct_size == sizeof options);
    CHECK(options.until == CB_STAGE_MESH);
    options.until = CB_STAGE_GEOMETRY;
    CHECK(cb_decompose(ctx, g, &options, &r) == CB_OK);
    CHECK(r != NULL);
    if (!r) return;
    CHECK(cb_result_stage(r, &stage) == CB_OK);
    CHECK(stage == CB_STAGE_GEOMETRY);
    CHECK(cb_result_report(r, &json, &length) == CB_OK);
    CHECK(json != NULL);
    if (json) {
        CHECK(strlen(json) == length);
        CHECK(json[0] == '{');
        CHECK(strstr(json, "\"status\": \"ok\"") != NULL);
        CHECK(strstr(json, "\"crossblock_version\": \"" CB_VERSION_STRING "\"") != NULL);
        CHECK(strstr(json, "\"input\": \"hole.cbg\"") != NULL);
        CHECK(strstr(json, "\"loops\": 2") != NULL);
        CHECK(strstr(json, "\"arena_peak_bytes\": ") != NULL);
    }
    CHECK(cb_result_svg(r, &svg, &length) == CB_OK);
    CHECK(svg != NULL && starts_with(svg, "<svg"));

    /* The layout, divisions and mesh stages run in the fixed buffer too. */
    options.until = CB_STAGE_LAYOUT;
    CHECK(cb_decompose(ctx, g, &options, &r) == CB_OK);
    CHECK(r != NULL && cb_result_stage(r, &stage) == CB_OK && stage == CB_STAGE_LAYOUT);
    options.until = CB_STAGE_DIVISIONS;
    CHECK(cb_decompose(ctx, g, &options, &r) == CB_OK);
    CHECK(r != NULL && cb_result_stage(r, &stage) == CB_OK && stage == CB_STAGE_DIVISIONS);
    options.until = CB_STAGE_MESH;
    CHECK(cb_decompose(ctx, g, &options, &r) == CB_OK);
    CHECK(r != NULL && cb_result_stage(r, &stage) == CB_OK && stage == CB_STAGE_MESH);
    /* NULL options are the defaults: every stage, the mesh last. */
    r = NULL;
    CHECK(cb_decompose(ctx, g, NULL, &r) == CB_OK);
    CHECK(r != NULL && cb_result_stage(r, &stage) == CB_OK && stage == CB_STAGE_MESH);
}

static void test_parse_error(cb_context* ctx) {
    cb_geometry* g = (cb_geometry*)&g;
    int32_t line = 0, column = 0;
    int64_t offset = -1;
    const char* message;

    CHECK(cb_geometry_parse(ctx, bad_text, sizeof bad_text - 1, "bad.cbg", CB_FORMAT_AUTO, &g) ==
          CB_ERR_PARSE);
    CHECK(g == NULL);
    message = cb_context_errmsg(ctx);
    CHECK(starts_with(message, "bad.cbg:3:7: error: "));
    CHECK(strstr(message, "zero") != NULL); /* it quotes the bad token */
    CHECK(cb_context_error_location(ctx, &line, &column, &offset) == CB_OK);
    CHECK(line == 3);
    CHECK(column == 7);
    CHECK(offset == (int64_t)(strstr(bad_text, "zero") - bad_text));
}

static void test_built_geometry(cb_context* ctx) {
    /* Clockwise on purpose: the library turns the outer loop counter-clockwise. */
    static const double outer[] = {0, 0, 0, 1, 2, 1, 2, 0};
    static const int32_t marked[] = {0, 0, 0, 0};
    cb_geometry* g = NULL;
    const double* xy = NULL;
    int32_t n = 0, loops = 0;
    double area = 0;

    CHECK(cb_geometry_create(ctx, &g) == CB_OK);
    if (!g) return;
    CHECK(cb_geometry_validate(g) == CB_ERR_GEOMETRY); /* no loop yet */
    CHECK(starts_with(cb_context_errmsg(ctx), "geometry: error: "));
    CHECK(cb_geometry_add_loop(g, outer, 4, marked) == CB_OK);
    CHECK(cb_geometry_set_size(g, 0.1) == CB_OK);
    CHECK(cb_geometry_validate(g) == CB_OK);
    CHECK(cb_geometry_counts(g, &loops, NULL, NULL, NULL) == CB_OK);
    CHECK(loops == 1);
    CHECK(cb_geometry_measures(g, &area, NULL) == CB_OK);
    CHECK(area == 2.0);
    CHECK(cb_geometry_loop(g, 0, &xy, &n) == CB_OK);
    CHECK(n == 4);
}

static void test_write_round_trip(cb_context* ctx) {
    cb_geometry* g = NULL;
    cb_geometry* back = NULL;
    const char* text = NULL;
    size_t length = 0;
    const double* a = NULL;
    const double* b = NULL;
    int32_t na = 0, nb = 0;

    CHECK(cb_geometry_parse(ctx, square_with_hole, sizeof square_with_hole - 1, "hole.cbg",
                            CB_FORMAT_AUTO, &g) == CB_OK);
    if (!g) return;
    CHECK(cb_geometry_write(g, &text, &length) == CB_OK);
    if (!text) return;
    CHECK(cb_geometry_parse(ctx, text, length, "copy.cbg", CB_FORMAT_AUTO, &back) == CB_OK);
    if (!back) return;
    CHECK(cb_geometry_loop(g, 1, &a, &na) == CB_OK);
    CHECK(cb_geometry_loop(back, 1, &b, &nb) == CB_OK);
    CHECK(na == nb);
    CHECK(na > 0 && memcmp(a, b, (size_t)na * 2 * sizeof(double)) == 0);
}

static void test_examples(cb_context* ctx, const char* folder) {
    size_t i;
    for (i = 0; i < example_count; ++i) {
        char path[1024];
        cb_geometry* g = NULL;
        cb_result* r = NULL;
        cb_options options;
        int32_t loops = 0;
        const char* json = NULL;
        cb_status s;

        sprintf(path, "%.900s/%s", folder, example_names[i]);
        s = cb_geometry_load(ctx, path, &g);
        if (s != CB_OK) fprintf(stderr, "c_api: %s\n", cb_context_errmsg(ctx));
        CHECK(s == CB_OK);
        if (s != CB_OK) continue;
        CHECK(cb_geometry_counts(g, &loops, NULL, NULL, NULL) == CB_OK);
        CHECK(loops >= 1);
        cb_options_init(&options, sizeof options);
        options.until = CB_STAGE_GEOMETRY;
        CHECK(cb_decompose(ctx, g, &options, &r) == CB_OK);
        CHECK(r != NULL && cb_result_report(r, &json, NULL) == CB_OK);
        CHECK(json != NULL && strstr(json, "\"status\": \"ok\"") != NULL);
        /* Each file in a fresh arena: reset forgets everything, the buffer is reused. */
        CHECK(cb_context_reset(ctx) == CB_OK);
    }
}

static void test_out_of_memory(void) {
    static unsigned char small[CB_CONTEXT_OVERHEAD + 512];
    cb_context* ctx = NULL;
    cb_geometry* g = NULL;
    size_t failed_request = 0;
    static const char tiny[] = "crossblock 1\nrect 0 0 1 1\n";

    CHECK(cb_context_create_fixed(small, 16, &ctx) == CB_ERR_NOMEM);
    CHECK(ctx == NULL);
    CHECK(cb_context_create_fixed(small, sizeof small, &ctx) == CB_OK);
    if (!ctx) return;
    CHECK(cb_geometry_parse(ctx, square_with_hole, sizeof square_with_hole - 1, "hole.cbg",
                            CB_FORMAT_AUTO, &g) == CB_ERR_NOMEM);
    CHECK(g == NULL);
    CHECK(cb_context_memory(ctx, NULL, NULL, NULL, &failed_request) == CB_OK);
    CHECK(failed_request > 0);
    CHECK(strstr(cb_context_errmsg(ctx), "out of memory") != NULL);
    CHECK(cb_context_reset(ctx) == CB_OK);
    CHECK(cb_context_memory(ctx, NULL, NULL, NULL, &failed_request) == CB_OK);
    CHECK(failed_request == 0);
    /* Still NOMEM or OK for a smaller input, never anything else. */
    {
        cb_status s = cb_geometry_parse(ctx, tiny, sizeof tiny - 1, "tiny.cbg", CB_FORMAT_AUTO, &g);
        CHECK(s == CB_OK || s == CB_ERR_NOMEM);
    }
    cb_context_destroy(ctx);
}

/* Loads folder/name into ctx and decomposes it until the given stage; NULL on failure. */
static cb_result* decompose_file(cb_context* ctx, const char* folder, const char* name, int32_t until) {
    char path[1024];
    cb_geometry* g = NULL;
    cb_result* r = NULL;
    cb_options options;
    sprintf(path, "%.900s/%s", folder, name);
    if (cb_geometry_load(ctx, path, &g) != CB_OK) {
        fprintf(stderr, "c_api: %s\n", cb_context_errmsg(ctx));
        return NULL;
    }
    cb_options_init(&options, sizeof options);
    options.until = until;
    if (cb_decompose(ctx, g, &options, &r) != CB_OK) {
        fprintf(stderr, "c_api: %s: %s\n", name, cb_context_errmsg(ctx));
        return NULL;
    }
    return r;
}

/* check(r, name) on every example decomposed until the stage, resetting ctx after each. */
static void check_examples(cb_context* ctx, const char* folder, int32_t until,
                           void (*check)(const cb_result* r, const char* name)) {
    size_t i;
    for (i = 0; i < example_count; ++i) {
        cb_result* r = decompose_file(ctx, folder, example_names[i], until);
        CHECK(r != NULL);
        if (r) check(r, example_names[i]);
        CHECK(cb_context_reset(ctx) == CB_OK);
    }
}

/* Poincare-Hopf (design section 5) from the accessors: -sum k + sum (2 - n_c) == 4 chi. */
static int poincare_hopf_holds(const cb_result* r) {
    int32_t ns = 0, nc = 0, chi = 0, i, k, n_c, sum = 0;
    if (cb_result_field_counts(r, &ns, &nc, &chi) != CB_OK) return 0;
    for (i = 0; i < ns; ++i) {
        if (cb_result_singularity(r, i, &k, NULL, NULL, NULL, NULL) != CB_OK) return 0;
        sum -= k;
    }
    for (i = 0; i < nc; ++i) {
        if (cb_result_field_corner(r, i, NULL, NULL, &n_c) != CB_OK) return 0;
        sum += 2 - n_c;
    }
    return sum == 4 * chi;
}

/* The cross-field accessors: usage before the stage, values, ranges, NULL outs. */
static void test_field(const char* folder) {
    cb_context* ctx = NULL;
    cb_result* r;
    int32_t ns = -7, nc = -7, chi = -7, i, k = 99, t = 99, v = 99, n_c = 99, nv = 0, nt = 0, n1 = 0;
    double x = 99, y = 99, z = 99, angle = 99;
    const double* theta = NULL;
    const double* frames = NULL;
    const double* xy = NULL;
    const int32_t* tri = NULL;

    /* A heap context: fields of the examples need more than the static megabyte. */
    CHECK(cb_context_create(NULL, NULL, NULL, &ctx) == CB_OK);
    if (!ctx) return;

    /* Before the field stage: CB_ERR_USAGE with a message, outs left alone. */
    r = decompose_file(ctx, folder, "square.cbg", CB_STAGE_TRIANGULATE);
    CHECK(r != NULL);
    if (r) {
        CHECK(cb_result_field_counts(r, &ns, &nc, &chi) == CB_ERR_USAGE);
        CHECK(ns == -7 && nc == -7 && chi == -7);
        CHECK(strstr(cb_context_errmsg(ctx), "field stage") != NULL);
        CHECK(cb_result_singularity(r, 0, &k, &x, &y, &z, &t) == CB_ERR_USAGE);
        CHECK(k == 99 && t == 99 && x == 99);
        CHECK(cb_result_field_corner(r, 0, &v, &angle, &n_c) == CB_ERR_USAGE);
        CHECK(v == 99 && n_c == 99);
        CHECK(cb_result_crosses(r, &theta, &frames, &nv) == CB_ERR_USAGE);
        CHECK(theta == NULL && frames == NULL && nv == 0);
    }
    CHECK(cb_result_field_counts(NULL, &ns, &nc, &chi) == CB_ERR_USAGE);
    CHECK(cb_result_singularity(NULL, 0, &k, &x, &y, &z, &t) == CB_ERR_USAGE);
    CHECK(cb_result_field_corner(NULL, 0, &v, &angle, &n_c) == CB_ERR_USAGE);
    CHECK(cb_result_crosses(NULL, &theta, &frames, &nv) == CB_ERR_USAGE);

    /* The square: no singularity, four corners of 90 degrees with n_c = 1, chi = 1. */
    r = decompose_file(ctx, folder, "square.cbg", CB_STAGE_FIELD);
    CHECK(r != NULL);
    if (r) {
        CHECK(cb_result_field_counts(r, &ns, &nc, &chi) == CB_OK);
        CHECK(ns == 0);
        CHECK(chi == 1);
        CHECK(cb_result_triangles(r, &xy, &nv, &tri, &nt) == CB_OK);
        for (i = 0; i < nc; ++i) {
            CHECK(cb_result_field_corner(r, i, &v, &angle, &n_c) == CB_OK);
            CHECK(v >= 0 && v < nv);
            if (n_c == 1 && v >= 0 && v < nv) {
                ++n1;
                CHECK(angle > 89.999 && angle < 90.001);
                CHECK((xy[2 * v] == 0 || xy[2 * v] == 1) && (xy[2 * v + 1] == 0 || xy[2 * v + 1] == 1));
            }
        }
        CHECK(nc == 4 && n1 == 4);
        CHECK(cb_result_singularity(r, 0, &k, &x, &y, &z, &t) == CB_ERR_USAGE);
        CHECK(strstr(cb_context_errmsg(ctx), "out of range") != NULL);
        CHECK(cb_result_field_corner(r, 4, &v, &angle, &n_c) == CB_ERR_USAGE);
        CHECK(cb_result_field_corner(r, -1, &v, &angle, &n_c) == CB_ERR_USAGE);
        /* Any out may be NULL. */
        CHECK(cb_result_field_counts(r, NULL, NULL, NULL) == CB_OK);
        CHECK(cb_result_field_corner(r, 0, NULL, NULL, NULL) == CB_OK);
        CHECK(cb_result_crosses(r, NULL, NULL, NULL) == CB_OK);
        CHECK(strcmp(cb_context_errmsg(ctx), "") == 0);
        CHECK(poincare_hopf_holds(r));
    }

    /* The disk: four 3-valent singularities inside it, at triangle centroids. */
    r = decompose_file(ctx, folder, "disk.cbg", CB_STAGE_FIELD);
    CHECK(r != NULL);
    if (r) {
        CHECK(cb_result_field_counts(r, &ns, &nc, &chi) == CB_OK);
        CHECK(ns == 4);
        CHECK(chi == 1);
        CHECK(cb_result_triangles(r, &xy, &nv, &tri, &nt) == CB_OK);
        for (i = 0; i < ns; ++i) {
            CHECK(cb_result_singularity(r, i, &k, &x, &y, &z, &t) == CB_OK);
            CHECK(k == -1);
            CHECK(x * x + y * y < 1);
            CHECK(z == 0);
            CHECK(t >= 0 && t < nt);
            if (t >= 0 && t < nt) {
                const int32_t* c = tri + 3 * t;
                double cx = (xy[2 * c[0]] + xy[2 * c[1]] + xy[2 * c[2]]) / 3;
                double cy = (xy[2 * c[0] + 1] + xy[2 * c[1] + 1] + xy[2 * c[2] + 1]) / 3;
                CHECK(x > cx - 1e-12 && x < cx + 1e-12 && y > cy - 1e-12 && y < cy + 1e-12);
            }
        }
        CHECK(cb_result_singularity(r, 4, &k, &x, &y, &z, &t) == CB_ERR_USAGE);
        CHECK(cb_result_singularity(r, 0, NULL, NULL, NULL, NULL, NULL) == CB_OK);
        CHECK(cb_result_crosses(r, &theta, &frames, &nv) == CB_OK);
        CHECK(theta != NULL && frames != NULL && nv > 0);
        if (theta && frames) {
            int ok = 1;
            for (i = 0; i < nv; ++i) {
                const double* f = frames + 9 * i;
                ok = ok && theta[i] >= 0 && theta[i] < 1.5707963267948966;
                ok = ok && f[0] == 1 && f[1] == 0 && f[2] == 0 && f[3] == 0 && f[4] == 1 && f[5] == 0 &&
                     f[6] == 0 && f[7] == 0 && f[8] == 1;
            }
            CHECK(ok);
        }
        CHECK(poincare_hopf_holds(r));
    }

    /* The square with a circular hole: an annulus (chi = 0), four 5-valent singularities. */
    r = decompose_file(ctx, folder, "square_hole.cbg", CB_STAGE_FIELD);
    CHECK(r != NULL);
    if (r) {
        int32_t plus = 0;
        CHECK(cb_result_field_counts(r, &ns, &nc, &chi) == CB_OK);
        CHECK(chi == 0);
        for (i = 0; i < ns; ++i) {
            CHECK(cb_result_singularity(r, i, &k, NULL, NULL, NULL, NULL) == CB_OK);
            plus += k == 1;
        }
        CHECK(ns == 4 && plus == 4);
        CHECK(poincare_hopf_holds(r));
    }
    cb_context_destroy(ctx);
}

/* The nodes an entry 2 * arc + reversed of a block side starts and ends at; -1 if not an arc. */
static int32_t entry_node(const cb_result* r, int32_t entry, int at_end) {
    int32_t from = -1, to = -1;
    if (cb_result_layout_arc(r, entry / 2, NULL, NULL, &from, &to, NULL, NULL) != CB_OK) return -1;
    return (entry % 2 == 1) == (at_end != 0) ? from : to;
}

/* Whether a polyline point is exactly where a node is. */
static int at_node(const cb_result* r, int32_t node, const double* p) {
    double x = 0, y = 0;
    if (cb_result_layout_node(r, node, NULL, &x, &y, NULL, NULL) != CB_OK) return 0;
    return p[0] == x && p[1] == y;
}

/* A valid layout seen from C: nodes and arcs in range and joined, each block's four sides
   chaining node to node from corners[s] to corners[(s + 1) % 4], the sides tiling one array
   (the block_arcs), every arc on the block sides it has in the domain, areas summing. */
static void check_layout(const cb_result* r, const char* name) {
    int32_t nodes = -1, arcs = -1, blocks = -1, separatrices = -1, t_junctions = -1;
    int32_t i, s, e, loops = 0, features = 0, singularities = 0, field_corners = 0;
    int32_t bad_nodes = 0, bad_arcs = 0, bad_chains = 0, bad_uses = 0, bad_tiles = 0;
    int32_t* uses; /* per arc: +1 forward, +100 backward */
    const int32_t* lowest = NULL;
    size_t entries = 0, expected = 0;
    double area_sum = 0, domain_area = 0;
    const cb_geometry* g = NULL;

    CHECK(cb_result_layout_counts(r, &nodes, &arcs, &blocks, &separatrices, &t_junctions) == CB_OK);
    CHECK(nodes > 0 && arcs > 0 && blocks > 0 && separatrices >= 0 && t_junctions >= 0);
    CHECK(t_junctions <= separatrices);
    CHECK(cb_result_field_counts(r, &singularities, &field_corners, NULL) == CB_OK);
    CHECK(cb_result_geometry(r, &g) == CB_OK);
    CHECK(cb_geometry_counts(g, &loops, &features, NULL, NULL) == CB_OK);
    CHECK(cb_geometry_measures(g, &domain_area, NULL) == CB_OK);
    if (nodes <= 0 || arcs <= 0 || blocks <= 0) return;

    for (i = 0; i < nodes; ++i) {
        int32_t kind = -1, ref = -1;
        double z = 1;
        if (cb_result_layout_node(r, i, &kind, NULL, NULL, &z, &ref) != CB_OK || z != 0) ++bad_nodes;
        else if (kind == CB_NODE_SINGULARITY) bad_nodes += ref < 0 || ref >= singularities;
        else if (kind == CB_NODE_CORNER) bad_nodes += ref < 0 || ref >= field_corners;
        else if (kind == CB_NODE_LANDING || kind == CB_NODE_T_JUNCTION) bad_nodes += ref < 0 || ref >= separatrices;
        else ++bad_nodes;
    }
    for (i = 0; i < arcs; ++i) {
        int32_t kind = -1, ref = -1, from = -1, to = -1, n = 0, refs;
        const double* xy = NULL;
        if (cb_result_layout_arc(r, i, &kind, &ref, &from, &to, &xy, &n) != CB_OK) {
            ++bad_arcs;
            continue;
        }
        refs = kind == CB_ARC_BOUNDARY ? loops : kind == CB_ARC_FEATURE ? features
               : kind == CB_ARC_INTERIOR ? separatrices : -1;
        if (ref < 0 || ref >= refs || from < 0 || from >= nodes || to < 0 || to >= nodes || n < 2 || !xy ||
            !at_node(r, from, xy) || !at_node(r, to, xy + 2 * (n - 1)))
            ++bad_arcs;
        expected += kind == CB_ARC_BOUNDARY ? 1 : 2;
    }
    uses = (int32_t*)calloc((size_t)arcs, sizeof *uses);
    if (!uses) return;
    for (i = 0; i < blocks; ++i) {
        int32_t corners[4] = {-1, -1, -1, -1};
        double area = 0;
        CHECK(cb_result_block(r, i, corners, &area) == CB_OK);
        CHECK(area > 0);
        area_sum += area;
        for (s = 0; s < 4; ++s) {
            const int32_t* side = NULL;
            int32_t n = 0, node = corners[s];
            CHECK(corners[s] >= 0 && corners[s] < nodes);
            if (cb_result_block_side(r, i, s, &side, &n) != CB_OK || n < 1 || !side) {
                ++bad_chains;
                continue;
            }
            if (!lowest || side < lowest) lowest = side;
            entries += (size_t)n;
            for (e = 0; e < n; ++e) {
                if (side[e] < 0 || side[e] >= 2 * arcs || entry_node(r, side[e], 0) != node) {
                    ++bad_chains;
                    break;
                }
                node = entry_node(r, side[e], 1);
                uses[side[e] / 2] += side[e] % 2 ? 100 : 1;
            }
            if (node != corners[(s + 1) % 4]) ++bad_chains;
        }
    }
    /* The sides are consecutive pieces of one array of `entries` entries: each side starts
       where another ends, or at the lowest address. */
    for (i = 0; i < blocks; ++i)
        for (s = 0; s < 4; ++s) {
            const int32_t* side = NULL;
            int32_t n = 0, j, t, found = 0;
            if (cb_result_block_side(r, i, s, &side, &n) != CB_OK) continue;
            if (side == lowest) continue;
            for (j = 0; j < blocks && !found; ++j)
                for (t = 0; t < 4 && !found; ++t) {
                    const int32_t* other = NULL;
                    int32_t m = 0;
                    if (cb_result_block_side(r, j, t, &other, &m) == CB_OK && other + m == side) found = 1;
                }
            bad_tiles += !found;
            bad_tiles += side + n > lowest + entries;
        }
    for (i = 0; i < arcs; ++i) {
        int32_t kind = -1;
        cb_result_layout_arc(r, i, &kind, NULL, NULL, NULL, NULL, NULL);
        /* A boundary arc has the domain on its left: one block runs it forward. Interior and
           feature arcs have a block on each side, running them in opposite directions. */
        bad_uses += uses[i] != (kind == CB_ARC_BOUNDARY ? 1 : 101);
    }
    free(uses);
    if (bad_nodes || bad_arcs || bad_chains || bad_uses || bad_tiles || entries != expected)
        fprintf(stderr, "c_api: %s: bad nodes %d, arcs %d, chains %d, uses %d, tiles %d; %d entries, %d expected\n",
                name, (int)bad_nodes, (int)bad_arcs, (int)bad_chains, (int)bad_uses, (int)bad_tiles,
                (int)entries, (int)expected);
    CHECK(bad_nodes == 0);
    CHECK(bad_arcs == 0);
    CHECK(bad_chains == 0);
    CHECK(bad_uses == 0);
    CHECK(bad_tiles == 0);
    CHECK(entries == expected);
    CHECK(area_sum > domain_area * (1 - 1e-9) && area_sum < domain_area * (1 + 1e-9));
    CHECK(nodes - arcs + blocks + loops == 2); /* Euler, for a connected planar graph */
}

/* The layout accessors: usage before the stage, values, ranges, NULL outs. */
static void test_layout(const char* folder) {
    cb_context* ctx = NULL;
    cb_result* r;
    int32_t nodes = -7, arcs = -7, blocks = -7, seps = -7, tj = -7, kind = 99, ref = 99, from = 99, to = 99;
    int32_t n = 99, corners[4] = {99, 99, 99, 99};
    double x = 99, y = 99, z = 99, area = 99;
    const double* xy = NULL;
    const int32_t* side = NULL;

    CHECK(cb_context_create(NULL, NULL, NULL, &ctx) == CB_OK);
    if (!ctx) return;

    /* Before the layout stage: CB_ERR_USAGE with a message naming the call, outs left alone. */
    r = decompose_file(ctx, folder, "square.cbg", CB_STAGE_FIELD);
    CHECK(r != NULL);
    if (r) {
        CHECK(cb_result_layout_counts(r, &nodes, &arcs, &blocks, &seps, &tj) == CB_ERR_USAGE);
        CHECK(strstr(cb_context_errmsg(ctx), "cb_result_layout_counts") != NULL);
        CHECK(strstr(cb_context_errmsg(ctx), "layout stage") != NULL);
        CHECK(nodes == -7 && arcs == -7 && blocks == -7 && seps == -7 && tj == -7);
        CHECK(cb_result_layout_node(r, 0, &kind, &x, &y, &z, &ref) == CB_ERR_USAGE);
        CHECK(kind == 99 && ref == 99 && x == 99 && y == 99 && z == 99);
        CHECK(cb_result_layout_arc(r, 0, &kind, &ref, &from, &to, &xy, &n) == CB_ERR_USAGE);
        CHECK(from == 99 && to == 99 && xy == NULL && n == 99);
        CHECK(cb_result_block(r, 0, corners, &area) == CB_ERR_USAGE);
        CHECK(corners[0] == 99 && corners[3] == 99 && area == 99);
        CHECK(cb_result_block_side(r, 0, 0, &side, &n) == CB_ERR_USAGE);
        CHECK(strstr(cb_context_errmsg(ctx), "cb_result_block_side") != NULL);
        CHECK(side == NULL && n == 99);
    }
    CHECK(cb_result_layout_counts(NULL, &nodes, &arcs, &blocks, &seps, &tj) == CB_ERR_USAGE);
    CHECK(cb_result_layout_node(NULL, 0, &kind, &x, &y, &z, &ref) == CB_ERR_USAGE);
    CHECK(cb_result_layout_arc(NULL, 0, &kind, &ref, &from, &to, &xy, &n) == CB_ERR_USAGE);
    CHECK(cb_result_block(NULL, 0, corners, &area) == CB_ERR_USAGE);
    CHECK(cb_result_block_side(NULL, 0, 0, &side, &n) == CB_ERR_USAGE);

    /* Every example: a consistent layout. */
    check_examples(ctx, folder, CB_STAGE_LAYOUT, check_layout);

    /* The square is one block; ranges and NULL outs on it. */
    r = decompose_file(ctx, folder, "square.cbg", CB_STAGE_LAYOUT);
    CHECK(r != NULL);
    if (r) {
        CHECK(cb_result_layout_counts(r, &nodes, &arcs, &blocks, &seps, &tj) == CB_OK);
        CHECK(nodes == 4 && arcs == 4 && blocks == 1 && seps == 0 && tj == 0);
        CHECK(cb_result_block(r, 0, corners, &area) == CB_OK);
        CHECK(area > 1 - 1e-12 && area < 1 + 1e-12);
        kind = ref = n = 99;
        CHECK(cb_result_layout_node(r, nodes, &kind, &x, &y, &z, &ref) == CB_ERR_USAGE);
        CHECK(strstr(cb_context_errmsg(ctx), "index 4 out of range: the layout has 4 nodes") != NULL);
        CHECK(cb_result_layout_node(r, -1, &kind, &x, &y, &z, &ref) == CB_ERR_USAGE);
        CHECK(kind == 99 && ref == 99);
        CHECK(cb_result_layout_arc(r, arcs, &kind, &ref, &from, &to, &xy, &n) == CB_ERR_USAGE);
        CHECK(strstr(cb_context_errmsg(ctx), "out of range: the layout has 4 arcs") != NULL);
        CHECK(cb_result_layout_arc(r, -1, &kind, &ref, &from, &to, &xy, &n) == CB_ERR_USAGE);
        CHECK(n == 99);
        corners[0] = 99;
        CHECK(cb_result_block(r, 1, corners, &area) == CB_ERR_USAGE);
        CHECK(strstr(cb_context_errmsg(ctx), "index 1 out of range: the layout has 1 blocks") != NULL);
        CHECK(corners[0] == 99);
        side = NULL;
        CHECK(cb_result_block_side(r, 1, 0, &side, &n) == CB_ERR_USAGE);
        CHECK(cb_result_block_side(r, 0, 4, &side, &n) == CB_ERR_USAGE);
        CHECK(strstr(cb_context_errmsg(ctx), "side 4 out of range") != NULL);
        CHECK(cb_result_block_side(r, 0, -1, &side, &n) == CB_ERR_USAGE);
        CHECK(side == NULL && n == 99);
        CHECK(cb_result_layout_counts(r, NULL, NULL, NULL, NULL, NULL) == CB_OK);
        CHECK(strcmp(cb_context_errmsg(ctx), "") == 0);
        CHECK(cb_result_layout_node(r, 0, NULL, NULL, NULL, NULL, NULL) == CB_OK);
        CHECK(cb_result_layout_arc(r, 0, NULL, NULL, NULL, NULL, NULL, NULL) == CB_OK);
        CHECK(cb_result_block(r, 0, NULL, NULL) == CB_OK);
        CHECK(cb_result_block_side(r, 0, 3, NULL, NULL) == CB_OK);
        CHECK(cb_result_block_side(r, 0, 3, &side, &n) == CB_OK);
        CHECK(side != NULL && n == 1);
    }
    cb_context_destroy(ctx);
}

/* Valid divisions seen from C: every block a grid (opposite sides' sums equal) or a transition
   block (each pair differing by one), its side sums those of its arcs, loops and features
   with n >= 1, rounded the target rounded, and the summary's counts agreeing. */

/* The cost of n divisions on a segment of the target t, as the header words it: r + 1/r - 2
   at r = n / t for the corners 1, floor t, ceil t and t 2^k rounded (k = -6 .. 6, those
   above 1), straight between them and past the last one, 2 t at n = 0. */
static double ref_cost(double t, int64_t n) {
    int64_t corners[20];
    int count = 0, i, k;
    double wanted[15];
    wanted[0] = floor(t);
    wanted[1] = ceil(t);
    for (k = -6; k <= 6; ++k) wanted[k + 8] = round(ldexp(t, k));
    corners[count++] = 0;
    corners[count++] = 1;
    for (i = 0; i < 15; ++i) {
        int seen = 0, m;
        if (!(wanted[i] > 1 && wanted[i] < 4e18)) continue;
        for (m = 0; m < count; ++m) seen |= corners[m] == (int64_t)wanted[i];
        if (!seen) corners[count++] = (int64_t)wanted[i];
    }
    for (i = 1; i < count; ++i) /* insertion sort */
        for (k = i; k > 0 && corners[k] < corners[k - 1]; --k) {
            int64_t swap = corners[k];
            corners[k] = corners[k - 1];
            corners[k - 1] = swap;
        }
    for (k = 1; k + 1 < count && corners[k] < n; ++k) {
    }
    {
        double a = (double)corners[k - 1], b = (double)corners[k];
        double ca = a == 0 ? 2 * t : a / t + t / a - 2, cb = b / t + t / b - 2;
        return ca + (cb - ca) * ((double)n - a) / (b - a);
    }
}

static void check_divisions(const cb_result* r, const char* name) {
    int32_t arcs = 0, blocks = 0, status = -1, transitions = -1, zeros = -1, i, s, e;
    int32_t bad_arcs = 0, bad_sides = 0, bad_templates = 0, flagged = 0, zero_arcs = 0;
    double objective = -1, bound = -1, sum = 0;
    int64_t nodes = -1;

    CHECK(cb_result_layout_counts(r, NULL, &arcs, &blocks, NULL, NULL) == CB_OK);
    CHECK(cb_result_divisions_summary(r, &status, &objective, &bound, &nodes, &transitions, &zeros) == CB_OK);
    CHECK(status == CB_DIVISIONS_OPTIMAL || status == CB_DIVISIONS_FEASIBLE);
    CHECK(nodes >= 0 && transitions >= 0 && zeros >= 0);
    CHECK(bound <= objective + 1e-9 * (objective > 1 ? objective : 1));
    for (i = 0; i < arcs; ++i) {
        int32_t kind = -1, rounded = -1, n = -1;
        double target = -1;
        if (cb_result_segment_divisions(r, i, &target, &rounded, &n) != CB_OK ||
            cb_result_layout_arc(r, i, &kind, NULL, NULL, NULL, NULL, NULL) != CB_OK || !(target > 0) || n < 0 ||
            rounded != (int32_t)(target + 0.5) || (kind != CB_ARC_INTERIOR && n < 1 && !(target < 0.5))) {
            ++bad_arcs;
            continue;
        }
        zero_arcs += n == 0;
        sum += ref_cost(target, n);
    }
    for (i = 0; i < blocks; ++i) {
        int32_t sides[4] = {-1, -1, -1, -1}, transition = -1, d02, d13;
        if (cb_result_block_divisions(r, i, sides, &transition) != CB_OK) {
            ++bad_sides;
            continue;
        }
        for (s = 0; s < 4; ++s) {
            const int32_t* side = NULL;
            int32_t n = 0, total = 0;
            if (cb_result_block_side(r, i, s, &side, &n) != CB_OK) {
                ++bad_sides;
                continue;
            }
            for (e = 0; e < n; ++e) {
                int32_t k = -1;
                cb_result_segment_divisions(r, side[e] / 2, NULL, NULL, &k);
                total += k;
            }
            bad_sides += total != sides[s];
        }
        d02 = sides[0] > sides[2] ? sides[0] - sides[2] : sides[2] - sides[0];
        d13 = sides[1] > sides[3] ? sides[1] - sides[3] : sides[3] - sides[1];
        if (transition == 1) {
            ++flagged;
            bad_templates += d02 != 1 || d13 != 1 || sides[0] < 2 || sides[1] < 2 || sides[2] < 2 || sides[3] < 2;
        } else {
            bad_templates += transition != 0 || d02 != 0 || d13 != 0;
        }
    }
    if (bad_arcs || bad_sides || bad_templates)
        fprintf(stderr, "c_api: %s: bad arcs %d, sides %d, templates %d\n", name, (int)bad_arcs, (int)bad_sides,
                (int)bad_templates);
    CHECK(bad_arcs == 0);
    CHECK(bad_sides == 0);
    CHECK(bad_templates == 0);
    CHECK(flagged == transitions);
    CHECK(zero_arcs == zeros);
    CHECK(sum > objective - 1e-9 * (sum > 1 ? sum : 1) && sum < objective + 1e-9 * (sum > 1 ? sum : 1));
}

/* The divisions accessors: usage before the stage, values, ranges, NULL outs. */
static void test_divisions(const char* folder) {
    cb_context* ctx = NULL;
    cb_result* r;
    int32_t status = 99, transitions = 99, zeros = 99, rounded = 99, n = 99, transition = 99;
    int32_t sides[4] = {99, 99, 99, 99}, arcs = 0, blocks = 0;
    double objective = 99, bound = 99, target = 99;
    int64_t nodes = 99;

    CHECK(cb_context_create(NULL, NULL, NULL, &ctx) == CB_OK);
    if (!ctx) return;

    /* Before the divisions stage: CB_ERR_USAGE with a message naming the call, outs left alone. */
    r = decompose_file(ctx, folder, "square.cbg", CB_STAGE_LAYOUT);
    CHECK(r != NULL);
    if (r) {
        CHECK(cb_result_divisions_summary(r, &status, &objective, &bound, &nodes, &transitions, &zeros) ==
              CB_ERR_USAGE);
        CHECK(strstr(cb_context_errmsg(ctx), "cb_result_divisions_summary") != NULL);
        CHECK(strstr(cb_context_errmsg(ctx), "divisions stage") != NULL);
        CHECK(status == 99 && objective == 99 && bound == 99 && nodes == 99 && transitions == 99 && zeros == 99);
        CHECK(cb_result_segment_divisions(r, 0, &target, &rounded, &n) == CB_ERR_USAGE);
        CHECK(target == 99 && rounded == 99 && n == 99);
        CHECK(cb_result_block_divisions(r, 0, sides, &transition) == CB_ERR_USAGE);
        CHECK(strstr(cb_context_errmsg(ctx), "cb_result_block_divisions") != NULL);
        CHECK(sides[0] == 99 && sides[3] == 99 && transition == 99);
    }
    CHECK(cb_result_divisions_summary(NULL, &status, &objective, &bound, &nodes, &transitions, &zeros) == CB_ERR_USAGE);
    CHECK(cb_result_segment_divisions(NULL, 0, &target, &rounded, &n) == CB_ERR_USAGE);
    CHECK(cb_result_block_divisions(NULL, 0, sides, &transition) == CB_ERR_USAGE);

    /* Every example: valid divisions. */
    check_examples(ctx, folder, CB_STAGE_DIVISIONS, check_divisions);

    /* Ranges and NULL outs on the disk. */
    r = decompose_file(ctx, folder, "disk.cbg", CB_STAGE_DIVISIONS);
    CHECK(r != NULL);
    if (r) {
        CHECK(cb_result_layout_counts(r, NULL, &arcs, &blocks, NULL, NULL) == CB_OK);
        target = 99;
        rounded = n = 99;
        CHECK(cb_result_segment_divisions(r, arcs, &target, &rounded, &n) == CB_ERR_USAGE);
        CHECK(strstr(cb_context_errmsg(ctx), "out of range: the layout has") != NULL);
        CHECK(cb_result_segment_divisions(r, -1, &target, &rounded, &n) == CB_ERR_USAGE);
        CHECK(target == 99 && rounded == 99 && n == 99);
        CHECK(cb_result_block_divisions(r, blocks, sides, &transition) == CB_ERR_USAGE);
        CHECK(cb_result_block_divisions(r, -1, sides, &transition) == CB_ERR_USAGE);
        CHECK(strstr(cb_context_errmsg(ctx), "index -1 out of range") != NULL);
        CHECK(sides[0] == 99 && transition == 99);
        CHECK(cb_result_divisions_summary(r, NULL, NULL, NULL, NULL, NULL, NULL) == CB_OK);
        CHECK(strcmp(cb_context_errmsg(ctx), "") == 0);
        CHECK(cb_result_segment_divisions(r, arcs - 1, NULL, NULL, NULL) == CB_OK);
        CHECK(cb_result_block_divisions(r, blocks - 1, NULL, NULL) == CB_OK);
    }
    cb_context_destroy(ctx);
}

/* Twice the signed area of the polygon of n points p[k] (indices into xy, 2 doubles each). */
static double twice_area(const double* xy, const int32_t* p, int n) {
    double a = 0;
    int k;
    for (k = 0; k < n; ++k) {
        const double* u = xy + 2 * p[k];
        const double* v = xy + 2 * p[(k + 1) % n];
        a += u[0] * v[1] - v[0] * u[1];
    }
    return a;
}

/* A quad as a key: its four vertex indices, rotated to start at the least (the orientation kept). */
typedef struct {
    int32_t v[4];
    int32_t quad;
} quad_key;

static quad_key key_of(const int32_t* q, int32_t quad) {
    quad_key k;
    int s = 0, i;
    for (i = 1; i < 4; ++i)
        if (q[i] < q[s]) s = i;
    for (i = 0; i < 4; ++i) k.v[i] = q[(s + i) % 4];
    k.quad = quad;
    return k;
}

static int compare_keys(const void* a, const void* b) {
    const quad_key* x = (const quad_key*)a;
    const quad_key* y = (const quad_key*)b;
    int i;
    for (i = 0; i < 4; ++i)
        if (x->v[i] != y->v[i]) return x->v[i] < y->v[i] ? -1 : 1;
    return 0;
}

/* The mesh contract's figures (metric lengths, 1 = one target size): finite, within the
   contract's limits (shortest edge >= 1/20, neighbouring areas within 10), ordered, and the
   closest unjoined vertices HUGE_VAL or >= 1/20; NULL outs accepted. */
static void check_mesh_figures(const cb_result* r, const char* name) {
    double edge = -1, vertices = -1, area_ratio = -1, edge_ratio = -1, p05 = -1, p50 = -1, p95 = -1, share = -1;
    double median = -1;
    int ok;
    CHECK(cb_result_mesh_figures(r, &edge, &vertices, &area_ratio, &edge_ratio, &p05, &p50, &p95, &share) == CB_OK);
    ok = isfinite(edge) && edge >= 0.05 && (vertices == HUGE_VAL || (isfinite(vertices) && vertices >= 0.05)) &&
         area_ratio >= 1 && area_ratio <= 10 && isfinite(edge_ratio) && edge_ratio >= 1 && edge <= p05 &&
         p05 <= p50 && p50 <= p95 && isfinite(p95) && share >= 0 && share <= 1;
    if (!ok)
        fprintf(stderr, "c_api: %s: mesh figures: min edge %g, min vertex distance %g, area ratio %g, edge ratio %g, "
                "lengths %g %g %g, share %g\n", name, edge, vertices, area_ratio, edge_ratio, p05, p50, p95, share);
    CHECK(ok);
    CHECK(cb_result_mesh_figures(r, NULL, NULL, NULL, NULL, NULL, &median, NULL, NULL) == CB_OK);
    CHECK(median == p50);
}

/* A valid quad mesh seen from C: the summary agrees with the arrays; every quad counter-
   clockwise (positive signed area) with its vertices and block in range; each grid's points
   mesh vertices (vertices and xy agreeing with the quad mesh's xy), point (i, j) at
   j * (ni + 1) + i so that cell (i, j) is a quad of the mesh in its block, each quad the cell
   of exactly one grid (sum of ni * nj == quads); a grid block's grid n_sides[0] x n_sides[1];
   the files' first lines. */
static void check_mesh(const cb_result* r, const char* name) {
    int32_t nv = -1, nq = -1, ng = -1, irregular = -1, mv = -1, mq = -1, blocks = 0, i, k, a, b;
    int32_t bad_quads = 0, bad_grids = 0, bad_points = 0, bad_cells = 0, cells = 0;
    double least = -1, mean = -1;
    const double* xy = NULL;
    const int32_t* quads = NULL;
    const int32_t* quad_block = NULL;
    quad_key* keys;
    int32_t* used;

    CHECK(cb_result_mesh_summary(r, &nv, &nq, &ng, &irregular, &least, &mean) == CB_OK);
    CHECK(nv > 0 && nq > 0 && ng > 0 && irregular >= 0);
    CHECK(least > 0 && least <= mean && mean <= 1);
    check_mesh_figures(r, name);
    CHECK(cb_result_quad_mesh(r, &xy, &mv, &quads, &quad_block, &mq) == CB_OK);
    CHECK(mv == nv && mq == nq && xy != NULL && quads != NULL && quad_block != NULL);
    CHECK(cb_result_layout_counts(r, NULL, NULL, &blocks, NULL, NULL) == CB_OK);
    if (mv != nv || mq != nq || !xy || !quads || !quad_block || nq <= 0) return;
    for (k = 0; k < nq; ++k) {
        int ok = quad_block[k] >= 0 && quad_block[k] < blocks;
        for (i = 0; i < 4; ++i) ok = ok && quads[4 * k + i] >= 0 && quads[4 * k + i] < nv;
        if (!ok || !(twice_area(xy, quads + 4 * k, 4) > 0)) ++bad_quads;
    }
    keys = (quad_key*)malloc((size_t)nq * sizeof *keys);
    used = (int32_t*)calloc((size_t)nq, sizeof *used);
    if (!keys || !used || bad_quads) {
        free(keys);
        free(used);
        CHECK(bad_quads == 0);
        return;
    }
    for (k = 0; k < nq; ++k) keys[k] = key_of(quads + 4 * k, k);
    qsort(keys, (size_t)nq, sizeof *keys, compare_keys);

    for (k = 0; k < ng; ++k) {
        int32_t block = -1, patch = -1, ni = -1, nj = -1, sides[4] = {0, 0, 0, 0}, transition = -1;
        const int32_t* v = NULL;
        const double* gxy = NULL;
        if (cb_result_grid(r, k, &block, &patch, &ni, &nj, &v, &gxy) != CB_OK || !v || !gxy || block < 0 ||
            block >= blocks || ni < 1 || nj < 1 || cb_result_block_divisions(r, block, sides, &transition) != CB_OK) {
            ++bad_grids;
            continue;
        }
        /* A grid block is one grid, n_sides[0] x n_sides[1]; a transition block six patches. */
        if (transition ? patch < 0 || patch > 5 : patch != 0 || ni != sides[0] || nj != sides[1]) ++bad_grids;
        for (i = 0; i < (ni + 1) * (nj + 1); ++i)
            if (v[i] < 0 || v[i] >= nv || gxy[2 * i] != xy[2 * v[i]] || gxy[2 * i + 1] != xy[2 * v[i] + 1]) ++bad_points;
        if (bad_points) continue;
        for (b = 0; b < nj; ++b)
            for (a = 0; a < ni; ++a) {
                /* Cell (a, b): points (a, b), (a + 1, b), (a + 1, b + 1), (a, b + 1), counter-clockwise. */
                int32_t c[4];
                quad_key want, *found;
                c[0] = v[b * (ni + 1) + a];
                c[1] = v[b * (ni + 1) + a + 1];
                c[2] = v[(b + 1) * (ni + 1) + a + 1];
                c[3] = v[(b + 1) * (ni + 1) + a];
                want = key_of(c, -1);
                found = (quad_key*)bsearch(&want, keys, (size_t)nq, sizeof *keys, compare_keys);
                ++cells;
                if (!found || quad_block[found->quad] != block) ++bad_cells;
                else ++used[found->quad];
            }
    }
    for (k = 0; k < nq; ++k) bad_cells += used[k] != 1;
    free(keys);
    free(used);
    if (bad_quads || bad_grids || bad_points || bad_cells || cells != nq)
        fprintf(stderr, "c_api: %s: bad quads %d, grids %d, points %d, cells %d; %d cells, %d quads\n", name,
                (int)bad_quads, (int)bad_grids, (int)bad_points, (int)bad_cells, (int)cells, (int)nq);
    CHECK(bad_quads == 0);
    CHECK(bad_grids == 0);
    CHECK(bad_points == 0);
    CHECK(bad_cells == 0);
    CHECK(cells == nq);
}

/* The files of the mesh stage: PLOT3D and the connectivity begin as documented; MSH, VTK and
   SVG are the quad mesh's. */
static void check_mesh_files(cb_result* r, const char* name) {
    const char* text = NULL;
    size_t length = 0;
    int32_t ng = 0, ni = 0, nj = 0;
    CHECK(cb_result_mesh_summary(r, NULL, NULL, &ng, NULL, NULL, NULL) == CB_OK);
    CHECK(cb_result_grid(r, 0, NULL, NULL, &ni, &nj, NULL, NULL) == CB_OK);

    /* PLOT3D: the number of grids, then "ni+1 nj+1" per grid. */
    CHECK(cb_result_plot3d(r, &text, &length) == CB_OK);
    CHECK(text != NULL && length > 0);
    if (text) {
        char* end = NULL;
        long grids = strtol(text, &end, 10), i_points = 0, j_points = 0;
        CHECK(strlen(text) == length);
        CHECK(grids == ng && *end == '\n');
        i_points = strtol(end, &end, 10);
        j_points = strtol(end, &end, 10);
        if (i_points != ni + 1 || j_points != nj + 1) fprintf(stderr, "c_api: %s: PLOT3D grid 0 %ld x %ld\n", name, i_points, j_points);
        CHECK(i_points == ni + 1 && j_points == nj + 1);
    }
    /* The connectivity: its title line, then the number of grids. */
    text = NULL;
    CHECK(cb_result_connectivity(r, &text, &length) == CB_OK);
    CHECK(text != NULL && length > 0);
    if (text) {
        const char* line = strchr(text, '\n');
        CHECK(strlen(text) == length);
        CHECK(starts_with(text, "# crossblock block connectivity "));
        CHECK(line != NULL && strtol(line + 1, NULL, 10) == ng);
    }
    text = NULL;
    CHECK(cb_result_msh(r, &text, &length) == CB_OK);
    CHECK(text != NULL && starts_with(text, "$MeshFormat\n4.1") && strstr(text, "\"block_") != NULL);
    text = NULL;
    CHECK(cb_result_vtk(r, &text, &length) == CB_OK);
    CHECK(text != NULL && starts_with(text, "# vtk DataFile") && strstr(text, "scaled_jacobian") != NULL);
    text = NULL;
    CHECK(cb_result_svg(r, &text, &length) == CB_OK);
    CHECK(text != NULL && starts_with(text, "<svg"));
    text = NULL;
    CHECK(cb_result_report(r, &text, &length) == CB_OK);
    CHECK(text != NULL && strstr(text, "\"mesh\": {") != NULL);
    /* SU2: the dimension, the quads, and a marker per loop and feature by its name. */
    text = NULL;
    CHECK(cb_result_su2(r, &text, &length) == CB_OK);
    CHECK(text != NULL && starts_with(text, "NDIME= 2\nNELEM= ") && strstr(text, "\nMARKER_TAG= loop_0\n") != NULL);
    CHECK(text != NULL && strlen(text) == length);
}

static void check_mesh_and_files(const cb_result* r, const char* name) {
    check_mesh(r, name);
    check_mesh_files((cb_result*)r, name); /* the texts go into the arena: not const */
}

/* The quad mesh accessors: usage before the stage, values, ranges, NULL outs, the option. */
static void test_mesh(const char* folder) {
    cb_context* ctx = NULL;
    cb_geometry* g = NULL;
    cb_result* r;
    cb_options options;
    int32_t nv = 99, nq = 99, ng = 99, irregular = 99, block = 99, patch = 99, ni = 99, nj = 99;
    double least = 99, mean = 99;
    const double* xy = NULL;
    const int32_t* quads = NULL;
    const int32_t* quad_block = NULL;
    const int32_t* vertices = NULL;
    const char* text = NULL;
    size_t length = 99;

    CHECK(cb_context_create(NULL, NULL, NULL, &ctx) == CB_OK);
    if (!ctx) return;

    /* Before the mesh stage: CB_ERR_USAGE with a message naming the call, outs left alone
       (a text is set to NULL). */
    r = decompose_file(ctx, folder, "square.cbg", CB_STAGE_DIVISIONS);
    CHECK(r != NULL);
    if (r) {
        CHECK(cb_result_mesh_summary(r, &nv, &nq, &ng, &irregular, &least, &mean) == CB_ERR_USAGE);
        CHECK(strstr(cb_context_errmsg(ctx), "cb_result_mesh_summary") != NULL);
        CHECK(strstr(cb_context_errmsg(ctx), "mesh stage") != NULL);
        CHECK(nv == 99 && nq == 99 && ng == 99 && irregular == 99 && least == 99 && mean == 99);
        CHECK(cb_result_mesh_figures(r, &least, &least, &least, &least, &least, &least, &least, &least) ==
              CB_ERR_USAGE);
        CHECK(strstr(cb_context_errmsg(ctx), "cb_result_mesh_figures") != NULL);
        CHECK(least == 99);
        CHECK(cb_result_quad_mesh(r, &xy, &nv, &quads, &quad_block, &nq) == CB_ERR_USAGE);
        CHECK(xy == NULL && quads == NULL && quad_block == NULL && nv == 99 && nq == 99);
        CHECK(cb_result_grid(r, 0, &block, &patch, &ni, &nj, &vertices, &xy) == CB_ERR_USAGE);
        CHECK(strstr(cb_context_errmsg(ctx), "cb_result_grid") != NULL);
        CHECK(block == 99 && patch == 99 && ni == 99 && nj == 99 && vertices == NULL && xy == NULL);
        text = "untouched";
        CHECK(cb_result_plot3d(r, &text, &length) == CB_ERR_USAGE);
        CHECK(text == NULL);
        CHECK(strstr(cb_context_errmsg(ctx), "cb_result_plot3d") != NULL);
        text = "untouched";
        CHECK(cb_result_connectivity(r, &text, &length) == CB_ERR_USAGE);
        CHECK(text == NULL);
        text = "untouched";
        CHECK(cb_result_su2(r, &text, &length) == CB_ERR_USAGE);
        CHECK(text == NULL);
        CHECK(strstr(cb_context_errmsg(ctx), "cb_result_su2") != NULL);
        CHECK(cb_result_report(r, &text, NULL) == CB_OK);
        CHECK(text != NULL && strstr(text, "\"mesh\"") == NULL);
    }
    CHECK(cb_result_mesh_summary(NULL, &nv, &nq, &ng, &irregular, &least, &mean) == CB_ERR_USAGE);
    CHECK(cb_result_mesh_figures(NULL, &least, &mean, NULL, NULL, NULL, NULL, NULL, NULL) == CB_ERR_USAGE);
    CHECK(cb_result_quad_mesh(NULL, &xy, &nv, &quads, &quad_block, &nq) == CB_ERR_USAGE);
    CHECK(cb_result_grid(NULL, 0, &block, &patch, &ni, &nj, &vertices, &xy) == CB_ERR_USAGE);
    CHECK(cb_result_plot3d(NULL, &text, &length) == CB_ERR_USAGE);
    CHECK(cb_result_connectivity(NULL, &text, &length) == CB_ERR_USAGE);
    CHECK(cb_context_reset(ctx) == CB_OK);

    /* Every example: a valid mesh, its grids and files. */
    check_examples(ctx, folder, CB_STAGE_MESH, check_mesh_and_files);

    /* Ranges and NULL outs on the disk. */
    r = decompose_file(ctx, folder, "disk.cbg", CB_STAGE_MESH);
    CHECK(r != NULL);
    if (r) {
        CHECK(cb_result_mesh_summary(r, NULL, NULL, &ng, NULL, NULL, NULL) == CB_OK);
        CHECK(ng == 5); /* five grid blocks */
        block = patch = ni = nj = 99;
        vertices = NULL;
        CHECK(cb_result_grid(r, ng, &block, &patch, &ni, &nj, &vertices, &xy) == CB_ERR_USAGE);
        CHECK(strstr(cb_context_errmsg(ctx), "out of range") != NULL);
        CHECK(cb_result_grid(r, -1, &block, &patch, &ni, &nj, &vertices, &xy) == CB_ERR_USAGE);
        CHECK(strstr(cb_context_errmsg(ctx), "index -1 out of range") != NULL);
        CHECK(block == 99 && patch == 99 && ni == 99 && nj == 99 && vertices == NULL);
        CHECK(cb_result_plot3d(r, NULL, &length) == CB_ERR_USAGE);
        CHECK(cb_result_connectivity(r, NULL, NULL) == CB_ERR_USAGE);
        CHECK(cb_result_mesh_summary(r, NULL, NULL, NULL, NULL, NULL, NULL) == CB_OK);
        CHECK(strcmp(cb_context_errmsg(ctx), "") == 0);
        CHECK(cb_result_quad_mesh(r, NULL, NULL, NULL, NULL, NULL) == CB_OK);
        CHECK(cb_result_grid(r, ng - 1, NULL, NULL, NULL, NULL, NULL, NULL) == CB_OK);
        CHECK(cb_result_plot3d(r, &text, NULL) == CB_OK);
        CHECK(cb_result_connectivity(r, &text, NULL) == CB_OK);
    }

    /* mesh_smoothing_sweeps: < 0 refused before any work; 0 keeps the transfinite grids,
       whose corners are the blocks' corner nodes exactly. */
    {
        char path[1024];
        sprintf(path, "%.900s/lshape.cbg", folder);
        CHECK(cb_geometry_load(ctx, path, &g) == CB_OK);
    }
    if (g) {
        int32_t grids = 0, k, c;
        cb_options_init(&options, sizeof options);
        CHECK(options.mesh_smoothing_sweeps == 20);
        options.mesh_smoothing_sweeps = -1;
        r = (cb_result*)&options;
        CHECK(cb_decompose(ctx, g, &options, &r) == CB_ERR_USAGE);
        CHECK(r == NULL);
        CHECK(strstr(cb_context_errmsg(ctx), "mesh_smoothing_sweeps") != NULL);
        options.mesh_smoothing_sweeps = 0;
        CHECK(cb_decompose(ctx, g, &options, &r) == CB_OK);
        CHECK(r != NULL);
        if (r) {
            check_mesh(r, "lshape.cbg, no smoothing");
            CHECK(cb_result_mesh_summary(r, NULL, NULL, &grids, NULL, NULL, NULL) == CB_OK);
            for (k = 0; k < grids; ++k) {
                int32_t corners[4], at[4];
                const double* p = NULL;
                CHECK(cb_result_grid(r, k, &block, NULL, &ni, &nj, NULL, &p) == CB_OK);
                CHECK(cb_result_block(r, block, corners, NULL) == CB_OK);
                if (!p) continue;
                /* Corners 0..3 of the block are points (0, 0), (ni, 0), (ni, nj), (0, nj). */
                at[0] = 0;
                at[1] = ni;
                at[2] = nj * (ni + 1) + ni;
                at[3] = nj * (ni + 1);
                for (c = 0; c < 4; ++c) {
                    double x = 0, y = 0;
                    CHECK(cb_result_layout_node(r, corners[c], NULL, &x, &y, NULL, NULL) == CB_OK);
                    CHECK(p[2 * at[c]] == x && p[2 * at[c] + 1] == y);
                }
            }
        }
    }
    cb_context_destroy(ctx);
}

static void test_status_and_version(void) {
    cb_status code;
    CHECK(cb_version_number() == CB_VERSION_NUMBER);
    CHECK(strcmp(cb_version_string(), CB_VERSION_STRING) == 0);
    for (code = CB_OK; code <= CB_ERR_INTERNAL; ++code) {
        const char* s = cb_status_string(code);
        CHECK(s != NULL && s[0] != '\0');
    }
    CHECK(cb_status_string(-1) != NULL);
    cb_context_destroy(NULL);
    CHECK(strcmp(cb_context_errmsg(NULL), "") == 0);
}

int main(int argc, char** argv) {
    cb_context* ctx = NULL;
    const char* folder = argc > 1 ? argv[1] : "examples/geometries";

    test_status_and_version();
    CHECK(cb_context_create_fixed(arena_buffer, sizeof arena_buffer, &ctx) == CB_OK);
    if (ctx) {
        size_t peak = 0;
        test_parse_and_views(ctx);
        test_decompose_and_report(ctx);
        test_parse_error(ctx);
        test_built_geometry(ctx);
        test_write_round_trip(ctx);
        test_names(ctx);
        test_surface(ctx);
        test_examples(ctx, folder);
        /* The peak counts from the last reset: parse once more and it must show. */
        {
            const char* square = "crossblock 1\nrect 0 0 1 1\n";
            cb_geometry* g = NULL;
            CHECK(cb_geometry_parse(ctx, square, strlen(square), "peak.cbg", CB_FORMAT_CBG, &g) == CB_OK);
        }
        CHECK(cb_context_memory(ctx, NULL, &peak, NULL, NULL) == CB_OK);
        CHECK(peak > 0 && peak <= sizeof arena_buffer);
        cb_context_destroy(ctx);
    }
    test_out_of_memory();
    test_field(folder);
    test_layout(folder);
    test_divisions(folder);
    test_mesh(folder);

    printf("c_api: %d passed, %d failed\n", passed, failed);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
