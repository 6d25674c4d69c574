// Triangulated analytic surfaces with known topology, corners and curvature (issue 17): the
// test families of tests/test_surface.cpp and what make_surfaces.cpp writes as OBJ and OFF.
//
// Standard library only. A surface is indexed points and counter-clockwise triangles (seen from
// the side the outward normal points to), with what the exact surface has: its Euler
// characteristic, boundary loops, corner angles and total Gaussian curvature, for the tests to
// compare with what the library measures on the triangles.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace analytic {

constexpr double kPi = 3.14159265358979323846;

using Point = std::array<double, 3>;
using Triangle = std::array<int, 3>;

struct Surface {
    std::string name;
    std::vector<Point> points;
    std::vector<Triangle> triangles;
    // The smooth surface's figures.
    int euler_characteristic = 1;
    int loops = 1;
    std::vector<double> corner_angles;  // radians, the corners where n_c != 2
    double total_curvature = 0;         // integral of K over the surface
    bool curvature_known = true;        // false where the integral has no closed form here
};

// --- building blocks ---------------------------------------------------------------------------

// A grid over [0, 1] x [0, 1], nu x nv cells, each split in two along alternating diagonals;
// u_periodic joins u = 1 to u = 0, v_reversed_seam does so turning v over (a Moebius strip).
inline void add_grid(Surface& s, int nu, int nv, const std::function<Point(double, double)>& at,
                     bool u_periodic = false, bool v_reversed_seam = false) {
    const int columns = u_periodic ? nu : nu + 1;
    const int first = int(s.points.size());
    for (int i = 0; i < columns; ++i)
        for (int j = 0; j <= nv; ++j) s.points.push_back(at(double(i) / nu, double(j) / nv));
    auto id = [&](int i, int j) {
        if (u_periodic && i == nu) return first + (v_reversed_seam ? nv - j : j);
        return first + i * (nv + 1) + j;
    };
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
            if ((i + j) % 2 == 0) {
                s.triangles.push_back({a, b, c});
                s.triangles.push_back({a, c, d});
            } else {
                s.triangles.push_back({a, b, d});
                s.triangles.push_back({b, c, d});
            }
        }
}

// A grid over theta in [0, pi] (rows) and phi in [phi0, phi1] whose first and last rows are one
// point each, a pole: lunes, ellipsoid quarters, closed surfaces of revolution.
inline void add_pole_grid(Surface& s, int n_theta, int n_phi, double phi0, double phi1,
                          const std::function<Point(double, double)>& at, bool phi_periodic = false) {
    const int columns = phi_periodic ? n_phi : n_phi + 1;
    const int north = int(s.points.size());
    s.points.push_back(at(0, phi0));
    const int rows = int(s.points.size());
    for (int i = 1; i < n_theta; ++i)
        for (int j = 0; j < columns; ++j)
            s.points.push_back(at(kPi * i / n_theta, phi0 + (phi1 - phi0) * j / n_phi));
    const int south = int(s.points.size());
    s.points.push_back(at(kPi, phi0));
    auto id = [&](int i, int j) { return rows + (i - 1) * columns + (phi_periodic ? j % n_phi : j); };
    for (int j = 0; j < n_phi; ++j) {
        s.triangles.push_back({north, id(1, j), id(1, j + 1)});
        s.triangles.push_back({south, id(n_theta - 1, j + 1), id(n_theta - 1, j)});
        for (int i = 1; i + 1 < n_theta; ++i) {
            s.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            s.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    }
}

// The flat triangle abc cut into n^2 triangles, each point pushed onto the unit sphere; points
// with equal weights of the same corners are the same point (corners named by index into
// `corners`, weights summed in index order, so a shared edge gives equal doubles).
inline void add_spherical_triangle(Surface& s, std::map<Point, int>& known, const std::vector<Point>& corners,
                                   int a, int b, int c, int n) {
    const int k[3] = {a, b, c};
    int order[3] = {0, 1, 2};  // a, b, c by corner index
    for (int x = 0; x < 3; ++x)
        for (int y = x + 1; y < 3; ++y)
            if (k[order[y]] < k[order[x]]) std::swap(order[x], order[y]);
    auto point = [&](int wa, int wb) {  // weights wa of a, wb of b, the rest of c
        const double w[3] = {double(wa), double(wb), double(n - wa - wb)};
        Point p{0, 0, 0};
        for (int m : order)
            for (int d = 0; d < 3; ++d) p[std::size_t(d)] += w[m] * corners[std::size_t(k[m])][std::size_t(d)];
        double l = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        Point q{p[0] / l, p[1] / l, p[2] / l};
        auto it = known.find(q);
        if (it != known.end()) return it->second;
        known.emplace(q, int(s.points.size()));
        s.points.push_back(q);
        return int(s.points.size()) - 1;
    };
    // Upward triangles (like abc) and, between them, downward ones.
    for (int wa = 0; wa < n; ++wa)
        for (int wb = 0; wa + wb < n; ++wb) {
            int p = point(wa + 1, wb), q = point(wa, wb + 1), r = point(wa, wb);
            s.triangles.push_back({p, q, r});
            if (wa + wb + 2 <= n) s.triangles.push_back({point(wa + 1, wb + 1), q, p});
        }
}

// The area of the spherical triangle with unit corners a, b, c (Van Oosterom and Strackee).
inline double spherical_excess(const Point& a, const Point& b, const Point& c) {
    auto dot = [](const Point& p, const Point& q) { return p[0] * q[0] + p[1] * q[1] + p[2] * q[2]; };
    double triple = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                    a[2] * (b[0] * c[1] - b[1] * c[0]);
    return 2 * std::atan2(std::fabs(triple), 1 + dot(a, b) + dot(b, c) + dot(c, a));
}

// The angle at a of the spherical triangle abc (between the great circles to b and to c).
inline double spherical_angle(const Point& a, const Point& b, const Point& c) {
    auto tangent = [&](const Point& p) {  // p's direction seen from a, in a's tangent plane
        double d = a[0] * p[0] + a[1] * p[1] + a[2] * p[2];
        return Point{p[0] - d * a[0], p[1] - d * a[1], p[2] - d * a[2]};
    };
    Point u = tangent(b), w = tangent(c);
    double cx = u[1] * w[2] - u[2] * w[1], cy = u[2] * w[0] - u[0] * w[2], cz = u[0] * w[1] - u[1] * w[0];
    return std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), u[0] * w[0] + u[1] * w[1] + u[2] * w[2]);
}

// --- the families ------------------------------------------------------------------------------

inline const std::vector<Point>& octahedron() {
    static const std::vector<Point> v = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
    return v;
}

// A spherical triangle with unit corners a, b, c (counter-clockwise seen from outside), n cuts a side.
inline Surface spherical_triangle(const std::string& name, const Point& a, const Point& b, const Point& c, int n) {
    Surface s;
    s.name = name;
    std::map<Point, int> known;
    add_spherical_triangle(s, known, {a, b, c}, 0, 1, 2, n);
    s.total_curvature = spherical_excess(a, b, c);
    for (double angle : {spherical_angle(a, b, c), spherical_angle(b, c, a), spherical_angle(c, a, b)})
        if (std::lround(angle / (kPi / 2)) != 2) s.corner_angles.push_back(angle);
    return s;
}

inline Surface sphere_octant(int n = 12) {
    return spherical_triangle("sphere_octant", {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, n);
}

// The upper half of the unit sphere: the equator is one loop with no corner.
inline Surface hemisphere(int n = 10) {
    Surface s;
    s.name = "hemisphere";
    std::map<Point, int> known;
    const int faces[4][3] = {{0, 1, 2}, {1, 3, 2}, {3, 4, 2}, {4, 0, 2}};
    for (const auto& f : faces) add_spherical_triangle(s, known, octahedron(), f[0], f[1], f[2], n);
    s.total_curvature = 2 * kPi;
    return s;
}

// The whole unit sphere: closed, chi = 2, no loop.
inline Surface sphere(int n = 8) {
    Surface s;
    s.name = "sphere";
    std::map<Point, int> known;
    const int faces[8][3] = {{0, 1, 2}, {1, 3, 2}, {3, 4, 2}, {4, 0, 2},
                             {1, 0, 5}, {3, 1, 5}, {4, 3, 5}, {0, 4, 5}};
    for (const auto& f : faces) add_spherical_triangle(s, known, octahedron(), f[0], f[1], f[2], n);
    s.euler_characteristic = 2;
    s.loops = 0;
    s.total_curvature = 4 * kPi;
    return s;
}

// The part of the unit sphere between the meridians phi = 0 and phi = alpha: corners of angle
// alpha at both poles.
inline Surface lune(double alpha = kPi / 3, int n_theta = 16, int n_phi = 6) {
    Surface s;
    s.name = "lune";
    add_pole_grid(s, n_theta, n_phi, 0, alpha, [](double theta, double phi) {
        return Point{std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
    });
    s.total_curvature = 2 * alpha;
    s.corner_angles = {alpha, alpha};
    return s;
}

// x^2 + y^2 = 1, x, y >= 0, 0 <= z <= h: flat, four right corners.
inline Surface quarter_cylinder(double h = 2, int nu = 10, int nv = 10) {
    Surface s;
    s.name = "quarter_cylinder";
    add_grid(s, nu, nv, [h](double u, double v) {
        double a = u * kPi / 2;
        return Point{std::cos(a), std::sin(a), h * v};
    });
    s.total_curvature = 0;
    s.corner_angles = {kPi / 2, kPi / 2, kPi / 2, kPi / 2};
    return s;
}

// x^2 + y^2 = 1 from polar angle 0 to pi, 0 <= z <= h: flat, four right corners (issue 18).
inline Surface half_cylinder(double h = 2, int nu = 16, int nv = 8) {
    Surface s;
    s.name = "half_cylinder";
    add_grid(s, nu, nv, [h](double u, double v) {
        double a = u * kPi;
        return Point{std::cos(a), std::sin(a), h * v};
    });
    s.total_curvature = 0;
    s.corner_angles = {kPi / 2, kPi / 2, kPi / 2, kPi / 2};
    return s;
}

// A patch u in [0, pi/2], v in [v0, v1] of the torus with radii R (of the centre circle) and r
// (of the tube): K = cos v / (r (R + r cos v)), positive outside, negative inside; its integral
// is (u1 - u0) (sin v1 - sin v0). The parameter lines are curvature lines: four right corners.
inline Surface torus_patch(const std::string& name, double v0, double v1, double R = 2, double r = 0.75,
                           int nu = 12, int nv = 10) {
    Surface s;
    s.name = name;
    add_grid(s, nu, nv, [=](double u, double v) {
        double a = u * kPi / 2, b = v0 + (v1 - v0) * v;
        return Point{(R + r * std::cos(b)) * std::cos(a), (R + r * std::cos(b)) * std::sin(a), r * std::sin(b)};
    });
    s.total_curvature = kPi / 2 * (std::sin(v1) - std::sin(v0));
    s.corner_angles = {kPi / 2, kPi / 2, kPi / 2, kPi / 2};
    return s;
}

inline Surface torus_outside() { return torus_patch("torus_outside", -kPi / 3, kPi / 3); }
inline Surface torus_inside() { return torus_patch("torus_inside", 2 * kPi / 3, 4 * kPi / 3); }

// The whole torus: closed, chi = 0, total curvature 0.
inline Surface torus(double R = 2, double r = 0.75, int nu = 24, int nv = 12) {
    Surface s;
    s.name = "torus";
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            double a = 2 * kPi * i / nu, b = 2 * kPi * j / nv;
            s.points.push_back({(R + r * std::cos(b)) * std::cos(a), (R + r * std::cos(b)) * std::sin(a), r * std::sin(b)});
        }
    auto id = [&](int i, int j) { return (i % nu) * nv + (j % nv); };
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            s.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            s.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    s.euler_characteristic = 0;
    s.loops = 0;
    s.total_curvature = 0;
    return s;
}

// z = x y over [-1, 1]^2: negative curvature; at each corner the boundary lines meet at 60
// degrees, so all four have n_c = 1.
inline Surface saddle(int n = 12) {
    Surface s;
    s.name = "saddle";
    add_grid(s, n, n, [](double u, double v) {
        double x = 2 * u - 1, y = 2 * v - 1;
        return Point{x, y, x * y};
    });
    s.curvature_known = false;
    s.corner_angles = {kPi / 3, kPi / 3, kPi / 3, kPi / 3};
    return s;
}

// x^2 + y^2 = 1, 0 <= z <= h, all the way round: an annulus, chi = 0, two loops.
inline Surface open_tube(double h = 2, int nu = 16, int nv = 6) {
    Surface s;
    s.name = "open_tube";
    add_grid(s, nu, nv, [h](double u, double v) {
        double a = 2 * kPi * u;
        return Point{std::cos(a), std::sin(a), h * v};
    }, true);
    s.euler_characteristic = 0;
    s.loops = 2;
    s.total_curvature = 0;
    return s;
}

// The radius of a wine bottle at height z in [0, 3]: body, shoulder, neck.
inline double bottle_radius(double z) {
    if (z < 1.6) return 1;
    if (z > 2.3) return 0.35;
    double t = (z - 1.6) / 0.7;
    return 0.35 + 0.65 * 0.5 * (1 + std::cos(kPi * t));
}

// A quarter of a wine bottle, a surface of revolution (paper Fig. 15), open at the bottom and at
// the neck: four right corners (meridians and parallels are curvature lines); its curvature
// integral is (pi / 2) (sin of the profile's slope angle at the bottom - at the top) = 0.
inline Surface wine_bottle_quarter(int nu = 8, int nv = 30) {
    Surface s;
    s.name = "wine_bottle_quarter";
    add_grid(s, nu, nv, [](double u, double v) {
        double a = u * kPi / 2, z = 3 * v, r = bottle_radius(z);
        return Point{r * std::cos(a), r * std::sin(a), z};
    });
    s.total_curvature = 0;  // the profile is vertical at both ends
    s.corner_angles = {kPi / 2, kPi / 2, kPi / 2, kPi / 2};
    return s;
}

// A quarter of the ellipsoid x^2/a^2 + y^2/b^2 + z^2/c^2 = 1 (y, z >= 0, paper Fig. 15): two
// half-ellipses that are geodesics (in planes of symmetry), meeting at (+-a, 0, 0) at right angles.
inline Surface ellipsoid_quarter(double a = 2, double b = 1, double c = 0.6, int n_theta = 24, int n_phi = 8) {
    Surface s;
    s.name = "ellipsoid_quarter";
    add_pole_grid(s, n_theta, n_phi, 0, kPi / 2, [=](double theta, double phi) {
        return Point{a * std::cos(theta), b * std::sin(theta) * std::cos(phi), c * std::sin(theta) * std::sin(phi)};
    });
    s.total_curvature = kPi;  // a quarter of 4 pi
    s.corner_angles = {kPi / 2, kPi / 2};
    return s;
}

// The unit cube's surface, each face a k x k grid: 12 sharp edges, 8 vertices where three
// right angles meet (each a corner of the cube cut open along its edges: 24 fans of 90 degrees).
inline Surface cube(int k = 3) {
    Surface s;
    s.name = "cube";
    std::map<Point, int> known;
    auto point = [&](const Point& p) {
        auto it = known.find(p);
        if (it != known.end()) return it->second;
        known.emplace(p, int(s.points.size()));
        s.points.push_back(p);
        return int(s.points.size()) - 1;
    };
    // Each face: an origin corner and two edge directions whose cross product points outwards.
    const int faces[6][3][3] = {{{0, 0, 0}, {0, 1, 0}, {1, 0, 0}}, {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},
                                {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}, {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}},
                                {{0, 0, 0}, {0, 0, 1}, {0, 1, 0}}, {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    for (const auto& f : faces) {
        std::vector<int> id;
        for (int i = 0; i <= k; ++i)
            for (int j = 0; j <= k; ++j) {
                Point p;
                for (int d = 0; d < 3; ++d) p[std::size_t(d)] = double(f[0][d] * k + i * f[1][d] + j * f[2][d]) / k;
                id.push_back(point(p));
            }
        for (int i = 0; i < k; ++i)
            for (int j = 0; j < k; ++j) {
                int a = id[std::size_t(i * (k + 1) + j)], b = id[std::size_t((i + 1) * (k + 1) + j)];
                int c = id[std::size_t((i + 1) * (k + 1) + j + 1)], d = id[std::size_t(i * (k + 1) + j + 1)];
                s.triangles.push_back({a, b, c});
                s.triangles.push_back({a, c, d});
            }
    }
    s.euler_characteristic = 2;
    s.loops = 0;
    s.total_curvature = 4 * kPi;
    s.corner_angles.assign(24, kPi / 2);
    return s;
}

// A Moebius strip: not orientable, so refused.
inline Surface moebius_strip(int nu = 24, int nv = 3) {
    Surface s;
    s.name = "moebius_strip";
    add_grid(s, nu, nv, [](double u, double v) {
        double a = 2 * kPi * u, w = v - 0.5;
        return Point{(1 + w * std::cos(a / 2)) * std::cos(a), (1 + w * std::cos(a / 2)) * std::sin(a),
                     w * std::sin(a / 2)};
    }, true, true);
    return s;
}

// Every family whose figures the tests check.
inline std::vector<Surface> families() {
    return {sphere_octant(),
            spherical_triangle("spherical_triangle_obtuse", {1, 0, 0}, {-0.5, std::sqrt(3.0) / 2, 0}, {0, 0, 1}, 12),
            spherical_triangle("spherical_triangle_thin", {1, 0, 0}, {std::cos(0.5), std::sin(0.5), 0},
                               {0, 0.6, 0.8}, 10),
            hemisphere(),
            sphere(),
            lune(),
            quarter_cylinder(),
            torus_outside(),
            torus_inside(),
            torus(),
            saddle(),
            open_tube(),
            wine_bottle_quarter(),
            ellipsoid_quarter(),
            cube()};
}

}  // namespace analytic
