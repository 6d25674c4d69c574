// The JSON report of a run (design §7): a contract whose keys are added, never renamed.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory_resource>
#include <string>

#include "divide/divisions.hpp"
#include "field/cross_field.hpp"
#include "geometry/domain.hpp"
#include "layout/layout.hpp"
#include "mesh/trimesh.hpp"
#include "quad/quad_mesh.hpp"

namespace crossblock {

// What a run produced so far; a stage that did not run has no key in the report.
struct RunSummary {
    const Domain* domain = nullptr;
    int32_t stage = 0;         // last stage completed
    double total_ms = 0;       // parse included
    std::size_t arena_peak_bytes = 0;
    double target_size = 0, w1 = 0, w2 = 0;  // in effect: the domain's or the options'
    const TriMesh* trimesh = nullptr;          // from the triangulate stage on
    double triangulate_ms = 0;
    const CrossField* field = nullptr;         // from the field stage on
    double field_ms = 0;
    const Layout* layout = nullptr;            // from the layout stage on
    double layout_ms = 0;
    const Divisions* divisions = nullptr;      // from the divisions stage on
    double divisions_ms = 0;
    const QuadMesh* quads = nullptr;           // from the mesh stage on
    double mesh_ms = 0;
};

void write_report(const RunSummary& run, std::pmr::string& out);

}  // namespace crossblock
