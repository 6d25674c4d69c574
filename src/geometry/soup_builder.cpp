// The checks and the polygon split every surface reader shares (design §9).
#include "geometry/soup_builder.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "core/constants.hpp"
#include "geometry/diagnostic.hpp"
#include "geometry/limits.hpp"

namespace crossblock {

namespace {

Vec3 minus(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double norm(const Vec3& a) { return std::hypot(a.x, a.y, a.z); }  // no overflow near 1e150
Vec3 scaled(const Vec3& a, double s) { return {a.x * s, a.y * s, a.z * s}; }

struct Flat {
    double x, y;
};

}  // namespace

Quoted::Quoted(std::string_view bytes) { quote_token(bytes.data(), bytes.size(), text, sizeof text); }

SoupBuilder::SoupBuilder(TriangleSoup& soup)
    : soup_(soup), name_(soup.name.empty() ? "geometry" : soup.name.c_str()) {}

void SoupBuilder::fail(Status status, SourceLocation where, const char* format, ...) {
    char text[Failure::kMessageCapacity];
    va_list args;
    va_start(args, format);
    std::vsnprintf(text, sizeof text, format, args);
    va_end(args);
    fail_named(name_, status, where, "%s", text);
}

void SoupBuilder::check_coordinate(double value, const char* what, SourceLocation where) {
    if (!std::isfinite(value)) fail(Status::parse, where, "%s is not a finite number (%g)", what, value);
    if (std::fabs(value) > kMaxInputCoordinate)
        fail(Status::limit, where, "%s %g is over the limit of 1e150 in magnitude", what, value);
}

double SoupBuilder::read_coordinate(LineReader& in, const char* what) {
    SourceLocation at = in.here();
    double value = in.number(what);
    check_coordinate(value, what, at);
    return value;
}

int32_t SoupBuilder::add_point(const Vec3& p, SourceLocation where) {
    if (int64_t(soup_.points.size()) >= kMaxInputVertices)
        fail(Status::limit, where, "more than %lld points", static_cast<long long>(kMaxInputVertices));
    soup_.points.push_back(p);
    soup_.point_where.push_back(where);
    return int32_t(soup_.points.size() - 1);
}

void SoupBuilder::add_triangle(int32_t a, int32_t b, int32_t c, SourceLocation where) {
    if (int64_t(soup_.triangles.size()) >= kMaxInputTriangles)
        fail(Status::limit, where, "more than %lld triangles", static_cast<long long>(kMaxInputTriangles));
    soup_.triangles.push_back({a, b, c});
    soup_.triangle_where.push_back(where);
}

// Convex in the plane of its Newell normal, which fits a polygon that is not quite planar:
// every turn is to the left and they add up to one turn (a pentagram turns left twice round).
void SoupBuilder::check_convex(const int32_t* v, std::size_t n, SourceLocation where) {
    const Vec3& origin = point(v[0]);
    Vec3 normal;
    for (std::size_t i = 0; i < n; ++i) {
        Vec3 c = cross(minus(point(v[i]), origin), minus(point(v[(i + 1) % n]), origin));
        normal = {normal.x + c.x, normal.y + c.y, normal.z + c.z};
    }
    double length = norm(normal);
    if (!(length > 0) || !std::isfinite(length))
        fail(Status::geometry, where, "a face of %zu vertices whose vertices lie on one line: it has no plane", n);
    Vec3 w = scaled(normal, 1 / length);
    // u: the longest of w's cross products with the axes, so that it is never tiny.
    Vec3 candidates[3] = {cross(w, {1, 0, 0}), cross(w, {0, 1, 0}), cross(w, {0, 0, 1})};
    Vec3 u = candidates[0];
    for (const Vec3& c : candidates)
        if (dot(c, c) > dot(u, u)) u = c;
    u = scaled(u, 1 / norm(u));
    Vec3 t = cross(w, u);
    auto flat = [&](std::size_t i) {
        Vec3 d = minus(point(v[i % n]), origin);
        return Flat{dot(d, u), dot(d, t)};
    };
    double turning = 0;
    for (std::size_t i = 0; i < n; ++i) {
        Flat a = flat(i + n - 1), b = flat(i), c = flat(i + 1);
        double ex = b.x - a.x, ey = b.y - a.y, fx = c.x - b.x, fy = c.y - b.y;
        double turn = ex * fy - ey * fx;
        if (!(turn > 0))
            fail(Status::geometry, where,
                 "a face of %zu vertices that is not strictly convex in its plane (at its vertex %zu): "
                 "only convex polygons are split into triangles",
                 n, i + 1);
        turning += std::atan2(turn, ex * fx + ey * fy);
    }
    if (turning > 3 * kPi)
        fail(Status::geometry, where,
             "a face of %zu vertices that winds round more than once: only convex polygons are split "
             "into triangles",
             n);
}

void SoupBuilder::add_face(const int32_t* v, std::size_t n, SourceLocation where) {
    if (n > 3) check_convex(v, n, where);
    for (std::size_t i = 1; i + 1 < n; ++i) add_triangle(v[0], v[i], v[i + 1], where);
    ++soup_.input_faces;
}

void SoupBuilder::add_line(const int32_t* v, std::size_t n, SourceLocation where, std::string_view name) {
    soup_.lines.emplace_back(memory());
    SoupLine& line = soup_.lines.back();
    line.points.assign(v, v + n);
    line.where = where;
    line.name.assign(name.data(), name.size());
}

void SoupBuilder::finish(SourceLocation end, const char* expected) {
    if (soup_.triangles.empty()) fail(Status::geometry, end, "no faces: %s", expected);
}

}  // namespace crossblock
