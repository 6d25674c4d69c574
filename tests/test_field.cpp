// Property tests of the cross-field stage (paper §4, Eq. 10, 18, 19, 20; design §5): over seeded families of random domains with holes and features, scaled and rotated, Poincare-Hopf holds exactly against an Euler characteristic computed here, boundary crosses follow §4.2, indices follow Eq. 19, and known shapes get their known singularities.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory_resource>
#include <new>
#include <sstream>
#include <string>
#include <vector>

#include "core/arena.hpp"
#include "core/failure.hpp"
#include "counting_resource.hpp"
#include "domains.hpp"
#include "field/cross_field.hpp"
#include "geometry/domain.hpp"
#include "geometry/metric.hpp"
#include "geometry/parse.hpp"
#include "mesh/mesh_edges.hpp"
#include "mesh/triangulate.hpp"

// The sanitizer build of CI is about 5 times slower: it runs smaller families.
#if defined(__SANITIZE_ADDRESS__)
#define CB_TEST_FIELD_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CB_TEST_FIELD_SANITIZED 1
#endif
#endif
#ifndef CB_TEST_FIELD_SANITIZED
#define CB_TEST_FIELD_SANITIZED 0
#endif

using crossblock::CrossField;
using crossblock::Domain;
using crossblock::Failure;
using crossblock::FieldCorner;
using crossblock::FieldOptions;
using crossblock::MeshEdges;
using crossblock::Metric;
using crossblock::Singularity;
using crossblock::Status;
using crossblock::TriangulateOptions;
using crossblock::TriMesh;
using crossblock::Vec2;
using cbtest::DomainSpec;
using cbtest::Rng;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kQuarter = kPi / 2;
constexpr double kAngleTolerance = 1e-9;  // radians: the bound on boundary alignment

bool read_domain(Domain& d, const std::string& text, std::string* error = nullptr) {
    d.name = "t.cbg";
    try {
        crossblock::parse_cbg(d, text.data(), text.size());
        crossblock::validate_domain(d);
        return true;
    } catch (const Failure& f) {
        if (error) *error = f.message();
        return false;
    }
}

// Distance from x to the nearest multiple of pi/2, in [0, pi/4]: how far apart two crosses are.
double fold(double x) { return std::fabs(std::remainder(x, kQuarter)); }

double xi(double a, double b) { return 0.5 * (1 - std::cos(4 * (a - b))); }  // Eq. 15

// --- an independent reading of the mesh: fans round cut vertices, the Euler characteristic of
// the surface cut open along its loops and features ---

struct Fan {
    int32_t vertex = -1;
    double start = 0;   // direction of the first edge (radians, atan2)
    double angle = 0;   // counter-clockwise, inside the domain
    int32_t n = 2;      // Eq. 10
};

struct MeshFacts {
    bool ok = true;
    std::string problem;
    std::vector<Fan> fans;              // by vertex, then by first triangle
    std::vector<int32_t> fan_count;     // per vertex
    std::vector<int32_t> corner_vertex; // per Domain corner: its mesh vertex
    int64_t edges = 0, feature_edges = 0, vertices_cut = 0;
    int32_t euler = 0;                  // V - E + F of the cut surface
};

MeshFacts mesh_facts(const Domain& d, const TriMesh& m) {
    MeshFacts r;
    const int32_t nv = m.vertex_count(), nt = m.triangle_count();
    auto P = [&](int32_t v) { return m.vertices[std::size_t(v)]; };
    auto V = [&](int32_t t, int32_t i) { return m.triangles[3 * std::size_t(t) + std::size_t(i % 3)]; };
    std::vector<int32_t> start(std::size_t(nv) + 1, 0), incident(3 * std::size_t(nt));
    for (int32_t v : m.triangles) ++start[std::size_t(v) + 1];
    for (int32_t v = 0; v < nv; ++v) start[std::size_t(v) + 1] += start[std::size_t(v)];
    {
        std::vector<int32_t> fill(start.begin(), start.end() - 1);
        for (int32_t c = 0; c < 3 * nt; ++c) incident[std::size_t(fill[std::size_t(m.triangles[std::size_t(c)])]++)] = c;
    }
    auto corner_angle = [&](int32_t t, int32_t i) {
        Vec2 o = P(V(t, i)), a = P(V(t, i + 1)), b = P(V(t, i + 2));
        long double ux = (long double)a.x - o.x, uy = (long double)a.y - o.y;
        long double wx = (long double)b.x - o.x, wy = (long double)b.y - o.y;
        return std::atan2(ux * wy - uy * wx, ux * wx + uy * wy);
    };
    r.fan_count.assign(std::size_t(nv), 0);
    int64_t boundary = 0, feature_slots = 0;
    for (int32_t c = 0; c < 3 * nt; ++c) {
        boundary += m.neighbours[std::size_t(c)] < 0;
        feature_slots += crossblock::tag_is_feature(m.edge_tags[std::size_t(c)]);
    }
    for (int32_t v = 0; v < nv; ++v) {
        const int32_t degree = start[std::size_t(v) + 1] - start[std::size_t(v)];
        for (int32_t s = start[std::size_t(v)]; s < start[std::size_t(v) + 1]; ++s) {
            const int32_t c = incident[std::size_t(s)], t0 = c / 3, i0 = c % 3;
            // A fan starts where the edge from v to the next vertex of the triangle is cut.
            if (m.edge_tags[3 * std::size_t(t0) + std::size_t((i0 + 2) % 3)] == crossblock::kNoTag) continue;
            Fan f;
            f.vertex = v;
            Vec2 first = P(V(t0, i0 + 1)) - P(v);
            f.start = std::atan2(first.y, first.x);
            long double angle = 0;
            int32_t t = t0, i = i0;
            for (int32_t steps = 0;; ++steps) {
                angle += corner_angle(t, i);
                const std::size_t across = 3 * std::size_t(t) + std::size_t((i + 1) % 3);
                if (m.edge_tags[across] != crossblock::kNoTag) break;
                const int32_t next = m.neighbours[across];
                if (next < 0 || steps > degree) {
                    r.ok = false;
                    r.problem = "fan walk left the mesh at vertex " + std::to_string(v);
                    break;
                }
                int32_t j = -1;
                for (int32_t k = 0; k < 3; ++k)
                    if (V(next, k) == v) j = k;
                if (j < 0) {
                    r.ok = false;
                    r.problem = "neighbour without the vertex";
                    break;
                }
                t = next;
                i = j;
            }
            f.angle = double(angle);
            f.n = int32_t(std::lround(angle / (long double)kQuarter));
            r.fans.push_back(f);
            ++r.fan_count[std::size_t(v)];
        }
        // A loop corner has at least one quarter (validate_domain): Eq. 10's 0 below 45
        // degrees would be a cusp no block can have.
        if (r.fan_count[std::size_t(v)] == 1 && !(m.vertex_flags[std::size_t(v)] & crossblock::kVertexFeature))
            r.fans.back().n = std::max(1, r.fans.back().n);
    }
    for (int32_t v = 0; v < nv; ++v) r.vertices_cut += std::max(1, r.fan_count[std::size_t(v)]);
    r.edges = (3 * int64_t(nt) + boundary) / 2;
    r.feature_edges = feature_slots / 2;
    r.euler = int32_t(r.vertices_cut - r.edges - r.feature_edges + nt);

    std::vector<int32_t> loop_offset;
    int32_t offset = 0;
    for (const auto& l : d.loops) {
        loop_offset.push_back(offset);
        offset += int32_t(l.points.size());
    }
    for (const auto& c : d.corners)
        r.corner_vertex.push_back(m.input_vertices[std::size_t(loop_offset[std::size_t(c.loop)] + c.vertex)]);
    return r;
}

// --- everything the stage promises of a field, checked against the mesh and the domain ---

struct Problems {
    int64_t arrays = 0, frames = 0, theta = 0, fixed = 0, distance = 0;
    int64_t delta_mod = 0, delta_range = 0, eq19 = 0, k_range = 0, singular_list = 0;
    int64_t corner_set = 0, corner_data = 0, domain_corners = 0;
    int64_t aligned_corner = 0, aligned_other = 0;
    int64_t ph = 0, ph_own = 0, euler = 0, ph_flag = 0;
    int64_t moved_edges = 0;                     // |delta| > pi/4: where Eq. 20 acted
    int64_t fans_symmetric = 0, fans_edge = 0;   // non-corner bent fans: which rule the cross took
    int64_t tie_fans = 0, tie_disagreements = 0; // fans at an exact Eq. 10 tie; where the field's n is not the Domain's
    std::string first;
    void note(int64_t& counter, const std::string& what) {
        if (counter++ == 0 && first.empty()) first = what;
    }
    void add(const Problems& o) {
        int64_t* a[] = {&arrays, &frames, &theta, &fixed, &distance, &delta_mod, &delta_range, &eq19,
                        &k_range, &singular_list, &corner_set, &corner_data, &domain_corners,
                        &aligned_corner, &aligned_other, &ph, &ph_own, &euler, &ph_flag,
                        &moved_edges, &fans_symmetric, &fans_edge, &tie_fans, &tie_disagreements};
        const int64_t* b[] = {&o.arrays, &o.frames, &o.theta, &o.fixed, &o.distance, &o.delta_mod,
                              &o.delta_range, &o.eq19, &o.k_range, &o.singular_list, &o.corner_set,
                              &o.corner_data, &o.domain_corners, &o.aligned_corner, &o.aligned_other,
                              &o.ph, &o.ph_own, &o.euler, &o.ph_flag, &o.moved_edges,
                              &o.fans_symmetric, &o.fans_edge, &o.tie_fans, &o.tie_disagreements};
        for (std::size_t i = 0; i < sizeof a / sizeof a[0]; ++i) *a[i] += *b[i];
    }
    int64_t poincare_hopf() const { return ph + ph_own + euler + ph_flag; }
    int64_t corners() const { return corner_set + corner_data + domain_corners; }
    int64_t alignment() const { return aligned_corner + aligned_other; }
    int64_t local() const { return frames + theta + fixed + distance + delta_mod + delta_range + eq19 + k_range + singular_list; }
    int64_t total() const { return arrays + poincare_hopf() + corners() + alignment() + local(); }
};

std::string str(double v) {
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
}

Problems check_field(const Domain& d, const TriMesh& m, const CrossField& f, const MeshFacts& mf,
                     int32_t expected_euler = 1000000) {
    Problems p;
    const int32_t nv = m.vertex_count(), nt = m.triangle_count();
    const MeshEdges& e = f.edges;
    const int32_t ne = e.edge_count();
    if (!mf.ok) {
        p.note(p.arrays, "mesh facts: " + mf.problem);
        return p;
    }
    if (f.frames.size() != std::size_t(nv) || f.theta.size() != std::size_t(nv) || f.fixed.size() != std::size_t(nv) ||
        f.distance.size() != std::size_t(nv) || int64_t(ne) != mf.edges || e.edge_vertices.size() != 2 * std::size_t(ne) ||
        e.edge_triangles.size() != 2 * std::size_t(ne) || e.triangle_edges.size() != 3 * std::size_t(nt) ||
        f.edge_rotation.size() != std::size_t(ne) || f.edge_delta.size() != std::size_t(ne) ||
        f.angle_defect.size() != std::size_t(nt) || f.triangle_k.size() != std::size_t(nt)) {
        p.note(p.arrays, "array sizes (vertices " + std::to_string(nv) + ", edges " + std::to_string(mf.edges) +
                             " vs " + std::to_string(ne) + ", triangles " + std::to_string(nt) + ")");
        return p;
    }
    for (int32_t x : e.edge_vertices)
        if (x < 0 || x >= nv) {
            p.note(p.arrays, "edge vertex out of range");
            return p;
        }
    for (int32_t x : e.triangle_edges)
        if (x < 0 || x >= ne) {
            p.note(p.arrays, "triangle edge out of range");
            return p;
        }
    auto P = [&](int32_t v) { return m.vertices[std::size_t(v)]; };
    auto V = [&](int32_t t, int32_t i) { return m.triangles[3 * std::size_t(t) + std::size_t(i % 3)]; };
    auto theta = [&](int32_t v) { return f.theta[std::size_t(v)]; };

    // Planar: every frame is (x, y, z), no transport, no curvature.
    for (const auto& fr : f.frames)
        if (!(fr.u.x == 1 && fr.u.y == 0 && fr.u.z == 0 && fr.v.x == 0 && fr.v.y == 1 && fr.v.z == 0 &&
              fr.n.x == 0 && fr.n.y == 0 && fr.n.z == 1))
            p.note(p.frames, "a planar frame is not (x, y, z)");
    for (double r : f.edge_rotation)
        if (r != 0) p.note(p.frames, "a planar edge rotation is not 0");
    for (double a : f.angle_defect)
        if (a != 0) p.note(p.frames, "a planar angle defect is not 0");

    for (int32_t v = 0; v < nv; ++v) {
        double t = theta(v);
        if (!(t >= 0 && t < kQuarter)) p.note(p.theta, "theta[" + std::to_string(v) + "] = " + str(t) + " not in [0, pi/2)");
        const bool cut = (m.vertex_flags[std::size_t(v)] & (crossblock::kVertexLoop | crossblock::kVertexFeature)) != 0;
        if (f.fixed[std::size_t(v)] != (cut ? 1 : 0)) p.note(p.fixed, "fixed[" + std::to_string(v) + "] disagrees with the vertex flags");
        double dist = f.distance[std::size_t(v)];
        if (cut ? dist != 0 : !(dist > 0 && std::isfinite(dist)))
            p.note(p.distance, "distance[" + std::to_string(v) + "] = " + str(dist));
    }

    // Per edge: Delta theta is the rotation from the first end's cross to the second's, modulo
    // pi/2. On an interior edge it is in (-pi/4, pi/4] except where Eq. 20 moved it by pi/2; on a
    // loop or feature edge it is the change of the cross's misfit to the edge, in (-pi/2, pi/2).
    for (int32_t k = 0; k < ne; ++k) {
        const int32_t a = e.edge_vertices[2 * std::size_t(k)], b = e.edge_vertices[2 * std::size_t(k) + 1];
        const double delta = f.edge_delta[std::size_t(k)];
        if (!(fold(delta - (theta(b) - theta(a))) <= 1e-9))
            p.note(p.delta_mod, "edge " + std::to_string(k) + ": delta " + str(delta) + " is not theta_b - theta_a mod pi/2");
        if (crossblock::edge_is_cut(e.edge_tags[std::size_t(k)])) {
            if (!(std::fabs(delta) < kQuarter))
                p.note(p.delta_range, "cut edge " + std::to_string(k) + ": delta " + str(delta) + " not in (-pi/2, pi/2)");
            continue;
        }
        if (delta > kQuarter / 2 + 1e-12 || delta <= -kQuarter / 2) {
            ++p.moved_edges;
            if (!(std::fabs(delta) <= 1.5 * kQuarter + 1e-12))
                p.note(p.delta_range, "edge " + std::to_string(k) + ": delta " + str(delta) + " beyond 3 pi/4");
        }
    }
    if (p.moved_edges > f.cancelled_pairs)
        p.note(p.delta_range, std::to_string(p.moved_edges) + " edges outside (-pi/4, pi/4] but " +
                                  std::to_string(f.cancelled_pairs) + " Eq. 20 applications");

    // Per triangle: Eq. 19 from the edges, with the sign of each edge's direction relative to
    // the counter-clockwise triangle.
    std::vector<int32_t> singular;
    for (int32_t t = 0; t < nt; ++t) {
        long double sum = f.angle_defect[std::size_t(t)];
        bool edges_ok = true;
        for (int32_t i = 0; i < 3; ++i) {
            const int32_t k = e.triangle_edges[3 * std::size_t(t) + std::size_t(i)];
            const int32_t a = V(t, i + 1), b = V(t, i + 2);
            const int32_t ea = e.edge_vertices[2 * std::size_t(k)], eb = e.edge_vertices[2 * std::size_t(k) + 1];
            if (ea == a && eb == b) sum += f.edge_delta[std::size_t(k)];
            else if (ea == b && eb == a) sum -= f.edge_delta[std::size_t(k)];
            else edges_ok = false;
        }
        if (!edges_ok) {
            p.note(p.eq19, "triangle " + std::to_string(t) + ": triangle_edges do not match its vertices");
            continue;
        }
        const long double k_real = -sum / (long double)kQuarter;
        const long double k_round = std::round(k_real);
        const int32_t tk = f.triangle_k[std::size_t(t)];
        if (std::fabs(k_real - k_round) > 1e-6L)
            p.note(p.eq19, "triangle " + std::to_string(t) + ": sum of deltas not a multiple of pi/2 (k = " + str(double(k_real)) + ")");
        else if (int32_t(k_round) != tk)
            p.note(p.eq19, "triangle " + std::to_string(t) + ": Eq. 19 gives " + std::to_string(int32_t(k_round)) +
                               ", triangle_k " + std::to_string(tk));
        if (tk < -1 || tk > 1) p.note(p.k_range, "triangle " + std::to_string(t) + ": k = " + std::to_string(tk));
        if (tk != 0) singular.push_back(t);
    }
    if (f.singularities.size() != singular.size()) {
        p.note(p.singular_list, std::to_string(f.singularities.size()) + " singularities listed, " +
                                    std::to_string(singular.size()) + " triangles with k != 0");
    } else {
        for (std::size_t s = 0; s < singular.size(); ++s) {
            const Singularity& g = f.singularities[s];
            const int32_t t = singular[s];
            if (g.triangle != t || g.k != f.triangle_k[std::size_t(t)]) {
                p.note(p.singular_list, "singularity " + std::to_string(s) + " names triangle " + std::to_string(g.triangle) +
                                            " k " + std::to_string(g.k) + ", expected triangle " + std::to_string(t));
                continue;
            }
            Vec2 a = P(V(t, 0)), b = P(V(t, 1)), c = P(V(t, 2));
            double cx = (a.x + b.x + c.x) / 3, cy = (a.y + b.y + c.y) / 3;
            double scale = std::max({std::fabs(a.x), std::fabs(a.y), std::hypot(b.x - a.x, b.y - a.y)});
            if (!(std::hypot(g.at.x - cx, g.at.y - cy) <= 1e-12 * scale && g.at.z == 0))
                p.note(p.singular_list, "singularity " + std::to_string(s) + " not at its triangle's centroid");
        }
    }

    // Corners: exactly the fans with n != 2 and the fans at Domain corners, with their data.
    std::vector<int32_t> domain_corner_at(std::size_t(nv), -1);
    for (std::size_t c = 0; c < mf.corner_vertex.size(); ++c) domain_corner_at[std::size_t(mf.corner_vertex[c])] = int32_t(c);
    // The n each fan must have, by the kind of its vertex:
    //   a Domain corner with one fan: the Domain's n (Eq. 10 as validation read it);
    //   another loop input vertex with one fan: 2, since validation found no corner there (which
    //     also settles exact ties, a regular octagon hole's 225 degree vertices, as validation did);
    //   any other vertex with one fan, or a point inside a feature (two fans, no loop): Eq. 10 on
    //     the fan angle, where an exact tie (within 1e-9) may go either way: the field's choice;
    //   a junction of features, or a loop vertex that features end at: one cross cannot honour
    //     Eq. 10 on every fan, so the field's n is taken if it is within one of angle / (pi/2),
    //     and the n round a vertex inside the domain add up to 4 (one full turn).
    // Poincare-Hopf from the fans found here takes Eq. 10 on their angles, the field's choice at
    // exact ties and at junctions, so that it checks the corner list and the indices.
    const std::size_t nf = mf.fans.size();
    std::vector<int32_t> expected_n(nf, 2), ph_n(nf, 2), match_of(nf, -1);
    std::vector<char> junction(nf, 0), used(f.corners.size(), 0);
    std::vector<int32_t> turns_round(std::size_t(nv), 0);
    for (std::size_t i = 0; i < nf; ++i) {
        const Fan& fan = mf.fans[i];
        for (std::size_t c = 0; c < f.corners.size(); ++c)
            if (!used[c] && f.corners[c].vertex == fan.vertex && std::fabs(std::remainder(f.corners[c].start - fan.start, 2 * kPi)) <= 1e-9) {
                match_of[i] = int32_t(c);
                used[c] = 1;
                break;
            }
        const int32_t dc = domain_corner_at[std::size_t(fan.vertex)];
        const uint8_t flags = m.vertex_flags[std::size_t(fan.vertex)];
        const int32_t fans_here = mf.fan_count[std::size_t(fan.vertex)];
        const bool on_loop = (flags & crossblock::kVertexLoop) != 0;
        const double quarters = fan.angle / kQuarter;
        const bool tie = std::fabs(quarters - std::floor(quarters) - 0.5) <= 1e-9;
        const int32_t field_n = match_of[i] >= 0 ? f.corners[std::size_t(match_of[i])].n : 2;
        turns_round[std::size_t(fan.vertex)] += field_n;
        junction[i] = fans_here > 2 || (on_loop && fans_here > 1);
        if (fans_here == 1 && dc >= 0) expected_n[i] = d.corners[std::size_t(dc)].n;
        else if (fans_here == 1 && on_loop && (flags & crossblock::kVertexInput) && !(flags & crossblock::kVertexFeature))
            expected_n[i] = 2;
        else if (junction[i] || tie) expected_n[i] = field_n;
        else expected_n[i] = fan.n;
        ph_n[i] = tie || junction[i] ? field_n : fan.n;
        if (junction[i] && !(std::fabs(field_n - quarters) <= 1 + 1e-9))
            p.note(p.corner_data, "junction fan at vertex " + std::to_string(fan.vertex) + ": n " + std::to_string(field_n) +
                                      " for angle " + str(fan.angle));
        if (tie) {
            ++p.tie_fans;
            if (field_n != expected_n[i]) ++p.tie_disagreements;
        }
    }
    for (int32_t v = 0; v < nv; ++v)
        if (mf.fan_count[std::size_t(v)] > 0 && !(m.vertex_flags[std::size_t(v)] & crossblock::kVertexLoop) &&
            turns_round[std::size_t(v)] != 4)
            p.note(p.corner_data, "the fans round vertex " + std::to_string(v) + " inside the domain turn by " +
                                      std::to_string(turns_round[std::size_t(v)]) + " quarter turns, not 4");
    int64_t own_sum = 0;
    for (std::size_t i = 0; i < nf; ++i) {
        const Fan& fan = mf.fans[i];
        const int32_t n = expected_n[i];
        own_sum += 2 - ph_n[i];
        const int32_t dc = domain_corner_at[std::size_t(fan.vertex)];
        const bool listed_expected = n != 2 || dc >= 0;
        const int32_t match = match_of[i];
        if (match < 0) {
            if (listed_expected)
                p.note(p.corner_set, "the fan at vertex " + std::to_string(fan.vertex) + " (angle " + str(fan.angle) +
                                         ", n " + std::to_string(n) + ") is not in corners");
        } else {
            const FieldCorner& fc = f.corners[std::size_t(match)];
            if (!listed_expected)
                p.note(p.corner_set, "corners lists the fan at vertex " + std::to_string(fan.vertex) + " (angle " + str(fan.angle) +
                                         ", n " + std::to_string(fc.n) + "), which should have n = 2 and is no Domain corner");
            if (std::fabs(fc.angle - fan.angle) > 1e-9)
                p.note(p.corner_data, "corner at vertex " + std::to_string(fan.vertex) + ": angle " + str(fc.angle) + ", fan " + str(fan.angle));
            if (fc.n != n)
                p.note(p.corner_data, "corner at vertex " + std::to_string(fan.vertex) + ": n " + std::to_string(fc.n) + ", expected " +
                                          std::to_string(n) + " (fan angle " + str(fan.angle) + ", Domain corner " + std::to_string(dc) + ")");
            if (fc.domain_corner != dc)
                p.note(p.corner_data, "corner at vertex " + std::to_string(fan.vertex) + ": domain_corner " +
                                          std::to_string(fc.domain_corner) + ", expected " + std::to_string(dc));
        }
    }
    for (std::size_t c = 0; c < f.corners.size(); ++c)
        if (!used[c]) p.note(p.corner_set, "corner " + std::to_string(c) + " (vertex " + std::to_string(f.corners[c].vertex) + ") matches no fan");

    // Every Domain corner appears; where it is one fan (no feature ends there), with the Domain's n (Eq. 10).
    for (std::size_t c = 0; c < d.corners.size(); ++c) {
        int32_t found = 0;
        const int32_t v = mf.corner_vertex[c];
        for (const FieldCorner& fc : f.corners)
            if (fc.vertex == v) {
                ++found;
                if (mf.fan_count[std::size_t(v)] == 1 && fc.n != d.corners[c].n)
                    p.note(p.domain_corners, "Domain corner " + std::to_string(c) + ": n " + std::to_string(d.corners[c].n) +
                                                 ", field corner n " + std::to_string(fc.n));
                if (fc.domain_corner != int32_t(c))
                    p.note(p.domain_corners, "Domain corner " + std::to_string(c) + ": field corner names " + std::to_string(fc.domain_corner));
            }
        if (found == 0) p.note(p.domain_corners, "Domain corner " + std::to_string(c) + " missing from field corners");
    }

    // Fixed crosses (§4.2): at a Domain corner of angle a and n, the cross sits |a - n pi/2| / 2
    // from each edge (bisector-aligned for even n, offset by pi/4 for odd n); elsewhere it
    // follows an edge or takes the same symmetric position. At a junction one cross serves
    // several fans: it must take one of these positions in at least one of them.
    std::vector<char> junction_ok(std::size_t(nv), 0), junction_seen(std::size_t(nv), 0);
    for (std::size_t i = 0; i < nf; ++i) {
        const Fan& fan = mf.fans[i];
        const double t = theta(fan.vertex);
        const double d1 = fold(t - fan.start), d2 = fold(t - (fan.start + fan.angle));
        const double s = fold(std::fabs(fan.angle - expected_n[i] * kQuarter) / 2);
        const bool symmetric = std::fabs(d1 - s) <= kAngleTolerance && std::fabs(d2 - s) <= kAngleTolerance;
        const bool along_edge = std::min(d1, d2) <= kAngleTolerance;
        const bool at_corner = domain_corner_at[std::size_t(fan.vertex)] >= 0 && mf.fan_count[std::size_t(fan.vertex)] == 1;
        const std::string what = "vertex " + std::to_string(fan.vertex) + " (fan angle " + str(fan.angle) + ", n " +
                                 std::to_string(expected_n[i]) + "): cross " + str(t) + " is " + str(d1) + " and " + str(d2) +
                                 " from its edges, expected " + str(s);
        if (junction[i]) {
            junction_seen[std::size_t(fan.vertex)] = 1;
            if (symmetric || along_edge) junction_ok[std::size_t(fan.vertex)] = 1;
        } else if (at_corner) {
            if (!symmetric) p.note(p.aligned_corner, "Domain corner at " + what);
        } else {
            if (!symmetric && !along_edge) p.note(p.aligned_other, what);
            if (s > 1e-6) {  // a bent fan, where the two rules differ
                if (symmetric) ++p.fans_symmetric;
                else if (along_edge) ++p.fans_edge;
            }
        }
    }
    for (int32_t v = 0; v < nv; ++v)
        if (junction_seen[std::size_t(v)] && !junction_ok[std::size_t(v)])
            p.note(p.aligned_other, "junction vertex " + std::to_string(v) + ": the cross " + str(theta(v)) +
                                        " is neither symmetric in nor along an edge of any of its fans");

    // Poincare-Hopf (design §5), from the field's own data and from the fans found here; fans not
    // in corners have n = 2 and add nothing.
    int64_t lhs = 0;
    for (const Singularity& g : f.singularities) lhs -= g.k;
    const int64_t own = lhs + own_sum;
    for (const FieldCorner& fc : f.corners) lhs += 2 - fc.n;
    if (f.euler_characteristic != mf.euler)
        p.note(p.euler, "euler_characteristic " + std::to_string(f.euler_characteristic) + ", V - E + F of the cut mesh " +
                            std::to_string(mf.euler));
    if (expected_euler != 1000000 && mf.euler != expected_euler)
        p.note(p.euler, "V - E + F of the cut mesh " + std::to_string(mf.euler) + ", 1 - holes - free features " +
                            std::to_string(expected_euler));
    if (lhs != 4 * int64_t(mf.euler))
        p.note(p.ph, "-sum k + sum (2 - n_c) = " + std::to_string(lhs) + " != 4 chi = " + std::to_string(4 * mf.euler) + " (" +
                         std::to_string(f.singularities.size()) + " singularities, " + std::to_string(f.corners.size()) + " corners)");
    if (own != 4 * int64_t(mf.euler))
        p.note(p.ph_own, "with the fans' own Eq. 10: " + std::to_string(own) + " != 4 chi = " + std::to_string(4 * mf.euler));
    if (!f.poincare_hopf_ok) p.note(p.ph_flag, "poincare_hopf_ok is false");
    return p;
}

// --- running the stage ---

struct FieldRun {
    bool ok = false;
    Status status = Status::ok;
    std::string message;
    Problems problems;
    int32_t triangles = 0, singularities = 0, plus = 0, minus = 0, corners = 0, euler = 0;
    int32_t cancelled = 0;
    int64_t updates = 0;
};

FieldRun run_and_check(const Domain& d, const FieldOptions& options, int32_t expected_euler = 1000000) {
    FieldRun r;
    Metric metric(d);
    std::pmr::monotonic_buffer_resource arena;
    try {
        TriMesh mesh = crossblock::triangulate(d, metric, TriangulateOptions{}, &arena);
        r.triangles = mesh.triangle_count();
        CrossField f = crossblock::compute_cross_field(d, mesh, metric, options, &arena);
        r.ok = true;
        MeshFacts mf = mesh_facts(d, mesh);
        r.problems = check_field(d, mesh, f, mf, expected_euler);
        r.singularities = int32_t(f.singularities.size());
        r.plus = f.singularity_count(1);
        r.minus = f.singularity_count(-1);
        r.corners = int32_t(f.corners.size());
        r.euler = f.euler_characteristic;
        r.cancelled = f.cancelled_pairs;
        r.updates = f.smooth_updates;
    } catch (const Failure& x) {
        r.status = x.status();
        r.message = x.message();
    } catch (const std::bad_alloc&) {
        r.status = Status::nomem;
        r.message = "std::bad_alloc";
    }
    return r;
}

// Sizes kept within a factor of 10 of the domain, as the triangulator's family does, so that
// hundreds of domains stay fast.
DomainSpec random_small_spec(Rng& rng) {
    DomainSpec s = cbtest::random_domain(rng);
    if (s.size > 0) s.size = std::max(s.size, 0.05);
    for (auto& ms : s.metric) {
        ms.h1 = std::max(ms.h1, 0.04);
        ms.h2 = std::max(ms.h2, 0.04);
    }
    return s;
}

// --- the family: random domains and their similar copies, run once, checked by several tests ---

struct FamilyReport {
    int32_t domains = 0, runs = 0, threw = 0, dirty_runs = 0;
    int64_t triangles = 0, singularities = 0, cancelled = 0;
    int32_t same_count_all_copies = 0;
    Problems total;
    std::string first_throw, first_ph, first_corner, first_alignment, first_local, first_other;
};

constexpr int32_t kFamilyDomains = CB_TEST_FIELD_SANITIZED ? 100 : 500;

void note_first(std::string& slot, uint64_t seed, const char* copy, const std::string& what) {
    if (slot.empty()) slot = "seed " + std::to_string(seed) + " (" + copy + "): " + what;
}

const FamilyReport& family() {
    static FamilyReport report;
    static bool done = false;
    if (done) return report;
    done = true;
    Rng rng(20250117);
    for (int32_t k = 0; k < kFamilyDomains; ++k) {
        const uint64_t seed = rng.next();
        Rng local(seed);
        DomainSpec base = random_small_spec(local);
        const int32_t expected_euler = 1 - int32_t(base.holes.size()) - int32_t(base.features.size());
        struct Copy {
            const char* name;
            DomainSpec spec;
        };
        const double a1 = local.uniform(0, 2 * kPi), a2 = local.uniform(0, 2 * kPi), a3 = local.uniform(0, 2 * kPi);
        Copy copies[] = {
            {"as generated", base},
            {"rotated", cbtest::transformed(base, 1, a1, {local.uniform(-5, 5), local.uniform(-5, 5)})},
            {"scaled 1e-3 and rotated", cbtest::transformed(base, 1e-3, a2, {1e-3 * local.uniform(-5, 5), 0})},
            {"scaled 1e3 and rotated", cbtest::transformed(base, 1e3, a3, {0, 1e3 * local.uniform(-5, 5)})},
        };
        ++report.domains;
        int32_t counts[4] = {-1, -1, -1, -1};
        int32_t ci = 0;
        for (Copy& c : copies) {
            Domain d(std::pmr::new_delete_resource());
            std::string error;
            if (!read_domain(d, cbtest::render_cbg(c.spec), &error)) {
                ++report.threw;
                note_first(report.first_throw, seed, c.name, "invalid domain: " + error);
                continue;
            }
            FieldRun r = run_and_check(d, FieldOptions{}, expected_euler);
            ++report.runs;
            if (!r.ok) {
                // CB_FIELD_VERBOSE=1 in the environment lists every run that threw or has a problem, with its seed.
                if (std::getenv("CB_FIELD_VERBOSE"))
                    std::printf("THREW seed %llu (%s): %s\n", (unsigned long long)seed, c.name, r.message.c_str());
                ++report.threw;
                note_first(report.first_throw, seed, c.name, std::string(crossblock::status_string(r.status)) + ": " + r.message);
                continue;
            }
            counts[ci++] = r.singularities;
            report.triangles += r.triangles;
            report.singularities += r.singularities;
            report.cancelled += r.cancelled;
            const Problems& p = r.problems;
            if (p.total() != 0) ++report.dirty_runs;
            if (std::getenv("CB_FIELD_VERBOSE") && p.total() != 0)
                std::printf("DIRTY seed %llu (%s): ph %lld own %lld eu %lld cs %lld cd %lld dc %lld al %lld/%lld loc %lld: %s\n",
                            (unsigned long long)seed, c.name, (long long)p.ph, (long long)p.ph_own, (long long)p.euler,
                            (long long)p.corner_set, (long long)p.corner_data, (long long)p.domain_corners,
                            (long long)p.aligned_corner, (long long)p.aligned_other, (long long)p.local(), p.first.c_str());
            if (p.poincare_hopf() || p.arrays) note_first(report.first_ph, seed, c.name, p.first);
            if (p.corners()) note_first(report.first_corner, seed, c.name, p.first);
            if (p.alignment()) note_first(report.first_alignment, seed, c.name, p.first);
            if (p.local()) note_first(report.first_local, seed, c.name, p.first);
            report.total.add(p);
        }
        if (ci == 4 && counts[0] == counts[1] && counts[1] == counts[2] && counts[2] == counts[3]) ++report.same_count_all_copies;
    }
    return report;
}

void print_family(const FamilyReport& r) {
    MESSAGE(r.domains << " random domains x 4 copies: " << r.runs << " runs, " << r.threw << " threw, " << r.dirty_runs
                      << " with a problem; " << r.triangles << " triangles, " << r.singularities << " singularities, "
                      << r.cancelled << " Eq. 20 pairs; " << r.same_count_all_copies
                      << " domains with one singularity count in all 4 copies");
}

}  // namespace

// --- the family ----------------------------------------------------------------------------------

TEST_CASE("field: Poincare-Hopf holds exactly on random domains with holes and features, scaled 1e-3 and 1e3 and rotated") {
    const FamilyReport& r = family();
    print_family(r);
    INFO("first exception: " << r.first_throw);
    INFO("first Poincare-Hopf problem: " << r.first_ph);
    CHECK(r.runs == 4 * kFamilyDomains);
    CHECK(r.threw == 0);
    CHECK(r.total.arrays == 0);
    CHECK(r.total.ph == 0);       // from field.singularities and field.corners
    CHECK(r.total.ph_own == 0);   // from the fans found here, n by Eq. 10
    CHECK(r.total.euler == 0);    // field.euler_characteristic == V - E + F of the cut mesh == 1 - H - free features
    CHECK(r.total.ph_flag == 0);  // field.poincare_hopf_ok
}

TEST_CASE("field: corners are exactly the fans with n_c != 2 and the Domain corners, each with the Domain's n (Eq. 10)") {
    const FamilyReport& r = family();
    INFO("first corner problem: " << r.first_corner);
    MESSAGE(r.total.tie_fans << " fans at an exact Eq. 10 tie (angle an odd multiple of 45 degrees, e.g. a regular octagon hole), "
                             << r.total.tie_disagreements << " of them with a field n that is not the Domain's");
    CHECK(r.threw == 0);
    CHECK(r.total.domain_corners == 0);
    CHECK(r.total.corner_set == 0);
    CHECK(r.total.corner_data == 0);
}

TEST_CASE("field: boundary and feature crosses follow an edge, and at Domain corners sit |a - n pi/2| / 2 from both edges (§4.2)") {
    const FamilyReport& r = family();
    INFO("first alignment problem: " << r.first_alignment);
    MESSAGE("bent fans off Domain corners: " << r.total.fans_symmetric << " crosses symmetric, " << r.total.fans_edge
                                             << " along one edge");
    CHECK(r.threw == 0);
    CHECK(r.total.aligned_corner == 0);
    CHECK(r.total.aligned_other == 0);
}

TEST_CASE("field: local properties: theta, fixed, distance, Delta theta mod pi/2, Eq. 19 from edge_delta, |k| <= 1, singularities == triangles with k != 0") {
    const FamilyReport& r = family();
    INFO("first local problem: " << r.first_local);
    MESSAGE(r.total.moved_edges << " edges moved by Eq. 20 in the family, " << r.cancelled << " pairs cancelled");
    CHECK(r.threw == 0);
    CHECK(r.total.frames == 0);
    CHECK(r.total.theta == 0);
    CHECK(r.total.fixed == 0);
    CHECK(r.total.distance == 0);
    CHECK(r.total.delta_mod == 0);
    CHECK(r.total.delta_range == 0);
    CHECK(r.total.eq19 == 0);
    CHECK(r.total.k_range == 0);
    CHECK(r.total.singular_list == 0);
}

TEST_CASE("field: features ending on loops and in corners, chords, T- and Y-junctions: Poincare-Hopf with the cut surface's chi") {
    struct Case {
        const char* name;
        const char* body;
        int32_t euler;  // of the surface cut open along loops and features, by hand
    };
    const Case cases[] = {
        {"a feature from the middle of a side", "rect 0 0 2 1\nfeature\n p 0 0.5\n p 1 0.5\nend\n", 1},
        {"a free T-junction", "rect 0 0 2 1\nfeature\n p 0.5 0.5\n p 1 0.5\n p 1.5 0.5\nend\nfeature\n p 1 0.5\n p 1 0.8\nend\n", 0},
        {"a free Y-junction (three 120 degree fans)",
         "rect 0 0 2 2\nfeature\n p 1 1\n p 1 1.5\nend\nfeature\n p 1 1\n p 0.5669872981077807 0.75\nend\n"
         "feature\n p 1 1\n p 1.4330127018922193 0.75\nend\n", 0},
        {"a chord splitting the domain in two", "rect 0 0 2 1\nfeature\n p 1 0\n p 1 1\nend\n", 2},
        {"a feature joining the outer loop to a hole", "rect 0 0 2 2\nrect 0.5 0.5 1.5 1.5\nfeature\n p 0 1\n p 0.5 1\nend\n", 1},
        {"a feature ending in a corner", "rect 0 0 2 1\nfeature\n p 0 0\n p 0.7 0.4\nend\n", 1},
        {"a feature ending in a hole's corner", "rect 0 0 2 2\nrect 0.5 0.5 1.5 1.5\nfeature\n p 1.5 1.5\n p 1.8 1.8\nend\n", 0},
        // The triangulator's test domain: one feature joins the outer loop to the hole, one runs
        // from it to an outer corner, one from the right side to a T on the first, and one from
        // inside to a corner of the hole: 0 + 1 + 1 + 1 + 0.
        {"the triangulator's junction domain",
         "rect 0 0 2 2\nrect 1.2 1.2 1.6 1.6\nfeature\n p 0.25 0\n p 0.75 0.5\n p 1.2 1.4\nend\n"
         "feature\n p 0.75 0.5\n p 0 2\nend\nfeature\n p 2 0.1875\n p 0.5 0.25\nend\nfeature\n p 1.9 1.9\n p 1.6 1.6\nend\n", 3},
    };
    for (const Case& c : cases) {
        for (double size : {0.1, 0.05}) {
            std::ostringstream text;
            text << "crossblock 1\nsize " << size << "\n" << c.body;
            Domain d(std::pmr::new_delete_resource());
            std::string error;
            const std::string name = c.name;
            CAPTURE(name);
            CAPTURE(size);
            INFO(error);
            REQUIRE(read_domain(d, text.str(), &error));
            FieldRun r = run_and_check(d, FieldOptions{}, c.euler);
            INFO(r.message);
            REQUIRE(r.ok);
            INFO(r.problems.first);
            CHECK(r.problems.total() == 0);
            CHECK(r.euler == c.euler);
            MESSAGE(name << " at size " << size << ": chi " << r.euler << ", " << r.singularities << " singularities ("
                         << r.plus << " k=+1, " << r.minus << " k=-1), " << r.corners << " corners");
        }
    }
}

// --- known answers ---------------------------------------------------------------------------------

namespace {

struct Known {
    const char* name;
    const char* body;  // after 'crossblock 1' and 'size H'
    double size;
    int32_t euler;
    int32_t expected, expected_k;  // singularity count, and the k of every one
};

const Known kKnown[] = {
    {"unit square", "rect 0 0 1 1\n", 0.05, 1, 0, 0},
    {"disk", "circle 0 0 1\n", 0.1, 1, 4, -1},
    {"L-shape", "loop\n p 0 0\n p 2 0\n p 2 1\n p 1 1\n p 1 2\n p 0 2\nend\n", 0.05, 1, 0, 0},
    {"square with a circular hole", "rect 0 0 2 2\ncircle 1 1 0.4\n", 0.05, 0, 4, 1},
};

std::string known_text(const Known& k, double size) {
    std::ostringstream s;
    s.precision(17);
    s << "crossblock 1\nsize " << size << "\n" << k.body;
    return s.str();
}

}  // namespace

TEST_CASE("field: known answers at sizes h, h/2, h/4: square 0, disk 4 with k = -1, L-shape 0, square with a hole 4 with k = +1") {
    for (const Known& k : kKnown) {
        for (int32_t level = 0; level < 3; ++level) {
            const double h = k.size / double(1 << level);
            Domain d(std::pmr::new_delete_resource());
            REQUIRE(read_domain(d, known_text(k, h)));
            FieldRun r = run_and_check(d, FieldOptions{}, k.euler);
            const std::string name = k.name;
            CAPTURE(name);
            CAPTURE(h);
            INFO(r.message);
            REQUIRE(r.ok);
            MESSAGE(name << " at h = " << h << ": " << r.triangles << " triangles, " << r.singularities
                           << " singularities (" << r.plus << " k=+1, " << r.minus << " k=-1), " << r.corners
                           << " corners, chi " << r.euler << ", " << r.cancelled << " Eq. 20 pairs");
            INFO(r.problems.first);
            CHECK(r.problems.total() == 0);
            CHECK(r.euler == k.euler);
            CHECK(r.singularities == k.expected);
            if (k.expected_k == 1) CHECK(r.plus == k.expected);
            if (k.expected_k == -1) CHECK(r.minus == k.expected);
        }
    }
}

TEST_CASE("field: the eikonal distance is close to the exact distance to the boundary on the square and the disk") {
    struct Shape {
        const char* name;
        const char* text;
        double h;
        bool disk;
    };
    const Shape shapes[] = {{"unit square", "crossblock 1\nsize 0.025\nrect 0 0 1 1\n", 0.025, false},
                            {"unit disk", "crossblock 1\nsize 0.05\ncircle 0 0 1\n", 0.05, true}};
    for (const Shape& s : shapes) {
        Domain d(std::pmr::new_delete_resource());
        REQUIRE(read_domain(d, s.text));
        Metric metric(d);
        std::pmr::monotonic_buffer_resource arena;
        TriMesh mesh = crossblock::triangulate(d, metric, TriangulateOptions{}, &arena);
        CrossField f = crossblock::compute_cross_field(d, mesh, metric, FieldOptions{}, &arena);
        REQUIRE(f.distance.size() == mesh.vertices.size());
        double worst = 0, far = 0;
        for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
            Vec2 p = mesh.vertices[v];
            // The disk's polygon lies inside the circle by at most 1 - cos(pi/N): the exact distance
            // to it differs from 1 - r by less than that.
            double exact = s.disk ? 1 - std::hypot(p.x, p.y)
                                  : std::min({p.x, 1 - p.x, p.y, 1 - p.y});
            worst = std::max(worst, std::fabs(f.distance[v] - exact));
            far = std::max(far, f.distance[v]);
        }
        MESSAGE(std::string(s.name) << ": largest |distance - exact| = " << worst << " (h = " << s.h << "), largest distance " << far);
        CHECK(worst <= s.h);
        CHECK(far > (s.disk ? 0.9 : 0.45));
    }
}

// --- the metric matters ----------------------------------------------------------------------------

namespace {

// Isotropic h growing exponentially along x (paper Fig. 13's high-priority grading).
struct Grading {
    double h0 = 0.01, rate = 1;
    bool fail = false;
};

int32_t graded_metric(void* user, double x, double, double, double* h1, double* h2, double* angle_deg) {
    const Grading* g = static_cast<const Grading*>(user);
    if (g->fail) return 7;
    *h1 = *h2 = g->h0 * std::exp(g->rate * x);
    *angle_deg = 0;
    return 0;
}

}  // namespace

TEST_CASE("field: a strongly graded metric gives a rectangle +1/-1 singularity pairs, a uniform one none (paper Fig. 13)") {
    const std::string text = "crossblock 1\nsize 0.05\nrect 0 0 4 1\n";
    // h from 0.01 to 1.5 along the rectangle: the pair appears from a rate of about 1 (0.75 gives
    // none), at every mesh size tried (h0 = 0.02, 0.01, 0.005).
    Grading grading;
    grading.h0 = 0.01;
    grading.rate = 1.25;
    Domain graded(std::pmr::new_delete_resource()), uniform(std::pmr::new_delete_resource());
    REQUIRE(read_domain(graded, text));
    REQUIRE(read_domain(uniform, text));
    graded.metric_fn = graded_metric;
    graded.metric_user = &grading;
    Metric graded_metric_(graded), uniform_metric(uniform);
    std::pmr::monotonic_buffer_resource arena;

    TriMesh graded_mesh = crossblock::triangulate(graded, graded_metric_, TriangulateOptions{}, &arena);
    TriMesh uniform_mesh = crossblock::triangulate(uniform, uniform_metric, TriangulateOptions{}, &arena);
    CrossField a = crossblock::compute_cross_field(graded, graded_mesh, graded_metric_, FieldOptions{}, &arena);
    CrossField b = crossblock::compute_cross_field(uniform, uniform_mesh, uniform_metric, FieldOptions{}, &arena);
    // The same graded mesh with the uniform metric: the field stage alone makes the difference.
    CrossField c = crossblock::compute_cross_field(graded, graded_mesh, uniform_metric, FieldOptions{}, &arena);
    MESSAGE("graded (h = " << grading.h0 << " exp(" << grading.rate << " x)), " << graded_mesh.triangle_count()
                           << " triangles: " << a.singularity_count(1) << " k=+1, " << a.singularity_count(-1)
                           << " k=-1, " << a.cancelled_pairs << " Eq. 20 pairs");
    MESSAGE("uniform, " << uniform_mesh.triangle_count() << " triangles: " << b.singularities.size()
                        << " singularities; graded mesh, uniform metric: " << c.singularities.size());
    for (const CrossField* f : {&a, &b, &c}) {
        const TriMesh& m = f == &b ? uniform_mesh : graded_mesh;
        const Domain& dom = f == &b ? uniform : graded;
        Problems p = check_field(dom, m, *f, mesh_facts(dom, m), 1);
        INFO(p.first);
        CHECK(p.total() == 0);
    }
    CHECK(a.singularity_count(1) >= 1);
    CHECK(a.singularity_count(-1) >= 1);
    CHECK(a.singularity_count(1) == a.singularity_count(-1));
    CHECK(b.singularities.empty());
    CHECK(c.singularities.empty());
}

TEST_CASE("field: a constant anisotropic metric at 30 degrees turns the interior crosses towards 30 degrees (w2 = 50 vs w2 = 0)") {
    Domain d(std::pmr::new_delete_resource());
    REQUIRE(read_domain(d, "crossblock 1\nrect 0 0 1 1\nmetric 0.5 0.5 0.1 0.025 30\n"));
    Metric metric(d);
    std::pmr::monotonic_buffer_resource arena;
    TriMesh mesh = crossblock::triangulate(d, metric, TriangulateOptions{}, &arena);
    auto mean_deviation = [&](const CrossField& f) {
        double sum = 0;
        int64_t n = 0;
        for (std::size_t v = 0; v < f.theta.size(); ++v) {
            if (f.fixed[v]) continue;
            sum += fold(f.theta[v] - kPi / 6);
            ++n;
        }
        return n ? sum / double(n) : 0.0;
    };
    FieldOptions with, without;
    without.w2 = 0;
    CrossField a = crossblock::compute_cross_field(d, mesh, metric, with, &arena);
    CrossField b = crossblock::compute_cross_field(d, mesh, metric, without, &arena);
    const double ma = mean_deviation(a), mb = mean_deviation(b);
    MESSAGE("mean interior deviation from 30 degrees (mod 90, in [0, 45]): w2 = 50: " << ma * 180 / kPi
                                                                                   << " deg, w2 = 0: " << mb * 180 / kPi
                                                                                   << " deg (" << mesh.triangle_count()
                                                                                   << " triangles)");
    CHECK(ma < mb);
    CHECK(a.poincare_hopf_ok);
    CHECK(b.poincare_hopf_ok);
}

// --- smoothing ---------------------------------------------------------------------------------------

namespace {

// Eq. 17 / 18 summed over edges: w_e, the area of the triangles sharing edge e, times xi.
double smoothness_energy(const TriMesh& m, const CrossField& f) {
    const std::size_t ne = f.edges.edge_vertices.size() / 2;
    auto area = [&](int32_t t) {
        if (t < 0) return 0.0;
        Vec2 a = m.vertices[std::size_t(m.triangles[3 * std::size_t(t)])];
        Vec2 b = m.vertices[std::size_t(m.triangles[3 * std::size_t(t) + 1])];
        Vec2 c = m.vertices[std::size_t(m.triangles[3 * std::size_t(t) + 2])];
        return 0.5 * crossblock::cross(b - a, c - a);
    };
    double e = 0;
    for (std::size_t k = 0; k < ne; ++k) {
        const double w = area(f.edges.edge_triangles[2 * k]) + area(f.edges.edge_triangles[2 * k + 1]);
        e += w * xi(f.theta[std::size_t(f.edges.edge_vertices[2 * k])], f.theta[std::size_t(f.edges.edge_vertices[2 * k + 1])]);
    }
    return e;
}

}  // namespace

TEST_CASE("field: smoothing (Alg. 3) never raises the Eq. 18 energy, iteration by iteration, and leaves fixed crosses alone") {
    Rng rng(77);
    const int32_t domains = CB_TEST_FIELD_SANITIZED ? 3 : 10;
    double worst_ratio = 0;
    for (int32_t k = 0; k < domains; ++k) {
        const uint64_t seed = rng.next();
        Rng local(seed);
        DomainSpec s = random_small_spec(local);
        Domain d(std::pmr::new_delete_resource());
        REQUIRE(read_domain(d, cbtest::render_cbg(s)));
        Metric metric(d);
        std::pmr::monotonic_buffer_resource arena;
        TriMesh mesh = crossblock::triangulate(d, metric, TriangulateOptions{}, &arena);
        double energy[4];
        std::vector<double> fixed_theta[4];
        int64_t updates[4];
        int32_t ran[4];
        for (int32_t it = 0; it <= 3; ++it) {
            FieldOptions o;
            o.smooth_iterations = it;
            std::string failure;
            CrossField f(&arena);
            try {
                f = crossblock::compute_cross_field(d, mesh, metric, o, &arena);
            } catch (const Failure& x) {
                failure = x.message();
            }
            CAPTURE(seed);
            CAPTURE(it);
            INFO(failure);
            REQUIRE(failure.empty());
            energy[it] = smoothness_energy(mesh, f);
            updates[it] = f.smooth_updates;
            ran[it] = f.smooth_iterations_run;
            for (std::size_t v = 0; v < f.theta.size(); ++v)
                if (f.fixed[v]) fixed_theta[it].push_back(f.theta[v]);
        }
        CAPTURE(seed);
        INFO("energy after 0..3 iterations: " << energy[0] << " " << energy[1] << " " << energy[2] << " " << energy[3]);
        CHECK(energy[3] <= energy[0]);
        CHECK(energy[1] <= energy[0] * (1 + 1e-12));
        CHECK(energy[2] <= energy[1] * (1 + 1e-12));
        CHECK(energy[3] <= energy[2] * (1 + 1e-12));
        CHECK(updates[0] == 0);
        CHECK(ran[0] == 0);
        CHECK(ran[3] >= 1);
        CHECK(ran[3] <= 3);
        CHECK(updates[3] >= updates[1]);
        for (int32_t it = 1; it <= 3; ++it) CHECK(fixed_theta[it] == fixed_theta[0]);
        worst_ratio = std::max(worst_ratio, energy[0] > 0 ? energy[3] / energy[0] : 0);
    }
    MESSAGE("largest energy(3 iterations) / energy(0 iterations) over " << domains << " random domains: " << worst_ratio);
}

// --- determinism, memory, failures ---------------------------------------------------------------------

namespace {

template <class T>
bool same_bits(const std::pmr::vector<T>& a, const std::pmr::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool same_corners(const std::pmr::vector<FieldCorner>& a, const std::pmr::vector<FieldCorner>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (a[i].vertex != b[i].vertex || std::memcmp(&a[i].angle, &b[i].angle, sizeof(double)) != 0 ||
            std::memcmp(&a[i].start, &b[i].start, sizeof(double)) != 0 || a[i].n != b[i].n ||
            a[i].domain_corner != b[i].domain_corner)
            return false;
    return true;
}

}  // namespace

TEST_CASE("field: the same input twice gives bit-identical crosses, deltas, singularities and corners, on any memory") {
    Rng rng(4242);
    const int32_t domains = CB_TEST_FIELD_SANITIZED ? 4 : 12;
    for (int32_t k = 0; k < domains + 2; ++k) {
        const uint64_t seed = rng.next();
        Rng local(seed);
        std::string text = k < domains ? cbtest::render_cbg(random_small_spec(local))
                                       : known_text(kKnown[k == domains ? 1 : 3], kKnown[k == domains ? 1 : 3].size);
        Domain d(std::pmr::new_delete_resource());
        REQUIRE(read_domain(d, text));
        Metric metric(d);
        std::pmr::monotonic_buffer_resource mesh_memory;
        TriMesh mesh = crossblock::triangulate(d, metric, TriangulateOptions{}, &mesh_memory);
        std::pmr::monotonic_buffer_resource a_memory;
        crossblock::Arena b_memory(nullptr, nullptr, nullptr, 0);
        CrossField a = crossblock::compute_cross_field(d, mesh, metric, FieldOptions{}, &a_memory);
        CrossField b = crossblock::compute_cross_field(d, mesh, metric, FieldOptions{}, &b_memory);
        CAPTURE(seed);
        CHECK(same_bits(a.theta, b.theta));
        CHECK(same_bits(a.fixed, b.fixed));
        CHECK(same_bits(a.distance, b.distance));
        CHECK(same_bits(a.edge_delta, b.edge_delta));
        CHECK(same_bits(a.triangle_k, b.triangle_k));
        CHECK(same_bits(a.singularities, b.singularities));
        CHECK(same_corners(a.corners, b.corners));
        CHECK(same_bits(a.edges.edge_vertices, b.edges.edge_vertices));
        CHECK(same_bits(a.edges.triangle_edges, b.edges.triangle_edges));
        CHECK(a.cancelled_pairs == b.cancelled_pairs);
        CHECK(a.smooth_updates == b.smooth_updates);
        CHECK(a.smooth_iterations_run == b.smooth_iterations_run);
    }
}

using cbtest::CountingResource;
using cbtest::DefaultResourceGuard;

TEST_CASE("field: all memory comes from the resource given, the field lives there, and running out throws bad_alloc") {
    Domain d(std::pmr::new_delete_resource());
    REQUIRE(read_domain(d, "crossblock 1\nsize 0.02\nrect 0 0 1 1\ncircle 0.5 0.5 0.2\nfeature\n p 0.1 0.1\n p 0.3 0.2\nend\n"));
    Metric metric(d);
    std::pmr::monotonic_buffer_resource mesh_memory;
    TriMesh mesh = crossblock::triangulate(d, metric, TriangulateOptions{}, &mesh_memory);
    CountingResource counting;
    {
        DefaultResourceGuard guard;
        CrossField f = crossblock::compute_cross_field(d, mesh, metric, FieldOptions{}, &counting);
        CHECK(f.theta.get_allocator().resource() == &counting);
        CHECK(f.singularities.get_allocator().resource() == &counting);
        CHECK(f.corners.get_allocator().resource() == &counting);
        CHECK(f.edges.edge_vertices.get_allocator().resource() == &counting);
        CHECK(f.edges.vertex_triangles.get_allocator().resource() == &counting);
        CHECK(counting.calls > 0);
        MESSAGE("field working set: " << double(counting.peak) / mesh.triangle_count() << " bytes per triangle ("
                                       << mesh.triangle_count() << " triangles)");
        CHECK(counting.peak < 600 * std::size_t(mesh.triangle_count()));
    }
    CHECK(counting.live == 0);

    alignas(std::max_align_t) static unsigned char small[4096];
    crossblock::Arena tiny(small, sizeof small);
    CHECK_THROWS_AS(crossblock::compute_cross_field(d, mesh, metric, FieldOptions{}, &tiny), std::bad_alloc);
}

TEST_CASE("field: a failing metric callback stops the stage with Status::stage") {
    Grading grading;
    grading.h0 = 0.05;
    grading.rate = 0.2;
    Domain d(std::pmr::new_delete_resource());
    REQUIRE(read_domain(d, "crossblock 1\nrect 0 0 2 1\n"));
    d.metric_fn = graded_metric;
    d.metric_user = &grading;
    Metric metric(d);
    std::pmr::monotonic_buffer_resource arena;
    TriMesh mesh = crossblock::triangulate(d, metric, TriangulateOptions{}, &arena);
    CHECK(crossblock::compute_cross_field(d, mesh, metric, FieldOptions{}, &arena).poincare_hopf_ok);
    grading.fail = true;
    Status status = Status::ok;
    try {
        crossblock::compute_cross_field(d, mesh, metric, FieldOptions{}, &arena);
    } catch (const Failure& f) {
        status = f.status();
    }
    CHECK(status == Status::stage);
}

// --- the edges the stage walks ---------------------------------------------------------------------------

TEST_CASE("mesh edges: every edge once, lower vertex first, left and right triangles, tags, triangles round each vertex") {
    Rng rng(31337);
    for (int32_t k = 0; k < 20; ++k) {
        const uint64_t seed = rng.next();
        Rng local(seed);
        Domain d(std::pmr::new_delete_resource());
        REQUIRE(read_domain(d, cbtest::render_cbg(random_small_spec(local))));
        Metric metric(d);
        std::pmr::monotonic_buffer_resource arena;
        TriMesh m = crossblock::triangulate(d, metric, TriangulateOptions{}, &arena);
        MeshEdges e = crossblock::build_mesh_edges(m, &arena);
        MeshFacts mf = mesh_facts(d, m);
        CAPTURE(seed);
        const int32_t nt = m.triangle_count(), nv = m.vertex_count(), ne = e.edge_count();
        REQUIRE(int64_t(ne) == mf.edges);
        REQUIRE(e.edge_vertices.size() == 2 * std::size_t(ne));
        REQUIRE(e.edge_triangles.size() == 2 * std::size_t(ne));
        REQUIRE(e.triangle_edges.size() == 3 * std::size_t(nt));
        REQUIRE(e.vertex_triangle_start.size() == std::size_t(nv) + 1);
        int64_t bad_order = 0, bad_slot = 0, bad_side = 0, bad_tag = 0, bad_fan = 0;
        std::vector<int32_t> seen(std::size_t(ne), 0);
        for (int32_t k2 = 0; k2 < ne; ++k2)
            bad_order += !(e.edge_vertices[2 * std::size_t(k2)] < e.edge_vertices[2 * std::size_t(k2) + 1]);
        for (int32_t t = 0; t < nt; ++t)
            for (int32_t i = 0; i < 3; ++i) {
                const std::size_t h = 3 * std::size_t(t) + std::size_t(i);
                const int32_t ed = e.triangle_edges[h];
                const int32_t a = m.triangles[3 * std::size_t(t) + std::size_t((i + 1) % 3)];
                const int32_t b = m.triangles[3 * std::size_t(t) + std::size_t((i + 2) % 3)];
                if (ed < 0 || ed >= ne) {
                    ++bad_slot;
                    continue;
                }
                ++seen[std::size_t(ed)];
                const int32_t lo = std::min(a, b), hi = std::max(a, b);
                if (e.edge_vertices[2 * std::size_t(ed)] != lo || e.edge_vertices[2 * std::size_t(ed) + 1] != hi) ++bad_slot;
                // t has a -> b counter-clockwise: it is on the left of a -> b.
                const int32_t side = a < b ? 0 : 1;
                if (e.edge_triangles[2 * std::size_t(ed) + std::size_t(side)] != t ||
                    e.edge_triangles[2 * std::size_t(ed) + std::size_t(1 - side)] != m.neighbours[h])
                    ++bad_side;
                if (e.edge_tags[std::size_t(ed)] != m.edge_tags[h]) ++bad_tag;
            }
        for (int32_t k2 = 0; k2 < ne; ++k2) {
            const bool boundary = e.edge_triangles[2 * std::size_t(k2)] < 0 || e.edge_triangles[2 * std::size_t(k2) + 1] < 0;
            if (seen[std::size_t(k2)] != (boundary ? 1 : 2)) ++bad_slot;
        }
        for (int32_t v = 0; v < nv; ++v) {
            int32_t previous = -1;
            for (int32_t s = e.vertex_triangle_start[std::size_t(v)]; s < e.vertex_triangle_start[std::size_t(v) + 1]; ++s) {
                const int32_t t = e.vertex_triangles[std::size_t(s)];
                bool has = t >= 0 && t < nt && t > previous;
                if (has) has = m.triangles[3 * std::size_t(t)] == v || m.triangles[3 * std::size_t(t) + 1] == v || m.triangles[3 * std::size_t(t) + 2] == v;
                bad_fan += !has;
                previous = t;
            }
        }
        if (e.vertex_triangles.size() != 3 * std::size_t(nt)) ++bad_fan;
        CHECK(bad_order == 0);
        CHECK(bad_slot == 0);
        CHECK(bad_side == 0);
        CHECK(bad_tag == 0);
        CHECK(bad_fan == 0);
    }
}
