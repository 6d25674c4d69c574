// The C API as a caller sees it (crossblock.h, design §3, §4, §7): statuses, memory, errors, views.
#include "crossblock.h"

#include <doctest/doctest.h>

#include "capi_context.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "division_cost_ref.hpp"  // the division cost, written from its header
#include "domains.hpp"  // seeded random domains (needs only core/vec2.hpp, no library internals)

namespace {

const char* const kExamples[] = {"square.cbg", "disk.cbg", "lshape.cbg",
                                 "square_hole.cbg", "naca0012.cbg", "feature.cbg"};

const char kSquare[] = "crossblock 1\nloop\n  p 0 0\n  p 1 0\n  p 1 1\n  p 0 1\nend\n";

// Triangle's .poly: a 4 x 4 square with a 2 x 2 square hole, the hole marked by a point.
const char kPolyWithHole[] =
    "# square with a square hole\n"
    "8 2 0 0\n"
    "1 0 0\n2 4 0\n3 4 4\n4 0 4\n"
    "5 1 1\n6 3 1\n7 3 3\n8 1 3\n"
    "8 0\n"
    "1 1 2\n2 2 3\n3 3 4\n4 4 1\n"
    "5 5 6\n6 6 7\n7 7 8\n8 8 5\n"
    "1\n"
    "1 2 2\n";

std::string example_path(const char* name) { return std::string("examples/geometries/") + name; }

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    REQUIRE_MESSAGE(in.good(), "cannot read " << path << " (run the tests from the repository root)");
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

bool starts_with(const std::string& s, const std::string& prefix) {
    return s.compare(0, prefix.size(), prefix) == 0;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// A context that destroys itself, so a failed REQUIRE does not leak it.
using Context = cbtest::CapiContext;

cb_geometry* parse_ok(cb_context* ctx, const std::string& text, const char* name = "test.cbg",
                      int32_t format = CB_FORMAT_AUTO) {
    cb_geometry* g = nullptr;
    cb_status s = cb_geometry_parse(ctx, text.data(), text.size(), name, format, &g);
    INFO("message: " << cb_context_errmsg(ctx));
    REQUIRE(s == CB_OK);
    REQUIRE(g != nullptr);
    return g;
}

std::string errmsg(cb_context* ctx) { return cb_context_errmsg(ctx); }

// An example file parsed, named by its path.
cb_geometry* parse_example(cb_context* ctx, const char* name) {
    std::string path = example_path(name);
    return parse_ok(ctx, read_text(path), path.c_str());
}

// Options of this version that ask for the stages until the given one.
cb_options options_until(int32_t until) {
    cb_options o;
    REQUIRE(cb_options_init(&o, sizeof o) == CB_OK);
    o.until = until;
    return o;
}

// A text the result writes (cb_result_report, _svg, _msh or _vtk).
std::string text_of(cb_status (*write)(cb_result*, const char**, size_t*), cb_result* r) {
    const char* text = nullptr;
    size_t length = 0;
    REQUIRE(write(r, &text, &length) == CB_OK);
    REQUIRE(text != nullptr);
    return std::string(text, length);
}

// The stage a result completed.
int32_t stage_of(const cb_result* r) {
    int32_t stage = -1;
    CHECK(cb_result_stage(r, &stage) == CB_OK);
    return stage;
}

// ------------------------------------------------------------------------------------------
// Everything a validated geometry shows through its views, to compare geometries bit for bit.
struct View {
    int32_t loops = 0, features = 0, corners = 0, metric = 0;
    std::vector<std::vector<double>> loop_xy, feature_xy;
    std::vector<std::vector<double>> corner_data;  // loop, vertex, angle, n_c
    double area = 0, target_size = 0;

    bool operator==(const View& o) const {
        auto same = [](const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b) {
            if (a.size() != b.size()) return false;
            for (std::size_t i = 0; i < a.size(); ++i)
                if (a[i].size() != b[i].size() ||
                    (!a[i].empty() && std::memcmp(a[i].data(), b[i].data(), a[i].size() * sizeof(double)) != 0))
                    return false;
            return true;
        };
        return loops == o.loops && features == o.features && corners == o.corners && metric == o.metric &&
               same(loop_xy, o.loop_xy) && same(feature_xy, o.feature_xy) &&
               same(corner_data, o.corner_data) && std::memcmp(&area, &o.area, sizeof area) == 0 &&
               std::memcmp(&target_size, &o.target_size, sizeof target_size) == 0;
    }
};

View view_of(const cb_geometry* g) {
    View v;
    REQUIRE(cb_geometry_counts(g, &v.loops, &v.features, &v.corners, &v.metric) == CB_OK);
    for (int32_t i = 0; i < v.loops; ++i) {
        const double* xy = nullptr;
        int32_t n = 0;
        REQUIRE(cb_geometry_loop(g, i, &xy, &n) == CB_OK);
        REQUIRE(n >= 3);
        v.loop_xy.emplace_back(xy, xy + 2 * n);
    }
    for (int32_t i = 0; i < v.features; ++i) {
        const double* xy = nullptr;
        int32_t n = 0;
        REQUIRE(cb_geometry_feature(g, i, &xy, &n) == CB_OK);
        v.feature_xy.emplace_back(xy, xy + 2 * n);
    }
    for (int32_t i = 0; i < v.corners; ++i) {
        int32_t loop = -1, vertex = -1, nc = -1;
        double angle = 0;
        REQUIRE(cb_geometry_corner(g, i, &loop, &vertex, &angle, &nc) == CB_OK);
        v.corner_data.push_back({double(loop), double(vertex), angle, double(nc)});
    }
    REQUIRE(cb_geometry_measures(g, &v.area, &v.target_size) == CB_OK);
    return v;
}

double signed_area(const std::vector<double>& xy) {
    double sum = 0;
    std::size_t n = xy.size() / 2;
    for (std::size_t i = 0; i < n; ++i) {
        std::size_t j = (i + 1) % n;
        sum += xy[2 * i] * xy[2 * j + 1] - xy[2 * j] * xy[2 * i + 1];
    }
    return 0.5 * sum;
}

// ------------------------------------------------------------------------------------------
// A small strict JSON reader (RFC 8259): it accepts only well-formed text and flattens it
// into "a.b.c" -> scalar, so tests can ask for keys without trusting the writer.
class Json {
public:
    explicit Json(std::string text) : s_(std::move(text)) {}

    bool parse() {
        pos_ = 0;
        values_.clear();
        skip();
        if (!value("", 0)) return false;
        skip();
        return pos_ == s_.size();
    }

    bool has(const std::string& path) const { return values_.count(path) != 0; }
    std::string get(const std::string& path) const {
        auto it = values_.find(path);
        return it == values_.end() ? std::string("<missing>") : it->second;
    }
    const std::map<std::string, std::string>& values() const { return values_; }
    const std::string& text() const { return s_; }

private:
    static constexpr int kMaxDepth = 64;

    void skip() {
        while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\n' || s_[pos_] == '\r'))
            ++pos_;
    }
    bool eat(char c) {
        skip();
        if (pos_ < s_.size() && s_[pos_] == c) {
            ++pos_;
            return true;
        }
        return false;
    }
    bool value(const std::string& path, int depth) {
        if (depth > kMaxDepth) return false;
        skip();
        if (pos_ >= s_.size()) return false;
        char c = s_[pos_];
        if (c == '{') return object(path, depth);
        if (c == '[') return array(path, depth);
        if (c == '"') {
            std::string text;
            if (!string(&text)) return false;
            values_[path] = text;  // objects' keys are unique, checked in object()
            return true;
        }
        for (const char* word : {"true", "false", "null"}) {
            std::size_t n = std::strlen(word);
            if (s_.compare(pos_, n, word) == 0) {
                pos_ += n;
                values_[path] = word;
                return true;
            }
        }
        return number(path);
    }
    bool object(const std::string& path, int depth) {
        ++pos_;  // '{'
        values_[path + "{}"] = "object";
        std::set<std::string> keys;
        if (eat('}')) return true;
        do {
            skip();
            std::string key;
            if (pos_ >= s_.size() || s_[pos_] != '"' || !string(&key)) return false;
            if (!keys.insert(key).second) return false;  // a duplicate key is ambiguous
            if (!eat(':')) return false;
            if (!value(path.empty() ? key : path + "." + key, depth + 1)) return false;
        } while (eat(','));
        return eat('}');
    }
    bool array(const std::string& path, int depth) {
        ++pos_;  // '['
        values_[path + "[]"] = "array";
        if (eat(']')) return true;
        int index = 0;
        do {
            if (!value(path + "[" + std::to_string(index++) + "]", depth + 1)) return false;
        } while (eat(','));
        return eat(']');
    }
    bool string(std::string* out) {
        ++pos_;  // '"'
        while (pos_ < s_.size()) {
            unsigned char c = static_cast<unsigned char>(s_[pos_++]);
            if (c == '"') return true;
            if (c < 0x20) return false;  // control characters must be escaped
            if (c != '\\') {
                *out += char(c);
                continue;
            }
            if (pos_ >= s_.size()) return false;
            char e = s_[pos_++];
            switch (e) {
            case '"': *out += '"'; break;
            case '\\': *out += '\\'; break;
            case '/': *out += '/'; break;
            case 'b': *out += '\b'; break;
            case 'f': *out += '\f'; break;
            case 'n': *out += '\n'; break;
            case 'r': *out += '\r'; break;
            case 't': *out += '\t'; break;
            case 'u': {
                if (pos_ + 4 > s_.size()) return false;
                unsigned code = 0;
                for (int i = 0; i < 4; ++i) {
                    char h = s_[pos_++];
                    code *= 16;
                    if (h >= '0' && h <= '9') code += unsigned(h - '0');
                    else if (h >= 'a' && h <= 'f') code += unsigned(h - 'a' + 10);
                    else if (h >= 'A' && h <= 'F') code += unsigned(h - 'A' + 10);
                    else return false;
                }
                if (code >= 0x80) return false;  // the report only escapes control bytes
                *out += char(code);
                break;
            }
            default: return false;
            }
        }
        return false;
    }
    bool number(const std::string& path) {
        std::size_t start = pos_;
        if (pos_ < s_.size() && s_[pos_] == '-') ++pos_;
        if (pos_ >= s_.size()) return false;
        if (s_[pos_] == '0') {
            ++pos_;
        } else if (s_[pos_] >= '1' && s_[pos_] <= '9') {
            while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
        } else {
            return false;
        }
        if (pos_ < s_.size() && s_[pos_] == '.') {
            ++pos_;
            if (pos_ >= s_.size() || !std::isdigit(static_cast<unsigned char>(s_[pos_]))) return false;
            while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
        }
        if (pos_ < s_.size() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
            ++pos_;
            if (pos_ < s_.size() && (s_[pos_] == '+' || s_[pos_] == '-')) ++pos_;
            if (pos_ >= s_.size() || !std::isdigit(static_cast<unsigned char>(s_[pos_]))) return false;
            while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
        }
        values_[path] = s_.substr(start, pos_ - start);
        return true;
    }

    std::string s_;
    std::size_t pos_ = 0;
    std::map<std::string, std::string> values_;
};

// The report of a decomposition until the geometry stage, as text.
std::string report_of(cb_context* ctx, cb_geometry* g) {
    cb_options o = options_until(CB_STAGE_GEOMETRY);
    cb_result* r = nullptr;
    REQUIRE(cb_decompose(ctx, g, &o, &r) == CB_OK);
    const char* json = nullptr;
    size_t length = 0;
    REQUIRE(cb_result_report(r, &json, &length) == CB_OK);
    REQUIRE(json != nullptr);
    CHECK(std::strlen(json) == length);
    return std::string(json, length);
}

// The report's values without the timings, which differ from run to run.
std::map<std::string, std::string> untimed(const std::string& report) {
    Json j(report);
    REQUIRE(j.parse());
    std::map<std::string, std::string> out;
    for (const auto& kv : j.values())
        if (!starts_with(kv.first, "timings_ms")) out.insert(kv);
    return out;
}

// The result's report, parsed: a report that is not JSON fails the test.
Json report_json(cb_result* r) {
    Json j(text_of(cb_result_report, r));
    REQUIRE_MESSAGE(j.parse(), j.text());
    return j;
}

// Before a stage the report has neither its key nor its timing.
void check_report_lacks(cb_result* r, const std::string& stage) {
    Json j = report_json(r);
    CHECK_FALSE(j.has(stage + "{}"));
    CHECK_FALSE(j.has("timings_ms." + stage));
}

// What every SVG starts and ends with, and the title of its stage.
void check_svg_frame(const std::string& svg, const std::string& title) {
    CHECK(starts_with(svg, "<svg"));
    CHECK(contains(svg, title));
    CHECK(contains(svg, "</svg>\n"));
}

// ------------------------------------------------------------------------------------------
// A caller allocator that counts and checks what the library takes and gives back.
struct Counter {
    std::size_t allocs = 0, frees = 0, live_bytes = 0, peak_live = 0;
    std::size_t fail_after = std::numeric_limits<std::size_t>::max();
    bool bad = false;  // a free of an unknown block, a wrong size, a bad alignment
    std::map<void*, std::size_t> live;

    static void* alloc(void* user, size_t size, size_t align) {
        auto* c = static_cast<Counter*>(user);
        if (align == 0 || (align & (align - 1)) != 0) c->bad = true;
        if (c->allocs >= c->fail_after) return nullptr;
        if (size > (std::size_t(1) << 40)) return nullptr;  // as malloc would; ASan would abort
        void* p = std::aligned_alloc(align, (size + align - 1) / align * align);
        if (!p) return nullptr;
        ++c->allocs;
        c->live[p] = size;
        c->live_bytes += size;
        c->peak_live = std::max(c->peak_live, c->live_bytes);
        return p;
    }
    static void release(void* user, void* p, size_t size) {
        auto* c = static_cast<Counter*>(user);
        auto it = c->live.find(p);
        if (it == c->live.end() || it->second != size) {
            c->bad = true;
        } else {
            c->live_bytes -= size;
            c->live.erase(it);
        }
        ++c->frees;
        std::free(p);
    }
};

}  // namespace

// ==========================================================================================

TEST_CASE("capi: the version macros agree with the library linked") {
    CHECK(cb_version_number() == CB_VERSION_NUMBER);
    CHECK(CB_VERSION_NUMBER == CB_VERSION_MAJOR * 10000 + CB_VERSION_MINOR * 100 + CB_VERSION_PATCH);
    REQUIRE(cb_version_string() != nullptr);
    CHECK(std::string(cb_version_string()) == CB_VERSION_STRING);
    std::string expected = std::to_string(CB_VERSION_MAJOR) + "." + std::to_string(CB_VERSION_MINOR) +
                           "." + std::to_string(CB_VERSION_PATCH);
    CHECK(std::string(cb_version_string()) == expected);
}

TEST_CASE("capi: every status code has its own non-empty description") {
    const cb_status codes[] = {CB_OK, CB_ERR_USAGE, CB_ERR_PARSE, CB_ERR_GEOMETRY,
                               CB_ERR_NOMEM, CB_ERR_LIMIT, CB_ERR_IO, CB_ERR_NOT_IMPLEMENTED,
                               CB_ERR_STAGE, CB_ERR_CANCELLED, CB_ERR_INTERNAL};
    // Appended, never renumbered: the values are 0..10 in this order.
    for (std::size_t i = 0; i < std::size(codes); ++i) CHECK(codes[i] == cb_status(i));
    std::set<std::string> seen;
    for (cb_status c : codes) {
        const char* s = cb_status_string(c);
        REQUIRE(s != nullptr);
        CHECK(std::strlen(s) > 0);
        CHECK(seen.insert(s).second);
    }
    // Unknown codes still give text, never NULL, and none of the known ones.
    for (cb_status c : {-1, 11, 12, 1000, std::numeric_limits<int32_t>::min(), std::numeric_limits<int32_t>::max()}) {
        const char* s = cb_status_string(c);
        REQUIRE(s != nullptr);
        CHECK(std::strlen(s) > 0);
        CHECK(seen.count(s) == 0);
    }
    CHECK(std::string(cb_status_string(CB_ERR_NOMEM)) == "out of memory");
}

TEST_CASE("capi: NULL handles and pointers are CB_ERR_USAGE, never a crash") {
    Context ctx;
    cb_geometry* g = parse_ok(ctx, kSquare);
    cb_result* r = nullptr;
    cb_options o = options_until(CB_STAGE_GEOMETRY);
    REQUIRE(cb_decompose(ctx, g, &o, &r) == CB_OK);
    const double xy[] = {0, 0, 1, 0, 0, 1};
    const char* text = "x";
    size_t length = 7;
    int32_t i32 = 0;
    const double* cxy = nullptr;
    double d = 0;
    unsigned char buffer[4096];

    // Destroying nothing is nothing.
    cb_context_destroy(nullptr);

    cb_context* made = reinterpret_cast<cb_context*>(&buffer);  // a sentinel that must become NULL
    CHECK(cb_context_create(nullptr, nullptr, nullptr, nullptr) == CB_ERR_USAGE);
    CHECK(cb_context_create(&Counter::alloc, nullptr, nullptr, &made) == CB_ERR_USAGE);
    CHECK(made == nullptr);
    made = reinterpret_cast<cb_context*>(&buffer);
    CHECK(cb_context_create(nullptr, &Counter::release, nullptr, &made) == CB_ERR_USAGE);
    CHECK(made == nullptr);
    made = reinterpret_cast<cb_context*>(&buffer);
    CHECK(cb_context_create_fixed(nullptr, sizeof buffer, &made) == CB_ERR_USAGE);
    CHECK(made == nullptr);
    CHECK(cb_context_create_fixed(buffer, sizeof buffer, nullptr) == CB_ERR_USAGE);

    CHECK(cb_context_reset(nullptr) == CB_ERR_USAGE);
    CHECK(cb_context_set_memory_limit(nullptr, 100) == CB_ERR_USAGE);
    CHECK(cb_context_memory(nullptr, nullptr, nullptr, nullptr, nullptr) == CB_ERR_USAGE);
    CHECK(cb_context_memory(ctx, nullptr, nullptr, nullptr, nullptr) == CB_OK);
    REQUIRE(cb_context_errmsg(nullptr) != nullptr);
    CHECK(std::string(cb_context_errmsg(nullptr)).empty());
    CHECK(cb_context_error_location(nullptr, &i32, &i32, nullptr) == CB_ERR_USAGE);
    CHECK(cb_context_error_location(ctx, nullptr, nullptr, nullptr) == CB_OK);
    CHECK(cb_options_init(nullptr, sizeof(cb_options)) == CB_ERR_USAGE);

    // Calls with a context leave a message there; the out pointer is cleared.
    cb_geometry* out = g;
    CHECK(cb_geometry_parse(nullptr, kSquare, sizeof kSquare - 1, "a", CB_FORMAT_AUTO, &out) == CB_ERR_USAGE);
    CHECK(out == nullptr);  // "out pointers are set to NULL" on every failure
    CHECK(cb_geometry_parse(ctx, kSquare, sizeof kSquare - 1, "a", CB_FORMAT_AUTO, nullptr) == CB_ERR_USAGE);
    CHECK_FALSE(errmsg(ctx).empty());
    out = g;
    CHECK(cb_geometry_parse(ctx, nullptr, 10, "a", CB_FORMAT_AUTO, &out) == CB_ERR_USAGE);
    CHECK(out == nullptr);
    CHECK_FALSE(errmsg(ctx).empty());
    out = g;
    CHECK(cb_geometry_parse(ctx, kSquare, sizeof kSquare - 1, "a", 99, &out) == CB_ERR_USAGE);
    CHECK(out == nullptr);
    CHECK(cb_geometry_parse(ctx, kSquare, sizeof kSquare - 1, "a", -1, &out) == CB_ERR_USAGE);
    // NULL text of length 0 is an empty input: a parse error, not a crash.
    CHECK(cb_geometry_parse(ctx, nullptr, 0, nullptr, CB_FORMAT_AUTO, &out) == CB_ERR_PARSE);
    CHECK(starts_with(errmsg(ctx), "input:"));  // NULL name means "input"

    out = g;
    CHECK(cb_geometry_load(nullptr, "examples/geometries/square.cbg", &out) == CB_ERR_USAGE);
    CHECK(out == nullptr);
    out = g;
    CHECK(cb_geometry_load(ctx, nullptr, &out) == CB_ERR_USAGE);
    CHECK(out == nullptr);
    CHECK(cb_geometry_load(ctx, "examples/geometries/square.cbg", nullptr) == CB_ERR_USAGE);
    out = g;
    CHECK(cb_geometry_create(nullptr, &out) == CB_ERR_USAGE);
    CHECK(out == nullptr);
    CHECK(cb_geometry_create(ctx, nullptr) == CB_ERR_USAGE);

    CHECK(cb_geometry_add_loop(nullptr, xy, 3, nullptr) == CB_ERR_USAGE);
    CHECK(cb_geometry_add_feature(nullptr, xy, 2) == CB_ERR_USAGE);
    CHECK(cb_geometry_add_metric(nullptr, 0, 0, 1, 1, 0) == CB_ERR_USAGE);
    CHECK(cb_geometry_set_size(nullptr, 1) == CB_ERR_USAGE);
    CHECK(cb_geometry_set_weights(nullptr, 1, 1) == CB_ERR_USAGE);
    CHECK(cb_geometry_set_metric_fn(nullptr, nullptr, nullptr) == CB_ERR_USAGE);
    CHECK(cb_geometry_validate(nullptr) == CB_ERR_USAGE);
    CHECK(cb_geometry_counts(nullptr, &i32, &i32, &i32, &i32) == CB_ERR_USAGE);
    CHECK(cb_geometry_loop(nullptr, 0, &cxy, &i32) == CB_ERR_USAGE);
    CHECK(cb_geometry_feature(nullptr, 0, &cxy, &i32) == CB_ERR_USAGE);
    CHECK(cb_geometry_corner(nullptr, 0, &i32, &i32, &d, &i32) == CB_ERR_USAGE);
    CHECK(cb_geometry_measures(nullptr, &d, &d) == CB_ERR_USAGE);
    CHECK(cb_geometry_write(nullptr, &text, &length) == CB_ERR_USAGE);
    text = "x";
    CHECK(cb_geometry_write(g, nullptr, &length) == CB_ERR_USAGE);

    // Any out pointer of a view may be NULL.
    CHECK(cb_geometry_counts(g, nullptr, nullptr, nullptr, nullptr) == CB_OK);
    CHECK(cb_geometry_loop(g, 0, nullptr, nullptr) == CB_OK);
    CHECK(cb_geometry_corner(g, 0, nullptr, nullptr, nullptr, nullptr) == CB_OK);
    CHECK(cb_geometry_measures(g, nullptr, nullptr) == CB_OK);
    CHECK(cb_geometry_write(g, &text, nullptr) == CB_OK);

    // Indices out of range.
    CHECK(cb_geometry_loop(g, 1, &cxy, &i32) == CB_ERR_USAGE);
    CHECK(cb_geometry_loop(g, -1, &cxy, &i32) == CB_ERR_USAGE);
    CHECK(cb_geometry_feature(g, 0, &cxy, &i32) == CB_ERR_USAGE);
    CHECK(cb_geometry_corner(g, 4, &i32, &i32, &d, &i32) == CB_ERR_USAGE);
    CHECK(cb_geometry_corner(g, -1, &i32, &i32, &d, &i32) == CB_ERR_USAGE);
    CHECK(contains(errmsg(ctx), "out of range"));

    cb_result* rout = r;
    CHECK(cb_decompose(nullptr, g, &o, &rout) == CB_ERR_USAGE);
    CHECK(rout == nullptr);
    rout = r;
    CHECK(cb_decompose(ctx, nullptr, &o, &rout) == CB_ERR_USAGE);
    CHECK(rout == nullptr);
    CHECK(cb_decompose(ctx, g, &o, nullptr) == CB_ERR_USAGE);
    CHECK(cb_result_stage(nullptr, &i32) == CB_ERR_USAGE);
    CHECK(cb_result_stage(r, nullptr) == CB_ERR_USAGE);
    const cb_geometry* cg = nullptr;
    CHECK(cb_result_geometry(nullptr, &cg) == CB_ERR_USAGE);
    CHECK(cb_result_geometry(r, nullptr) == CB_ERR_USAGE);
    CHECK(cb_result_report(nullptr, &text, &length) == CB_ERR_USAGE);
    CHECK(cb_result_report(r, nullptr, &length) == CB_ERR_USAGE);
    CHECK(cb_result_svg(nullptr, &text, &length) == CB_ERR_USAGE);
    CHECK(cb_result_svg(r, nullptr, &length) == CB_ERR_USAGE);
    CHECK(cb_result_mesh_summary(nullptr, &i32, &i32, &i32, &i32, &d, &d) == CB_ERR_USAGE);
    CHECK(cb_result_quad_mesh(nullptr, &cxy, &i32, nullptr, nullptr, &i32) == CB_ERR_USAGE);
    CHECK(cb_result_grid(nullptr, 0, &i32, &i32, &i32, &i32, nullptr, &cxy) == CB_ERR_USAGE);
    CHECK(cb_result_plot3d(nullptr, &text, &length) == CB_ERR_USAGE);
    CHECK(text == nullptr);  // a text asked for and not made is NULL
    CHECK(cb_result_connectivity(nullptr, &text, &length) == CB_ERR_USAGE);

    // After all that the context still works.
    CHECK(cb_geometry_validate(g) == CB_OK);
    CHECK(report_of(ctx, g).size() > 10);
}

TEST_CASE("capi: a fixed buffer too small for the context is CB_ERR_NOMEM") {
    alignas(64) static unsigned char buffer[CB_CONTEXT_OVERHEAD + 64];
    // The smallest size that holds a context, at two alignments of the buffer start.
    for (std::size_t shift : {std::size_t(0), std::size_t(1), std::size_t(3)}) {
        CAPTURE(shift);
        std::size_t smallest = 0;
        for (std::size_t size = 0; size <= CB_CONTEXT_OVERHEAD; ++size) {
            cb_context* ctx = reinterpret_cast<cb_context*>(buffer);
            cb_status s = cb_context_create_fixed(buffer + shift, size, &ctx);
            if (s == CB_OK) {
                REQUIRE(ctx != nullptr);
                cb_context_destroy(ctx);
                if (smallest == 0) smallest = size;
            } else {
                CHECK(s == CB_ERR_NOMEM);
                CHECK(ctx == nullptr);
                // Sizes only grow from failure to success: no size above a success fails.
                CHECK(smallest == 0);
            }
        }
        CHECK(smallest > 0);
        CHECK(smallest <= CB_CONTEXT_OVERHEAD);  // the documented overhead covers the context
    }
}

TEST_CASE("capi: out of memory in a fixed buffer, then recovery by reset") {
    std::string naca = read_text(example_path("naca0012.cbg"));

    // How much each parse needs, measured in a context with room to spare.
    std::size_t square_peak = 0, naca_peak = 0;
    {
        Context big;
        parse_ok(big, kSquare, "square.cbg");
        REQUIRE(cb_context_memory(big, nullptr, &square_peak, nullptr, nullptr) == CB_OK);
        REQUIRE(cb_context_reset(big) == CB_OK);
        std::size_t used = 1;
        REQUIRE(cb_context_memory(big, &used, nullptr, nullptr, nullptr) == CB_OK);
        CHECK(used == 0);
        Context fresh;
        parse_ok(fresh, naca, "naca0012.cbg");
        REQUIRE(cb_context_memory(fresh, nullptr, &naca_peak, nullptr, nullptr) == CB_OK);
    }
    INFO("arena peak: square " << square_peak << " bytes, naca0012 " << naca_peak << " bytes");
    REQUIRE(square_peak > 0);
    REQUIRE(square_peak * 2 < naca_peak);  // else the buffer below cannot tell them apart

    // Room for the context and the square, not for the aerofoil.
    std::size_t size = CB_CONTEXT_OVERHEAD + square_peak * 2;
    auto buffer = std::make_unique<unsigned char[]>(size);
    cb_context* raw = nullptr;
    REQUIRE(cb_context_create_fixed(buffer.get(), size, &raw) == CB_OK);
    Context ctx(raw);

    cb_geometry* g = reinterpret_cast<cb_geometry*>(buffer.get());
    cb_status s = cb_geometry_parse(ctx, naca.data(), naca.size(), "naca0012.cbg", CB_FORMAT_AUTO, &g);
    CHECK(s == CB_ERR_NOMEM);
    CHECK(g == nullptr);
    std::size_t used = 0, peak = 0, reserved = 0, failed = 0;
    REQUIRE(cb_context_memory(ctx, &used, &peak, &reserved, &failed) == CB_OK);
    CHECK(failed > 0);
    CHECK(reserved <= size);
    CHECK(used <= reserved);
    std::string message = errmsg(ctx);
    CHECK(contains(message, "out of memory"));
    CHECK(contains(message, std::to_string(failed) + " bytes"));  // the request that failed

    // Reset is how the context recovers: the square then parses in the same buffer.
    REQUIRE(cb_context_reset(ctx) == CB_OK);
    CHECK(errmsg(ctx).empty());
    REQUIRE(cb_context_memory(ctx, &used, nullptr, nullptr, &failed) == CB_OK);
    CHECK(used == 0);
    CHECK(failed == 0);
    cb_geometry* square = parse_ok(ctx, kSquare, "square.cbg");
    int32_t loops = 0;
    CHECK(cb_geometry_counts(square, &loops, nullptr, nullptr, nullptr) == CB_OK);
    CHECK(loops == 1);
    CHECK(starts_with(report_of(ctx, square), "{"));
}

TEST_CASE("capi: growing the fixed buffer, CB_ERR_NOMEM is clean at every size until success") {
    for (const char* name : {"naca0012.cbg", "square_hole.cbg"}) {
        CAPTURE(std::string(name));
        std::string text = read_text(example_path(name));
        View expected;
        {
            Context big;
            expected = view_of(parse_ok(big, text, name));
        }
        std::size_t success = 0;
        int failures = 0;
        for (std::size_t size = 2048; size < (std::size_t(1) << 22) && success == 0; size += 16) {
            // A buffer of exactly this size on the heap, so AddressSanitizer sees any byte
            // written past its end.
            std::unique_ptr<unsigned char[]> buffer(new unsigned char[size]);
            cb_context* ctx = nullptr;
            cb_status s = cb_context_create_fixed(buffer.get(), size, &ctx);
            if (s != CB_OK) {
                CHECK(s == CB_ERR_NOMEM);
                continue;
            }
            cb_geometry* g = nullptr;
            s = cb_geometry_parse(ctx, text.data(), text.size(), name, CB_FORMAT_AUTO, &g);
            if (s == CB_OK) {
                success = size;
                // It parsed, and to the same geometry as with plenty of memory.
                CHECK(view_of(g) == expected);
                // The report and the text writer need a little more; NOMEM there is clean too.
                const char* out = nullptr;
                cb_status w = cb_geometry_write(g, &out, nullptr);
                CHECK((w == CB_OK || w == CB_ERR_NOMEM));
                if (w == CB_ERR_NOMEM) CHECK(out == nullptr);
            } else {
                ++failures;
                INFO("size " << size << ": " << errmsg(ctx));
                CHECK(s == CB_ERR_NOMEM);
                CHECK(g == nullptr);
                std::size_t failed = 0;
                CHECK(cb_context_memory(ctx, nullptr, nullptr, nullptr, &failed) == CB_OK);
                CHECK(failed > 0);
                CHECK(contains(errmsg(ctx), std::to_string(failed) + " bytes"));
                // And it recovers: after a reset the arena is empty again.
                CHECK(cb_context_reset(ctx) == CB_OK);
                std::size_t used = 1;
                CHECK(cb_context_memory(ctx, &used, nullptr, nullptr, &failed) == CB_OK);
                CHECK(used == 0);
                CHECK(failed == 0);
            }
            cb_context_destroy(ctx);
        }
        INFO(std::string(name) << ": parses from a fixed buffer of " << success << " bytes, after "
                               << failures << " clean CB_ERR_NOMEM");
        CHECK(success > 0);
        CHECK(failures > 0);
        // Any larger buffer succeeds too: the arena's demands do not depend on luck.
        for (std::size_t size = success; size < success + 4096; size += 509) {
            std::unique_ptr<unsigned char[]> buffer(new unsigned char[size]);
            cb_context* ctx = nullptr;
            REQUIRE(cb_context_create_fixed(buffer.get(), size, &ctx) == CB_OK);
            cb_geometry* g = nullptr;
            CHECK(cb_geometry_parse(ctx, text.data(), text.size(), name, CB_FORMAT_AUTO, &g) == CB_OK);
            cb_context_destroy(ctx);
        }
    }
}

TEST_CASE("capi: caller allocator callbacks get every byte back") {
    Counter counter;
    {
        cb_context* raw = nullptr;
        REQUIRE(cb_context_create(&Counter::alloc, &Counter::release, &counter, &raw) == CB_OK);
        Context ctx(raw);
        // The context itself came from the callbacks.
        CHECK(counter.allocs == 1);
        for (const char* name : kExamples) {
            cb_geometry* g = parse_ok(ctx, read_text(example_path(name)), name);
            CHECK(starts_with(report_of(ctx, g), "{"));
            std::size_t reserved = 0;
            REQUIRE(cb_context_memory(ctx, nullptr, nullptr, &reserved, nullptr) == CB_OK);
            // The arena holds all the callbacks lent, minus the context's own block.
            CHECK(reserved <= counter.live_bytes);
            CHECK(reserved > 0);
        }
        CHECK(counter.allocs >= 2);
        CHECK(counter.frees + counter.live.size() == counter.allocs);
        REQUIRE(cb_context_reset(ctx) == CB_OK);
        CHECK(counter.live.size() == 2);  // the context and the one chunk kept
    }
    CHECK(counter.allocs == counter.frees);
    CHECK(counter.live_bytes == 0);
    CHECK(counter.live.empty());
    CHECK_FALSE(counter.bad);
}

TEST_CASE("capi: a caller allocator that runs dry gives CB_ERR_NOMEM, then recovers") {
    Counter counter;
    counter.fail_after = 0;
    cb_context* raw = reinterpret_cast<cb_context*>(&counter);
    CHECK(cb_context_create(&Counter::alloc, &Counter::release, &counter, &raw) == CB_ERR_NOMEM);
    CHECK(raw == nullptr);

    counter.fail_after = 1;  // the context only: the arena gets no chunk
    REQUIRE(cb_context_create(&Counter::alloc, &Counter::release, &counter, &raw) == CB_OK);
    {
        Context ctx(raw);
        cb_geometry* g = nullptr;
        CHECK(cb_geometry_parse(ctx, kSquare, sizeof kSquare - 1, "s.cbg", CB_FORMAT_AUTO, &g) == CB_ERR_NOMEM);
        CHECK(g == nullptr);
        CHECK(contains(errmsg(ctx), "out of memory"));
        counter.fail_after = std::numeric_limits<std::size_t>::max();
        REQUIRE(cb_context_reset(ctx) == CB_OK);
        parse_ok(ctx, kSquare, "s.cbg");
    }
    CHECK(counter.allocs == counter.frees);
    CHECK_FALSE(counter.bad);
}

TEST_CASE("capi: cb_context_set_memory_limit gives CB_ERR_NOMEM, lifting it recovers") {
    std::string naca = read_text(example_path("naca0012.cbg"));
    std::size_t naca_peak = 0;
    {
        Context measure;
        parse_ok(measure, naca, "naca0012.cbg");
        REQUIRE(cb_context_memory(measure, nullptr, &naca_peak, nullptr, nullptr) == CB_OK);
    }
    Counter counter;
    {
        cb_context* raw = nullptr;
        REQUIRE(cb_context_create(&Counter::alloc, &Counter::release, &counter, &raw) == CB_OK);
        Context ctx(raw);
        // Limits below what the parse needs: none of them may be overstepped.
        for (std::size_t limit : {std::size_t(512), std::size_t(4096), naca_peak / 2, naca_peak - 1}) {
            CAPTURE(limit);
            REQUIRE(cb_context_set_memory_limit(ctx, limit) == CB_OK);
            cb_geometry* g = nullptr;
            CHECK(cb_geometry_parse(ctx, naca.data(), naca.size(), "naca0012.cbg", CB_FORMAT_AUTO, &g) ==
                  CB_ERR_NOMEM);
            std::size_t reserved = 0, failed = 0;
            REQUIRE(cb_context_memory(ctx, nullptr, nullptr, &reserved, &failed) == CB_OK);
            CHECK(reserved <= limit);
            CHECK(failed > 0);
            CHECK(contains(errmsg(ctx), std::to_string(failed) + " bytes"));
            REQUIRE(cb_context_reset(ctx) == CB_OK);
        }
        REQUIRE(cb_context_set_memory_limit(ctx, 0) == CB_OK);
        parse_ok(ctx, naca, "naca0012.cbg");
    }
    CHECK(counter.allocs == counter.frees);
    CHECK_FALSE(counter.bad);
}

TEST_CASE("capi: the message is cleared by the next successful call") {
    Context ctx;
    const char bad[] = "crossblock 1\nbogus\n";
    cb_geometry* g = nullptr;
    CHECK(cb_geometry_parse(ctx, bad, sizeof bad - 1, "bad.cbg", CB_FORMAT_AUTO, &g) == CB_ERR_PARSE);
    CHECK_FALSE(errmsg(ctx).empty());
    // Asking about the error does not clear it.
    std::size_t used = 0;
    CHECK(cb_context_memory(ctx, &used, nullptr, nullptr, nullptr) == CB_OK);
    int32_t line = 0;
    CHECK(cb_context_error_location(ctx, &line, nullptr, nullptr) == CB_OK);
    CHECK(line == 2);
    CHECK_FALSE(errmsg(ctx).empty());

    g = parse_ok(ctx, kSquare);
    CHECK(errmsg(ctx).empty());
    int32_t column = -5;
    int64_t offset = -5;
    CHECK(cb_context_error_location(ctx, &line, &column, &offset) == CB_OK);
    CHECK(line == 0);
    CHECK(column == 0);
    CHECK(offset == -1);

    // Any successful call clears it, views included.
    for (int k = 0; k < 4; ++k) {
        CHECK(cb_geometry_parse(ctx, bad, sizeof bad - 1, "bad.cbg", CB_FORMAT_AUTO, nullptr) == CB_ERR_USAGE);
        REQUIRE_FALSE(errmsg(ctx).empty());
        cb_status s = k == 0   ? cb_geometry_counts(g, nullptr, nullptr, nullptr, nullptr)
                      : k == 1 ? cb_geometry_loop(g, 0, nullptr, nullptr)
                      : k == 2 ? cb_context_set_memory_limit(ctx, 0)
                               : cb_geometry_validate(g);
        CHECK(s == CB_OK);
        CHECK(errmsg(ctx).empty());
    }
}

TEST_CASE("capi: a parse error's line, column and offset point at the offending byte") {
    struct Case {
        const char* text;
        const char* token;  // the bytes the error must point at (their first occurrence)
        cb_status status;
        int32_t line, column;
    };
    const Case cases[] = {
        {"crossblock 1\nloop\n  p 0 zz\nend\n", "zz", CB_ERR_PARSE, 3, 7},
        {"crossblock 1\nbogus 1 2\n", "bogus", CB_ERR_PARSE, 2, 1},
        {"crossblock 1\nrect 0 0 1 1\nend\n", "end", CB_ERR_PARSE, 3, 1},
        {"crossblock 1\nrect 0 0 1 1 7\n", "7", CB_ERR_PARSE, 2, 14},
        {"# a comment\n\ncrossblock   2\n", "2", CB_ERR_PARSE, 3, 14},
        {"crossblock 1\r\nloop\r\n  p 1 2 x\r\nend\r\n", "x", CB_ERR_PARSE, 3, 9},
        {"crossblock 1\nrect 0 0\x01 1 1\n", "\x01", CB_ERR_PARSE, 2, 9},
        {"crossblock 1\nsize  -1\nrect 0 0 1 1\n", "-1", CB_ERR_GEOMETRY, 2, 7},
        {"crossblock 1\n\tcircle 0 0\t-0.5\n", "-0.5", CB_ERR_GEOMETRY, 2, 13},
        {"crossblock 1\nloop\n  p 0 0\n  p 1e999 0\n", "1e999", CB_ERR_PARSE, 4, 5},
        {"crossblock 1\nloop\n  p 0 0\n  p 1 0\n  c 0 1\n  p 0 0\nend\n", "p 0 0\nend", CB_ERR_GEOMETRY, 6, 3},
        {"loop\n", "loop", CB_ERR_PARSE, 1, 1},
    };
    Context ctx;
    for (const Case& c : cases) {
        std::string text = c.text;
        CAPTURE(text);
        std::size_t at = text.find(c.token);
        REQUIRE(at != std::string::npos);
        cb_geometry* g = nullptr;
        cb_status s = cb_geometry_parse(ctx, text.data(), text.size(), "where.cbg", CB_FORMAT_CBG, &g);
        std::string message = errmsg(ctx);
        CAPTURE(message);
        CHECK(s == c.status);
        CHECK(g == nullptr);
        int32_t line = 0, column = 0;
        int64_t offset = -1;
        REQUIRE(cb_context_error_location(ctx, &line, &column, &offset) == CB_OK);
        CHECK(line == c.line);
        CHECK(column == c.column);
        CHECK(offset == int64_t(at));
        // The three agree with each other, whatever the case says.
        REQUIRE(offset >= 0);
        REQUIRE(offset <= int64_t(text.size()));
        int32_t lines = 1;
        std::size_t line_start = 0;
        for (std::size_t i = 0; i < std::size_t(offset); ++i)
            if (text[i] == '\n') {
                ++lines;
                line_start = i + 1;
            }
        CHECK(line == lines);
        CHECK(column == int32_t(std::size_t(offset) - line_start + 1));
        // And the message says the same place.
        CHECK(starts_with(message, "where.cbg:" + std::to_string(c.line) + ":" + std::to_string(c.column) +
                                       ": error: "));
    }
}

TEST_CASE("capi: cb_options_init fills the struct the caller knows, and no more") {
    cb_options o;
    std::memset(&o, 0x5a, sizeof o);
    REQUIRE(cb_options_init(&o, sizeof o) == CB_OK);
    CHECK(o.struct_size == sizeof(cb_options));
    CHECK(o.until == CB_STAGE_MESH);
    CHECK(o.smooth_iterations == 3);
    CHECK(o.size == 0);
    CHECK(o.w1 == -1);
    CHECK(o.w2 == -1);
    CHECK(o.min_angle_deg == 28);
    CHECK(o.max_vertices == 50000000);
    CHECK((o.progress == nullptr));  // parenthesised: doctest cannot print a function pointer
    CHECK(o.progress_user == nullptr);
    CHECK(o.max_division_nodes == 200000);
    CHECK(o.max_division_seconds == 0);
    CHECK(o.mesh_smoothing_sweeps == 20);

    // Every possible struct size, older (shorter) and newer (longer) than this header's.
    constexpr std::size_t kSlack = 32;
    constexpr unsigned char kUntouched = 0xab;
    alignas(cb_options) unsigned char raw[sizeof(cb_options) + kSlack];
    cb_options full;
    REQUIRE(cb_options_init(&full, sizeof full) == CB_OK);
    for (std::size_t size = 0; size <= sizeof raw; ++size) {
        CAPTURE(size);
        std::memset(raw, kUntouched, sizeof raw);
        auto* opts = reinterpret_cast<cb_options*>(raw);
        cb_status s = cb_options_init(opts, size);
        std::size_t written = std::min(size, sizeof(cb_options));
        if (size < sizeof(size_t)) {
            CHECK(s == CB_ERR_USAGE);
            written = 0;
        } else {
            REQUIRE(s == CB_OK);
            CHECK(opts->struct_size == written);
            // The known prefix holds the defaults (struct_size aside), byte for byte.
            CHECK(std::memcmp(raw + sizeof(size_t), reinterpret_cast<unsigned char*>(&full) + sizeof(size_t),
                              written - sizeof(size_t)) == 0);
        }
        bool untouched = true;
        for (std::size_t i = written; i < sizeof raw; ++i) untouched = untouched && raw[i] == kUntouched;
        CHECK(untouched);
    }
}

TEST_CASE("capi: cb_decompose reads only the options the caller's struct holds") {
    Context ctx;
    cb_geometry* g = parse_ok(ctx, kSquare);
    // An "old" caller knowing only struct_size and until; what follows is garbage that would
    // be refused (smooth_iterations < 0) if the library read it.
    cb_options o;
    std::memset(&o, 0xff, sizeof o);
    o.until = CB_STAGE_GEOMETRY;
    o.struct_size = offsetof(cb_options, until) + sizeof(int32_t);
    cb_result* r = nullptr;
    CHECK(cb_decompose(ctx, g, &o, &r) == CB_OK);
    CHECK(r != nullptr);

    // A caller built before mesh_smoothing_sweeps was appended: the garbage there (-1, which
    // would be refused) is not read, and the mesh gets the default.
    {
        cb_options older;
        REQUIRE(cb_options_init(&older, sizeof older) == CB_OK);
        std::memset(&older.mesh_smoothing_sweeps, 0xff, sizeof older.mesh_smoothing_sweeps);
        older.struct_size = offsetof(cb_options, mesh_smoothing_sweeps);
        older.until = CB_STAGE_MESH;
        CHECK(cb_decompose(ctx, g, &older, &r) == CB_OK);
        older.struct_size = sizeof older;
        CHECK(cb_decompose(ctx, g, &older, &r) == CB_ERR_USAGE);
    }

    // The whole struct with the same garbage is refused, proving the garbage matters.
    o.struct_size = sizeof o;
    CHECK(cb_decompose(ctx, g, &o, &r) == CB_ERR_USAGE);
    CHECK(r == nullptr);

    // No struct_size at all.
    o.struct_size = 0;
    CHECK(cb_decompose(ctx, g, &o, &r) == CB_ERR_USAGE);

    // Bad values are refused with a message, before anything runs.
    cb_options good;
    REQUIRE(cb_options_init(&good, sizeof good) == CB_OK);
    good.until = CB_STAGE_GEOMETRY;
    for (int k = 0; k < 12; ++k) {
        cb_options bad = good;
        if (k == 0) bad.until = -1;
        if (k == 1) bad.until = CB_STAGE_MESH + 1;
        if (k == 2) bad.smooth_iterations = -1;
        if (k == 3) bad.min_angle_deg = 0;
        if (k == 4) bad.max_vertices = 2;
        if (k == 5) bad.size = std::nan("");
        if (k == 6) bad.max_division_nodes = 0;
        if (k == 7) bad.max_division_nodes = std::numeric_limits<int64_t>::min();
        if (k == 8) bad.max_division_seconds = -1e-9;
        if (k == 9) bad.max_division_seconds = std::nan("");
        if (k == 10) bad.mesh_smoothing_sweeps = -1;
        if (k == 11) bad.mesh_smoothing_sweeps = std::numeric_limits<int32_t>::min();
        CAPTURE(k);
        CHECK(cb_decompose(ctx, g, &bad, &r) == CB_ERR_USAGE);
        CHECK_FALSE(errmsg(ctx).empty());
        // The division options are named in their messages.
        if (k == 6 || k == 7) CHECK(contains(errmsg(ctx), "max_division_nodes must be >= 1"));
        if (k == 8 || k == 9) CHECK(contains(errmsg(ctx), "max_division_seconds must be >= 0"));
        if (k == 10 || k == 11) CHECK(contains(errmsg(ctx), "mesh_smoothing_sweeps must be >= 0"));
    }
    // The smallest legal division options pass the checks (the geometry stage ignores them).
    cb_options edge = good;
    edge.max_division_nodes = 1;
    edge.max_division_seconds = 0;
    CHECK(cb_decompose(ctx, g, &edge, &r) == CB_OK);
    edge.max_division_seconds = std::numeric_limits<double>::infinity();
    CHECK(cb_decompose(ctx, g, &edge, &r) == CB_OK);
    // The smallest legal smoothing, none: the transfinite grids.
    edge.mesh_smoothing_sweeps = 0;
    edge.until = CB_STAGE_MESH;
    CHECK(cb_decompose(ctx, g, &edge, &r) == CB_OK);
    // NULL options are the defaults, which run every stage, the mesh last.
    r = nullptr;
    CHECK(cb_decompose(ctx, g, nullptr, &r) == CB_OK);
    REQUIRE(r != nullptr);
    CHECK(stage_of(r) == CB_STAGE_MESH);
}

TEST_CASE("capi: decompose until geometry gives a geometry-stage result and a well-formed report") {
    Context ctx;
    for (const char* name : kExamples) {
        CAPTURE(std::string(name));
        std::string path = example_path(name);
        cb_geometry* g = parse_ok(ctx, read_text(path), path.c_str());
        cb_options o = options_until(CB_STAGE_GEOMETRY);
        cb_result* r = nullptr;
        REQUIRE(cb_decompose(ctx, g, &o, &r) == CB_OK);
        REQUIRE(r != nullptr);
        CHECK(stage_of(r) == CB_STAGE_GEOMETRY);
        const cb_geometry* back = nullptr;
        CHECK(cb_result_geometry(r, &back) == CB_OK);
        CHECK(back == g);

        const char* json = nullptr;
        size_t length = 0;
        REQUIRE(cb_result_report(r, &json, &length) == CB_OK);
        REQUIRE(json != nullptr);
        CHECK(std::strlen(json) == length);
        Json j(json);
        REQUIRE_MESSAGE(j.parse(), json);
        for (const char* key : {"crossblock_version", "status", "input", "geometry{}", "geometry.loops",
                                "geometry.holes", "geometry.features", "geometry.corners",
                                "geometry.area", "timings_ms.parse", "timings_ms.total",
                                "memory.arena_peak_bytes"})
            CHECK_MESSAGE(j.has(key), key << " missing in " << json);
        // Stages that did not run leave their keys out (design §7).
        for (const char* key : {"triangulation{}", "field{}", "layout{}", "divisions{}", "mesh{}"})
            CHECK_MESSAGE(!j.has(key), key << " present in " << json);
        CHECK(j.get("crossblock_version") == cb_version_string());
        CHECK(j.get("status") == "ok");
        CHECK(j.get("input") == path);

        View v = view_of(g);
        CHECK(j.get("geometry.loops") == std::to_string(v.loops));
        CHECK(j.get("geometry.holes") == std::to_string(v.loops - 1));
        CHECK(j.get("geometry.features") == std::to_string(v.features));
        CHECK(j.get("geometry.corners") == std::to_string(v.corners));
        CHECK(std::strtod(j.get("geometry.area").c_str(), nullptr) == v.area);
        std::size_t peak = 0;
        REQUIRE(cb_context_memory(ctx, nullptr, &peak, nullptr, nullptr) == CB_OK);
        long long reported = std::atoll(j.get("memory.arena_peak_bytes").c_str());
        CHECK(reported > 0);
        CHECK(std::size_t(reported) <= peak);  // as of the call; the report itself came after
        CHECK(std::strtod(j.get("timings_ms.parse").c_str(), nullptr) >= 0);

        // The SVG of the same result.
        const char* svg = nullptr;
        REQUIRE(cb_result_svg(r, &svg, &length) == CB_OK);
        std::string picture(svg, length);
        CHECK(std::strlen(svg) == length);
        CHECK(starts_with(picture, "<svg"));
        CHECK(contains(picture, "</svg>"));
    }
}

TEST_CASE("capi: the JSON checker of these tests rejects what is not JSON") {
    // The checks above are only as strong as the checker; it must be able to say no.
    for (const char* bad : {"", "{", "{\"a\": 1,}", "{\"a\" 1}", "{\"a\": 01}", "{\"a\": 1.}",
                            "{\"a\": .5}", "{\"a\": \"x\ty\"}", "{\"a\": 1} x", "{\"a\": tru}",
                            "{\"a\": 1, \"a\": 2}", "[1, 2", "{\"a\": \"\\q\"}", "{\"a\": NaN}",
                            "{\"a\": inf}", "{a: 1}", "{\"a\": -}", "{\"a\": 1e}"}) {
        CAPTURE(std::string(bad));
        CHECK_FALSE(Json(bad).parse());
    }
    Json good("{\"a\": {\"b\": [1, -2.5e3, true, null, \"x\\\"y\\u0001\"]}, \"c\": 0}");
    REQUIRE(good.parse());
    CHECK(good.get("a.b[1]") == "-2.5e3");
    CHECK(good.get("a.b[4]") == std::string("x\"y\x01"));
    CHECK(good.get("c") == "0");
}

TEST_CASE("capi: the report quotes an awkward input name correctly, and applies overrides") {
    Context ctx;
    const char* name = "we\"ird\\na\tme\x01.cbg";
    cb_geometry* g = parse_ok(ctx, kSquare, name);
    cb_options o = options_until(CB_STAGE_GEOMETRY);
    o.size = 0.125;
    o.w1 = 7;
    cb_result* r = nullptr;
    REQUIRE(cb_decompose(ctx, g, &o, &r) == CB_OK);
    Json j = report_json(r);
    CHECK(j.get("input") == name);
    CHECK(j.get("geometry.target_size") == "0.125");
    CHECK(j.get("geometry.w1") == "7");
    CHECK(j.get("geometry.w2") == "50");
}

TEST_CASE("capi: the defaults run every stage, the mesh last, each reporting its progress") {
    Context ctx;
    cb_geometry* g = parse_ok(ctx, kSquare);
    cb_options o;
    REQUIRE(cb_options_init(&o, sizeof o) == CB_OK);
    CHECK(o.until == CB_STAGE_MESH);  // the default asks for it
    struct Log {
        int32_t done[CB_STAGE_MESH + 1] = {0, 0, 0, 0, 0, 0};
        int32_t last_stage = -1;
        bool in_order = true;
        static int32_t report(void* user, int32_t stage, double fraction) {
            auto* l = static_cast<Log*>(user);
            l->in_order = l->in_order && stage >= l->last_stage && stage >= 0 && stage <= CB_STAGE_MESH;
            l->last_stage = std::max(l->last_stage, stage);
            if (fraction == 1.0 && stage >= 0 && stage <= CB_STAGE_MESH) ++l->done[stage];
            return 0;
        }
    } log;
    o.progress = &Log::report;
    o.progress_user = &log;
    cb_result* r = nullptr;
    REQUIRE(cb_decompose(ctx, g, &o, &r) == CB_OK);
    REQUIRE(r != nullptr);
    CHECK(stage_of(r) == CB_STAGE_MESH);
    CHECK(log.in_order);
    for (int32_t stage = CB_STAGE_GEOMETRY; stage <= CB_STAGE_MESH; ++stage) {
        CAPTURE(stage);
        CHECK(log.done[stage] >= 1);  // the triangulator reports its own end too
    }
    CHECK(log.done[CB_STAGE_MESH] == 1);
    CHECK(errmsg(ctx).empty());
}

TEST_CASE("capi: until triangulate gives the triangulation, its views, report and files") {
    Context ctx;
    cb_geometry* g = parse_ok(ctx, "crossblock 1\nsize 0.1\nrect 0 0 2 1\ncircle 1 0.5 0.2\n");
    cb_options o = options_until(CB_STAGE_TRIANGULATE);
    cb_result* r = nullptr;
    REQUIRE(cb_decompose(ctx, g, &o, &r) == CB_OK);
    CHECK(stage_of(r) == CB_STAGE_TRIANGULATE);

    const double* xy = nullptr;
    const int32_t* tri = nullptr;
    int32_t nv = 0, nt = 0;
    REQUIRE(cb_result_triangles(r, &xy, &nv, &tri, &nt) == CB_OK);
    REQUIRE(nt > 0);
    double area = 0;
    for (int32_t t = 0; t < nt; ++t) {
        for (int k = 0; k < 3; ++k) REQUIRE((tri[3 * t + k] >= 0 && tri[3 * t + k] < nv));
        const double* a = xy + 2 * tri[3 * t];
        const double* b = xy + 2 * tri[3 * t + 1];
        const double* c = xy + 2 * tri[3 * t + 2];
        double twice = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        CHECK(twice > 0);  // counter-clockwise
        area += 0.5 * twice;
    }
    double domain_area = 0;
    REQUIRE(cb_geometry_measures(g, &domain_area, nullptr) == CB_OK);
    CHECK(area == doctest::Approx(domain_area).epsilon(1e-9));

    const int32_t* neighbours = nullptr;
    const int32_t* tags = nullptr;
    REQUIRE(cb_result_triangle_adjacency(r, &neighbours, &tags) == CB_OK);
    int32_t boundary_edges = 0;
    for (int32_t e = 0; e < 3 * nt; ++e) {
        if (neighbours[e] < 0) {
            ++boundary_edges;
            CHECK(tags[e] >= 0);  // a boundary edge lies on a loop
        }
    }
    CHECK(boundary_edges > 0);

    const char* text = nullptr;
    size_t length = 0;
    REQUIRE(cb_result_report(r, &text, &length) == CB_OK);
    CHECK(contains(text, "\"triangulation\": {\"vertices\": " + std::to_string(nv)));
    CHECK(contains(text, "\"triangles\": " + std::to_string(nt)));
    CHECK(contains(text, "\"triangulate\": "));
    REQUIRE(cb_result_msh(r, &text, &length) == CB_OK);
    CHECK(starts_with(text, "$MeshFormat\n4.1 0 8\n"));
    CHECK(contains(text, "\"loop_1\""));
    REQUIRE(cb_result_vtk(r, &text, &length) == CB_OK);
    CHECK(starts_with(text, "# vtk DataFile Version 3.0\n"));
    CHECK(contains(text, "CELL_TYPES " + std::to_string(nt)));
    REQUIRE(cb_result_svg(r, &text, &length) == CB_OK);
    CHECK(contains(text, "crossblock triangulation"));

    // Before the triangulation there is no mesh to hand out.
    o.until = CB_STAGE_GEOMETRY;
    REQUIRE(cb_decompose(ctx, g, &o, &r) == CB_OK);
    CHECK(cb_result_msh(r, &text, &length) == CB_ERR_USAGE);
    CHECK(cb_result_triangles(r, &xy, &nv, &tri, &nt) == CB_ERR_USAGE);
}

namespace {

struct Progress {
    int calls = 0;
    int32_t cancel_at_call = -1;  // 1-based; -1 never
    bool bad_value = false;
    bool saw_geometry_done = false;

    static int32_t report(void* user, int32_t stage, double fraction) {
        auto* p = static_cast<Progress*>(user);
        ++p->calls;
        if (stage < CB_STAGE_GEOMETRY || stage > CB_STAGE_MESH || !(fraction >= 0 && fraction <= 1))
            p->bad_value = true;
        if (stage == CB_STAGE_GEOMETRY && fraction == 1.0) p->saw_geometry_done = true;
        return p->calls == p->cancel_at_call ? 1 : 0;
    }
};

}  // namespace

TEST_CASE("capi: the progress callback is called, and can cancel") {
    Context ctx;
    cb_geometry* g = parse_ok(ctx, read_text(example_path("naca0012.cbg")));
    cb_options o = options_until(CB_STAGE_GEOMETRY);
    Progress p;
    o.progress = &Progress::report;
    o.progress_user = &p;
    cb_result* r = nullptr;
    REQUIRE(cb_decompose(ctx, g, &o, &r) == CB_OK);
    CHECK(p.calls >= 1);
    CHECK(p.saw_geometry_done);
    CHECK_FALSE(p.bad_value);

    // Asking to stop at each call in turn always gives CB_ERR_CANCELLED and no result.
    int calls = p.calls;
    for (int k = 1; k <= calls; ++k) {
        Progress q;
        q.cancel_at_call = k;
        o.progress_user = &q;
        r = reinterpret_cast<cb_result*>(&q);
        CHECK(cb_decompose(ctx, g, &o, &r) == CB_ERR_CANCELLED);
        CHECK(r == nullptr);
        CHECK(q.calls == k);  // it stopped there
        CHECK(contains(errmsg(ctx), "cancel"));
    }
    // Cancelling at the first call stops a run to the mesh too.
    Progress q;
    q.cancel_at_call = 1;
    o.progress_user = &q;
    o.until = CB_STAGE_MESH;
    CHECK(cb_decompose(ctx, g, &o, &r) == CB_ERR_CANCELLED);
    // And the context goes on as before.
    o.progress = nullptr;
    o.until = CB_STAGE_GEOMETRY;
    CHECK(cb_decompose(ctx, g, &o, &r) == CB_OK);
}

TEST_CASE("capi: a geometry built by calls: outer loop first and counter-clockwise") {
    Context ctx;
    cb_geometry* g = nullptr;
    REQUIRE(cb_geometry_create(ctx, &g) == CB_OK);
    REQUIRE(g != nullptr);
    // The views refuse an unvalidated geometry.
    CHECK(cb_geometry_counts(g, nullptr, nullptr, nullptr, nullptr) == CB_ERR_USAGE);

    // The hole first and counter-clockwise, the outer loop second and clockwise: the library
    // must reorder and reorient both.
    const double hole[] = {1, 1, 2, 1, 2, 2, 1, 2};
    const double outer[] = {0, 0, 0, 3, 1.5, 3, 3, 3, 3, 0};  // (1.5, 3) is flat but marked
    const int32_t outer_corners[] = {0, 0, 1, 0, 0};
    const double feature[] = {0.5, 0.5, 0.5, 1.5, 0.5, 2.5};
    REQUIRE(cb_geometry_add_loop(g, hole, 4, nullptr) == CB_OK);
    REQUIRE(cb_geometry_add_loop(g, outer, 5, outer_corners) == CB_OK);
    REQUIRE(cb_geometry_add_feature(g, feature, 3) == CB_OK);
    REQUIRE(cb_geometry_add_metric(g, 0.5, 0.5, 0.1, 0.05, 30) == CB_OK);
    REQUIRE(cb_geometry_add_metric(g, 2.5, 2.5, 0.2, 0.2, 0) == CB_OK);
    REQUIRE(cb_geometry_set_size(g, 0.25) == CB_OK);
    REQUIRE(cb_geometry_set_weights(g, 10, 20) == CB_OK);
    CHECK(cb_geometry_counts(g, nullptr, nullptr, nullptr, nullptr) == CB_ERR_USAGE);
    REQUIRE(cb_geometry_validate(g) == CB_OK);

    View v = view_of(g);
    CHECK(v.loops == 2);
    CHECK(v.features == 1);
    CHECK(v.metric == 2);
    REQUIRE(v.loop_xy[0].size() == 10);
    REQUIRE(v.loop_xy[1].size() == 8);
    CHECK(signed_area(v.loop_xy[0]) == doctest::Approx(9.0));    // outer, counter-clockwise
    CHECK(signed_area(v.loop_xy[1]) == doctest::Approx(-1.0));   // hole, clockwise
    CHECK(v.area == doctest::Approx(8.0));
    CHECK(v.target_size == 0.25);
    // Same points as given, as sets.
    auto points = [](const double* xy, int n) {
        std::set<std::pair<double, double>> s;
        for (int i = 0; i < n; ++i) s.insert({xy[2 * i], xy[2 * i + 1]});
        return s;
    };
    CHECK(points(v.loop_xy[0].data(), 5) == points(outer, 5));
    CHECK(points(v.loop_xy[1].data(), 4) == points(hole, 4));
    REQUIRE(v.feature_xy.size() == 1);
    CHECK(v.feature_xy[0] == std::vector<double>(feature, feature + 6));

    // Corners: four right angles outside (n_c 1), the marked flat vertex (n_c 2), and four
    // re-entrant 270 degree corners of the hole (n_c 3).
    CHECK(v.corners == 9);
    int by_nc[5] = {0, 0, 0, 0, 0};
    for (const auto& c : v.corner_data) {
        int32_t loop = int32_t(c[0]), vertex = int32_t(c[1]), nc = int32_t(c[3]);
        double angle = c[2];
        REQUIRE((loop == 0 || loop == 1));
        const auto& xy = v.loop_xy[std::size_t(loop)];
        int32_t n = int32_t(xy.size() / 2);
        REQUIRE((vertex >= 0 && vertex < n));
        // The interior angle from the loop's own points, the domain on the left.
        int32_t a = (vertex + n - 1) % n, b = vertex, d = (vertex + 1) % n;
        double ux = xy[2 * b] - xy[2 * a], uy = xy[2 * b + 1] - xy[2 * a + 1];
        double wx = xy[2 * d] - xy[2 * b], wy = xy[2 * d + 1] - xy[2 * b + 1];
        double turn = std::atan2(ux * wy - uy * wx, ux * wx + uy * wy) * 180 / 3.14159265358979323846;
        CHECK(angle == doctest::Approx(180 - turn));
        CHECK(nc == int32_t(std::lround(angle / 90)));
        if (loop == 0 && nc == 2) {
            CHECK(xy[2 * b] == 1.5);  // the marked vertex
            CHECK(xy[2 * b + 1] == 3);
        }
        CHECK((loop == 0 ? (nc == 1 || nc == 2) : nc == 3));
        ++by_nc[nc];
    }
    CHECK(by_nc[1] == 4);
    CHECK(by_nc[2] == 1);
    CHECK(by_nc[3] == 4);

    // The report follows the geometry's own size and weights.
    Json j(report_of(ctx, g));
    REQUIRE(j.parse());
    CHECK(j.get("input") == "geometry");
    CHECK(j.get("geometry.target_size") == "0.25");
    CHECK(j.get("geometry.w1") == "10");
    CHECK(j.get("geometry.w2") == "20");
    CHECK(j.get("geometry.holes") == "1");
}

TEST_CASE("capi: a smooth built hole gets one pi corner; defaults of a built geometry") {
    Context ctx;
    cb_geometry* g = nullptr;
    REQUIRE(cb_geometry_create(ctx, &g) == CB_OK);
    const double outer[] = {0, 0, 4, 0, 4, 4, 0, 4};
    std::vector<double> circle;
    const int kPoints = 48;
    for (int i = 0; i < kPoints; ++i) {
        double a = 2 * 3.14159265358979323846 * i / kPoints;
        circle.push_back(2 + std::cos(a));
        circle.push_back(2 + std::sin(a));
    }
    REQUIRE(cb_geometry_add_loop(g, outer, 4, nullptr) == CB_OK);
    REQUIRE(cb_geometry_add_loop(g, circle.data(), kPoints, nullptr) == CB_OK);
    // decompose validates an unvalidated geometry itself.
    Json j(report_of(ctx, g));
    REQUIRE(j.parse());
    View v = view_of(g);
    CHECK(v.corners == 5);
    int on_hole = 0;
    for (const auto& c : v.corner_data)
        if (c[0] == 1) {
            ++on_hole;
            CHECK(c[3] == 2);
            // The domain is outside the hole: a reflex angle, just over 180 degrees.
            CHECK(c[2] == doctest::Approx(180 + 360.0 / kPoints));
        }
    CHECK(on_hole == 1);
    // Default size: the bounding-box diagonal / 20.
    CHECK(v.target_size == doctest::Approx(std::sqrt(32.0) / 20));
    CHECK(j.get("geometry.w1") == "50");

    // Adding to a validated geometry makes it unvalidated again.
    const double feature[] = {0.5, 0.5, 0.5, 3.5};
    REQUIRE(cb_geometry_add_feature(g, feature, 2) == CB_OK);
    CHECK(cb_geometry_counts(g, nullptr, nullptr, nullptr, nullptr) == CB_ERR_USAGE);
    REQUIRE(cb_geometry_validate(g) == CB_OK);
    int32_t features = 0;
    CHECK(cb_geometry_counts(g, nullptr, &features, nullptr, nullptr) == CB_OK);
    CHECK(features == 1);
    // Validating twice changes nothing.
    View once = view_of(g);
    REQUIRE(cb_geometry_validate(g) == CB_OK);
    CHECK(view_of(g) == once);

    // Bad values to the building calls are refused at once.
    CHECK(cb_geometry_set_size(g, 0) == CB_ERR_USAGE);
    CHECK(cb_geometry_set_size(g, -1) == CB_ERR_USAGE);
    CHECK(cb_geometry_set_size(g, std::nan("")) == CB_ERR_USAGE);
    CHECK(cb_geometry_set_weights(g, -1, 0) == CB_ERR_USAGE);
    CHECK(cb_geometry_set_weights(g, 0, std::nan("")) == CB_ERR_USAGE);
    CHECK(cb_geometry_add_loop(g, outer, -1, nullptr) == CB_ERR_USAGE);
    CHECK(cb_geometry_add_loop(g, nullptr, 3, nullptr) == CB_ERR_USAGE);
    CHECK(cb_geometry_add_feature(g, nullptr, 2) == CB_ERR_USAGE);

    // A parsed geometry cannot be changed.
    cb_geometry* parsed = parse_ok(ctx, kSquare);
    CHECK(cb_geometry_add_loop(parsed, outer, 4, nullptr) == CB_ERR_USAGE);
    CHECK(cb_geometry_set_size(parsed, 1) == CB_ERR_USAGE);
    CHECK(contains(errmsg(ctx), "parsed geometry"));
    CHECK(cb_geometry_validate(parsed) == CB_OK);

    // A geometry of one context cannot be decomposed in another.
    Context other;
    cb_result* r = nullptr;
    cb_options o = options_until(CB_STAGE_GEOMETRY);
    CHECK(cb_decompose(other, g, &o, &r) == CB_ERR_USAGE);
    CHECK(contains(errmsg(other), "another context"));
}

TEST_CASE("capi: errors of a built geometry name loops, features and vertices by index") {
    struct Shape {
        std::vector<std::vector<double>> loops;
        std::vector<std::vector<double>> features;
        const char* expect;  // a part of the message
    };
    const std::vector<double> square = {0, 0, 3, 0, 3, 3, 0, 3};
    const Shape shapes[] = {
        {{}, {}, "no loop"},
        {{square, {1, 1, 2, 1}}, {}, "loop 1 has 2 vertices"},
        {{{0, 0, 1, 0, 1, 0, 0, 1}}, {}, "loop 0 vertex 2 repeats"},
        {{square, {1, 1, 2, 1, 2, 2, 1, 1}}, {}, "the last vertex of loop 1 repeats its first"},
        {{{0, 0, 1, 1, 1, 0, 0, 1}}, {}, "its segment from loop 0 vertex 2 crosses its segment from loop 0 vertex 0"},
        {{square, {5, 5, 6, 5, 6, 6}}, {}, "loop 1 lies outside the outer loop (loop 0)"},
        {{square, {2, 1, 4, 1, 4, 2, 2, 2}}, {}, "loop 1 vertex"},
        {{square, {1, 1, 2, 1, 1.5, 2}, {1.2, 1.2, 1.6, 1.2, 1.4, 1.6}}, {}, "nested holes"},
        {{square, {1, 1, 2, 1, 3, 1}}, {}, "loop 1 has zero area"},
        {{square}, {{1, 1, 4, 1}}, "feature segment from feature 0 vertex 0 crosses the boundary segment from loop 0 vertex"},
        {{square}, {{1, 1, 1, 1}}, "feature vertex at feature 0 vertex 1 repeats"},
        {{square}, {{5, 5, 6, 6}}, "feature lies outside the domain"},
        {{{0, 0, 1, 0, std::nan(""), 1}}, {}, "not finite"},
    };
    for (const Shape& shape : shapes) {
        CAPTURE(std::string(shape.expect));
        Context ctx;
        cb_geometry* g = nullptr;
        REQUIRE(cb_geometry_create(ctx, &g) == CB_OK);
        for (const auto& l : shape.loops)
            REQUIRE(cb_geometry_add_loop(g, l.data(), int32_t(l.size() / 2), nullptr) == CB_OK);
        for (const auto& f : shape.features)
            REQUIRE(cb_geometry_add_feature(g, f.data(), int32_t(f.size() / 2)) == CB_OK);
        CHECK(cb_geometry_validate(g) == CB_ERR_GEOMETRY);
        std::string message = errmsg(ctx);
        CAPTURE(message);
        CHECK(starts_with(message, "geometry: error: "));
        CHECK(contains(message, shape.expect));
        // No text, so no text location.
        int32_t line = -5, column = -5;
        int64_t offset = -5;
        REQUIRE(cb_context_error_location(ctx, &line, &column, &offset) == CB_OK);
        CHECK(line == 0);
        CHECK(column == 0);
        CHECK(offset == -1);
        // decompose reports the same error, and gives no result.
        cb_options o = options_until(CB_STAGE_GEOMETRY);
        cb_result* r = reinterpret_cast<cb_result*>(&o);
        CHECK(cb_decompose(ctx, g, &o, &r) == CB_ERR_GEOMETRY);
        CHECK(r == nullptr);
        CHECK(errmsg(ctx) == message);
    }
}

TEST_CASE("capi: cb_geometry_write round-trips, bit for bit") {
    Context ctx;
    std::vector<std::pair<std::string, cb_geometry*>> geometries;
    for (const char* name : kExamples)
        geometries.emplace_back(name, parse_ok(ctx, read_text(example_path(name)), name));
    geometries.emplace_back("hole.poly", parse_ok(ctx, kPolyWithHole, "hole.poly"));
    {
        // A built one with awkward numbers: their shortest text must still read back exactly.
        cb_geometry* g = nullptr;
        REQUIRE(cb_geometry_create(ctx, &g) == CB_OK);
        const double outer[] = {0.1, 0.2, 1.0 / 3.0, 1e-300, 3.0000000000000004, 2.0 / 3.0, 1e-7, 5.5};
        const int32_t corners[] = {1, 0, 0, 1};
        const double feature[] = {0.5, 0.5, 1.0 / 7.0, 1.0};
        REQUIRE(cb_geometry_add_loop(g, outer, 4, corners) == CB_OK);
        REQUIRE(cb_geometry_add_feature(g, feature, 2) == CB_OK);
        REQUIRE(cb_geometry_add_metric(g, 0.3, 0.4, 0.01, 0.02, 12.345) == CB_OK);
        REQUIRE(cb_geometry_set_weights(g, 0.1, 1e10) == CB_OK);
        REQUIRE(cb_geometry_validate(g) == CB_OK);
        geometries.emplace_back("built", g);
    }
    std::mt19937_64 rng(99);
    for (int k = 0; k < 20; ++k) {
        // Random star-shaped loops with random doubles: the round trip is exact for any value.
        cb_geometry* g = nullptr;
        REQUIRE(cb_geometry_create(ctx, &g) == CB_OK);
        std::uniform_real_distribution<double> radius(0.5, 2.0);
        std::vector<double> xy;
        int n = 3 + k;
        for (int i = 0; i < n; ++i) {
            double a = 2 * 3.14159265358979323846 * i / n, r = radius(rng) * std::pow(10.0, k - 10);
            xy.push_back(r * std::cos(a));
            xy.push_back(r * std::sin(a));
        }
        REQUIRE(cb_geometry_add_loop(g, xy.data(), n, nullptr) == CB_OK);
        REQUIRE(cb_geometry_validate(g) == CB_OK);
        geometries.emplace_back("star " + std::to_string(k), g);
    }
    for (const auto& [name, g] : geometries) {
        CAPTURE(std::string(name));
        const char* text = nullptr;
        size_t length = 0;
        REQUIRE(cb_geometry_write(g, &text, &length) == CB_OK);
        REQUIRE(text != nullptr);
        CHECK(std::strlen(text) == length);
        std::string first(text, length);
        CHECK(starts_with(first, "crossblock 1\n"));
        cb_geometry* back = parse_ok(ctx, first, "roundtrip.cbg", CB_FORMAT_CBG);
        CHECK(view_of(back) == view_of(g));
        // Writing the copy gives the same text: writing is a fixed point.
        REQUIRE(cb_geometry_write(back, &text, &length) == CB_OK);
        CHECK(std::string(text, length) == first);
    }
}

TEST_CASE("capi: cb_geometry_load: examples, missing files, unknown and unsupported types") {
    Context ctx;
    for (const char* name : kExamples) {
        CAPTURE(std::string(name));
        std::string path = example_path(name);
        cb_geometry* loaded = nullptr;
        REQUIRE(cb_geometry_load(ctx, path.c_str(), &loaded) == CB_OK);
        cb_geometry* parsed = parse_ok(ctx, read_text(path), path.c_str());
        CHECK(view_of(loaded) == view_of(parsed));
        CHECK(untimed(report_of(ctx, loaded)) != std::map<std::string, std::string>{});
        auto a = untimed(report_of(ctx, loaded)), b = untimed(report_of(ctx, parsed));
        a.erase("memory.arena_peak_bytes");
        b.erase("memory.arena_peak_bytes");
        CHECK(a == b);
    }
    cb_geometry* g = reinterpret_cast<cb_geometry*>(&ctx);
    CHECK(cb_geometry_load(ctx, "examples/geometries/no_such_file.cbg", &g) == CB_ERR_IO);
    CHECK(g == nullptr);
    CHECK(starts_with(errmsg(ctx), "examples/geometries/no_such_file.cbg: error: "));
    CHECK(cb_geometry_load(ctx, "no/such/dir/x.poly", &g) == CB_ERR_IO);
    CHECK(contains(errmsg(ctx), "no/such/dir/x.poly"));
    CHECK(cb_geometry_load(ctx, "examples/geometries/square.txt", &g) == CB_ERR_USAGE);
    CHECK(contains(errmsg(ctx), "square.txt"));
    CHECK(cb_geometry_load(ctx, "Makefile", &g) == CB_ERR_USAGE);
    for (const char* surface : {"wing.obj", "wing.off", "wing.ply", "wing.stl", "wing.msh", "WING.OBJ"}) {
        CAPTURE(std::string(surface));
        g = reinterpret_cast<cb_geometry*>(&ctx);
        // A surface type is read (tests/test_surface_capi.cpp), so a missing one is an I/O error.
        CHECK(cb_geometry_load(ctx, surface, &g) == CB_ERR_IO);
        CHECK(g == nullptr);
        CHECK(contains(errmsg(ctx), surface));
    }
    // An uppercase extension is still .cbg, so a missing one is an I/O error, not a usage one.
    CHECK(cb_geometry_load(ctx, "examples/geometries/SQUARE.CBG", &g) == CB_ERR_IO);
}

TEST_CASE("capi: .poly text parses through the API") {
    Context ctx;
    cb_geometry* g = parse_ok(ctx, kPolyWithHole, "hole.poly");  // by the name
    View v = view_of(g);
    CHECK(v.loops == 2);
    CHECK(v.area == doctest::Approx(12.0));
    cb_geometry* h = parse_ok(ctx, kPolyWithHole, "no extension", CB_FORMAT_POLY);  // by the format
    CHECK(view_of(h) == v);
    // The same text read as format v1 is a parse error.
    cb_geometry* x = nullptr;
    CHECK(cb_geometry_parse(ctx, kPolyWithHole, sizeof kPolyWithHole - 1, "hole.cbg", CB_FORMAT_AUTO, &x) ==
          CB_ERR_PARSE);
}

TEST_CASE("capi: two contexts in two threads give identical reports") {
    std::string naca = read_text(example_path("naca0012.cbg"));
    std::string hole = read_text(example_path("square_hole.cbg"));
    constexpr int kRounds = 20;
    auto work = [&](std::vector<std::string>* reports, bool fixed) {
        // One context per thread; the fixed one over its own buffer.
        std::vector<unsigned char> buffer(fixed ? 1 << 20 : 0);
        cb_context* ctx = nullptr;
        cb_status s = fixed ? cb_context_create_fixed(buffer.data(), buffer.size(), &ctx)
                            : cb_context_create(nullptr, nullptr, nullptr, &ctx);
        if (s != CB_OK) return;
        for (int i = 0; i < kRounds; ++i) {
            for (const std::string* text : {&naca, &hole}) {
                cb_geometry* g = nullptr;
                cb_result* r = nullptr;
                cb_options o;
                cb_options_init(&o, sizeof o);
                o.until = CB_STAGE_GEOMETRY;
                const char* json = nullptr;
                if (cb_geometry_parse(ctx, text->data(), text->size(), "t.cbg", CB_FORMAT_AUTO, &g) != CB_OK ||
                    cb_decompose(ctx, g, &o, &r) != CB_OK || cb_result_report(r, &json, nullptr) != CB_OK) {
                    reports->push_back(std::string("failed: ") + cb_context_errmsg(ctx));
                } else {
                    reports->push_back(json);
                }
            }
            cb_context_reset(ctx);
        }
        cb_context_destroy(ctx);
    };
    for (bool fixed : {false, true}) {
        CAPTURE(fixed);
        std::vector<std::string> a, b, serial;
        std::thread ta(work, &a, fixed), tb(work, &b, fixed);
        ta.join();
        tb.join();
        work(&serial, fixed);
        REQUIRE(a.size() == std::size_t(2 * kRounds));
        REQUIRE(b.size() == a.size());
        REQUIRE(serial.size() == a.size());
        for (std::size_t i = 0; i < a.size(); ++i) {
            CAPTURE(a[i]);
            REQUIRE(!starts_with(a[i], "failed"));
            auto ua = untimed(a[i]);
            if (fixed) {
                // Peak bytes include alignment padding, which depends on where each thread's
                // buffer starts; everything else must agree.
                ua.erase("memory.arena_peak_bytes");
                auto ub = untimed(b[i]), us = untimed(serial[i]);
                ub.erase("memory.arena_peak_bytes");
                us.erase("memory.arena_peak_bytes");
                CHECK(ua == ub);
                CHECK(ua == us);
            } else {
                CHECK(ua == untimed(b[i]));
                CHECK(ua == untimed(serial[i]));
            }
            // Same input in every round: the reports agree from round to round too, the
            // peak aside (it is since the context's creation, so round 0 reports less).
            auto now = untimed(a[i]), first = untimed(a[i % 2]);
            now.erase("memory.arena_peak_bytes");
            first.erase("memory.arena_peak_bytes");
            CHECK(now == first);
            if (i >= 2) CHECK(untimed(a[i]) == untimed(a[2 + i % 2]));
        }
    }
}

TEST_CASE("capi: the same input twice gives identical geometry, in one context or two") {
    for (const char* name : kExamples) {
        CAPTURE(std::string(name));
        std::string text = read_text(example_path(name));
        Context one, two;
        cb_geometry* a = parse_ok(one, text, name);
        cb_geometry* b = parse_ok(one, text, name);
        cb_geometry* c = parse_ok(two, text, name);
        View va = view_of(a);
        CHECK(va == view_of(b));
        CHECK(va == view_of(c));
        const char* ta = nullptr;
        const char* tc = nullptr;
        REQUIRE(cb_geometry_write(a, &ta, nullptr) == CB_OK);
        REQUIRE(cb_geometry_write(c, &tc, nullptr) == CB_OK);
        CHECK(std::string(ta) == std::string(tc));
        // The comparison itself can tell geometries apart.
        if (std::string(name) != "square.cbg") {
            cb_geometry* square = parse_ok(two, read_text(example_path("square.cbg")), "square.cbg");
            CHECK_FALSE(view_of(square) == va);
        }
    }
}

// ==========================================================================================
// The field stage through the API (crossblock.h: cb_result_field_counts, cb_result_singularity,
// cb_result_field_corner, cb_result_crosses; the report's "field"; SVG and VTK).

namespace {

const double kPi = 3.14159265358979323846;

// A result until the given stage from an example file.
cb_result* decompose_example(cb_context* ctx, const char* name, int32_t until, int32_t smooth = -1) {
    cb_geometry* g = parse_example(ctx, name);
    cb_options o = options_until(until);
    if (smooth >= 0) o.smooth_iterations = smooth;
    cb_result* r = nullptr;
    cb_status s = cb_decompose(ctx, g, &o, &r);
    INFO(name << ": " << errmsg(ctx));
    REQUIRE(s == CB_OK);
    REQUIRE(r != nullptr);
    return r;
}

// What the field accessors show, to compare with the report and between runs.
struct FieldView {
    int32_t singularities = 0, corners = 0, chi = 0;
    std::vector<int32_t> k, triangle, vertex, n_c;
    std::vector<double> at, angle;  // at: x, y, z per singularity
    std::vector<double> theta, frames;

    int32_t count_k(int32_t value) const { return int32_t(std::count(k.begin(), k.end(), value)); }
    // -sum k + sum (2 - n_c) - 4 chi: zero when Poincare-Hopf holds (design §5).
    int32_t poincare_hopf_defect() const {
        int32_t sum = 0;
        for (int32_t one : k) sum -= one;
        for (int32_t n : n_c) sum += 2 - n;
        return sum - 4 * chi;
    }
};

FieldView field_view(const cb_result* r) {
    FieldView v;
    REQUIRE(cb_result_field_counts(r, &v.singularities, &v.corners, &v.chi) == CB_OK);
    for (int32_t i = 0; i < v.singularities; ++i) {
        int32_t k = 0, t = -1;
        double x = 0, y = 0, z = 0;
        REQUIRE(cb_result_singularity(r, i, &k, &x, &y, &z, &t) == CB_OK);
        v.k.push_back(k);
        v.triangle.push_back(t);
        v.at.insert(v.at.end(), {x, y, z});
    }
    for (int32_t i = 0; i < v.corners; ++i) {
        int32_t vertex = -1, n = 0;
        double angle = 0;
        REQUIRE(cb_result_field_corner(r, i, &vertex, &angle, &n) == CB_OK);
        v.vertex.push_back(vertex);
        v.angle.push_back(angle);
        v.n_c.push_back(n);
    }
    const double* theta = nullptr;
    const double* frames = nullptr;
    int32_t nv = 0;
    REQUIRE(cb_result_crosses(r, &theta, &frames, &nv) == CB_OK);
    REQUIRE(nv > 0);
    v.theta.assign(theta, theta + nv);
    v.frames.assign(frames, frames + 9 * std::size_t(nv));
    return v;
}

std::size_t count_of(const std::string& s, const std::string& part) {
    std::size_t n = 0;
    for (std::size_t at = s.find(part); at != std::string::npos; at = s.find(part, at + part.size())) ++n;
    return n;
}

// The d attribute of the first <path> with this stroke colour, "" if none.
std::string path_with_stroke(const std::string& svg, const std::string& colour) {
    std::size_t at = svg.find("stroke=\"" + colour + "\"");
    if (at == std::string::npos) return "";
    std::size_t d = svg.find(" d=\"", at);
    std::size_t end = d == std::string::npos ? d : svg.find('"', d + 4);
    return end == std::string::npos ? "" : svg.substr(d + 4, end - d - 4);
}

}  // namespace

TEST_CASE("capi: field accessors before the field stage are CB_ERR_USAGE and leave the outs alone") {
    Context ctx;
    for (int32_t until : {CB_STAGE_GEOMETRY, CB_STAGE_TRIANGULATE}) {
        CAPTURE(until);
        cb_result* r = decompose_example(ctx, "square.cbg", until);
        int32_t ns = -5, nc = -5, chi = -5, k = -5, t = -5, v = -5, n = -5, nv = -5;
        double x = -5, y = -5, z = -5, angle = -5;
        const double* theta = &x;
        const double* frames = &x;
        CHECK(cb_result_field_counts(r, &ns, &nc, &chi) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), "cb_result_field_counts: the result has no cross-field before the field stage"));
        CHECK(cb_result_singularity(r, 0, &k, &x, &y, &z, &t) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), "cb_result_singularity"));
        CHECK(cb_result_field_corner(r, 0, &v, &angle, &n) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), "cb_result_field_corner"));
        CHECK(cb_result_crosses(r, &theta, &frames, &nv) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), "cb_result_crosses"));
        CHECK((ns == -5 && nc == -5 && chi == -5 && k == -5 && t == -5 && v == -5 && n == -5 && nv == -5));
        CHECK((x == -5 && y == -5 && z == -5 && angle == -5 && theta == &x && frames == &x));
        // And the report has no field key, the timings no field.
        check_report_lacks(r, "field");
    }
    int32_t i32 = 0;
    double d = 0;
    const double* p = nullptr;
    CHECK(cb_result_field_counts(nullptr, &i32, &i32, &i32) == CB_ERR_USAGE);
    CHECK(cb_result_singularity(nullptr, 0, &i32, &d, &d, &d, &i32) == CB_ERR_USAGE);
    CHECK(cb_result_field_corner(nullptr, 0, &i32, &d, &i32) == CB_ERR_USAGE);
    CHECK(cb_result_crosses(nullptr, &p, &p, &i32) == CB_ERR_USAGE);
}

TEST_CASE("capi: field accessors: indices out of range, NULL outs, the message cleared") {
    Context ctx;
    cb_result* r = decompose_example(ctx, "disk.cbg", CB_STAGE_FIELD);
    int32_t ns = 0, nc = 0;
    REQUIRE(cb_result_field_counts(r, &ns, &nc, nullptr) == CB_OK);
    REQUIRE(ns > 0);
    for (int32_t bad : {-1, ns, ns + 1, std::numeric_limits<int32_t>::max(), std::numeric_limits<int32_t>::min()}) {
        CAPTURE(bad);
        int32_t k = 77, t = 77;
        double x = 77;
        CHECK(cb_result_singularity(r, bad, &k, &x, nullptr, nullptr, &t) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), "cb_result_singularity: index " + std::to_string(bad) + " out of range"));
        CHECK((k == 77 && t == 77 && x == 77));
    }
    for (int32_t bad : {-1, nc, nc + 1}) {
        CAPTURE(bad);
        int32_t v = 77, n = 77;
        double angle = 77;
        CHECK(cb_result_field_corner(r, bad, &v, &angle, &n) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), "out of range"));
        CHECK((v == 77 && n == 77 && angle == 77));
    }
    // Every out may be NULL; a success clears the last message.
    CHECK(cb_result_field_counts(r, nullptr, nullptr, nullptr) == CB_OK);
    CHECK(errmsg(ctx).empty());
    CHECK(cb_result_singularity(r, 0, nullptr, nullptr, nullptr, nullptr, nullptr) == CB_OK);
    CHECK(cb_result_singularity(r, ns - 1, nullptr, nullptr, nullptr, nullptr, nullptr) == CB_OK);
    if (nc > 0) CHECK(cb_result_field_corner(r, 0, nullptr, nullptr, nullptr) == CB_OK);
    CHECK(cb_result_crosses(r, nullptr, nullptr, nullptr) == CB_OK);
    const double* theta = nullptr;
    int32_t nv = 0;
    CHECK(cb_result_crosses(r, &theta, nullptr, &nv) == CB_OK);
    int32_t vertices = 0;
    REQUIRE(cb_result_triangles(r, nullptr, &vertices, nullptr, nullptr) == CB_OK);
    CHECK(nv == vertices);
    CHECK(theta != nullptr);
}

TEST_CASE("capi: the examples' fields: singularities, corners, Euler characteristic, Poincare-Hopf") {
    struct Expected {
        const char* name;
        int32_t chi, negative, positive, corners_n1;  // -1: not asserted
    };
    const Expected cases[] = {
        {"square.cbg", 1, 0, 0, 4},       // one block: no singularity
        {"disk.cbg", 1, 4, 0, 0},         // four 3-valent nodes, five blocks
        {"square_hole.cbg", 0, 0, 4, 4},  // an annulus: four 5-valent nodes round the hole
        {"lshape.cbg", 1, -1, -1, 5},
        {"naca0012.cbg", 0, -1, -1, -1},
        {"feature.cbg", 0, -1, -1, -1},   // cut open along its feature: an annulus
    };
    Context ctx;
    for (const Expected& e : cases) {
        CAPTURE(std::string(e.name));
        cb_result* r = decompose_example(ctx, e.name, CB_STAGE_FIELD);
        CHECK(stage_of(r) == CB_STAGE_FIELD);
        FieldView f = field_view(r);
        CHECK(f.chi == e.chi);
        CHECK(f.poincare_hopf_defect() == 0);
        if (e.negative >= 0) CHECK(f.count_k(-1) == e.negative);
        if (e.positive >= 0) CHECK(f.count_k(1) == e.positive);
        if (e.negative >= 0 && e.positive >= 0) CHECK(f.singularities == e.negative + e.positive);
        if (e.corners_n1 >= 0) CHECK(std::count(f.n_c.begin(), f.n_c.end(), 1) == e.corners_n1);

        const double* xy = nullptr;
        const int32_t* tri = nullptr;
        int32_t nv = 0, nt = 0;
        REQUIRE(cb_result_triangles(r, &xy, &nv, &tri, &nt) == CB_OK);
        // Singularities in triangle order, each at its triangle's centroid, z = 0.
        for (int32_t i = 0; i < f.singularities; ++i) {
            CAPTURE(i);
            int32_t t = f.triangle[std::size_t(i)];
            REQUIRE((t >= 0 && t < nt));
            if (i > 0) CHECK(f.triangle[std::size_t(i - 1)] < t);
            CHECK(f.k[std::size_t(i)] != 0);
            double cx = 0, cy = 0;
            for (int j = 0; j < 3; ++j) {
                cx += xy[2 * tri[3 * t + j]] / 3;
                cy += xy[2 * tri[3 * t + j] + 1] / 3;
            }
            CHECK(f.at[3 * std::size_t(i)] == doctest::Approx(cx).epsilon(1e-12));
            CHECK(f.at[3 * std::size_t(i) + 1] == doctest::Approx(cy).epsilon(1e-12));
            CHECK(f.at[3 * std::size_t(i) + 2] == 0);
        }
        // Corners at triangulation vertices, their angles in (0, 360], n_c at most 4.
        for (int32_t i = 0; i < f.corners; ++i) {
            CAPTURE(i);
            CHECK((f.vertex[std::size_t(i)] >= 0 && f.vertex[std::size_t(i)] < nv));
            CHECK((f.angle[std::size_t(i)] > 0 && f.angle[std::size_t(i)] <= 360 + 1e-9));
            CHECK((f.n_c[std::size_t(i)] >= 0 && f.n_c[std::size_t(i)] <= 4));
            if (f.n_c[std::size_t(i)] == 1) CHECK(f.angle[std::size_t(i)] == doctest::Approx(90).epsilon(1e-6));
        }
        // Every corner of the geometry is a field corner, at its vertex.
        const cb_geometry* g = nullptr;
        REQUIRE(cb_result_geometry(r, &g) == CB_OK);
        View gv = view_of(g);
        for (const auto& c : gv.corner_data) {
            const double* loop = gv.loop_xy[std::size_t(c[0])].data();
            double x = loop[2 * std::size_t(c[1])], y = loop[2 * std::size_t(c[1]) + 1];
            bool found = false;
            for (int32_t v : f.vertex) found = found || (xy[2 * v] == x && xy[2 * v + 1] == y);
            CHECK_MESSAGE(found, "geometry corner at " << x << ", " << y << " is not a field corner");
        }
        // One cross per vertex, theta in [0, pi/2), planar frames.
        REQUIRE(f.theta.size() == std::size_t(nv));
        bool theta_ok = true, frames_ok = true;
        const double planar[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
        for (int32_t v = 0; v < nv; ++v) {
            theta_ok = theta_ok && f.theta[std::size_t(v)] >= 0 && f.theta[std::size_t(v)] < kPi / 2;
            frames_ok = frames_ok && std::memcmp(&f.frames[9 * std::size_t(v)], planar, sizeof planar) == 0;
        }
        CHECK(theta_ok);
        CHECK(frames_ok);
        CHECK(cb_context_reset(ctx) == CB_OK);
    }
}

TEST_CASE("capi: the square's crosses follow its sides") {
    // Every boundary vertex of the unit square is fixed to the sides' directions, and with
    // no singularity the whole field is axis-aligned: theta = 0 (mod pi/2) everywhere.
    Context ctx;
    cb_result* r = decompose_example(ctx, "square.cbg", CB_STAGE_FIELD);
    FieldView f = field_view(r);
    double worst = 0;
    for (double t : f.theta) worst = std::max(worst, std::min(t, kPi / 2 - t));
    CHECK(worst < 1e-6);
}

TEST_CASE("capi: the report's field agrees with the accessors") {
    Context ctx;
    for (const char* name : {"disk.cbg", "lshape.cbg", "square_hole.cbg"}) {
        CAPTURE(std::string(name));
        cb_result* r = decompose_example(ctx, name, CB_STAGE_FIELD);
        FieldView f = field_view(r);
        Json j = report_json(r);
        for (const char* key : {"field{}", "field.singularities[]", "field.euler_characteristic",
                                "field.corners[]", "field.poincare_hopf_ok", "field.negative",
                                "field.positive", "field.cancelled_pairs", "field.smooth_iterations",
                                "field.smooth_updates", "timings_ms.field", "timings_ms.triangulate",
                                "triangulation{}"})
            CHECK_MESSAGE(j.has(key), key << " missing in " << j.text());
        for (const char* key : {"layout{}", "divisions{}", "mesh{}", "timings_ms.layout"})
            CHECK_MESSAGE(!j.has(key), key << " present in " << j.text());
        CHECK(j.get("status") == "ok");
        CHECK(j.get("field.poincare_hopf_ok") == "true");
        CHECK(j.get("field.euler_characteristic") == std::to_string(f.chi));
        CHECK(j.get("field.negative") == std::to_string(f.count_k(-1)));
        CHECK(j.get("field.positive") == std::to_string(f.count_k(1)));
        // At most the default 3 sweeps (fewer once nothing moves), and they did some work.
        int smooth = std::atoi(j.get("field.smooth_iterations").c_str());
        CHECK((smooth >= 1 && smooth <= 3));
        CHECK(std::atoll(j.get("field.smooth_updates").c_str()) > 0);
        CHECK(std::strtod(j.get("timings_ms.field").c_str(), nullptr) >= 0);
        for (int32_t i = 0; i < f.singularities; ++i) {
            std::string at = "field.singularities[" + std::to_string(i) + "].";
            CHECK(j.get(at + "k") == std::to_string(f.k[std::size_t(i)]));
            CHECK(std::strtod(j.get(at + "x").c_str(), nullptr) == f.at[3 * std::size_t(i)]);
            CHECK(std::strtod(j.get(at + "y").c_str(), nullptr) == f.at[3 * std::size_t(i) + 1]);
            CHECK(j.get(at + "z") == "0");
        }
        CHECK_FALSE(j.has("field.singularities[" + std::to_string(f.singularities) + "].k"));
        const double* xy = nullptr;
        REQUIRE(cb_result_triangles(r, &xy, nullptr, nullptr, nullptr) == CB_OK);
        for (int32_t i = 0; i < f.corners; ++i) {
            std::string at = "field.corners[" + std::to_string(i) + "].";
            int32_t v = f.vertex[std::size_t(i)];
            CHECK(std::strtod(j.get(at + "x").c_str(), nullptr) == xy[2 * v]);
            CHECK(std::strtod(j.get(at + "y").c_str(), nullptr) == xy[2 * v + 1]);
            CHECK(j.get(at + "z") == "0");
            CHECK(j.get(at + "n") == std::to_string(f.n_c[std::size_t(i)]));
        }
        CHECK_FALSE(j.has("field.corners[" + std::to_string(f.corners) + "].n"));
    }
}

TEST_CASE("capi: smooth_iterations reaches the field stage") {
    Context ctx;
    cb_result* r = decompose_example(ctx, "disk.cbg", CB_STAGE_FIELD, 0);
    Json j = report_json(r);
    CHECK(j.get("field.smooth_iterations") == "0");
    CHECK(j.get("field.smooth_updates") == "0");
    CHECK(j.get("field.poincare_hopf_ok") == "true");
    FieldView unsmoothed = field_view(r);
    FieldView smoothed = field_view(decompose_example(ctx, "disk.cbg", CB_STAGE_FIELD, 3));
    CHECK(unsmoothed.theta != smoothed.theta);  // smoothing changed something
}

TEST_CASE("capi: the field is deterministic, in one context or two") {
    Context one, two;
    FieldView a = field_view(decompose_example(one, "naca0012.cbg", CB_STAGE_FIELD));
    FieldView b = field_view(decompose_example(one, "naca0012.cbg", CB_STAGE_FIELD));
    FieldView c = field_view(decompose_example(two, "naca0012.cbg", CB_STAGE_FIELD));
    for (const FieldView* other : {&b, &c}) {
        CHECK(a.k == other->k);
        CHECK(a.triangle == other->triangle);
        CHECK(a.vertex == other->vertex);
        CHECK(a.n_c == other->n_c);
        REQUIRE(a.theta.size() == other->theta.size());
        CHECK(std::memcmp(a.theta.data(), other->theta.data(), a.theta.size() * sizeof(double)) == 0);
    }
}

TEST_CASE("capi: VTK at the field stage carries the crosses, distance and singularity index; MSH the triangles") {
    Context ctx;
    cb_result* tri_only = decompose_example(ctx, "disk.cbg", CB_STAGE_TRIANGULATE);
    std::string msh_triangulate = text_of(cb_result_msh, tri_only);
    std::string vtk_triangulate = text_of(cb_result_vtk, tri_only);
    CHECK_FALSE(contains(vtk_triangulate, "POINT_DATA"));
    CHECK_FALSE(contains(vtk_triangulate, "singularity_index"));

    cb_result* r = decompose_example(ctx, "disk.cbg", CB_STAGE_FIELD);
    FieldView f = field_view(r);
    int32_t nv = 0, nt = 0;
    REQUIRE(cb_result_triangles(r, nullptr, &nv, nullptr, &nt) == CB_OK);
    CHECK(text_of(cb_result_msh, r) == msh_triangulate);
    std::string vtk = text_of(cb_result_vtk, r);
    CHECK(starts_with(vtk, "# vtk DataFile Version 3.0\n"));
    CHECK(contains(vtk, "CELL_DATA " + std::to_string(nt) + "\nSCALARS min_angle_deg double 1\n"));
    CHECK(contains(vtk, "SCALARS singularity_index int 1\nLOOKUP_TABLE default\n"));
    CHECK(contains(vtk, "POINT_DATA " + std::to_string(nv) + "\nVECTORS cross double\n"));
    CHECK(contains(vtk, "SCALARS distance double 1\nLOOKUP_TABLE default\n"));

    // Read the sections back: one value (or vector) per cell and per point.
    std::istringstream in(vtk.substr(vtk.find("SCALARS singularity_index")));
    std::string line;
    std::getline(in, line);
    std::getline(in, line);  // LOOKUP_TABLE
    std::vector<int> k(std::size_t(nt), 0);
    for (int& one : k) in >> one;
    REQUIRE(in.good());
    int nonzero = 0;
    for (int one : k) nonzero += one != 0;
    CHECK(nonzero == f.singularities);
    for (int32_t i = 0; i < f.singularities; ++i) CHECK(k[std::size_t(f.triangle[std::size_t(i)])] == f.k[std::size_t(i)]);
    std::string word;
    in >> word;
    CHECK(word == "POINT_DATA");
    std::getline(in, line);
    std::getline(in, line);  // VECTORS cross double
    bool unit = true, along_theta = true;
    for (int32_t v = 0; v < nv; ++v) {
        double x = 0, y = 0, z = 1;
        in >> x >> y >> z;
        unit = unit && std::fabs(x * x + y * y - 1) < 1e-12 && z == 0;
        along_theta = along_theta && std::fabs(x - std::cos(f.theta[std::size_t(v)])) < 1e-12 &&
                      std::fabs(y - std::sin(f.theta[std::size_t(v)])) < 1e-12;
    }
    REQUIRE(in.good());
    CHECK(unit);
    CHECK(along_theta);
    std::getline(in, line);
    std::getline(in, line);
    CHECK(line == "SCALARS distance double 1");
    std::getline(in, line);
    bool distances_ok = true;
    int zeros = 0;
    for (int32_t v = 0; v < nv; ++v) {
        double d = -1;
        in >> d;
        distances_ok = distances_ok && d >= 0 && d <= 1.1;  // the unit disk: about its radius at most
        zeros += d == 0;
    }
    CHECK_FALSE(in.fail());
    CHECK(distances_ok);
    CHECK(zeros > 0);  // the boundary
    in >> word;
    CHECK(in.eof());  // nothing after the distances
}

TEST_CASE("capi: the SVG of the field: crosses, singularities by colour, corners") {
    Context ctx;
    cb_result* r = decompose_example(ctx, "disk.cbg", CB_STAGE_FIELD);
    int32_t nv = 0;
    REQUIRE(cb_result_triangles(r, nullptr, &nv, nullptr, nullptr) == CB_OK);
    std::string svg = text_of(cb_result_svg, r);
    check_svg_frame(svg, "crossblock cross-field");
    // Two strokes a vertex, and four blue (k = -1) dots.
    CHECK(count_of(path_with_stroke(svg, "#3a3a3a"), "M") == 2 * std::size_t(nv));
    CHECK(count_of(svg, "fill=\"#1f77b4\" stroke=\"white\"") == 4);
    CHECK(count_of(svg, "fill=\"#d62728\" stroke=\"white\"") == 0);

    r = decompose_example(ctx, "square_hole.cbg", CB_STAGE_FIELD);
    svg = text_of(cb_result_svg, r);
    CHECK(count_of(svg, "fill=\"#d62728\" stroke=\"white\"") == 4);  // k = +1 red
    int32_t nc = 0;
    REQUIRE(cb_result_field_counts(r, nullptr, &nc, nullptr) == CB_OK);
    CHECK(count_of(svg, "<rect x=") == std::size_t(nc));  // a square per field corner
}

TEST_CASE("capi: the SVG of a large field draws a subset of the crosses and no triangles") {
    Context ctx;
    cb_geometry* g = parse_ok(ctx, "crossblock 1\nsize 0.008\nrect 0 0 1 1\n", "fine.cbg");
    cb_options o = options_until(CB_STAGE_FIELD);
    cb_result* r = nullptr;
    REQUIRE(cb_decompose(ctx, g, &o, &r) == CB_OK);
    int32_t nv = 0;
    REQUIRE(cb_result_triangles(r, nullptr, &nv, nullptr, nullptr) == CB_OK);
    REQUIRE(nv > 6000);
    std::string svg = text_of(cb_result_svg, r);
    std::size_t crosses = count_of(path_with_stroke(svg, "#3a3a3a"), "M") / 2;
    CHECK(crosses <= 6000);
    CHECK(crosses >= 3000);  // every k-th vertex: about half the budget at least
    CHECK(path_with_stroke(svg, "#d5dde6").empty());  // the faint triangles are left out
}

TEST_CASE("capi: the progress callback sees the field, layout, divisions and mesh stages, and can cancel after each") {
    struct Case {
        int32_t stage;
        const char* name;
        const char* file;
    };
    for (const Case& c : {Case{CB_STAGE_FIELD, "field", "disk.cbg"}, Case{CB_STAGE_LAYOUT, "layout", "lshape.cbg"},
                          Case{CB_STAGE_DIVISIONS, "divisions", "lshape.cbg"}, Case{CB_STAGE_MESH, "mesh", "lshape.cbg"}}) {
        CAPTURE(c.name);
        Context ctx;
        cb_geometry* g = parse_ok(ctx, read_text(example_path(c.file)));
        cb_options o = options_until(c.stage);
        struct Log {
            int32_t stage = 0;
            int calls = 0, stage_done = 0, cancel_at = -1;
            static int32_t report(void* user, int32_t stage, double fraction) {
                auto* l = static_cast<Log*>(user);
                ++l->calls;
                if (stage == l->stage && fraction == 1.0) ++l->stage_done;
                return l->calls == l->cancel_at ? 1 : 0;
            }
        } log;
        log.stage = c.stage;
        o.progress = &Log::report;
        o.progress_user = &log;
        cb_result* r = nullptr;
        REQUIRE(cb_decompose(ctx, g, &o, &r) == CB_OK);
        CHECK(log.stage_done == 1);
        // Cancelling at the last call, the stage's own, gives no result.
        Log last;
        last.stage = c.stage;
        last.cancel_at = log.calls;
        o.progress_user = &last;
        r = reinterpret_cast<cb_result*>(&last);
        CHECK(cb_decompose(ctx, g, &o, &r) == CB_ERR_CANCELLED);
        CHECK(r == nullptr);
        CHECK(contains(errmsg(ctx), std::string("cancelled by the progress callback after ") + c.name));
    }
}

// ==========================================================================================
// The layout stage (CB_STAGE_LAYOUT): nodes, arcs, blocks and their sides, read through the API.

namespace {

struct ArcView {
    int32_t kind = -1, ref = -1, from = -1, to = -1;
    std::vector<double> xy;  // n_points x 2
};

struct BlockView {
    int32_t corners[4] = {-1, -1, -1, -1};
    double area = 0;
    std::vector<int32_t> side[4];  // entries 2 * arc + reversed
    const int32_t* side_at[4] = {nullptr, nullptr, nullptr, nullptr};
};

// What the layout accessors show, with the field's and the geometry's counts to check refs.
struct LayoutView {
    int32_t nodes = 0, arcs = 0, blocks = 0, separatrices = 0, t_junctions = 0;
    std::vector<int32_t> node_kind, node_ref;
    std::vector<double> node_at;  // x, y, z per node
    std::vector<ArcView> arc;
    std::vector<BlockView> block;
    int32_t singularities = 0, field_corners = 0, loops = 0, features = 0;
    double domain_area = 0;

    int32_t count_nodes(int32_t kind) const {
        return int32_t(std::count(node_kind.begin(), node_kind.end(), kind));
    }
    int32_t count_arcs(int32_t kind) const {
        int32_t n = 0;
        for (const ArcView& a : arc) n += a.kind == kind;
        return n;
    }
    // Where an entry of a side starts and ends: the arc's ends in the direction it is run.
    int32_t entry_start(int32_t e) const { return e & 1 ? arc[std::size_t(e >> 1)].to : arc[std::size_t(e >> 1)].from; }
    int32_t entry_end(int32_t e) const { return e & 1 ? arc[std::size_t(e >> 1)].from : arc[std::size_t(e >> 1)].to; }
};

LayoutView layout_view(const cb_result* r) {
    LayoutView v;
    REQUIRE(cb_result_layout_counts(r, &v.nodes, &v.arcs, &v.blocks, &v.separatrices, &v.t_junctions) == CB_OK);
    for (int32_t i = 0; i < v.nodes; ++i) {
        int32_t kind = -1, ref = -1;
        double x = 0, y = 0, z = 1;
        REQUIRE(cb_result_layout_node(r, i, &kind, &x, &y, &z, &ref) == CB_OK);
        v.node_kind.push_back(kind);
        v.node_ref.push_back(ref);
        v.node_at.insert(v.node_at.end(), {x, y, z});
    }
    for (int32_t i = 0; i < v.arcs; ++i) {
        ArcView a;
        const double* xy = nullptr;
        int32_t n = -1;
        REQUIRE(cb_result_layout_arc(r, i, &a.kind, &a.ref, &a.from, &a.to, &xy, &n) == CB_OK);
        REQUIRE(n >= 0);
        REQUIRE((n == 0 || xy != nullptr));
        if (n > 0) a.xy.assign(xy, xy + 2 * std::size_t(n));
        v.arc.push_back(std::move(a));
    }
    for (int32_t i = 0; i < v.blocks; ++i) {
        BlockView b;
        REQUIRE(cb_result_block(r, i, b.corners, &b.area) == CB_OK);
        for (int32_t s = 0; s < 4; ++s) {
            const int32_t* entries = nullptr;
            int32_t n = -1;
            REQUIRE(cb_result_block_side(r, i, s, &entries, &n) == CB_OK);
            REQUIRE(n >= 0);
            b.side_at[s] = entries;
            if (n > 0) b.side[s].assign(entries, entries + n);
        }
        v.block.push_back(std::move(b));
    }
    REQUIRE(cb_result_field_counts(r, &v.singularities, &v.field_corners, nullptr) == CB_OK);
    const cb_geometry* g = nullptr;
    REQUIRE(cb_result_geometry(r, &g) == CB_OK);
    REQUIRE(cb_geometry_counts(g, &v.loops, &v.features, nullptr, nullptr) == CB_OK);
    REQUIRE(cb_geometry_measures(g, &v.domain_area, nullptr) == CB_OK);
    return v;
}

// Everything a valid layout must satisfy, as seen from the API: the first problems found, "" each.
std::vector<std::string> layout_problems(const cb_result* r, const LayoutView& v) {
    std::vector<std::string> p;
    auto bad = [&](const std::string& what) {
        if (p.size() < 8) p.push_back(what);
    };
    const double* mesh_xy = nullptr;
    int32_t nv = 0;
    if (cb_result_triangles(r, &mesh_xy, &nv, nullptr, nullptr) != CB_OK) bad("no triangulation");
    auto node_x = [&](int32_t n) { return v.node_at[3 * std::size_t(n)]; };
    auto node_y = [&](int32_t n) { return v.node_at[3 * std::size_t(n) + 1]; };

    // Nodes: a kind, a ref of that kind, where the field put it.
    for (int32_t i = 0; i < v.nodes; ++i) {
        int32_t kind = v.node_kind[std::size_t(i)], ref = v.node_ref[std::size_t(i)];
        std::string at = "node " + std::to_string(i) + ": ";
        if (v.node_at[3 * std::size_t(i) + 2] != 0) bad(at + "z is not 0");
        if (kind == CB_NODE_SINGULARITY) {
            double x = 0, y = 0;
            int32_t k = 0;
            if (ref < 0 || ref >= v.singularities ||
                cb_result_singularity(r, ref, &k, &x, &y, nullptr, nullptr) != CB_OK)
                bad(at + "singularity ref " + std::to_string(ref) + " out of range");
            else if ((x != node_x(i) || y != node_y(i)) && k != -1)  // only 3-valent points leave sharp wedges
                bad(at + "not at its singularity, and k = " + std::to_string(k));
        } else if (kind == CB_NODE_CORNER) {
            int32_t vertex = -1;
            if (ref < 0 || ref >= v.field_corners ||
                cb_result_field_corner(r, ref, &vertex, nullptr, nullptr) != CB_OK || vertex < 0 || vertex >= nv)
                bad(at + "corner ref " + std::to_string(ref) + " out of range");
            else if (mesh_xy[2 * vertex] != node_x(i) || mesh_xy[2 * vertex + 1] != node_y(i))
                bad(at + "not at its corner's vertex");
        } else if (kind == CB_NODE_LANDING || kind == CB_NODE_T_JUNCTION) {
            if (ref < 0 || ref >= v.separatrices) bad(at + "separatrix ref " + std::to_string(ref) + " out of range");
        } else {
            bad(at + "kind " + std::to_string(kind) + " is no CB_NODE_*");
        }
    }

    // Arcs: a kind and ref, valid end nodes, a polyline from one to the other.
    std::vector<int32_t> node_arcs(std::size_t(v.nodes), 0);
    for (int32_t i = 0; i < v.arcs; ++i) {
        const ArcView& a = v.arc[std::size_t(i)];
        std::string at = "arc " + std::to_string(i) + ": ";
        int32_t refs = a.kind == CB_ARC_BOUNDARY ? v.loops
                       : a.kind == CB_ARC_FEATURE ? v.features
                       : a.kind == CB_ARC_INTERIOR ? v.separatrices
                                                   : -1;
        if (refs < 0) bad(at + "kind " + std::to_string(a.kind) + " is no CB_ARC_*");
        else if (a.ref < 0 || a.ref >= refs) bad(at + "ref " + std::to_string(a.ref) + " out of range");
        if (a.from < 0 || a.from >= v.nodes || a.to < 0 || a.to >= v.nodes) {
            bad(at + "an end node out of range");
            continue;
        }
        ++node_arcs[std::size_t(a.from)];
        ++node_arcs[std::size_t(a.to)];
        std::size_t n = a.xy.size() / 2;
        if (n < 2) {
            bad(at + std::to_string(n) + " points");
            continue;
        }
        if (a.xy[0] != node_x(a.from) || a.xy[1] != node_y(a.from)) bad(at + "does not start at its node");
        if (a.xy[2 * n - 2] != node_x(a.to) || a.xy[2 * n - 1] != node_y(a.to)) bad(at + "does not end at its node");
    }
    for (int32_t i = 0; i < v.nodes; ++i)
        if (node_arcs[std::size_t(i)] == 0) bad("node " + std::to_string(i) + " is on no arc");

    // Blocks: four distinct corners, sides that chain node to node from corner to corner, the
    // side arrays tiling one array, every arc on as many block sides as it has sides in the domain.
    std::vector<std::pair<const int32_t*, std::size_t>> pieces;
    std::vector<int32_t> forward(std::size_t(v.arcs), 0), backward(std::size_t(v.arcs), 0);
    double area_sum = 0;
    for (int32_t b = 0; b < v.blocks; ++b) {
        const BlockView& block = v.block[std::size_t(b)];
        std::string at = "block " + std::to_string(b) + ": ";
        std::set<int32_t> distinct(block.corners, block.corners + 4);
        if (distinct.size() != 4) bad(at + "its corners are not four distinct nodes");
        if (!(block.area > 0)) bad(at + "area " + std::to_string(block.area));
        area_sum += block.area;
        double twice = 0;  // the polygon of its sides, by the shoelace formula
        bool chained = true;
        for (int32_t s = 0; s < 4; ++s) {
            const std::vector<int32_t>& side = block.side[s];
            pieces.emplace_back(block.side_at[s], side.size());
            if (side.empty()) {
                bad(at + "side " + std::to_string(s) + " has no arc");
                chained = false;
                continue;
            }
            int32_t node = block.corners[s];
            for (int32_t e : side) {
                if (e < 0 || e >= 2 * v.arcs) {
                    bad(at + "entry " + std::to_string(e) + " out of range");
                    chained = false;
                    break;
                }
                if (v.entry_start(e) != node) chained = false;
                node = v.entry_end(e);
                (e & 1 ? backward : forward)[std::size_t(e >> 1)]++;
                const std::vector<double>& xy = v.arc[std::size_t(e >> 1)].xy;
                std::size_t n = xy.size() / 2;
                for (std::size_t k = 0; k + 1 < n; ++k) {
                    std::size_t i = e & 1 ? n - 1 - k : k, j = e & 1 ? n - 2 - k : k + 1;
                    twice += xy[2 * i] * xy[2 * j + 1] - xy[2 * j] * xy[2 * i + 1];
                }
            }
            if (node != block.corners[(s + 1) % 4]) chained = false;
        }
        if (!chained) bad(at + "its sides do not run from corner to corner");
        if (std::fabs(0.5 * twice - block.area) > 1e-9 * std::fabs(block.area))
            bad(at + "area " + std::to_string(block.area) + ", its polygon's " + std::to_string(0.5 * twice));
    }
    if (std::fabs(area_sum - v.domain_area) > 1e-9 * v.domain_area)
        bad("the blocks' areas sum to " + std::to_string(area_sum) + ", the domain's is " +
            std::to_string(v.domain_area));
    std::sort(pieces.begin(), pieces.end());
    std::size_t total = 0;
    for (std::size_t i = 0; i < pieces.size(); ++i) {
        total += pieces[i].second;
        if (i + 1 < pieces.size() && pieces[i].first + pieces[i].second != pieces[i + 1].first)
            bad("the block sides are not consecutive pieces of one array");
    }
    // A boundary arc has the domain on its left only: one block runs it forward. Interior and
    // feature arcs have a block on each side, which run them in opposite directions.
    std::size_t expected = 0;
    for (int32_t i = 0; i < v.arcs; ++i) {
        bool boundary = v.arc[std::size_t(i)].kind == CB_ARC_BOUNDARY;
        expected += boundary ? 1 : 2;
        if (forward[std::size_t(i)] != 1 || backward[std::size_t(i)] != (boundary ? 0 : 1))
            bad("arc " + std::to_string(i) + " is run " + std::to_string(forward[std::size_t(i)]) + " times forward, " +
                std::to_string(backward[std::size_t(i)]) + " backward by the blocks");
    }
    if (total != expected)
        bad("the block sides hold " + std::to_string(total) + " entries, the arcs' sides are " + std::to_string(expected));
    // A connected planar graph: V - E + F = 2, the faces being the blocks, the holes and the outside.
    if (v.nodes - v.arcs + v.blocks + v.loops != 2)
        bad("Euler: " + std::to_string(v.nodes) + " nodes - " + std::to_string(v.arcs) + " arcs + " +
            std::to_string(v.blocks) + " blocks + " + std::to_string(v.loops) + " loops != 2");
    return p;
}

std::string joined(const std::vector<std::string>& lines) {
    std::string s;
    for (const std::string& l : lines) s += l + "\n";
    return s;
}

// The message for an index past a layout's count: "call: index i out of range: the layout has n things".
std::string out_of_range(const std::string& call, int32_t index, int32_t count, const std::string& things) {
    return call + ": index " + std::to_string(index) + " out of range: the layout has " + std::to_string(count) + " " +
           things;
}

// The layout's view; each problem layout_problems finds fails the test.
LayoutView valid_layout(const cb_result* r) {
    LayoutView v = layout_view(r);
    std::vector<std::string> problems = layout_problems(r, v);
    CHECK_MESSAGE(problems.empty(), joined(problems));
    return v;
}

}  // namespace

TEST_CASE("capi: layout accessors before the layout stage are CB_ERR_USAGE and leave the outs alone") {
    Context ctx;
    for (int32_t until : {CB_STAGE_GEOMETRY, CB_STAGE_TRIANGULATE, CB_STAGE_FIELD}) {
        CAPTURE(until);
        cb_result* r = decompose_example(ctx, "square.cbg", until);
        int32_t a = -5, b = -5, c = -5, d = -5, e = -5, corners[4] = {-5, -5, -5, -5};
        double x = -5, y = -5, z = -5;
        const double* xy = &x;
        const int32_t* entries = &a;
        CHECK(cb_result_layout_counts(r, &a, &b, &c, &d, &e) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), "cb_result_layout_counts: the result has no layout before the layout stage"));
        CHECK(cb_result_layout_node(r, 0, &a, &x, &y, &z, &b) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), "cb_result_layout_node: the result has no layout"));
        CHECK(cb_result_layout_arc(r, 0, &a, &b, &c, &d, &xy, &e) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), "cb_result_layout_arc: the result has no layout"));
        CHECK(cb_result_block(r, 0, corners, &x) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), "cb_result_block: the result has no layout"));
        CHECK(cb_result_block_side(r, 0, 0, &entries, &a) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), "cb_result_block_side: the result has no layout"));
        CHECK((a == -5 && b == -5 && c == -5 && d == -5 && e == -5));
        CHECK((corners[0] == -5 && corners[1] == -5 && corners[2] == -5 && corners[3] == -5));
        CHECK((x == -5 && y == -5 && z == -5 && xy == &x && entries == &a));
        check_report_lacks(r, "layout");
    }
    int32_t i32 = 0, four[4];
    double dbl = 0;
    const double* pd = nullptr;
    const int32_t* pi = nullptr;
    CHECK(cb_result_layout_counts(nullptr, &i32, &i32, &i32, &i32, &i32) == CB_ERR_USAGE);
    CHECK(cb_result_layout_node(nullptr, 0, &i32, &dbl, &dbl, &dbl, &i32) == CB_ERR_USAGE);
    CHECK(cb_result_layout_arc(nullptr, 0, &i32, &i32, &i32, &i32, &pd, &i32) == CB_ERR_USAGE);
    CHECK(cb_result_block(nullptr, 0, four, &dbl) == CB_ERR_USAGE);
    CHECK(cb_result_block_side(nullptr, 0, 0, &pi, &i32) == CB_ERR_USAGE);
}

TEST_CASE("capi: layout accessors: indices and sides out of range, NULL outs, the message cleared") {
    Context ctx;
    cb_result* r = decompose_example(ctx, "disk.cbg", CB_STAGE_LAYOUT);
    CHECK(stage_of(r) == CB_STAGE_LAYOUT);
    int32_t nodes = 0, arcs = 0, blocks = 0;
    REQUIRE(cb_result_layout_counts(r, &nodes, &arcs, &blocks, nullptr, nullptr) == CB_OK);
    REQUIRE((nodes > 0 && arcs > 0 && blocks > 0));
    const int32_t big = std::numeric_limits<int32_t>::max(), small = std::numeric_limits<int32_t>::min();
    for (int32_t bad : {-1, nodes, nodes + 1, big, small}) {
        CAPTURE(bad);
        int32_t kind = 77, ref = 77;
        double x = 77;
        CHECK(cb_result_layout_node(r, bad, &kind, &x, nullptr, nullptr, &ref) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), out_of_range("cb_result_layout_node", bad, nodes, "nodes")));
        CHECK((kind == 77 && ref == 77 && x == 77));
    }
    for (int32_t bad : {-1, arcs, big, small}) {
        CAPTURE(bad);
        int32_t kind = 77, n = 77;
        const double* xy = nullptr;
        CHECK(cb_result_layout_arc(r, bad, &kind, nullptr, nullptr, nullptr, &xy, &n) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), out_of_range("cb_result_layout_arc", bad, arcs, "arcs")));
        CHECK((kind == 77 && n == 77 && xy == nullptr));
    }
    for (int32_t bad : {-1, blocks, big, small}) {
        CAPTURE(bad);
        int32_t corners[4] = {77, 77, 77, 77}, n = 77;
        double area = 77;
        const int32_t* entries = nullptr;
        CHECK(cb_result_block(r, bad, corners, &area) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), out_of_range("cb_result_block", bad, blocks, "blocks")));
        CHECK((corners[0] == 77 && corners[3] == 77 && area == 77));
        CHECK(cb_result_block_side(r, bad, 0, &entries, &n) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), "cb_result_block_side: index " + std::to_string(bad) + " out of range"));
        CHECK((entries == nullptr && n == 77));
    }
    for (int32_t side : {-1, 4, 5, big, small}) {
        CAPTURE(side);
        int32_t n = 77;
        const int32_t* entries = nullptr;
        CHECK(cb_result_block_side(r, 0, side, &entries, &n) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), "cb_result_block_side: side " + std::to_string(side) +
                                        " out of range: a block has sides 0 to 3"));
        CHECK((entries == nullptr && n == 77));
    }
    // Every out may be NULL; a success clears the last message.
    CHECK(cb_result_layout_counts(r, nullptr, nullptr, nullptr, nullptr, nullptr) == CB_OK);
    CHECK(errmsg(ctx).empty());
    CHECK(cb_result_layout_node(r, nodes - 1, nullptr, nullptr, nullptr, nullptr, nullptr) == CB_OK);
    CHECK(cb_result_layout_arc(r, arcs - 1, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr) == CB_OK);
    CHECK(cb_result_block(r, blocks - 1, nullptr, nullptr) == CB_OK);
    for (int32_t s = 0; s < 4; ++s) CHECK(cb_result_block_side(r, blocks - 1, s, nullptr, nullptr) == CB_OK);
    CHECK(errmsg(ctx).empty());
}

TEST_CASE("capi: the examples' layouts: nodes, arcs and blocks agree, sides chain corner to corner, areas sum") {
    Context ctx;
    for (const char* name : kExamples) {
        CAPTURE(std::string(name));
        cb_result* r = decompose_example(ctx, name, CB_STAGE_LAYOUT);
        LayoutView v = valid_layout(r);
        CHECK(v.blocks >= 1);
        // Every singular point and every field corner starts separatrices: each is a node.
        CHECK(v.count_nodes(CB_NODE_CORNER) == v.field_corners);
        CHECK(v.count_nodes(CB_NODE_SINGULARITY) <= v.singularities);
        // The MSH file stays the triangles of the field stage.
        std::string layout_msh = text_of(cb_result_msh, r);
        CHECK(layout_msh == text_of(cb_result_msh, decompose_example(ctx, name, CB_STAGE_FIELD)));
        CHECK(cb_context_reset(ctx) == CB_OK);
    }
}

TEST_CASE("capi: known layouts: the square is 1 block, the L-shape 2, the disk 5, the NACA 0012 valid") {
    struct Expected {
        const char* name;
        int32_t blocks;  // -1: not asserted
    };
    const Expected cases[] = {{"square.cbg", 1}, {"lshape.cbg", 2}, {"disk.cbg", 5}, {"naca0012.cbg", -1}};
    Context ctx;
    for (const Expected& e : cases) {
        CAPTURE(std::string(e.name));
        cb_result* r = decompose_example(ctx, e.name, CB_STAGE_LAYOUT);
        LayoutView v = valid_layout(r);
        if (e.blocks >= 0) CHECK(v.blocks == e.blocks);
        Json j = report_json(r);
        CHECK(j.get("layout.blocks_valid") == "true");
    }
    // The square: its four corners are the nodes, its four sides the arcs, one per block side.
    cb_result* r = decompose_example(ctx, "square.cbg", CB_STAGE_LAYOUT);
    LayoutView v = layout_view(r);
    CHECK(v.nodes == 4);
    CHECK(v.arcs == 4);
    CHECK(v.count_arcs(CB_ARC_BOUNDARY) == 4);
    CHECK(v.separatrices == 0);
    REQUIRE(v.blocks == 1);
    for (int32_t s = 0; s < 4; ++s) CHECK(v.block[0].side[s].size() == 1);
    CHECK(v.block[0].area == doctest::Approx(1).epsilon(1e-12));
}

TEST_CASE("capi: the report's layout agrees with the accessors") {
    Context ctx;
    for (const char* name : {"disk.cbg", "square_hole.cbg", "naca0012.cbg"}) {
        CAPTURE(std::string(name));
        cb_result* r = decompose_example(ctx, name, CB_STAGE_LAYOUT);
        LayoutView v = layout_view(r);
        Json j = report_json(r);
        for (const char* key : {"layout{}", "layout.separatrices", "layout.blocks", "layout.t_junctions",
                                "layout.spirals_cut", "layout.blocks_valid", "layout.nodes", "layout.arcs",
                                "layout.withdrawn", "layout.narrow_snaps", "layout.unpinched", "layout.merged_arcs",
                                "layout.repair_merges", "layout.moved_corners", "layout.snaps_dropped", "layout.trace_step",
                                "layout.min_corner_angle_deg", "timings_ms.layout", "field{}",
                                "triangulation{}"})
            CHECK_MESSAGE(j.has(key), key << " missing in " << j.text());
        for (const char* key : {"divisions{}", "mesh{}", "timings_ms.divisions"})
            CHECK_MESSAGE(!j.has(key), key << " present in " << j.text());
        CHECK(j.get("status") == "ok");
        CHECK(j.get("layout.blocks") == std::to_string(v.blocks));
        CHECK(j.get("layout.nodes") == std::to_string(v.nodes));
        CHECK(j.get("layout.arcs") == std::to_string(v.arcs));
        CHECK(j.get("layout.t_junctions") == std::to_string(v.t_junctions));
        // The report's separatrices leave out the withdrawn traces, which are no arc.
        int withdrawn = std::atoi(j.get("layout.withdrawn").c_str());
        CHECK(withdrawn >= 0);
        CHECK(j.get("layout.separatrices") == std::to_string(v.separatrices - withdrawn));
        CHECK(std::atoi(j.get("layout.spirals_cut").c_str()) >= 0);
        CHECK(std::atoi(j.get("layout.merged_arcs").c_str()) >= 0);
        double angle = std::strtod(j.get("layout.min_corner_angle_deg").c_str(), nullptr);
        CHECK((angle > 0 && angle <= 180));
        CHECK(std::strtod(j.get("timings_ms.layout").c_str(), nullptr) >= 0);
        // A separatrix of the layout is an interior arc or joined into one with another.
        std::set<int32_t> interior_refs;
        for (const ArcView& a : v.arc)
            if (a.kind == CB_ARC_INTERIOR) interior_refs.insert(a.ref);
        CHECK(int32_t(interior_refs.size()) <= v.separatrices - withdrawn);
    }
}

TEST_CASE("capi: the SVG of the layout: a polygon per block, arcs by kind, nodes by kind") {
    Context ctx;
    for (const char* name : {"disk.cbg", "square_hole.cbg", "naca0012.cbg", "feature.cbg"}) {
        CAPTURE(std::string(name));
        cb_result* r = decompose_example(ctx, name, CB_STAGE_LAYOUT);
        LayoutView v = layout_view(r);
        std::string svg = text_of(cb_result_svg, r);
        check_svg_frame(svg, "crossblock layout");
        CHECK(count_of(svg, "<polygon ") == std::size_t(v.blocks));
        // Each block its own colour.
        std::set<std::string> fills;
        for (std::size_t at = svg.find("<polygon fill=\""); at != std::string::npos;
             at = svg.find("<polygon fill=\"", at + 1))
            fills.insert(svg.substr(at + 15, 7));
        CHECK(fills.size() == std::size_t(v.blocks));
        // A subpath per arc: interior dark and thin, loops and features black.
        CHECK(count_of(path_with_stroke(svg, "#404040"), "M") == std::size_t(v.count_arcs(CB_ARC_INTERIOR)));
        CHECK(count_of(path_with_stroke(svg, "#000000"), "M") ==
              std::size_t(v.count_arcs(CB_ARC_BOUNDARY) + v.count_arcs(CB_ARC_FEATURE)));
        int32_t minus = 0, plus = 0;
        for (int32_t i = 0; i < v.nodes; ++i) {
            if (v.node_kind[std::size_t(i)] != CB_NODE_SINGULARITY) continue;
            int32_t k = 0;
            REQUIRE(cb_result_singularity(r, v.node_ref[std::size_t(i)], &k, nullptr, nullptr, nullptr, nullptr) == CB_OK);
            minus += k == -1;
            plus += k == 1;
        }
        CHECK(count_of(svg, "fill=\"#1f77b4\" stroke=\"white\"") == std::size_t(minus));
        CHECK(count_of(svg, "fill=\"#d62728\" stroke=\"white\"") == std::size_t(plus));
        CHECK(count_of(svg, "<rect x=") == std::size_t(v.count_nodes(CB_NODE_CORNER)));
        CHECK(count_of(svg, "fill=\"white\" stroke=\"#1a1a1a\"") ==
              std::size_t(v.count_nodes(CB_NODE_LANDING) + v.count_nodes(CB_NODE_T_JUNCTION)));
    }
}

TEST_CASE("capi: VTK at the layout stage: a poly-line per arc, a vertex per node, their kinds and refs") {
    Context ctx;
    for (const char* name : {"square.cbg", "disk.cbg", "square_hole.cbg", "feature.cbg"}) {
        CAPTURE(std::string(name));
        cb_result* r = decompose_example(ctx, name, CB_STAGE_LAYOUT);
        LayoutView v = layout_view(r);
        std::string vtk = text_of(cb_result_vtk, r);
        CHECK(starts_with(vtk, "# vtk DataFile Version 3.0\ncrossblock layout of "));
        std::istringstream in(vtk);
        std::string line, word;
        std::getline(in, line);
        std::getline(in, line);
        std::getline(in, line);
        CHECK(line == "ASCII");
        std::getline(in, line);
        CHECK(line == "DATASET UNSTRUCTURED_GRID");
        std::size_t points = 0;
        for (const ArcView& a : v.arc) points += a.xy.size() / 2;
        in >> word;
        CHECK(word == "POINTS");
        std::size_t n = 0;
        in >> n >> word;
        CHECK(n == points);  // every node is on an arc: no point of its own
        CHECK(word == "double");
        std::vector<double> xyz(3 * n);
        for (double& c : xyz) in >> c;
        REQUIRE(in.good());
        std::size_t cells = 0, size = 0;
        in >> word >> cells >> size;
        CHECK(word == "CELLS");
        REQUIRE(cells == std::size_t(v.arcs + v.nodes));
        CHECK(size == points + std::size_t(v.arcs) + 2 * std::size_t(v.nodes));
        bool arcs_ok = true, nodes_ok = true;
        for (const ArcView& a : v.arc) {
            std::size_t count = 0;
            in >> count;
            arcs_ok = arcs_ok && count == a.xy.size() / 2;
            for (std::size_t k = 0; k < count; ++k) {
                std::size_t p = n;
                in >> p;
                arcs_ok = arcs_ok && p < n && k < a.xy.size() / 2 && xyz[3 * p] == a.xy[2 * k] &&
                          xyz[3 * p + 1] == a.xy[2 * k + 1] && xyz[3 * p + 2] == 0;
            }
        }
        for (int32_t i = 0; i < v.nodes; ++i) {
            std::size_t count = 0, p = n;
            in >> count >> p;
            nodes_ok = nodes_ok && count == 1 && p < n && xyz[3 * p] == v.node_at[3 * std::size_t(i)] &&
                       xyz[3 * p + 1] == v.node_at[3 * std::size_t(i) + 1];
        }
        CHECK(arcs_ok);
        CHECK(nodes_ok);
        in >> word >> n;
        CHECK(word == "CELL_TYPES");
        CHECK(n == cells);
        bool types_ok = true;
        for (std::size_t i = 0; i < cells; ++i) {
            int type = 0;
            in >> type;
            types_ok = types_ok && type == (i < std::size_t(v.arcs) ? 4 : 1);
        }
        CHECK(types_ok);
        in >> word >> n;
        CHECK(word == "CELL_DATA");
        CHECK(n == cells);
        for (const char* array : {"arc_kind", "arc_ref", "node_kind"}) {
            CAPTURE(std::string(array));
            std::getline(in, line);
            if (line.empty()) std::getline(in, line);
            CHECK(line == "SCALARS " + std::string(array) + " int 1");
            std::getline(in, line);
            CHECK(line == "LOOKUP_TABLE default");
            bool values_ok = true;
            for (std::size_t i = 0; i < cells; ++i) {
                int value = -7;
                in >> value;
                bool arc = i < std::size_t(v.arcs);
                int expected = std::string(array) == "arc_kind" ? (arc ? v.arc[i].kind : -1)
                               : std::string(array) == "arc_ref" ? (arc ? v.arc[i].ref : -1)
                                                                 : (arc ? -1 : v.node_kind[i - std::size_t(v.arcs)]);
                values_ok = values_ok && value == expected;
            }
            CHECK(values_ok);
        }
        CHECK_FALSE(in.fail());
        in >> word;
        CHECK(in.eof());  // nothing after node_kind
    }
}


TEST_CASE("capi: the layout is deterministic, in one context or two") {
    Context one, two;
    LayoutView a = layout_view(decompose_example(one, "naca0012.cbg", CB_STAGE_LAYOUT));
    LayoutView b = layout_view(decompose_example(one, "naca0012.cbg", CB_STAGE_LAYOUT));
    LayoutView c = layout_view(decompose_example(two, "naca0012.cbg", CB_STAGE_LAYOUT));
    for (const LayoutView* other : {&b, &c}) {
        CHECK(a.node_kind == other->node_kind);
        CHECK(a.node_ref == other->node_ref);
        REQUIRE(a.node_at.size() == other->node_at.size());
        CHECK(std::memcmp(a.node_at.data(), other->node_at.data(), a.node_at.size() * sizeof(double)) == 0);
        REQUIRE(a.arcs == other->arcs);
        for (int32_t i = 0; i < a.arcs; ++i) {
            const ArcView& x = a.arc[std::size_t(i)];
            const ArcView& y = other->arc[std::size_t(i)];
            CHECK((x.kind == y.kind && x.ref == y.ref && x.from == y.from && x.to == y.to));
            REQUIRE(x.xy.size() == y.xy.size());
            CHECK(std::memcmp(x.xy.data(), y.xy.data(), x.xy.size() * sizeof(double)) == 0);
        }
        REQUIRE(a.blocks == other->blocks);
        for (int32_t i = 0; i < a.blocks; ++i) {
            const BlockView& x = a.block[std::size_t(i)];
            const BlockView& y = other->block[std::size_t(i)];
            CHECK(std::memcmp(x.corners, y.corners, sizeof x.corners) == 0);
            CHECK(std::memcmp(&x.area, &y.area, sizeof x.area) == 0);
            for (int32_t s = 0; s < 4; ++s) CHECK(x.side[s] == y.side[s]);
        }
    }
}

// ==========================================================================================
// The divisions stage (CB_STAGE_DIVISIONS): a division number per arc (segment), read through the API.

namespace {

// What the divisions accessors show.
struct DivisionsView {
    int32_t status = -1, transition_blocks = -1, zero_segments = -1;
    double objective = -1, bound = -1;
    int64_t nodes = -1;
    std::vector<double> target;                // per arc
    std::vector<int32_t> rounded, n;           // per arc
    std::vector<std::array<int32_t, 4>> sides;  // per block: n summed over each side
    std::vector<int32_t> transition;           // per block: 1 or 0
};

DivisionsView divisions_view(const cb_result* r, const LayoutView& layout) {
    DivisionsView d;
    REQUIRE(cb_result_divisions_summary(r, &d.status, &d.objective, &d.bound, &d.nodes, &d.transition_blocks,
                                        &d.zero_segments) == CB_OK);
    for (int32_t i = 0; i < layout.arcs; ++i) {
        double target = -1;
        int32_t rounded = -1, n = -1;
        REQUIRE(cb_result_segment_divisions(r, i, &target, &rounded, &n) == CB_OK);
        d.target.push_back(target);
        d.rounded.push_back(rounded);
        d.n.push_back(n);
    }
    for (int32_t b = 0; b < layout.blocks; ++b) {
        std::array<int32_t, 4> sides = {-1, -1, -1, -1};
        int32_t transition = -1;
        REQUIRE(cb_result_block_divisions(r, b, sides.data(), &transition) == CB_OK);
        d.sides.push_back(sides);
        d.transition.push_back(transition);
    }
    return d;
}

// The objective of the paper's §7 recomputed from the accessors.
double recomputed_objective(const DivisionsView& d) {
    double sum = 0;
    for (std::size_t i = 0; i < d.n.size(); ++i) sum += cbtest::ref_cost(d.target[i], d.n[i]);
    return sum;
}

// Everything valid divisions must satisfy, as seen from the API: the first problems found.
std::vector<std::string> divisions_problems(const LayoutView& v, const DivisionsView& d) {
    std::vector<std::string> p;
    auto bad = [&](const std::string& what) {
        if (p.size() < 8) p.push_back(what);
    };
    if (d.status != CB_DIVISIONS_OPTIMAL && d.status != CB_DIVISIONS_FEASIBLE)
        bad("status " + std::to_string(d.status) + " is no CB_DIVISIONS_*");
    if (d.nodes < 0) bad("nodes " + std::to_string(d.nodes));
    for (int32_t i = 0; i < v.arcs; ++i) {
        std::string at = "arc " + std::to_string(i) + ": ";
        double t = d.target[std::size_t(i)];
        int32_t n = d.n[std::size_t(i)];
        if (!(std::isfinite(t) && t > 0)) bad(at + "target " + std::to_string(t));
        if (d.rounded[std::size_t(i)] != std::lround(t)) bad(at + "rounded is not the target rounded");
        if (n < 0) bad(at + "n " + std::to_string(n));
        // A loop or feature arc may collapse only below half a division, and not between two
        // corners (the input's own segment).
        const ArcView& a = v.arc[std::size_t(i)];
        if ((a.kind == CB_ARC_BOUNDARY || a.kind == CB_ARC_FEATURE) && n < 1 &&
            (t >= 0.5 || (v.node_kind[std::size_t(a.from)] == CB_NODE_CORNER && v.node_kind[std::size_t(a.to)] == CB_NODE_CORNER)))
            bad(at + "a loop or feature arc of target " + std::to_string(t) + " with n " + std::to_string(n));
    }
    // Every loop and feature keeps a division: no boundary is lost.
    std::map<std::pair<int32_t, int32_t>, int64_t> per_curve;
    for (int32_t i = 0; i < v.arcs; ++i) {
        const ArcView& a = v.arc[std::size_t(i)];
        if (a.kind == CB_ARC_BOUNDARY || a.kind == CB_ARC_FEATURE) per_curve[{a.kind, a.ref}] += d.n[std::size_t(i)];
    }
    for (const auto& [curve, n] : per_curve)
        if (n < 1) bad((curve.first == CB_ARC_BOUNDARY ? "loop " : "feature ") + std::to_string(curve.second) + " without a division");
    int32_t transitions = 0, zeros = 0;
    for (int32_t b = 0; b < v.blocks; ++b) {
        std::string at = "block " + std::to_string(b) + ": ";
        const std::array<int32_t, 4>& s = d.sides[std::size_t(b)];
        // n_sides is the sum over the arcs of block_side.
        for (int32_t side = 0; side < 4; ++side) {
            int32_t sum = 0;
            for (int32_t e : v.block[std::size_t(b)].side[side]) sum += d.n[std::size_t(e >> 1)];
            if (sum != s[std::size_t(side)])
                bad(at + "side " + std::to_string(side) + " sums to " + std::to_string(sum) + ", n_sides says " +
                    std::to_string(s[std::size_t(side)]));
        }
        std::string sides = std::to_string(s[0]) + " " + std::to_string(s[1]) + " " + std::to_string(s[2]) + " " +
                            std::to_string(s[3]);
        int32_t transition = d.transition[std::size_t(b)];
        if (transition == 1) {
            ++transitions;
            if (std::abs(s[0] - s[2]) != 1 || std::abs(s[1] - s[3]) != 1 || *std::min_element(s.begin(), s.end()) < 2)
                bad(at + "a transition block with sides " + sides);
        } else if (transition == 0) {
            if (s[0] != s[2] || s[1] != s[3]) bad(at + "a grid block with sides " + sides);
        } else {
            bad(at + "transition " + std::to_string(transition));
        }
        // A collapsed block becomes a line, never a point.
        if (std::max(s[0], s[2]) < 1 && std::max(s[1], s[3]) < 1) bad(at + "no division either way: " + sides);
    }
    for (int32_t n : d.n) zeros += n == 0;
    if (transitions != d.transition_blocks)
        bad(std::to_string(transitions) + " blocks flagged transition, the summary says " +
            std::to_string(d.transition_blocks));
    if (zeros != d.zero_segments)
        bad(std::to_string(zeros) + " arcs with n = 0, the summary says " + std::to_string(d.zero_segments));
    double objective = recomputed_objective(d), slack = 1e-9 * std::max(1.0, objective);
    if (std::fabs(objective - d.objective) > slack)
        bad("objective " + std::to_string(d.objective) + ", recomputed " + std::to_string(objective));
    if (d.bound > d.objective + slack)
        bad("bound " + std::to_string(d.bound) + " above the objective " + std::to_string(d.objective));
    if (d.status == CB_DIVISIONS_OPTIMAL && d.objective - d.bound > slack)
        bad("optimal, but a gap of " + std::to_string(d.objective - d.bound));
    return p;
}

// The divisions' view; each problem divisions_problems finds fails the test.
DivisionsView valid_divisions(const cb_result* r, const LayoutView& v) {
    DivisionsView d = divisions_view(r, v);
    std::vector<std::string> problems = divisions_problems(v, d);
    CHECK_MESSAGE(problems.empty(), joined(problems));
    return d;
}

// The "(target, n)" label the SVG writes for an arc.
std::string division_label(double target, int32_t n) {
    char label[64];
    std::snprintf(label, sizeof label, "(%.1f, %d)", target, int(n));
    return label;
}

}  // namespace

TEST_CASE("capi: divisions accessors before the divisions stage are CB_ERR_USAGE and leave the outs alone") {
    Context ctx;
    for (int32_t until : {CB_STAGE_GEOMETRY, CB_STAGE_TRIANGULATE, CB_STAGE_FIELD, CB_STAGE_LAYOUT}) {
        CAPTURE(until);
        cb_result* r = decompose_example(ctx, "square.cbg", until);
        int32_t a = -5, b = -5, c = -5, sides[4] = {-5, -5, -5, -5};
        double x = -5, y = -5;
        int64_t nodes = -5;
        CHECK(cb_result_divisions_summary(r, &a, &x, &y, &nodes, &b, &c) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx),
                       "cb_result_divisions_summary: the result has no divisions before the divisions stage"));
        CHECK(cb_result_segment_divisions(r, 0, &x, &a, &b) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), "cb_result_segment_divisions: the result has no divisions"));
        CHECK(cb_result_block_divisions(r, 0, sides, &a) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), "cb_result_block_divisions: the result has no divisions"));
        CHECK((a == -5 && b == -5 && c == -5 && x == -5 && y == -5 && nodes == -5));
        CHECK((sides[0] == -5 && sides[1] == -5 && sides[2] == -5 && sides[3] == -5));
        check_report_lacks(r, "divisions");
        CHECK(cb_context_reset(ctx) == CB_OK);
    }
    int32_t i32 = 0, four[4];
    double dbl = 0;
    int64_t i64 = 0;
    CHECK(cb_result_divisions_summary(nullptr, &i32, &dbl, &dbl, &i64, &i32, &i32) == CB_ERR_USAGE);
    CHECK(cb_result_segment_divisions(nullptr, 0, &dbl, &i32, &i32) == CB_ERR_USAGE);
    CHECK(cb_result_block_divisions(nullptr, 0, four, &i32) == CB_ERR_USAGE);
}

TEST_CASE("capi: divisions accessors: indices out of range, NULL outs, the message cleared") {
    Context ctx;
    cb_result* r = decompose_example(ctx, "disk.cbg", CB_STAGE_DIVISIONS);
    CHECK(stage_of(r) == CB_STAGE_DIVISIONS);
    int32_t arcs = 0, blocks = 0;
    REQUIRE(cb_result_layout_counts(r, nullptr, &arcs, &blocks, nullptr, nullptr) == CB_OK);
    REQUIRE((arcs > 0 && blocks > 0));
    const int32_t big = std::numeric_limits<int32_t>::max(), small = std::numeric_limits<int32_t>::min();
    for (int32_t bad : {-1, arcs, arcs + 1, big, small}) {
        CAPTURE(bad);
        double target = 77;
        int32_t rounded = 77, n = 77;
        CHECK(cb_result_segment_divisions(r, bad, &target, &rounded, &n) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), out_of_range("cb_result_segment_divisions", bad, arcs, "arcs")));
        CHECK((target == 77 && rounded == 77 && n == 77));
    }
    for (int32_t bad : {-1, blocks, big, small}) {
        CAPTURE(bad);
        int32_t sides[4] = {77, 77, 77, 77}, transition = 77;
        CHECK(cb_result_block_divisions(r, bad, sides, &transition) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), out_of_range("cb_result_block_divisions", bad, blocks, "blocks")));
        CHECK((sides[0] == 77 && sides[3] == 77 && transition == 77));
    }
    // Every out may be NULL; a success clears the last message.
    CHECK(cb_result_divisions_summary(r, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr) == CB_OK);
    CHECK(errmsg(ctx).empty());
    CHECK(cb_result_segment_divisions(r, arcs - 1, nullptr, nullptr, nullptr) == CB_OK);
    CHECK(cb_result_block_divisions(r, blocks - 1, nullptr, nullptr) == CB_OK);
    CHECK(errmsg(ctx).empty());
    // The layout's accessors go on working at the later stage.
    CHECK(cb_result_block_side(r, blocks - 1, 3, nullptr, nullptr) == CB_OK);
}

TEST_CASE("capi: the examples' divisions: every block a grid or a transition, n >= 1 on loops and features") {
    Context ctx;
    for (const char* name : kExamples) {
        CAPTURE(std::string(name));
        cb_result* r = decompose_example(ctx, name, CB_STAGE_DIVISIONS);
        // The layout under the divisions is still a valid one.
        valid_divisions(r, valid_layout(r));
        CHECK(cb_context_reset(ctx) == CB_OK);
    }
}

TEST_CASE("capi: a rectangle's divisions are its rounded targets, optimal, with no transition or collapse") {
    // One block whose opposite sides have equal targets (a uniform size): rounding each side
    // alone already meets the grid template, so nothing can beat it.
    struct Rectangle {
        double width, height, size;
    };
    Context ctx;
    for (const Rectangle& rect : {Rectangle{1, 1, 0.05}, Rectangle{2.3, 1, 0.1}, Rectangle{1, 3.7, 0.25},
                                  Rectangle{4.1, 0.6, 0.2}}) {
        CAPTURE(rect.width);
        CAPTURE(rect.height);
        char text[160];
        std::snprintf(text, sizeof text, "crossblock 1\nsize %.17g\nrect 0 0 %.17g %.17g\n", rect.size, rect.width,
                      rect.height);
        cb_geometry* g = parse_ok(ctx, text, "rectangle.cbg");
        cb_options o = options_until(CB_STAGE_DIVISIONS);
        cb_result* r = nullptr;
        REQUIRE_MESSAGE(cb_decompose(ctx, g, &o, &r) == CB_OK, errmsg(ctx));
        LayoutView v = layout_view(r);
        REQUIRE(v.blocks == 1);
        DivisionsView d = valid_divisions(r, v);
        CHECK(d.status == CB_DIVISIONS_OPTIMAL);
        CHECK(d.transition_blocks == 0);
        CHECK(d.zero_segments == 0);
        for (int32_t i = 0; i < v.arcs; ++i) {
            CAPTURE(i);
            CHECK(d.n[std::size_t(i)] == d.rounded[std::size_t(i)]);
        }
        // Each side's target is its length over the size (the metric is uniform).
        const double length[4] = {rect.width, rect.height, rect.width, rect.height};
        for (int32_t s = 0; s < 4; ++s) {
            double target = 0;
            for (int32_t e : v.block[0].side[s]) target += d.target[std::size_t(e >> 1)];
            CHECK(target == doctest::Approx(length[s] / rect.size).epsilon(1e-9));
        }
        CHECK(cb_context_reset(ctx) == CB_OK);
    }
}

TEST_CASE("capi: the report's divisions agree with the accessors") {
    Context ctx;
    for (const char* name : {"disk.cbg", "square_hole.cbg", "naca0012.cbg", "feature.cbg"}) {
        CAPTURE(std::string(name));
        cb_result* r = decompose_example(ctx, name, CB_STAGE_DIVISIONS);
        LayoutView v = layout_view(r);
        DivisionsView d = divisions_view(r, v);
        Json j = report_json(r);
        for (const char* key : {"divisions{}", "divisions.segments", "divisions.status", "divisions.objective",
                                "divisions.max_relative_deviation", "divisions.bound", "divisions.gap",
                                "divisions.nodes", "divisions.pivots", "divisions.components",
                                "divisions.zero_segments", "divisions.transition_blocks[]", "timings_ms.divisions",
                                "layout{}", "layout.blocks", "field{}", "triangulation{}", "timings_ms.layout"})
            CHECK_MESSAGE(j.has(key), key << " missing in " << j.text());
        CHECK_FALSE(j.has("mesh{}"));
        CHECK(j.get("status") == "ok");
        CHECK(j.get("divisions.segments") == std::to_string(v.arcs));
        CHECK(j.get("divisions.status") == (d.status == CB_DIVISIONS_OPTIMAL ? "optimal" : "feasible"));
        // Shortest round-trip numbers: the report's values are the accessors' to the bit.
        CHECK(std::strtod(j.get("divisions.objective").c_str(), nullptr) == d.objective);
        CHECK(std::strtod(j.get("divisions.bound").c_str(), nullptr) == d.bound);
        CHECK(std::strtod(j.get("divisions.gap").c_str(), nullptr) == d.objective - d.bound);
        CHECK(j.get("divisions.nodes") == std::to_string(d.nodes));
        CHECK(j.get("divisions.zero_segments") == std::to_string(d.zero_segments));
        CHECK(std::atoll(j.get("divisions.pivots").c_str()) >= 0);
        CHECK(std::atoi(j.get("divisions.components").c_str()) >= 1);
        double deviation = 0;
        for (std::size_t i = 0; i < d.n.size(); ++i)
            deviation = std::max(deviation, std::fabs(d.n[i] - d.target[i]) / std::max(d.target[i], 1.0));
        CHECK(std::strtod(j.get("divisions.max_relative_deviation").c_str(), nullptr) ==
              doctest::Approx(deviation).epsilon(1e-12));
        // transition_blocks: the indices of the blocks flagged transition, ascending.
        std::vector<std::string> listed, flagged;
        for (int32_t k = 0; j.has("divisions.transition_blocks[" + std::to_string(k) + "]"); ++k)
            listed.push_back(j.get("divisions.transition_blocks[" + std::to_string(k) + "]"));
        for (int32_t b = 0; b < v.blocks; ++b)
            if (d.transition[std::size_t(b)]) flagged.push_back(std::to_string(b));
        CHECK(listed == flagged);
        CHECK(std::strtod(j.get("timings_ms.divisions").c_str(), nullptr) >= 0);
        CHECK(cb_context_reset(ctx) == CB_OK);
    }
}

namespace {

// The SVG at the divisions stage against the accessors: the layout's picture, a label per arc
// in arc order, the arcs by kind with the collapsed ones dashed, each transition block outlined.
void check_divisions_svg(cb_result* r, const LayoutView& v, const DivisionsView& d) {
    std::string svg = text_of(cb_result_svg, r);
    check_svg_frame(svg, "<title>crossblock divisions: ");
    CHECK(count_of(svg, "<polygon fill=\"#") == std::size_t(v.blocks));
    // The labels, in arc order, as the paper's Fig. 22 writes them.
    CHECK(count_of(svg, "<text ") == std::size_t(v.arcs));
    std::size_t at = 0;
    int32_t labelled = 0;
    for (int32_t i = 0; i < v.arcs; ++i, ++labelled) {
        std::string label = division_label(d.target[std::size_t(i)], d.n[std::size_t(i)]);
        at = svg.find(">" + label + "<title>arc " + std::to_string(i) + ":", at);
        if (at == std::string::npos) break;
    }
    CHECK(labelled == v.arcs);
    // Interior arcs with divisions solid, loops and features with divisions black, every arc
    // without a division dashed, whatever it lies on.
    std::size_t interior_divided = 0, input_divided = 0;
    for (int32_t i = 0; i < v.arcs; ++i) {
        if (d.n[std::size_t(i)] == 0) continue;
        (v.arc[std::size_t(i)].kind == CB_ARC_INTERIOR ? interior_divided : input_divided) += 1;
    }
    CHECK(count_of(path_with_stroke(svg, "#404040"), "M") == interior_divided);
    CHECK(count_of(path_with_stroke(svg, "#000000"), "M") == input_divided);
    std::size_t dashed = svg.find("stroke-dasharray=");
    if (d.zero_segments == 0) {
        CHECK(dashed == std::string::npos);
    } else {
        std::size_t path = dashed == std::string::npos ? dashed : svg.find(" d=\"", dashed);
        REQUIRE(path != std::string::npos);
        CHECK(count_of(svg.substr(path + 4, svg.find('"', path + 4) - path - 4), "M") == std::size_t(d.zero_segments));
    }
    // Each transition block outlined once, and titled.
    CHECK(count_of(svg, "<polygon points=\"") == std::size_t(d.transition_blocks));
    CHECK(contains(svg, "transition-hatch") == (d.transition_blocks > 0));
    for (int32_t b = 0; b < v.blocks; ++b)
        if (d.transition[std::size_t(b)]) CHECK(contains(svg, "<title>transition block " + std::to_string(b) + "</title>"));
}

}  // namespace

TEST_CASE("capi: the SVG of the divisions: a (target, n) label per arc, zero arcs dashed, transitions outlined") {
    Context ctx;
    for (const char* name : {"square.cbg", "disk.cbg", "square_hole.cbg", "naca0012.cbg", "feature.cbg"}) {
        CAPTURE(std::string(name));
        cb_result* r = decompose_example(ctx, name, CB_STAGE_DIVISIONS);
        LayoutView v = layout_view(r);
        check_divisions_svg(r, v, divisions_view(r, v));
        CHECK(cb_context_reset(ctx) == CB_OK);
    }
}

TEST_CASE("capi: VTK at the divisions stage: the layout's cells with divisions and target per arc") {
    Context ctx;
    for (const char* name : {"square.cbg", "disk.cbg", "feature.cbg"}) {
        CAPTURE(std::string(name));
        cb_result* r = decompose_example(ctx, name, CB_STAGE_DIVISIONS);
        LayoutView v = layout_view(r);
        DivisionsView d = divisions_view(r, v);
        std::string vtk = text_of(cb_result_vtk, r);
        CHECK(starts_with(vtk, "# vtk DataFile Version 3.0\ncrossblock layout of "));
        std::size_t cells = std::size_t(v.arcs + v.nodes);
        CHECK(contains(vtk, "\nCELL_TYPES " + std::to_string(cells) + "\n"));
        for (const char* array : {"arc_kind", "arc_ref", "node_kind"})
            CHECK(contains(vtk, "\nSCALARS " + std::string(array) + " int 1\n"));
        // The two new arrays come last, a value per cell: the arc's, then -1 on each node.
        std::size_t at = vtk.find("\nSCALARS divisions int 1\nLOOKUP_TABLE default\n");
        REQUIRE(at != std::string::npos);
        std::istringstream in(vtk.substr(at));
        std::string line;
        std::getline(in, line);
        std::getline(in, line);
        std::getline(in, line);
        bool divisions_ok = true;
        for (std::size_t i = 0; i < cells; ++i) {
            int value = -7;
            in >> value;
            divisions_ok = divisions_ok && value == (i < std::size_t(v.arcs) ? d.n[i] : -1);
        }
        CHECK(divisions_ok);
        std::getline(in, line);
        std::getline(in, line);
        CHECK(line == "SCALARS target double 1");
        std::getline(in, line);
        CHECK(line == "LOOKUP_TABLE default");
        bool targets_ok = true;
        for (std::size_t i = 0; i < cells; ++i) {
            std::string word;
            in >> word;
            double value = std::strtod(word.c_str(), nullptr);
            targets_ok = targets_ok && value == (i < std::size_t(v.arcs) ? d.target[i] : -1.0);
        }
        CHECK(targets_ok);
        CHECK_FALSE(in.fail());
        std::string word;
        in >> word;
        CHECK(in.eof());  // nothing after target
        CHECK(cb_context_reset(ctx) == CB_OK);
    }
}

TEST_CASE("capi: max_division_nodes and max_division_seconds reach the search; what it gives stays valid") {
    Context ctx;
    bool long_search = false, node_limit_showed = false;
    for (const char* name : {"lshape.cbg", "square_hole.cbg", "naca0012.cbg", "feature.cbg"}) {
        CAPTURE(std::string(name));
        cb_geometry* g = parse_example(ctx, name);
        cb_options o = options_until(CB_STAGE_DIVISIONS);
        cb_result* full = nullptr;
        REQUIRE(cb_decompose(ctx, g, &o, &full) == CB_OK);
        DivisionsView best = divisions_view(full, layout_view(full));
        long_search = long_search || best.nodes > 100;
        struct Limit {
            int64_t nodes;
            double seconds;
        };
        for (const Limit& limit : {Limit{1, 0}, Limit{200000, 1e-9}}) {
            CAPTURE(limit.nodes);
            CAPTURE(limit.seconds);
            o.max_division_nodes = limit.nodes;
            o.max_division_seconds = limit.seconds;
            cb_result* r = reinterpret_cast<cb_result*>(&o);
            cb_status s = cb_decompose(ctx, g, &o, &r);
            // A limit reached before any solution is a stage error that says so, never a fake.
            bool limit_showed = s != CB_OK;
            if (s != CB_OK) {
                CHECK(s == CB_ERR_STAGE);
                CHECK(r == nullptr);
                CHECK(contains(errmsg(ctx), "before the search limit"));
            } else {
                DivisionsView d = valid_divisions(r, layout_view(r));
                // Stopped early it is never better than the full search's optimum, and an
                // optimum it proves is that one.
                if (best.status == CB_DIVISIONS_OPTIMAL) {
                    CHECK(d.objective >= best.objective - 1e-9 * std::max(1.0, best.objective));
                    if (d.status == CB_DIVISIONS_OPTIMAL)
                        CHECK(d.objective == doctest::Approx(best.objective).epsilon(1e-9));
                }
                limit_showed = d.status == CB_DIVISIONS_FEASIBLE || d.nodes < best.nodes;
            }
            // A nanosecond is over before the first node: a search that needed nodes shows it.
            if (limit.seconds > 0 && best.nodes >= 10) CHECK(limit_showed);
            if (limit.nodes == 1) node_limit_showed = node_limit_showed || limit_showed;
        }
        CHECK(cb_context_reset(ctx) == CB_OK);
    }
    // Some search took over a hundred nodes; one node cannot have done it all.
    if (long_search) CHECK(node_limit_showed);
}

TEST_CASE("capi: the divisions are deterministic, in one context or two") {
    Context one, two;
    cb_result* ra = decompose_example(one, "naca0012.cbg", CB_STAGE_DIVISIONS);
    cb_result* rb = decompose_example(one, "naca0012.cbg", CB_STAGE_DIVISIONS);
    cb_result* rc = decompose_example(two, "naca0012.cbg", CB_STAGE_DIVISIONS);
    LayoutView la = layout_view(ra);
    DivisionsView a = divisions_view(ra, la);
    for (cb_result* other_result : {rb, rc}) {
        DivisionsView other = divisions_view(other_result, layout_view(other_result));
        CHECK(a.n == other.n);
        CHECK(a.transition == other.transition);
        CHECK(a.status == other.status);
        REQUIRE(a.target.size() == other.target.size());
        CHECK(std::memcmp(a.target.data(), other.target.data(), a.target.size() * sizeof(double)) == 0);
        CHECK(std::memcmp(&a.objective, &other.objective, sizeof a.objective) == 0);
    }
}

TEST_CASE("capi: random domains give a valid layout and divisions, or CB_ERR_STAGE with a message, nothing else") {
    // The layout algorithm does not yet succeed on every domain (docs/layout.md): what the API
    // promises is that a result is a valid layout with valid divisions, and a failure a stage
    // error, never a fake.
    constexpr int32_t kDomains = 100;
    Context ctx;
    cbtest::Rng rng(20240611);
    int32_t ok = 0, layouts_only = 0, stage_failed = 0, transitions = 0, collapsed = 0;
    std::string first_failure;
    // A decomposition whose result pointer must be set: a result, or NULL on failure.
    auto decompose = [&](cb_geometry* g, int32_t until, cb_result** r) {
        cb_options o = options_until(until);
        *r = reinterpret_cast<cb_result*>(&o);
        return cb_decompose(ctx, g, &o, r);
    };
    auto check_stage_error = [&](cb_status s, const cb_result* r) {
        CHECK_MESSAGE(s == CB_ERR_STAGE, "status " << s << ": " << errmsg(ctx));
        CHECK(r == nullptr);
        CHECK_FALSE(errmsg(ctx).empty());
        if (first_failure.empty()) first_failure = errmsg(ctx);
    };
    for (int32_t i = 0; i < kDomains; ++i) {
        std::string text = cbtest::render_cbg(cbtest::random_pipeline_domain(rng));
        CAPTURE(i);
        CAPTURE(text);
        cb_geometry* g = parse_ok(ctx, text, "random.cbg");
        cb_result* r = nullptr;
        cb_status s = decompose(g, CB_STAGE_DIVISIONS, &r);
        if (s == CB_OK) {
            ++ok;
            LayoutView v = valid_layout(r);
            DivisionsView d = valid_divisions(r, v);
            transitions += d.transition_blocks > 0;
            collapsed += d.zero_segments > 0;
            // The examples collapse nothing: the pictures of these domains show what they do.
            if (d.transition_blocks > 0 || d.zero_segments > 0) check_divisions_svg(r, v, d);
        } else {
            check_stage_error(s, r);
            stage_failed += s == CB_ERR_STAGE;
            // A failure of the divisions stage must not hide an invalid layout under it.
            s = decompose(g, CB_STAGE_LAYOUT, &r);
            if (s == CB_OK) {
                ++layouts_only;
                valid_layout(r);
            } else {
                check_stage_error(s, r);
            }
        }
        CHECK(cb_context_reset(ctx) == CB_OK);
    }
    MESSAGE(kDomains << " random domains until divisions: " << ok << " valid (" << transitions
                     << " with transition blocks, " << collapsed << " with collapsed arcs), " << stage_failed
                     << " CB_ERR_STAGE (" << layouts_only << " of them with a valid layout)"
                     << (first_failure.empty() ? "" : "; first: " + first_failure));
}

// ==========================================================================================
// The mesh stage (CB_STAGE_MESH): the block-structured quad mesh, read through the API.

namespace {

struct GridView {
    int32_t block = -1, patch = -1, ni = 0, nj = 0;
    std::vector<int32_t> vertices;  // (ni + 1) * (nj + 1), point (i, j) at j * (ni + 1) + i
    std::vector<double> xy;         // twice as many
    int32_t at(int32_t i, int32_t j) const { return vertices[std::size_t(j * (ni + 1) + i)]; }
};

// What the mesh accessors show.
struct MeshView {
    int32_t vertices = 0, quads = 0, grids = 0, irregular = -1;
    double min_sj = -1, mean_sj = -1;
    std::vector<double> xy;                 // vertices x 2
    std::vector<int32_t> quad, quad_block;  // quads x 4, quads
    std::vector<GridView> grid;
};

MeshView mesh_view(const cb_result* r) {
    MeshView m;
    REQUIRE(cb_result_mesh_summary(r, &m.vertices, &m.quads, &m.grids, &m.irregular, &m.min_sj, &m.mean_sj) == CB_OK);
    const double* xy = nullptr;
    const int32_t* quads = nullptr;
    const int32_t* blocks = nullptr;
    int32_t nv = -1, nq = -1;
    REQUIRE(cb_result_quad_mesh(r, &xy, &nv, &quads, &blocks, &nq) == CB_OK);
    REQUIRE(nv == m.vertices);
    REQUIRE(nq == m.quads);
    REQUIRE(nv > 0);
    REQUIRE(nq > 0);
    REQUIRE((xy && quads && blocks));
    m.xy.assign(xy, xy + 2 * std::size_t(nv));
    m.quad.assign(quads, quads + 4 * std::size_t(nq));
    m.quad_block.assign(blocks, blocks + nq);
    for (int32_t i = 0; i < m.grids; ++i) {
        GridView g;
        const int32_t* vertices = nullptr;
        const double* points = nullptr;
        REQUIRE(cb_result_grid(r, i, &g.block, &g.patch, &g.ni, &g.nj, &vertices, &points) == CB_OK);
        REQUIRE(g.ni >= 1);
        REQUIRE(g.nj >= 1);
        REQUIRE((vertices && points));
        const std::size_t n = std::size_t(g.ni + 1) * std::size_t(g.nj + 1);
        g.vertices.assign(vertices, vertices + n);
        g.xy.assign(points, points + 2 * n);
        m.grid.push_back(std::move(g));
    }
    return m;
}

// A quad's scaled Jacobian as the header defines it: the least over its corners of the cross
// product of the corner's two edges over the product of their lengths.
double quad_scaled_jacobian(const MeshView& m, int32_t q) {
    double least = 2;
    for (int32_t k = 0; k < 4; ++k) {
        const int32_t c = m.quad[std::size_t(4 * q + k)], next = m.quad[std::size_t(4 * q + (k + 1) % 4)],
                      prev = m.quad[std::size_t(4 * q + (k + 3) % 4)];
        const double ax = m.xy[2 * std::size_t(next)] - m.xy[2 * std::size_t(c)],
                     ay = m.xy[2 * std::size_t(next) + 1] - m.xy[2 * std::size_t(c) + 1];
        const double bx = m.xy[2 * std::size_t(prev)] - m.xy[2 * std::size_t(c)],
                     by = m.xy[2 * std::size_t(prev) + 1] - m.xy[2 * std::size_t(c) + 1];
        least = std::min(least, (ax * by - ay * bx) / (std::hypot(ax, ay) * std::hypot(bx, by)));
    }
    return least;
}

// A quad as a key: its vertices rotated to start at the least, the orientation kept.
std::array<int32_t, 4> quad_key(const int32_t* v) {
    int32_t s = 0;
    for (int32_t k = 1; k < 4; ++k)
        if (v[k] < v[s]) s = k;
    return {v[s], v[(s + 1) % 4], v[(s + 2) % 4], v[(s + 3) % 4]};
}

// Whether p lies on a feature polyline (within tol).
bool on_feature(const cb_geometry* g, int32_t features, double px, double py, double tol) {
    for (int32_t f = 0; f < features; ++f) {
        const double* xy = nullptr;
        int32_t n = 0;
        if (cb_geometry_feature(g, f, &xy, &n) != CB_OK) continue;
        for (int32_t k = 0; k + 1 < n; ++k) {
            const double ax = xy[2 * k], ay = xy[2 * k + 1], ux = xy[2 * k + 2] - ax, uy = xy[2 * k + 3] - ay;
            const double ll = ux * ux + uy * uy;
            double t = ll > 0 ? ((px - ax) * ux + (py - ay) * uy) / ll : 0;
            t = std::max(0.0, std::min(1.0, t));
            if (std::hypot(ax + t * ux - px, ay + t * uy - py) <= tol) return true;
        }
    }
    return false;
}

// Everything a valid quad mesh must satisfy, as seen from the API: the first problems found.
std::vector<std::string> mesh_problems(const cb_result* r, const LayoutView& v, const DivisionsView& d,
                                       const MeshView& m) {
    std::vector<std::string> p;
    auto problem = [&](const std::string& what) {
        if (p.size() < 8) p.push_back(what);
    };
    // The quads: vertices and block in range, counter-clockwise with positive area.
    double sj_least = 2, sj_sum = 0;
    for (int32_t q = 0; q < m.quads; ++q) {
        bool in_range = m.quad_block[std::size_t(q)] >= 0 && m.quad_block[std::size_t(q)] < v.blocks;
        for (int32_t k = 0; k < 4; ++k)
            in_range = in_range && m.quad[std::size_t(4 * q + k)] >= 0 && m.quad[std::size_t(4 * q + k)] < m.vertices;
        if (!in_range) {
            problem("quad " + std::to_string(q) + ": a vertex or its block out of range");
            return p;
        }
        double area = 0;
        for (int32_t k = 0; k < 4; ++k) {
            const std::size_t a = std::size_t(m.quad[std::size_t(4 * q + k)]);
            const std::size_t b = std::size_t(m.quad[std::size_t(4 * q + (k + 1) % 4)]);
            area += m.xy[2 * a] * m.xy[2 * b + 1] - m.xy[2 * b] * m.xy[2 * a + 1];
        }
        if (!(area > 0)) problem("quad " + std::to_string(q) + ": signed area " + std::to_string(area / 2));
        const double sj = quad_scaled_jacobian(m, q);
        sj_least = std::min(sj_least, sj);
        sj_sum += sj;
    }
    if (!(m.min_sj > 0)) problem("min scaled Jacobian " + std::to_string(m.min_sj));
    if (std::fabs(sj_least - m.min_sj) > 1e-9 || std::fabs(sj_sum / m.quads - m.mean_sj) > 1e-9)
        problem("scaled Jacobian: the summary says min " + std::to_string(m.min_sj) + ", mean " +
                std::to_string(m.mean_sj) + "; the quads " + std::to_string(sj_least) + ", " +
                std::to_string(sj_sum / m.quads));

    // The grids: their points mesh vertices at the quad mesh's coordinates, point (i, j) at
    // j * (ni + 1) + i, each cell a quad of the grid's block, each quad the cell of one grid.
    std::map<std::array<int32_t, 4>, int32_t> quad_of;
    for (int32_t q = 0; q < m.quads; ++q) quad_of.emplace(quad_key(&m.quad[std::size_t(4 * q)]), q);
    if (int32_t(quad_of.size()) != m.quads) problem("two quads of the same vertices");
    std::vector<int32_t> cells(std::size_t(m.quads), 0);
    int64_t cell_count = 0;
    for (int32_t i = 0; i < m.grids; ++i) {
        const GridView& g = m.grid[std::size_t(i)];
        const std::string name = "grid " + std::to_string(i);
        if (g.block < 0 || g.block >= v.blocks) {
            problem(name + ": block " + std::to_string(g.block) + " out of range");
            continue;
        }
        const std::array<int32_t, 4>& sides = d.sides[std::size_t(g.block)];
        if (d.transition[std::size_t(g.block)] ? g.patch < 0 || g.patch > 5
                                               : g.patch != 0 || g.ni != sides[0] || g.nj != sides[1])
            problem(name + ": patch " + std::to_string(g.patch) + ", " + std::to_string(g.ni) + " x " +
                    std::to_string(g.nj) + " in a block of sides " + std::to_string(sides[0]) + ", " +
                    std::to_string(sides[1]));
        bool points_ok = true;
        for (std::size_t k = 0; k < g.vertices.size() && points_ok; ++k) {
            const int32_t u = g.vertices[k];
            points_ok = u >= 0 && u < m.vertices && g.xy[2 * k] == m.xy[2 * std::size_t(u)] &&
                        g.xy[2 * k + 1] == m.xy[2 * std::size_t(u) + 1];
        }
        if (!points_ok) {
            problem(name + ": a point that is not a mesh vertex at its coordinates");
            continue;
        }
        for (int32_t b = 0; b < g.nj; ++b)
            for (int32_t a = 0; a < g.ni; ++a) {
                const int32_t c[4] = {g.at(a, b), g.at(a + 1, b), g.at(a + 1, b + 1), g.at(a, b + 1)};
                auto it = quad_of.find(quad_key(c));
                ++cell_count;
                if (it == quad_of.end() || m.quad_block[std::size_t(it->second)] != g.block)
                    problem(name + ": cell (" + std::to_string(a) + ", " + std::to_string(b) + ") is no quad of its block");
                else
                    ++cells[std::size_t(it->second)];
            }
    }
    if (cell_count != m.quads)
        problem("the grids have " + std::to_string(cell_count) + " cells, the mesh " + std::to_string(m.quads) + " quads");
    if (std::count(cells.begin(), cells.end(), 1) != m.quads) problem("a quad that is not the cell of exactly one grid");

    // The grid blocks' corners: the four corner points of a block's grid are its corner nodes'
    // vertices. A node's vertex is one for all the blocks round it (nodes joined by an arc of
    // no division share it). Where nothing collapsed, distinct nodes have distinct vertices,
    // and a node on a loop or feature (a corner, a landing) is fixed: its vertex is exactly
    // where the node is. (Interior nodes move with the smoothing.)
    std::vector<int32_t> group(std::size_t(v.nodes));
    for (int32_t k = 0; k < v.nodes; ++k) group[std::size_t(k)] = k;
    auto find = [&](int32_t x) {
        while (group[std::size_t(x)] != x) x = group[std::size_t(x)] = group[std::size_t(group[std::size_t(x)])];
        return x;
    };
    for (int32_t e = 0; e < v.arcs; ++e)
        if (d.n[std::size_t(e)] == 0) group[std::size_t(find(v.arc[std::size_t(e)].from))] = find(v.arc[std::size_t(e)].to);
    std::map<int32_t, int32_t> vertex_of_group, group_of_vertex;
    for (int32_t i = 0; i < m.grids; ++i) {
        const GridView& g = m.grid[std::size_t(i)];
        if (g.block < 0 || g.block >= v.blocks || g.patch != 0 || d.transition[std::size_t(g.block)]) continue;
        const int32_t corner_vertex[4] = {g.at(0, 0), g.at(g.ni, 0), g.at(g.ni, g.nj), g.at(0, g.nj)};
        for (int32_t c = 0; c < 4; ++c) {
            const int32_t node = v.block[std::size_t(g.block)].corners[c], u = corner_vertex[c];
            const std::string name = "grid " + std::to_string(i) + " corner " + std::to_string(c) + " (node " +
                                     std::to_string(node) + ")";
            auto at = vertex_of_group.emplace(find(node), u).first;
            if (at->second != u) problem(name + ": vertex " + std::to_string(u) + ", another block's " + std::to_string(at->second));
            if (d.zero_segments != 0) continue;
            auto back = group_of_vertex.emplace(u, node).first;
            if (back->second != node) problem(name + ": vertex " + std::to_string(u) + " is node " + std::to_string(back->second) + "'s too");
            const int32_t kind = v.node_kind[std::size_t(node)];
            // A corner stays; a landing slides along its loop (quad/mesh_stage.cpp).
            if (kind == CB_NODE_CORNER &&
                (m.xy[2 * std::size_t(u)] != v.node_at[3 * std::size_t(node)] ||
                 m.xy[2 * std::size_t(u) + 1] != v.node_at[3 * std::size_t(node) + 1]))
                problem(name + ": a fixed node's vertex is not where the node is");
        }
    }

    // Irregular vertices: interior (on no edge of one quad, on no feature) of valence other than
    // 4 and not 0.
    std::map<std::pair<int32_t, int32_t>, int32_t> edge_uses;
    std::vector<int32_t> valence(std::size_t(m.vertices), 0);
    for (int32_t q = 0; q < m.quads; ++q)
        for (int32_t k = 0; k < 4; ++k) {
            const int32_t a = m.quad[std::size_t(4 * q + k)], b = m.quad[std::size_t(4 * q + (k + 1) % 4)];
            ++edge_uses[{std::min(a, b), std::max(a, b)}];
            ++valence[std::size_t(a)];
        }
    std::vector<uint8_t> boundary(std::size_t(m.vertices), 0);
    for (const auto& e : edge_uses)
        if (e.second == 1) boundary[std::size_t(e.first.first)] = boundary[std::size_t(e.first.second)] = 1;
    double extent = 0;
    for (double c : m.xy) extent = std::max(extent, std::fabs(c));
    const cb_geometry* geometry = nullptr;
    int32_t features = 0;
    if (cb_result_geometry(r, &geometry) != CB_OK || cb_geometry_counts(geometry, nullptr, &features, nullptr, nullptr) != CB_OK)
        problem("the result's geometry");
    int32_t irregular = 0;
    for (int32_t u = 0; u < m.vertices; ++u) {
        const int32_t n = valence[std::size_t(u)];
        if (boundary[std::size_t(u)] || n == 0 || n == 4) continue;
        if (!on_feature(geometry, features, m.xy[2 * std::size_t(u)], m.xy[2 * std::size_t(u) + 1], 1e-10 * std::max(1.0, extent)))
            ++irregular;
    }
    if (irregular != m.irregular)
        problem("irregular vertices: the summary says " + std::to_string(m.irregular) + ", the quads " + std::to_string(irregular));
    return p;
}

// The report's "mesh" object agrees with the summary, and the mesh stage is timed.
void check_mesh_report(cb_result* r, const MeshView& m) {
    Json j = report_json(r);
    CHECK(j.has("mesh{}"));
    for (const char* key : {"mesh.quads", "mesh.vertices", "mesh.irregular_vertices", "mesh.min_scaled_jacobian",
                            "mesh.mean_scaled_jacobian", "mesh.inverted", "timings_ms.mesh"})
        CHECK_MESSAGE(j.has(key), key << " missing in " << j.text());
    CHECK(j.get("mesh.quads") == std::to_string(m.quads));
    CHECK(j.get("mesh.vertices") == std::to_string(m.vertices));
    CHECK(j.get("mesh.irregular_vertices") == std::to_string(m.irregular));
    CHECK(j.get("mesh.inverted") == "0");  // an inverted quad is never output
    const double least = std::strtod(j.get("mesh.min_scaled_jacobian").c_str(), nullptr);
    const double mean = std::strtod(j.get("mesh.mean_scaled_jacobian").c_str(), nullptr);
    CHECK(std::fabs(least - m.min_sj) <= 1e-12 * std::max(1.0, std::fabs(m.min_sj)));
    CHECK(std::fabs(mean - m.mean_sj) <= 1e-12 * std::max(1.0, std::fabs(m.mean_sj)));
    CHECK(std::strtod(j.get("timings_ms.mesh").c_str(), nullptr) >= 0);
}

MeshView valid_mesh(cb_result* r, const LayoutView& v, const DivisionsView& d) {
    MeshView m = mesh_view(r);
    std::vector<std::string> problems = mesh_problems(r, v, d, m);
    CHECK_MESSAGE(problems.empty(), joined(problems));
    check_mesh_report(r, m);
    return m;
}

}  // namespace

TEST_CASE("capi: mesh accessors before the mesh stage are CB_ERR_USAGE and leave the outs alone") {
    Context ctx;
    for (int32_t until : {CB_STAGE_GEOMETRY, CB_STAGE_FIELD, CB_STAGE_DIVISIONS}) {
        CAPTURE(until);
        cb_geometry* g = parse_ok(ctx, kSquare);
        cb_options o = options_until(until);
        cb_result* r = nullptr;
        REQUIRE(cb_decompose(ctx, g, &o, &r) == CB_OK);
        int32_t i32 = 99, block = 99;
        double d = 99;
        const double* xy = nullptr;
        const int32_t* vertices = nullptr;
        CHECK(cb_result_mesh_summary(r, &i32, &i32, &i32, &i32, &d, &d) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), "cb_result_mesh_summary"));
        CHECK(contains(errmsg(ctx), "mesh stage"));
        CHECK(cb_result_quad_mesh(r, &xy, &i32, &vertices, nullptr, &i32) == CB_ERR_USAGE);
        CHECK(cb_result_grid(r, 0, &block, &i32, &i32, &i32, &vertices, &xy) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), "cb_result_grid"));
        CHECK((i32 == 99 && block == 99 && d == 99 && xy == nullptr && vertices == nullptr));
        const char* text = "untouched";
        size_t length = 99;
        CHECK(cb_result_plot3d(r, &text, &length) == CB_ERR_USAGE);
        CHECK(text == nullptr);
        text = "untouched";
        CHECK(cb_result_connectivity(r, &text, &length) == CB_ERR_USAGE);
        CHECK(text == nullptr);
        check_report_lacks(r, "mesh");
    }
}

TEST_CASE("capi: mesh accessors: grids out of range, NULL outs, the message cleared") {
    Context ctx;
    cb_result* r = decompose_example(ctx, "disk.cbg", CB_STAGE_MESH);
    int32_t grids = -1, block = 99, patch = 99, ni = 99, nj = 99;
    REQUIRE(cb_result_mesh_summary(r, nullptr, nullptr, &grids, nullptr, nullptr, nullptr) == CB_OK);
    REQUIRE(grids > 0);
    for (int32_t i : {-1, grids, std::numeric_limits<int32_t>::max(), std::numeric_limits<int32_t>::min()}) {
        CAPTURE(i);
        const int32_t* vertices = nullptr;
        CHECK(cb_result_grid(r, i, &block, &patch, &ni, &nj, &vertices, nullptr) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), "out of range"));
        CHECK((block == 99 && patch == 99 && ni == 99 && nj == 99 && vertices == nullptr));
    }
    CHECK(cb_result_mesh_summary(r, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr) == CB_OK);
    CHECK(errmsg(ctx).empty());
    CHECK(cb_result_quad_mesh(r, nullptr, nullptr, nullptr, nullptr, nullptr) == CB_OK);
    CHECK(cb_result_grid(r, grids - 1, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr) == CB_OK);
    CHECK(cb_result_plot3d(r, nullptr, nullptr) == CB_ERR_USAGE);
    CHECK(cb_result_connectivity(r, nullptr, nullptr) == CB_ERR_USAGE);
    const char* text = nullptr;
    CHECK(cb_result_plot3d(r, &text, nullptr) == CB_OK);  // the length may be NULL
    CHECK(text != nullptr);
}

TEST_CASE("capi: the examples' meshes: quads counter-clockwise, grids covering them once, the report agreeing") {
    for (const char* name : kExamples) {
        CAPTURE(std::string(name));
        Context ctx;
        cb_result* r = decompose_example(ctx, name, CB_STAGE_MESH);
        LayoutView v = valid_layout(r);
        DivisionsView d = valid_divisions(r, v);
        MeshView m = valid_mesh(r, v, d);
        CHECK(m.min_sj >= 0.3);  // the issue's target, met by every example

        // PLOT3D: the grid count, then each grid's point counts, then the coordinates, x then y.
        std::istringstream plot3d(text_of(cb_result_plot3d, r));
        int32_t count = -1;
        plot3d >> count;
        CHECK(count == m.grids);
        bool dims_ok = true;
        for (const GridView& g : m.grid) {
            int32_t a = -1, b = -1;
            plot3d >> a >> b;
            dims_ok = dims_ok && a == g.ni + 1 && b == g.nj + 1;
        }
        CHECK(dims_ok);
        if (!m.grid.empty()) {
            double x = 0, y = 0;
            plot3d >> x;
            for (int32_t k = 1; k <= (m.grid[0].ni + 1) * (m.grid[0].nj + 1); ++k) plot3d >> y;
            CHECK(x == m.grid[0].xy[0]);  // the shortest text that reads back, exactly
            CHECK(y == m.grid[0].xy[1]);
        }
        // The connectivity: its title, then the grid count.
        std::string connectivity = text_of(cb_result_connectivity, r);
        CHECK(starts_with(connectivity, "# crossblock block connectivity "));
        std::size_t line = connectivity.find('\n');
        CHECK(line != std::string::npos);
        if (line != std::string::npos) CHECK(std::atol(connectivity.c_str() + line + 1) == m.grids);
        // MSH, VTK and SVG are the quad mesh's from this stage on.
        CHECK(starts_with(text_of(cb_result_msh, r), "$MeshFormat\n4.1"));
        std::string vtk = text_of(cb_result_vtk, r);
        CHECK(contains(vtk, "CELLS " + std::to_string(m.quads) + " " + std::to_string(5 * m.quads)));
        CHECK(starts_with(text_of(cb_result_svg, r), "<svg"));
    }
}

TEST_CASE("capi: random domains mesh through the API: valid quads and grids, or CB_ERR_STAGE with a message") {
    // A mesh that cannot keep the contract (design §10) is refused, CB_ERR_STAGE, never a
    // result; tests/test_mesh_contract.cpp and tests/test_quad_mesh.cpp count those by class.
    // About 6 s; today 29 of the 200 are refused (one in the layout, 28 in the mesh stage).
    constexpr int32_t kDomains = 200;
    Context ctx;
    cbtest::Rng rng(20240611);
    int32_t ok = 0, stage_failed = 0, transitions = 0, collapsed = 0;
    int64_t quads = 0;
    double least = 1;
    std::string failures;
    for (int32_t i = 0; i < kDomains; ++i) {
        std::string text = cbtest::render_cbg(cbtest::random_pipeline_domain(rng));
        CAPTURE(i);
        CAPTURE(text);
        cb_geometry* g = parse_ok(ctx, text, "random.cbg");
        cb_options o = options_until(CB_STAGE_MESH);
        cb_result* r = reinterpret_cast<cb_result*>(&o);  // must become a result or NULL
        cb_status s = cb_decompose(ctx, g, &o, &r);
        if (s == CB_OK) {
            ++ok;
            REQUIRE(r != nullptr);
            LayoutView v = valid_layout(r);
            DivisionsView d = valid_divisions(r, v);
            MeshView m = valid_mesh(r, v, d);
            transitions += d.transition_blocks > 0;
            collapsed += d.zero_segments > 0;
            quads += m.quads;
            least = std::min(least, m.min_sj);
        } else {
            CHECK_MESSAGE(s == CB_ERR_STAGE, "status " << s << ": " << errmsg(ctx));
            CHECK(r == nullptr);
            CHECK_FALSE(errmsg(ctx).empty());
            ++stage_failed;
            failures += "domain " + std::to_string(i) + ": " + errmsg(ctx) + "\n";
        }
        CHECK(cb_context_reset(ctx) == CB_OK);
    }
    MESSAGE(kDomains << " random domains until the mesh: " << ok << " meshed (" << quads << " quads, min scaled Jacobian "
                     << least << "; " << transitions << " with transition blocks, " << collapsed
                     << " with collapsed arcs), " << stage_failed << " CB_ERR_STAGE\n"
                     << failures);
    // The mesh contract (design §10) refuses some meshes of this family; tests/test_quad_mesh.cpp
    // counts and bounds those. The files need enough meshes that pass: 80%.
    CHECK(stage_failed * 100 <= kDomains * 20);
}

// ==========================================================================================
// The mesh contract's figures (cb_result_mesh_figures, design §10), recomputed from the quads.

namespace {

struct MeshFiguresView {
    double min_edge = -1, min_vertex = -1, area_ratio = -1, edge_ratio = -1, p05 = -1, p50 = -1, p95 = -1,
           share = -1;
};

MeshFiguresView mesh_figures_view(const cb_result* r) {
    MeshFiguresView f;
    REQUIRE(cb_result_mesh_figures(r, &f.min_edge, &f.min_vertex, &f.area_ratio, &f.edge_ratio, &f.p05, &f.p50, &f.p95,
                                   &f.share) == CB_OK);
    return f;
}

// The figures of a mesh under a uniform size h, from its quads alone: an edge's metric length
// is its length / h, and a quad's area over h * h against a neighbour's is plain area against
// plain area.
struct RecomputedFigures {
    std::vector<double> lengths;               // every edge once, ascending
    std::vector<std::array<int32_t, 2>> short_edges;  // those below 1/20
    double area_ratio = 1, edge_ratio = 1;
    std::vector<std::array<int32_t, 2>> close_pairs;  // vertices joined by no edge, closer than 1/20
};

RecomputedFigures recompute_figures(const MeshView& m, double h) {
    RecomputedFigures out;
    auto length = [&](int32_t a, int32_t b) {
        return std::hypot(m.xy[2 * std::size_t(b)] - m.xy[2 * std::size_t(a)],
                          m.xy[2 * std::size_t(b) + 1] - m.xy[2 * std::size_t(a) + 1]) / h;
    };
    std::map<std::pair<int32_t, int32_t>, std::vector<int32_t>> quads_of_edge;
    std::vector<double> area(std::size_t(m.quads), 0);
    for (int32_t q = 0; q < m.quads; ++q) {
        double shortest = HUGE_VAL, longest = 0, twice = 0;
        const std::size_t o = std::size_t(m.quad[std::size_t(4 * q)]);  // the shoelace about the first corner
        for (int32_t k = 0; k < 4; ++k) {
            const int32_t a = m.quad[std::size_t(4 * q + k)], b = m.quad[std::size_t(4 * q + (k + 1) % 4)];
            const double l = length(a, b);
            shortest = std::min(shortest, l);
            longest = std::max(longest, l);
            twice += (m.xy[2 * std::size_t(a)] - m.xy[2 * o]) * (m.xy[2 * std::size_t(b) + 1] - m.xy[2 * o + 1]) -
                     (m.xy[2 * std::size_t(b)] - m.xy[2 * o]) * (m.xy[2 * std::size_t(a) + 1] - m.xy[2 * o + 1]);
            quads_of_edge[{std::min(a, b), std::max(a, b)}].push_back(q);
        }
        out.edge_ratio = std::max(out.edge_ratio, longest / shortest);
        area[std::size_t(q)] = 0.5 * twice;
    }
    for (const auto& e : quads_of_edge) {
        const double l = length(e.first.first, e.first.second);
        out.lengths.push_back(l);
        if (l < 0.05) out.short_edges.push_back({e.first.first, e.first.second});
        if (e.second.size() == 2) {
            const double a = area[std::size_t(e.second[0])], b = area[std::size_t(e.second[1])];
            out.area_ratio = std::max(out.area_ratio, std::max(a / b, b / a));
        }
    }
    std::sort(out.lengths.begin(), out.lengths.end());
    // Pairs closer than h / 20: a sweep along x.
    std::vector<int32_t> by_x(std::size_t(m.vertices));
    for (int32_t v = 0; v < m.vertices; ++v) by_x[std::size_t(v)] = v;
    std::sort(by_x.begin(), by_x.end(), [&](int32_t a, int32_t b) { return m.xy[2 * std::size_t(a)] < m.xy[2 * std::size_t(b)]; });
    for (std::size_t i = 0; i < by_x.size(); ++i)
        for (std::size_t j = i + 1; j < by_x.size(); ++j) {
            const int32_t u = by_x[i], v = by_x[j];
            if (m.xy[2 * std::size_t(v)] - m.xy[2 * std::size_t(u)] >= 0.05 * h) break;
            if (length(u, v) < 0.05 && !quads_of_edge.count({std::min(u, v), std::max(u, v)}))
                out.close_pairs.push_back({u, v});
        }
    return out;
}

// Whether p lies on a loop or feature of the geometry (within tol).
bool on_input(const cb_geometry* g, double px, double py, double tol) {
    int32_t loops = 0, features = 0;
    if (cb_geometry_counts(g, &loops, &features, nullptr, nullptr) != CB_OK) return false;
    for (int32_t l = 0; l < loops; ++l) {
        const double* xy = nullptr;
        int32_t n = 0;
        if (cb_geometry_loop(g, l, &xy, &n) != CB_OK) continue;
        for (int32_t k = 0; k < n; ++k) {
            const int32_t next = (k + 1) % n;
            const double ax = xy[2 * k], ay = xy[2 * k + 1], ux = xy[2 * next] - ax, uy = xy[2 * next + 1] - ay;
            const double ll = ux * ux + uy * uy;
            double t = ll > 0 ? ((px - ax) * ux + (py - ay) * uy) / ll : 0;
            t = std::max(0.0, std::min(1.0, t));
            if (std::hypot(ax + t * ux - px, ay + t * uy - py) <= tol) return true;
        }
    }
    return on_feature(g, features, px, py, tol);
}

bool near_relative(double a, double b, double tolerance) {
    return std::fabs(a - b) <= tolerance * std::max({1.0, std::fabs(a), std::fabs(b)});
}

}  // namespace

TEST_CASE("capi: the examples' mesh figures: as recomputed from the quads, as in the report, NULL outs, usage") {
    for (const char* name : kExamples) {
        CAPTURE(std::string(name));
        Context ctx;
        cb_result* r = decompose_example(ctx, name, CB_STAGE_MESH);
        const MeshView m = mesh_view(r);
        const MeshFiguresView f = mesh_figures_view(r);
        CAPTURE(f.min_edge);
        CAPTURE(f.min_vertex);
        CAPTURE(f.area_ratio);
        CAPTURE(f.edge_ratio);
        CAPTURE(f.p05);
        CAPTURE(f.p50);
        CAPTURE(f.p95);
        CAPTURE(f.share);

        // The contract's limits, and what every figure is by definition.
        CHECK(f.min_edge >= 0.05);
        CHECK(std::isfinite(f.min_edge));
        CHECK((f.min_vertex == HUGE_VAL || (std::isfinite(f.min_vertex) && f.min_vertex >= 0.05)));
        CHECK((f.area_ratio >= 1 && f.area_ratio <= 10));
        CHECK((std::isfinite(f.edge_ratio) && f.edge_ratio >= 1));
        CHECK((f.min_edge <= f.p05 && f.p05 <= f.p50 && f.p50 <= f.p95));
        CHECK((f.share >= 0 && f.share <= 1));

        // The report has the same numbers (written in the shortest form that reads back).
        Json j = report_json(r);
        auto reported = [&](const char* key) {
            const std::string path = std::string("mesh.") + key;
            REQUIRE_MESSAGE(j.has(path), path << " missing in " << j.text());
            return j.get(path);
        };
        CHECK(std::strtod(reported("min_edge_metric_length").c_str(), nullptr) == f.min_edge);
        if (f.min_vertex == HUGE_VAL)
            CHECK(reported("min_vertex_metric_distance") == "null");
        else
            CHECK(std::strtod(reported("min_vertex_metric_distance").c_str(), nullptr) == f.min_vertex);
        CHECK(std::strtod(reported("max_neighbour_area_ratio").c_str(), nullptr) == f.area_ratio);
        CHECK(std::strtod(reported("max_edge_ratio").c_str(), nullptr) == f.edge_ratio);
        CHECK(std::strtod(reported("edge_metric_length_p05").c_str(), nullptr) == f.p05);
        CHECK(std::strtod(reported("edge_metric_length_p50").c_str(), nullptr) == f.p50);
        CHECK(std::strtod(reported("edge_metric_length_p95").c_str(), nullptr) == f.p95);
        CHECK(std::strtod(reported("edge_share_near_target").c_str(), nullptr) == f.share);

        // Each out alone, the others NULL, gives the same number; all NULL is fine too.
        double one = -1;
        CHECK(cb_result_mesh_figures(r, &one, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr) == CB_OK);
        CHECK(one == f.min_edge);
        CHECK(cb_result_mesh_figures(r, nullptr, &one, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr) == CB_OK);
        CHECK(one == f.min_vertex);
        CHECK(cb_result_mesh_figures(r, nullptr, nullptr, &one, nullptr, nullptr, nullptr, nullptr, nullptr) == CB_OK);
        CHECK(one == f.area_ratio);
        CHECK(cb_result_mesh_figures(r, nullptr, nullptr, nullptr, &one, nullptr, nullptr, nullptr, nullptr) == CB_OK);
        CHECK(one == f.edge_ratio);
        CHECK(cb_result_mesh_figures(r, nullptr, nullptr, nullptr, nullptr, &one, nullptr, nullptr, nullptr) == CB_OK);
        CHECK(one == f.p05);
        CHECK(cb_result_mesh_figures(r, nullptr, nullptr, nullptr, nullptr, nullptr, &one, nullptr, nullptr) == CB_OK);
        CHECK(one == f.p50);
        CHECK(cb_result_mesh_figures(r, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, &one, nullptr) == CB_OK);
        CHECK(one == f.p95);
        CHECK(cb_result_mesh_figures(r, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, &one) == CB_OK);
        CHECK(one == f.share);
        CHECK(cb_result_grid(r, -1, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr) == CB_ERR_USAGE);
        CHECK_FALSE(errmsg(ctx).empty());
        CHECK(cb_result_mesh_figures(r, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr) == CB_OK);
        CHECK(errmsg(ctx).empty());  // the message cleared

        // Recomputed from the quads where the size is uniform (every example but feature.cbg,
        // whose metric samples grade it).
        const cb_geometry* geometry = nullptr;
        int32_t samples = -1;
        double h = 0;
        REQUIRE(cb_result_geometry(r, &geometry) == CB_OK);
        REQUIRE(cb_geometry_counts(geometry, nullptr, nullptr, nullptr, &samples) == CB_OK);
        REQUIRE(cb_geometry_measures(geometry, nullptr, &h) == CB_OK);
        REQUIRE(h > 0);
        CHECK(std::strtod(j.get("geometry.target_size").c_str(), nullptr) == h);
        if (samples != 0) continue;
        const RecomputedFigures want = recompute_figures(m, h);
        const std::vector<double>& lengths = want.lengths;
        REQUIRE(!lengths.empty());
        const std::size_t n = lengths.size();
        double extent = 0;
        for (double c : m.xy) extent = std::max(extent, std::fabs(c));
        const double tol = 1e-9 * std::max(1.0, extent);
        // The shortest edge: the recomputed one where that keeps the limit; where it does not,
        // the edge is the input's (both its ends on the input) and the figure leaves it out.
        if (lengths.front() >= 0.05)
            CHECK(near_relative(f.min_edge, lengths.front(), 1e-12));
        else
            CHECK(f.min_edge >= lengths.front());
        for (const auto& e : want.short_edges) {
            CAPTURE(e[0]);
            CAPTURE(e[1]);
            CHECK(on_input(geometry, m.xy[2 * std::size_t(e[0])], m.xy[2 * std::size_t(e[0]) + 1], tol));
            CHECK(on_input(geometry, m.xy[2 * std::size_t(e[1])], m.xy[2 * std::size_t(e[1]) + 1], tol));
        }
        // Two vertices joined by no edge are within reach only closer than 1/20 (the reach is
        // h / 20 in the plane): the contract refuses that unless the input makes it, and then
        // the figure leaves it out. So a uniform mesh has none to report.
        CHECK(f.min_vertex == HUGE_VAL);
        for (const auto& pair : want.close_pairs) {
            CAPTURE(pair[0]);
            CAPTURE(pair[1]);
            CHECK(on_input(geometry, m.xy[2 * std::size_t(pair[0])], m.xy[2 * std::size_t(pair[0]) + 1], tol));
            CHECK(on_input(geometry, m.xy[2 * std::size_t(pair[1])], m.xy[2 * std::size_t(pair[1]) + 1], tol));
        }
        CHECK(near_relative(f.area_ratio, want.area_ratio, 1e-9));
        CHECK(near_relative(f.edge_ratio, want.edge_ratio, 1e-12));
        // Percentiles by nearest rank: between the sorted lengths either side of p (n - 1); the
        // median between the two middle ones.
        auto between = [&](double value, double p) {
            const double rank = p * double(n - 1);
            const double lo = lengths[std::size_t(std::floor(rank))], hi = lengths[std::size_t(std::ceil(rank))];
            return value >= lo * (1 - 1e-12) && value <= hi * (1 + 1e-12);
        };
        CHECK(between(f.p05, 0.05));
        CHECK(between(f.p50, 0.5));
        CHECK(between(f.p95, 0.95));
        const double lo = std::sqrt(0.5), hi = std::sqrt(2.0);
        const auto near = std::count_if(lengths.begin(), lengths.end(), [&](double l) { return l >= lo && l <= hi; });
        CHECK(std::fabs(f.share - double(near) / double(n)) <= 0.5 / double(n));
    }

    // Before the mesh stage: CB_ERR_USAGE naming the call, the outs left alone; a NULL result.
    Context ctx;
    for (int32_t until : {CB_STAGE_GEOMETRY, CB_STAGE_FIELD, CB_STAGE_DIVISIONS}) {
        CAPTURE(until);
        cb_result* r = decompose_example(ctx, "square.cbg", until);
        double d[8] = {99, 99, 99, 99, 99, 99, 99, 99};
        CHECK(cb_result_mesh_figures(r, &d[0], &d[1], &d[2], &d[3], &d[4], &d[5], &d[6], &d[7]) == CB_ERR_USAGE);
        CHECK(contains(errmsg(ctx), "cb_result_mesh_figures"));
        CHECK(contains(errmsg(ctx), "mesh stage"));
        CHECK(std::count(d, d + 8, 99.0) == 8);
        CHECK(cb_result_mesh_figures(r, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr) ==
              CB_ERR_USAGE);
    }
    double d = 99;
    CHECK(cb_result_mesh_figures(nullptr, &d, &d, &d, &d, &d, &d, &d, &d) == CB_ERR_USAGE);
    CHECK(d == 99);
}
