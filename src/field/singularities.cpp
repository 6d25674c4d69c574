// Step 5 of Alg. 1: Delta theta per edge, the index of each triangle by Eq. 19, +1/-1 pairs cancelled by Eq. 20, and the Poincare-Hopf check (paper §4.8, design §5).
#include <cmath>
#include <cstdio>

#include "core/failure.hpp"
#include "field/angles.hpp"
#include "field/field_steps.hpp"

namespace crossblock {

namespace {

// +1 where edge `edge` runs along triangle t's counter-clockwise boundary (first -> second
// vertex), -1 where it runs against it.
double orientation_in(const MeshEdges& e, int32_t edge, int32_t t) {
    return e.edge_triangles[std::size_t(2 * edge)] == t ? 1.0 : -1.0;
}

// On a surface, Delta theta along cut edge i of triangle t (from corner i + 1 to i + 2,
// counter-clockwise in t): the change of the cross's misfit to the edge, each end's misfit
// taken in t's corner there. A cut's two sides are two edges of the cut surface, and at a
// feature vertex the chart's directions of the edge where the ring closes differ between them.
double cut_delta_in(const TriMesh& m, const CrossField& f, int32_t t, int32_t i) {
    const std::size_t a = std::size_t(3 * t + (i + 1) % 3), b = std::size_t(3 * t + (i + 2) % 3);
    const double at_a = f.corner_direction[a];                      // a -> b is a's first edge
    const double at_b = f.corner_direction[b] + f.corner_angle[b];  // b -> a is b's last edge
    return reduce_quarter(f.theta[std::size_t(m.triangles[b])] - at_b) -
           reduce_quarter(f.theta[std::size_t(m.triangles[a])] - at_a);
}

// Eq. 19: k = -(2/pi) (sum of Delta theta round the triangle + its angle defect).
int32_t triangle_index(const TriMesh& m, const CrossField& f, int32_t t) {
    double turn = f.angle_defect[std::size_t(t)];
    for (int32_t i = 0; i < 3; ++i) {
        int32_t edge = f.edges.triangle_edges[std::size_t(3 * t + i)];
        if (!f.planar && edge_is_cut(f.edges.edge_tags[std::size_t(edge)]))
            turn += cut_delta_in(m, f, t, i);
        else
            turn += orientation_in(f.edges, edge, t) * f.edge_delta[std::size_t(edge)];
    }
    return int32_t(std::lround(-turn / (kPi / 2)));
}

}  // namespace

void find_singularities(const TriMesh& m, const FieldOptions& options, CrossField& f) {
    const MeshEdges& e = f.edges;
    const int32_t ne = e.edge_count(), nt = m.triangle_count();
    f.edge_delta.resize(std::size_t(ne));
    for (int32_t k = 0; k < ne; ++k) {
        const int32_t a = e.edge_vertices[std::size_t(2 * k)], b = e.edge_vertices[std::size_t(2 * k + 1)];
        if (edge_is_cut(e.edge_tags[std::size_t(k)])) {
            // Along a loop or feature the cross turns with the edge: from its misfit to the
            // edge at one end to its misfit at the other. Reducing the plain difference instead
            // would be ambiguous where the two misfits are pi/4 apart (two corners of exactly
            // 225 degrees on one edge), and the fans' n_c are read from the same misfits.
            f.edge_delta[std::size_t(k)] = boundary_misfit(m, f, b, k) - boundary_misfit(m, f, a, k);
        } else {
            f.edge_delta[std::size_t(k)] =
                reduce_quarter(f.theta[std::size_t(b)] - (f.theta[std::size_t(a)] + f.edge_rotation[std::size_t(k)]));
        }
    }
    f.triangle_k.resize(std::size_t(nt));
    for (int32_t t = 0; t < nt; ++t) {
        int32_t k = triangle_index(m, f, t);
        if (k < -128 || k > 127) throw Failure(Status::internal, {}, "field: a triangle index out of range");
        f.triangle_k[std::size_t(t)] = int8_t(k);
    }

    // Eq. 20: a +1 next to a -1 across an edge that is not cut is one rotation of a quarter
    // turn read the other way round; reading it so removes both.
    f.cancelled_pairs = 0;
    if (options.cancel_pairs) {
        for (int32_t t = 0; t < nt; ++t) {
            for (int32_t i = 0; i < 3 && f.triangle_k[std::size_t(t)] != 0; ++i) {
                const int32_t u = m.neighbours[std::size_t(3 * t + i)];
                const int32_t edge = e.triangle_edges[std::size_t(3 * t + i)];
                if (u < 0 || edge_is_cut(e.edge_tags[std::size_t(edge)])) continue;
                if (f.triangle_k[std::size_t(u)] != -f.triangle_k[std::size_t(t)]) continue;
                const double old_delta = f.edge_delta[std::size_t(edge)];
                f.edge_delta[std::size_t(edge)] = old_delta - std::copysign(kPi / 2, old_delta);
                if (triangle_index(m, f, t) == 0 && triangle_index(m, f, u) == 0) {
                    f.triangle_k[std::size_t(t)] = 0;
                    f.triangle_k[std::size_t(u)] = 0;
                    ++f.cancelled_pairs;
                } else {
                    f.edge_delta[std::size_t(edge)] = old_delta;
                }
            }
        }
    }

    f.singularities.clear();
    int64_t index_sum = 0;
    for (int32_t t = 0; t < nt; ++t) {
        const int32_t k = f.triangle_k[std::size_t(t)];
        if (k == 0) continue;
        index_sum += k;
        const int32_t* tri = &m.triangles[std::size_t(3 * t)];
        if (m.is_surface()) {
            const Vec3 &a = m.positions[std::size_t(tri[0])], &b = m.positions[std::size_t(tri[1])],
                       &d = m.positions[std::size_t(tri[2])];
            f.singularities.push_back(
                Singularity{t, k, Vec3{(a.x + b.x + d.x) / 3, (a.y + b.y + d.y) / 3, (a.z + b.z + d.z) / 3}});
            continue;
        }
        Vec2 c = (1.0 / 3) * (m.vertices[std::size_t(tri[0])] + m.vertices[std::size_t(tri[1])] + m.vertices[std::size_t(tri[2])]);
        f.singularities.push_back(Singularity{t, k, Vec3{c.x, c.y, 0}});
    }

    // Design §5: -sum k + sum over fans (2 - n_c) = 4 chi. Fans not listed in corners have n_c = 2.
    int64_t corner_sum = 0;
    for (const FieldCorner& c : f.corners) corner_sum += 2 - c.n;
    f.poincare_hopf_ok = -index_sum + corner_sum == 4 * int64_t(f.euler_characteristic);
    if (!f.poincare_hopf_ok) {
        char message[200];
        std::snprintf(message, sizeof message,
                      "field: Poincare-Hopf fails: -sum k (%lld) + sum (2 - n_c) (%lld) != 4 chi (%d)",
                      static_cast<long long>(-index_sum), static_cast<long long>(corner_sum),
                      4 * f.euler_characteristic);
        throw Failure(Status::internal, {}, message);
    }
}

}  // namespace crossblock
