// Seeds of the separatrices (see trace_seeds.hpp).
#include "layout/trace_seeds.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

#include "field/angles.hpp"
#include "layout/trace_chart.hpp"

namespace crossblock {

namespace {

constexpr double kTwoPi = 2 * kPi;
constexpr int32_t kSamples = 64;  // per edge, before bisection

inline Vec2 pv(const TriMesh& m, int32_t v) { return m.vertices[std::size_t(v)]; }

// The triangle round v whose corner wedge holds direction d (the first in index order, or the
// nearest miss), restricted to triangles whose wedge lies within the fan's angular range.
int32_t wedge_triangle(const TriMesh& mesh, const CrossField& field, int32_t v, Vec2 d) {
    const MeshEdges& edges = field.edges;
    const Vec2 pw = pv(mesh, v);
    int32_t chosen = -1;
    double chosen_score = -HUGE_VAL;
    for (int32_t k = edges.vertex_triangle_start[std::size_t(v)]; k < edges.vertex_triangle_start[std::size_t(v) + 1]; ++k) {
        const int32_t t = edges.vertex_triangles[std::size_t(k)];
        const int32_t j = corner_of(mesh, t, v);
        const Vec2 a = pv(mesh, mesh.triangles[3 * std::size_t(t) + std::size_t((j + 1) % 3)]) - pw;
        const Vec2 b = pv(mesh, mesh.triangles[3 * std::size_t(t) + std::size_t((j + 2) % 3)]) - pw;
        const double score = std::min(cross(a, d) / std::sqrt(dot(a, a)), cross(d, b) / std::sqrt(dot(b, b)));
        if (dot(a, d) < 0 && dot(b, d) < 0) continue;  // facing away
        if (score > chosen_score) {
            chosen_score = score;
            chosen = t;
        }
        if (score >= 0) break;
    }
    return chosen;
}

// On a surface: the triangle round v whose wedge in v's chart holds chart direction
// `direction` (the first in index order, or the nearest miss), and the direction in that
// triangle's own chart. A corner lies on a loop or feature, whose chart keeps true angles.
int32_t chart_wedge_triangle(const TriMesh& mesh, const CrossField& field, int32_t v, double& direction) {
    const MeshEdges& edges = field.edges;
    int32_t chosen = -1;
    double chosen_score = -HUGE_VAL, chosen_offset = 0;
    for (int32_t k = edges.vertex_triangle_start[std::size_t(v)]; k < edges.vertex_triangle_start[std::size_t(v) + 1]; ++k) {
        const int32_t t = edges.vertex_triangles[std::size_t(k)];
        const std::size_t slot = 3 * std::size_t(t) + std::size_t(corner_of(mesh, t, v));
        const double offset = std::remainder(direction - field.corner_direction[slot], kTwoPi);
        const double score = std::min(offset, field.corner_angle[slot] - offset);
        if (score > chosen_score) {
            chosen_score = score;
            chosen = t;
            chosen_offset = std::min(std::max(offset, 0.0), field.corner_angle[slot]);
        }
        if (score >= 0) break;
    }
    if (chosen < 0) return chosen;
    const PlacedTriangle pt = own_chart(mesh, chosen);
    const int32_t j = corner_of(mesh, chosen, v);
    const Vec2 e = pt.p[(j + 1) % 3] - pt.p[j];
    direction = std::atan2(e.y, e.x) + chosen_offset;
    return chosen;
}

}  // namespace

double star_direction(const TriMesh& mesh, const CrossField& field, const Singularity& s) {
    const int32_t t = s.triangle;
    const PlacedTriangle pt = own_chart(mesh, t);
    const Vec2 c = space_to_chart(mesh, pt, s.at);
    double best_g = HUGE_VAL, best_dir = 0;
    for (int32_t i = 0; i < 3; ++i) {
        const int32_t e = field.edges.triangle_edges[3 * std::size_t(t) + std::size_t(i)];
        const int32_t va = field.edges.edge_vertices[2 * std::size_t(e)];
        const int32_t vb = field.edges.edge_vertices[2 * std::size_t(e) + 1];
        const Vec2 a = pt.p[corner_of(mesh, t, va)], b = pt.p[corner_of(mesh, t, vb)];
        const double th = cross_in_chart(mesh, field, pt, corner_of(mesh, t, va), std::atan2((b - a).y, (b - a).x)), delta = field.edge_delta[std::size_t(e)];
        auto point = [&](double u) { return a + u * (b - a); };
        auto g = [&](double u) {
            const Vec2 x = point(u) - c;
            return reduce_quarter(th + u * delta - std::atan2(x.y, x.x));
        };
        double u0 = 0, g0 = g(0);
        for (int32_t k = 1; k <= kSamples; ++k) {
            const double u1 = double(k) / kSamples, g1 = g(u1);
            if (std::fabs(g0) < best_g) {
                best_g = std::fabs(g0);
                const Vec2 x = point(u0) - c;
                best_dir = std::atan2(x.y, x.x);
            }
            // A root, not the jump of reduce_quarter at +-pi/4.
            if (g0 * g1 <= 0 && std::fabs(g0 - g1) < kPi / 4) {
                double lo = u0, hi = u1, glo = g0;
                for (int32_t it = 0; it < 60; ++it) {
                    const double mid = 0.5 * (lo + hi), gm = g(mid);
                    if ((gm <= 0) == (glo <= 0)) {
                        lo = mid;
                        glo = gm;
                    } else {
                        hi = mid;
                    }
                }
                const Vec2 x = point(0.5 * (lo + hi)) - c;
                return std::atan2(x.y, x.x);
            }
            u0 = u1;
            g0 = g1;
        }
    }
    return best_dir;  // Eq. 22 had no root on any edge: the best sample
}

void separatrix_seeds(const TriMesh& mesh, const CrossField& field, std::pmr::vector<SeparatrixSeed>& out) {
    for (std::size_t i = 0; i < field.singularities.size(); ++i) {
        const Singularity& s = field.singularities[i];
        const int32_t count = s.k + 4;
        if (count <= 0) continue;
        const double alpha = star_direction(mesh, field, s);
        for (int32_t m = 0; m < count; ++m) {
            SeparatrixSeed seed;
            seed.source_kind = 0;
            seed.source_index = int32_t(i);
            seed.at = {s.at.x, s.at.y};
            seed.space_at = s.at;
            seed.triangle = s.triangle;
            seed.direction = alpha + kTwoPi * double(m) / double(count);
            out.push_back(seed);
        }
    }
    for (std::size_t i = 0; i < field.corners.size(); ++i) {
        const FieldCorner& fc = field.corners[i];
        if (fc.n < 2) continue;
        const double th = field.theta[std::size_t(fc.vertex)];
        const double eps = 1e-6;
        double rel[8];
        int32_t found = 0;
        for (int32_t j = 0; j < 4; ++j) {
            double r = std::fmod(th + j * kQuarterTurn - fc.start, kTwoPi);
            if (r < 0) r += kTwoPi;
            if (r > eps && r < fc.angle - eps && found < 8) rel[found++] = r;
        }
        for (int32_t x = 1; x < found; ++x)  // insertion sort of at most 4
            for (int32_t y = x; y > 0 && rel[y] < rel[y - 1]; --y) std::swap(rel[y], rel[y - 1]);
        if (found != fc.n - 1) {
            found = std::min(fc.n - 1, 8);
            for (int32_t j = 1; j <= found; ++j) rel[j - 1] = j * fc.angle / fc.n;
        }
        for (int32_t j = 0; j < found; ++j) {
            SeparatrixSeed seed;
            seed.source_kind = 1;
            seed.source_index = int32_t(i);
            seed.at = pv(mesh, fc.vertex);
            seed.direction = fc.start + rel[j];
            if (field.planar) {
                seed.space_at = Vec3{seed.at.x, seed.at.y, 0};
                seed.triangle = wedge_triangle(mesh, field, fc.vertex, {std::cos(seed.direction), std::sin(seed.direction)});
            } else {
                seed.space_at = mesh.positions[std::size_t(fc.vertex)];
                seed.triangle = chart_wedge_triangle(mesh, field, fc.vertex, seed.direction);
            }
            out.push_back(seed);
        }
    }
}

}  // namespace crossblock
