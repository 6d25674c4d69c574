// Small vector algebra in space for the surface cleaning, safe up to coordinates of 1e150.
#pragma once
#include <cmath>

#include "core/vec3.hpp"

namespace crossblock::space {

inline Vec3 sub(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
// hypot: no overflow or underflow of the squares.
inline double length(const Vec3& a) { return std::hypot(a.x, a.y, a.z); }
// a / |a|, or zero for the zero vector.
inline Vec3 unit(const Vec3& a) {
    double l = length(a);
    if (!(l > 0)) return {};
    return {a.x / l, a.y / l, a.z / l};
}
// The angle between two vectors in [0, pi], accurate near 0 and pi (unlike acos).
inline double angle_between(const Vec3& a, const Vec3& b) {
    Vec3 u = unit(a), w = unit(b);
    return std::atan2(length(cross(u, w)), dot(u, w));
}

}  // namespace crossblock::space
