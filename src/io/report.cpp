// The JSON report of a run (design §7).
#include "io/report.hpp"

#include "core/constants.hpp"
#include "core/version.hpp"
#include "geometry/part_names.hpp"
#include "geometry/surface.hpp"
#include "io/json.hpp"
#include "mesh/quality.hpp"

namespace crossblock {

namespace {

// The names the loops and features go by in every file (issue 16), index by index: a
// caller maps the solver's boundary names to the parts with them.
void write_part_names(const Domain& d, JsonWriter& json, std::pmr::memory_resource* scratch) {
    std::pmr::string name(scratch);
    json.begin_array("loop_names");
    for (int32_t i = 0; i < int32_t(d.loops.size()); ++i) {
        name.clear();
        append_loop_name(d, i, name);
        json.string(nullptr, name);
    }
    json.end_array();
    json.begin_array("feature_names");
    for (int32_t j = 0; j < int32_t(d.features.size()); ++j) {
        name.clear();
        append_feature_name(d, j, name);
        json.string(nullptr, name);
    }
    json.end_array();
}

// The size rules of issue 16, only when there are some, so that other reports keep their bytes.
void write_grades(const Domain& d, JsonWriter& json) {
    if (d.grades.empty()) return;
    json.begin_array("grades");
    for (const Grade& g : d.grades) {
        json.begin_object();
        json.string("name", g.name);
        json.number("h", g.h);
        json.number("rate", g.rate);
        json.end_object();
    }
    json.end_array();
}

// The boundary layers of issue 16, as the grades: only when there are some.
void write_layers(const Domain& d, JsonWriter& json) {
    if (d.layers.empty()) return;
    json.begin_array("layers");
    for (const Layer& l : d.layers) {
        json.begin_object();
        json.string("name", l.name);
        json.number("h1", l.h1);
        json.number("rate", l.rate);
        json.number("thickness", l.thickness);
        json.end_object();
    }
    json.end_array();
}

// The geometry object's counts for a triangulated surface: its loops (every one a "hole" but
// the first), features and corners.
void write_surface_counts(const Surface& s, JsonWriter& json) {
    const int64_t loops = int64_t(s.loops.size());
    json.integer("loops", loops);
    json.integer("holes", loops > 0 ? loops - 1 : 0);
    json.integer("features", int64_t(s.features.size()));
    json.integer("corners", int64_t(s.corners.size()));
    json.integer("metric_samples", 0);
}

// The "surface" object (issue 17): the cleaned triangles, their topology and the
// Gauss-Bonnet check, and how the input was cleaned.
void write_surface(const Surface& s, JsonWriter& json) {
    json.begin_object("surface");
    json.integer("vertices", s.vertex_count());
    json.integer("triangles", s.triangle_count());
    json.integer("loops", int64_t(s.loops.size()));
    json.integer("features", int64_t(s.features.size()));
    json.integer("corners", int64_t(s.corners.size()));
    json.integer("chi", s.euler_characteristic);
    json.integer("components", s.components);
    json.number("total_gaussian_curvature", s.total_gaussian_curvature);
    json.integer("input_faces", s.input_faces);
    json.integer("welded_vertices", s.welded_vertices);
    json.integer("input_points", s.input_points);
    json.integer("unreferenced_points", s.unreferenced_points);
    json.integer("flipped_faces", s.flipped_faces);
    json.integer("sharp_edges", s.sharp_edges);
    json.number("total_boundary_turning", s.total_boundary_turning);
    json.number("gauss_bonnet_error", s.gauss_bonnet_error);
    json.boolean("gauss_bonnet_ok", s.gauss_bonnet_holds());
    json.number("weld_tolerance", s.options.weld_tolerance);
    json.number("feature_angle_deg", s.options.feature_angle_deg);
    json.end_object();
}

// Design §7's "field" object, and counts a reader would otherwise have to derive.
void write_field(const TriMesh& m, const CrossField& f, JsonWriter& json) {
    json.begin_object("field");
    json.begin_array("singularities");
    for (const Singularity& s : f.singularities) {
        json.begin_object();
        json.integer("k", s.k);
        json.number("x", s.at.x);
        json.number("y", s.at.y);
        json.number("z", s.at.z);
        json.end_object();
    }
    json.end_array();
    json.integer("euler_characteristic", f.euler_characteristic);
    json.begin_array("corners");
    for (const FieldCorner& c : f.corners) {
        Vec2 p = m.vertices[std::size_t(c.vertex)];
        json.begin_object();
        json.number("x", p.x);
        json.number("y", p.y);
        json.number("z", m.is_surface() ? m.positions[std::size_t(c.vertex)].z : 0);  // 0: a planar domain
        json.integer("n", c.n);
        json.end_object();
    }
    json.end_array();
    json.boolean("poincare_hopf_ok", f.poincare_hopf_ok);
    json.integer("negative", f.singularity_count(-1));
    json.integer("positive", f.singularity_count(1));
    json.integer("cancelled_pairs", f.cancelled_pairs);
    json.integer("smooth_iterations", f.smooth_iterations_run);
    json.integer("smooth_updates", f.smooth_updates);
    json.end_object();
}

// Design §7's "layout" object, then what a reader needs to judge the layout: its graph's
// size, the traces that were withdrawn or snapped, the arcs merging removed, the repairs of
// faces that were no blocks (layout/move_corners.hpp), the worst corner.
void write_layout(const Layout& l, JsonWriter& json) {
    const Separatrices& s = l.separatrices;
    json.begin_object("layout");
    // A withdrawn trace (along a boundary or another trace, or a narrow snap's partner) is no
    // arc: not a separatrix of the layout.
    json.integer("separatrices", int64_t(s.lines.size()) - s.withdrawn);
    json.integer("blocks", int64_t(l.blocks.size()));
    json.integer("t_junctions", s.t_junctions);
    json.integer("spirals_cut", s.spirals_cut);
    json.boolean("blocks_valid", l.blocks_valid);
    json.integer("nodes", int64_t(l.nodes.size()));
    json.integer("arcs", int64_t(l.arcs.size()));
    json.integer("withdrawn", s.withdrawn);
    json.integer("narrow_snaps", s.narrow_snaps);
    json.integer("unpinched", s.unpinched);
    json.integer("merged_arcs", l.merged_arcs);
    json.integer("repair_merges", l.repair_merges);
    json.integer("moved_corners", l.moved_corners);
    json.boolean("snaps_dropped", l.snaps_dropped);
    json.number("trace_step", l.trace_step);
    json.number("min_corner_angle_deg", l.min_corner_angle * 180 / kPi);
    json.end_object();
}

// Design §7's "divisions" object, then what a reader needs to judge the search: how far from
// proved optimal it ended (bound, gap), how much it took, and where the templates gave way
// (transition blocks, collapsed segments).
void write_divisions(const Divisions& d, JsonWriter& json) {
    json.begin_object("divisions");
    json.integer("segments", int64_t(d.n.size()));
    json.string("status", d.status == DivisionStatus::optimal ? "optimal" : "feasible");
    json.number("objective", d.objective);
    json.number("max_relative_deviation", d.max_relative_deviation);
    json.number("bound", d.bound);
    json.number("gap", d.objective - d.bound);
    json.integer("nodes", d.nodes);
    json.integer("pivots", d.pivots);
    json.integer("components", d.components);
    json.integer("zero_segments", d.zero_segments);
    json.begin_array("transition_blocks");
    for (int32_t b : d.transition_blocks) json.integer(nullptr, b);
    json.end_array();
    json.end_object();
}

// Design §7's "mesh" object, then how the mesh came: its grids, the smoother's sweeps, the
// quads that were inverted by the transfinite grids and untangled, and the collapses undone
// (sound_collapses.hpp); then the contract's figures (design §10, quad/mesh_contract.hpp),
// lengths in the metric (1: a target size), min_vertex_metric_distance null where no two
// vertices joined by no edge come near.
void write_mesh(const QuadMesh& m, JsonWriter& json) {
    json.begin_object("mesh");
    json.integer("quads", m.quad_count());
    json.integer("vertices", int64_t(m.vertices.size()));
    json.integer("irregular_vertices", m.quality.irregular_vertices);
    json.number("min_scaled_jacobian", m.quality.min_scaled_jacobian);
    json.number("mean_scaled_jacobian", m.quality.mean_scaled_jacobian);
    json.integer("inverted", m.quality.inverted);
    json.integer("grids", int64_t(m.grids.size()));
    json.integer("smoothing_sweeps", m.smoothing_sweeps);
    json.integer("untangled", m.untangled);
    json.integer("restored_arcs", m.restored_arcs);
    json.integer("repair_rounds", m.repair_rounds);
    const MeshFigures& f = m.figures;
    json.number("min_edge_metric_length", f.min_edge_metric_length);
    json.number("min_vertex_metric_distance", f.min_vertex_metric_distance);
    json.number("max_neighbour_area_ratio", f.max_neighbour_area_ratio);
    json.number("max_edge_ratio", f.max_edge_ratio);
    json.number("edge_metric_length_p05", f.edge_length_p05);
    json.number("edge_metric_length_p50", f.edge_length_p50);
    json.number("edge_metric_length_p95", f.edge_length_p95);
    json.number("edge_share_near_target", f.edge_share_near_target);
    json.end_object();
}

}  // namespace

void write_report(const RunSummary& run, std::pmr::string& out) {
    const Domain& d = *run.domain;
    JsonWriter json(out);
    json.begin_object();
    json.string("crossblock_version", kVersionString);
    json.string("input", d.name);
    json.string("status", "ok");

    int32_t holes = int32_t(d.loops.size()) - 1;
    json.begin_object("geometry");
    if (d.is_surface()) {
        write_surface_counts(*d.surface, json);
    } else {
        json.integer("loops", int64_t(d.loops.size()));
        json.integer("holes", holes);
        json.integer("features", int64_t(d.features.size()));
        json.integer("corners", int64_t(d.corners.size()));
        json.integer("metric_samples", int64_t(d.metric.size()));
    }
    json.number("area", d.area);
    json.number("target_size", run.target_size);
    json.number("w1", run.w1);
    json.number("w2", run.w2);
    write_part_names(d, json, out.get_allocator().resource());
    write_grades(d, json);
    write_layers(d, json);
    json.end_object();
    if (d.is_surface()) write_surface(*d.surface, json);

    if (run.trimesh) {
        TriMeshQuality q = measure_quality(*run.trimesh);
        json.begin_object("triangulation");
        json.integer("vertices", run.trimesh->vertex_count());
        json.integer("triangles", run.trimesh->triangle_count());
        json.number("min_angle_deg", q.min_angle_deg);
        json.number("max_angle_deg", q.max_angle_deg);
        json.number("area", q.area);
        json.end_object();
    }

    if (run.field) write_field(*run.trimesh, *run.field, json);
    if (run.layout) write_layout(*run.layout, json);
    if (run.divisions) write_divisions(*run.divisions, json);
    if (run.quads) write_mesh(*run.quads, json);

    json.begin_object("timings_ms");
    json.number("parse", d.parse_ms);
    if (run.trimesh) json.number("triangulate", run.triangulate_ms);
    if (run.field) json.number("field", run.field_ms);
    if (run.layout) json.number("layout", run.layout_ms);
    if (run.divisions) json.number("divisions", run.divisions_ms);
    if (run.quads) json.number("mesh", run.mesh_ms);
    json.number("total", run.total_ms);
    json.end_object();

    json.begin_object("memory");
    json.integer("arena_peak_bytes", int64_t(run.arena_peak_bytes));
    json.end_object();
    json.end_object();
    out += '\n';
}

}  // namespace crossblock
