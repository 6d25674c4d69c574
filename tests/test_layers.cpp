// The boundary-layer size rule of issue 16: nearest points against brute force, Metric values against an
// independent computation, continuity where the layer ends and round convex corners, intersections with samples
// and other layers, the bad-input table, round trips, the C API, and layered domains meshed under the contract.
#include <doctest/doctest.h>

#include <crossblock.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory_resource>
#include <random>
#include <string>
#include <vector>

#include "domains.hpp"  // before contract_families.hpp, which takes cbtest::Vec2 from it
#include "contract_families.hpp"
#include "geometry/metric.hpp"
#include "geometry/metric_intersection.hpp"
#include "geometry/parse.hpp"
#include "geometry/segment_index.hpp"
#include "layout_run.hpp"
#include "read_domain.hpp"

using crossblock::Domain;
using crossblock::Metric;
using crossblock::MetricValue;
using crossblock::SegmentIndex;
using crossblock::Status;
using crossblock::Vec2;

namespace {

constexpr double kPi = 3.14159265358979323846;
const std::string kHead = "crossblock 1\n";

// A rectangle with an L-shaped hole `wall` (five corners the domain is reflex at, one where it
// is convex, and a smooth vertex at (1.9, 2)) and a feature `cut`.
const std::string kDomain = kHead +
                            "size 0.5\n"
                            "rect 0 0 6 4\n"
                            "loop wall\n  p 2 1\n  p 3.5 1\n  p 3.5 1.8\n  p 2.8 1.8\n  p 2.8 3\n  p 2 3\n  p 1.9 2\nend\n"
                            "feature cut\n  p 4.5 0.5\n  p 5 3\n  p 5.5 3.5\nend\n";

// The nearest point of a polyline, written apart from the library's (parameter from the far
// end), with the distance to the nearest point of any other segment that is not the same point:
// where the two are almost equal the nearest tangent is a tie and the test skips the point.
struct Brute {
    double d = HUGE_VAL, runner_up = HUGE_VAL;
    Vec2 q{0, 0}, tangent{0, 0};
    bool vertex = false;
};

Brute brute_nearest(const std::vector<Vec2>& v, Vec2 p) {
    Brute best;
    std::vector<Brute> all;
    for (std::size_t i = 0; i < v.size(); ++i) {
        const Vec2 a = v[i], b = v[(i + 1) % v.size()];
        const double dx = a.x - b.x, dy = a.y - b.y, l2 = dx * dx + dy * dy;
        const double s = std::clamp(((p.x - b.x) * dx + (p.y - b.y) * dy) / l2, 0.0, 1.0);
        Brute c;
        c.q = {b.x + s * dx, b.y + s * dy};
        c.d = std::hypot(p.x - c.q.x, p.y - c.q.y);
        c.tangent = {b.x - a.x, b.y - a.y};
        c.vertex = s == 0 || s == 1;
        all.push_back(c);
        if (c.d < best.d) best = c;
    }
    for (const Brute& c : all)
        if (std::hypot(c.q.x - best.q.x, c.q.y - best.q.y) > 1e-9) best.runner_up = std::min(best.runner_up, c.d);
    return best;
}

// Whether p is inside the polygon v (crossing number): the test's points in a hole are no domain's.
bool inside_polygon(const std::vector<Vec2>& v, Vec2 p) {
    bool in = false;
    for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++)
        if ((v[i].y > p.y) != (v[j].y > p.y) && p.x < v[j].x + (p.y - v[j].y) * (v[i].x - v[j].x) / (v[i].y - v[j].y))
            in = !in;
    return in;
}

std::vector<Vec2> loop_of(const Domain& d, std::size_t i) {
    return std::vector<Vec2>(d.loops[i].points.begin(), d.loops[i].points.end());
}

double brute_polyline_distance(const std::vector<Vec2>& v, bool closed, Vec2 p) {
    double best = HUGE_VAL;
    const std::size_t n = closed ? v.size() : v.size() - 1;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec2 a = v[i], b = v[(i + 1) % v.size()];
        const double dx = b.x - a.x, dy = b.y - a.y;
        const double t = std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
        best = std::min(best, std::hypot(p.x - a.x - t * dx, p.y - a.y - t * dy));
    }
    return best;
}

// The layer rule as docs/geometry-format.md states it, on its own, over every segment of the
// wall (which the domain has on its left): each segment within reach sets a size across it where
// p's nearest point on it is inside it, or is an end past which the wall goes on (the domain's
// angle there below 180 or at least 225 degrees); any other vertex sets one across the direction
// to it where p is nearest to it on both its segments. A size is h1 + (g - 1) d for d < t, then linear from h1 + (g - 1) t to the
// isotropic size h over w = max(t, (h at the wall point - that size) / max(g - 1, 0.2)).
struct Constraint {
    double across, angle;
};

std::vector<Constraint> brute_layer(const std::vector<Vec2>& v, double h1, double g, double t, double h_here,
                                    double h_wall, Vec2 p) {
    std::vector<Constraint> out;
    const std::size_t n = v.size();
    auto goes_on = [&](std::size_t i) {  // at vertex i: the interior angle below 180 or at least 225 degrees
        const Vec2 a = v[(i + n - 1) % n], b = v[i], c = v[(i + 1) % n];
        const double ux = b.x - a.x, uy = b.y - a.y, wx = c.x - b.x, wy = c.y - b.y;
        const double interior = kPi - std::atan2(ux * wy - uy * wx, ux * wx + uy * wy);
        return interior < kPi || interior >= 1.25 * kPi;
    };
    const double last = h1 + (g - 1) * t;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec2 a = v[i], b = v[(i + 1) % n];
        const double dx = a.x - b.x, dy = a.y - b.y;
        const double s = std::clamp(((p.x - b.x) * dx + (p.y - b.y) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
        const Vec2 q{b.x + s * dx, b.y + s * dy};
        const double d = std::hypot(p.x - q.x, p.y - q.y);
        Vec2 along{-dx, -dy};
        if (s == 1 && !goes_on(i)) continue;  // at a, its fan: the segment before has it
        if (s == 0 && !goes_on((i + 1) % n)) {
            const Vec2 c = v[(i + 2) % n];
            if ((p.x - b.x) * (c.x - b.x) + (p.y - b.y) * (c.y - b.y) > 0) continue;  // not in b's fan
            if (d > 0) along = {p.y - b.y, -(p.x - b.x)};  // either sense: the angle is modulo pi
        }
        double across;
        if (d < t) {
            across = h1 + (g - 1) * d;
        } else {
            const double w = std::max(t, (h_wall - last) / std::max(g - 1, 0.2));
            if (d >= t + w) continue;
            across = last + (h_here - last) * (d - t) / w;
        }
        if (across < h_here) out.push_back({across, std::atan2(along.y, along.x)});
    }
    return out;
}

// Angles a and b agree as directions (modulo pi).
double direction_gap(double a, double b) {
    const double r = std::remainder(a - b, kPi);
    return std::fabs(r);
}

// |u|_M for a metric value: the length of u in target sizes.
double metric_norm(const MetricValue& m, Vec2 u) {
    const double phi = std::atan2(u.y, u.x) - m.angle, l = std::hypot(u.x, u.y);
    const double c = std::cos(phi) / m.h1, s = std::sin(phi) / m.h2;
    return l * std::sqrt(c * c + s * s);
}

}  // namespace

TEST_CASE("layers: the nearest point on the index is brute force's, at its distance, on its segment") {
    std::mt19937_64 rng(161);
    std::uniform_real_distribution<double> unit(0, 1);
    std::pmr::monotonic_buffer_resource arena;
    for (int trial = 0; trial < 40; ++trial) {
        CAPTURE(trial);
        const double scale = std::pow(10.0, 4 * unit(rng) - 2);
        const int n = 2 + int(unit(rng) * 300);
        std::vector<Vec2> v{{0, 0}};
        for (int i = 0; i < n; ++i) {
            const double a = 2 * kPi * unit(rng);
            v.push_back({v.back().x + 0.05 * scale * std::cos(a), v.back().y + 0.05 * scale * std::sin(a)});
        }
        SegmentIndex index(&arena);
        for (std::size_t i = 0; i + 1 < v.size(); ++i) index.add(v[i], v[i + 1]);
        index.build();
        for (int q = 0; q < 200; ++q) {
            const Vec2 p{scale * (2 * unit(rng) - 1), scale * (2 * unit(rng) - 1)};
            const crossblock::NearestOnSegments got = index.nearest(p);
            REQUIRE(got.segment >= 0);
            const double want = brute_polyline_distance(v, false, p);
            CHECK(got.distance == index.distance(p));
            CHECK(std::fabs(got.distance - want) <= 1e-12 * want + 1e-300);
            // The point is where the distance says, on the segment it names.
            const Vec2 a = v[std::size_t(got.segment)], b = v[std::size_t(got.segment) + 1];
            CHECK(std::fabs(std::hypot(p.x - got.point.x, p.y - got.point.y) - got.distance) <= 1e-12 * scale);
            CHECK(std::fabs((got.point.x - a.x) * (b.y - a.y) - (got.point.y - a.y) * (b.x - a.x)) <= 1e-9 * scale * scale);
            CHECK(got.tangent.x == b.x - a.x);
            CHECK(got.tangent.y == b.y - a.y);
        }
    }
    SegmentIndex none(&arena);
    none.build();
    CHECK(none.nearest({1, 1}).segment == -1);
}

TEST_CASE("layers: the metric is the layer rule, computed apart, at random points near an L-shaped wall") {
    // Rates 1 (a layer of even cells, ended by the handover) to 1.5; thick and thin layers.
    const double cases[][3] = {{0.01, 1.2, 0.3}, {0.02, 1.0, 0.1}, {0.005, 1.5, 0.05}, {0.05, 1.1, 1.0}};
    std::mt19937_64 rng(16);
    int inside = 0, handover = 0, outside = 0, fans = 0, corners = 0;
    for (const auto& c : cases) {
        const double h1 = c[0], g = c[1], t = c[2];
        CAPTURE(h1);
        CAPTURE(g);
        CAPTURE(t);
        Domain d(std::pmr::new_delete_resource());
        const std::string text = kDomain + "grade wall 0.1 1.3\nlayer wall " + std::to_string(h1) + " " +
                                 std::to_string(g) + " " + std::to_string(t) + "\n";
        const cbtest::Outcome read = cbtest::read_into(d, text);
        REQUIRE_MESSAGE(read.ok, read.message);
        REQUIRE(d.layers.size() == 1);
        CHECK(d.layers[0].loop == 1);
        const Metric metric(d);
        CHECK(!metric.uniform());
        const std::vector<Vec2> wall = loop_of(d, 1);
        std::uniform_real_distribution<double> x(1.2, 4.3), y(0.2, 3.8), unit(0, 1);
        for (int i = 0; i < 3000; ++i) {
            const Vec2 p{x(rng), y(rng)};
            const Brute n = brute_nearest(wall, p);
            if (n.d == 0 || inside_polygon(wall, p)) continue;  // in the hole: no domain's
            const double iso = std::min(0.5, 0.1 + 0.3 * n.d);
            const std::vector<Constraint> rules = brute_layer(wall, h1, g, t, iso, 0.1, p);
            const MetricValue m = metric.at(p);
            INFO("p = (" << p.x << ", " << p.y << "), d = " << n.d << ", " << rules.size() << " sizes");
            if (rules.empty()) {
                ++outside;
                CHECK(std::fabs(m.h1 - iso) <= 1e-12 * iso);
                CHECK(std::fabs(m.h2 - iso) <= 1e-12 * iso);
                continue;
            }
            CHECK(metric.size_at(p) == m.h2);
            if (rules.size() == 1) {
                (n.d < t ? inside : handover) += 1;
                fans += n.vertex;
                CHECK(std::fabs(m.h1 - iso) <= 1e-12 * iso);
                CHECK(std::fabs(m.h2 - rules[0].across) <= 1e-9 * rules[0].across);
                CHECK(direction_gap(m.angle, rules[0].angle) <= 1e-9);
                continue;
            }
            // Several (near the concave corner): no larger than any in every direction, and touching one.
            ++corners;
            std::vector<MetricValue> balls{{iso, iso, 0}};
            for (const Constraint& r : rules) balls.push_back({iso, r.across, r.angle});
            double least = HUGE_VAL;
            for (int s = 0; s < 1440; ++s) {
                const double a = kPi * s / 1440;
                const Vec2 u{std::cos(a), std::sin(a)};
                double most = 0;
                for (const MetricValue& b : balls) most = std::max(most, metric_norm(b, u));
                least = std::min(least, metric_norm(m, u) / most);
            }
            CHECK(least >= 1 - 1e-9);  // no larger than any in every direction
            CHECK(least <= 1.01);
        }
        // On the wall: exactly h1 across, the isotropic size along, the wall's direction.
        // (Within reach of a corner the other side's layer crosses it: h1 may shrink, the wall's tilt shows.)
        const MetricValue on = metric.at({2.5, 1});
        CHECK(std::fabs(on.h2 - h1) <= 1e-5 * h1);
        CHECK(on.h1 <= 0.1);
        CHECK(on.h1 > 1.5 * h1);
        CHECK(direction_gap(on.angle, 0) <= 1e-3);
    }
    CHECK(inside > 100);  // every part of the rule is met
    CHECK(handover > 20);
    CHECK(outside > 100);
    CHECK(fans > 3);
    CHECK(corners > 20);
}

TEST_CASE("layers: the metric is continuous where the layer ends, where the handover ends and round convex corners") {
    Domain d(std::pmr::new_delete_resource());
    REQUIRE(cbtest::read_into(d, kDomain + "grade wall 0.1 1.3\nlayer wall 0.004 1.2 0.2\n").ok);
    const Metric metric(d);
    const std::vector<Vec2> wall = loop_of(d, 1);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> unit(0, 1);
    const double eps = 1e-7;
    double worst_size = 0, worst_angle = 0;
    int pairs = 0;
    for (int i = 0; i < 4000; ++i) {
        // Pairs of points eps apart, anywhere within 0.6 of the wall, the concave corner's bisector too.
        const Vec2 p{1.4 + 2.7 * unit(rng), 0.4 + 3.2 * unit(rng)};
        const double a = 2 * kPi * unit(rng);
        const Vec2 q{p.x + eps * std::cos(a), p.y + eps * std::sin(a)};
        const Brute np = brute_nearest(wall, p);
        if (np.d > 0.6 || np.d < 0.005 || inside_polygon(wall, p) || inside_polygon(wall, q)) continue;
        const MetricValue mp = metric.at(p), mq = metric.at(q);
        worst_size = std::max({worst_size, std::fabs(std::log(mp.h1 / mq.h1)), std::fabs(std::log(mp.h2 / mq.h2))});
        if (mp.h1 > 1.01 * mp.h2) worst_angle = std::max(worst_angle, direction_gap(mp.angle, mq.angle));
        ++pairs;
    }
    CHECK(pairs > 2000);
    // Sizes at most ~1 / 0.004 per unit length in log, directions at most 1 / 0.004 rad per unit: far from a jump.
    CHECK(worst_size <= 300 * eps);
    CHECK(worst_angle <= 300 * eps);
    // Straight out of the wall's middle, across d = T = 0.2 and the handover's end: no step.
    double last = metric.at({2.4, 1 - 1e-9}).h2;
    for (int k = 1; k <= 8000; ++k) {
        const double h2 = metric.at({2.4, 1 - k * 1e-4}).h2;
        CHECK(std::fabs(std::log(h2 / last)) <= 0.3e-4 / 0.004);
        last = h2;
    }
}

TEST_CASE("layers: the intersection of two metrics lies in both, touches each and is the same either way round") {
    std::mt19937_64 rng(12);
    std::uniform_real_distribution<double> unit(0, 1);
    for (int trial = 0; trial < 300; ++trial) {
        CAPTURE(trial);
        auto random_metric = [&] {
            const double h = std::pow(10.0, 3 * unit(rng) - 2);
            const double ratio = trial % 4 == 0 ? 1 : std::pow(10.0, -2 * unit(rng));
            return MetricValue{h, h * ratio, kPi * (unit(rng) - 0.5)};
        };
        const MetricValue a = random_metric(), b = random_metric();
        const MetricValue m = crossblock::intersect(a, b), n = crossblock::intersect(b, a);
        CHECK(m.h1 >= m.h2);
        double least = HUGE_VAL, order_gap = 0;
        for (int s = 0; s < 7200; ++s) {
            const double angle = kPi * s / 7200;
            const Vec2 u{std::cos(angle), std::sin(angle)};
            const double both = std::max(metric_norm(a, u), metric_norm(b, u));
            const double r = metric_norm(m, u) / both;
            order_gap = std::max(order_gap, std::fabs(metric_norm(n, u) / both - r));
            least = std::min(least, r);
        }
        CHECK(least >= 1 - 1e-9);  // no larger than either in any direction
        CHECK(order_gap <= 1e-9);  // the order does not matter
        CHECK(least <= 1 + 1e-3);  // and as large as it can be: it touches their boundary
    }
    // With an isotropic metric: the smaller size on each of the other's axes, exactly.
    const MetricValue i = crossblock::intersect({0.2, 0.2, 0}, {0.5, 0.05, 0.3});
    CHECK(std::fabs(i.h1 - 0.2) <= 1e-12);
    CHECK(std::fabs(i.h2 - 0.05) <= 1e-12);
    CHECK(direction_gap(i.angle, 0.3) <= 1e-12);
}

TEST_CASE("layers: intersected with samples, grades and one another, the metric lies in every rule's") {
    // Two layers on two holes, their grades and an anisotropic sample: in every direction the
    // result is no larger than any rule asks, it touches one, and where no layer acts it is the
    // sample bounded by the grades.
    const std::string text = kHead + "size 0.5\nrect 0 0 8 5\nrect 1 1 2.5 3 left\ncircle 4 2 0.7 40 right\n"
                                     "metric 3 2 0.3 0.06 60\ngrade left 0.1 1.5\ngrade right 0.1 1.5\n"
                                     "layer left 0.01 1.2 0.4\nlayer right 0.02 1.1 0.5\n";
    Domain d(std::pmr::new_delete_resource());
    const cbtest::Outcome read = cbtest::read_into(d, text);
    REQUIRE_MESSAGE(read.ok, read.message);
    const Metric metric(d);
    REQUIRE(metric.layer_count() == 2);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> x(0, 8), y(0, 5);
    int both = 0, no_layer = 0;
    for (int i = 0; i < 2000; ++i) {
        const Vec2 p{x(rng), y(rng)};
        const MetricValue m = metric.at(p);
        const double iso = metric.isotropic_size(p);
        std::vector<MetricValue> rules{{std::min(0.3, iso), std::min(0.06, iso), 60 * kPi / 180}};
        bool seen[2] = {false, false};
        for (std::size_t k = 0; k < 2; ++k)
            metric.for_each_layer_size(k, p, iso, [&](double across, double angle) {
                rules.push_back({iso, across, angle});
                seen[k] = true;
            });
        both += seen[0] && seen[1];
        if (rules.size() == 1) {
            ++no_layer;
            CHECK(std::fabs(m.h1 - rules[0].h1) <= 1e-12 * rules[0].h1);  // (one sample's Shepard weights round)
            CHECK(std::fabs(m.h2 - rules[0].h2) <= 1e-12 * rules[0].h2);
            CHECK(direction_gap(m.angle, rules[0].angle) <= 1e-12);
            continue;
        }
        double least = HUGE_VAL;
        for (int s = 0; s < 1440; ++s) {
            const double a = kPi * s / 1440;
            const Vec2 u{std::cos(a), std::sin(a)};
            double most = 0;
            for (const MetricValue& r : rules) most = std::max(most, metric_norm(r, u));
            least = std::min(least, metric_norm(m, u) / most);
        }
        CHECK(least >= 1 - 1e-9);  // no larger than any rule asks, in every direction
        CHECK(least <= 1.01);  // the result touches some rule's ball: it is not needlessly small
    }
    CHECK(both > 20);  // where both layers and the sample meet
    CHECK(no_layer > 50);
}

namespace {

struct BadLayer {
    const char* what;
    std::string text;
    Status status;
    int line, column;
    const char* message;
};

}  // namespace

TEST_CASE("layers: bad layer statements are refused at their token with their status") {
    const Status P = Status::parse, G = Status::geometry;
    const std::string rect = kHead + "rect 0 0 4 4\n";
    // "layer " puts the name at column 7, "layer loop_0 " h1 at 14, "... 0.1 " g at 18, "... 1.2 " t at 22.
    const std::vector<BadLayer> table = {
        {"no name", rect + "layer\n", P, 3, 6, "expected the name of a loop after 'layer'"},
        {"a number for a name", rect + "layer 1 0.1 1.2 0.5\n", P, 3, 7, "expected the name of a loop, found '1'"},
        {"h1 missing", rect + "layer loop_0\n", P, 3, 13, "expected the layer's first height h1"},
        {"h1 zero", rect + "layer loop_0 0 1.2 0.5\n", G, 3, 14, "the layer's first height h1 must be > 0"},
        {"h1 negative", rect + "layer loop_0 -0.1 1.2 0.5\n", G, 3, 14, "must be > 0, found -0.1"},
        {"h1 nan", rect + "layer loop_0 nan 1.2 0.5\n", P, 3, 14, "finite"},
        {"h1 not a number", rect + "layer loop_0 x 1.2 0.5\n", P, 3, 14, "expected the layer's first height h1"},
        {"g below 1", rect + "layer loop_0 0.1 0.9 0.5\n", G, 3, 18, "the layer's rate g must be >= 1, found 0.9"},
        {"g inf", rect + "layer loop_0 0.1 inf 0.5\n", P, 3, 18, "finite"},
        {"t missing", rect + "layer loop_0 0.1 1.2\n", P, 3, 21, "expected the layer's thickness t"},
        {"t zero", rect + "layer loop_0 0.1 1.2 0\n", G, 3, 22, "the layer's thickness t must be > 0, found 0"},
        {"t negative", rect + "layer loop_0 0.1 1.2 -1\n", G, 3, 22, "thickness t must be > 0"},
        {"token after t", rect + "layer loop_0 0.1 1.2 0.5 x\n", P, 3, 26, "unexpected 'x' after 'layer name h1 g t'"},
        {"inside a loop", kHead + "loop\n  p 0 0\n  layer loop_0 0.1 1.2 0.5\n", P, 4, 3, "'layer' inside the loop"},
        {"unknown name", rect + "layer wal 0.1 1.2 0.5\n", G, 3, 7, "layer 0 names 'wal', which is no loop"},
        {"unknown before its part", kHead + "layer wal 0.1 1.2 0.5\nrect 0 0 4 4 wall\n", G, 2, 7, "names 'wal'"},
        {"a default name a named loop lacks", kHead + "rect 0 0 4 4 wall\nlayer loop_0 0.1 1.2 0.5\n", G, 3, 7,
         "names 'loop_0', which is no loop"},
        {"the second layer's loop missing", rect + "layer loop_0 0.1 1.2 0.5\nlayer loop_1 0.1 1.2 0.5\n", G, 4, 7,
         "layer 1 names 'loop_1'"},
        {"a feature", rect + "feature cut\n  p 1 1\n  p 2 2\nend\nlayer cut 0.1 1.2 0.5\n", G, 7, 7,
         "layer 0 names 'cut', a feature: a boundary layer grows from a loop"},
        {"a default feature name", rect + "feature\n  p 1 1\n  p 2 2\nend\nlayer feature_0 0.1 1.2 0.5\n", G, 7, 7,
         "a feature"},
    };
    for (const BadLayer& row : table) {
        CAPTURE(row.what);
        for (const bool crlf : {false, true}) {
            std::string text = row.text;
            if (crlf)
                for (std::size_t at = text.find('\n'); at != std::string::npos; at = text.find('\n', at + 2))
                    text.replace(at, 1, "\r\n");
            Domain d(std::pmr::new_delete_resource());
            const cbtest::Outcome r = cbtest::read_into(d, text);
            REQUIRE(!r.ok);
            INFO(r.message);
            CHECK(r.status == row.status);
            CHECK(r.where.line == row.line);
            CHECK(r.where.column == row.column);
            CHECK(r.message.find(row.message) != std::string::npos);
            const std::string place = "t.cbg:" + std::to_string(row.line) + ":" + std::to_string(row.column) + ": error: ";
            CHECK(r.message.rfind(place, 0) == 0);
        }
    }
}

TEST_CASE("layers: written back and read again, every layer is the same, bit for bit") {
    std::mt19937_64 rng(44);
    std::uniform_real_distribution<double> unit(0, 1);
    for (int trial = 0; trial < 50; ++trial) {
        CAPTURE(trial);
        // Awkward numbers: 17 digits, tiny and huge, a rate of exactly 1; several layers, one a default name.
        const double h1 = std::pow(10.0, -6 * unit(rng)) * (1 + unit(rng)), t = std::pow(10.0, 3 * unit(rng) - 2);
        const double g = trial % 5 == 0 ? 1.0 : 1 + unit(rng);
        char line[200];
        std::snprintf(line, sizeof line, "layer %s %.17g %.17g %.17g\n", trial % 2 ? "wall" : "loop_0", h1, g, t);
        const std::string text = kHead + (trial % 3 ? std::string(line) : "") + "size 0.5\nrect 0 0 6 4\n" +
                                 "circle 3 2 1 32 wall\n" + line + "layer wall 0.30000000000000004 1 1e-300\n";
        Domain a(std::pmr::new_delete_resource()), b(std::pmr::new_delete_resource());
        const cbtest::Outcome ra = cbtest::read_into(a, text);
        REQUIRE_MESSAGE(ra.ok, ra.message);
        std::pmr::string written(std::pmr::new_delete_resource());
        crossblock::write_cbg(a, written);
        const cbtest::Outcome rb = cbtest::read_into(b, std::string(written));
        REQUIRE_MESSAGE(rb.ok, rb.message);
        REQUIRE(a.layers.size() == b.layers.size());
        REQUIRE(a.layers.size() == (trial % 3 ? 3u : 2u));
        for (std::size_t k = 0; k < a.layers.size(); ++k) {
            CHECK(a.layers[k].name == b.layers[k].name);
            CHECK(std::memcmp(&a.layers[k].h1, &b.layers[k].h1, sizeof(double)) == 0);
            CHECK(std::memcmp(&a.layers[k].rate, &b.layers[k].rate, sizeof(double)) == 0);
            CHECK(std::memcmp(&a.layers[k].thickness, &b.layers[k].thickness, sizeof(double)) == 0);
            CHECK(a.layers[k].loop == b.layers[k].loop);
        }
        // And the text once more is the same text: a fixed point.
        std::pmr::string again(std::pmr::new_delete_resource());
        crossblock::write_cbg(b, again);
        CHECK(again == written);
    }
}

TEST_CASE("layers: the C API adds layers, refuses bad values at the call, features and unknown names at validation") {
    cb_context* ctx = nullptr;
    REQUIRE(cb_context_create(nullptr, nullptr, nullptr, &ctx) == CB_OK);
    cb_geometry* g = nullptr;
    const double outer[] = {0, 0, 6, 0, 6, 4, 0, 4}, hole[] = {2, 1.5, 2, 2.5, 3, 2.5, 3, 1.5}, cut[] = {4, 1, 5, 3};
    REQUIRE(cb_geometry_create(ctx, &g) == CB_OK);
    REQUIRE(cb_geometry_add_loop(g, outer, 4, nullptr) == CB_OK);
    REQUIRE(cb_geometry_add_loop(g, hole, 4, nullptr) == CB_OK);
    REQUIRE(cb_geometry_add_feature(g, cut, 2) == CB_OK);
    CHECK(cb_geometry_add_layer(g, "loop_1", 0, 1.2, 0.5) == CB_ERR_USAGE);
    CHECK(cb_geometry_add_layer(g, "loop_1", 0.01, 0.99, 0.5) == CB_ERR_USAGE);
    CHECK(cb_geometry_add_layer(g, "loop_1", 0.01, 1.2, 0) == CB_ERR_USAGE);
    CHECK(cb_geometry_add_layer(g, "loop_1", 0.01, 1.2, -1) == CB_ERR_USAGE);
    CHECK(cb_geometry_add_layer(g, "loop_1", NAN, 1.2, 0.5) == CB_ERR_USAGE);
    CHECK(cb_geometry_add_layer(g, "loop_1", 0.01, INFINITY, 0.5) == CB_ERR_USAGE);
    CHECK(cb_geometry_add_layer(g, "loop_1", 0.01, 1.2, INFINITY) == CB_ERR_USAGE);
    CHECK(cb_geometry_add_layer(g, nullptr, 0.01, 1.2, 0.5) == CB_ERR_USAGE);
    CHECK(cb_geometry_add_layer(nullptr, "loop_1", 0.01, 1.2, 0.5) == CB_ERR_USAGE);
    REQUIRE(cb_geometry_add_layer(g, "feature_0", 0.01, 1.2, 0.5) == CB_OK);
    CHECK(cb_geometry_validate(g) == CB_ERR_GEOMETRY);
    CHECK(std::string(cb_context_errmsg(ctx)).find("layer 0 names 'feature_0', a feature") != std::string::npos);

    REQUIRE(cb_geometry_create(ctx, &g) == CB_OK);
    REQUIRE(cb_geometry_add_loop(g, outer, 4, nullptr) == CB_OK);
    REQUIRE(cb_geometry_add_loop(g, hole, 4, nullptr) == CB_OK);
    REQUIRE(cb_geometry_add_layer(g, "nope", 0.01, 1.2, 0.5) == CB_OK);
    CHECK(cb_geometry_validate(g) == CB_ERR_GEOMETRY);
    CHECK(std::string(cb_context_errmsg(ctx)).find("layer 0 names 'nope', which is no loop") != std::string::npos);

    REQUIRE(cb_geometry_create(ctx, &g) == CB_OK);
    REQUIRE(cb_geometry_add_loop(g, outer, 4, nullptr) == CB_OK);
    REQUIRE(cb_geometry_add_loop(g, hole, 4, nullptr) == CB_OK);
    REQUIRE(cb_geometry_add_layer(g, "loop_1", 0.01, 1.2, 0.25) == CB_OK);
    REQUIRE(cb_geometry_validate(g) == CB_OK);
    // Renamed, the layered loop keeps its layer.
    REQUIRE(cb_geometry_set_loop_name(g, 1, "wall") == CB_OK);
    const char* text = nullptr;
    REQUIRE(cb_geometry_write(g, &text, nullptr) == CB_OK);
    CHECK(std::string(text).find("\nlayer wall 0.01 1.2 0.25\n") != std::string::npos);
    cb_options options;
    cb_options_init(&options, sizeof options);
    options.until = CB_STAGE_TRIANGULATE;
    cb_result* r = nullptr;
    REQUIRE(cb_decompose(ctx, g, &options, &r) == CB_OK);
    const char* json = nullptr;
    REQUIRE(cb_result_report(r, &json, nullptr) == CB_OK);
    CHECK(std::string(json).find("\"layers\": [{\"name\": \"wall\", \"h1\": 0.01, \"rate\": 1.2, \"thickness\": 0.25}]") !=
          std::string::npos);

    const std::string parsed = kHead + "rect 0 0 1 1\n";
    REQUIRE(cb_geometry_parse(ctx, parsed.data(), parsed.size(), "t.cbg", CB_FORMAT_CBG, &g) == CB_OK);
    CHECK(cb_geometry_add_layer(g, "loop_0", 0.01, 1.2, 0.1) == CB_ERR_USAGE);
    cb_context_destroy(ctx);
}

TEST_CASE("layers: layered domains are meshed under the contract, their first cells thin across the wall") {
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"round hole", kHead + "size 0.12\nrect 0 0 2 2\ncircle 1 1 0.3 wall\ngrade wall 0.03 1.15\nlayer wall 0.004 1.2 0.06\n"},
        {"outer wall", kHead + "size 0.2\nrect 0 0 3 2 box\nlayer box 0.02 1.3 0.15\n"},
    };
    for (const auto& [name, text] : cases) {
        CAPTURE(name);
        cbtest::FamilyTally tally;
        cbtest::run_under_contract(name, text, tally);
        INFO(tally.table(name));
        CHECK(tally.count(cbtest::RunOutcome::ok) == 1);

        cbtest::MeshRun r(text);
        REQUIRE_MESSAGE(r.error.empty(), r.error);
        const std::size_t wall_loop = r.domain.loops.size() - 1;
        const std::vector<Vec2> wall = loop_of(r.domain, wall_loop);
        const double h1 = r.domain.layers[0].h1, along = r.metric->isotropic_size(wall[0]);
        // The quads on the wall away from its corners (where both sides' layers cross): thinner
        // across it than along it, as the layer asks.
        std::vector<Vec2> corners;
        for (const crossblock::Corner& c : r.domain.corners)
            if (std::size_t(c.loop) == wall_loop && !c.added) corners.push_back(wall[std::size_t(c.vertex)]);
        const double reach = 4 * r.domain.layers[0].thickness;
        const crossblock::QuadMesh& q = *r.quads;
        int on_wall = 0, thin = 0;
        for (int32_t k = 0; k < q.quad_count(); ++k) {
            Vec2 v[4];
            for (int s = 0; s < 4; ++s) v[s] = q.vertices[std::size_t(q.quads[std::size_t(4 * k + s)])];
            int touching = 0;
            for (int s = 0; s < 4; ++s) touching += brute_polyline_distance(wall, true, v[s]) < 1e-9;
            if (touching != 2) continue;
            bool near_corner = false;
            for (const Vec2 c : corners) near_corner = near_corner || std::hypot(v[0].x - c.x, v[0].y - c.y) < reach;
            if (near_corner) continue;
            ++on_wall;
            double area = 0;
            for (int s = 0; s < 4; ++s) area += 0.5 * (v[s].x * v[(s + 1) % 4].y - v[(s + 1) % 4].x * v[s].y);
            double height = 0;
            for (int s = 0; s < 4; ++s) height = std::max(height, brute_polyline_distance(wall, true, v[s]));
            thin += height < 0.5 * along && std::fabs(area) / height > height;
        }
        MESSAGE(name << ": " << q.quad_count() << " quads, " << thin << " of " << on_wall
                     << " on the wall thinner across than along (h1 " << h1 << ", along " << along << ")");
        REQUIRE(on_wall > 0);
        CHECK(thin >= 0.9 * on_wall);
    }
}

TEST_CASE("layers: the cross-field follows the wall within the layer") {
    // A round hole in a square: without the layer the crosses turn from the hole's tangent to
    // the square's axes as they go out; with a thick layer they keep to the hole's tangent.
    const std::string base = kHead + "size 0.1\nrect 0 0 2 2\ncircle 1 1 0.3 64 wall\n";
    auto misfit = [&](const std::string& text, double d0, double d1) {
        cbtest::LayoutRun r(text);
        REQUIRE_MESSAGE(r.error.empty(), r.error);
        const crossblock::TriMesh& mesh = *r.mesh;
        const crossblock::CrossField& f = *r.field;
        double sum = 0;
        int n = 0;
        for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
            const Vec2 p = mesh.vertices[v];
            const double d = std::hypot(p.x - 1, p.y - 1) - 0.3;
            if (d < d0 || d > d1) continue;
            const double tangent = std::atan2(p.y - 1, p.x - 1) + 0.5 * kPi;
            sum += std::fabs(std::remainder(f.theta[v] - tangent, 0.5 * kPi));
            ++n;
        }
        REQUIRE(n > 20);
        return sum / n;
    };
    const double plain = misfit(base, 0.15, 0.35), layered = misfit(base + "layer wall 0.01 1.1 0.35\n", 0.15, 0.35);
    MESSAGE("mean |cross - wall tangent| at 0.15 to 0.35 from the hole: " << plain * 180 / kPi << " deg without the layer, "
                                                                          << layered * 180 / kPi << " deg with it");
    CHECK(layered < plain);
    CHECK(layered < 3 * kPi / 180);
}
