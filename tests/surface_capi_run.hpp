// Test helper: an analytic surface through the C API, from cb_geometry_from_triangles to a given stage, on a context the test's scope owns; and the check that the mesh stage is refused on it.
#pragma once
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "capi_context.hpp"
#include "crossblock.h"
#include "surface_soups.hpp"

namespace cbtest {

struct SurfaceCapiRun {
    CapiContext ctx;
    cb_geometry* geometry = nullptr;
    cb_options options;
    cb_result* result = nullptr;

    SurfaceCapiRun(const analytic::Surface& s, int32_t until) {
        std::vector<double> xyz;
        for (const auto& p : s.points) xyz.insert(xyz.end(), p.begin(), p.end());
        std::vector<int32_t> triangles;
        for (const auto& t : s.triangles) triangles.insert(triangles.end(), t.begin(), t.end());
        REQUIRE(cb_geometry_from_triangles(ctx, xyz.data(), int32_t(s.points.size()), triangles.data(),
                                           int32_t(s.triangles.size()), &geometry) == CB_OK);
        cb_options_init(&options, sizeof options);
        options.until = until;
        REQUIRE(cb_decompose(ctx, geometry, &options, &result) == CB_OK);
        int32_t stage = -1;
        CHECK(cb_result_stage(result, &stage) == CB_OK);
        CHECK(stage == until);
    }

    // The same geometry to the mesh stage: CB_ERR_NOT_IMPLEMENTED, saying so.
    void check_mesh_refused() {
        cb_options o = options;
        o.until = CB_STAGE_MESH;
        cb_result* later = nullptr;
        CHECK(cb_decompose(ctx, geometry, &o, &later) == CB_ERR_NOT_IMPLEMENTED);
        CHECK(std::string(cb_context_errmsg(ctx)).find("the mesh stage on a triangulated surface is not implemented yet") !=
              std::string::npos);
    }
};

}  // namespace cbtest
