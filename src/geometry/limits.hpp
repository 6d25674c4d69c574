// Documented input limits (mirrored as CB_MAX_* in crossblock.h): beyond them input is refused, not truncated.
#pragma once
#include <cstdint>

namespace crossblock {

constexpr int32_t kMaxLineLength = 4096;          // bytes, newline excluded
constexpr int64_t kMaxInputVertices = 4000000;    // loop and feature points together, circles included
constexpr int64_t kMaxMetricSamples = 1000000;
// Surface files (docs/surface-formats.md): their points count against kMaxInputVertices
// (before welding: an STL facet brings 3), their triangles (after splitting polygons) here.
// Not mirrored in crossblock.h yet.
constexpr int64_t kMaxInputTriangles = 8000000;
constexpr double kMaxInputCoordinate = 1e150;     // |x|, |y|, |z| of a surface point
constexpr int32_t kMinCirclePoints = 32;          // a circle without a count gets max(32, 2*pi*r/size)

}  // namespace crossblock
