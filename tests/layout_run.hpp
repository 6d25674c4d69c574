// Test helper: a format v1 text through every stage up to the layout, or the divisions, on one arena, keeping a failure's message.
#pragma once
#include <memory_resource>
#include <optional>
#include <string>

#include <doctest/doctest.h>

#include "core/failure.hpp"
#include "divide/divisions.hpp"
#include "field/cross_field.hpp"
#include "geometry/domain.hpp"
#include "geometry/metric.hpp"
#include "layout/layout_stage.hpp"
#include "mesh/triangulate.hpp"
#include "quad/sound_collapses.hpp"
#include "read_domain.hpp"

namespace cbtest {

// `error` is the failure's message, empty when the layout was built.
struct LayoutRun {
    std::pmr::monotonic_buffer_resource arena;
    crossblock::Domain domain{&arena};
    std::optional<crossblock::Metric> metric;
    std::optional<crossblock::TriMesh> mesh;
    std::optional<crossblock::CrossField> field;
    std::optional<crossblock::Layout> layout;
    std::string error;

    explicit LayoutRun(const std::string& text) {
        const Outcome read = read_into(domain, text);
        REQUIRE_MESSAGE(read.ok, read.message);
        try {
            metric.emplace(domain);
            mesh.emplace(crossblock::triangulate(domain, *metric, crossblock::TriangulateOptions{}, &arena));
            crossblock::FieldOptions fo;
            fo.w1 = domain.w1;
            fo.w2 = domain.w2;
            field.emplace(crossblock::compute_cross_field(domain, *mesh, *metric, fo, &arena));
            layout.emplace(crossblock::compute_layout(domain, *mesh, *field, *metric, crossblock::SeparatrixOptions{}, &arena));
        } catch (const crossblock::Failure& f) {
            error = f.message();
        }
    }
};

// The same, then the divisions on the layout. `stage` says where a failure came: "layout" (any
// stage up to it) or "divisions"; empty when the divisions were made.
struct DivisionsRun : LayoutRun {
    std::optional<crossblock::Divisions> divisions;
    std::string stage;

    explicit DivisionsRun(const std::string& text, const crossblock::DivisionOptions& options = {})
        : LayoutRun(text) {
        if (!error.empty()) {
            stage = "layout";
            return;
        }
        try {
            divisions.emplace(crossblock::compute_divisions(*layout, *metric, options, &arena));
        } catch (const crossblock::Failure& f) {
            stage = "divisions";
            error = f.message();
        }
    }
};

// The same, then the quad mesh on the divisions (and the divisions solved again where the
// mesh undoes a collapse); `stage` is "mesh" when the mesh failed. With mesh_now false the
// mesh is left to make_mesh, so that a test may change the divisions first.
struct MeshRun : DivisionsRun {
    std::optional<crossblock::QuadMesh> quads;

    explicit MeshRun(const std::string& text, bool mesh_now = true) : DivisionsRun(text) {
        if (error.empty() && mesh_now) make_mesh();
    }

    void make_mesh(const crossblock::MeshOptions& options = {}) {
        try {
            quads.emplace(crossblock::mesh_with_sound_collapses(*layout, domain, *metric, crossblock::DivisionOptions{},
                                                                 options, *divisions, &arena));
        } catch (const crossblock::Failure& f) {
            stage = "mesh";
            error = f.message();
        }
    }
};

}  // namespace cbtest
