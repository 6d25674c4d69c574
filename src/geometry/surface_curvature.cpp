// Intrinsic angles and Gaussian curvature of a surface as angle defects (design §9, §5): at an
// interior vertex 2 pi - sum of angles, on a loop the turning pi - sum of angles; Gauss-Bonnet,
// their sum = 2 pi chi, holds to rounding and is measured.
#include <cmath>

#include "core/constants.hpp"
#include "geometry/surface_steps.hpp"
#include "geometry/vec3_math.hpp"

namespace crossblock {

void measure_curvature(Surface& s, int32_t edge_count, Vector<double>& corner_angles) {
    const int32_t nt = s.triangle_count();
    const std::size_t nv = s.points.size();
    corner_angles.assign(s.triangles.size(), 0);
    Vector<double>& sum = s.angle_defect;  // holds the angle sums until the end
    sum.assign(nv, 0);
    double area = 0;
    for (int32_t t = 0; t < nt; ++t) {
        const int32_t* v = &s.triangles[std::size_t(3 * t)];
        for (int k = 0; k < 3; ++k) {
            const Vec3& p = s.points[std::size_t(v[k])];
            Vec3 a = space::sub(s.points[std::size_t(v[(k + 1) % 3])], p);
            Vec3 b = space::sub(s.points[std::size_t(v[(k + 2) % 3])], p);
            double angle = space::angle_between(a, b);
            corner_angles[std::size_t(3 * t + k)] = angle;
            sum[std::size_t(v[k])] += angle;
            if (k == 0) area += 0.5 * space::length(a) * space::length(b) * std::sin(angle);
        }
    }
    s.area = area;
    double curvature = 0, turning = 0;
    for (std::size_t v = 0; v < nv; ++v) {
        bool boundary = s.vertex_flags[v] & kSurfaceBoundary;
        sum[v] = (boundary ? kPi : 2 * kPi) - sum[v];
        (boundary ? turning : curvature) += sum[v];
    }
    s.total_gaussian_curvature = curvature;
    s.total_boundary_turning = turning;
    s.euler_characteristic = int32_t(nv) - edge_count + nt;
    s.gauss_bonnet_error = std::fabs(curvature + turning - 2 * kPi * s.euler_characteristic);
}

}  // namespace crossblock
