// The layout stage: tracing, then blocks, with the fallback without narrow-block snaps (layout/layout_stage.hpp).
#include "layout/layout_stage.hpp"

#include "core/failure.hpp"
#include "layout/build_layout.hpp"
#include "layout/unpinch.hpp"

namespace crossblock {

namespace {

Separatrices traces(const TriMesh& mesh, const CrossField& field, const Metric& metric, const SeparatrixOptions& options,
                    std::pmr::memory_resource* memory) {
    Separatrices s = trace_separatrices(mesh, field, options, memory);
    s.unpinched = unpinch_singularities(mesh, field, metric, s);
    return s;
}

}  // namespace

Layout compute_layout(const Domain& domain, const TriMesh& mesh, const CrossField& field, const Metric& metric,
                      const SeparatrixOptions& options, std::pmr::memory_resource* memory) {
    try {
        return build_layout(domain, mesh, field, traces(mesh, field, metric, options, memory), memory);
    } catch (const Failure& f) {
        if (f.status() != Status::stage || !(options.narrow > 0)) throw;
    }
    SeparatrixOptions plain = options;
    plain.narrow = 0;
    Layout layout = build_layout(domain, mesh, field, traces(mesh, field, metric, plain, memory), memory);
    layout.snaps_dropped = true;
    return layout;
}

}  // namespace crossblock
