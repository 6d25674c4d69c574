// Seeded random planar domains for property tests (design §8): star-shaped polygons with holes and features, as format v1 text.
//
// Everything here is independent of the library except Vec2: a test builds a DomainSpec, renders it
// with render_cbg() and compares what the library makes of the text with what the spec says. The
// shapes are built with generous clearances (holes and features sit in disjoint discs inside the
// outer loop's inscribed disc), so a spec is valid by construction, also after rounding by a
// similarity transform; a test that wants invalid input mutates a spec on purpose.
#pragma once
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/vec2.hpp"

namespace cbtest {

using crossblock::Vec2;

constexpr double kTestPi = 3.14159265358979323846;

// splitmix64: the same numbers on every platform and standard library, which the std
// distributions do not promise; a seed printed by a failing test reproduces the case anywhere.
class Rng {
public:
    explicit Rng(uint64_t seed) : state_(seed) {}

    uint64_t next() {
        uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double uniform() { return double(next() >> 11) * 0x1.0p-53; }  // [0, 1)
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    int32_t below(int32_t n) { return n <= 0 ? 0 : int32_t(next() % uint64_t(n)); }  // [0, n)
    int32_t between(int32_t lo, int32_t hi) { return lo + below(hi - lo + 1); }       // [lo, hi]
    bool chance(double p) { return uniform() < p; }

private:
    uint64_t state_;
};

struct LoopSpec {
    std::vector<Vec2> points;
    std::vector<uint8_t> corner;  // 1: written as 'c' (a corner whatever its angle)
    Vec2 centre;                  // a point of its kernel, and a disc holding it (generated loops)
    double radius = 0;
};

struct FeatureSpec {
    std::vector<Vec2> points;
    Vec2 centre;  // a disc holding the feature (generated features)
    double radius = 0;
};

struct MetricSpec {
    Vec2 at;
    double h1 = 1, h2 = 1, angle_deg = 0;
};

struct DomainSpec {
    LoopSpec outer;
    std::vector<LoopSpec> holes;
    std::vector<FeatureSpec> features;
    std::vector<MetricSpec> metric;
    double size = 0;           // 0: no 'size' statement
    bool has_weights = false;  // write 'weights w1 w2'
    double w1 = 50, w2 = 50;

    // Every loop, the outer first: the order the library should give after validation.
    std::vector<const LoopSpec*> loops() const {
        std::vector<const LoopSpec*> all{&outer};
        for (const LoopSpec& h : holes) all.push_back(&h);
        return all;
    }
};

// --- small exact-enough references, in long double so that they do not share the library's rounding ---

// Twice the signed area, summed relative to the first vertex (coordinates may be far from the origin).
inline long double shoelace2_ld(const std::vector<Vec2>& p) {
    long double sum = 0;
    const long double x0 = p[0].x, y0 = p[0].y;
    for (std::size_t i = 1; i + 1 < p.size(); ++i) {
        long double ax = p[i].x - x0, ay = p[i].y - y0;
        long double bx = p[i + 1].x - x0, by = p[i + 1].y - y0;
        sum += ax * by - ay * bx;
    }
    return sum;
}

inline long double area_ld(const std::vector<Vec2>& p) { return shoelace2_ld(p) / 2; }

// Area of the domain a spec describes: the outer loop minus its holes, whatever their orientation.
inline long double spec_area_ld(const DomainSpec& s) {
    long double a = std::fabs(area_ld(s.outer.points));
    for (const LoopSpec& h : s.holes) a -= std::fabs(area_ld(h.points));
    return a;
}

inline long double orient_ld(Vec2 a, Vec2 b, Vec2 c) {
    return ((long double)b.x - a.x) * ((long double)c.y - a.y) -
           ((long double)b.y - a.y) * ((long double)c.x - a.x);
}

// True when segments ab and cd cross at one interior point of both, with every orientation clear
// of rounding by a relative margin: a test can then rely on the crossing whatever the predicates do.
inline bool clearly_cross(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
    long double scale = 0;
    for (Vec2 p : {b, c, d})
        scale = std::max(scale, (long double)std::hypot(p.x - a.x, p.y - a.y));
    const long double eps = 1e-9L * scale * scale;
    long double o1 = orient_ld(a, b, c), o2 = orient_ld(a, b, d);
    long double o3 = orient_ld(c, d, a), o4 = orient_ld(c, d, b);
    auto clear = [&](long double o) { return std::fabs(o) > eps; };
    return clear(o1) && clear(o2) && clear(o3) && clear(o4) && (o1 > 0) != (o2 > 0) &&
           (o3 > 0) != (o4 > 0);
}

// Interior angle at vertex i of a loop with the domain on its left, in (0, 2*pi), in long double.
inline long double interior_angle_ld(const std::vector<Vec2>& p, std::size_t i) {
    std::size_t n = p.size();
    Vec2 a = p[(i + n - 1) % n], b = p[i], c = p[(i + 1) % n];
    long double ux = (long double)b.x - a.x, uy = (long double)b.y - a.y;
    long double vx = (long double)c.x - b.x, vy = (long double)c.y - b.y;
    long double turn = std::atan2(ux * vy - uy * vx, ux * vx + uy * vy);
    return 3.141592653589793238462643383279502884L - turn;
}

// --- generators ---

struct RandomDomainOptions {
    int32_t min_vertices = 5, max_vertices = 28;        // outer loop
    int32_t max_holes = 4;
    int32_t hole_min_vertices = 3, hole_max_vertices = 14;
    double regular_hole_probability = 0.3;              // a "small circle": a regular polygon
    int32_t max_features = 3;
    int32_t feature_max_points = 5;
    double corner_probability = 0.1;                    // each outer vertex written as 'c'
    int32_t max_metric = 2;
    double size_probability = 0.7;                      // else the default size applies
};

// A loop whose vertices go once round centre at increasing angles: simple, and star-shaped with
// centre in its kernel, because no angular gap reaches pi (the jitter keeps every gap within
// [0.6, 1.4] of the mean, and n >= 3).
inline LoopSpec star_loop(Rng& rng, Vec2 centre, double r_min, double r_max, int32_t n,
                          bool regular) {
    LoopSpec loop;
    loop.centre = centre;
    loop.radius = r_max;
    double phase = rng.uniform(0, 2 * kTestPi);
    for (int32_t i = 0; i < n; ++i) {
        double slot = regular ? double(i) : double(i) + 0.4 * rng.uniform();
        double a = phase + 2 * kTestPi * slot / double(n);
        double r = regular ? r_max : rng.uniform(r_min, r_max);
        loop.points.push_back({centre.x + r * std::cos(a), centre.y + r * std::sin(a)});
        loop.corner.push_back(0);
    }
    return loop;
}

// Distance from p to segment ab.
inline double segment_distance(Vec2 p, Vec2 a, Vec2 b) {
    double dx = b.x - a.x, dy = b.y - a.y;
    double t = ((p.x - a.x) * dx + (p.y - a.y) * dy) / (dx * dx + dy * dy);
    t = std::min(1.0, std::max(0.0, t));
    return std::hypot(a.x + t * dx - p.x, a.y + t * dy - p.y);
}

// A random valid domain in about [-1, 1]^2: a star-shaped outer loop round the origin, holes that
// are small star polygons or regular polygons, and features (open polylines, monotone along a
// direction so never self-touching), each hole and feature in its own disc; the discs lie inside
// the outer loop's inscribed disc and are kept apart, so nothing touches anything.
inline DomainSpec random_domain(Rng& rng, const RandomDomainOptions& o = {}) {
    DomainSpec s;
    int32_t n = rng.between(o.min_vertices, o.max_vertices);
    s.outer = star_loop(rng, {0, 0}, 0.55, 1.0, n, false);
    for (auto& c : s.outer.corner) c = rng.chance(o.corner_probability) ? 1 : 0;
    double inscribed = HUGE_VAL;
    for (int32_t i = 0; i < n; ++i)
        inscribed = std::min(inscribed, segment_distance({0, 0}, s.outer.points[std::size_t(i)],
                                                         s.outer.points[std::size_t((i + 1) % n)]));
    const double room = 0.9 * inscribed;

    struct Disc { Vec2 c; double r; };
    std::vector<Disc> taken;
    auto place = [&](double r_lo, double r_hi, Disc& out) {
        for (int attempt = 0; attempt < 40; ++attempt) {
            double r = rng.uniform(r_lo, r_hi) * room;
            double reach = room - r, a = rng.uniform(0, 2 * kTestPi);
            double d = reach * std::sqrt(rng.uniform());
            Vec2 c{d * std::cos(a), d * std::sin(a)};
            bool free = true;
            for (const Disc& t : taken)
                if (std::hypot(c.x - t.c.x, c.y - t.c.y) < r + t.r + 0.05 * room) free = false;
            if (free) {
                out = {c, r};
                taken.push_back(out);
                return true;
            }
        }
        return false;
    };

    int32_t holes = rng.between(0, o.max_holes);
    for (int32_t h = 0; h < holes; ++h) {
        Disc d;
        if (!place(0.08, 0.3, d)) break;
        bool regular = rng.chance(o.regular_hole_probability);
        int32_t m = regular ? rng.between(8, 16) : rng.between(o.hole_min_vertices, o.hole_max_vertices);
        s.holes.push_back(star_loop(rng, d.c, 0.5 * d.r, d.r, m, regular));
    }
    int32_t features = rng.between(0, o.max_features);
    for (int32_t f = 0; f < features; ++f) {
        Disc d;
        if (!place(0.05, 0.2, d)) break;
        FeatureSpec fs;
        fs.centre = d.c;
        fs.radius = d.r;
        int32_t k = rng.between(2, o.feature_max_points);
        double a = rng.uniform(0, 2 * kTestPi);
        Vec2 along{std::cos(a), std::sin(a)}, across{-along.y, along.x};
        for (int32_t j = 0; j < k; ++j) {
            // Strictly increasing along 'along', at most 0.8 * sqrt(1.25) < r from the centre.
            double t = 0.8 * (-1 + 2 * double(j) / double(k - 1));
            double u = 0.4 * rng.uniform(-1, 1);
            fs.points.push_back({d.c.x + d.r * (t * along.x + u * across.x),
                                 d.c.y + d.r * (t * along.y + u * across.y)});
        }
        s.features.push_back(fs);
    }
    int32_t samples = rng.between(0, o.max_metric);
    for (int32_t i = 0; i < samples; ++i) {
        MetricSpec m;
        m.at = {rng.uniform(-1, 1), rng.uniform(-1, 1)};
        m.h1 = std::pow(10.0, rng.uniform(-3, 0));
        m.h2 = std::pow(10.0, rng.uniform(-3, 0));
        m.angle_deg = rng.uniform(-180, 180);
        s.metric.push_back(m);
    }
    if (rng.chance(o.size_probability)) s.size = rng.uniform(0.02, 0.2);
    if (rng.chance(0.3)) {
        s.has_weights = true;
        s.w1 = rng.uniform(0, 100);
        s.w2 = rng.uniform(0, 100);
    }
    return s;
}

// A random_domain with sizes coarse enough to run the whole pipeline on hundreds of domains.
// random_domain asks for sizes down to 0.02, and metric sizes down to 0.001, on a domain at
// most 2 across: meshes of up to millions of triangles. A size of at least 0.05, and h1, h2 of
// at least 0.04, keep a domain within 40 (metric: 50) sizes across, no finer than the field
// needs. The C API's and the layout and divisions pipelines' random families share it.
inline DomainSpec random_pipeline_domain(Rng& rng) {
    DomainSpec s = random_domain(rng);
    if (s.size > 0) s.size = std::max(s.size, 0.05);
    for (MetricSpec& m : s.metric) {
        m.h1 = std::max(m.h1, 0.04);
        m.h2 = std::max(m.h2, 0.04);
    }
    return s;
}

// An axis-aligned rectangle with up to max_holes rectangular holes, one per cell of a grid, all
// coordinates multiples of 1/64 so that areas are exact in double.
inline DomainSpec random_rect_domain(Rng& rng, int32_t max_holes = 6) {
    DomainSpec s;
    auto q = [](double v) { return std::round(v * 64) / 64; };
    double w = q(rng.uniform(1, 8)), h = q(rng.uniform(1, 8));
    double x0 = q(rng.uniform(-10, 10)), y0 = q(rng.uniform(-10, 10));
    s.outer.points = {{x0, y0}, {x0 + w, y0}, {x0 + w, y0 + h}, {x0, y0 + h}};
    s.outer.corner.assign(4, 0);
    s.outer.centre = {x0 + w / 2, y0 + h / 2};
    s.outer.radius = std::hypot(w, h) / 2;
    const int32_t grid = 3;
    int32_t holes = rng.between(0, max_holes);
    std::vector<int32_t> cells;
    for (int32_t c = 0; c < grid * grid; ++c) cells.push_back(c);
    for (int32_t i = 0; i < holes && i < grid * grid; ++i) {
        std::swap(cells[std::size_t(i)], cells[std::size_t(i + rng.below(grid * grid - i))]);
        int32_t cx = cells[std::size_t(i)] % grid, cy = cells[std::size_t(i)] / grid;
        double cw = w / grid, ch = h / grid;
        // Strictly inside the cell: 1/8 .. 3/8 and 5/8 .. 7/8 of it, rounded to the 1/64 grid,
        // which the cell sizes (at least 1/3) leave distinct.
        double hx0 = q(x0 + cw * (cx + rng.uniform(0.125, 0.375)));
        double hx1 = q(x0 + cw * (cx + rng.uniform(0.625, 0.875)));
        double hy0 = q(y0 + ch * (cy + rng.uniform(0.125, 0.375)));
        double hy1 = q(y0 + ch * (cy + rng.uniform(0.625, 0.875)));
        LoopSpec hole;
        hole.points = {{hx0, hy0}, {hx1, hy0}, {hx1, hy1}, {hx0, hy1}};
        hole.corner.assign(4, 0);
        hole.centre = {(hx0 + hx1) / 2, (hy0 + hy1) / 2};
        hole.radius = std::hypot(hx1 - hx0, hy1 - hy0) / 2;
        s.holes.push_back(hole);
    }
    s.size = 0.125;
    return s;
}

// A rectilinear "skyline": columns of random distinct heights on a common base, so every vertex
// turns by exactly 90 degrees either way; small square holes sit in the base strip below the lowest
// column, one per column. Coordinates are multiples of 1/16.
inline DomainSpec random_skyline_domain(Rng& rng, int32_t max_columns = 7) {
    DomainSpec s;
    int32_t columns = rng.between(1, max_columns);
    std::vector<double> xs{0}, heights;
    for (int32_t i = 0; i < columns; ++i) {
        xs.push_back(xs.back() + double(rng.between(8, 32)) / 16);
        double hgt;
        do hgt = double(rng.between(16, 64)) / 16;
        while (!heights.empty() && hgt == heights.back());
        heights.push_back(hgt);
    }
    auto& p = s.outer.points;
    p.push_back({0, 0});
    p.push_back({xs.back(), 0});
    for (int32_t i = columns - 1; i >= 0; --i) {
        p.push_back({xs[std::size_t(i) + 1], heights[std::size_t(i)]});
        p.push_back({xs[std::size_t(i)], heights[std::size_t(i)]});
    }
    // (0,0) (X,0) (X,h_last) ... (0,h_0), closed by the segment back down to (0,0): adjacent
    // columns differ in height, so no vertex is straight.
    s.outer.corner.assign(p.size(), 0);
    s.outer.centre = {xs.back() / 2, 0.5};
    s.outer.radius = std::hypot(xs.back(), 4.0);
    double low = *std::min_element(heights.begin(), heights.end());  // >= 1
    for (int32_t i = 0; i < columns; ++i) {
        if (!rng.chance(0.5)) continue;
        double a = xs[std::size_t(i)] + 0.125, b = xs[std::size_t(i) + 1] - 0.125;  // >= 0.25 wide
        double bottom = 0.125, top = low - 0.125;
        LoopSpec hole;
        hole.points = {{a, bottom}, {b, bottom}, {b, top}, {a, top}};
        hole.corner.assign(4, 0);
        hole.centre = {(a + b) / 2, (bottom + top) / 2};
        hole.radius = std::hypot(b - a, top - bottom) / 2;
        s.holes.push_back(hole);
    }
    s.size = 0.25;
    return s;
}

// A loop through the points, none of them written as a corner.
inline LoopSpec loop_of(std::vector<Vec2> points) {
    LoopSpec l;
    l.points = std::move(points);
    l.corner.assign(l.points.size(), 0);
    return l;
}

// The shapes the layout issue names, at the uniform size h, with the blocks each must give.
struct KnownShape {
    const char* name;
    DomainSpec spec;
    std::size_t blocks;
};

inline std::vector<KnownShape> known_shapes(double h) {
    std::vector<KnownShape> k(4);
    k[0] = {"unit square", {}, 1};
    k[0].spec.outer = loop_of({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
    k[1] = {"L-shape", {}, 2};
    k[1].spec.outer = loop_of({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}});
    k[2] = {"disk", {}, 5};
    std::vector<Vec2> circle;
    for (int i = 0; i < 96; ++i) circle.push_back({std::cos(2 * kTestPi * i / 96), std::sin(2 * kTestPi * i / 96)});
    k[2].spec.outer = loop_of(circle);
    k[3] = {"square with a square hole", {}, 4};
    k[3].spec.outer = loop_of({{0, 0}, {3, 0}, {3, 3}, {0, 3}});
    k[3].spec.holes.push_back(loop_of({{1, 1}, {1, 2}, {2, 2}, {2, 1}}));
    for (KnownShape& s : k) s.spec.size = h;
    return k;
}

// A similar copy: scaled about the origin, rotated by angle (radians), then shifted. The size
// scales with it; metric sizes too (their angle turns).
inline DomainSpec transformed(const DomainSpec& s, double scale, double angle, Vec2 shift) {
    const double c = std::cos(angle), sn = std::sin(angle);
    auto map = [&](Vec2 p) {
        return Vec2{scale * (c * p.x - sn * p.y) + shift.x, scale * (sn * p.x + c * p.y) + shift.y};
    };
    DomainSpec t = s;
    auto map_loop = [&](LoopSpec& l) {
        for (Vec2& p : l.points) p = map(p);
        l.centre = map(l.centre);
        l.radius *= scale;
    };
    map_loop(t.outer);
    for (LoopSpec& h : t.holes) map_loop(h);
    for (FeatureSpec& f : t.features) {
        for (Vec2& p : f.points) p = map(p);
        f.centre = map(f.centre);
        f.radius *= scale;
    }
    for (MetricSpec& m : t.metric) {
        m.at = map(m.at);
        m.h1 *= scale;
        m.h2 *= scale;
        m.angle_deg += angle * 180 / kTestPi;
    }
    t.size *= scale;
    return t;
}

// --- rendering to format v1 ---

struct RenderOptions {
    uint64_t reverse_loops = 0;   // bit i: write loop i (0 = outer, 1 + k = hole k) backwards
    int32_t outer_position = 0;   // where the outer loop goes among the loops (clamped)
    bool features_first = false;  // features before the loops
    bool crlf = false;
    bool comments = false;        // a comment on every statement and between them
    const char* indent = "  ";    // before 'p' and 'c'
    bool final_newline = true;
};

// 1-based line of each statement of the text, indexed like the spec (loop 0 the outer, then the
// holes; points in the spec's order even where a loop was written backwards): what a test needs
// to predict the location of an error.
struct RenderedLines {
    std::vector<int32_t> loop_start, loop_end;
    std::vector<std::vector<int32_t>> loop_point;
    std::vector<int32_t> feature_start, feature_end;
    std::vector<std::vector<int32_t>> feature_point;
};

// Shortest text that reads back to the same double: what the library's own writer promises too.
inline void put_number(std::string& out, double v) {
    char buffer[32];
    auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
    out.append(buffer, result.ptr);
}

inline std::string render_cbg(const DomainSpec& s, const RenderOptions& o = {},
                              RenderedLines* lines = nullptr) {
    std::string out;
    int32_t line = 0;
    const char* eol = o.crlf ? "\r\n" : "\n";
    auto end_line = [&](const char* note) {
        if (o.comments) {
            out += "  # ";
            out += note;
        }
        out += eol;
        ++line;
    };
    auto comment_line = [&](const char* text) {
        if (!o.comments) return;
        out += "# ";
        out += text;
        end_line("");
    };
    std::vector<const LoopSpec*> loops = s.loops();
    RenderedLines l;
    l.loop_start.assign(loops.size(), 0);
    l.loop_end.assign(loops.size(), 0);
    l.loop_point.resize(loops.size());
    l.feature_start.assign(s.features.size(), 0);
    l.feature_end.assign(s.features.size(), 0);
    l.feature_point.resize(s.features.size());

    comment_line("written by tests/domains.hpp");
    out += "crossblock 1";
    end_line("header");
    if (s.size > 0) {
        out += "size ";
        put_number(out, s.size);
        end_line("size");
    }
    if (s.has_weights) {
        out += "weights ";
        put_number(out, s.w1);
        out += ' ';
        put_number(out, s.w2);
        end_line("weights");
    }
    auto write_loop = [&](std::size_t i) {
        const LoopSpec& loop = *loops[i];
        comment_line(i == 0 ? "the outer loop" : "a hole");
        out += "loop";
        end_line("loop");
        l.loop_start[i] = line;
        std::size_t n = loop.points.size();
        l.loop_point[i].assign(n, 0);
        bool back = i < 64 && ((o.reverse_loops >> i) & 1u);
        for (std::size_t k = 0; k < n; ++k) {
            std::size_t j = back ? n - 1 - k : k;
            out += o.indent;
            out += loop.corner.size() > j && loop.corner[j] ? "c " : "p ";
            put_number(out, loop.points[j].x);
            out += ' ';
            put_number(out, loop.points[j].y);
            end_line("vertex");
            l.loop_point[i][j] = line;
        }
        out += "end";
        end_line("end of loop");
        l.loop_end[i] = line;
    };
    auto write_features = [&] {
        for (std::size_t i = 0; i < s.features.size(); ++i) {
            out += "feature";
            end_line("feature");
            l.feature_start[i] = line;
            for (Vec2 p : s.features[i].points) {
                out += o.indent;
                out += "p ";
                put_number(out, p.x);
                out += ' ';
                put_number(out, p.y);
                end_line("feature point");
                l.feature_point[i].push_back(line);
            }
            out += "end";
            end_line("end of feature");
            l.feature_end[i] = line;
        }
    };
    if (o.features_first) write_features();
    std::vector<std::size_t> order;
    for (std::size_t i = 1; i < loops.size(); ++i) order.push_back(i);
    std::size_t at = std::size_t(std::max(0, std::min<int32_t>(o.outer_position, int32_t(order.size()))));
    order.insert(order.begin() + std::ptrdiff_t(at), 0);
    for (std::size_t i : order) write_loop(i);
    if (!o.features_first) write_features();
    for (const MetricSpec& m : s.metric) {
        out += "metric";
        for (double v : {m.at.x, m.at.y, m.h1, m.h2, m.angle_deg}) {
            out += ' ';
            put_number(out, v);
        }
        end_line("metric sample");
    }
    comment_line("end of file");
    if (!o.final_newline) {
        while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
    }
    if (lines) *lines = l;
    return out;
}

}  // namespace cbtest
