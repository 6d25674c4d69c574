// Target cross-field properties from the metric (paper §4.1, Fig. 5): a gradient of cross angle per triangle, a direction per vertex.
#include <algorithm>
#include <cmath>

#include "field/angles.hpp"
#include "field/field_steps.hpp"

namespace crossblock {

FieldTargets compute_targets(const TriMesh& mesh, const Metric& metric, std::pmr::memory_resource* memory) {
    FieldTargets t(memory);
    if (metric.uniform()) return t;  // no grading, no anisotropy: nothing to aim for, nothing stored
    const std::size_t nv = mesh.vertices.size(), nt = std::size_t(mesh.triangle_count());
    t.direction.assign(nv, 0.0);
    t.direction_weight.assign(nv, 0.0);
    t.gradient.assign(nt, Vec2{});

    // phi-bar = -ln h-bar (Eq. 2), h-bar from the mean of M's eigenvalues 1/h1^2 and 1/h2^2
    // (§4.1: "the averages of the eigen-values are used").
    std::pmr::vector<double> phi(nv, 0.0, memory);
    for (std::size_t v = 0; v < nv; ++v) {
        MetricValue m = metric.at(mesh.vertices[v]);
        double mean_eigenvalue = 0.5 * (1 / (m.h1 * m.h1) + 1 / (m.h2 * m.h2));
        phi[v] = 0.5 * std::log(mean_eigenvalue);
        double ratio = std::min(m.h1, m.h2) / std::max(m.h1, m.h2);
        t.direction[v] = canonical_cross(m.angle);
        t.direction_weight[v] = 1 - ratio;
        t.has_directions = t.has_directions || ratio < 1;
    }
    for (std::size_t e = 0; e < nt; ++e) {
        const int32_t* tri = &mesh.triangles[3 * e];
        Vec2 p0 = mesh.vertices[std::size_t(tri[0])], p1 = mesh.vertices[std::size_t(tri[1])],
             p2 = mesh.vertices[std::size_t(tri[2])];
        double twice_area = cross(p1 - p0, p2 - p0);
        // grad phi of the linear interpolant: sum phi_i grad L_i, grad L_i = perp(opposite edge) / 2A.
        double f0 = phi[std::size_t(tri[0])], f1 = phi[std::size_t(tri[1])], f2 = phi[std::size_t(tri[2])];
        double gx = (f0 * (p1.y - p2.y) + f1 * (p2.y - p0.y) + f2 * (p0.y - p1.y)) / twice_area;
        double gy = (f0 * (p2.x - p1.x) + f1 * (p0.x - p2.x) + f2 * (p1.x - p0.x)) / twice_area;
        // Eq. 5: grad theta-bar is grad phi-bar turned by -pi/2 about the normal.
        t.gradient[e] = Vec2{gy, -gx};
        t.has_gradients = t.has_gradients || gx != 0 || gy != 0;
    }
    return t;
}

}  // namespace crossblock
