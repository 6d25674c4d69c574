// Benchmark of how well the quad mesh honours the size field (issue 16): graded aerofoils, one with a boundary
// layer, and a rectangle graded from its sides; prints the figures the issue compares with Gmsh, asserts nothing.
//
// Build: make build/bench/sizes        Run from the repository root (it reads examples/ and tests/data/):
//        build/bench/sizes             every case
//        build/bench/sizes NAME ...    just these (naca0012, rae2822, rae2822_layer, rectangle)
//
// For each case, after the whole pipeline (parse, triangulate, field, layout, divisions, mesh; the
// same stages and options as cb_decompose's defaults):
//   edges in [1/sqrt2, sqrt2]  the share of quad edges whose metric length (length over the target
//                              size in its direction, Metric::length) is within [1/sqrt 2, sqrt 2]
//   edges <= sqrt2             the share no longer than sqrt 2 (nowhere coarser than asked)
//   median edge / target       the median metric length
//   quads / ideal              quads over the metric area, sum over quads of area / (h1 h2) at its
//                              centre (the quads tile the domain, so this is the integral of dA / (h1 h2))
//   area ratio p99, max        over neighbouring quads, the ratio of their areas each over its target
//                              cell h1 h2 at its centre (1 on a mesh graded exactly as asked)
//   wall edges in [0.8, 1.25]  the share of the body's boundary edges whose length is within [0.8, 1.25]
//                              of the size along the wall (metric length again)
//   first cells in [0.8, 1.25] (layer only) the share of the wall quads' edges off the wall whose length
//                              is within [0.8, 1.25] of H1, and their median over H1
//   singularities, blocks, stage times (ms, wall clock; one run, on whatever else the machine does).
// A mesh the contract refuses is measured all the same (MeshOptions::enforce_contract off) and says so.
//
// Measured 2026-12-21 on the working tree over 201bc20 (`build-layer/bench/sizes`, -O2, the 2-core
// machine shared with three other builds, so the ms are loose):
//                              naca0012    rae2822     rae2822_layer  rectangle
//   singularities / blocks     2 / 6       2 / 4       2 / 5          0 / 1
//   quads (ideal)              1804 (1585) 2735 (2123) 3194 (3526)    20000 (2420)
//   edges in [1/sqrt2, sqrt2]  46.4 %      43.6 %      42.6 %         7.3 %
//   edges <= sqrt2             88.6 %      87.3 %      84.9 %         100 %
//   median edge / target       0.818       0.820       0.850          0.208
//   quads / ideal              1.14        1.29        0.91           8.26
//   area ratio p99 / max       4.05 / 13.1 5.03 / 6.10 5.93 / 29.1    1.40 / 1.40
//   wall edges in [0.8, 1.25]  10.3 %      0.9 %       3.6 %          100 %
//   wall edge median / size    4.01        3.97        4.01           1.00
//   first cells in [0.8,1.25]H1 -          -           0 % (median 88 H1)  -
//   contract                   area jump   kept        short edge     kept
//   ms triangulate / field     51 / 61     34 / 25     835 / 204      8 / 9
//   ms layout / div. / mesh    2 / 0.4 / 147  2 / 3 / 168  16 / 8 / 739  0.1 / 0.1 / 67
// The walls get about a quarter of the divisions they ask for (median wall edge 4 times the wall
// size): a block from the wall to the far field takes one count on both sides, and the division
// objective (r + 1/r - 2 a segment) settles near the geometric mean of the two targets. For the same
// reason the layer is not resolved (first cells ~90 H1). The one block of the rectangle keeps its
// walls exact and so is 8.3 times the ideal count, as the issue predicts (8.7).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <memory_resource>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "../tests/aerofoils.hpp"
#include "core/failure.hpp"
#include "divide/divisions.hpp"
#include "field/cross_field.hpp"
#include "geometry/metric.hpp"
#include "geometry/parse.hpp"
#include "layout/layout_stage.hpp"
#include "mesh/triangulate.hpp"
#include "quad/sound_collapses.hpp"

using namespace crossblock;

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

struct Case {
    std::string name, title, text;
    bool layer = false;
};

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// The NACA 0012 loop of examples/geometries/naca0012.cbg (its 'p' and 'c' lines), in a 40-chord
// box, size 2 there, graded from 0.01 on the wall at rate 1.2.
Case naca0012() {
    std::istringstream in(read_text("examples/geometries/naca0012.cbg"));
    std::string line, loop;
    bool inside = false;
    while (std::getline(in, line)) {
        if (line == "loop") inside = true;
        else if (line == "end") inside = false;
        else if (inside) loop += line + "\n";
    }
    Case c;
    c.name = "naca0012";
    c.title = "NACA 0012, wall 0.01, rate 1.2, far field 2 in a 40-chord box";
    c.text = "crossblock 1\nsize 2\nrect -19.5 -20 20.5 20\nloop wall\n" + loop + "end\ngrade wall 0.01 1.2\n";
    return c;
}

// The RAE 2822 of tests/data/aerofoils, chord 1, in a 20-chord box at size 1, graded from 0.005
// at rate 1.2 (the case a); with layer, also H1 = 5e-4, G = 1.2, T = 0.02 (its case b).
Case rae2822(bool layer) {
    cbtest::AerofoilSection rae = cbtest::load_single_aerofoils(".")[0];
    cbtest::AerofoilDomainOptions o;
    o.size = 1;
    o.far_field_chords = 20;
    Case c;
    c.name = layer ? "rae2822_layer" : "rae2822";
    c.title = layer ? "RAE 2822, wall 0.005, rate 1.2, far field 1 in a 20-chord box, layer 5e-4 1.2 0.02"
                    : "RAE 2822, wall 0.005, rate 1.2, far field 1 in a 20-chord box";
    c.text = cbtest::aerofoil_domain(rae, o).text + "grade loop_1 0.005 1.2\n";
    if (layer) c.text += "layer loop_1 0.0005 1.2 0.02\n";
    c.layer = layer;
    return c;
}

// A 2 x 1 rectangle graded from all four sides: 0.01 on them, rate 1.2, at most 0.1 (paper Fig. 13's kind).
Case rectangle() {
    Case c;
    c.name = "rectangle";
    c.title = "rectangle 2 x 1 graded from its sides, 0.01 there, rate 1.2, size 0.1";
    c.text = "crossblock 1\nsize 0.1\nrect 0 0 2 1 box\ngrade box 0.01 1.2\n";
    return c;
}

double percentile(std::vector<double> v, double q) {
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, std::size_t(q * double(v.size() - 1) + 0.5))];
}

double on_loop_distance(const Loop& loop, Vec2 p) {
    double best = HUGE_VAL;
    const std::size_t n = loop.points.size();
    for (std::size_t i = 0; i < n; ++i) best = std::min(best, point_segment_distance(p, loop.points[i], loop.points[(i + 1) % n]));
    return best;
}

void run(const Case& c) {
    std::pmr::monotonic_buffer_resource arena;
    Domain d(&arena);
    d.name = c.name.c_str();
    double t_parse = 0, t_tri = 0, t_field = 0, t_layout = 0, t_div = 0, t_mesh = 0;
    try {
        Clock::time_point t = Clock::now();
        parse_cbg(d, c.text.data(), c.text.size());
        validate_domain(d);
        const Metric metric(d);
        t_parse = ms_since(t);
        t = Clock::now();
        const TriMesh tri = triangulate(d, metric, TriangulateOptions{}, &arena);
        t_tri = ms_since(t);
        t = Clock::now();
        FieldOptions fo;
        fo.w1 = d.w1;
        fo.w2 = d.w2;
        const CrossField field = compute_cross_field(d, tri, metric, fo, &arena);
        t_field = ms_since(t);
        t = Clock::now();
        const Layout layout = compute_layout(d, tri, field, metric, SeparatrixOptions{}, &arena);
        t_layout = ms_since(t);
        t = Clock::now();
        Divisions divisions = compute_divisions(layout, metric, DivisionOptions{}, &arena);
        t_div = ms_since(t);
        t = Clock::now();
        // A mesh that breaches the contract is measured all the same (enforce_contract off), and said so.
        std::string breach;
        std::optional<QuadMesh> meshed;
        try {
            meshed.emplace(mesh_with_sound_collapses(layout, d, metric, DivisionOptions{}, MeshOptions{}, divisions, &arena));
        } catch (const Failure& f) {
            if (f.status() != Status::stage) throw;
            breach = f.message();
            MeshOptions lax;
            lax.enforce_contract = false;
            Divisions again = compute_divisions(layout, metric, DivisionOptions{}, &arena);
            meshed.emplace(mesh_with_sound_collapses(layout, d, metric, DivisionOptions{}, lax, again, &arena));
        }
        const QuadMesh& q = *meshed;
        t_mesh = ms_since(t);

        // Edges, each once, with the quads on each side.
        std::map<std::pair<int32_t, int32_t>, std::vector<int32_t>> edges;
        const int32_t quads = q.quad_count();
        std::vector<double> relative(static_cast<std::size_t>(quads), 0.0);
        double ideal = 0;
        for (int32_t k = 0; k < quads; ++k) {
            const int32_t* v = &q.quads[std::size_t(4 * k)];
            Vec2 centre{0, 0};
            double area2 = 0;
            for (int s = 0; s < 4; ++s) {
                const Vec2 a = q.vertices[std::size_t(v[s])], b = q.vertices[std::size_t(v[(s + 1) % 4])];
                centre = centre + 0.25 * a;
                area2 += cross(a, b);
                edges[{std::min(v[s], v[(s + 1) % 4]), std::max(v[s], v[(s + 1) % 4])}].push_back(k);
            }
            const MetricValue m = metric.at(centre);
            relative[std::size_t(k)] = 0.5 * area2 / (m.h1 * m.h2);
            ideal += relative[std::size_t(k)];
        }
        const Loop& wall = d.loops.back();  // the body: the last loop (the only one for the rectangle)
        const double scale = std::sqrt(std::fabs(d.area));
        std::vector<double> lengths, ratios, wall_lengths, first_cells;
        std::vector<uint8_t> on_wall(q.vertices.size(), 0);
        for (std::size_t v = 0; v < q.vertices.size(); ++v)
            on_wall[v] = on_loop_distance(wall, q.vertices[v]) <= 1e-9 * scale;
        for (const auto& [e, sides] : edges) {
            const Vec2 a = q.vertices[std::size_t(e.first)], b = q.vertices[std::size_t(e.second)];
            const double l = metric.length(a, b);
            lengths.push_back(l);
            if (sides.size() == 2) {
                const double x = relative[std::size_t(sides[0])], y = relative[std::size_t(sides[1])];
                ratios.push_back(std::max(x / y, y / x));
            } else if (on_wall[std::size_t(e.first)] && on_wall[std::size_t(e.second)]) {
                wall_lengths.push_back(l);
            }
        }
        if (c.layer) {
            // Off-wall edges of the wall quads: the first cells; the edge after each, the second.
            const double h1 = d.layers[0].h1;
            for (int32_t k = 0; k < quads; ++k) {
                const int32_t* v = &q.quads[std::size_t(4 * k)];
                for (int s = 0; s < 4; ++s) {
                    const int32_t a = v[s], b = v[(s + 1) % 4];
                    if (!(on_wall[std::size_t(a)] && on_wall[std::size_t(b)])) continue;
                    if (edges[{std::min(a, b), std::max(a, b)}].size() != 1) continue;
                    // The two edges of this quad leaving the wall: b -> v[s + 2], a <- v[s + 3].
                    for (const auto& [w, off] : {std::pair<int32_t, int32_t>{b, v[(s + 2) % 4]}, {a, v[(s + 3) % 4]}}) {
                        const Vec2 p = q.vertices[std::size_t(w)], r = q.vertices[std::size_t(off)];
                        const double first = std::hypot(r.x - p.x, r.y - p.y);
                        first_cells.push_back(first / h1);
                    }
                }
            }
        }
        auto share = [](const std::vector<double>& v, double lo, double hi) -> double {
            if (v.empty()) return NAN;
            std::size_t n = 0;
            for (double x : v) n += x >= lo && x <= hi;
            return 100.0 * double(n) / double(v.size());
        };
        std::printf("%s\n  %s\n", c.name.c_str(), c.title.c_str());
        if (!breach.empty()) std::printf("  NOT under the contract (measured with enforce_contract off): %s\n", breach.c_str());
        std::printf("  triangles %d, singularities %zu, blocks %zu, quads %d\n", tri.triangle_count(),
                    field.singularities.size(), layout.blocks.size(), quads);
        std::printf("  edges in [1/sqrt2, sqrt2] %.1f %%, edges <= sqrt2 %.1f %%, median edge / target %.3f\n",
                    share(lengths, std::sqrt(0.5), std::sqrt(2.0)), share(lengths, 0, std::sqrt(2.0)),
                    percentile(lengths, 0.5));
        std::printf("  quads / ideal %.2f (ideal %.0f)\n", double(quads) / ideal, ideal);
        std::printf("  neighbour area ratio p99 %.2f, max %.2f\n", percentile(ratios, 0.99),
                    ratios.empty() ? NAN : *std::max_element(ratios.begin(), ratios.end()));
        std::printf("  wall edges in [0.8, 1.25] of the wall size %.1f %% (%zu edges, median %.3f)\n",
                    share(wall_lengths, 0.8, 1.25), wall_lengths.size(), percentile(wall_lengths, 0.5));
        if (c.layer)
            std::printf("  first cells in [0.8, 1.25] of H1 %.1f %% (%zu, median %.2f H1)\n", share(first_cells, 0.8, 1.25),
                        first_cells.size(), percentile(first_cells, 0.5));
        std::printf("  ms: parse+metric %.1f, triangulate %.1f, field %.1f, layout %.1f, divisions %.1f, mesh %.1f, total %.1f\n",
                    t_parse, t_tri, t_field, t_layout, t_div, t_mesh, t_parse + t_tri + t_field + t_layout + t_div + t_mesh);
    } catch (const Failure& f) {
        std::printf("%s\n  %s\n  failed: %s\n", c.name.c_str(), c.title.c_str(), f.message());
        std::printf("  ms so far: parse+metric %.1f, triangulate %.1f, field %.1f, layout %.1f, divisions %.1f, mesh %.1f\n",
                    t_parse, t_tri, t_field, t_layout, t_div, t_mesh);
    }
    std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<Case> cases = {naca0012(), rae2822(false), rae2822(true), rectangle()};
    for (const Case& c : cases) {
        bool wanted = argc < 2;
        for (int i = 1; i < argc; ++i) wanted = wanted || c.name == argv[i];
        if (wanted) run(c);
    }
    return 0;
}
