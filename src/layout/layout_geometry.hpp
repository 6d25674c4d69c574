// Angles and areas of the layout on a surface, in the tangent plane of each point (design §9: a planar domain is the surface z = 0 with one frame; the plane keeps its own formulas bit for bit).
#pragma once
#include <cstdint>

#include "core/vec3.hpp"
#include "layout/layout.hpp"

namespace crossblock {

// Two unit axes u, v of the plane across unit normal n, (u, v, n) right-handed, fixed by n
// alone: u is n crossed with the coordinate axis least along n, so it never degenerates.
void tangent_axes(const Vec3& n, Vec3& u, Vec3& v);

// The direction of d in the tangent plane of unit normal n, radians from tangent_axes' u (so
// every arc leaving one node is measured from the same axis).
double tangent_angle(const Vec3& n, const Vec3& d);

// The signed angle from a to b seen from the side n points to (counter-clockwise positive).
double turn_about(const Vec3& n, const Vec3& a, const Vec3& b);

// On a surface (Layout::on_surface): point i along half-edge h in space, and the surface's
// unit normal there.
Vec3 half_edge_space_point(const Layout& layout, int32_t h, int32_t i);
Vec3 half_edge_normal(const Layout& layout, int32_t h, int32_t i);

}  // namespace crossblock
