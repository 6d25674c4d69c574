// Property tests of domain validation (design §5, §6; paper §4.2 Eq. 10, §7): random valid domains are accepted and measured right, and each kind of damage to them is refused where it was done.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory_resource>
#include <string>
#include <vector>

#include "domains.hpp"
#include "read_domain.hpp"
#include "geometry/domain.hpp"
#include "geometry/parse.hpp"

using crossblock::Domain;
using crossblock::Failure;
using crossblock::Status;
using crossblock::Vec2;
using cbtest::DomainSpec;
using cbtest::LoopSpec;
using cbtest::RenderedLines;
using cbtest::RenderOptions;
using cbtest::Rng;

using cbtest::Outcome;
using cbtest::read_into;

namespace {

constexpr long double kPiL = 3.141592653589793238462643383279502884L;


std::vector<Vec2> points_of(const crossblock::Loop& l) { return {l.points.begin(), l.points.end()}; }

// b is a as a cycle, possibly started elsewhere and possibly run backwards.
bool same_cycle(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
    std::size_t n = a.size();
    if (b.size() != n) return false;
    for (std::size_t shift = 0; shift < n; ++shift)
        for (int dir : {1, -1}) {
            bool all = true;
            for (std::size_t i = 0; i < n && all; ++i) {
                std::size_t j = dir > 0 ? (shift + i) % n : (shift + n - i) % n;
                all = a[i] == b[j];
            }
            if (all) return true;
        }
    return false;
}

// The message format every error must have: "t.cbg:LINE:COL: error: ".
void check_message_prefix(const Outcome& r) {
    std::string prefix = "t.cbg:" + std::to_string(r.where.line) + ":" +
                         std::to_string(r.where.column) + ": error: ";
    CHECK(r.message.compare(0, prefix.size(), prefix) == 0);
}

// Corners against an independent long double computation of every interior angle (Eq. 10):
// a vertex is a corner when it is marked or when round(angle / 90 degrees) != 2; a hole with no
// corner gets exactly one, added, with n = 2. Also: the loops' turns add up to +2 pi for the outer
// loop and -2 pi for each hole, which holds only when normalisation put the domain on the left.
// Returns the sum of (2 - n_c).
int32_t check_corners(const Domain& d) {
    std::vector<std::vector<int32_t>> at(d.loops.size());
    for (std::size_t c = 0; c < d.corners.size(); ++c) {
        const auto& k = d.corners[c];
        REQUIRE(k.loop >= 0);
        REQUIRE(std::size_t(k.loop) < d.loops.size());
        REQUIRE(k.vertex >= 0);
        REQUIRE(std::size_t(k.vertex) < d.loops[std::size_t(k.loop)].points.size());
        at[std::size_t(k.loop)].push_back(int32_t(c));
    }
    int32_t sum = 0;
    for (const auto& k : d.corners) sum += 2 - k.n;
    for (std::size_t li = 0; li < d.loops.size(); ++li) {
        CAPTURE(li);
        const auto p = points_of(d.loops[li]);
        std::vector<int32_t> corner_of(p.size(), -1);
        int32_t added = 0, real = 0;
        for (int32_t c : at[li]) {
            const auto& k = d.corners[std::size_t(c)];
            CHECK(corner_of[std::size_t(k.vertex)] == -1);  // one corner a vertex
            corner_of[std::size_t(k.vertex)] = c;
            if (k.added) ++added; else ++real;
        }
        long double turns = 0;
        for (std::size_t i = 0; i < p.size(); ++i) {
            CAPTURE(i);
            long double angle = cbtest::interior_angle_ld(p, i);
            turns += kPiL - angle;
            long double quarters = angle / (kPiL / 2);
            int32_t n = std::max(1, int32_t(std::lround(quarters)));  // at least a quarter: no cusp
            // Within rounding of a half quarter turn the library may round either way.
            bool sure = std::fabs(std::fabs(quarters - std::floor(quarters)) - 0.5L) > 1e-9L;
            bool marked = d.loops[li].marked_corner[i] != 0;
            int32_t c = corner_of[i];
            if (marked || (sure && n != 2)) {
                REQUIRE(c >= 0);
                const auto& k = d.corners[std::size_t(c)];
                CHECK_FALSE(k.added);
                if (sure) CHECK(k.n == n);
                CHECK(std::fabs((long double)k.angle - angle) < 1e-12L);
            } else if (c >= 0 && !d.corners[std::size_t(c)].added) {
                CHECK_FALSE(sure);  // a corner the reference calls smooth: only at a rounding tie
            }
        }
        long double expect = li == 0 ? 2 * kPiL : -2 * kPiL;
        CHECK(std::fabs(turns - expect) < 1e-9L);
        if (li == 0) CHECK(added == 0);
        else CHECK(added == (real == 0 ? 1 : 0));
        for (int32_t c : at[li])
            if (d.corners[std::size_t(c)].added) CHECK(d.corners[std::size_t(c)].n == 2);
    }
    return sum;
}

// What a valid spec must become: the same loops (outer first, counter-clockwise; holes clockwise),
// features, metric, the area outer - holes, the target size, and consistent corners.
void check_accepted(const DomainSpec& spec, const std::string& text) {
    Domain d(std::pmr::new_delete_resource());
    Outcome r = read_into(d, text);
    INFO(r.message);
    REQUIRE(r.ok);
    REQUIRE(d.loops.size() == 1 + spec.holes.size());
    CHECK(same_cycle(spec.outer.points, points_of(d.loops[0])));
    CHECK(cbtest::shoelace2_ld(points_of(d.loops[0])) > 0);
    std::vector<bool> matched(spec.holes.size(), false);
    for (std::size_t i = 1; i < d.loops.size(); ++i) {
        auto p = points_of(d.loops[i]);
        CHECK(cbtest::shoelace2_ld(p) < 0);
        bool found = false;
        for (std::size_t h = 0; h < spec.holes.size() && !found; ++h)
            if (!matched[h] && same_cycle(spec.holes[h].points, p)) matched[h] = found = true;
        CHECK(found);
    }
    // Marks travel with their points through reversal and reordering.
    for (std::size_t k = 0; k < d.loops[0].points.size(); ++k) {
        Vec2 p = d.loops[0].points[k];
        auto it = std::find(spec.outer.points.begin(), spec.outer.points.end(), p);
        REQUIRE(it != spec.outer.points.end());
        CHECK(d.loops[0].marked_corner[k] == spec.outer.corner[std::size_t(it - spec.outer.points.begin())]);
    }
    REQUIRE(d.features.size() == spec.features.size());
    for (std::size_t f = 0; f < spec.features.size(); ++f) {
        REQUIRE(d.features[f].points.size() == spec.features[f].points.size());
        for (std::size_t k = 0; k < spec.features[f].points.size(); ++k)
            CHECK(d.features[f].points[k] == spec.features[f].points[k]);
    }
    CHECK(d.metric.size() == spec.metric.size());

    long double area = cbtest::spec_area_ld(spec);
    REQUIRE(area > 0);
    CHECK(std::fabs((long double)d.area - area) <= 1e-9L * area);

    if (spec.size > 0) {
        CHECK(d.target_size == spec.size);
    } else {
        double x0 = HUGE_VAL, y0 = HUGE_VAL, x1 = -HUGE_VAL, y1 = -HUGE_VAL;
        auto grow = [&](Vec2 p) {
            x0 = std::min(x0, p.x); y0 = std::min(y0, p.y);
            x1 = std::max(x1, p.x); y1 = std::max(y1, p.y);
        };
        for (const LoopSpec* l : spec.loops()) for (Vec2 p : l->points) grow(p);
        for (const auto& f : spec.features) for (Vec2 p : f.points) grow(p);
        CHECK(d.target_size == doctest::Approx(std::hypot(x1 - x0, y1 - y0) / 20).epsilon(1e-15));
    }
    check_corners(d);
}

RenderOptions random_render(Rng& rng, const DomainSpec& spec) {
    RenderOptions o;
    o.reverse_loops = rng.next();
    o.outer_position = rng.between(0, int32_t(spec.holes.size()));
    o.features_first = rng.chance(0.5);
    o.comments = rng.chance(0.2);
    o.crlf = rng.chance(0.2);
    o.indent = rng.chance(0.5) ? "  " : "\t";
    return o;
}

// A similar copy at a random scale in 1e-6 .. 1e6, turned and moved by up to 50 of its sizes.
DomainSpec random_similar(Rng& rng, const DomainSpec& s) {
    double scale = std::pow(10.0, rng.uniform(-6, 6));
    return cbtest::transformed(s, scale, rng.uniform(0, 2 * cbtest::kTestPi),
                               {scale * rng.uniform(-50, 50), scale * rng.uniform(-50, 50)});
}

// Distance from a loop's centre to its nearest edge: the disc there is inside the loop.
double inscribed(const LoopSpec& l) {
    double r = HUGE_VAL;
    for (std::size_t i = 0; i < l.points.size(); ++i)
        r = std::min(r, cbtest::segment_distance(l.centre, l.points[i], l.points[(i + 1) % l.points.size()]));
    return r;
}

// Renders, reads, and requires a geometry error whose line lies in [first, last].
Outcome require_rejected(const std::string& text, int32_t first, int32_t last) {
    Domain d(std::pmr::new_delete_resource());
    Outcome r = read_into(d, text);
    INFO(text);
    INFO(r.message);
    REQUIRE_FALSE(r.ok);
    CHECK(r.status == Status::geometry);
    CHECK(r.where.line >= first);
    CHECK(r.where.line <= last);
    check_message_prefix(r);
    return r;
}

}  // namespace

TEST_CASE("500 random domains with holes and features, and similar copies of them, are accepted and measured") {
    int holes = 0, features = 0, marks = 0, smooth_holes = 0;
    for (uint64_t seed = 1; seed <= 500; ++seed) {
        CAPTURE(seed);
        Rng rng(seed);
        DomainSpec spec = cbtest::random_domain(rng);
        holes += int(spec.holes.size());
        features += int(spec.features.size());
        for (auto c : spec.outer.corner) marks += c;
        check_accepted(spec, cbtest::render_cbg(spec, random_render(rng, spec)));
        DomainSpec copy = random_similar(rng, spec);
        check_accepted(copy, cbtest::render_cbg(copy, random_render(rng, copy)));

        // Regular-polygon holes are smooth: each must have received its pi corner.
        Domain d(std::pmr::new_delete_resource());
        REQUIRE(read_into(d, cbtest::render_cbg(spec)).ok);
        for (std::size_t i = 1; i < d.loops.size(); ++i) {
            bool any_real = false;
            for (const auto& c : d.corners) any_real |= (c.loop == int32_t(i) && !c.added);
            smooth_holes += any_real ? 0 : 1;
        }
    }
    // The family is what it claims to be.
    CHECK(holes > 500);
    CHECK(features > 400);
    CHECK(marks > 100);
    CHECK(smooth_holes > 50);
}

TEST_CASE("rectangles with rectangular holes: outer n_c = 1, hole n_c = 3, exact area, sum of (2 - n_c) = 4 chi") {
    for (uint64_t seed = 1; seed <= 200; ++seed) {
        CAPTURE(seed);
        Rng rng(1000 + seed);
        DomainSpec spec = cbtest::random_rect_domain(rng);
        Domain d(std::pmr::new_delete_resource());
        Outcome r = read_into(d, cbtest::render_cbg(spec, random_render(rng, spec)));
        INFO(r.message);
        REQUIRE(r.ok);
        // Coordinates on a 1/64 grid make every product and sum here exact.
        double area = (spec.outer.points[2].x - spec.outer.points[0].x) *
                      (spec.outer.points[2].y - spec.outer.points[0].y);
        for (const LoopSpec& h : spec.holes)
            area -= (h.points[2].x - h.points[0].x) * (h.points[2].y - h.points[0].y);
        CHECK(d.area == area);
        REQUIRE(d.corners.size() == 4 * (1 + spec.holes.size()));
        for (const auto& c : d.corners) {
            CHECK_FALSE(c.added);
            CHECK(c.n == (c.loop == 0 ? 1 : 3));
        }
        int32_t chi = 1 - int32_t(spec.holes.size());
        CHECK(check_corners(d) == 4 * chi);
    }
}

TEST_CASE("rectilinear skylines with holes: every vertex a corner, sum of (2 - n_c) = 4 chi") {
    for (uint64_t seed = 1; seed <= 200; ++seed) {
        CAPTURE(seed);
        Rng rng(2000 + seed);
        DomainSpec spec = cbtest::random_skyline_domain(rng);
        if (seed % 2 == 0) spec = cbtest::transformed(spec, 0.001, cbtest::kTestPi / 2, {5, -7});
        Domain d(std::pmr::new_delete_resource());
        Outcome r = read_into(d, cbtest::render_cbg(spec, random_render(rng, spec)));
        INFO(r.message);
        REQUIRE(r.ok);
        std::size_t vertices = 0;
        for (const auto& l : d.loops) vertices += l.points.size();
        CHECK(d.corners.size() == vertices);
        int32_t re_entrant_outer = 0;
        for (const auto& c : d.corners) {
            if (c.loop == 0) {
                CHECK((c.n == 1 || c.n == 3));
                re_entrant_outer += c.n == 3;
            } else {
                CHECK(c.n == 3);
            }
        }
        // A rectilinear loop has four more convex than re-entrant corners.
        CHECK(int32_t(d.loops[0].points.size()) == 4 + 2 * re_entrant_outer);
        CHECK(check_corners(d) == 4 * (1 - int32_t(spec.holes.size())));
        long double area = cbtest::spec_area_ld(spec);
        CHECK(std::fabs((long double)d.area - area) <= 1e-12L * area);
    }
}

TEST_CASE("mutation: a hole vertex moved outside the outer loop is refused in that hole") {
    int tested = 0;
    for (uint64_t seed = 1; tested < 200; ++seed) {
        CAPTURE(seed);
        Rng rng(3000 + seed);
        DomainSpec spec = cbtest::random_domain(rng);
        if (spec.holes.empty()) continue;
        LoopSpec& hole = spec.holes.back();  // written last: the later statement of any contact
        std::size_t k = std::size_t(rng.below(int32_t(hole.points.size())));
        Vec2 p = hole.points[k], c = hole.centre;
        double len = std::hypot(p.x - c.x, p.y - c.y);
        // Three units out from a centre within 0.9 of the origin: beyond the outer loop (radius <= 1).
        hole.points[k] = {c.x + 3 * (p.x - c.x) / len, c.y + 3 * (p.y - c.y) / len};
        if (seed % 2 == 0) spec = random_similar(rng, spec);
        RenderOptions o;
        o.features_first = true;
        o.reverse_loops = rng.next();
        RenderedLines lines;
        std::string text = cbtest::render_cbg(spec, o, &lines);
        std::size_t last = spec.holes.size();
        require_rejected(text, lines.loop_start[last], lines.loop_end[last]);
        ++tested;
    }
}

TEST_CASE("mutation: a hole moved onto another hole is refused at one of the two") {
    int tested = 0;
    for (uint64_t seed = 1; tested < 200; ++seed) {
        CAPTURE(seed);
        Rng rng(4000 + seed);
        DomainSpec spec = cbtest::random_domain(rng);
        if (spec.holes.size() < 2) continue;
        // A, the hole that moves, goes last: it holds the later statement of any contact it makes.
        std::swap(spec.holes[std::size_t(rng.below(int32_t(spec.holes.size())))], spec.holes.back());
        std::size_t a = spec.holes.size() - 1;
        std::size_t b = std::size_t(rng.below(int32_t(a)));
        // A's centre onto a vertex of B: B's boundary then runs through A's inside.
        Vec2 to = spec.holes[b].points[std::size_t(rng.below(int32_t(spec.holes[b].points.size())))];
        Vec2 shift{to.x - spec.holes[a].centre.x, to.y - spec.holes[a].centre.y};
        for (Vec2& p : spec.holes[a].points) p = {p.x + shift.x, p.y + shift.y};
        if (seed % 2 == 0) spec = random_similar(rng, spec);
        RenderOptions o;
        o.features_first = true;
        RenderedLines lines;
        std::string text = cbtest::render_cbg(spec, o, &lines);
        Domain d(std::pmr::new_delete_resource());
        Outcome r = read_into(d, text);
        INFO(r.message);
        REQUIRE_FALSE(r.ok);
        CHECK(r.status == Status::geometry);
        // In A, or at the start of B when B ended up nested inside A.
        bool in_a = r.where.line >= lines.loop_start[1 + a] && r.where.line <= lines.loop_end[1 + a];
        bool at_b = r.where.line == lines.loop_start[1 + b];
        CHECK((in_a || at_b));
        check_message_prefix(r);
        ++tested;
    }
}

TEST_CASE("mutation: two swapped consecutive vertices that make a bow-tie are refused in that loop") {
    int tested = 0, outer = 0;
    for (uint64_t seed = 1; tested < 300; ++seed) {
        CAPTURE(seed);
        Rng rng(5000 + seed);
        DomainSpec spec = cbtest::random_domain(rng);
        // The loop to damage goes last, so that it holds the later statement of any contact.
        bool on_outer = spec.holes.empty() || rng.chance(0.5);
        if (!on_outer) std::swap(spec.holes[std::size_t(rng.below(int32_t(spec.holes.size())))], spec.holes.back());
        LoopSpec& loop = on_outer ? spec.outer : spec.holes.back();
        std::size_t n = loop.points.size();
        if (n < 4) continue;
        std::size_t k0 = std::size_t(rng.below(int32_t(n))), k = n;
        for (std::size_t t = 0; t < n && k == n; ++t) {
            std::size_t i = (k0 + t) % n;
            const auto& p = loop.points;
            // After the swap the loop runs p[i-1], p[i+1], p[i], p[i+2]: a bow-tie when the first
            // and third of these segments cross.
            if (cbtest::clearly_cross(p[(i + n - 1) % n], p[(i + 1) % n], p[i], p[(i + 2) % n])) k = i;
        }
        if (k == n) continue;
        std::swap(loop.points[k], loop.points[(k + 1) % n]);
        std::swap(loop.corner[k], loop.corner[(k + 1) % n]);
        if (seed % 2 == 0) spec = random_similar(rng, spec);
        RenderOptions o;
        o.features_first = true;
        o.outer_position = on_outer ? int32_t(spec.holes.size()) : 0;
        o.reverse_loops = rng.next();
        RenderedLines lines;
        std::string text = cbtest::render_cbg(spec, o, &lines);
        std::size_t li = on_outer ? 0 : spec.holes.size();
        Outcome r = require_rejected(text, lines.loop_start[li], lines.loop_end[li]);
        // The new segments may cut another loop before they cross each other.
        bool named = r.message.find("loop is not simple") != std::string::npos ||
                     r.message.find("loops cross") != std::string::npos ||
                     r.message.find("loops touch") != std::string::npos;
        CHECK(named);
        ++tested;
        outer += on_outer;
    }
    CHECK(outer > 50);
    CHECK(outer < 250);
}

TEST_CASE("mutation: a feature point dragged out through the boundary is refused in that feature") {
    int outside = 0, into_hole = 0, swallowed = 0;
    for (uint64_t seed = 1; outside + into_hole + swallowed < 300; ++seed) {
        CAPTURE(seed);
        Rng rng(6000 + seed);
        DomainSpec spec = cbtest::random_domain(rng);
        if (spec.features.empty()) continue;
        auto& f = spec.features.back();  // written last: the later statement of any contact
        std::size_t k = std::size_t(rng.below(int32_t(f.points.size())));
        int how = rng.below(3);
        if (how > 0 && spec.holes.empty()) how = 0;
        const LoopSpec* hole = spec.holes.empty() ? nullptr
                             : &spec.holes[std::size_t(rng.below(int32_t(spec.holes.size())))];
        if (how == 0) {
            // Out past the outer loop, whose radius is at most 1.
            Vec2 p = f.points[k];
            double len = std::hypot(p.x, p.y);
            f.points[k] = len > 1e-3 ? Vec2{1.5 * p.x / len, 1.5 * p.y / len} : Vec2{1.5, 0};
        } else if (how == 1) {
            f.points[k] = hole->centre;  // inside the hole, through its boundary
        } else {
            // The whole feature shrunk into the hole: it crosses nothing, but lies outside the domain.
            double s = 0.5 * inscribed(*hole) / f.radius;
            for (Vec2& p : f.points)
                p = {hole->centre.x + s * (p.x - f.centre.x), hole->centre.y + s * (p.y - f.centre.y)};
        }
        if (seed % 2 == 0) spec = random_similar(rng, spec);
        RenderOptions o;
        o.reverse_loops = rng.next();
        o.outer_position = rng.between(0, int32_t(spec.holes.size()));
        RenderedLines lines;
        std::string text = cbtest::render_cbg(spec, o, &lines);
        std::size_t fi = spec.features.size() - 1;
        Outcome r = require_rejected(text, lines.feature_start[fi], lines.feature_end[fi]);
        if (how == 2) {
            CHECK(r.where.line == lines.feature_start[fi]);
            CHECK(r.message.find("feature lies outside the domain") != std::string::npos);
            ++swallowed;
        } else {
            // Crossing the boundary, or another feature on the way out: both are this feature's segment.
            CHECK(r.message.find("feature segment from line") != std::string::npos);
            ++(how == 0 ? outside : into_hole);
        }
    }
    CHECK(outside > 50);
    CHECK(into_hole > 50);
    CHECK(swallowed > 50);
}

TEST_CASE("mutation: a duplicated vertex is refused at the line of the second copy") {
    int loops = 0, features = 0;
    for (uint64_t seed = 1; loops + features < 300; ++seed) {
        CAPTURE(seed);
        Rng rng(7000 + seed);
        DomainSpec spec = cbtest::random_domain(rng);
        RenderOptions o = random_render(rng, spec);
        bool on_feature = !spec.features.empty() && rng.chance(0.3);
        std::size_t which = 0, k = 0;
        if (on_feature) {
            which = std::size_t(rng.below(int32_t(spec.features.size())));
            auto& p = spec.features[which].points;
            k = std::size_t(rng.below(int32_t(p.size())));
            p.insert(p.begin() + std::ptrdiff_t(k) + 1, p[k]);
        } else {
            which = std::size_t(rng.below(int32_t(spec.holes.size()) + 1));  // 0: the outer loop
            LoopSpec& l = which == 0 ? spec.outer : spec.holes[which - 1];
            k = std::size_t(rng.below(int32_t(l.points.size())));
            l.points.insert(l.points.begin() + std::ptrdiff_t(k) + 1, l.points[k]);
            l.corner.insert(l.corner.begin() + std::ptrdiff_t(k) + 1, uint8_t(0));
        }
        if (seed % 2 == 0) spec = random_similar(rng, spec);
        RenderedLines lines;
        std::string text = cbtest::render_cbg(spec, o, &lines);
        // Whichever way the loop was written, the error is at the copy that comes second.
        const auto& at = on_feature ? lines.feature_point[which] : lines.loop_point[which];
        int32_t line = std::max(at[k], at[k + 1]);
        Outcome r = require_rejected(text, line, line);
        CHECK(r.message.find("repeats the one before it") != std::string::npos);
        ++(on_feature ? features : loops);
    }
    CHECK(features > 30);
}

TEST_CASE("geometry built by calls is named by loop and vertex, without a line") {
    // No text: messages name indices, and the location stays 'none' (line 0, offset -1).
    Domain d(std::pmr::new_delete_resource());
    d.name = "api";
    auto* m = std::pmr::new_delete_resource();
    d.loops.emplace_back(m);
    for (Vec2 p : {Vec2{0, 0}, Vec2{1, 0}, Vec2{1, 0}, Vec2{0, 1}}) {
        d.loops[0].points.push_back(p);
        d.loops[0].marked_corner.push_back(0);
        d.loops[0].where.push_back({});
    }
    try {
        crossblock::validate_domain(d);
        FAIL("a repeated vertex was accepted");
    } catch (const Failure& f) {
        CHECK(f.status() == Status::geometry);
        CHECK(f.where().line == 0);
        CHECK(f.where().offset == -1);
        CHECK(std::string(f.message()) == "api: error: vertex at loop 0 vertex 2 repeats the one before it");
    }
}

TEST_CASE("validation is deterministic and idempotent") {
    // Validating twice changes nothing: normalised input is a fixed point.
    for (uint64_t seed = 1; seed <= 50; ++seed) {
        CAPTURE(seed);
        Rng rng(8000 + seed);
        DomainSpec spec = cbtest::random_domain(rng);
        std::string text = cbtest::render_cbg(spec, random_render(rng, spec));
        Domain a(std::pmr::new_delete_resource());
        REQUIRE(read_into(a, text).ok);
        std::vector<Vec2> before = points_of(a.loops[0]);
        double area = a.area;
        std::size_t corners = a.corners.size();
        crossblock::validate_domain(a);
        CHECK(points_of(a.loops[0]) == before);
        CHECK(a.area == area);
        CHECK(a.corners.size() == corners);
    }
}

TEST_CASE("tiny and huge domains: the same decisions as at unit scale") {
    // The predicates are exact at any scale, so nothing else may depend on the size of the
    // numbers: not the choice of the outer loop (written last here), not the corners.
    int tested = 0;
    for (uint64_t seed = 1; seed <= 100; ++seed) {
        CAPTURE(seed);
        Rng rng(9000 + seed);
        DomainSpec spec = cbtest::random_domain(rng);
        if (spec.holes.empty()) continue;
        for (double scale : {1e-200, 0x1p-500, 1e140}) {
            CAPTURE(scale);
            DomainSpec s = cbtest::transformed(spec, scale, rng.uniform(0, 2 * cbtest::kTestPi), {0, 0});
            s.metric.clear();  // metric sizes of 1e-203 are fine, but keep the text short
            RenderOptions o;
            o.outer_position = int32_t(s.holes.size());
            o.reverse_loops = rng.next();
            Domain d(std::pmr::new_delete_resource());
            Outcome r = read_into(d, cbtest::render_cbg(s, o));
            INFO(r.message);
            REQUIRE(r.ok);
            CHECK(same_cycle(s.outer.points, points_of(d.loops[0])));
            check_corners(d);
            // 1e-400 is below the double range: only there may the area be lost.
            long double area = cbtest::spec_area_ld(s);
            if (scale > 1e-160) CHECK(std::fabs((long double)d.area - area) <= 1e-9L * area);
            ++tested;
        }
    }
    CHECK(tested > 150);
}

TEST_CASE("a tiny loop folding back on itself is refused as a fold") {
    // The edges (0,0) -> (2e-200,0) -> (1e-200,0) fold back: their dot product, 1e-400, is below
    // the double range, so the fold must be seen by signs, not by multiplying.
    const std::string text =
        "crossblock 1\nloop\n  p 0 0\n  p 2e-200 0\n  p 1e-200 0\n  p 1e-200 1e-200\nend\n";
    Domain d(std::pmr::new_delete_resource());
    Outcome r = read_into(d, text);
    INFO(r.message);
    REQUIRE_FALSE(r.ok);
    CHECK(r.status == Status::geometry);
    CHECK(r.where.line == 4);
    CHECK(r.where.column == 3);
    CHECK(r.message.find("overlaps its segment from line 3") != std::string::npos);
}

TEST_CASE("a needle-sharp spike keeps its tiny corner angle, whatever the scale") {
    // The angle is measured between the edges leaving the vertex, not as pi minus a turn
    // that rounds to pi, so it stays > 0 and its n_c is 0.
    for (double scale : {1e-6, 1.0, 1e6}) {
        CAPTURE(scale);
        Domain d(std::pmr::new_delete_resource());
        d.name = "spike.cbg";
        char text[160];
        std::snprintf(text, sizeof text, "crossblock 1\nloop\n  p 0 0\n  p %.17g 0\n  p 0 %.17g\nend\n",
                      10 * scale, 1e-14 * scale);
        crossblock::parse_cbg(d, text, std::strlen(text));
        crossblock::validate_domain(d);
        REQUIRE(d.corners.size() == 3);
        for (const crossblock::Corner& c : d.corners) {
            CHECK(c.angle > 0);
            CHECK(c.angle < 2 * 3.14159265358979323846);
        }
        // The vertex at (10 s, 0) has an angle of about 1e-15 radians.
        const crossblock::Corner& tip = d.corners[1];
        CHECK(tip.angle == doctest::Approx(1e-15).epsilon(1e-3));
        CHECK(tip.n == 1);  // Eq. 10 gives 0; a block corner needs at least one quarter
    }
}
