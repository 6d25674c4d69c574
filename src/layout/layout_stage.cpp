// The layout stage: tracing, then blocks, with the fallbacks without narrow-block snaps and at other trace steps (layout/layout_stage.hpp).
#include "layout/layout_stage.hpp"

#include <optional>

#include "core/failure.hpp"
#include "layout/build_layout.hpp"
#include "layout/unpinch.hpp"

namespace crossblock {

namespace {

// The trace steps tried, as multiples of SeparatrixOptions::step, in order. On the 20 of the
// adversarial seeds 0-1199 whose layout failed at the step 0.25, 0.2 gave 9 layouts, 0.175 three
// more and 0.3 one more (11 of the 13 meshes keeping the contract); 0.1, 0.125, 0.15 and 0.225
// none besides.
constexpr double kStepScales[] = {1.0, 0.8, 0.7, 1.2};

Separatrices traces(const TriMesh& mesh, const CrossField& field, const Metric& metric, const SeparatrixOptions& options,
                    std::pmr::memory_resource* memory) {
    Separatrices s = trace_separatrices(mesh, field, options, memory);
    s.unpinched = unpinch_singularities(mesh, field, metric, s);
    return s;
}

}  // namespace

Layout compute_layout(const Domain& domain, const TriMesh& mesh, const CrossField& field, const Metric& metric,
                      const SeparatrixOptions& options, std::pmr::memory_resource* memory) {
    std::optional<Failure> first;
    for (double scale : kStepScales) {
        SeparatrixOptions traced = options;
        traced.step = options.step * scale;
        for (bool snaps : {true, false}) {
            if (!snaps) {
                if (!(options.narrow > 0)) continue;
                traced.narrow = 0;
            }
            try {
                Layout layout = build_layout(domain, mesh, field, traces(mesh, field, metric, traced, memory), memory);
                layout.snaps_dropped = !snaps;
                layout.trace_step = traced.step;
                return layout;
            } catch (const Failure& f) {
                if (f.status() != Status::stage) throw;
                if (!first) first.emplace(f);
            }
        }
    }
    throw *first;
}

}  // namespace crossblock
