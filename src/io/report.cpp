// The JSON report of a run (design §7).
#include "io/report.hpp"

#include "core/version.hpp"
#include "io/json.hpp"
#include "mesh/quality.hpp"

namespace crossblock {

void write_report(const RunSummary& run, std::pmr::string& out) {
    const Domain& d = *run.domain;
    JsonWriter json(out);
    json.begin_object();
    json.string("crossblock_version", kVersionString);
    json.string("input", d.name);
    json.string("status", "ok");

    int32_t holes = int32_t(d.loops.size()) - 1;
    json.begin_object("geometry");
    json.integer("loops", int64_t(d.loops.size()));
    json.integer("holes", holes);
    json.integer("features", int64_t(d.features.size()));
    json.integer("corners", int64_t(d.corners.size()));
    json.integer("metric_samples", int64_t(d.metric.size()));
    json.number("area", d.area);
    json.number("target_size", run.target_size);
    json.number("w1", run.w1);
    json.number("w2", run.w2);
    json.end_object();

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

    json.begin_object("timings_ms");
    json.number("parse", d.parse_ms);
    if (run.trimesh) json.number("triangulate", run.triangulate_ms);
    json.number("total", run.total_ms);
    json.end_object();

    json.begin_object("memory");
    json.integer("arena_peak_bytes", int64_t(run.arena_peak_bytes));
    json.end_object();
    json.end_object();
    out += '\n';
}

}  // namespace crossblock
