// Measures of a TriMesh for reports and tests: angles and areas of its triangles (paper §4.5).
#pragma once
#include <cstdint>

#include "mesh/trimesh.hpp"

namespace crossblock {

// The smallest angle of triangle t, in degrees (0 for a degenerate one).
double triangle_min_angle_deg(const TriMesh& mesh, int32_t t);
// The area of triangle t (positive for counter-clockwise).
double triangle_area(const TriMesh& mesh, int32_t t);

struct TriMeshQuality {
    double min_angle_deg = 0;  // over all triangles (0 for an empty mesh)
    double max_angle_deg = 0;
    double area = 0;           // sum of the triangle areas
};
TriMeshQuality measure_quality(const TriMesh& mesh);

}  // namespace crossblock
