// Sizes limited by the curvature of a sampled boundary, so that the cross-field can follow it (paper §4.5).
#pragma once
#include <memory_resource>
#include <vector>

#include "geometry/domain.hpp"

namespace crossblock {

// Round a convex curve of radius R the boundary crosses turn like a polar grid about its centre,
// by one radian per R of arc; linear triangles carry that only when they are small against the
// distance to the centre. Triangles much coarser put singularities on the boundary (a NACA
// nose at size 0.1 did). So near a smooth loop point (not a Domain corner) the size is at most
// kCurvatureFraction * R, R estimated as the mean length of its two segments over its turn,
// but never below its shorter segment (refining a coarse polygon further cannot bring back the
// curve it samples); refinement lets it grow by kSizeGrading (work_mesh.hpp) a unit of
// distance, which keeps size / (R + distance) at the same fraction.
constexpr double kCurvatureFraction = 0.2;

// One size per loop point, in domain order (every loop's points), times scale; +infinity
// where the curvature asks for nothing. Needs a validated domain.
std::pmr::vector<double> curvature_sizes(const Domain& domain, double scale, std::pmr::memory_resource* memory);

}  // namespace crossblock
