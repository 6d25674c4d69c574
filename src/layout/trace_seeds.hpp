// Where separatrices start: the star of a singular triangle (Eq. 22) and the directions into a corner fan (paper §5.1, §7).
#pragma once
#include <cstdint>
#include <memory_resource>
#include <vector>

#include "core/vec2.hpp"
#include "field/cross_field.hpp"
#include "mesh/trimesh.hpp"

namespace crossblock {

struct SeparatrixSeed {
    int32_t source_kind = 0;  // 0 singularity, 1 corner
    int32_t source_index = -1;
    Vec2 at;                  // the singular point or the corner vertex (in the plane)
    Vec3 space_at;            // the same point in space (z = 0 in the plane)
    int32_t triangle = -1;    // the triangle the trace starts in
    double direction = 0;     // radians, in that triangle's own chart (layout/trace_chart.hpp;
                              // in the plane, the plane's)
};

// One direction of the star at singularity s: a point of its triangle's boundary where one of
// the interpolated cross's directions points away from the centroid (Eq. 22), solved by
// sampling and bisection on each edge; the direction from the centroid to that point, in the
// triangle's own chart (in the plane, the plane's).
double star_direction(const TriMesh& mesh, const CrossField& field, const Singularity& s);

// Every seed of the field, in start order: singularities by index and star direction
// (k + 4, spaced 2 pi / (k + 4)), then corners by index and direction (n - 1 into the fan).
void separatrix_seeds(const TriMesh& mesh, const CrossField& field, std::pmr::vector<SeparatrixSeed>& out);

}  // namespace crossblock
