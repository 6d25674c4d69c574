// Tangent frames, parallel transport along edges and angle defects (paper Eq. 4, Eq. 19; design §5): trivial in the plane.
#include <cmath>

#include "field/field_steps.hpp"

namespace crossblock {

void set_planar_frames(const TriMesh& mesh, CrossField& field) {
    field.frames.assign(mesh.vertices.size(), TangentFrame{});
    field.edge_rotation.assign(std::size_t(field.edges.edge_count()), 0.0);
    field.angle_defect.assign(std::size_t(mesh.triangle_count()), 0.0);
    field.planar = true;
}

double direction_in_frame(const CrossField& field, int32_t v, Vec2 from, Vec2 to) {
    const TangentFrame& t = field.frames[std::size_t(v)];
    const double dx = to.x - from.x, dy = to.y - from.y;
    return std::atan2(dx * t.v.x + dy * t.v.y, dx * t.u.x + dy * t.u.y);
}

}  // namespace crossblock
