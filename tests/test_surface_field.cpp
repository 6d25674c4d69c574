// The cross-field on curved triangulated surfaces (issue 18, design §9): the singularities the
// curvature and the corners force (Poincare-Hopf with k = valence - 4), the transport's
// consistency with the angle defect, on analytic families at two resolutions, moved and scaled.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <memory_resource>
#include <string>
#include <vector>

#include "core/constants.hpp"
#include "crossblock.h"
#include "core/failure.hpp"
#include "field/cross_field.hpp"
#include "geometry/metric.hpp"
#include "geometry/surface.hpp"
#include "mesh/surface_trimesh.hpp"
#include "surface_capi_run.hpp"
#include "surface_runs.hpp"
#include "surface_soups.hpp"

using namespace crossblock;
using cbtest::Motion;
using cbtest::SurfaceField;

namespace {

struct Family {
    std::string name;
    std::function<analytic::Surface(int)> make;  // at a resolution n
    int negative;                                // k = -1 singularities the surface forces
    int cut_chi = -100;  // chi of the surface cut open along its features; -100: the surface's
};

std::vector<Family> families() {
    using analytic::kPi;
    return {
        {"sphere_octant", [](int n) { return analytic::sphere_octant(n); }, 1},
        {"spherical_triangle_120", [](int n) {
             return analytic::spherical_triangle("spherical_triangle_120", {1, 0, 0}, {-0.5, std::sqrt(3.0) / 2, 0},
                                                 {0, 0, 1}, n);
         }, 1},
        {"hemisphere", [](int n) { return analytic::hemisphere(n / 2); }, 4},
        {"lune_90", [](int n) { return analytic::lune(kPi / 2, 2 * n, n); }, 2},
        {"quarter_cylinder", [](int n) { return analytic::quarter_cylinder(2, n, n); }, 0},
        {"half_cylinder", [](int n) { return analytic::half_cylinder(2, 2 * n, n); }, 0},
        {"saddle", [](int n) { return analytic::saddle(n); }, 0},
        {"torus_outside", [](int n) {
             return analytic::torus_patch("torus_outside", -kPi / 3, kPi / 3, 2, 0.75, n, n);
         }, 0},
        {"torus_inside", [](int n) {
             return analytic::torus_patch("torus_inside", 2 * kPi / 3, 4 * kPi / 3, 2, 0.75, n, n);
         }, 0},
        {"open_tube", [](int n) { return analytic::open_tube(2, 2 * n, n / 2); }, 0},
        // Features: cut open, six flat squares with four right corners each.
        {"cube", [](int n) { return analytic::cube(n / 2); }, 0, 6},
    };
}

// (-pi, pi]
double wrap(double a) {
    a = std::remainder(a, 2 * kPi);
    return a <= -kPi ? a + 2 * kPi : a;
}

}  // namespace

TEST_CASE("surface field: the singularities curvature and corners force, at two resolutions, moved and scaled") {
    for (const Family& family : families())
        for (int n : {8, 14})
            for (const Motion& motion : cbtest::motions()) {
                CAPTURE(family.name);
                CAPTURE(n);
                CAPTURE(motion.scale);
                const analytic::Surface s = family.make(n);
                SurfaceField run(s, motion);
                const CrossField& f = run.field;
                CHECK_FALSE(f.planar);
                CHECK(f.poincare_hopf_ok);
                CHECK(f.euler_characteristic == (family.cut_chi == -100 ? s.euler_characteristic : family.cut_chi));
                // The table: only 3-valent points, as many as the surface forces.
                CHECK(f.singularity_count(-1) == family.negative);
                CHECK(int32_t(f.singularities.size()) == family.negative);
                // Corners as the surface has them (n_c from the intrinsic angles).
                int32_t corners = 0;
                for (const FieldCorner& c : f.corners) corners += c.n != 2;
                CHECK(corners == int32_t(s.corner_angles.size()));
                for (double theta : f.theta) CHECK(std::isfinite(theta));
                // Singular points lie on the surface: near the unit sphere (centroids of coarse triangles sit inside).
                if (family.name == "sphere_octant" || family.name == "hemisphere") {
                    const Vec3 centre = motion.apply({0, 0, 0});
                    for (const Singularity& p : f.singularities) {
                        const double r = std::hypot(p.at.x - centre.x, p.at.y - centre.y, p.at.z - centre.z) / motion.scale;
                        CHECK(r == doctest::Approx(1).epsilon(0.2));  // a centroid: inside the chord
                    }
                }
            }
}

TEST_CASE("surface field: the sphere octant's singular point is at its centre") {
    for (int n : {10, 16})
        for (const Motion& motion : cbtest::motions()) {
            SurfaceField run(analytic::sphere_octant(n), motion);
            REQUIRE(run.field.singularities.size() == 1);
            const double c = 1 / std::sqrt(3.0);
            const Vec3 centre = motion.apply({c, c, c});
            const Vec3 at = run.field.singularities[0].at;
            CHECK(std::hypot(at.x - centre.x, at.y - centre.y, at.z - centre.z) / motion.scale < 0.25);
        }
}

TEST_CASE("surface field: transport round each triangle is its share of the angle defect") {
    for (const Family& family : families())
        for (const Motion& motion : cbtest::motions()) {
            CAPTURE(family.name);
            const analytic::Surface s = family.make(8);
            SurfaceField run(s, motion);
            const CrossField& f = run.field;
            const MeshEdges& e = f.edges;
            double total = 0;
            for (int32_t t = 0; t < run.mesh.triangle_count(); ++t) {
                // Counter-clockwise round t: each edge's rotation, signed by its direction in t.
                // A feature edge's rotation is never read (both its ends are fixed) and jumps
                // where a feature vertex's ring closes: leave out triangles on features.
                double holonomy = 0;
                bool on_feature = false;
                for (int32_t i = 0; i < 3; ++i) {
                    const int32_t k = e.triangle_edges[std::size_t(3 * t + i)];
                    holonomy += (e.edge_triangles[std::size_t(2 * k)] == t ? 1 : -1) * f.edge_rotation[std::size_t(k)];
                    on_feature = on_feature || tag_is_feature(e.edge_tags[std::size_t(k)]);
                }
                if (!on_feature) CHECK(std::fabs(wrap(holonomy - f.angle_defect[std::size_t(t)])) < 1e-9);
                total += f.angle_defect[std::size_t(t)];
            }
            // All the curvature of the vertices off loops and features, once; the others' is
            // their corners' (Gauss-Bonnet on the cut surface).
            const Surface& surface = *run.domain.surface;
            double inside = 0;
            for (int32_t v = 0; v < surface.vertex_count(); ++v)
                if (!(surface.vertex_flags[std::size_t(v)] & (kSurfaceBoundary | kSurfaceFeature)))
                    inside += surface.angle_defect[std::size_t(v)];
            CHECK(total == doctest::Approx(inside).epsilon(1e-9).scale(1));
            // Frames are orthonormal with n the outward side.
            for (const TangentFrame& fr : f.frames) {
                CHECK(std::fabs(fr.u.x * fr.n.x + fr.u.y * fr.n.y + fr.u.z * fr.n.z) < 1e-9);
                CHECK(std::hypot(fr.v.x, fr.v.y, fr.v.z) == doctest::Approx(1));
            }
        }
}

TEST_CASE("surface field: a flat surface in space gives the planar answer: no curvature, no singularity") {
    // The quarter cylinder is developable: every interior vertex's angles make 2 pi.
    for (const Motion& motion : cbtest::motions()) {
        SurfaceField run(analytic::quarter_cylinder(2, 12, 12), motion);
        for (double k : run.field.angle_defect) CHECK(std::fabs(k) < 1e-9);
        CHECK(run.field.singularities.empty());
        CHECK(run.field.cancelled_pairs == 0);
    }
}

TEST_CASE("surface field: a closed surface without features is refused as not implemented") {
    for (const analytic::Surface& s : {analytic::sphere(), analytic::torus()}) {
        Status status = Status::ok;
        try {
            SurfaceField run(s, Motion{});
        } catch (const Failure& failure) {
            status = failure.status();
        }
        CHECK(status == Status::not_implemented);
    }
}

TEST_CASE("surface field: through the C API to the field stage, singular points in space; the mesh stage refused") {
    cbtest::SurfaceCapiRun run(analytic::hemisphere(6), CB_STAGE_FIELD);
    cb_result* r = run.result;
    const char* json = nullptr;
    REQUIRE(cb_result_report(r, &json, nullptr) == CB_OK);
    const std::string report(json);
    CHECK(report.find("\"poincare_hopf_ok\": true") != std::string::npos);
    CHECK(report.find("\"negative\": 4, \"positive\": 0") != std::string::npos);
    // Four points of the upper hemisphere: z > 0 in each.
    std::size_t at = report.find("\"singularities\"");
    REQUIRE(at != std::string::npos);
    int points = 0;
    while ((at = report.find("\"z\": ", at)) != std::string::npos && points < 4) {
        at += 5;
        CHECK(std::atof(report.c_str() + at) > 0);
        ++points;
    }
    CHECK(points == 4);
    const char* vtk = nullptr;
    CHECK(cb_result_vtk(r, &vtk, nullptr) == CB_OK);
    run.check_mesh_refused();
}
