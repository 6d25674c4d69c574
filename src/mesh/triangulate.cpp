// The triangulate stage's driver: input graph, Delaunay triangulation, segment recovery, exterior removal, refinement, then the TriMesh (paper §4.5).
#include "mesh/triangulate.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/failure.hpp"
#include "mesh/curvature_size.hpp"
#include "mesh/locality.hpp"
#include "mesh/work_mesh.hpp"

namespace crossblock {

namespace {

// Moves the working mesh into the output: drops the box corners and the free triangle slots,
// turns edge handles into triangle indices and segments into loop/feature tags, and undoes the
// working scale (a power of two, so input points come back bit for bit).
void emit(tri::WorkMesh& m, double scale, TriMesh& out) {
    const int32_t box = m.box_first;
    const int32_t slots = m.slots();
    Vector<int32_t>& remap = m.mark;
    int32_t count = 0;
    for (int32_t t = 0; t < slots; ++t) remap[std::size_t(t)] = m.alive(t) ? count++ : -1;
    // Tags first, while the vertex numbers still match the segments'.
    out.edge_tags.resize(3 * std::size_t(count));
    for (int32_t t = 0; t < slots; ++t) {
        const int32_t d = remap[std::size_t(t)];
        if (d < 0) continue;
        for (int32_t i = 0; i < 3; ++i) {
            const int32_t h = 3 * t + i;
            out.edge_tags[3 * std::size_t(d) + std::size_t(i)] =
                m.constrained(h) ? m.segments[std::size_t(m.segment_of(m.origin(h), m.dest(h)))].owner : kNoTag;
        }
    }
    // Then triangles and neighbours compacted in place: slot d <= t, so nothing unread is overwritten.
    for (int32_t t = 0; t < slots; ++t) {
        const int32_t d = remap[std::size_t(t)];
        if (d < 0) continue;
        for (int32_t i = 0; i < 3; ++i) {
            const std::size_t from = 3 * std::size_t(t) + std::size_t(i), to = 3 * std::size_t(d) + std::size_t(i);
            const int32_t v = m.tv[from];
            m.tv[to] = v < box ? v : v - 4;
            const int32_t g = m.tn[from] >> 1;
            m.tn[to] = g < 0 ? -1 : remap[std::size_t(g / 3)];
        }
    }
    m.tv.resize(3 * std::size_t(count));
    m.tn.resize(3 * std::size_t(count));
    out.triangles = std::move(m.tv);
    out.neighbours = std::move(m.tn);

    const Vector<int32_t>& input_owner = m.input_owner;
    const int32_t n_in = m.input_count;
    const std::size_t nv = m.xy.size();
    // Vertices: [0, n_in) inputs, [box, box + 4) the box, then refinement's.
    for (std::size_t v = std::size_t(box) + 4; v < nv; ++v) {
        std::size_t to = v - 4;
        m.xy[to] = m.xy[v];
        m.flags[to] = m.flags[v];
        m.vseg[to] = m.vseg[v];
    }
    m.xy.resize(nv - 4);
    m.flags.resize(nv - 4);
    m.vseg.resize(nv - 4);
    const double inverse = 1 / scale;
    for (std::size_t v = 0; v < m.xy.size(); ++v) {
        m.xy[v] = inverse * m.xy[v];
        m.flags[v] = uint8_t(m.flags[v] & ~tri::kVertexAcute);
        int32_t s = m.vseg[v];
        m.vseg[v] = int32_t(v) < n_in ? input_owner[v] : s >= 0 ? m.segments[std::size_t(s)].owner : kNoTag;
    }

    out.vertices = std::move(m.xy);
    out.vertex_flags = std::move(m.flags);
    out.vertex_owner = std::move(m.vseg);
}

}  // namespace

TriMesh triangulate(const Domain& domain, const Metric& metric, const TriangulateOptions& options,
                    std::pmr::memory_resource* memory) {
    if (!domain.validated)
        throw Failure(Status::usage, {}, "triangulate: the domain is not validated");
    if (!(options.min_angle_deg > 0 && options.min_angle_deg < 60))
        throw Failure(Status::usage, {}, "triangulate: the minimum angle must be in (0, 60) degrees");
    if (options.max_vertices < 3)
        throw Failure(Status::usage, {}, "triangulate: the vertex budget must be at least 3");

    tri::Progress progress(options);
    progress.report(0);
    TriMesh out(memory);
    tri::WorkMesh m(memory);
    const double scale = tri::build_input(m, domain, out.input_vertices);
    if (int64_t(m.input_count) > options.max_vertices)
        fail(Status::limit, {}, "triangulate: the input alone has %d vertices, over the budget of %lld",
             int(m.input_count), static_cast<long long>(options.max_vertices));
    const std::pmr::vector<double> caps = curvature_sizes(domain, scale, memory);
    const tri::SizeField size(metric, scale, caps);
    const double area = domain.area * scale * scale;

    // The triangulation of the input points: about 2 triangles a point (refine reserves the rest).
    m.reserve(std::size_t(m.input_count) + 8, 2 * std::size_t(m.input_count) + 8);

    tri::triangulate_points(m);
    progress.report(0.04);
    tri::recover_segments(m);
    tri::classify_input_angles(m);
    tri::remove_exterior(m);
    progress.report(0.1);
    if (options.refine) tri::refine(m, size, options, progress, area);
    const int32_t inputs = m.input_count;
    emit(m, scale, out);
    order_for_locality(out, inputs, memory);
    progress.report(1);
    return out;
}

}  // namespace crossblock
