// The grade size rule of issue 16: the segment index's distances against brute force, Metric values against
// h = min(size, H + (G - 1) d) and against samples, the C API, and a graded domain meshed under the contract.
#include <doctest/doctest.h>

#include <crossblock.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <memory_resource>
#include <random>
#include <string>
#include <vector>

#include "domains.hpp"  // before contract_families.hpp, which takes cbtest::Vec2 from it
#include "contract_families.hpp"
#include "geometry/metric.hpp"
#include "geometry/segment_index.hpp"
#include "layout_run.hpp"
#include "read_domain.hpp"

using crossblock::Domain;
using crossblock::Metric;
using crossblock::SegmentIndex;
using crossblock::Vec2;

namespace {

// Written apart from the library's (parameter along the segment by the other end), so that the
// two can disagree when one is wrong.
double brute_segment_distance(Vec2 p, Vec2 a, Vec2 b) {
    const double dx = a.x - b.x, dy = a.y - b.y, l2 = dx * dx + dy * dy;
    if (l2 == 0) return std::hypot(p.x - a.x, p.y - a.y);
    const double s = std::clamp(((p.x - b.x) * dx + (p.y - b.y) * dy) / l2, 0.0, 1.0);
    return std::hypot(p.x - (b.x + s * dx), p.y - (b.y + s * dy));
}

double brute_distance(const std::vector<Vec2>& v, bool closed, Vec2 p) {
    double best = HUGE_VAL;
    const std::size_t n = closed ? v.size() : v.size() - 1;
    for (std::size_t i = 0; i < n; ++i) best = std::min(best, brute_segment_distance(p, v[i], v[(i + 1) % v.size()]));
    return best;
}

std::vector<Vec2> polyline_of(const Domain& d, bool feature, std::size_t index) {
    const auto& points = feature ? d.features[index].points : d.loops[index].points;
    return std::vector<Vec2>(points.begin(), points.end());
}

const std::string kHead = "crossblock 1\n";

// A rectangle with a square hole named `wall` and a feature `cut`: three parts to grade.
const std::string kDomain = kHead +
                            "size 0.5\n"
                            "rect 0 0 6 4\n"
                            "loop wall\n  p 2 1.5\n  p 3 1.5\n  p 3 2.5\n  p 2 2.5\nend\n"
                            "feature cut\n  p 4 0.5\n  p 5 3\n  p 5.5 3.5\nend\n";

}  // namespace

TEST_CASE("grades: the segment index gives brute force's nearest distance on random polylines and points") {
    std::mt19937_64 rng(16);
    std::uniform_real_distribution<double> unit(0, 1);
    std::pmr::monotonic_buffer_resource arena;
    for (int trial = 0; trial < 60; ++trial) {
        CAPTURE(trial);
        // A random walk, some of it long and some flat, at scales from 1e-3 to 1e3.
        const double scale = std::pow(10.0, 6 * unit(rng) - 3);
        const int n = 1 + int(unit(rng) * (trial % 3 == 0 ? 2000 : 60));
        const bool flat = trial % 7 == 0;
        std::vector<Vec2> v{{scale * unit(rng), flat ? 0.5 * scale : scale * unit(rng)}};
        for (int i = 0; i < n; ++i) {
            const double step = scale * (unit(rng) < 0.1 ? 0.5 : 0.02), a = 2 * M_PI * unit(rng);
            v.push_back({v.back().x + step * std::cos(a), flat ? v.back().y : v.back().y + step * std::sin(a)});
        }
        SegmentIndex index(&arena);
        for (std::size_t i = 0; i + 1 < v.size(); ++i) index.add(v[i], v[i + 1]);
        index.build();
        for (int q = 0; q < 300; ++q) {
            // Mostly near the walk, some far outside its box.
            const double reach = q % 10 == 0 ? 20 * scale : 1.5 * scale;
            const Vec2 p{v[0].x + reach * (2 * unit(rng) - 1), v[0].y + reach * (2 * unit(rng) - 1)};
            const double want = brute_distance(v, false, p), got = index.distance(p);
            INFO("p = (" << p.x << ", " << p.y << ")");
            CHECK(std::fabs(got - want) <= 1e-12 * want + 1e-300);
        }
    }
    SegmentIndex none(&arena);
    none.build();
    CHECK(none.distance({0, 0}) == HUGE_VAL);
}

TEST_CASE("grades: the metric is min(size, H + (G - 1) d) with d the exact distance to the graded part") {
    Domain d(std::pmr::new_delete_resource());
    REQUIRE(cbtest::read_into(d, kDomain + "grade wall 0.1 1.2\n").ok);
    REQUIRE(d.grades.size() == 1);
    CHECK(d.grades[0].part == 1);
    CHECK(!d.grades[0].feature);
    const Metric metric(d);
    CHECK(!metric.uniform());
    const std::vector<Vec2> wall = polyline_of(d, false, 1);
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> x(-1, 7), y(-1, 5);
    int graded = 0;
    for (int i = 0; i < 2000; ++i) {
        const Vec2 p{x(rng), y(rng)};
        const double want = std::min(0.5, 0.1 + 0.2 * brute_distance(wall, true, p));
        graded += want < 0.5;
        const crossblock::MetricValue m = metric.at(p);
        CHECK(std::fabs(m.h1 - want) <= 1e-12 * want);
        CHECK(m.h2 == m.h1);
        CHECK(metric.size_at(p) == m.h1);
    }
    CHECK(graded > 100);  // the grade is felt, and so is the size beyond it
    CHECK(graded < 1900);
    CHECK(metric.at({2.5, 1.5}).h1 == 0.1);  // on the wall: exactly H
    // Without the grade the same domain is uniform.
    Domain plain(std::pmr::new_delete_resource());
    REQUIRE(cbtest::read_into(plain, kDomain).ok);
    CHECK(Metric(plain).uniform());
    CHECK(Metric(plain).at({2.5, 1.5}).h1 == 0.5);
}

TEST_CASE("grades: several grades and the size give their least; a grade before its part and on default names") {
    Domain d(std::pmr::new_delete_resource());
    // Size 0.3 wins where the three grades (one before its part, one on a default name) exceed it.
    std::string body = kDomain.substr(kHead.size());
    body.replace(body.find("size 0.5"), 8, "size 0.3");
    const std::string text = kHead + "grade cut 0.05 1.5\ngrade loop_0 0.2 1.1\n" + body + "grade wall 0.1 1.4\n";
    const cbtest::Outcome read = cbtest::read_into(d, text);
    REQUIRE_MESSAGE(read.ok, read.message);
    REQUIRE(d.grades.size() == 3);
    CHECK(d.grades[0].feature);
    CHECK(d.grades[1].part == 0);
    const Metric metric(d);
    const std::vector<Vec2> outer = polyline_of(d, false, 0), wall = polyline_of(d, false, 1),
                            cut = polyline_of(d, true, 0);
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<double> x(0, 6), y(0, 4);
    int won[4] = {0, 0, 0, 0};  // which rule gave the size: size, outer, wall, cut
    for (int i = 0; i < 3000; ++i) {
        const Vec2 p{x(rng), y(rng)};
        const double rules[4] = {0.3, 0.2 + 0.1 * brute_distance(outer, true, p),
                                 0.1 + 0.4 * brute_distance(wall, true, p), 0.05 + 0.5 * brute_distance(cut, false, p)};
        const int k = int(std::min_element(rules, rules + 4) - rules);
        ++won[k];
        CHECK(std::fabs(metric.at(p).h1 - rules[k]) <= 1e-12 * rules[k]);
    }
    for (int k = 0; k < 4; ++k) CHECK(won[k] > 0);  // every rule is somewhere the least
}

TEST_CASE("grades: metric samples are intersected with the grades, each size on its own") {
    Domain d(std::pmr::new_delete_resource());
    // One sample: the same anisotropic metric everywhere, h1 0.4 along 30 degrees, h2 0.05.
    REQUIRE(cbtest::read_into(d, kDomain + "metric 1 1 0.4 0.05 30\ngrade wall 0.1 1.2\n").ok);
    const Metric metric(d);
    const std::vector<Vec2> wall = polyline_of(d, false, 1);
    bool h1_cut = false, h1_kept = false;
    for (Vec2 p : std::vector<Vec2>{{2.5, 1.4}, {2.5, 1.0}, {0.5, 0.5}, {5.5, 3.9}, {1.9, 2}, {3.5, 2}}) {
        const double g = 0.1 + 0.2 * brute_distance(wall, true, p);
        const crossblock::MetricValue m = metric.at(p);
        CHECK(std::fabs(m.h1 - std::min(0.4, g)) <= 1e-12);
        CHECK(std::fabs(m.h2 - std::min(0.05, g)) <= 1e-12);
        CHECK(std::fabs(m.angle - 30 * M_PI / 180) <= 1e-12);
        (g < 0.4 ? h1_cut : h1_kept) = true;
    }
    CHECK(h1_cut);
    CHECK(h1_kept);
}

TEST_CASE("grades: a metric query costs little on a long loop (timing printed, never asserted)") {
    std::pmr::monotonic_buffer_resource arena;
    Domain d(&arena);
    REQUIRE(cbtest::read_into(d, kHead + "size 1\nrect -3 -3 3 3\ncircle 0 0 1 10000 wall\ngrade wall 0.001 1.2\n").ok);
    const auto built = std::chrono::steady_clock::now();
    const Metric metric(d);
    const auto start = std::chrono::steady_clock::now();
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-3, 3);
    double sum = 0;
    const int queries = 1000000;
    for (int i = 0; i < queries; ++i) sum += metric.at({u(rng), u(rng)}).h1;
    const auto end = std::chrono::steady_clock::now();
    const double build_ms = std::chrono::duration<double, std::milli>(start - built).count();
    const double query_s = std::chrono::duration<double>(end - start).count();
    MESSAGE("grade on a 10,000-segment loop: index built in " << build_ms << " ms, " << queries << " Metric::at in "
                                                              << query_s << " s (" << 1e9 * query_s / queries
                                                              << " ns each)");
    CHECK(sum > 0);
}

TEST_CASE("grades: the C API adds grades, refuses bad values at the call and unknown names at validation") {
    cb_context* ctx = nullptr;
    REQUIRE(cb_context_create(nullptr, nullptr, nullptr, &ctx) == CB_OK);
    cb_geometry* g = nullptr;
    REQUIRE(cb_geometry_create(ctx, &g) == CB_OK);
    const double outer[] = {0, 0, 6, 0, 6, 4, 0, 4}, hole[] = {2, 1.5, 2, 2.5, 3, 2.5, 3, 1.5};
    REQUIRE(cb_geometry_add_loop(g, outer, 4, nullptr) == CB_OK);
    REQUIRE(cb_geometry_add_loop(g, hole, 4, nullptr) == CB_OK);
    CHECK(cb_geometry_add_grade(g, "loop_1", 0, 1.2) == CB_ERR_USAGE);
    CHECK(cb_geometry_add_grade(g, "loop_1", -1, 1.2) == CB_ERR_USAGE);
    CHECK(cb_geometry_add_grade(g, "loop_1", 0.1, 0.9) == CB_ERR_USAGE);
    CHECK(cb_geometry_add_grade(g, "loop_1", 0.1, NAN) == CB_ERR_USAGE);
    CHECK(cb_geometry_add_grade(g, "loop_1", INFINITY, 1.2) == CB_ERR_USAGE);
    CHECK(cb_geometry_add_grade(g, nullptr, 0.1, 1.2) == CB_ERR_USAGE);
    CHECK(cb_geometry_add_grade(nullptr, "loop_1", 0.1, 1.2) == CB_ERR_USAGE);
    REQUIRE(cb_geometry_add_grade(g, "nope", 0.1, 1.2) == CB_OK);
    CHECK(cb_geometry_validate(g) == CB_ERR_GEOMETRY);
    CHECK(std::string(cb_context_errmsg(ctx)).find("grade 0 names 'nope', which is no loop or feature") !=
          std::string::npos);

    REQUIRE(cb_geometry_create(ctx, &g) == CB_OK);
    REQUIRE(cb_geometry_add_loop(g, outer, 4, nullptr) == CB_OK);
    REQUIRE(cb_geometry_add_loop(g, hole, 4, nullptr) == CB_OK);
    REQUIRE(cb_geometry_add_grade(g, "loop_1", 0.1, 1.2) == CB_OK);
    REQUIRE(cb_geometry_validate(g) == CB_OK);
    // Renamed, the graded loop keeps its grade: the text written back names it so.
    REQUIRE(cb_geometry_set_loop_name(g, 1, "wall") == CB_OK);
    const char* text = nullptr;
    REQUIRE(cb_geometry_write(g, &text, nullptr) == CB_OK);
    CHECK(std::string(text).find("\ngrade wall 0.1 1.2\n") != std::string::npos);
    cb_options options;
    cb_options_init(&options, sizeof options);
    options.until = CB_STAGE_TRIANGULATE;
    cb_result* r = nullptr;
    REQUIRE(cb_decompose(ctx, g, &options, &r) == CB_OK);
    const char* json = nullptr;
    REQUIRE(cb_result_report(r, &json, nullptr) == CB_OK);
    CHECK(std::string(json).find("\"grades\": [{\"name\": \"wall\", \"h\": 0.1, \"rate\": 1.2}]") != std::string::npos);

    // A parsed geometry cannot be changed; its grades come from the text.
    const std::string parsed = kHead + "rect 0 0 1 1\n";
    REQUIRE(cb_geometry_parse(ctx, parsed.data(), parsed.size(), "t.cbg", CB_FORMAT_CBG, &g) == CB_OK);
    CHECK(cb_geometry_add_grade(g, "loop_0", 0.1, 1.2) == CB_ERR_USAGE);
    cb_context_destroy(ctx);
}

TEST_CASE("grades: a rectangle with a graded hole is meshed under the contract, its quads smaller near the wall") {
    const double size = 0.5, h = size / 4;
    const std::string text = kHead + "size 0.5\nrect 0 0 8 6\nrect 3 2.5 5 3.5 wall\ngrade wall 0.125 1.2\n";
    cbtest::FamilyTally tally;
    cbtest::run_under_contract("graded hole", text, tally);
    INFO(tally.table("graded hole"));
    CHECK(tally.count(cbtest::RunOutcome::ok) == 1);

    cbtest::MeshRun r(text);
    REQUIRE_MESSAGE(r.error.empty(), r.error);
    const std::vector<Vec2> wall = polyline_of(r.domain, false, 1);
    double near_area = 0, far_area = 0;
    int near = 0, far = 0;
    const crossblock::QuadMesh& q = *r.quads;
    for (int32_t k = 0; k < q.quad_count(); ++k) {
        Vec2 c{0, 0}, v[4];
        for (int s = 0; s < 4; ++s) {
            v[s] = q.vertices[std::size_t(q.quads[std::size_t(4 * k + s)])];
            c = {c.x + 0.25 * v[s].x, c.y + 0.25 * v[s].y};
        }
        double area = 0;
        for (int s = 0; s < 4; ++s) area += 0.5 * (v[s].x * v[(s + 1) % 4].y - v[(s + 1) % 4].x * v[s].y);
        const double dist = brute_distance(wall, true, c);
        if (dist < 2 * h) near_area += area, ++near;
        else if (dist > 6 * size) far_area += area, ++far;
    }
    REQUIRE(near > 0);
    REQUIRE(far > 0);
    MESSAGE("graded hole: " << q.quad_count() << " quads, mean area " << near_area / near << " within 2H of the wall, "
                            << far_area / far << " beyond 6 sizes");
    CHECK(near_area / near < far_area / far);
}
