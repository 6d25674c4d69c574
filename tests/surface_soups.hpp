// Test helper: triangle soups from the analytic surfaces (examples/geometries/analytic_surfaces.hpp),
// moved rigidly and scaled, split STL-style, with faces flipped, or broken on purpose.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <memory_resource>
#include <string>
#include <vector>

#include "../examples/geometries/analytic_surfaces.hpp"
#include "domains.hpp"
#include "geometry/surface.hpp"
#include "geometry/triangle_soup.hpp"

namespace cbtest {

// p -> scale * R p + shift, R a rotation about a unit axis.
struct Motion {
    double scale = 1;
    std::array<double, 3> axis{0, 0, 1};
    double angle = 0;
    std::array<double, 3> shift{0, 0, 0};

    crossblock::Vec3 apply(const analytic::Point& p) const {
        double n = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
        double k[3] = {axis[0] / n, axis[1] / n, axis[2] / n}, c = std::cos(angle), s = std::sin(angle);
        double kp = k[0] * p[0] + k[1] * p[1] + k[2] * p[2];
        double kx[3] = {k[1] * p[2] - k[2] * p[1], k[2] * p[0] - k[0] * p[2], k[0] * p[1] - k[1] * p[0]};
        double r[3];
        for (int d = 0; d < 3; ++d) r[d] = p[std::size_t(d)] * c + kx[d] * s + k[d] * kp * (1 - c);  // Rodrigues
        return {scale * r[0] + shift[0], scale * r[1] + shift[1], scale * r[2] + shift[2]};
    }
};

inline std::vector<Motion> motions() {
    Motion identity;
    Motion small{1e-3, {1, 2, 3}, 0.7, {0.01, -0.02, 0.5}};
    Motion large{250, {-2, 1, 0.5}, 2.1, {1e3, 4e2, -7e2}};
    return {identity, small, large};
}

// Points on lines 1.., then faces, as an OBJ file would number them (column 1).
inline void number_lines(crossblock::TriangleSoup& soup) {
    int32_t line = 1;
    soup.point_where.clear();
    soup.triangle_where.clear();
    for (std::size_t i = 0; i < soup.points.size(); ++i) soup.point_where.push_back({line++, 1, -1});
    for (std::size_t i = 0; i < soup.triangles.size(); ++i) soup.triangle_where.push_back({line++, 1, -1});
}

inline void fill_soup(crossblock::TriangleSoup& soup, const analytic::Surface& s, const Motion& m = {},
                      const char* name = "surface.obj") {
    soup.name = name;
    soup.points.clear();
    soup.triangles.clear();
    for (const auto& p : s.points) soup.points.push_back(m.apply(p));
    for (const auto& t : s.triangles) soup.triangles.push_back({int32_t(t[0]), int32_t(t[1]), int32_t(t[2])});
    soup.input_faces = int32_t(soup.triangles.size());
    number_lines(soup);
}

// Every triangle with three points of its own, as STL stores them.
inline void split_like_stl(crossblock::TriangleSoup& soup) {
    crossblock::Vector<crossblock::Vec3> points(soup.points.get_allocator().resource());
    for (auto& t : soup.triangles)
        for (int32_t& v : t) {
            points.push_back(soup.points[std::size_t(v)]);
            v = int32_t(points.size()) - 1;
        }
    soup.points = points;
    soup.point_where.clear();
    soup.triangle_where.clear();
    for (std::size_t t = 0; t < soup.triangles.size(); ++t) {
        int64_t at = 84 + 50 * int64_t(t);  // a binary STL's facet records
        soup.triangle_where.push_back({0, 0, at});
        for (int k = 0; k < 3; ++k) soup.point_where.push_back({0, 0, at + 12 + 12 * k});
    }
    soup.binary = true;
}

// Turns the faces Rng picks (about half); returns which.
inline std::vector<uint8_t> flip_some(crossblock::TriangleSoup& soup, uint64_t seed) {
    Rng rng(seed);
    std::vector<uint8_t> flipped(soup.triangles.size(), 0);
    for (std::size_t t = 0; t < soup.triangles.size(); ++t)
        if (rng.below(2)) {
            std::swap(soup.triangles[t][1], soup.triangles[t][2]);
            flipped[t] = 1;
        }
    return flipped;
}

inline void add_line(crossblock::TriangleSoup& soup, const std::vector<int32_t>& points, int32_t line_number) {
    soup.lines.emplace_back(soup.points.get_allocator().resource());
    for (int32_t p : points) soup.lines.back().points.push_back(p);
    soup.lines.back().where = {line_number, 1, -1};
}

}  // namespace cbtest
