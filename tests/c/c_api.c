/*
 * The C API from C (design §3): crossblock.h compiles as strict C99 and a C program can drive
 * the library end to end over a fixed static buffer. Run: c_api examples/geometries
 */
#include "crossblock.h"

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

static int starts_with(const char* s, const char* prefix) {
    return strncmp(s, prefix, strlen(prefix)) == 0;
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

    /* The stages after the field do not exist yet. */
    options.until = CB_STAGE_LAYOUT;
    r = (cb_result*)&options;
    CHECK(cb_decompose(ctx, g, &options, &r) == CB_ERR_NOT_IMPLEMENTED);
    CHECK(r == NULL);
    CHECK(strstr(cb_context_errmsg(ctx), "not implemented") != NULL);
    CHECK(strstr(cb_context_errmsg(ctx), "layout") != NULL);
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
    static const char* const names[] = {"square.cbg", "disk.cbg", "lshape.cbg",
                                        "square_hole.cbg", "naca0012.cbg", "feature.cbg"};
    size_t i;
    for (i = 0; i < sizeof names / sizeof names[0]; ++i) {
        char path[1024];
        cb_geometry* g = NULL;
        cb_result* r = NULL;
        cb_options options;
        int32_t loops = 0;
        const char* json = NULL;
        cb_status s;

        sprintf(path, "%.900s/%s", folder, names[i]);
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

    printf("c_api: %d passed, %d failed\n", passed, failed);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
