// The field stage (paper §4, Alg. 1 steps 2-5): from a triangulation and a metric to crosses and singularities.
#include <chrono>

#include "field/field_steps.hpp"

namespace crossblock {

namespace {

double ms_between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
}

}  // namespace

CrossField compute_cross_field(const Domain& domain, const TriMesh& mesh, const Metric& metric,
                               const FieldOptions& options, std::pmr::memory_resource* memory) {
    using Clock = std::chrono::steady_clock;
    CrossField f(memory);
    f.edges = build_mesh_edges(mesh, memory);
    // A surface: vertex charts and transport. The metric's targets (§4.1) are planar still,
    // so a surface is given none (design §9; docs/cross-field.md).
    if (mesh.is_surface())
        set_surface_frames(mesh, f);
    else
        set_planar_frames(mesh, f);
    FieldTargets targets = mesh.is_surface() ? FieldTargets(memory) : compute_targets(mesh, metric, memory);
    assign_boundary_crosses(domain, mesh, f, memory);
    Clock::time_point t0 = Clock::now();
    propagate_crosses(mesh, targets, options, f, memory);
    Clock::time_point t1 = Clock::now();
    smooth_crosses(mesh, options, f, memory);
    Clock::time_point t2 = Clock::now();
    find_singularities(mesh, options, f);
    f.propagate_ms = ms_between(t0, t1);
    f.smooth_ms = ms_between(t1, t2);
    return f;
}

}  // namespace crossblock
