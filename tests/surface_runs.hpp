// Test helper: an analytic surface, moved and scaled, through the field stage and then the layout stage, each run on its own memory.
#pragma once
#include <memory_resource>
#include <optional>

#include "field/cross_field.hpp"
#include "geometry/metric.hpp"
#include "geometry/surface.hpp"
#include "layout/layout_stage.hpp"
#include "mesh/surface_trimesh.hpp"
#include "surface_soups.hpp"

namespace cbtest {

// One surface through the field stage.
struct SurfaceField {
    std::pmr::monotonic_buffer_resource memory;
    crossblock::Domain domain{&memory};
    crossblock::TriMesh mesh{&memory};
    std::optional<crossblock::Metric> metric;  // made once the domain is read
    crossblock::CrossField field{&memory};

    SurfaceField(const analytic::Surface& s, const Motion& motion) {
        crossblock::TriangleSoup soup(&memory);
        fill_soup(soup, s, motion, "surface.obj");
        crossblock::make_surface_domain(domain, soup, crossblock::SurfaceOptions{}, &memory);
        mesh = crossblock::surface_trimesh(*domain.surface, &memory);
        metric.emplace(domain, 0);
        field = crossblock::compute_cross_field(domain, mesh, *metric, crossblock::FieldOptions{}, &memory);
    }
};

// The same, then the layout stage.
struct SurfaceLayout : SurfaceField {
    crossblock::Layout layout{&memory};

    SurfaceLayout(const analytic::Surface& s, const Motion& motion) : SurfaceField(s, motion) {
        layout = crossblock::compute_layout(domain, mesh, field, *metric, crossblock::SeparatrixOptions{}, &memory);
    }
};

}  // namespace cbtest
