// libFuzzer target for the whole pipeline (geometry to quad mesh) on small valid domains decoded from the fuzz bytes, through the public C API only.
//
// The bytes are not text: a structured decoder turns them into a valid domain (an outer loop
// that is a star-shaped, orthogonal, rectangular, circular or wedge-shaped polygon; 0 to 3
// holes, circles, rectangles or star polygons, placed where they fit with a clearance that
// may be a thin gap; 0 to 2 features, inside, from a loop vertex inward, a chord between two
// loop vertices, or from a point of another feature; a target size giving about 15 to 2000
// triangles), rendered as format v1 text (design §6) and parsed, then decomposed with
// until = CB_STAGE_MESH in a fixed buffer
// (cb_context_create_fixed): 64 MiB, or for one input in eight 32 KiB to 4 MiB so that the
// CB_ERR_NOMEM paths run. The division search is limited to kDivisionNodes nodes (one input
// in sixteen: 1 to 1000). Some inputs also vary the options (field smoothing, minimum angle,
// mesh smoothing sweeps) and the domain's scale and offset.
//
// A finding prints what broke and the domain as .cbg text, then aborts, so that libFuzzer
// records the input:
//   - the decoded domain refused by cb_geometry_parse (the decoder promises valid domains);
//   - cb_decompose returning anything but CB_OK, CB_ERR_STAGE or CB_ERR_NOMEM, or a failure
//     without a message, CB_ERR_NOMEM without a failed request, a context that is not empty
//     after cb_context_reset, a progress report out of range;
//   - on CB_OK, a mesh that breaks the mesh contract (fuzz/mesh_contract_check.hpp, checked
//     independently of the library through the C API);
//   - on CB_ERR_STAGE, a message naming a point far outside the domain (it promises one
//     inside a block).
// With FUZZ_PIPELINE_BREACHES=count in the environment a contract breach is counted (and,
// with FUZZ_PIPELINE_SAVE=DIR, its domain written to DIR as .cbg, a few per kind) instead of
// aborting; crashes and bad statuses still abort. FUZZ_PIPELINE_PRINT=1 prints every domain;
// FUZZ_PIPELINE_PARSE_ONLY=1 only decodes and parses (a quick check of the decoder).
// The counters (outcomes, stage failures by stage, breaches by kind, the slowest run) are
// printed at exit. Builds with g++ as well: `make test` replays fuzz/corpus_pipeline through
// it (fuzz/replay.cpp).
#include <crossblock.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "mesh_contract_check.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr size_t kBigBuffer = size_t(64) << 20;
constexpr size_t kSmallUnit = size_t(32) << 10;  // small buffers: 32 KiB << 0..7
// The division search's node limit (the library's default is 200000). A search that finds
// no divisions runs to its limit, at about 70 us a node (-O2): 14 s at the default, on a
// domain of a few hundred triangles, and some 20 times that under ASan and UBSan: a hang.
constexpr int64_t kDivisionNodes = 2000;

alignas(alignof(std::max_align_t)) unsigned char g_buffer[kBigBuffer];

// ---- settings from the environment -----------------------------------------------------------

struct Settings {
    bool count_breaches = false;
    bool print = false;
    bool parse_only = false;  // FUZZ_PIPELINE_PARSE_ONLY=1: decode and parse only (checks the decoder)
    std::string save_dir;
};

const Settings& settings() {
    static const Settings s = [] {
        Settings t;
        const char* b = std::getenv("FUZZ_PIPELINE_BREACHES");
        t.count_breaches = b && std::strcmp(b, "count") == 0;
        const char* p = std::getenv("FUZZ_PIPELINE_PRINT");
        t.print = p && *p && std::strcmp(p, "0") != 0;
        const char* o = std::getenv("FUZZ_PIPELINE_PARSE_ONLY");
        t.parse_only = o && *o && std::strcmp(o, "0") != 0;
        const char* d = std::getenv("FUZZ_PIPELINE_SAVE");
        if (d) t.save_dir = d;
        return t;
    }();
    return s;
}

// ---- the counters, printed at exit ---------------------------------------------------------

struct Counters {
    long runs = 0, ok = 0, stage = 0, nomem = 0, nomem_parse = 0, small_buffer = 0;
    long breached_runs = 0, breached_meshes = 0, saved = 0, nomem_big = 0, slow = 0;
    std::map<std::string, long> stage_by_name;   // the failing stage, from the message's prefix
    std::map<std::string, long> stage_reasons;   // the message without its numbers and places
    std::map<std::string, long> breach_by_kind;  // in FUZZ_PIPELINE_BREACHES=count mode
    std::map<std::string, long> outer_kinds, feature_kinds;
    long holes = 0, features = 0;
    long max_triangles = 0, max_quads = 0;
    double slowest = 0;
    std::string slowest_what, slowest_text;
    bool registered = false;
};
Counters g_count;

// A stage failure's message as a reason: up to its first place or list, numbers as N.
std::string reason_of(const char* msg) {
    std::string r;
    for (const char* p = msg; *p && *p != '(' && *p != ';' && r.size() < 72; ++p) {
        if ((*p >= '0' && *p <= '9') || (*p == '-' && p[1] >= '0' && p[1] <= '9')) {
            while (p[1] && ((p[1] >= '0' && p[1] <= '9') || p[1] == '.' || p[1] == 'e')) ++p;
            r += 'N';
        } else {
            r += *p;
        }
    }
    while (!r.empty() && (r.back() == ' ' || r.back() == ',')) r.pop_back();
    return r;
}

double share(long part, long whole) { return whole > 0 ? 100.0 * double(part) / double(whole) : 0; }

void print_counters() {
    const Counters& c = g_count;
    if (c.runs == 0) return;
    std::fprintf(stderr,
                 "fuzz_pipeline: %ld runs: %ld CB_OK (%.1f%%), %ld CB_ERR_STAGE (%.1f%%), %ld CB_ERR_NOMEM (%.1f%%, "
                 "%ld of them in the parse; %ld runs in a small buffer)\n",
                 c.runs, c.ok, share(c.ok, c.runs), c.stage, share(c.stage, c.runs), c.nomem + c.nomem_parse,
                 share(c.nomem + c.nomem_parse, c.runs), c.nomem_parse, c.small_buffer);
    if (c.nomem_big > 0)
        std::fprintf(stderr, "fuzz_pipeline: %ld runs ran out of the %zu MiB buffer\n", c.nomem_big, kBigBuffer >> 20);
    if (!c.stage_by_name.empty()) {
        std::fprintf(stderr, "fuzz_pipeline: stage failures by stage:");
        for (const auto& [name, n] : c.stage_by_name) std::fprintf(stderr, " %s %ld", name.c_str(), n);
        std::fprintf(stderr, " (of %ld runs that got past the parse: %.1f%% fail a stage)\n", c.runs - c.nomem_parse,
                     share(c.stage, c.runs - c.nomem_parse));
    }
    if (!c.stage_reasons.empty()) {
        std::vector<std::pair<long, std::string>> top;
        for (const auto& [reason, n] : c.stage_reasons) top.push_back({-n, reason});
        std::sort(top.begin(), top.end());
        for (size_t i = 0; i < top.size() && i < 8; ++i)
            std::fprintf(stderr, "fuzz_pipeline:   %6ld  %s\n", -top[i].first, top[i].second.c_str());
        if (top.size() > 8) std::fprintf(stderr, "fuzz_pipeline:   (%zu other reasons)\n", top.size() - 8);
    }
    std::fprintf(stderr, "fuzz_pipeline: outer loops:");
    for (const auto& [name, n] : c.outer_kinds) std::fprintf(stderr, " %s %ld", name.c_str(), n);
    std::fprintf(stderr, "; %ld holes; %ld features:", c.holes, c.features);
    for (const auto& [name, n] : c.feature_kinds) std::fprintf(stderr, " %s %ld", name.c_str(), n);
    std::fprintf(stderr, "\nfuzz_pipeline: largest: %ld triangles, %ld quads; slowest run %.3f s (%s), "
                 "%ld runs over 0.5 s\n", c.max_triangles, c.max_quads, c.slowest,
                 c.slowest_what.c_str(), c.slow);
    if (!settings().save_dir.empty() && !c.slowest_text.empty()) {
        const std::string path = settings().save_dir + "/slowest.cbg";
        if (FILE* f = std::fopen(path.c_str(), "w")) {
            std::fprintf(f, "# the slowest run: %.3f s\n%s", c.slowest, c.slowest_text.c_str());
            std::fclose(f);
        }
    }
    if (c.breached_runs > 0 || !c.breach_by_kind.empty()) {
        std::fprintf(stderr, "fuzz_pipeline: %ld runs breach a contract (%ld CB_OK meshes, %.1f%% of them; %ld stage "
                     "failures' messages):", c.breached_runs, c.breached_meshes, share(c.breached_meshes, c.ok),
                     c.breached_runs - c.breached_meshes);
        for (const auto& [kind, n] : c.breach_by_kind) std::fprintf(stderr, " %s %ld", kind.c_str(), n);
        std::fprintf(stderr, "; %ld domains saved\n", c.saved);
    }
}

// ---- findings ------------------------------------------------------------------------------

const std::string* g_domain_text = nullptr;  // the domain being run, printed with a finding

[[noreturn]] void finding(const char* format, ...) {
    std::fprintf(stderr, "\nfuzz_pipeline: FINDING: ");
    va_list args;
    va_start(args, format);
    std::vfprintf(stderr, format, args);
    va_end(args);
    std::fprintf(stderr, "\n");
    if (g_domain_text) std::fprintf(stderr, "--- the domain (format v1) ---\n%s--- end ---\n", g_domain_text->c_str());
    print_counters();
    std::fflush(stderr);
    std::abort();
}

#define REQUIRE(cond, ...) \
    do { if (!(cond)) finding(__VA_ARGS__); } while (0)

// ---- the byte reader -----------------------------------------------------------------------

// Past the end every byte reads 0, which every choice below maps to its plain default.
class Bytes {
public:
    Bytes(const uint8_t* data, size_t size) : data_(data), size_(size) {}
    uint8_t u8() { return pos_ < size_ ? data_[pos_++] : 0; }
    double unit() { return u8() / 255.0; }                       // [0, 1]
    double fine() { return double((u8() << 8) | u8()) / 65535.0; }  // [0, 1], finer
    int32_t below(int32_t k) { return int32_t(u8() % uint32_t(k)); }
    bool chance(int32_t one_in) { return below(one_in) == one_in - 1; }  // a 0 byte says no

private:
    const uint8_t* data_;
    size_t size_, pos_ = 0;
};

// ---- plane geometry for the decoder --------------------------------------------------------

using mesh_contract_check::P;
using mesh_contract_check::cross;
using mesh_contract_check::dist;
using mesh_contract_check::dot;
using mesh_contract_check::segment_distance;
using mesh_contract_check::segments_distance;
using mesh_contract_check::sub;

P add(P a, P b) { return {a.x + b.x, a.y + b.y}; }
P mul(double s, P a) { return {s * a.x, s * a.y}; }
P polar(double r, double a) { return {r * std::cos(a), r * std::sin(a)}; }
P rotate(P v, double a) { return {v.x * std::cos(a) - v.y * std::sin(a), v.x * std::sin(a) + v.y * std::cos(a)}; }
P unit_of(P v) { return mul(1 / mesh_contract_check::length(v), v); }

double signed_area(const std::vector<P>& ring) {
    double a = 0;
    for (size_t i = 0; i < ring.size(); ++i) a += cross(ring[i], ring[(i + 1) % ring.size()]);
    return 0.5 * a;
}

bool inside(P p, const std::vector<P>& ring) {
    bool in = false;
    for (size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
        const P a = ring[i], b = ring[j];
        if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
    }
    return in;
}

// The distance along the ray o + t d (d a unit vector) to segment ab, or HUGE_VAL.
double ray_hit(P o, P d, P a, P b) {
    const P e = sub(b, a);
    const double den = cross(d, e);
    if (std::fabs(den) < 1e-300) return HUGE_VAL;
    const P w = sub(a, o);
    const double t = cross(w, e) / den, u = cross(w, d) / den;
    return t > 0 && u >= 0 && u <= 1 ? t : HUGE_VAL;
}

// Star-shaped polygon round the origin: n vertices at increasing angles (every gap below
// 0.9 pi, so the origin sees them all), radii in [r_min, 1].
std::vector<P> star(Bytes& in, int32_t n, double r_min, double gap_floor) {
    std::vector<double> w(static_cast<size_t>(n));
    double sum = 0;
    for (double& x : w) sum += (x = gap_floor + in.unit());
    for (double& x : w) x *= 2 * kPi / sum;
    for (int round = 0; round < 64 && *std::max_element(w.begin(), w.end()) > 0.9 * kPi; ++round)
        for (double& x : w) x = 0.5 * (x + 2 * kPi / n);
    const double turn = 2 * kPi * in.unit();
    std::vector<P> pts;
    double a = turn;
    for (int32_t i = 0; i < n; ++i) {
        pts.push_back(polar(r_min + (1 - r_min) * in.unit(), a));
        a += w[size_t(i)];
    }
    return pts;
}

// ---- the decoded domain --------------------------------------------------------------------

enum class Shape { polygon, rect, circle };

struct Ring {
    Shape shape = Shape::polygon;
    std::vector<P> points;      // polygon: its points; rect: the four corners (exact)
    std::vector<uint8_t> mark;  // polygon: 'c' vertices
    P centre{0, 0};             // circle
    double radius = 0;
    int32_t circle_points = 0;  // 0: the default
    bool reversed = false;      // written clockwise / backwards
    bool as_loop = false;       // a rect written as a loop of 4 points
    std::vector<P> model;       // for placing: inside the real loop (outer) or round it (hole)
    bool exact() const { return shape != Shape::circle; }
};

struct Domain {
    Ring outer;
    std::vector<Ring> holes;
    std::vector<std::vector<P>> features;
    double h = 0;  // in the decoder's frame
    bool write_size = true, weights = false, holes_first = false;
    double w1 = 50, w2 = 50;
    double scale = 1;
    P offset{0, 0};
    std::string outer_kind, description;
    // options
    int32_t smooth_iterations = -1, mesh_smoothing_sweeps = -1;
    double min_angle_deg = 0;
    int64_t max_division_nodes = 0;
    bool small_buffer = false;
    size_t buffer_bytes = kBigBuffer;
};

// What is placed so far, to keep the next piece clear of it.
struct Placed {
    std::vector<std::vector<P>> rings;     // [0] the outer model, then the holes' models
    std::vector<std::vector<P>> features;  // open polylines

    template <class F>
    void each_segment(F f) const {
        for (const auto& r : rings)
            for (size_t i = 0; i < r.size(); ++i) f(r[i], r[(i + 1) % r.size()]);
        for (const auto& l : features)
            for (size_t i = 0; i + 1 < l.size(); ++i) f(l[i], l[i + 1]);
    }
    bool in_domain(P p) const {
        if (!inside(p, rings[0])) return false;
        for (size_t i = 1; i < rings.size(); ++i)
            if (inside(p, rings[i])) return false;
        return true;
    }
    double clearance(P p) const {
        double d = HUGE_VAL;
        each_segment([&](P a, P b) { d = std::min(d, segment_distance(p, a, b)); });
        return d;
    }
};

constexpr double kMinGap = 2e-3;  // in the decoder's frame, where the outer loop is about 2 across

// A hole of shape `unit` (star-shaped round the origin, at most 1 from it) at c, scaled as large
// as leaves `gap` to everything placed; false when even a tiny one does not fit.
bool fit_hole(const Placed& placed, P c, const std::vector<P>& unit, double gap, double& s_out) {
    auto valid = [&](double s) {
        std::vector<P> ring;
        for (P u : unit) ring.push_back(add(c, mul(s, u)));
        for (P p : ring)
            if (!placed.in_domain(p)) return false;
        for (const auto& r : placed.rings)
            for (P p : r)
                if (inside(p, ring)) return false;
        for (const auto& l : placed.features)
            for (P p : l)
                if (inside(p, ring)) return false;
        bool clear = true;
        for (size_t i = 0; i < ring.size() && clear; ++i) {
            const P a = ring[i], b = ring[(i + 1) % ring.size()];
            placed.each_segment([&](P x, P y) {
                if (clear && segments_distance(a, b, x, y) < gap) clear = false;
            });
        }
        return clear;
    };
    double lo = 0.01, hi = 4;
    if (!valid(lo)) return false;
    for (int i = 0; i < 24; ++i) {
        const double mid = 0.5 * (lo + hi);
        (valid(mid) ? lo : hi) = mid;
    }
    s_out = lo;
    return true;
}

std::vector<P> regular(int32_t n, double r) {
    std::vector<P> pts;
    for (int32_t i = 0; i < n; ++i) pts.push_back(polar(r, 2 * kPi * i / n));
    return pts;
}

// A thin gap (down to 2% of the target size) one time in three, else a fraction of the room.
double pick_gap(Bytes& in, double h, double room) {
    double gap = in.chance(3) ? h * (0.02 + 0.5 * std::pow(in.unit(), 2)) : room * (0.1 + 0.7 * in.unit());
    return std::max(kMinGap, std::min(gap, 0.8 * room));
}

void decode_outer(Bytes& in, Domain& d) {
    Ring& o = d.outer;
    const int32_t kind = in.below(8);
    if (kind <= 2) {  // star-shaped: spikes (sharp corners) and notches
        d.outer_kind = "star";
        o.points = star(in, 3 + in.below(10), 0.2, 0.15);
    } else if (kind <= 4) {  // orthogonal: columns between a bottom and a top profile, 1/64 grid
        d.outer_kind = "orthogonal";
        const int32_t columns = 1 + in.below(6);
        const bool flat = in.chance(2);
        std::vector<double> x{0}, top, bottom;
        for (int32_t j = 0; j < columns; ++j) {
            x.push_back(x.back() + double(8 + in.below(56)) / 64);
            top.push_back(double(16 + in.below(112)) / 128);
            bottom.push_back(flat ? 0 : -double(16 + in.below(112)) / 128);
        }
        // A thin channel or neck: a column's bottom just below the lowest top round it.
        for (int32_t j = 0; j < columns; ++j) {
            if (!in.chance(4)) continue;
            double low = top[size_t(j)];
            if (j > 0) low = std::min(low, top[size_t(j) - 1]);
            if (j + 1 < columns) low = std::min(low, top[size_t(j) + 1]);
            bottom[size_t(j)] = low - double(1 + in.below(8)) / 128;
        }
        // Neighbouring columns must overlap: lower a bottom that reaches a neighbour's top.
        for (int32_t j = 0; j + 1 < columns; ++j) {
            const double overlap_top = std::min(top[size_t(j)], top[size_t(j) + 1]);
            for (int32_t k = j; k <= j + 1; ++k)
                if (bottom[size_t(k)] > overlap_top - 1.0 / 128) bottom[size_t(k)] = overlap_top - 1.0 / 128;
        }
        // Round the boundary: the bottom profile left to right, the top right to left.
        std::vector<P> p{{x[0], bottom[0]}};
        for (int32_t j = 0; j < columns; ++j) {
            p.push_back({x[size_t(j) + 1], bottom[size_t(j)]});
            if (j + 1 < columns) p.push_back({x[size_t(j) + 1], bottom[size_t(j) + 1]});
        }
        for (int32_t j = columns - 1; j >= 0; --j) {
            p.push_back({x[size_t(j) + 1], top[size_t(j)]});
            p.push_back({x[size_t(j)], top[size_t(j)]});
            if (j > 0) p.push_back({x[size_t(j)], top[size_t(j) - 1]});
        }
        // Equal neighbouring heights make repeated and straight vertices: drop them.
        for (bool changed = true; changed;) {
            changed = false;
            for (size_t i = 0; i < p.size() && p.size() > 4; ++i) {
                const P a = p[(i + p.size() - 1) % p.size()], b = p[i], c = p[(i + 1) % p.size()];
                if ((b.x == c.x && b.y == c.y) || (a.x == b.x && b.x == c.x) || (a.y == b.y && b.y == c.y)) {
                    p.erase(p.begin() + std::ptrdiff_t(i));
                    changed = true;
                    break;
                }
            }
        }
        o.points = p;
    } else if (kind == 5) {
        d.outer_kind = "rect";
        o.shape = Shape::rect;
        const double w = double(32 + in.below(224)) / 32, hgt = double(16 + in.below(48)) / 32;
        o.points = {{0, 0}, {w, 0}, {w, hgt}, {0, hgt}};
        o.as_loop = in.chance(3);
    } else if (kind == 6) {
        d.outer_kind = "circle";
        o.shape = Shape::circle;
        o.radius = 1;
        o.circle_points = in.chance(2) ? 3 + in.below(61) : 0;
    } else {  // a sharp wedge, or a kite with a sharp tip
        d.outer_kind = "wedge";
        const double angle = (1 + 59 * std::pow(in.unit(), 2)) * kPi / 180;
        const double a = 2 * std::tan(angle / 2), e = in.chance(2) ? 0.1 + 0.5 * in.unit() : 0;
        o.points = {{0, 0}, {2, -a}};
        if (e > 0) o.points.push_back({2 + e, 0});
        o.points.push_back({2, a});
    }
    if (o.shape == Shape::polygon) {
        for (size_t i = 0; i < o.points.size(); ++i) o.mark.push_back(in.chance(10) ? 1 : 0);
        if (signed_area(o.points) < 0) std::reverse(o.points.begin(), o.points.end());
        o.reversed = in.chance(2);
    }
    if (o.shape == Shape::circle) {
        // Inside the real polygon, whatever its number of points (at least 3 given, 32 default).
        const int32_t n = o.circle_points > 0 ? o.circle_points : 32;
        o.model = regular(64, o.radius * std::cos(kPi / n) * (1 - 1e-9));
    } else {
        o.model = o.points;
    }
}

void decode_holes(Bytes& in, Domain& d, Placed& placed) {
    const int32_t holes = in.below(4);
    double x0 = HUGE_VAL, y0 = HUGE_VAL, x1 = -HUGE_VAL, y1 = -HUGE_VAL;
    for (P p : d.outer.model) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    for (int32_t h = 0; h < holes; ++h) {
        for (int attempt = 0; attempt < 4; ++attempt) {
            const P c{x0 + (x1 - x0) * in.fine(), y0 + (y1 - y0) * in.fine()};
            if (!placed.in_domain(c)) continue;
            const double room = placed.clearance(c);
            if (room < 0.03) continue;
            Ring ring;
            std::vector<P> unit;  // star-shaped round the origin, within 1 of it
            const int32_t shape = in.below(3);
            if (shape == 0) {
                ring.shape = Shape::circle;
                ring.circle_points = in.chance(2) ? 3 + in.below(40) : 0;
                unit = regular(32, 1 / std::cos(kPi / 32) * (1 + 1e-9));  // round the circle
            } else if (shape == 1) {
                ring.shape = Shape::rect;
                const double aspect = 0.2 + 0.8 * in.unit();
                const bool axis = !in.chance(3);
                const double turn = axis ? 0 : kPi * in.unit();
                const double hx = 1 / std::sqrt(1 + aspect * aspect), hy = aspect * hx;
                for (P q : std::vector<P>{{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}}) unit.push_back(rotate(q, turn));
                if (!axis) ring.shape = Shape::polygon;
                ring.as_loop = in.chance(3);
            } else {
                unit = star(in, 3 + in.below(6), 0.3, 0.3);
            }
            const double gap = pick_gap(in, d.h, room);
            double s = 0;
            if (!fit_hole(placed, c, unit, gap, s)) continue;
            if (ring.shape == Shape::circle) {
                ring.centre = c;
                ring.radius = s;
                ring.model = unit;
                for (P& p : ring.model) p = add(c, mul(s, p));
            } else {
                for (P u : unit) ring.points.push_back(add(c, mul(s, u)));
                ring.model = ring.points;
                if (ring.shape == Shape::polygon)
                    for (size_t i = 0; i < ring.points.size(); ++i) ring.mark.push_back(in.chance(10) ? 1 : 0);
                ring.reversed = in.chance(2);
            }
            placed.rings.push_back(ring.model);
            d.holes.push_back(ring);
            break;
        }
    }
}

// A loop vertex features may start at: ring r (0 outer, then the holes), vertex i.
struct Anchor {
    int32_t ring, vertex;
};

// The neighbours of vertex i of a ring with the domain on the left of i -> next.
void domain_neighbours(const std::vector<P>& pts, bool outer, size_t i, P& prev, P& next) {
    const size_t n = pts.size();
    const bool ccw = signed_area(pts) > 0;
    const P a = pts[(i + n - 1) % n], b = pts[(i + 1) % n];
    if (ccw == outer) prev = a, next = b;
    else prev = b, next = a;
}

// A feature from p along dir: a random share of the way to the first input segment the ray
// meets (the segments through p left out), halved until it keeps kMinGap from the input and
// ends inside the domain. False when it finds no such segment.
bool ray_into_domain(Bytes& in, const Placed& placed, P p, P dir, std::vector<P>& line) {
    auto incident = [&](P a, P b) { return (a.x == p.x && a.y == p.y) || (b.x == p.x && b.y == p.y); };
    double hit = HUGE_VAL;
    placed.each_segment([&](P a, P b) {
        if (!incident(a, b)) hit = std::min(hit, ray_hit(p, dir, a, b));
    });
    if (!(hit < HUGE_VAL)) return false;
    double len = hit * (0.15 + 0.7 * in.unit());
    for (int attempt = 0; attempt < 8; ++attempt, len *= 0.5) {
        const P q = add(p, mul(len, dir));
        bool ok = len > 0.01 && placed.in_domain(q) && placed.clearance(q) >= kMinGap;
        placed.each_segment([&](P a, P b) {
            if (ok && !incident(a, b) && segments_distance(p, q, a, b) < kMinGap) ok = false;
        });
        if (ok) {
            line = {p, q};
            return true;
        }
    }
    return false;
}

bool decode_feature(Bytes& in, Domain& d, Placed& placed, std::vector<Anchor>& used) {
    double x0 = HUGE_VAL, y0 = HUGE_VAL, x1 = -HUGE_VAL, y1 = -HUGE_VAL;
    for (P p : d.outer.model) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    std::vector<const Ring*> exact;
    std::vector<int32_t> exact_index;
    if (d.outer.exact()) exact.push_back(&d.outer), exact_index.push_back(0);
    for (size_t i = 0; i < d.holes.size(); ++i)
        if (d.holes[i].exact()) exact.push_back(&d.holes[i]), exact_index.push_back(int32_t(i) + 1);
    auto is_used = [&](int32_t ring, int32_t vertex) {
        for (const Anchor& a : used)
            if (a.ring == ring && a.vertex == vertex) return true;
        return false;
    };
    int32_t kind = in.below(5);
    if (kind == 4 && d.features.empty()) kind = 0;
    if (exact.empty() && (kind == 2 || kind == 3)) kind = kind % 2;
    std::vector<P> line;
    if (kind <= 1) {  // inside: a segment, a V (its tip a sharp wedge) or a zigzag, in a free disc
        const P c{x0 + (x1 - x0) * in.fine(), y0 + (y1 - y0) * in.fine()};
        if (!placed.in_domain(c)) return false;
        const double room = placed.clearance(c);
        if (room < 0.02) return false;
        const double r = room - pick_gap(in, d.h, room);
        const P u = polar(1, 2 * kPi * in.unit()), v{-u.y, u.x};
        const int32_t shape = in.below(3);
        if (shape == 0) {
            line = {add(c, mul(r * (0.2 + 0.8 * in.unit()), u)), add(c, mul(-r * (0.2 + 0.8 * in.unit()), u))};
        } else if (shape == 1) {
            const double angle = (2 + 176 * std::pow(in.unit(), 2)) * kPi / 180;
            line = {add(c, mul(r * (0.2 + 0.8 * in.unit()), u)), c, add(c, mul(r * (0.2 + 0.8 * in.unit()), rotate(u, angle)))};
        } else {
            const int32_t k = 3 + in.below(3);
            for (int32_t j = 0; j < k; ++j) {
                const double t = -0.8 + 1.6 * j / (k - 1), off = 0.4 * (2 * in.unit() - 1);
                line.push_back(add(c, add(mul(r * t, u), mul(r * off, v))));
            }
        }
        d.description += shape == 0 ? " segment" : shape == 1 ? " V" : " zigzag";
    } else if (kind == 2) {  // from a loop vertex into the domain, at any angle to the loop
        const size_t e = size_t(in.below(int32_t(exact.size())));
        const Ring& ring = *exact[e];
        const int32_t ring_id = exact_index[e];
        const int32_t i = in.below(int32_t(ring.points.size()));
        if (is_used(ring_id, i)) return false;
        const P p = ring.points[size_t(i)];
        P prev, next;
        domain_neighbours(ring.points, ring_id == 0, size_t(i), prev, next);
        const P out = unit_of(sub(next, p)), back = unit_of(sub(prev, p));
        double wedge = std::atan2(cross(out, back), dot(out, back));
        if (wedge <= 0) wedge += 2 * kPi;
        double f = in.chance(3) ? 0.003 + 0.05 * in.unit() : 0.1 + 0.8 * in.unit();
        if (in.chance(2)) f = 1 - f;
        const double least = 0.5 * kPi / 180;
        const double angle = std::min(std::max(f * wedge, least), wedge - least);
        if (!(angle > 0 && angle < wedge)) return false;
        if (!ray_into_domain(in, placed, p, rotate(out, angle), line)) return false;  // not along the loop's own two segments
        used.push_back({ring_id, i});
        d.description += " from-vertex";
    } else if (kind == 4) {  // from a point of a feature placed before: features meeting at a vertex
        const std::vector<P>& other = d.features[size_t(in.below(int32_t(d.features.size())))];
        const size_t k = size_t(in.below(int32_t(other.size())));
        const P p = other[k];
        if (!placed.in_domain(p)) return false;  // a feature's end on a loop: not here
        const P dir = polar(1, 2 * kPi * in.unit());
        // At 2 degrees or more from the feature's own segments at p.
        for (size_t j = 0; j < other.size(); ++j) {
            if (!(j + 1 == k || j == k + 1)) continue;
            const P s = unit_of(sub(other[j], p));
            if (std::fabs(std::atan2(cross(dir, s), dot(dir, s))) < 2 * kPi / 180) return false;
        }
        if (!ray_into_domain(in, placed, p, dir, line)) return false;
        d.description += " from-feature";
    } else {  // a chord between two loop vertices (of one loop, or bridging two)
        const size_t ea = size_t(in.below(int32_t(exact.size()))), eb = size_t(in.below(int32_t(exact.size())));
        const Ring &ra = *exact[ea], &rb = *exact[eb];
        const int32_t ia = in.below(int32_t(ra.points.size())), ib = in.below(int32_t(rb.points.size()));
        const int32_t ida = exact_index[ea], idb = exact_index[eb];
        if (is_used(ida, ia) || is_used(idb, ib)) return false;
        if (ida == idb) {
            const int32_t n = int32_t(ra.points.size());
            if (ia == ib || (ia + 1) % n == ib || (ib + 1) % n == ia) return false;
        }
        const P p = ra.points[size_t(ia)], q = rb.points[size_t(ib)];
        if (dist(p, q) < 0.02) return false;
        const P mid = mul(0.5, add(p, q));
        if (!placed.in_domain(mid)) return false;
        const P dir = unit_of(sub(q, p));
        bool ok = true;
        placed.each_segment([&](P a, P b) {
            if (!ok) return;
            const bool at_p = (a.x == p.x && a.y == p.y) || (b.x == p.x && b.y == p.y);
            const bool at_q = (a.x == q.x && a.y == q.y) || (b.x == q.x && b.y == q.y);
            if (at_p || at_q) {
                // A loop segment from an end: at 1 degree or more from the chord, its far end clear.
                const P from = at_p ? p : q, other = (a.x == from.x && a.y == from.y) ? b : a;
                const P along = at_p ? dir : mul(-1, dir), s = unit_of(sub(other, from));
                if (std::fabs(std::atan2(cross(along, s), dot(along, s))) < kPi / 180) ok = false;
                if (segment_distance(other, p, q) < kMinGap && !(other.x == p.x && other.y == p.y) &&
                    !(other.x == q.x && other.y == q.y))
                    ok = false;
                return;
            }
            if (segments_distance(p, q, a, b) < kMinGap) ok = false;
        });
        if (!ok) return false;
        line = {p, q};
        used.push_back({ida, ia});
        used.push_back({idb, ib});
        d.description += ida == idb ? " chord" : " bridge";
    }
    if (in.chance(2)) std::reverse(line.begin(), line.end());
    placed.features.push_back(line);
    d.features.push_back(line);
    return true;
}

Domain decode(const uint8_t* data, size_t size) {
    Bytes in(data, size);
    Domain d;
    decode_outer(in, d);
    // The target size: about `triangles` triangles over the outer loop's area.
    const double triangles = 15 * std::pow(2.0, 7 * std::pow(in.unit(), 1.5));  // mostly a few hundred
    const double area = d.outer.shape == Shape::circle ? kPi * d.outer.radius * d.outer.radius
                                                        : std::fabs(signed_area(d.outer.points));
    d.h = std::sqrt(area / (0.6 * triangles));
    Placed placed;
    placed.rings.push_back(d.outer.model);
    decode_holes(in, d, placed);
    const int32_t features = in.below(3);
    std::vector<Anchor> used;
    for (int32_t f = 0; f < features; ++f)
        for (int attempt = 0; attempt < 4; ++attempt)
            if (decode_feature(in, d, placed, used)) break;
    // How it is written and run.
    d.write_size = !in.chance(8);
    if (in.chance(6)) {
        d.weights = true;
        d.w1 = in.below(101);
        d.w2 = in.below(101);
    }
    d.holes_first = in.chance(4);
    switch (in.below(8)) {
        case 5: d.scale = 1e-3; break;
        case 6: d.scale = 1e3; break;
        case 7: d.scale = 37.5, d.offset = {1000, -2000}; break;
        default: break;
    }
    if (in.chance(8)) d.smooth_iterations = in.below(6);
    if (in.chance(8)) d.min_angle_deg = 20 + in.below(14);
    if (in.chance(8)) d.mesh_smoothing_sweeps = in.below(41);
    d.max_division_nodes = in.chance(16) ? 1 + in.below(1000) : kDivisionNodes;
    if (in.chance(8)) {
        d.small_buffer = true;
        d.buffer_bytes = kSmallUnit << in.below(8);
    }
    return d;
}

// ---- format v1 text ------------------------------------------------------------------------

class Writer {
public:
    explicit Writer(const Domain& d) : d_(d) {}
    double x(P p) const { return d_.scale * p.x + d_.offset.x; }
    double y(P p) const { return d_.scale * p.y + d_.offset.y; }
    void line(const char* format, ...) {
        char buf[256];
        va_list args;
        va_start(args, format);
        std::vsnprintf(buf, sizeof buf, format, args);
        va_end(args);
        text += buf;
        text += '\n';
    }
    void ring(const Ring& r) {
        if (r.shape == Shape::circle) {
            if (r.circle_points > 0)
                line("circle %.17g %.17g %.17g %d", x(r.centre), y(r.centre), d_.scale * r.radius, int(r.circle_points));
            else
                line("circle %.17g %.17g %.17g", x(r.centre), y(r.centre), d_.scale * r.radius);
            return;
        }
        if (r.shape == Shape::rect && !r.as_loop) {
            line("rect %.17g %.17g %.17g %.17g", x(r.points[0]), y(r.points[0]), x(r.points[2]), y(r.points[2]));
            return;
        }
        line("loop");
        const size_t n = r.points.size();
        for (size_t k = 0; k < n; ++k) {
            const size_t i = r.reversed ? n - 1 - k : k;
            const bool marked = i < r.mark.size() && r.mark[i];
            line("  %c %.17g %.17g", marked ? 'c' : 'p', x(r.points[i]), y(r.points[i]));
        }
        line("end");
    }
    void feature(const std::vector<P>& f) {
        line("feature");
        for (P p : f) line("  p %.17g %.17g", x(p), y(p));
        line("end");
    }
    std::string text;

private:
    const Domain& d_;
};

std::string render(const Domain& d) {
    Writer w(d);
    w.line("crossblock 1");
    std::string about = "# fuzz_pipeline: " + d.outer_kind + " outer loop, " + std::to_string(d.holes.size()) +
                        " holes, " + std::to_string(d.features.size()) + " features";
    if (!d.description.empty()) about += ":" + d.description;
    w.line("%s", about.c_str());
    char opts[200];
    std::snprintf(opts, sizeof opts, "# options: smooth %d, min angle %g, mesh sweeps %d, division nodes %lld, buffer %zu",
                  int(d.smooth_iterations), d.min_angle_deg, int(d.mesh_smoothing_sweeps),
                  static_cast<long long>(d.max_division_nodes), d.buffer_bytes);
    w.line("%s", opts);
    if (d.write_size) w.line("size %.17g", d.scale * d.h);
    if (d.weights) w.line("weights %g %g", d.w1, d.w2);
    if (!d.holes_first) w.ring(d.outer);
    for (const Ring& r : d.holes) w.ring(r);
    if (d.holes_first) w.ring(d.outer);
    for (const auto& f : d.features) w.feature(f);
    return w.text;
}

// ---- running it ----------------------------------------------------------------------------

struct Progress {
    long calls = 0;
};

int32_t on_progress(void* user, int32_t stage, double fraction) {
    Progress* p = static_cast<Progress*>(user);
    ++p->calls;
    REQUIRE(stage >= CB_STAGE_GEOMETRY && stage <= CB_STAGE_MESH, "progress reported for stage %d", int(stage));
    REQUIRE(std::isfinite(fraction) && fraction >= 0 && fraction <= 1, "progress fraction %.17g in stage %d", fraction,
            int(stage));
    return 0;
}

bool printable(const char* s) {
    if (!s || !*s) return false;
    for (; *s; ++s)
        if (static_cast<unsigned char>(*s) < 0x20 || static_cast<unsigned char>(*s) >= 0x7f) return false;
    return true;
}

uint64_t fnv1a(const std::string& s) {
    uint64_t h = 1469598103934665603ull;
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
    return h;
}

void save_breach(const std::string& text, const mesh_contract_check::Outcome& o) {
    const Settings& s = settings();
    if (s.save_dir.empty()) return;
    // A few domains per kind: the first breach kind names the file.
    static std::map<std::string, int> saved;
    const std::string& kind = o.findings.front().kind;
    if (saved[kind]++ >= 8) return;
    std::string name = kind;
    for (char& c : name)
        if (c == ' ') c = '_';
    char path[1024];
    std::snprintf(path, sizeof path, "%s/%s-%016llx.cbg", s.save_dir.c_str(), name.c_str(),
                  static_cast<unsigned long long>(fnv1a(text)));
    if (FILE* f = std::fopen(path, "w")) {
        std::string breaches = o.text(), commented;
        size_t at = 0;
        while (at < breaches.size()) {
            size_t nl = breaches.find('\n', at);
            if (nl == std::string::npos) nl = breaches.size();
            commented += "# breach: " + breaches.substr(at, nl - at) + "\n";
            at = nl + 1;
        }
        std::fputs(commented.c_str(), f);
        std::fputs(text.c_str(), f);
        std::fclose(f);
        ++g_count.saved;
    }
}

// A contract breach: a finding, or with FUZZ_PIPELINE_BREACHES=count counted and saved.
void breached(const mesh_contract_check::Outcome& o, const std::string& text, const char* what) {
    if (!settings().count_breaches) finding("%s:\n%s", what, o.text().c_str());
    ++g_count.breached_runs;
    for (const auto& f : o.findings) g_count.breach_by_kind[f.kind] += 1;
    save_breach(text, o);
}

// A stage failure "names a point inside a block" (crossblock.h, cb_decompose): every "(x, y)"
// in its message lies in the outer loop's box, grown by a tenth of its diagonal.
mesh_contract_check::Outcome check_stage_message(const cb_geometry* g, const char* msg) {
    mesh_contract_check::Outcome o;
    const double* xy = nullptr;
    int32_t n = 0;
    if (cb_geometry_loop(g, 0, &xy, &n) != CB_OK || n < 3) return o;
    double x0 = HUGE_VAL, y0 = HUGE_VAL, x1 = -HUGE_VAL, y1 = -HUGE_VAL;
    for (int32_t i = 0; i < n; ++i)
        x0 = std::min(x0, xy[2 * i]), x1 = std::max(x1, xy[2 * i]), y0 = std::min(y0, xy[2 * i + 1]),
        y1 = std::max(y1, xy[2 * i + 1]);
    const double margin = 0.1 * std::hypot(x1 - x0, y1 - y0);
    long outside = 0;
    std::string first;
    // The points: "near (x, y)", "at (x, y)", "inside it (x, y)", "(near x, y)"; not "cell (i, j)".
    auto after = [&](const char* at, const char* word) {
        const size_t n = std::strlen(word);
        return size_t(at - msg) >= n && std::strncmp(at - n, word, n) == 0;
    };
    for (const char* at = std::strchr(msg, '('); at; at = std::strchr(at + 1, '(')) {
        double x = 0, y = 0;
        char close = 0;
        const char* from = std::strncmp(at, "(near ", 6) == 0 ? at + 6
                           : after(at, "near ") || after(at, "at ") || after(at, "it ") ? at + 1
                                                                                         : nullptr;
        if (!from || std::sscanf(from, "%lf, %lf%c", &x, &y, &close) != 3 || close != ')') continue;
        if (x >= x0 - margin && x <= x1 + margin && y >= y0 - margin && y <= y1 + margin) continue;
        if (outside++ == 0) {
            char text[400];
            std::snprintf(text, sizeof text, "names (%.9g, %.9g), outside the domain's box [%.9g, %.9g] x [%.9g, %.9g]: %.200s",
                          x, y, x0, x1, y0, y1, msg);
            first = text;
        }
    }
    if (outside > 0) o.findings.push_back({"stage message", outside, first});
    return o;
}

void run(const Domain& d, const std::string& text) {
    cb_context* ctx = nullptr;
    cb_status s = cb_context_create_fixed(g_buffer, d.buffer_bytes, &ctx);
    REQUIRE(s == CB_OK && ctx, "cb_context_create_fixed(%zu bytes): status %d", d.buffer_bytes, int(s));

    cb_geometry* g = nullptr;
    s = cb_geometry_parse(ctx, text.data(), text.size(), "fuzz_pipeline.cbg", CB_FORMAT_CBG, &g);
    if (s == CB_ERR_NOMEM && d.small_buffer) {
        ++g_count.nomem_parse;
    } else {
        REQUIRE(s == CB_OK && g, "the decoded domain is refused: status %d (%s): %s", int(s), cb_status_string(s),
                cb_context_errmsg(ctx));
    }
    if (s == CB_OK && !settings().parse_only) {
        cb_options opt;
        REQUIRE(cb_options_init(&opt, sizeof opt) == CB_OK, "cb_options_init fails");
        opt.until = CB_STAGE_MESH;
        if (d.smooth_iterations >= 0) opt.smooth_iterations = d.smooth_iterations;
        if (d.min_angle_deg > 0) opt.min_angle_deg = d.min_angle_deg;
        if (d.mesh_smoothing_sweeps >= 0) opt.mesh_smoothing_sweeps = d.mesh_smoothing_sweeps;
        if (d.max_division_nodes > 0) opt.max_division_nodes = d.max_division_nodes;
        Progress progress;
        opt.progress = on_progress;
        opt.progress_user = &progress;
        cb_result* r = nullptr;
        s = cb_decompose(ctx, g, &opt, &r);
        const std::string message = cb_context_errmsg(ctx);  // the next call may clear it
        const char* msg = message.c_str();
        if (s == CB_OK) {
            ++g_count.ok;
            REQUIRE(r != nullptr, "CB_OK without a result");
            int32_t stage = -1;
            REQUIRE(cb_result_stage(r, &stage) == CB_OK && stage == CB_STAGE_MESH, "CB_OK at stage %d", int(stage));
            int32_t triangles = 0;
            if (cb_result_triangles(r, nullptr, nullptr, nullptr, &triangles) == CB_OK)
                g_count.max_triangles = std::max(g_count.max_triangles, long(triangles));
            const mesh_contract_check::Outcome o = mesh_contract_check::check_mesh(g, r);
            g_count.max_quads = std::max(g_count.max_quads, long(o.quads));
            if (!o.ok()) {
                ++g_count.breached_meshes;
                breached(o, text, "the mesh breaks its contract");
            }
        } else if (s == CB_ERR_STAGE) {
            ++g_count.stage;
            REQUIRE(printable(msg), "CB_ERR_STAGE with the message '%s'", msg);
            const char* colon = std::strchr(msg, ':');
            const std::string stage_name = colon && colon - msg < 16 ? std::string(msg, colon) : std::string("other");
            g_count.stage_by_name[stage_name] += 1;
            g_count.stage_reasons[reason_of(msg)] += 1;
            const mesh_contract_check::Outcome o = check_stage_message(g, msg);
            if (!o.ok()) breached(o, text, "a stage failure's message");
        } else if (s == CB_ERR_NOMEM) {
            ++g_count.nomem;
            size_t failed = 0;
            REQUIRE(cb_context_memory(ctx, nullptr, nullptr, nullptr, &failed) == CB_OK && failed > 0,
                    "CB_ERR_NOMEM without a failed request: %s", msg);
            REQUIRE(printable(msg), "CB_ERR_NOMEM with the message '%s'", msg);
            if (!d.small_buffer) ++g_count.nomem_big;  // allowed, but worth a look: a small domain
        } else {
            finding("cb_decompose: status %d (%s): %s", int(s), cb_status_string(s), msg);
        }
        if (s != CB_OK) REQUIRE(r == nullptr, "a failed cb_decompose left a result");
    }
    // After a reset the context is empty again, whatever happened.
    REQUIRE(cb_context_reset(ctx) == CB_OK, "cb_context_reset fails");
    size_t used = 1, failed = 1;
    REQUIRE(cb_context_memory(ctx, &used, nullptr, nullptr, &failed) == CB_OK && used == 0 && failed == 0,
            "after cb_context_reset: %zu bytes used, failed request %zu", used, failed);
    cb_context_destroy(ctx);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (!g_count.registered) {
        g_count.registered = true;
        settings();  // constructed before the handler is registered, so destroyed after it runs
        std::atexit(print_counters);
    }
    const Domain d = decode(data, size);
    const std::string text = render(d);
    g_domain_text = &text;
    if (settings().print) std::fprintf(stderr, "%s", text.c_str());
    ++g_count.runs;
    g_count.small_buffer += d.small_buffer;
    g_count.outer_kinds[d.outer_kind] += 1;
    g_count.holes += long(d.holes.size());
    g_count.features += long(d.features.size());
    for (size_t at = 0, end; at < d.description.size(); at = end) {
        const size_t from = d.description.find_first_not_of(' ', at);
        if (from == std::string::npos) break;
        end = d.description.find(' ', from);
        if (end == std::string::npos) end = d.description.size();
        g_count.feature_kinds[d.description.substr(from, end - from)] += 1;
    }
    const auto start = std::chrono::steady_clock::now();
    run(d, text);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    g_count.slow += seconds > 0.5;
    if (seconds > g_count.slowest) {
        g_count.slowest = seconds;
        g_count.slowest_text = text;
        g_count.slowest_what = d.outer_kind + ", " + std::to_string(d.holes.size()) + " holes, " +
                               std::to_string(d.features.size()) + " features";
    }
    g_domain_text = nullptr;
    return 0;
}
