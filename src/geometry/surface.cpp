// The one cleaning step every surface reader's soup goes through (design §9), and the surface
// domain it makes.
#include "geometry/surface.hpp"

#include <algorithm>
#include <cmath>
#include <new>

#include "geometry/surface_steps.hpp"
#include "geometry/vec3_math.hpp"

namespace crossblock {

namespace {

double bounding_diagonal(const Surface& s) {
    Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (const Vec3& p : s.points) {
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    return s.points.empty() ? 0 : space::length(space::sub(hi, lo));
}

}  // namespace

void build_surface(Surface& s, const TriangleSoup& soup, const SurfaceOptions& options,
                   std::pmr::memory_resource* memory) {
    if (!(options.weld_tolerance >= 0) || !std::isfinite(options.weld_tolerance) ||
        !(options.feature_angle_deg >= 0 && options.feature_angle_deg <= 180))
        throw Failure(Status::usage, {}, "surface options: the weld tolerance must be finite and >= 0, "
                                         "the feature angle in [0, 180] degrees");
    s.options = options;
    s.input_faces = soup.input_faces > 0 ? soup.input_faces : int32_t(soup.triangles.size());
    check_soup(soup);
    Vector<int32_t> vertex_of_point(memory);
    weld_points(s, soup, options.weld_tolerance, vertex_of_point, memory);
    copy_faces(s, soup, vertex_of_point);
    const int32_t edges = connect_faces(s, soup, memory);
    orient_faces(s, soup, memory);
    find_loops(s, memory);
    find_features(s, soup, vertex_of_point, options.feature_angle_deg, memory);
    Vector<double> corner_angles(memory);
    measure_curvature(s, edges, corner_angles);
    if (!(s.area > 0))
        fail_soup(soup, Status::geometry, {}, "the surface has zero area (its faces are too small for doubles)");
    find_corners(s, corner_angles, memory);
    s.bounding_diagonal = bounding_diagonal(s);
}

void make_surface_domain(Domain& domain, const TriangleSoup& soup, const SurfaceOptions& options,
                         std::pmr::memory_resource* memory) {
    void* p = memory->allocate(sizeof(Surface), alignof(Surface));
    Surface* s = new (p) Surface(memory);  // lives as long as the arena, like the domain
    build_surface(*s, soup, options, memory);
    domain.surface = s;
    domain.area = s->area;
    update_surface_domain(domain);
}

void update_surface_domain(Domain& domain) {
    domain.target_size = domain.size > 0 ? domain.size : domain.surface->bounding_diagonal / 20;
    domain.validated = true;
}

}  // namespace crossblock
