// The C ABI of crossblock.h: the only file that sees cb_* types. Every exception stops here.
#include "crossblock.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <new>

#include "core/arena.hpp"
#include "core/constants.hpp"
#include "core/failure.hpp"
#include "core/version.hpp"
#include "divide/divisions.hpp"
#include "field/cross_field.hpp"
#include "geometry/diagnostic.hpp"
#include "geometry/domain.hpp"
#include "geometry/limits.hpp"
#include "geometry/parse.hpp"
#include "geometry/metric.hpp"
#include "geometry/part_names.hpp"
#include "geometry/surface.hpp"
#include "io/mesh_files.hpp"
#include "io/quad_files.hpp"
#include "io/report.hpp"
#include "io/svg.hpp"
#include "layout/layout.hpp"
#include "layout/layout_stage.hpp"
#include "mesh/quality.hpp"
#include "mesh/surface_trimesh.hpp"
#include "mesh/triangulate.hpp"
#include "quad/mesh_stage.hpp"
#include "quad/sound_collapses.hpp"

using namespace crossblock;

static_assert(CB_OK == int32_t(Status::ok) && CB_ERR_USAGE == int32_t(Status::usage) &&
                  CB_ERR_PARSE == int32_t(Status::parse) &&
                  CB_ERR_GEOMETRY == int32_t(Status::geometry) &&
                  CB_ERR_NOMEM == int32_t(Status::nomem) && CB_ERR_LIMIT == int32_t(Status::limit) &&
                  CB_ERR_IO == int32_t(Status::io) &&
                  CB_ERR_NOT_IMPLEMENTED == int32_t(Status::not_implemented) &&
                  CB_ERR_STAGE == int32_t(Status::stage) &&
                  CB_ERR_CANCELLED == int32_t(Status::cancelled) &&
                  CB_ERR_INTERNAL == int32_t(Status::internal),
              "crossblock.h status codes must match core/status.hpp");
static_assert(CB_VERSION_NUMBER == kVersionNumber, "crossblock.h version must match core/version.hpp");
static_assert(CB_MAX_LINE_LENGTH == kMaxLineLength && CB_MAX_INPUT_VERTICES == kMaxInputVertices &&
                  CB_MAX_METRIC_SAMPLES == kMaxMetricSamples,
              "crossblock.h limits must match geometry/limits.hpp");
static_assert(CB_NODE_SINGULARITY == int32_t(NodeKind::singularity) && CB_NODE_CORNER == int32_t(NodeKind::corner) &&
                  CB_NODE_LANDING == int32_t(NodeKind::landing) &&
                  CB_NODE_T_JUNCTION == int32_t(NodeKind::t_junction),
              "crossblock.h CB_NODE_* must match layout/layout.hpp");
static_assert(CB_ARC_BOUNDARY == int32_t(ArcKind::boundary) && CB_ARC_FEATURE == int32_t(ArcKind::feature) &&
                  CB_ARC_INTERIOR == int32_t(ArcKind::interior),
              "crossblock.h CB_ARC_* must match layout/layout.hpp");
static_assert(CB_DIVISIONS_OPTIMAL == int32_t(DivisionStatus::optimal) &&
                  CB_DIVISIONS_FEASIBLE == int32_t(DivisionStatus::feasible),
              "crossblock.h CB_DIVISIONS_* must match divide/division_problem.hpp");
static_assert(kMaxInputTriangles == 2 * kMaxInputVertices,
              "crossblock.h: cb_geometry_from_triangles takes twice CB_MAX_INPUT_VERTICES triangles");
static_assert(sizeof(Vec2) == 2 * sizeof(double), "points are handed out as n x 2 doubles");
static_assert(sizeof(TangentFrame) == 9 * sizeof(double), "frames are handed out as n x 9 doubles");

struct cb_context {
    cb_context(AllocateFn a, ReleaseFn r, void* user) : arena(a, r, user, 0), release(r), user(user) {}
    cb_context(void* buffer, std::size_t size) : arena(buffer, size), fixed(true) {}

    Arena arena;
    bool fixed = false;
    ReleaseFn release = nullptr;
    void* user = nullptr;
    char errmsg[Failure::kMessageCapacity] = {};
    SourceLocation error_where;
    SurfaceOptions surface_options;  // how loaded surfaces are cleaned (cb_context_set_surface_options)
};

static_assert(sizeof(cb_context) + alignof(std::max_align_t) <= CB_CONTEXT_OVERHEAD,
              "CB_CONTEXT_OVERHEAD must cover the context");

struct cb_geometry {
    cb_geometry(cb_context* c) : ctx(c), domain(&c->arena) {}
    cb_context* ctx;
    Domain domain;
};

struct cb_result {
    cb_context* ctx = nullptr;
    cb_geometry* geometry = nullptr;
    int32_t stage = CB_STAGE_GEOMETRY;
    double total_ms = 0;
    double target_size = 0, w1 = 0, w2 = 0;  // the geometry's, or the options' overrides
    TriMesh* trimesh = nullptr;               // from CB_STAGE_TRIANGULATE on
    double triangulate_ms = 0;
    CrossField* field = nullptr;              // from CB_STAGE_FIELD on
    double field_ms = 0;
    Layout* layout = nullptr;                 // from CB_STAGE_LAYOUT on
    double layout_ms = 0;
    Divisions* divisions = nullptr;           // from CB_STAGE_DIVISIONS on
    double divisions_ms = 0;
    QuadMesh* quads = nullptr;                // from CB_STAGE_MESH on
    const double* grid_xy = nullptr;          // 2 doubles per quads->grid_vertices entry
    double mesh_ms = 0;
};

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

void clear_error(cb_context* ctx) {
    ctx->errmsg[0] = '\0';
    ctx->error_where = SourceLocation{};
}

cb_status set_error(cb_context* ctx, Status status, SourceLocation where, const char* message) {
    std::snprintf(ctx->errmsg, sizeof ctx->errmsg, "%s", message);
    ctx->error_where = where;
    return int32_t(status);
}

// Runs body, turning every exception into a status and a message on ctx.
template <class Body>
cb_status guarded(cb_context* ctx, Body&& body) {
    clear_error(ctx);
    try {
        body();
        return CB_OK;
    } catch (const Failure& f) {
        return set_error(ctx, f.status(), f.where(), f.message());
    } catch (const std::bad_alloc&) {
        char message[Failure::kMessageCapacity];
        std::snprintf(message, sizeof message,
                      "out of memory: a request of %zu bytes failed with %zu bytes of the arena in "
                      "use and %zu reserved",
                      ctx->arena.failed_request(), ctx->arena.used(), ctx->arena.reserved());
        return set_error(ctx, Status::nomem, {}, message);
    } catch (...) {
        return set_error(ctx, Status::internal, {}, "internal error: unexpected exception");
    }
}

cb_status usage(cb_context* ctx, const char* message) {
    if (!ctx) return CB_ERR_USAGE;
    return set_error(ctx, Status::usage, {}, message);
}

template <class T>
T* arena_new(cb_context* ctx) {
    void* p = ctx->arena.allocate(sizeof(T), alignof(T));
    return new (p) T(ctx);
}

bool ends_with(const char* s, const char* suffix) {
    std::size_t n = std::strlen(s), k = std::strlen(suffix);
    if (k > n) return false;
    for (std::size_t i = 0; i < k; ++i) {
        char c = s[n - k + i];
        if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
        if (c != suffix[i]) return false;
    }
    return true;
}

// The format a name's extension says (design §7); CB_FORMAT_CBG when it says none.
int32_t format_of_name(const char* name) {
    static const struct {
        const char* extension;
        int32_t format;
    } kKnown[] = {{".poly", CB_FORMAT_POLY}, {".obj", CB_FORMAT_OBJ}, {".off", CB_FORMAT_OFF},
                  {".ply", CB_FORMAT_PLY},   {".stl", CB_FORMAT_STL}, {".msh", CB_FORMAT_MSH}};
    for (const auto& k : kKnown)
        if (ends_with(name, k.extension)) return k.format;
    return CB_FORMAT_CBG;
}

bool is_surface_format(int32_t format) { return format >= CB_FORMAT_OBJ && format <= CB_FORMAT_MSH; }

SurfaceFormat surface_format(int32_t format) {
    switch (format) {
    case CB_FORMAT_OBJ: return SurfaceFormat::obj;
    case CB_FORMAT_OFF: return SurfaceFormat::off;
    case CB_FORMAT_PLY: return SurfaceFormat::ply;
    case CB_FORMAT_STL: return SurfaceFormat::stl;
    default: return SurfaceFormat::msh;
    }
}

cb_geometry* parse_into_new(cb_context* ctx, const char* text, std::size_t length,
                            const char* name, int32_t format) {
    Clock::time_point start = Clock::now();
    cb_geometry* g = arena_new<cb_geometry>(ctx);
    g->domain.name = name ? name : "input";
    if (format == CB_FORMAT_AUTO) format = format_of_name(g->domain.name.c_str());
    if (is_surface_format(format)) {
        // Read, then cleaned at once: every refusal belongs to loading (design §9).
        TriangleSoup soup(&ctx->arena);
        soup.name = g->domain.name;
        read_surface(soup, surface_format(format), text, length);
        make_surface_domain(g->domain, soup, ctx->surface_options, &ctx->arena);
        g->domain.from_text = true;
    } else {
        if (format == CB_FORMAT_POLY)
            parse_poly(g->domain, text, length);
        else
            parse_cbg(g->domain, text, length);
        validate_domain(g->domain);
    }
    g->domain.parse_ms = ms_since(start);
    return g;
}

// Renders text into the arena and hands out a view of it.
template <class Draw>
cb_status render(cb_context* ctx, const char** text, size_t* length, const char* null_text,
                 Draw&& draw) {
    if (!text) return usage(ctx, null_text);
    *text = nullptr;
    std::pmr::string* out = nullptr;
    cb_status s = guarded(ctx, [&] {
        void* p = ctx->arena.allocate(sizeof(std::pmr::string), alignof(std::pmr::string));
        out = new (p) std::pmr::string(&ctx->arena);
        draw(*out);
    });
    if (s != CB_OK) return s;
    *text = out->c_str();
    if (length) *length = out->size();
    return CB_OK;
}

const Domain* validated(const cb_geometry* g) {
    return g && g->domain.validated ? &g->domain : nullptr;
}

}  // namespace

// Each definition takes C linkage from its declaration in crossblock.h.

int32_t cb_version_number(void) { return kVersionNumber; }
const char* cb_version_string(void) { return kVersionString; }
const char* cb_status_string(cb_status code) {
    if (code < CB_OK || code > CB_ERR_INTERNAL) return "unknown status";
    return status_string(Status(code));
}

/* ------------------------------------------------------------- context -- */

cb_status cb_context_create(cb_alloc_fn alloc, cb_free_fn free_fn, void* user, cb_context** out) {
    if (!out) return CB_ERR_USAGE;
    *out = nullptr;
    if ((alloc == nullptr) != (free_fn == nullptr)) return CB_ERR_USAGE;
    void* memory = alloc ? alloc(user, sizeof(cb_context), alignof(cb_context))
                         : std::aligned_alloc(alignof(cb_context), sizeof(cb_context));
    if (!memory) return CB_ERR_NOMEM;
    *out = new (memory) cb_context(alloc, free_fn, user);
    return CB_OK;
}

cb_status cb_context_create_fixed(void* buffer, size_t size, cb_context** out) {
    if (!out) return CB_ERR_USAGE;
    *out = nullptr;
    if (!buffer) return CB_ERR_USAGE;
    auto base = reinterpret_cast<std::uintptr_t>(buffer);
    std::uintptr_t at = (base + alignof(cb_context) - 1) & ~std::uintptr_t(alignof(cb_context) - 1);
    std::size_t header = std::size_t(at - base) + sizeof(cb_context);
    if (size < header) return CB_ERR_NOMEM;
    auto* bytes = reinterpret_cast<unsigned char*>(at);
    *out = new (bytes) cb_context(bytes + sizeof(cb_context), size - header);
    return CB_OK;
}

void cb_context_destroy(cb_context* ctx) {
    if (!ctx) return;
    bool fixed = ctx->fixed;
    ReleaseFn release = ctx->release;
    void* user = ctx->user;
    ctx->~cb_context();  // gives back the arena's chunks
    if (fixed) return;
    if (release)
        release(user, ctx, sizeof(cb_context));
    else
        std::free(ctx);
}

cb_status cb_context_reset(cb_context* ctx) {
    if (!ctx) return CB_ERR_USAGE;
    ctx->arena.reset();
    clear_error(ctx);
    return CB_OK;
}

cb_status cb_context_set_memory_limit(cb_context* ctx, size_t max_bytes) {
    if (!ctx) return CB_ERR_USAGE;
    clear_error(ctx);
    ctx->arena.set_limit(max_bytes);
    return CB_OK;
}

cb_status cb_context_memory(const cb_context* ctx, size_t* used, size_t* peak, size_t* reserved,
                            size_t* failed_request) {
    if (!ctx) return CB_ERR_USAGE;
    if (used) *used = ctx->arena.used();
    if (peak) *peak = ctx->arena.peak();
    if (reserved) *reserved = ctx->arena.reserved();
    if (failed_request) *failed_request = ctx->arena.failed_request();
    return CB_OK;
}

const char* cb_context_errmsg(const cb_context* ctx) { return ctx ? ctx->errmsg : ""; }

cb_status cb_context_error_location(const cb_context* ctx, int32_t* line, int32_t* column,
                                    int64_t* offset) {
    if (!ctx) return CB_ERR_USAGE;
    if (line) *line = ctx->error_where.line;
    if (column) *column = ctx->error_where.column;
    if (offset) *offset = ctx->error_where.offset;
    return CB_OK;
}

/* ------------------------------------------------------------- options -- */

cb_status cb_options_init(cb_options* options, size_t struct_size) {
    if (!options || struct_size < sizeof(size_t)) return CB_ERR_USAGE;
    cb_options defaults;
    std::memset(&defaults, 0, sizeof defaults);  // the padding too, so a copy compares equal
    defaults.struct_size = struct_size < sizeof(cb_options) ? struct_size : sizeof(cb_options);
    defaults.until = CB_STAGE_MESH;
    defaults.smooth_iterations = 3;
    defaults.size = 0;
    defaults.w1 = -1;
    defaults.w2 = -1;
    defaults.min_angle_deg = 28;
    defaults.max_vertices = 50000000;
    defaults.progress = nullptr;
    defaults.progress_user = nullptr;
    DivisionOptions division_defaults;
    defaults.max_division_nodes = division_defaults.max_nodes;
    defaults.max_division_seconds = division_defaults.max_seconds;
    defaults.mesh_smoothing_sweeps = MeshOptions{}.smoothing_sweeps;
    // A caller compiled against a shorter struct gets only what it knows of.
    std::memcpy(options, &defaults, defaults.struct_size);
    return CB_OK;
}

/* ------------------------------------------------------------ geometry -- */

cb_status cb_geometry_parse(cb_context* ctx, const char* text, size_t length, const char* name,
                            int32_t format, cb_geometry** out) {
    if (out) *out = nullptr;  // NULL on every failure, the NULL-argument ones included
    if (!ctx || !out) return usage(ctx, "cb_geometry_parse: ctx and out must not be NULL");
    if (!text && length > 0) return usage(ctx, "cb_geometry_parse: text is NULL");
    if (format < CB_FORMAT_AUTO || format > CB_FORMAT_MSH)
        return usage(ctx, "cb_geometry_parse: unknown format");
    cb_geometry* g = nullptr;
    cb_status s = guarded(ctx, [&] { g = parse_into_new(ctx, text ? text : "", length, name, format); });
    if (s == CB_OK) *out = g;
    return s;
}

cb_status cb_geometry_load(cb_context* ctx, const char* path, cb_geometry** out) {
    if (out) *out = nullptr;
    if (!ctx || !out || !path) return usage(ctx, "cb_geometry_load: ctx, path and out must not be NULL");
    clear_error(ctx);
    char message[Failure::kMessageCapacity];
    if (!ends_with(path, ".cbg") && format_of_name(path) == CB_FORMAT_CBG) {
        std::snprintf(message, sizeof message,
                      "%s: error: unknown file type (expected .cbg, .poly, .obj, .off, .ply, .stl or .msh)",
                      path);
        return usage(ctx, message);
    }
    std::FILE* file = std::fopen(path, "rb");
    if (!file) {
        std::snprintf(message, sizeof message, "%s: error: cannot open: %s", path, std::strerror(errno));
        return set_error(ctx, Status::io, {}, message);
    }
    cb_geometry* g = nullptr;
    cb_status s = guarded(ctx, [&] {
        std::pmr::string text(&ctx->arena);
        char chunk[16384];
        std::size_t got;
        while ((got = std::fread(chunk, 1, sizeof chunk, file)) > 0) text.append(chunk, got);
        if (std::ferror(file)) {
            std::snprintf(message, sizeof message, "%s: error: read failed", path);
            throw Failure(Status::io, {}, message);
        }
        g = parse_into_new(ctx, text.data(), text.size(), path, CB_FORMAT_AUTO);
    });
    std::fclose(file);
    if (s == CB_OK) *out = g;
    return s;
}

cb_status cb_geometry_create(cb_context* ctx, cb_geometry** out) {
    if (out) *out = nullptr;
    if (!ctx || !out) return usage(ctx, "cb_geometry_create: ctx and out must not be NULL");
    cb_geometry* g = nullptr;
    cb_status s = guarded(ctx, [&] {
        g = arena_new<cb_geometry>(ctx);
        g->domain.name = "geometry";
    });
    if (s == CB_OK) *out = g;
    return s;
}

cb_status cb_context_set_surface_options(cb_context* ctx, double weld_tolerance, double feature_angle_deg) {
    if (!ctx) return CB_ERR_USAGE;
    if (!(weld_tolerance >= 0) || !std::isfinite(weld_tolerance))
        return usage(ctx, "cb_context_set_surface_options: weld_tolerance must be finite and >= 0");
    if (!(feature_angle_deg >= 0 && feature_angle_deg <= 180))
        return usage(ctx, "cb_context_set_surface_options: feature_angle_deg must be in [0, 180]");
    clear_error(ctx);
    ctx->surface_options.weld_tolerance = weld_tolerance;
    ctx->surface_options.feature_angle_deg = feature_angle_deg;
    return CB_OK;
}

cb_status cb_geometry_from_triangles(cb_context* ctx, const double* xyz, int32_t n_vertices,
                                     const int32_t* triangles, int32_t n_triangles, cb_geometry** out) {
    if (out) *out = nullptr;
    if (!ctx || !out) return usage(ctx, "cb_geometry_from_triangles: ctx and out must not be NULL");
    if (n_vertices < 0 || n_triangles < 0 || (!xyz && n_vertices > 0) || (!triangles && n_triangles > 0))
        return usage(ctx, "cb_geometry_from_triangles: bad xyz, n_vertices, triangles or n_triangles");
    cb_geometry* g = nullptr;
    cb_status s = guarded(ctx, [&] {
        if (n_vertices > kMaxInputVertices || n_triangles > kMaxInputTriangles)
            fail(Status::limit, {},
                 "geometry: error: %d points and %d triangles, over the limits of %lld and %lld", int(n_vertices),
                 int(n_triangles), static_cast<long long>(kMaxInputVertices), static_cast<long long>(kMaxInputTriangles));
        Clock::time_point start = Clock::now();
        TriangleSoup soup(&ctx->arena);
        soup.name = "geometry";
        soup.points.reserve(std::size_t(n_vertices));
        for (int32_t i = 0; i < n_vertices; ++i) soup.points.push_back({xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]});
        soup.triangles.reserve(std::size_t(n_triangles));
        for (int32_t t = 0; t < n_triangles; ++t) {
            const int32_t* v = triangles + 3 * std::size_t(t);
            for (int k = 0; k < 3; ++k)
                if (v[k] < 0 || v[k] >= n_vertices)
                    fail(Status::geometry, {}, "geometry: error: triangle %d uses point %d, but there are %d points",
                         int(t), int(v[k]), int(n_vertices));
            soup.triangles.push_back({v[0], v[1], v[2]});
        }
        soup.input_faces = n_triangles;
        g = arena_new<cb_geometry>(ctx);
        g->domain.name = "geometry";
        make_surface_domain(g->domain, soup, ctx->surface_options, &ctx->arena);
        g->domain.parse_ms = ms_since(start);
    });
    if (s == CB_OK) *out = g;
    return s;
}

namespace {

// Common checks of the building calls: a built geometry becomes unvalidated again. A surface
// stays as it was cleaned: only its size, weights and metric function may change.
template <class Body>
cb_status build(cb_geometry* g, const char* what, Body&& body) {
    if (!g) return CB_ERR_USAGE;
    if (g->domain.from_text) {
        char message[128];
        std::snprintf(message, sizeof message, "%s: a parsed geometry cannot be changed", what);
        return usage(g->ctx, message);
    }
    if (g->domain.is_surface()) {
        cb_status s = guarded(g->ctx, body);
        update_surface_domain(g->domain);
        return s;
    }
    g->domain.validated = false;
    return guarded(g->ctx, body);
}

// The building calls that add planar shapes refuse a surface.
cb_status planar_only(cb_geometry* g, const char* what) {
    char message[160];
    std::snprintf(message, sizeof message, "%s: the geometry is a triangulated surface: it takes no planar loops, "
                  "features or metric samples", what);
    return usage(g->ctx, message);
}

int64_t vertex_count(const Domain& d) {
    int64_t n = 0;
    for (const Loop& l : d.loops) n += int64_t(l.points.size());
    for (const Feature& f : d.features) n += int64_t(f.points.size());
    return n;
}

void check_room(const Domain& d, int32_t n) {
    if (vertex_count(d) + n > kMaxInputVertices)
        throw Failure(Status::limit, {}, "geometry: error: more than CB_MAX_INPUT_VERTICES vertices");
}

}  // namespace

cb_status cb_geometry_add_loop(cb_geometry* g, const double* xy, int32_t n, const int32_t* corners) {
    if (g && g->domain.is_surface()) return planar_only(g, "cb_geometry_add_loop");
    if (g && (n < 0 || (!xy && n > 0))) return usage(g->ctx, "cb_geometry_add_loop: bad xy or n");
    return build(g, "cb_geometry_add_loop", [&] {
        check_room(g->domain, n);
        auto* m = &g->ctx->arena;
        g->domain.loops.emplace_back(m);
        Loop& loop = g->domain.loops.back();
        loop.points.reserve(std::size_t(n));
        for (int32_t i = 0; i < n; ++i) {
            loop.points.push_back({xy[2 * i], xy[2 * i + 1]});
            loop.marked_corner.push_back(corners && corners[i] ? 1 : 0);
            loop.where.push_back({});
        }
    });
}

cb_status cb_geometry_add_feature(cb_geometry* g, const double* xy, int32_t n) {
    if (g && g->domain.is_surface()) return planar_only(g, "cb_geometry_add_feature");
    if (g && (n < 0 || (!xy && n > 0))) return usage(g->ctx, "cb_geometry_add_feature: bad xy or n");
    return build(g, "cb_geometry_add_feature", [&] {
        check_room(g->domain, n);
        g->domain.features.emplace_back(&g->ctx->arena);
        Feature& f = g->domain.features.back();
        for (int32_t i = 0; i < n; ++i) {
            f.points.push_back({xy[2 * i], xy[2 * i + 1]});
            f.where.push_back({});
        }
    });
}

cb_status cb_geometry_add_metric(cb_geometry* g, double x, double y, double h1, double h2,
                                 double angle_deg) {
    if (g && g->domain.is_surface()) return planar_only(g, "cb_geometry_add_metric");
    return build(g, "cb_geometry_add_metric", [&] {
        if (int64_t(g->domain.metric.size()) >= kMaxMetricSamples)
            throw Failure(Status::limit, {}, "geometry: error: more than CB_MAX_METRIC_SAMPLES samples");
        MetricSample s;
        s.at = {x, y};
        s.h1 = h1;
        s.h2 = h2;
        s.angle_deg = angle_deg;
        g->domain.metric.push_back(s);
    });
}

cb_status cb_geometry_add_grade(cb_geometry* g, const char* name, double h, double rate) {
    if (g && g->domain.is_surface()) return planar_only(g, "cb_geometry_add_grade");
    if (g && !name) return usage(g->ctx, "cb_geometry_add_grade: name is NULL");
    if (g && !(h > 0 && std::isfinite(h) && rate >= 1 && std::isfinite(rate)))
        return usage(g->ctx, "cb_geometry_add_grade: the size h must be > 0 and the rate >= 1, both finite");
    // The name is looked up at validation: the default names follow the validated order.
    return build(g, "cb_geometry_add_grade", [&] {
        Grade grade(&g->ctx->arena);
        grade.name = name;
        grade.h = h;
        grade.rate = rate;
        g->domain.grades.push_back(std::move(grade));
    });
}

cb_status cb_geometry_add_layer(cb_geometry* g, const char* name, double h1, double rate, double thickness) {
    if (g && g->domain.is_surface()) return planar_only(g, "cb_geometry_add_layer");
    if (g && !name) return usage(g->ctx, "cb_geometry_add_layer: name is NULL");
    if (g && !(h1 > 0 && std::isfinite(h1) && rate >= 1 && std::isfinite(rate) && thickness > 0 &&
               std::isfinite(thickness)))
        return usage(g->ctx, "cb_geometry_add_layer: h1 and the thickness must be > 0 and the rate >= 1, all finite");
    // As a grade's, the name is looked up at validation.
    return build(g, "cb_geometry_add_layer", [&] {
        Layer layer(&g->ctx->arena);
        layer.name = name;
        layer.h1 = h1;
        layer.rate = rate;
        layer.thickness = thickness;
        g->domain.layers.push_back(std::move(layer));
    });
}

cb_status cb_geometry_set_size(cb_geometry* g, double size) {
    if (g && !(size > 0)) return usage(g->ctx, "cb_geometry_set_size: the size must be > 0");
    return build(g, "cb_geometry_set_size", [&] { g->domain.size = size; });
}

cb_status cb_geometry_set_weights(cb_geometry* g, double w1, double w2) {
    if (g && !(w1 >= 0 && w2 >= 0)) return usage(g->ctx, "cb_geometry_set_weights: weights must be >= 0");
    return build(g, "cb_geometry_set_weights", [&] {
        g->domain.w1 = w1;
        g->domain.w2 = w2;
    });
}

cb_status cb_geometry_set_metric_fn(cb_geometry* g, cb_metric_fn fn, void* user) {
    return build(g, "cb_geometry_set_metric_fn", [&] {
        g->domain.metric_fn = fn;
        g->domain.metric_user = user;
    });
}

namespace {

// Names loop or feature `index` (issue 16). Unlike the building calls it takes any geometry,
// parsed or built, validated or not: a name changes no shape, and a .poly file has no names.
cb_status set_part_name(cb_geometry* g, bool feature, int32_t index, const char* name, const char* what) {
    if (!g) return CB_ERR_USAGE;
    Domain& d = g->domain;
    char message[Failure::kMessageCapacity];
    if (d.is_surface()) {
        std::snprintf(message, sizeof message, "%s: a triangulated surface's loops and features have no names yet", what);
        return usage(g->ctx, message);
    }
    const int32_t count = int32_t(feature ? d.features.size() : d.loops.size());
    if (index < 0 || index >= count) {
        std::snprintf(message, sizeof message, "%s: %s index out of range", what, feature ? "feature" : "loop");
        return usage(g->ctx, message);
    }
    if (!name) {
        std::snprintf(message, sizeof message, "%s: name is NULL", what);
        return usage(g->ctx, message);
    }
    const std::string_view text(name);
    char quoted[256];
    quote_token(text.data(), text.size(), quoted, sizeof quoted);
    if (const char* why = name_problem(text)) {
        std::snprintf(message, sizeof message, "%s: '%s' is not a name: %s", what, quoted, why);
        return usage(g->ctx, message);
    }
    const NamedPart other = find_named_part(d, text);
    if (other.index >= 0 && (other.feature != feature || other.index != index)) {
        std::snprintf(message, sizeof message, "%s: the name '%s' is already %s %d's", what, quoted,
                      other.feature ? "feature" : "loop", int(other.index));
        return usage(g->ctx, message);
    }
    return guarded(g->ctx, [&] {
        // A validated geometry's grades know their parts: they follow the part to its new name.
        if (d.validated)
            for (Grade& grade : d.grades)
                if (grade.feature == feature && grade.part == index) grade.name = text;
        if (d.validated && !feature)
            for (Layer& layer : d.layers)
                if (layer.loop == index) layer.name = text;
        if (feature) {
            d.features[std::size_t(index)].name = text;
            d.features[std::size_t(index)].named = true;
        } else {
            d.loops[std::size_t(index)].name = text;
            d.loops[std::size_t(index)].named = true;
        }
    });
}

}  // namespace

cb_status cb_geometry_set_loop_name(cb_geometry* g, int32_t loop, const char* name) {
    return set_part_name(g, false, loop, name, "cb_geometry_set_loop_name");
}

cb_status cb_geometry_set_feature_name(cb_geometry* g, int32_t feature, const char* name) {
    return set_part_name(g, true, feature, name, "cb_geometry_set_feature_name");
}

cb_status cb_geometry_validate(cb_geometry* g) {
    if (!g) return CB_ERR_USAGE;
    if (g->domain.validated) {
        clear_error(g->ctx);
        return CB_OK;
    }
    return guarded(g->ctx, [&] { validate_domain(g->domain); });
}

namespace {

cb_status view_error(const cb_geometry* g, const char* message) {
    return g ? usage(g->ctx, message) : CB_ERR_USAGE;
}

}  // namespace

cb_status cb_geometry_counts(const cb_geometry* g, int32_t* loops, int32_t* features,
                             int32_t* corners, int32_t* metric_samples) {
    const Domain* d = validated(g);
    if (!d) return view_error(g, "cb_geometry_counts: the geometry is not validated");
    clear_error(g->ctx);
    if (d->is_surface()) {
        if (loops) *loops = int32_t(d->surface->loops.size());
        if (features) *features = int32_t(d->surface->features.size());
        if (corners) *corners = int32_t(d->surface->corners.size());
        if (metric_samples) *metric_samples = 0;
        return CB_OK;
    }
    if (loops) *loops = int32_t(d->loops.size());
    if (features) *features = int32_t(d->features.size());
    if (corners) *corners = int32_t(d->corners.size());
    if (metric_samples) *metric_samples = int32_t(d->metric.size());
    return CB_OK;
}

cb_status cb_geometry_loop(const cb_geometry* g, int32_t loop, const double** xy, int32_t* n) {
    const Domain* d = validated(g);
    if (!d) return view_error(g, "cb_geometry_loop: the geometry is not validated");
    if (d->is_surface())
        return view_error(g, "cb_geometry_loop: the geometry is a triangulated surface: see cb_geometry_surface_loop");
    if (loop < 0 || loop >= int32_t(d->loops.size()))
        return view_error(g, "cb_geometry_loop: loop index out of range");
    clear_error(g->ctx);
    const Loop& l = d->loops[std::size_t(loop)];
    if (xy) *xy = reinterpret_cast<const double*>(l.points.data());
    if (n) *n = int32_t(l.points.size());
    return CB_OK;
}

cb_status cb_geometry_feature(const cb_geometry* g, int32_t feature, const double** xy, int32_t* n) {
    const Domain* d = validated(g);
    if (!d) return view_error(g, "cb_geometry_feature: the geometry is not validated");
    if (d->is_surface())
        return view_error(g, "cb_geometry_feature: the geometry is a triangulated surface: see cb_geometry_surface_feature");
    if (feature < 0 || feature >= int32_t(d->features.size()))
        return view_error(g, "cb_geometry_feature: feature index out of range");
    clear_error(g->ctx);
    const Feature& f = d->features[std::size_t(feature)];
    if (xy) *xy = reinterpret_cast<const double*>(f.points.data());
    if (n) *n = int32_t(f.points.size());
    return CB_OK;
}

cb_status cb_geometry_corner(const cb_geometry* g, int32_t corner, int32_t* loop, int32_t* vertex,
                             double* angle_deg, int32_t* n_c) {
    const Domain* d = validated(g);
    if (!d) return view_error(g, "cb_geometry_corner: the geometry is not validated");
    if (d->is_surface())
        return view_error(g, "cb_geometry_corner: the geometry is a triangulated surface: see cb_geometry_surface_corner");
    if (corner < 0 || corner >= int32_t(d->corners.size()))
        return view_error(g, "cb_geometry_corner: corner index out of range");
    clear_error(g->ctx);
    const Corner& c = d->corners[std::size_t(corner)];
    if (loop) *loop = c.loop;
    if (vertex) *vertex = c.vertex;
    if (angle_deg) *angle_deg = c.angle * 180 / kPi;
    if (n_c) *n_c = c.n;
    return CB_OK;
}

cb_status cb_geometry_measures(const cb_geometry* g, double* area, double* target_size) {
    const Domain* d = validated(g);
    if (!d) return view_error(g, "cb_geometry_measures: the geometry is not validated");
    clear_error(g->ctx);
    if (area) *area = d->area;
    if (target_size) *target_size = d->target_size;
    return CB_OK;
}

cb_status cb_geometry_write(const cb_geometry* g, const char** text, size_t* length) {
    const Domain* d = validated(g);
    if (!d) return view_error(g, "cb_geometry_write: the geometry is not validated");
    if (d->is_surface()) {
        if (text) *text = nullptr;
        char message[Failure::kMessageCapacity];
        std::snprintf(message, sizeof message,
                      "%.200s: error: writing a triangulated surface as format v1 is not implemented yet", d->name.c_str());
        return set_error(g->ctx, Status::not_implemented, {}, message);
    }
    return render(g->ctx, text, length, "cb_geometry_write: text is NULL",
                  [&](std::pmr::string& out) { write_cbg(*d, out); });
}

namespace {

// The name in effect: a validated geometry's, whose numbering is final and whose parts all
// hold their names (validation gives the default ones), so that no view allocates.
cb_status part_name(const cb_geometry* g, bool feature, int32_t index, const char** name, const char* what) {
    char message[Failure::kMessageCapacity];
    const Domain* d = validated(g);
    if (!d) {
        std::snprintf(message, sizeof message, "%s: the geometry is not validated", what);
        return view_error(g, message);
    }
    if (d->is_surface()) {
        std::snprintf(message, sizeof message, "%s: a triangulated surface's loops and features have no names yet", what);
        return view_error(g, message);
    }
    if (index < 0 || index >= int32_t(feature ? d->features.size() : d->loops.size())) {
        std::snprintf(message, sizeof message, "%s: %s index out of range", what, feature ? "feature" : "loop");
        return view_error(g, message);
    }
    if (!name) {
        std::snprintf(message, sizeof message, "%s: name is NULL", what);
        return view_error(g, message);
    }
    clear_error(g->ctx);
    *name = (feature ? d->features[std::size_t(index)].name : d->loops[std::size_t(index)].name).c_str();
    return CB_OK;
}

}  // namespace

cb_status cb_geometry_loop_name(const cb_geometry* g, int32_t loop, const char** name) {
    return part_name(g, false, loop, name, "cb_geometry_loop_name");
}

cb_status cb_geometry_feature_name(const cb_geometry* g, int32_t feature, const char** name) {
    return part_name(g, true, feature, name, "cb_geometry_feature_name");
}

/* ------------------------------------------------------------ surfaces -- */

namespace {

// The surface a view reads, or a usage error naming the call.
const Surface* surface_of(const cb_geometry* g, const char* what, cb_status* status) {
    if (!g) {
        *status = CB_ERR_USAGE;
        return nullptr;
    }
    if (!g->domain.is_surface()) {
        char message[128];
        std::snprintf(message, sizeof message, "%s: the geometry is planar, not a triangulated surface", what);
        *status = usage(g->ctx, message);
        return nullptr;
    }
    clear_error(g->ctx);
    return g->domain.surface;
}

cb_status surface_index_error(const cb_geometry* g, const char* what, int32_t i, std::size_t n, const char* things) {
    char message[160];
    std::snprintf(message, sizeof message, "%s: index %d out of range: the surface has %zu %s", what, int(i), n,
                  things);
    return usage(g->ctx, message);
}

}  // namespace

cb_status cb_geometry_is_surface(const cb_geometry* g, int32_t* is_surface) {
    if (!g) return CB_ERR_USAGE;
    if (!is_surface) return usage(g->ctx, "cb_geometry_is_surface: is_surface is NULL");
    clear_error(g->ctx);
    *is_surface = g->domain.is_surface() ? 1 : 0;
    return CB_OK;
}

cb_status cb_geometry_surface_summary(const cb_geometry* g, int32_t* n_vertices, int32_t* n_triangles,
                                      int32_t* euler_characteristic, int32_t* input_faces,
                                      int32_t* welded_vertices, double* total_gaussian_curvature,
                                      double* total_boundary_turning) {
    cb_status st = CB_OK;
    const Surface* s = surface_of(g, "cb_geometry_surface_summary", &st);
    if (!s) return st;
    if (n_vertices) *n_vertices = s->vertex_count();
    if (n_triangles) *n_triangles = s->triangle_count();
    if (euler_characteristic) *euler_characteristic = s->euler_characteristic;
    if (input_faces) *input_faces = s->input_faces;
    if (welded_vertices) *welded_vertices = s->welded_vertices;
    if (total_gaussian_curvature) *total_gaussian_curvature = s->total_gaussian_curvature;
    if (total_boundary_turning) *total_boundary_turning = s->total_boundary_turning;
    return CB_OK;
}

cb_status cb_geometry_surface_mesh(const cb_geometry* g, const double** xyz, const int32_t** triangles,
                                   const int32_t** neighbours, const int32_t** edge_tags) {
    static_assert(sizeof(Vec3) == 3 * sizeof(double), "points are handed out as n x 3 doubles");
    cb_status st = CB_OK;
    const Surface* s = surface_of(g, "cb_geometry_surface_mesh", &st);
    if (!s) return st;
    if (xyz) *xyz = reinterpret_cast<const double*>(s->points.data());
    if (triangles) *triangles = s->triangles.data();
    if (neighbours) *neighbours = s->neighbours.data();
    if (edge_tags) *edge_tags = s->edge_tags.data();
    return CB_OK;
}

cb_status cb_geometry_surface_loop(const cb_geometry* g, int32_t loop, const int32_t** vertices, int32_t* n) {
    cb_status st = CB_OK;
    const Surface* s = surface_of(g, "cb_geometry_surface_loop", &st);
    if (!s) return st;
    if (loop < 0 || std::size_t(loop) >= s->loops.size())
        return surface_index_error(g, "cb_geometry_surface_loop", loop, s->loops.size(), "loops");
    const SurfaceLoop& l = s->loops[std::size_t(loop)];
    if (vertices) *vertices = l.vertices.data();
    if (n) *n = int32_t(l.vertices.size());
    return CB_OK;
}

cb_status cb_geometry_surface_feature(const cb_geometry* g, int32_t feature, const int32_t** vertices,
                                      int32_t* n, int32_t* closed) {
    cb_status st = CB_OK;
    const Surface* s = surface_of(g, "cb_geometry_surface_feature", &st);
    if (!s) return st;
    if (feature < 0 || std::size_t(feature) >= s->features.size())
        return surface_index_error(g, "cb_geometry_surface_feature", feature, s->features.size(), "features");
    const SurfaceFeature& f = s->features[std::size_t(feature)];
    if (vertices) *vertices = f.vertices.data();
    if (n) *n = int32_t(f.vertices.size());
    if (closed) *closed = f.closed ? 1 : 0;
    return CB_OK;
}

cb_status cb_geometry_surface_corner(const cb_geometry* g, int32_t corner, int32_t* vertex, int32_t* from,
                                     int32_t* to, double* angle_deg, int32_t* n_c) {
    cb_status st = CB_OK;
    const Surface* s = surface_of(g, "cb_geometry_surface_corner", &st);
    if (!s) return st;
    if (corner < 0 || std::size_t(corner) >= s->corners.size())
        return surface_index_error(g, "cb_geometry_surface_corner", corner, s->corners.size(), "corners");
    const SurfaceCorner& c = s->corners[std::size_t(corner)];
    if (vertex) *vertex = c.vertex;
    if (from) *from = c.from;
    if (to) *to = c.to;
    if (angle_deg) *angle_deg = c.angle * 180 / kPi;
    if (n_c) *n_c = c.n;
    return CB_OK;
}

cb_status cb_geometry_surface_curvature(const cb_geometry* g, const double** angle_defect) {
    cb_status st = CB_OK;
    const Surface* s = surface_of(g, "cb_geometry_surface_curvature", &st);
    if (!s) return st;
    if (angle_defect) *angle_defect = s->angle_defect.data();
    return CB_OK;
}

cb_status cb_geometry_surface_origin(const cb_geometry* g, const int32_t** input_point,
                                     const int32_t** input_triangle) {
    cb_status st = CB_OK;
    const Surface* s = surface_of(g, "cb_geometry_surface_origin", &st);
    if (!s) return st;
    if (input_point) *input_point = s->source_point.data();
    if (input_triangle) *input_triangle = s->source_triangle.data();
    return CB_OK;
}

/* ------------------------------------------------------------- results -- */

namespace {

const char* const kStageNames[] = {"geometry", "triangulate", "field", "layout", "divisions", "mesh"};

// Reads the fields a caller's (possibly older, shorter) options struct holds.
cb_options effective_options(const cb_options* given) {
    cb_options o;
    cb_options_init(&o, sizeof o);
    if (given) {
        std::size_t n = given->struct_size < sizeof o ? given->struct_size : sizeof o;
        std::memcpy(&o, given, n);
        o.struct_size = sizeof o;
    }
    return o;
}

bool progress(const cb_options& o, int32_t stage, double fraction) {
    return !o.progress || o.progress(o.progress_user, stage, fraction) == 0;
}

// The triangulator's progress (true: go on) through the caller's (0: go on).
bool triangulate_progress(void* user, double fraction) {
    return progress(*static_cast<const cb_options*>(user), CB_STAGE_TRIANGULATE, fraction);
}

void triangulate_stage(cb_result& r, const cb_options& o) {
    Clock::time_point start = Clock::now();
    Metric metric(r.geometry->domain, o.size);
    TriangulateOptions t;
    t.min_angle_deg = o.min_angle_deg;
    t.max_vertices = o.max_vertices;
    if (o.progress) {
        t.progress = triangulate_progress;
        t.progress_user = const_cast<cb_options*>(&o);
    }
    void* p = r.ctx->arena.allocate(sizeof(TriMesh), alignof(TriMesh));
    // A surface's triangulation is, until remeshing comes, its own cleaned triangles.
    const Domain& d = r.geometry->domain;
    r.trimesh = new (p) TriMesh(d.is_surface() ? surface_trimesh(*d.surface, &r.ctx->arena)
                                               : triangulate(d, metric, t, &r.ctx->arena));
    r.stage = CB_STAGE_TRIANGULATE;
    r.triangulate_ms = ms_since(start);
    if (!progress(o, CB_STAGE_TRIANGULATE, 1.0))
        throw Failure(Status::cancelled, {}, "cancelled by the progress callback after triangulate");
}

void field_stage(cb_result& r, const cb_options& o) {
    Clock::time_point start = Clock::now();
    Metric metric(r.geometry->domain, o.size);  // the triangulation's metric, built the same way
    FieldOptions f;
    f.w1 = r.w1;
    f.w2 = r.w2;
    f.smooth_iterations = o.smooth_iterations;
    void* p = r.ctx->arena.allocate(sizeof(CrossField), alignof(CrossField));
    r.field = new (p)
        CrossField(compute_cross_field(r.geometry->domain, *r.trimesh, metric, f, &r.ctx->arena));
    r.stage = CB_STAGE_FIELD;
    r.field_ms = ms_since(start);
    if (!progress(o, CB_STAGE_FIELD, 1.0))
        throw Failure(Status::cancelled, {}, "cancelled by the progress callback after field");
}

// Separatrices traced over the field, then the blocks they cut (paper §5, §7). An invalid
// layout is a Failure(Status::stage), never a result.
void layout_stage(cb_result& r, const cb_options& o) {
    Clock::time_point start = Clock::now();
    Metric metric(r.geometry->domain, o.size);  // the triangulation's metric, built the same way
    void* p = r.ctx->arena.allocate(sizeof(Layout), alignof(Layout));
    r.layout = new (p) Layout(
        compute_layout(r.geometry->domain, *r.trimesh, *r.field, metric, SeparatrixOptions{}, &r.ctx->arena));
    r.stage = CB_STAGE_LAYOUT;
    r.layout_ms = ms_since(start);
    if (!progress(o, CB_STAGE_LAYOUT, 1.0))
        throw Failure(Status::cancelled, {}, "cancelled by the progress callback after layout");
}

DivisionOptions division_options(const cb_options& o) {
    DivisionOptions d;
    d.max_nodes = o.max_division_nodes;
    d.max_seconds = o.max_division_seconds;
    return d;
}

// Integer division numbers on the layout's arcs, by exact branch and bound (paper §7). A
// layout no template set fits is a Failure(Status::stage), never a result.
void divisions_stage(cb_result& r, const cb_options& o) {
    Clock::time_point start = Clock::now();
    Metric metric(r.geometry->domain, o.size);  // the triangulation's metric, built the same way
    void* p = r.ctx->arena.allocate(sizeof(Divisions), alignof(Divisions));
    r.divisions = new (p) Divisions(compute_divisions(*r.layout, metric, division_options(o), &r.ctx->arena));
    r.stage = CB_STAGE_DIVISIONS;
    r.divisions_ms = ms_since(start);
    if (!progress(o, CB_STAGE_DIVISIONS, 1.0))
        throw Failure(Status::cancelled, {}, "cancelled by the progress callback after divisions");
}

// The block-structured quad mesh on the divisions. A mesh that keeps an inverted quad is a
// Failure(Status::stage), never a result.
void mesh_stage(cb_result& r, const cb_options& o) {
    Clock::time_point start = Clock::now();
    Metric metric(r.geometry->domain, o.size);
    MeshOptions m;
    m.smoothing_sweeps = o.mesh_smoothing_sweeps;
    // The divisions may be solved again here, without the collapses the mesh cannot lay flat.
    void* p = r.ctx->arena.allocate(sizeof(QuadMesh), alignof(QuadMesh));
    r.quads = new (p) QuadMesh(
        mesh_with_sound_collapses(*r.layout, r.geometry->domain, metric, division_options(o), m, *r.divisions, &r.ctx->arena));
    // The grids' coordinates, so that a caller reads a grid as one array.
    const std::size_t n = r.quads->grid_vertices.size();
    double* xy = static_cast<double*>(r.ctx->arena.allocate(std::max<std::size_t>(n, 1) * 2 * sizeof(double), alignof(double)));
    for (std::size_t k = 0; k < n; ++k) {
        const Vec2 v = r.quads->vertices[std::size_t(r.quads->grid_vertices[k])];
        xy[2 * k] = v.x;
        xy[2 * k + 1] = v.y;
    }
    r.grid_xy = xy;
    r.stage = CB_STAGE_MESH;
    r.mesh_ms = ms_since(start);
    if (!progress(o, CB_STAGE_MESH, 1.0))
        throw Failure(Status::cancelled, {}, "cancelled by the progress callback after mesh");
}

}  // namespace

cb_status cb_decompose(cb_context* ctx, cb_geometry* g, const cb_options* options, cb_result** out) {
    if (out) *out = nullptr;
    if (!ctx || !g || !out) return usage(ctx, "cb_decompose: ctx, g and out must not be NULL");
    if (g->ctx != ctx) return usage(ctx, "cb_decompose: the geometry belongs to another context");
    if (options && options->struct_size < sizeof(size_t))
        return usage(ctx, "cb_decompose: options->struct_size is not set (call cb_options_init)");
    cb_options o = effective_options(options);
    if (o.until < CB_STAGE_GEOMETRY || o.until > CB_STAGE_MESH)
        return usage(ctx, "cb_decompose: options->until is not a CB_STAGE_* value");
    if (o.smooth_iterations < 0 || !(o.size >= 0) || !(o.min_angle_deg > 0 && o.min_angle_deg < 60) ||
        o.max_vertices < 3)
        return usage(ctx, "cb_decompose: an option is out of range");
    if (o.max_division_nodes < 1)
        return usage(ctx, "cb_decompose: options->max_division_nodes must be >= 1");
    if (!(o.max_division_seconds >= 0))
        return usage(ctx, "cb_decompose: options->max_division_seconds must be >= 0 (0: no limit)");
    if (o.mesh_smoothing_sweeps < 0)
        return usage(ctx, "cb_decompose: options->mesh_smoothing_sweeps must be >= 0");
    Clock::time_point start = Clock::now();
    cb_result* r = nullptr;
    cb_status s = guarded(ctx, [&] {
        Domain& d = g->domain;
        if (!d.validated) validate_domain(d);
        if (!progress(o, CB_STAGE_GEOMETRY, 1.0))
            throw Failure(Status::cancelled, {}, "cancelled by the progress callback after geometry");
        // Never a silent skip: a surface runs triangulate (its own triangles), field, layout
        // and divisions; the mesh stage is not written for surfaces yet (issue 19).
        if (d.is_surface() && o.until > CB_STAGE_DIVISIONS)
            fail(Status::not_implemented, {},
                 "%.200s: error: the %s stage on a triangulated surface is not implemented yet: a triangulated "
                 "surface runs to the divisions stage only (until = CB_STAGE_DIVISIONS, crossblock --until divisions)",
                 d.name.c_str(), "mesh");
        void* p = ctx->arena.allocate(sizeof(cb_result), alignof(cb_result));
        cb_result* run = new (p) cb_result;
        run->ctx = ctx;
        run->geometry = g;
        run->target_size = o.size > 0 ? o.size : d.target_size;
        run->w1 = o.w1 >= 0 ? o.w1 : d.w1;
        run->w2 = o.w2 >= 0 ? o.w2 : d.w2;
        if (o.until >= CB_STAGE_TRIANGULATE) triangulate_stage(*run, o);
        if (o.until >= CB_STAGE_FIELD) field_stage(*run, o);
        if (o.until >= CB_STAGE_LAYOUT) layout_stage(*run, o);
        if (o.until >= CB_STAGE_DIVISIONS) divisions_stage(*run, o);
        if (o.until >= CB_STAGE_MESH) mesh_stage(*run, o);
        run->total_ms = d.parse_ms + ms_since(start);
        r = run;
    });
    if (s == CB_OK) *out = r;
    return s;
}

cb_status cb_result_stage(const cb_result* r, int32_t* stage) {
    if (!r || !stage) return r ? usage(r->ctx, "cb_result_stage: stage is NULL") : CB_ERR_USAGE;
    clear_error(r->ctx);
    *stage = r->stage;
    return CB_OK;
}

cb_status cb_result_geometry(const cb_result* r, const cb_geometry** g) {
    if (!r || !g) return r ? usage(r->ctx, "cb_result_geometry: g is NULL") : CB_ERR_USAGE;
    clear_error(r->ctx);
    *g = r->geometry;
    return CB_OK;
}

cb_status cb_result_report(cb_result* r, const char** json, size_t* length) {
    if (!r) return CB_ERR_USAGE;
    return render(r->ctx, json, length, "cb_result_report: json is NULL", [&](std::pmr::string& out) {
        RunSummary run;
        run.domain = &r->geometry->domain;
        run.stage = r->stage;
        run.total_ms = r->total_ms;
        run.arena_peak_bytes = r->ctx->arena.peak();
        run.target_size = r->target_size;
        run.w1 = r->w1;
        run.w2 = r->w2;
        run.trimesh = r->trimesh;
        run.triangulate_ms = r->triangulate_ms;
        run.field = r->field;
        run.field_ms = r->field_ms;
        run.layout = r->layout;
        run.layout_ms = r->layout_ms;
        run.divisions = r->divisions;
        run.divisions_ms = r->divisions_ms;
        run.quads = r->quads;
        run.mesh_ms = r->mesh_ms;
        write_report(run, out);
    });
}

cb_status cb_result_svg(cb_result* r, const char** svg, size_t* length) {
    if (!r) return CB_ERR_USAGE;
    if (r->geometry->domain.is_surface()) {
        if (svg) *svg = nullptr;
        char message[Failure::kMessageCapacity];
        std::snprintf(message, sizeof message, "%.200s: error: an SVG picture of a triangulated surface is not "
                      "implemented yet", r->geometry->domain.name.c_str());
        return set_error(r->ctx, Status::not_implemented, {}, message);
    }
    return render(r->ctx, svg, length, "cb_result_svg: svg is NULL", [&](std::pmr::string& out) {
        if (r->quads)
            write_quadmesh_svg(r->geometry->domain, *r->layout, *r->quads, out);
        else if (r->layout)
            write_layout_svg(r->geometry->domain, *r->trimesh, *r->field, *r->layout, r->divisions, out);
        else if (r->field)
            write_field_svg(r->geometry->domain, *r->trimesh, *r->field, out);
        else if (r->trimesh)
            write_trimesh_svg(r->geometry->domain, *r->trimesh, out);
        else
            write_geometry_svg(r->geometry->domain, out);
    });
}

namespace {

// The mesh files need a mesh: the triangulation until the quad mesh exists.
template <class Write>
cb_status mesh_file(cb_result* r, const char** text, size_t* length, const char* what, Write&& write) {
    if (!r) return CB_ERR_USAGE;
    if (!r->trimesh) {
        if (text) *text = nullptr;
        char message[128];
        std::snprintf(message, sizeof message, "%s: the result has no mesh before the triangulate stage", what);
        return usage(r->ctx, message);
    }
    return render(r->ctx, text, length, what,
                  [&](std::pmr::string& out) { write(r->geometry->domain, *r->trimesh, r->field, out); });
}

}  // namespace

cb_status cb_result_msh(cb_result* r, const char** msh, size_t* length) {
    if (r && r->quads)
        return render(r->ctx, msh, length, "cb_result_msh: msh is NULL", [&](std::pmr::string& out) {
            write_quadmesh_msh(r->geometry->domain, *r->layout, *r->quads, out);
        });
    // Its physical groups are the planar loops' and features': not written for a surface yet.
    if (r && r->trimesh && r->geometry->domain.is_surface()) {
        if (msh) *msh = nullptr;
        char message[Failure::kMessageCapacity];
        std::snprintf(message, sizeof message, "%.200s: error: an MSH file of a triangulated surface is not "
                      "implemented yet (the VTK file has the surface and its field)", r->geometry->domain.name.c_str());
        return set_error(r->ctx, Status::not_implemented, {}, message);
    }
    // The triangles only: a CFD code reads the mesh, the field is for looking at (VTK).
    return mesh_file(r, msh, length, "cb_result_msh",
                     [](const Domain& d, const TriMesh& m, const CrossField*, std::pmr::string& out) {
                         write_trimesh_msh(d, m, out);
                     });
}

cb_status cb_result_vtk(cb_result* r, const char** vtk, size_t* length) {
    if (r && r->quads)
        return render(r->ctx, vtk, length, "cb_result_vtk: vtk is NULL",
                      [&](std::pmr::string& out) { write_quadmesh_vtk(*r->quads, out); });
    // At the layout stage the picture a viewer wants is the layout's arcs and nodes.
    if (r && r->layout)
        return render(r->ctx, vtk, length, "cb_result_vtk: vtk is NULL", [&](std::pmr::string& out) {
            write_layout_vtk(r->geometry->domain, *r->layout, r->divisions, out);
        });
    return mesh_file(r, vtk, length, "cb_result_vtk",
                     [](const Domain& d, const TriMesh& m, const CrossField* f, std::pmr::string& out) {
                         write_trimesh_vtk(d, m, f, out);
                     });
}

cb_status cb_result_triangles(const cb_result* r, const double** xy, int32_t* n_vertices,
                              const int32_t** triangles, int32_t* n_triangles) {
    if (!r) return CB_ERR_USAGE;
    if (!r->trimesh) return usage(r->ctx, "cb_result_triangles: the result has no triangulation");
    clear_error(r->ctx);
    const TriMesh& m = *r->trimesh;
    if (xy) *xy = reinterpret_cast<const double*>(m.vertices.data());
    if (n_vertices) *n_vertices = m.vertex_count();
    if (triangles) *triangles = m.triangles.data();
    if (n_triangles) *n_triangles = m.triangle_count();
    return CB_OK;
}

cb_status cb_result_triangle_adjacency(const cb_result* r, const int32_t** neighbours,
                                       const int32_t** edge_tags) {
    if (!r) return CB_ERR_USAGE;
    if (!r->trimesh) return usage(r->ctx, "cb_result_triangle_adjacency: the result has no triangulation");
    clear_error(r->ctx);
    if (neighbours) *neighbours = r->trimesh->neighbours.data();
    if (edge_tags) *edge_tags = r->trimesh->edge_tags.data();
    return CB_OK;
}

namespace {

// The part of a result a call reads (its cross-field, its layout), or a usage error naming
// the call and what is missing before which stage.
template <class Part>
const Part* part_of(const cb_result* r, Part* cb_result::*part, const char* what, const char* missing,
                    cb_status* status) {
    if (!r) {
        *status = CB_ERR_USAGE;
        return nullptr;
    }
    if (!(r->*part)) {
        char message[128];
        std::snprintf(message, sizeof message, "%s: the result has no %s", what, missing);
        *status = usage(r->ctx, message);
        return nullptr;
    }
    return r->*part;
}

const CrossField* field_of(const cb_result* r, const char* what, cb_status* status) {
    return part_of(r, &cb_result::field, what, "cross-field before the field stage", status);
}

const Layout* layout_of(const cb_result* r, const char* what, cb_status* status) {
    return part_of(r, &cb_result::layout, what, "layout before the layout stage", status);
}

const Divisions* divisions_of(const cb_result* r, const char* what, cb_status* status) {
    return part_of(r, &cb_result::divisions, what, "divisions before the divisions stage", status);
}

const QuadMesh* quads_of(const cb_result* r, const char* what, cb_status* status) {
    return part_of(r, &cb_result::quads, what, "quad mesh before the mesh stage", status);
}

// whole is what holds the things: the "field" (singularities, corners) or the "layout" (nodes, ...).
cb_status index_error(const cb_result* r, const char* what, int32_t i, std::size_t n, const char* things,
                      const char* whole = "field") {
    char message[160];
    std::snprintf(message, sizeof message, "%s: index %d out of range: the %s has %zu %s", what,
                  int(i), whole, n, things);
    return usage(r->ctx, message);
}

}  // namespace

cb_status cb_result_field_counts(const cb_result* r, int32_t* singularities, int32_t* corners,
                                 int32_t* euler_characteristic) {
    cb_status s = CB_OK;
    const CrossField* f = field_of(r, "cb_result_field_counts", &s);
    if (!f) return s;
    clear_error(r->ctx);
    if (singularities) *singularities = int32_t(f->singularities.size());
    if (corners) *corners = int32_t(f->corners.size());
    if (euler_characteristic) *euler_characteristic = f->euler_characteristic;
    return CB_OK;
}

cb_status cb_result_singularity(const cb_result* r, int32_t i, int32_t* k, double* x, double* y,
                                double* z, int32_t* triangle) {
    cb_status s = CB_OK;
    const CrossField* f = field_of(r, "cb_result_singularity", &s);
    if (!f) return s;
    if (i < 0 || std::size_t(i) >= f->singularities.size())
        return index_error(r, "cb_result_singularity", i, f->singularities.size(), "singularities");
    clear_error(r->ctx);
    const Singularity& one = f->singularities[std::size_t(i)];
    if (k) *k = one.k;
    if (x) *x = one.at.x;
    if (y) *y = one.at.y;
    if (z) *z = one.at.z;
    if (triangle) *triangle = one.triangle;
    return CB_OK;
}

cb_status cb_result_field_corner(const cb_result* r, int32_t i, int32_t* vertex, double* angle_deg,
                                 int32_t* n_c) {
    cb_status s = CB_OK;
    const CrossField* f = field_of(r, "cb_result_field_corner", &s);
    if (!f) return s;
    if (i < 0 || std::size_t(i) >= f->corners.size())
        return index_error(r, "cb_result_field_corner", i, f->corners.size(), "corners");
    clear_error(r->ctx);
    const FieldCorner& c = f->corners[std::size_t(i)];
    if (vertex) *vertex = c.vertex;
    if (angle_deg) *angle_deg = c.angle * 180 / kPi;
    if (n_c) *n_c = c.n;
    return CB_OK;
}

cb_status cb_result_crosses(const cb_result* r, const double** theta, const double** frames,
                            int32_t* n_vertices) {
    cb_status s = CB_OK;
    const CrossField* f = field_of(r, "cb_result_crosses", &s);
    if (!f) return s;
    clear_error(r->ctx);
    if (theta) *theta = f->theta.data();
    if (frames) *frames = reinterpret_cast<const double*>(f->frames.data());
    if (n_vertices) *n_vertices = int32_t(f->theta.size());
    return CB_OK;
}

cb_status cb_result_layout_counts(const cb_result* r, int32_t* nodes, int32_t* arcs, int32_t* blocks,
                                  int32_t* separatrices, int32_t* t_junctions) {
    cb_status s = CB_OK;
    const Layout* l = layout_of(r, "cb_result_layout_counts", &s);
    if (!l) return s;
    clear_error(r->ctx);
    if (nodes) *nodes = int32_t(l->nodes.size());
    if (arcs) *arcs = int32_t(l->arcs.size());
    if (blocks) *blocks = int32_t(l->blocks.size());
    if (separatrices) *separatrices = int32_t(l->separatrices.lines.size());
    if (t_junctions) *t_junctions = l->separatrices.t_junctions;
    return CB_OK;
}

cb_status cb_result_layout_node(const cb_result* r, int32_t i, int32_t* kind, double* x, double* y,
                                double* z, int32_t* ref) {
    cb_status s = CB_OK;
    const Layout* l = layout_of(r, "cb_result_layout_node", &s);
    if (!l) return s;
    if (i < 0 || std::size_t(i) >= l->nodes.size())
        return index_error(r, "cb_result_layout_node", i, l->nodes.size(), "nodes", "layout");
    clear_error(r->ctx);
    const LayoutNode& n = l->nodes[std::size_t(i)];
    if (kind) *kind = int32_t(n.kind);
    const bool space = l->on_surface();
    if (x) *x = space ? n.space_at.x : n.at.x;
    if (y) *y = space ? n.space_at.y : n.at.y;
    if (z) *z = space ? n.space_at.z : 0;  // 0: a planar domain
    if (ref) *ref = n.ref;
    return CB_OK;
}

cb_status cb_result_layout_arc(const cb_result* r, int32_t i, int32_t* kind, int32_t* ref, int32_t* from,
                               int32_t* to, const double** xy, int32_t* n_points) {
    cb_status s = CB_OK;
    const Layout* l = layout_of(r, "cb_result_layout_arc", &s);
    if (!l) return s;
    if (i < 0 || std::size_t(i) >= l->arcs.size())
        return index_error(r, "cb_result_layout_arc", i, l->arcs.size(), "arcs", "layout");
    if (xy && l->on_surface()) {
        // The points are in space there; this accessor gives pairs.
        *xy = nullptr;
        return set_error(r->ctx, Status::not_implemented, {},
                         "cb_result_layout_arc: the points of an arc on a triangulated surface are in space, and "
                         "an accessor with x, y, z is not implemented yet (pass xy = NULL for the rest)");
    }
    clear_error(r->ctx);
    const LayoutArc& a = l->arcs[std::size_t(i)];
    if (kind) *kind = int32_t(a.kind);
    if (ref) *ref = a.ref;
    if (from) *from = a.from;
    if (to) *to = a.to;
    if (xy) *xy = reinterpret_cast<const double*>(l->points.data() + a.first);
    if (n_points) *n_points = a.count;
    return CB_OK;
}

cb_status cb_result_block(const cb_result* r, int32_t i, int32_t corners[4], double* area) {
    cb_status s = CB_OK;
    const Layout* l = layout_of(r, "cb_result_block", &s);
    if (!l) return s;
    if (i < 0 || std::size_t(i) >= l->blocks.size())
        return index_error(r, "cb_result_block", i, l->blocks.size(), "blocks", "layout");
    clear_error(r->ctx);
    const LayoutBlock& b = l->blocks[std::size_t(i)];
    if (corners)
        for (int c = 0; c < 4; ++c) corners[c] = b.corners[c];
    if (area) *area = b.area;
    return CB_OK;
}

cb_status cb_result_block_side(const cb_result* r, int32_t block, int32_t side, const int32_t** arcs,
                               int32_t* n_arcs) {
    cb_status s = CB_OK;
    const Layout* l = layout_of(r, "cb_result_block_side", &s);
    if (!l) return s;
    if (block < 0 || std::size_t(block) >= l->blocks.size())
        return index_error(r, "cb_result_block_side", block, l->blocks.size(), "blocks", "layout");
    if (side < 0 || side > 3) {
        char message[128];
        std::snprintf(message, sizeof message,
                      "cb_result_block_side: side %d out of range: a block has sides 0 to 3", int(side));
        return usage(r->ctx, message);
    }
    clear_error(r->ctx);
    const LayoutBlock& b = l->blocks[std::size_t(block)];
    if (arcs) *arcs = l->block_arcs.data() + b.first + b.side_start[side];
    if (n_arcs) *n_arcs = b.side_start[side + 1] - b.side_start[side];
    return CB_OK;
}

cb_status cb_result_divisions_summary(const cb_result* r, int32_t* status, double* objective, double* bound,
                                      int64_t* nodes, int32_t* transition_blocks, int32_t* zero_segments) {
    cb_status s = CB_OK;
    const Divisions* d = divisions_of(r, "cb_result_divisions_summary", &s);
    if (!d) return s;
    clear_error(r->ctx);
    if (status) *status = int32_t(d->status);
    if (objective) *objective = d->objective;
    if (bound) *bound = d->bound;
    if (nodes) *nodes = d->nodes;
    if (transition_blocks) *transition_blocks = int32_t(d->transition_blocks.size());
    if (zero_segments) *zero_segments = d->zero_segments;
    return CB_OK;
}

cb_status cb_result_segment_divisions(const cb_result* r, int32_t arc, double* target, int32_t* rounded,
                                      int32_t* n) {
    cb_status s = CB_OK;
    const Divisions* d = divisions_of(r, "cb_result_segment_divisions", &s);
    if (!d) return s;
    if (arc < 0 || std::size_t(arc) >= d->n.size())
        return index_error(r, "cb_result_segment_divisions", arc, d->n.size(), "arcs", "layout");
    clear_error(r->ctx);
    double t = d->target[std::size_t(arc)];
    if (target) *target = t;
    if (rounded) *rounded = int32_t(std::lround(t));
    if (n) *n = d->n[std::size_t(arc)];
    return CB_OK;
}

cb_status cb_result_block_divisions(const cb_result* r, int32_t block, int32_t n_sides[4], int32_t* transition) {
    cb_status s = CB_OK;
    const Divisions* d = divisions_of(r, "cb_result_block_divisions", &s);
    if (!d) return s;
    const Layout& l = *r->layout;  // the divisions are the layout's
    if (block < 0 || std::size_t(block) >= l.blocks.size())
        return index_error(r, "cb_result_block_divisions", block, l.blocks.size(), "blocks", "layout");
    clear_error(r->ctx);
    const LayoutBlock& b = l.blocks[std::size_t(block)];
    if (n_sides)
        for (int side = 0; side < 4; ++side) {
            int32_t sum = 0;
            for (int32_t e = b.side_start[side]; e < b.side_start[side + 1]; ++e)
                sum += d->n[std::size_t(l.block_arcs[std::size_t(b.first + e)] >> 1)];
            n_sides[side] = sum;
        }
    if (transition) *transition = d->transition[std::size_t(block)] ? 1 : 0;
    return CB_OK;
}

cb_status cb_result_mesh_summary(const cb_result* r, int32_t* n_vertices, int32_t* n_quads, int32_t* n_grids,
                                 int32_t* irregular_vertices, double* min_scaled_jacobian,
                                 double* mean_scaled_jacobian) {
    cb_status s = CB_OK;
    const QuadMesh* m = quads_of(r, "cb_result_mesh_summary", &s);
    if (!m) return s;
    clear_error(r->ctx);
    if (n_vertices) *n_vertices = int32_t(m->vertices.size());
    if (n_quads) *n_quads = m->quad_count();
    if (n_grids) *n_grids = int32_t(m->grids.size());
    if (irregular_vertices) *irregular_vertices = m->quality.irregular_vertices;
    if (min_scaled_jacobian) *min_scaled_jacobian = m->quality.min_scaled_jacobian;
    if (mean_scaled_jacobian) *mean_scaled_jacobian = m->quality.mean_scaled_jacobian;
    return CB_OK;
}

cb_status cb_result_quad_mesh(const cb_result* r, const double** xy, int32_t* n_vertices, const int32_t** quads,
                              const int32_t** quad_block, int32_t* n_quads) {
    cb_status s = CB_OK;
    const QuadMesh* m = quads_of(r, "cb_result_quad_mesh", &s);
    if (!m) return s;
    clear_error(r->ctx);
    if (xy) *xy = reinterpret_cast<const double*>(m->vertices.data());
    if (n_vertices) *n_vertices = int32_t(m->vertices.size());
    if (quads) *quads = m->quads.data();
    if (quad_block) *quad_block = m->quad_block.data();
    if (n_quads) *n_quads = m->quad_count();
    return CB_OK;
}

cb_status cb_result_grid(const cb_result* r, int32_t i, int32_t* block, int32_t* patch, int32_t* ni, int32_t* nj,
                         const int32_t** vertices, const double** xy) {
    cb_status s = CB_OK;
    const QuadMesh* m = quads_of(r, "cb_result_grid", &s);
    if (!m) return s;
    if (i < 0 || std::size_t(i) >= m->grids.size())
        return index_error(r, "cb_result_grid", i, m->grids.size(), "grids", "quad mesh");
    clear_error(r->ctx);
    const StructuredGrid& g = m->grids[std::size_t(i)];
    if (block) *block = g.block;
    if (patch) *patch = g.patch;
    if (ni) *ni = g.ni;
    if (nj) *nj = g.nj;
    if (vertices) *vertices = m->grid_vertices.data() + g.first;
    if (xy) *xy = r->grid_xy + 2 * std::size_t(g.first);
    return CB_OK;
}

cb_status cb_result_mesh_figures(const cb_result* r, double* min_edge_metric_length,
                                 double* min_vertex_metric_distance, double* max_neighbour_area_ratio,
                                 double* max_edge_ratio, double* edge_metric_length_p05,
                                 double* edge_metric_length_p50, double* edge_metric_length_p95,
                                 double* edge_share_near_target) {
    cb_status s = CB_OK;
    const QuadMesh* m = quads_of(r, "cb_result_mesh_figures", &s);
    if (!m) return s;
    clear_error(r->ctx);
    const MeshFigures& f = m->figures;  // the report's, the same numbers (io/report.cpp)
    if (min_edge_metric_length) *min_edge_metric_length = f.min_edge_metric_length;
    if (min_vertex_metric_distance) *min_vertex_metric_distance = f.min_vertex_metric_distance;
    if (max_neighbour_area_ratio) *max_neighbour_area_ratio = f.max_neighbour_area_ratio;
    if (max_edge_ratio) *max_edge_ratio = f.max_edge_ratio;
    if (edge_metric_length_p05) *edge_metric_length_p05 = f.edge_length_p05;
    if (edge_metric_length_p50) *edge_metric_length_p50 = f.edge_length_p50;
    if (edge_metric_length_p95) *edge_metric_length_p95 = f.edge_length_p95;
    if (edge_share_near_target) *edge_share_near_target = f.edge_share_near_target;
    return CB_OK;
}

namespace {

// The structured-grid files need the quad mesh.
template <class Write>
cb_status grid_file(cb_result* r, const char** text, size_t* length, const char* what, Write&& write) {
    cb_status s = CB_OK;
    if (text) *text = nullptr;
    const QuadMesh* m = quads_of(r, what, &s);
    if (!m) return s;
    return render(r->ctx, text, length, what, [&](std::pmr::string& out) { write(*m, out); });
}

}  // namespace

cb_status cb_result_plot3d(cb_result* r, const char** text, size_t* length) {
    return grid_file(r, text, length, "cb_result_plot3d",
                     [](const QuadMesh& m, std::pmr::string& out) { write_plot3d(m, out); });
}

cb_status cb_result_connectivity(cb_result* r, const char** text, size_t* length) {
    return grid_file(r, text, length, "cb_result_connectivity",
                     [&](const QuadMesh& m, std::pmr::string& out) {
                         write_connectivity(r->geometry->domain, *r->layout, m, out);
                     });
}

cb_status cb_result_su2(cb_result* r, const char** text, size_t* length) {
    return grid_file(r, text, length, "cb_result_su2", [&](const QuadMesh& m, std::pmr::string& out) {
        write_su2(r->geometry->domain, *r->layout, m, out);
    });
}
