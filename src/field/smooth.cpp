// Step 4 of Alg. 1: Gauss-Seidel minimisation of Eq. 18 node by node, by golden-section search, over an active set (paper §4.7, Alg. 3).
#include <cmath>

#include "field/angles.hpp"
#include "field/field_steps.hpp"
#include "field/golden_section.hpp"
#include "geometry/vec3_math.hpp"
#include "mesh/quality.hpp"

namespace crossblock {

namespace {

// A triangle's area in space (a surface mesh).
double surface_triangle_area(const TriMesh& m, int32_t t) {
    const Vec3& a = m.positions[std::size_t(m.triangles[std::size_t(3 * t)])];
    const Vec3& b = m.positions[std::size_t(m.triangles[std::size_t(3 * t + 1)])];
    const Vec3& c = m.positions[std::size_t(m.triangles[std::size_t(3 * t + 2)])];
    return 0.5 * space::length(space::cross(space::sub(b, a), space::sub(c, a)));
}

// Eq. 18 at one node: sum_j w_j xi(theta, theta_j) = (W - A cos 4 theta - B sin 4 theta) / 2
// once the neighbours' terms are gathered into W, A and B; written as (W - R cos(4 theta - p)) / 2
// each evaluation costs one cosine. Terms of the metric (§4.7's suggestion) would be added here.
struct LocalEnergy {
    double total_weight = 0, amplitude = 0, phase = 0;
    LocalEnergy(double w, double a, double b) : total_weight(w), amplitude(std::hypot(a, b)), phase(std::atan2(b, a)) {}
    double operator()(double theta) const { return 0.5 * (total_weight - amplitude * std::cos(4 * theta - phase)); }
};

constexpr int kScanSamples = 4;      // see minimise_periodic
constexpr double kAngleTolerance = 1e-5;  // radians (6e-4 degrees): far below what Eq. 19 or Alg. 3 notice

}  // namespace

void smooth_crosses(const TriMesh& m, const FieldOptions& options, CrossField& f,
                    std::pmr::memory_resource* memory) {
    f.smooth_iterations_run = 0;
    f.smooth_updates = 0;
    if (options.smooth_iterations <= 0) return;
    const MeshEdges& e = f.edges;
    const std::size_t nv = m.vertices.size();
    const int32_t ne = e.edge_count();

    // w_ij of Eq. 18: the area of the triangles sharing edge ij.
    std::pmr::vector<double> weight(std::size_t(ne), 0.0, memory);
    for (int32_t k = 0; k < ne; ++k)
        for (int32_t side = 0; side < 2; ++side) {
            int32_t t = e.edge_triangles[std::size_t(2 * k + side)];
            if (t >= 0) weight[std::size_t(k)] += f.planar ? triangle_area(m, t) : surface_triangle_area(m, t);
        }
    // Edges round each vertex.
    std::pmr::vector<int32_t> start(nv + 1, 0, memory);
    for (int32_t v : e.edge_vertices) ++start[std::size_t(v) + 1];
    for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
    std::pmr::vector<int32_t> vertex_edges(std::size_t{0} + std::size_t(start[nv]), 0, memory);
    {
        std::pmr::vector<int32_t> fill(start.begin(), start.end() - 1, memory);
        for (int32_t k = 0; k < ne; ++k)
            for (int32_t j = 0; j < 2; ++j)
                vertex_edges[std::size_t(fill[std::size_t(e.edge_vertices[std::size_t(2 * k + j)])]++)] = k;
    }

    // cos 4 theta and sin 4 theta of every cross, kept up to date: gathering a node's
    // neighbours then costs no trigonometry (in the plane, where frames do not rotate).
    std::pmr::vector<double> cos4(nv, 0.0, memory), sin4(nv, 0.0, memory);
    for (std::size_t v = 0; v < nv; ++v) {
        cos4[v] = std::cos(4 * f.theta[v]);
        sin4[v] = std::sin(4 * f.theta[v]);
    }

    // On a surface, cos 4 rho and sin 4 rho of every edge's transport: a neighbour's cross
    // carried over is then the cached one turned by a product, no trigonometry either.
    std::pmr::vector<double> cos4_rotation(memory), sin4_rotation(memory);
    if (!f.planar) {
        cos4_rotation.resize(std::size_t(ne));
        sin4_rotation.resize(std::size_t(ne));
        for (std::size_t k = 0; k < std::size_t(ne); ++k) {
            cos4_rotation[k] = std::cos(4 * f.edge_rotation[k]);
            sin4_rotation[k] = std::sin(4 * f.edge_rotation[k]);
        }
    }

    std::pmr::vector<uint8_t> active(nv, 0, memory), next(nv, 0, memory);
    bool any_active = false;
    for (std::size_t v = 0; v < nv; ++v) {
        active[v] = !f.fixed[v] && start[v + 1] > start[v];
        any_active = any_active || active[v];
    }
    for (int32_t iteration = 0; iteration < options.smooth_iterations && any_active; ++iteration) {
        std::fill(next.begin(), next.end(), uint8_t(0));
        any_active = false;
        for (std::size_t v = 0; v < nv; ++v) {
            if (!active[v]) continue;
            double total_weight = 0, a_sum = 0, b_sum = 0;
            for (int32_t s = start[v]; s < start[v + 1]; ++s) {
                const int32_t k = vertex_edges[std::size_t(s)];
                const int32_t a = e.edge_vertices[std::size_t(2 * k)];
                const int32_t u = a == int32_t(v) ? e.edge_vertices[std::size_t(2 * k + 1)] : a;
                const double w = weight[std::size_t(k)];
                total_weight += w;
                const double rotation = frame_rotation(f, k, u);
                if (rotation == 0) {
                    a_sum += w * cos4[std::size_t(u)];
                    b_sum += w * sin4[std::size_t(u)];
                } else {
                    // cos, sin of 4 (theta_u + rho), rho = +-edge_rotation (from u's side).
                    const double c = cos4_rotation[std::size_t(k)];
                    const double sn = a == u ? sin4_rotation[std::size_t(k)] : -sin4_rotation[std::size_t(k)];
                    a_sum += w * (cos4[std::size_t(u)] * c - sin4[std::size_t(u)] * sn);
                    b_sum += w * (sin4[std::size_t(u)] * c + cos4[std::size_t(u)] * sn);
                }
            }
            const LocalEnergy energy(total_weight, a_sum, b_sum);
            const double old_theta = f.theta[v];
            const double theta = minimise_periodic(energy, old_theta, kQuarterTurn, kScanSamples, kAngleTolerance);
            f.theta[v] = canonical_cross(theta);
            cos4[v] = std::cos(4 * f.theta[v]);
            sin4[v] = std::sin(4 * f.theta[v]);
            ++f.smooth_updates;
            if (misalignment(theta, old_theta) > options.smooth_threshold) {
                // Alg. 3: the node and its neighbours are looked at again.
                next[v] = 1;
                for (int32_t s = start[v]; s < start[v + 1]; ++s) {
                    const int32_t k = vertex_edges[std::size_t(s)];
                    const int32_t a = e.edge_vertices[std::size_t(2 * k)];
                    const int32_t u = a == int32_t(v) ? e.edge_vertices[std::size_t(2 * k + 1)] : a;
                    if (!f.fixed[std::size_t(u)]) next[std::size_t(u)] = 1;
                }
                any_active = true;
            }
        }
        active.swap(next);
        ++f.smooth_iterations_run;
    }
}

}  // namespace crossblock
