// libFuzzer target for the geometry readers (format v1, design §6, and Triangle's .poly), through the public C API only.
//
// Every input is fed to both readers, three ways:
//   (a) in a heap context capped at kMemoryLimit, so that a huge claimed count ends in
//       CB_ERR_NOMEM or CB_ERR_LIMIT instead of exhausting the fuzzer; a parsed geometry
//       is then decomposed to CB_STAGE_GEOMETRY and its report and SVG rendered, and its
//       corners checked against angles recomputed from the loops (paper Eq. 10);
//   (b) a parsed geometry is written as format v1, the text parsed again, and every view
//       compared bit for bit (cb_geometry_write promises "the same geometry, bit for bit");
//   (c) in a small fixed buffer (2 KiB .. 64 KiB, chosen from the input), where most inputs
//       run out of memory part way; the outcome must agree with (a) unless it is
//       CB_ERR_NOMEM, and after cb_context_reset the context must parse a small square as
//       a fresh one does.
// A broken invariant aborts, so the fuzzer records the input. Builds with g++ as well:
// fuzz/replay.cpp runs the corpus through it in `make test`.
#include <crossblock.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <tuple>
#include <vector>

namespace {

constexpr size_t kMemoryLimit = size_t(64) << 20;
constexpr size_t kFixedUnit = 2048;
constexpr size_t kFixedSteps = 32;  // buffer sizes 2 KiB, 4 KiB, ... 64 KiB
// A fixed context this large must parse the small square (it needs under 2 KiB today).
constexpr size_t kSquareNeeds = 8192;
constexpr double kMaxCoordinate = 1e150;  // crossblock.h: "magnitude at most 1e150"

const char kSquare[] = "crossblock 1\nrect 0 0 1 1\n";

// Aligned for the context header; the only mutable static, reused by every input.
alignas(alignof(std::max_align_t)) unsigned char g_fixed[kFixedUnit * kFixedSteps];

[[noreturn]] void violated(const char* file, int line, const char* what, const char* format, ...) {
    std::fprintf(stderr, "%s:%d: fuzz_geometry invariant violated: %s\n", file, line, what);
    if (format) {
        va_list args;
        va_start(args, format);
        std::vfprintf(stderr, format, args);
        va_end(args);
        std::fputc('\n', stderr);
    }
    std::fflush(stderr);
    std::abort();
}

#define CHECK(cond) \
    do { if (!(cond)) violated(__FILE__, __LINE__, #cond, nullptr); } while (0)
#define CHECKF(cond, ...) \
    do { if (!(cond)) violated(__FILE__, __LINE__, #cond, __VA_ARGS__); } while (0)

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// ---- the outcome of one cb_geometry_parse ----------------------------------------------

struct Outcome {
    cb_status status = CB_OK;
    std::string errmsg;
    int32_t line = 0, column = 0;
    int64_t offset = -1;
};

bool is_defined_status(cb_status s) { return s >= CB_OK && s <= CB_ERR_INTERNAL; }

// The status, message and location left by a call, checked against crossblock.h.
Outcome outcome_of(cb_context* ctx, cb_status s, const char* text, size_t length) {
    Outcome o;
    o.status = s;
    CHECKF(is_defined_status(s), "status %d", int(s));
    CHECKF(std::strcmp(cb_status_string(s), "unknown status") != 0, "status %d", int(s));
    const char* msg = cb_context_errmsg(ctx);
    CHECK(msg != nullptr);
    o.errmsg = msg;
    CHECK(cb_context_error_location(ctx, &o.line, &o.column, &o.offset) == CB_OK);
    if (s == CB_OK) {
        CHECKF(o.errmsg.empty(), "success left the message '%s'", msg);
        CHECK(o.line == 0 && o.column == 0 && o.offset == -1);
        return o;
    }
    CHECKF(s != CB_ERR_INTERNAL, "%s", msg);
    CHECK(!o.errmsg.empty());
    CHECK(o.errmsg.size() < 512);
    // Bad input is quoted escaped: a message never carries a control or non-ASCII byte.
    for (char c : o.errmsg)
        CHECKF(static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7f,
               "byte 0x%02x in '%s'", unsigned(static_cast<unsigned char>(c)), msg);
    if (o.line == 0) {
        CHECKF(o.column == 0 && o.offset == -1, "line 0, column %d, offset %lld: %s", int(o.column),
               static_cast<long long>(o.offset), msg);
        return o;
    }
    // A location points at a byte of the input (or its very end): its line is the number
    // of newlines before it plus one, its column the distance from that line's start.
    CHECKF(o.line >= 1 && o.column >= 1 && o.offset >= 0 && uint64_t(o.offset) <= length,
           "%d:%d offset %lld of %zu bytes: %s", int(o.line), int(o.column),
           static_cast<long long>(o.offset), length, msg);
    int64_t newlines = 0, line_start = 0;
    for (int64_t i = 0; i < o.offset; ++i)
        if (text[i] == '\n') {
            ++newlines;
            line_start = i + 1;
        }
    CHECKF(o.line == newlines + 1 && o.column == o.offset - line_start + 1,
           "reported %d:%d at offset %lld, which is %lld:%lld: %s", int(o.line), int(o.column),
           static_cast<long long>(o.offset), static_cast<long long>(newlines + 1),
           static_cast<long long>(o.offset - line_start + 1), msg);
    return o;
}

// A failed parse: the status is one cb_geometry_parse documents, the message names the input.
void check_parse_failure(cb_context* ctx, const Outcome& o, const char* name, int32_t format) {
    const cb_status s = o.status;
    CHECKF(s == CB_ERR_PARSE || s == CB_ERR_GEOMETRY || s == CB_ERR_LIMIT || s == CB_ERR_NOMEM ||
               (format == CB_FORMAT_POLY && s == CB_ERR_NOT_IMPLEMENTED),
           "status %d: %s", int(s), o.errmsg.c_str());
    if (s == CB_ERR_NOMEM) {
        size_t failed = 0;
        CHECK(cb_context_memory(ctx, nullptr, nullptr, nullptr, &failed) == CB_OK);
        CHECKF(failed > 0, "CB_ERR_NOMEM without a failed request: %s", o.errmsg.c_str());
        return;
    }
    char prefix[128];
    if (o.line > 0)
        std::snprintf(prefix, sizeof prefix, "%s:%d:%d: error: ", name, int(o.line), int(o.column));
    else
        std::snprintf(prefix, sizeof prefix, "%s: error: ", name);
    CHECKF(o.errmsg.compare(0, std::strlen(prefix), prefix) == 0, "expected '%s...', got '%s'", prefix,
           o.errmsg.c_str());
}

// ---- every view of a geometry ----------------------------------------------------------

struct CornerView {
    int32_t loop, vertex, n_c;
    double angle_deg;
};

struct Snapshot {
    int32_t loops = 0, features = 0, corners = 0, metric = 0;
    std::vector<std::vector<double>> loop_xy, feature_xy;
    std::vector<std::string> loop_names, feature_names;  // the names in effect (issue 16)
    std::vector<CornerView> corner;
    double area = 0, target_size = 0;
};

void check_point(const double* xy) {
    for (int k = 0; k < 2; ++k)
        CHECKF(std::isfinite(xy[k]) && std::fabs(xy[k]) <= kMaxCoordinate, "coordinate %.17g", xy[k]);
}

// Scales a vector by a power of two (exactly) so its larger component is in [1, 2).
void normalise_exponent(double& x, double& y) {
    double m = std::max(std::fabs(x), std::fabs(y));
    if (!(m > 0) || !std::isfinite(m)) return;
    int e = std::ilogb(m);
    x = std::ldexp(x, -e);
    y = std::ldexp(y, -e);
}

// The interior angle (degrees) at vertex i of a loop with the domain on its left. The edge
// vectors are scaled by powers of two, which leaves atan2 unchanged in the normal range but
// keeps the products of tiny (or huge) coordinate differences from underflowing.
double interior_angle_deg(const std::vector<double>& xy, size_t i) {
    const double pi = 3.14159265358979323846;
    size_t n = xy.size() / 2, h = (i + n - 1) % n, j = (i + 1) % n;
    double ux = xy[2 * i] - xy[2 * h], uy = xy[2 * i + 1] - xy[2 * h + 1];
    double vx = xy[2 * j] - xy[2 * i], vy = xy[2 * j + 1] - xy[2 * i + 1];
    normalise_exponent(ux, uy);
    normalise_exponent(vx, vy);
    double turn = std::atan2(ux * vy - uy * vx, ux * vx + uy * vy);
    return (pi - turn) * 180 / pi;
}

// Corners as crossblock.h defines them: every vertex whose n_c = round(angle / 90) is not 2
// is one, with that n_c and angle (marked vertices and a smooth hole's added corner may
// also be). Angles are recomputed here; near a rounding boundary of n_c, or a turn of
// exactly +-180 degrees, either answer is accepted.
void check_corners(const Snapshot& s) {
    std::vector<std::vector<int32_t>> corner_at(s.loop_xy.size());
    for (size_t l = 0; l < s.loop_xy.size(); ++l) corner_at[l].assign(s.loop_xy[l].size() / 2, -1);
    for (size_t i = 0; i < s.corner.size(); ++i)
        corner_at[size_t(s.corner[i].loop)][size_t(s.corner[i].vertex)] = int32_t(i);
    for (size_t l = 0; l < s.loop_xy.size(); ++l) {
        for (size_t v = 0; v < corner_at[l].size(); ++v) {
            double angle = interior_angle_deg(s.loop_xy[l], v);
            double q = angle / 90;
            bool clear_n = std::fabs(q - std::floor(q) - 0.5) > 1e-6;
            long n = std::max(1L, std::lround(q));  // at least a quarter: no cusp
            int32_t c = corner_at[l][v];
            if (c < 0) {
                CHECKF(!clear_n || n == 2,
                       "loop %zu vertex %zu: interior angle %.17g degrees (n_c %ld) but no corner; "
                       "points (%.17g, %.17g)", l, v, angle, n, s.loop_xy[l][2 * v], s.loop_xy[l][2 * v + 1]);
                continue;
            }
            const CornerView& k = s.corner[size_t(c)];
            bool straight_fold = (angle < 1e-6 || angle > 360 - 1e-6) &&
                                 (k.angle_deg < 1e-6 || k.angle_deg > 360 - 1e-6);
            CHECKF(straight_fold || std::fabs(k.angle_deg - angle) <= 1e-6,
                   "loop %zu vertex %zu: corner angle %.17g degrees, recomputed %.17g", l, v, k.angle_deg, angle);
            CHECKF(straight_fold || !clear_n || k.n_c == n, "loop %zu vertex %zu: n_c %d for %.17g degrees", l, v,
                   int(k.n_c), angle);
        }
    }
}

Snapshot snapshot(const cb_geometry* g) {
    Snapshot s;
    CHECK(cb_geometry_counts(g, &s.loops, &s.features, &s.corners, &s.metric) == CB_OK);
    CHECK(s.loops >= 1 && s.features >= 0 && s.corners >= 0 && s.metric >= 0);
    for (int32_t i = 0; i < s.loops; ++i) {
        const double* xy = nullptr;
        int32_t n = -1;
        CHECK(cb_geometry_loop(g, i, &xy, &n) == CB_OK);
        CHECKF(n >= 3 && xy != nullptr, "loop %d has %d points", int(i), int(n));
        for (int32_t k = 0; k < n; ++k) check_point(xy + 2 * k);
        s.loop_xy.emplace_back(xy, xy + 2 * size_t(n));
    }
    for (int32_t i = 0; i < s.features; ++i) {
        const double* xy = nullptr;
        int32_t n = -1;
        CHECK(cb_geometry_feature(g, i, &xy, &n) == CB_OK);
        CHECKF(n >= 2 && xy != nullptr, "feature %d has %d points", int(i), int(n));
        for (int32_t k = 0; k < n; ++k) check_point(xy + 2 * k);
        s.feature_xy.emplace_back(xy, xy + 2 * size_t(n));
    }
    // Every part has a name, none twice: its own, or loop_<i> / feature_<j> by its index.
    for (int32_t i = 0; i < s.loops + s.features; ++i) {
        const bool loop = i < s.loops;
        const int32_t index = loop ? i : i - s.loops;
        const char* name = nullptr;
        CHECK((loop ? cb_geometry_loop_name(g, index, &name) : cb_geometry_feature_name(g, index, &name)) == CB_OK);
        CHECKF(name != nullptr && name[0] != '\0', "%s %d has no name", loop ? "loop" : "feature", int(index));
        (loop ? s.loop_names : s.feature_names).emplace_back(name);
    }
    std::vector<std::string> names(s.loop_names);
    names.insert(names.end(), s.feature_names.begin(), s.feature_names.end());
    std::sort(names.begin(), names.end());
    CHECKF(std::adjacent_find(names.begin(), names.end()) == names.end(), "two parts of one name");
    std::vector<int32_t> holes_with_corner(size_t(s.loops), 0);
    for (int32_t i = 0; i < s.corners; ++i) {
        CornerView c{-1, -1, -1, -1};
        CHECK(cb_geometry_corner(g, i, &c.loop, &c.vertex, &c.angle_deg, &c.n_c) == CB_OK);
        CHECKF(c.loop >= 0 && c.loop < s.loops, "corner %d on loop %d", int(i), int(c.loop));
        CHECKF(c.vertex >= 0 && size_t(c.vertex) < s.loop_xy[size_t(c.loop)].size() / 2,
               "corner %d at vertex %d", int(i), int(c.vertex));
        CHECKF(c.angle_deg >= 0 && c.angle_deg <= 360, "corner angle %.17g", c.angle_deg);
        // n_c = round(angle / 90), at least 1; the angle is handed out in degrees, so allow its
        // rounding.
        CHECKF(c.n_c >= 1 && (std::fabs(c.angle_deg / 90 - c.n_c) <= 0.5 + 1e-9 || (c.n_c == 1 && c.angle_deg < 45 + 1e-9)),
               "n_c %d for %.17g degrees", int(c.n_c), c.angle_deg);
        holes_with_corner[size_t(c.loop)] = 1;
        s.corner.push_back(c);
    }
    std::vector<std::pair<int32_t, int32_t>> at;
    for (const CornerView& c : s.corner) at.emplace_back(c.loop, c.vertex);
    std::sort(at.begin(), at.end());
    CHECKF(std::adjacent_find(at.begin(), at.end()) == at.end(), "a vertex is a corner twice");
    // "a hole without corners gets one at its sharpest vertex"
    for (int32_t i = 1; i < s.loops; ++i) CHECKF(holes_with_corner[size_t(i)], "hole %d has no corner", int(i));
    check_corners(s);
    CHECK(cb_geometry_measures(g, &s.area, &s.target_size) == CB_OK);
    CHECKF(std::isfinite(s.area), "area %.17g", s.area);
    CHECKF(std::isfinite(s.target_size) && s.target_size > 0, "target size %.17g", s.target_size);

    // Indices out of range are usage errors, never a read past the end.
    const double* xy = nullptr;
    int32_t n = 0, a = 0, b = 0;
    double angle = 0;
    CHECK(cb_geometry_loop(g, s.loops, &xy, &n) == CB_ERR_USAGE);
    CHECK(cb_geometry_loop(g, -1, &xy, &n) == CB_ERR_USAGE);
    CHECK(cb_geometry_feature(g, s.features, &xy, &n) == CB_ERR_USAGE);
    CHECK(cb_geometry_corner(g, s.corners, &a, &b, &angle, &n) == CB_ERR_USAGE);
    const char* name = nullptr;
    CHECK(cb_geometry_loop_name(g, s.loops, &name) == CB_ERR_USAGE);
    CHECK(cb_geometry_feature_name(g, -1, &name) == CB_ERR_USAGE);
    return s;
}

bool same_points(const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

void check_same(const Snapshot& a, const Snapshot& b, const char* what) {
    CHECKF(a.loops == b.loops && a.features == b.features && a.corners == b.corners && a.metric == b.metric,
           "%s: counts %d/%d/%d/%d vs %d/%d/%d/%d", what, int(a.loops), int(a.features), int(a.corners),
           int(a.metric), int(b.loops), int(b.features), int(b.corners), int(b.metric));
    for (size_t i = 0; i < a.loop_xy.size(); ++i)
        CHECKF(same_points(a.loop_xy[i], b.loop_xy[i]), "%s: loop %zu differs", what, i);
    for (size_t i = 0; i < a.feature_xy.size(); ++i)
        CHECKF(same_points(a.feature_xy[i], b.feature_xy[i]), "%s: feature %zu differs", what, i);
    CHECKF(a.loop_names == b.loop_names && a.feature_names == b.feature_names, "%s: the names differ", what);
    for (size_t i = 0; i < a.corner.size(); ++i) {
        const CornerView &p = a.corner[i], &q = b.corner[i];
        CHECKF(p.loop == q.loop && p.vertex == q.vertex && p.n_c == q.n_c && same_bits(p.angle_deg, q.angle_deg),
               "%s: corner %zu: loop %d vertex %d n_c %d %.17g deg vs loop %d vertex %d n_c %d %.17g deg",
               what, i, int(p.loop), int(p.vertex), int(p.n_c), p.angle_deg, int(q.loop), int(q.vertex),
               int(q.n_c), q.angle_deg);
    }
    CHECKF(same_bits(a.area, b.area) && same_bits(a.target_size, b.target_size),
           "%s: area %.17g size %.17g vs area %.17g size %.17g", what, a.area, a.target_size, b.area,
           b.target_size);
}

// ---- a strict JSON check of the report (RFC 8259 grammar, no inf/nan) ------------------

struct Json {
    const char* p;
    const char* end;

    void ws() { while (p < end && (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r')) ++p; }
    bool lit(const char* s) {
        size_t n = std::strlen(s);
        if (size_t(end - p) < n || std::memcmp(p, s, n) != 0) return false;
        p += n;
        return true;
    }
    bool digits() {
        const char* s = p;
        while (p < end && *p >= '0' && *p <= '9') ++p;
        return p > s;
    }
    bool number() {
        if (p < end && *p == '-') ++p;
        if (p < end && *p == '0') ++p;
        else if (!(p < end && *p >= '1' && *p <= '9') || !digits()) return false;
        if (p < end && *p == '.' && (++p, !digits())) return false;
        if (p < end && (*p == 'e' || *p == 'E')) {
            ++p;
            if (p < end && (*p == '+' || *p == '-')) ++p;
            if (!digits()) return false;
        }
        return true;
    }
    bool string() {
        if (!(p < end && *p == '"')) return false;
        for (++p; p < end; ++p) {
            unsigned char c = static_cast<unsigned char>(*p);
            if (c == '"') { ++p; return true; }
            if (c < 0x20) return false;
            if (c == '\\') {
                if (++p >= end) return false;
                if (*p == 'u') {
                    for (int k = 0; k < 4; ++k)
                        if (++p >= end || !std::isxdigit(static_cast<unsigned char>(*p))) return false;
                } else if (!std::strchr("\"\\/bfnrt", *p)) {
                    return false;
                }
            }
        }
        return false;
    }
    bool value(int depth) {
        if (depth > 64) return false;
        ws();
        if (p >= end) return false;
        if (*p == '{' || *p == '[') {
            char close = *p == '{' ? '}' : ']';
            bool object = *p == '{';
            ++p;
            ws();
            if (p < end && *p == close) { ++p; return true; }
            for (;;) {
                ws();
                if (object) {
                    if (!string()) return false;
                    ws();
                    if (!(p < end && *p == ':')) return false;
                    ++p;
                }
                if (!value(depth + 1)) return false;
                ws();
                if (p < end && *p == ',') { ++p; continue; }
                if (p < end && *p == close) { ++p; return true; }
                return false;
            }
        }
        if (*p == '"') return string();
        if (lit("true") || lit("false") || lit("null")) return true;
        return number();
    }
};

bool valid_json_object(const char* text, size_t length) {
    Json j{text, text + length};
    j.ws();
    if (!(j.p < j.end && *j.p == '{')) return false;
    if (!j.value(0)) return false;
    j.ws();
    return j.p == j.end;
}

// A rendered text: NUL-terminated at its length, or not there at all after CB_ERR_NOMEM.
bool rendered(cb_context* ctx, cb_status s, const char* text, size_t length, const char* what) {
    CHECKF(s == CB_OK || s == CB_ERR_NOMEM, "%s: status %d: %s", what, int(s), cb_context_errmsg(ctx));
    if (s != CB_OK) {
        CHECK(text == nullptr);
        CHECK(cb_context_errmsg(ctx)[0] != '\0');
        return false;
    }
    CHECK(text != nullptr);
    CHECKF(std::strlen(text) == length, "%s: length %zu, strlen %zu", what, length, std::strlen(text));
    return true;
}

// Decomposes to the geometry stage and renders the report and the picture.
void exercise_result(cb_context* ctx, cb_geometry* g) {
    cb_options options;
    CHECK(cb_options_init(&options, sizeof options) == CB_OK);
    options.until = CB_STAGE_GEOMETRY;
    cb_result* r = nullptr;
    cb_status s = cb_decompose(ctx, g, &options, &r);
    CHECKF(s == CB_OK || s == CB_ERR_NOMEM, "cb_decompose: status %d: %s", int(s), cb_context_errmsg(ctx));
    if (s != CB_OK) {
        CHECK(r == nullptr);
        return;
    }
    CHECK(r != nullptr);
    int32_t stage = -1;
    CHECK(cb_result_stage(r, &stage) == CB_OK && stage == CB_STAGE_GEOMETRY);
    const cb_geometry* back = nullptr;
    CHECK(cb_result_geometry(r, &back) == CB_OK && back == g);

    const char* json = nullptr;
    size_t json_length = 0;
    s = cb_result_report(r, &json, &json_length);
    if (rendered(ctx, s, json, json_length, "cb_result_report"))
        CHECKF(valid_json_object(json, json_length), "the report is not valid JSON: %s", json);

    const char* svg = nullptr;
    size_t svg_length = 0;
    s = cb_result_svg(r, &svg, &svg_length);
    if (rendered(ctx, s, svg, svg_length, "cb_result_svg")) {
        CHECK(std::strncmp(svg, "<svg ", 5) == 0);
        CHECK(svg_length >= 7 && std::strcmp(svg + svg_length - 7, "</svg>\n") == 0);
    }
}

cb_context* heap_context() {
    cb_context* ctx = nullptr;
    CHECK(cb_context_create(nullptr, nullptr, nullptr, &ctx) == CB_OK && ctx != nullptr);
    CHECK(cb_context_set_memory_limit(ctx, kMemoryLimit) == CB_OK);
    return ctx;
}

// (b): write, parse the text again, and compare everything; then the second write must
// equal the first (this covers what has no view: size, weights, metric samples).
void round_trip(const cb_geometry* g, const Snapshot& first) {
    const char* text = nullptr;
    size_t length = 0;
    cb_status s = cb_geometry_write(g, &text, &length);
    if (s == CB_ERR_NOMEM) return;
    CHECKF(s == CB_OK, "cb_geometry_write: status %d", int(s));
    CHECK(text != nullptr && std::strlen(text) == length);

    cb_context* ctx = heap_context();
    cb_geometry* again = nullptr;
    s = cb_geometry_parse(ctx, text, length, "written.cbg", CB_FORMAT_CBG, &again);
    Outcome o = outcome_of(ctx, s, text, length);
    if (s == CB_ERR_NOMEM) {
        cb_context_destroy(ctx);
        return;
    }
    CHECKF(s == CB_OK, "the written text does not parse back: %s\n--- text ---\n%.4000s", o.errmsg.c_str(), text);
    Snapshot second = snapshot(again);
    check_same(first, second, "round trip");

    const char* text2 = nullptr;
    size_t length2 = 0;
    s = cb_geometry_write(again, &text2, &length2);
    if (s == CB_OK)
        CHECKF(length2 == length && std::memcmp(text, text2, length) == 0,
               "writing the parsed text gives different text\n--- first ---\n%.2000s\n--- second ---\n%.2000s",
               text, text2);
    else
        CHECK(s == CB_ERR_NOMEM);
    cb_context_destroy(ctx);
}

struct Parsed {
    Outcome outcome;
    bool ok = false;
    Snapshot snap;
};

// (a) and (b) for one format.
Parsed parse_capped(const char* text, size_t length, const char* name, int32_t format) {
    Parsed p;
    cb_context* ctx = heap_context();
    cb_geometry* g = nullptr;
    cb_status s = cb_geometry_parse(ctx, text, length, name, format, &g);
    p.outcome = outcome_of(ctx, s, text, length);
    if (s != CB_OK) {
        CHECK(g == nullptr);
        check_parse_failure(ctx, p.outcome, name, format);
    } else {
        CHECK(g != nullptr);
        p.ok = true;
        p.snap = snapshot(g);
        round_trip(g, p.snap);
        exercise_result(ctx, g);
        // A parsed geometry is final: building calls refuse it.
        double xy[6] = {0, 0, 1, 0, 0, 1};
        CHECK(cb_geometry_add_loop(g, xy, 3, nullptr) == CB_ERR_USAGE);
        CHECK(cb_geometry_validate(g) == CB_OK);
    }
    cb_context_destroy(ctx);
    return p;
}

// (c) one format in the fixed context: the same result as with ample memory, or CB_ERR_NOMEM.
void parse_fixed(cb_context* ctx, const char* text, size_t length, const char* name, int32_t format,
                 const Parsed& ample) {
    cb_geometry* g = nullptr;
    cb_status s = cb_geometry_parse(ctx, text, length, name, format, &g);
    Outcome o = outcome_of(ctx, s, text, length);
    if (s != CB_OK) {
        CHECK(g == nullptr);
        check_parse_failure(ctx, o, name, format);
    }
    if (s != CB_ERR_NOMEM && ample.outcome.status != CB_ERR_NOMEM) {
        // Memory may stop a parse early, but never change what it finds.
        CHECKF(s == ample.outcome.status && o.errmsg == ample.outcome.errmsg && o.line == ample.outcome.line &&
                   o.column == ample.outcome.column && o.offset == ample.outcome.offset,
               "fixed buffer: status %d '%s', with ample memory: status %d '%s'", int(s), o.errmsg.c_str(),
               int(ample.outcome.status), ample.outcome.errmsg.c_str());
    }
    if (s != CB_OK) return;
    Snapshot snap = snapshot(g);
    if (ample.ok) check_same(ample.snap, snap, "fixed buffer vs ample memory");
    exercise_result(ctx, g);
    const char* out = nullptr;
    size_t out_length = 0;
    s = cb_geometry_write(g, &out, &out_length);
    rendered(ctx, s, out, out_length, "cb_geometry_write");
}

// Parses the small square; the written text when it succeeds.
cb_status parse_square(cb_context* ctx, std::string& written) {
    cb_geometry* g = nullptr;
    cb_status s = cb_geometry_parse(ctx, kSquare, sizeof kSquare - 1, "square.cbg", CB_FORMAT_CBG, &g);
    outcome_of(ctx, s, kSquare, sizeof kSquare - 1);
    written.clear();
    if (s != CB_OK) {
        CHECKF(s == CB_ERR_NOMEM, "the square: status %d: %s", int(s), cb_context_errmsg(ctx));
        return s;
    }
    const char* text = nullptr;
    size_t length = 0;
    cb_status w = cb_geometry_write(g, &text, &length);
    if (w == CB_OK) written.assign(text, length);
    else CHECK(w == CB_ERR_NOMEM);
    return s;
}

void in_fixed_buffer(const uint8_t* data, size_t size, const Parsed& as_cbg, const Parsed& as_poly) {
    const char* text = reinterpret_cast<const char*>(data);
    size_t steps = size == 0 ? 1 : (size_t(data[0]) + data[size - 1] + size) % kFixedSteps + 1;
    size_t bytes = steps * kFixedUnit;
    cb_context* ctx = nullptr;
    cb_status s = cb_context_create_fixed(g_fixed, bytes, &ctx);
    CHECKF(s == CB_OK && ctx != nullptr, "cb_context_create_fixed(%zu): %d", bytes, int(s));

    parse_fixed(ctx, text, size, "fuzz.cbg", CB_FORMAT_CBG, as_cbg);
    CHECK(cb_context_reset(ctx) == CB_OK);
    parse_fixed(ctx, text, size, "fuzz.poly", CB_FORMAT_POLY, as_poly);

    // Recovery: after a reset the context is as good as new.
    CHECK(cb_context_reset(ctx) == CB_OK);
    size_t used = 1, peak = 0, reserved = 0, failed = 1;
    CHECK(cb_context_memory(ctx, &used, &peak, &reserved, &failed) == CB_OK);
    CHECKF(used == 0 && failed == 0, "after reset: used %zu, failed request %zu", used, failed);
    CHECK(reserved <= bytes);
    CHECK(cb_context_errmsg(ctx)[0] == '\0');
    std::string after_reset, fresh;
    cb_status s_reset = parse_square(ctx, after_reset);
    cb_context_destroy(ctx);

    CHECK(cb_context_create_fixed(g_fixed, bytes, &ctx) == CB_OK);
    cb_status s_fresh = parse_square(ctx, fresh);
    cb_context_destroy(ctx);
    CHECKF(s_reset == s_fresh && after_reset == fresh, "%zu-byte buffer: the square after reset: %d, fresh: %d",
           bytes, int(s_reset), int(s_fresh));
    if (bytes >= kSquareNeeds) CHECKF(s_reset == CB_OK, "%zu-byte buffer cannot parse the square", bytes);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const char* text = reinterpret_cast<const char*>(data);
    Parsed as_cbg = parse_capped(text, size, "fuzz.cbg", CB_FORMAT_CBG);
    Parsed as_poly = parse_capped(text, size, "fuzz.poly", CB_FORMAT_POLY);
    in_fixed_buffer(data, size, as_cbg, as_poly);
    return 0;
}
