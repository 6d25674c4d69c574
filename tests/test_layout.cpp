// Tests of the layout stage's graph, faces, blocks and super-blocks (paper §5, §7, Fig. 20): known shapes with synthetic straight separatrices, T-junctions, an invalid five-cornered face, and a property over random rectilinear domains.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory_resource>
#include <optional>
#include <string>
#include <vector>

#include "core/failure.hpp"
#include "counting_resource.hpp"
#include "domains.hpp"
#include "field/cross_field.hpp"
#include "geometry/domain.hpp"
#include "geometry/metric.hpp"
#include "geometry/parse.hpp"
#include "layout/build_layout.hpp"
#include "layout/layout.hpp"
#include "layout/separatrices.hpp"
#include "mesh/triangulate.hpp"

using crossblock::CrossField;
using crossblock::Domain;
using crossblock::Failure;
using crossblock::Layout;
using crossblock::LayoutBlock;
using crossblock::NodeKind;
using crossblock::Separatrices;
using crossblock::Separatrix;
using crossblock::SeparatrixEnd;
using crossblock::SeparatrixSource;
using crossblock::Status;
using crossblock::TriMesh;
using crossblock::Vec2;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string read_text_file(const char* path) {
    std::string out;
    if (FILE* f = std::fopen(path, "rb")) {
        char buffer[4096];
        std::size_t n;
        while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) out.append(buffer, n);
        std::fclose(f);
    }
    return out;
}

// Domain, mesh and field of a text, on one arena.
struct Pipeline {
    std::pmr::monotonic_buffer_resource arena;
    Domain domain{&arena};
    std::optional<TriMesh> mesh;
    std::optional<CrossField> field;

    explicit Pipeline(const std::string& text, double size = 0) {
        domain.name = "t.cbg";
        crossblock::parse_cbg(domain, text.data(), text.size());
        crossblock::validate_domain(domain);
        crossblock::Metric metric(domain, size);
        mesh.emplace(crossblock::triangulate(domain, metric, crossblock::TriangulateOptions{}, &arena));
        field.emplace(crossblock::compute_cross_field(domain, *mesh, metric, crossblock::FieldOptions{}, &arena));
    }
};

// --- a synthetic tracer: straight lines to the first loop or feature edge, or to a line
// traced before (a T-junction) ---

struct StraightTracer {
    const Pipeline& p;
    Separatrices out;
    explicit StraightTracer(const Pipeline& pipeline, std::pmr::memory_resource* m) : p(pipeline), out(m) {}

    // From field corner `corner` (or from point `from` for a singularity) along direction d.
    void trace(SeparatrixSource source, int32_t index, Vec2 from, Vec2 d) {
        // A line that already arrived here head-on covers this one.
        for (const Separatrix& s : out.lines) {
            Vec2 e = s.points.back() - s.points.front();
            if (s.points.back() == from && crossblock::cross(e, d) == 0 && crossblock::dot(e, d) < 0) return;
        }
        const crossblock::MeshEdges& edges = p.field->edges;
        const double tiny = 1e-12;
        double best = HUGE_VAL;
        SeparatrixEnd end = SeparatrixEnd::boundary;
        int32_t ref = -1;
        double param = 0;
        auto consider = [&](Vec2 a, Vec2 b, SeparatrixEnd kind, int32_t r) {
            double denom = crossblock::cross(d, b - a);
            if (denom == 0) return;
            double s = crossblock::cross(a - from, b - a) / denom;
            double t = crossblock::cross(a - from, d) / denom;
            if (!(s > tiny) || t < 0 || t > 1 || !(s < best)) return;
            best = s;
            end = kind;
            ref = r;
            param = t;
        };
        for (int32_t e = 0; e < edges.edge_count(); ++e) {
            if (!crossblock::edge_is_cut(edges.edge_tags[std::size_t(e)])) continue;
            consider(p.mesh->vertices[std::size_t(edges.edge_vertices[2 * std::size_t(e)])],
                     p.mesh->vertices[std::size_t(edges.edge_vertices[2 * std::size_t(e) + 1])],
                     SeparatrixEnd::boundary, e);
        }
        for (int32_t l = 0; l < int32_t(out.lines.size()); ++l)
            consider(out.lines[std::size_t(l)].points[0], out.lines[std::size_t(l)].points[1], SeparatrixEnd::t_junction, l);
        REQUIRE(ref >= 0);
        Separatrix s(out.lines.get_allocator().resource());
        s.source = source;
        s.source_index = index;
        s.direction = std::atan2(d.y, d.x);
        s.end = end;
        s.end_ref = ref;
        s.end_segment = end == SeparatrixEnd::t_junction ? 0 : -1;
        s.end_param = param;
        s.points.push_back(from);
        s.points.push_back(from + best * d);
        s.length = best * std::hypot(d.x, d.y);
        if (end == SeparatrixEnd::t_junction) ++out.t_junctions;
        out.lines.push_back(std::move(s));
    }

    // The n - 1 directions into corner c's fan, a quarter turn apart from its first edge.
    void trace_fan(int32_t c) {
        const crossblock::FieldCorner& fc = p.field->corners[std::size_t(c)];
        for (int32_t k = 1; k < fc.n; ++k) {
            double a = fc.start + k * kPi / 2;
            Vec2 d{std::cos(a), std::sin(a)};
            // Snap to the axes where the fan is axis-aligned, so that the lines stay straight.
            if (std::fabs(d.x) < 1e-12) d = {0, d.y > 0 ? 1.0 : -1.0};
            if (std::fabs(d.y) < 1e-12) d = {d.x > 0 ? 1.0 : -1.0, 0};
            trace(SeparatrixSource::corner, c, p.mesh->vertices[std::size_t(fc.vertex)], d);
        }
    }

    // Both directions of every 270-degree corner: along its incoming edge and back along its
    // outgoing one, in corner order.
    void trace_reentrant_corners() {
        for (int32_t c = 0; c < int32_t(p.field->corners.size()); ++c) {
            const crossblock::FieldCorner& fc = p.field->corners[std::size_t(c)];
            if (fc.n != 3 || fc.domain_corner < 0) continue;
            const crossblock::Corner& dc = p.domain.corners[std::size_t(fc.domain_corner)];
            const auto& pts = p.domain.loops[std::size_t(dc.loop)].points;
            const std::size_t n = pts.size(), i = std::size_t(dc.vertex);
            Vec2 at = pts[i], prev = pts[(i + n - 1) % n], next = pts[(i + 1) % n];
            Vec2 din = at - prev, dout = next - at;
            trace(SeparatrixSource::corner, c, p.mesh->vertices[std::size_t(fc.vertex)],
                  (1 / std::hypot(din.x, din.y)) * din);
            trace(SeparatrixSource::corner, c, p.mesh->vertices[std::size_t(fc.vertex)],
                  (-1 / std::hypot(dout.x, dout.y)) * dout);
        }
    }
};

Layout run(Pipeline& p, const Separatrices& lines) {
    Separatrices copy(&p.arena);
    for (const Separatrix& l : lines.lines) {
        // Not the implicit copy: that would give the points the default resource.
        Separatrix c(&p.arena);
        c.source = l.source;
        c.source_index = l.source_index;
        c.direction = l.direction;
        c.end = l.end;
        c.end_ref = l.end_ref;
        c.end_segment = l.end_segment;
        c.end_param = l.end_param;
        c.points.assign(l.points.begin(), l.points.end());
        c.length = l.length;
        copy.lines.push_back(std::move(c));
    }
    copy.t_junctions = lines.t_junctions;
    return crossblock::build_layout(p.domain, *p.mesh, *p.field, std::move(copy), &p.arena);
}

// Everything a block promises: four distinct corners where sides begin, sides in order,
// consecutive arcs meeting at nodes, positive area. Returns the sum of the areas.
double check_blocks(const Layout& layout) {
    double total = 0;
    for (const LayoutBlock& b : layout.blocks) {
        CHECK(b.count >= 4);
        CHECK(b.side_start[0] == 0);
        CHECK(b.side_start[4] == b.count);
        for (int s = 0; s < 4; ++s) CHECK(b.side_start[s] < b.side_start[s + 1]);
        for (int s = 0; s < 4; ++s)
            for (int t = s + 1; t < 4; ++t) CHECK(b.corners[s] != b.corners[t]);
        int32_t lowest = b.corners[0];
        for (int s = 1; s < 4; ++s) CHECK(b.corners[s] > lowest);
        auto origin = [&](int32_t e) {
            const auto& a = layout.arcs[std::size_t(e >> 1)];
            return (e & 1) ? a.to : a.from;
        };
        auto target = [&](int32_t e) {
            const auto& a = layout.arcs[std::size_t(e >> 1)];
            return (e & 1) ? a.from : a.to;
        };
        for (int32_t i = 0; i < b.count; ++i) {
            int32_t e = layout.block_arcs[std::size_t(b.first + i)];
            int32_t f = layout.block_arcs[std::size_t(b.first + (i + 1) % b.count)];
            CHECK(target(e) == origin(f));
        }
        for (int s = 0; s < 4; ++s)
            CHECK(origin(layout.block_arcs[std::size_t(b.first + b.side_start[s])]) == b.corners[s]);
        CHECK(b.area > 0);
        total += b.area;
    }
    return total;
}

// Merging leaves no landing or T-junction node between just two pieces of one loop or one
// separatrix: such a node disappears and its two arcs become one.
void check_no_stale_nodes(const Layout& layout) {
    for (std::size_t n = 0; n < layout.nodes.size(); ++n) {
        if (layout.nodes[n].kind != NodeKind::landing && layout.nodes[n].kind != NodeKind::t_junction) continue;
        std::vector<std::size_t> at;
        for (std::size_t a = 0; a < layout.arcs.size(); ++a) {
            if (layout.arcs[a].from == int32_t(n)) at.push_back(a);
            if (layout.arcs[a].to == int32_t(n)) at.push_back(a);
        }
        CHECK(at.size() >= 2);
        if (at.size() == 2)
            CHECK_FALSE((layout.arcs[at[0]].kind == layout.arcs[at[1]].kind &&
                         layout.arcs[at[0]].ref == layout.arcs[at[1]].ref));
    }
}

// Nodes strictly inside a block's sides (not its corners).
int32_t side_vertices(const Layout& layout, const LayoutBlock& b, NodeKind kind) {
    int32_t count = 0;
    for (int32_t i = 0; i < b.count; ++i) {
        bool corner = false;
        for (int s = 0; s < 4; ++s) corner |= b.side_start[s] == i;
        int32_t e = layout.block_arcs[std::size_t(b.first + i)];
        const auto& a = layout.arcs[std::size_t(e >> 1)];
        int32_t n = (e & 1) ? a.to : a.from;
        if (!corner && layout.nodes[std::size_t(n)].kind == kind) ++count;
    }
    return count;
}

std::string rect_text(const cbtest::DomainSpec& s) { return cbtest::render_cbg(s); }

}  // namespace

TEST_CASE("layout: the unit square without separatrices is one block of area 1") {
    Pipeline p("crossblock 1\nsize 0.1\nrect 0 0 1 1\n");
    REQUIRE(p.field->corners.size() == 4);
    Separatrices none(&p.arena);
    Layout layout = run(p, none);
    CHECK(layout.blocks_valid);
    REQUIRE(layout.blocks.size() == 1);
    CHECK(layout.nodes.size() == 4);
    CHECK(layout.arcs.size() == 4);
    CHECK(layout.merged_arcs == 0);
    CHECK(layout.blocks[0].count == 4);
    CHECK(layout.blocks[0].corners[0] == 0);
    CHECK(std::fabs(layout.blocks[0].area - 1) < 1e-12);
    CHECK(std::fabs(check_blocks(layout) - 1) < 1e-12);
}

TEST_CASE("layout: the L-shape's two separatrices make three faces, merged into two blocks") {
    Pipeline p(read_text_file("examples/geometries/lshape.cbg"));
    StraightTracer tracer(p, &p.arena);
    tracer.trace_reentrant_corners();
    REQUIRE(tracer.out.lines.size() == 2);
    for (const Separatrix& s : tracer.out.lines) CHECK(s.end == SeparatrixEnd::boundary);
    Layout layout = run(p, tracer.out);
    CHECK(layout.blocks_valid);
    CHECK(layout.merged_arcs == 1);
    CHECK(layout.blocks.size() + std::size_t(layout.merged_arcs) == 3);
    CHECK(layout.blocks.size() == 2);
    CHECK(std::fabs(check_blocks(layout) - 3) < 1e-12);
    // The merged block is a 1 x 2 rectangle with the re-entrant corner as a side vertex.
    int32_t with_side_corner = 0;
    for (const LayoutBlock& b : layout.blocks) with_side_corner += side_vertices(layout, b, NodeKind::corner);
    CHECK(with_side_corner == 1);
    CHECK(layout.nodes.size() == 7);  // six corners, the surviving separatrix's landing
    check_no_stale_nodes(layout);
}

TEST_CASE("layout: a square with a square hole: eight blocks, merged into four") {
    Pipeline p("crossblock 1\nsize 0.1\nrect 0 0 3 3\nloop\n p 1 1\n p 2 1\n p 2 2\n p 1 2\nend\n");
    int32_t reentrant = 0;
    for (const auto& c : p.field->corners) reentrant += c.n == 3;
    REQUIRE(reentrant == 4);
    StraightTracer tracer(p, &p.arena);
    tracer.trace_reentrant_corners();
    REQUIRE(tracer.out.lines.size() == 8);
    Layout layout = run(p, tracer.out);
    CHECK(layout.blocks_valid);
    CHECK(layout.blocks.size() + std::size_t(layout.merged_arcs) == 8);
    CHECK(layout.blocks.size() == 4);
    CHECK(std::fabs(check_blocks(layout) - 8) < 1e-12);
    // A pinwheel of four 2 x 1 blocks: eight corners and the four surviving landings.
    for (const LayoutBlock& b : layout.blocks) CHECK(std::fabs(b.area - 2) < 1e-12);
    CHECK(layout.nodes.size() == 12);
    check_no_stale_nodes(layout);
}

TEST_CASE("layout: a separatrix stopping on another makes a T-junction, a side vertex of a block") {
    // Hole B's north separatrix from (3, 1.5) is traced before hole A's east one from (2, 2),
    // which therefore stops on it at (3, 2).
    Pipeline p("crossblock 1\nsize 0.2\nrect 0 0 5 3\n"
               "loop\n p 3 0.5\n p 3.5 0.5\n p 3.5 1.5\n p 3 1.5\nend\n"
               "loop\n p 1 1\n p 2 1\n p 2 2\n p 1 2\nend\n");
    StraightTracer tracer(p, &p.arena);
    tracer.trace_reentrant_corners();
    REQUIRE(tracer.out.lines.size() >= 14);
    CHECK(tracer.out.t_junctions >= 1);
    Layout layout = run(p, tracer.out);
    CHECK(layout.blocks_valid);
    CHECK(std::fabs(check_blocks(layout) - p.domain.area) <= 1e-9 * p.domain.area);
    int32_t t_nodes = 0, t_sides = 0;
    for (const auto& n : layout.nodes) t_nodes += n.kind == NodeKind::t_junction;
    for (const LayoutBlock& b : layout.blocks) t_sides += side_vertices(layout, b, NodeKind::t_junction);
    CHECK(t_nodes >= 1);
    CHECK(t_sides >= 1);
}

TEST_CASE("layout: a feature is one arc, its ends send three separatrices each, and no block merges across it") {
    Pipeline p("crossblock 1\nsize 0.1\nrect 0 0 2 2\nfeature\n p 0.5 1\n p 1 1\n p 1.5 1\nend\n");
    StraightTracer tracer(p, &p.arena);
    int32_t ends = 0;
    for (int32_t c = 0; c < int32_t(p.field->corners.size()); ++c)
        if (p.field->corners[std::size_t(c)].n == 4) {
            ++ends;
            tracer.trace_fan(c);
        }
    REQUIRE(ends == 2);
    REQUIRE(tracer.out.lines.size() == 6);
    Layout layout = run(p, tracer.out);
    CHECK(layout.blocks_valid);
    int32_t feature_arcs = 0;
    for (const auto& a : layout.arcs) feature_arcs += a.kind == crossblock::ArcKind::feature;
    CHECK(feature_arcs == 1);
    // Six faces; the vertical separatrices go (each pair of faces beside one makes a
    // rectangle), the horizontal ones and the feature stay: two 2 x 1 blocks, the feature in
    // the side of each.
    CHECK(layout.merged_arcs == 4);
    REQUIRE(layout.blocks.size() == 2);
    CHECK(std::fabs(check_blocks(layout) - 4) < 1e-12);
    for (const LayoutBlock& b : layout.blocks) {
        CHECK(std::fabs(b.area - 2) < 1e-12);
        int32_t on_feature = 0;
        for (int32_t i = 0; i < b.count; ++i)
            on_feature += layout.arcs[std::size_t(layout.block_arcs[std::size_t(b.first + i)] >> 1)].kind ==
                          crossblock::ArcKind::feature;
        CHECK(on_feature == 1);
    }
}

TEST_CASE("layout: a five-cornered face is an error naming it") {
    // A regular pentagon: every corner 108 degrees, so five corners and no separatrix.
    std::string text = "crossblock 1\nsize 0.1\nloop\n";
    for (int i = 0; i < 5; ++i) {
        char line[96];
        std::snprintf(line, sizeof line, " p %.17g %.17g\n", std::cos(2 * kPi * i / 5 + 0.3), std::sin(2 * kPi * i / 5 + 0.3));
        text += line;
    }
    text += "end\n";
    Pipeline p(text);
    Separatrices none(&p.arena);
    bool threw = false;
    try {
        run(p, none);
    } catch (const Failure& f) {
        threw = true;
        CHECK(f.status() == Status::stage);
        std::string m = f.message();
        CHECK(m.find("block 0") != std::string::npos);
        CHECK(m.find("5 corners") != std::string::npos);
        double x = 9, y = 9;
        std::size_t at = m.find("inside it (");
        REQUIRE(at != std::string::npos);
        CHECK(std::sscanf(m.c_str() + at, "inside it (%lf, %lf)", &x, &y) == 2);
        CHECK(std::hypot(x, y) < std::cos(kPi / 5));  // inside the pentagon's inscribed circle
    }
    CHECK(threw);

    // The L-shape without its separatrices: five corners and a 270-degree turn.
    Pipeline l(read_text_file("examples/geometries/lshape.cbg"));
    Separatrices none_l(&l.arena);
    std::string message;
    try {
        run(l, none_l);
    } catch (const Failure& f) {
        message = f.message();
    }
    CHECK(message.find("5 corners, 1 other turns") != std::string::npos);
}

TEST_CASE("layout: a hole no separatrix reaches makes its face not simply connected, a hole without a node is an error") {
    const char* text = "crossblock 1\nsize 0.1\nrect 0 0 3 3\nloop\n p 1 1\n p 2 1\n p 2 2\n p 1 2\nend\n";
    {
        Pipeline p(text);
        Separatrices none(&p.arena);
        std::string message;
        try {
            run(p, none);
        } catch (const Failure& f) {
            CHECK(f.status() == Status::stage);
            message = f.message();
        }
        // The outer face has its four corners: only the hole makes it invalid.
        CHECK(message.find("4 corners, 0 other turns, not simply connected") != std::string::npos);
    }
    {
        Pipeline p(text);
        auto& corners = p.field->corners;
        for (std::size_t c = corners.size(); c-- > 0;)
            if (p.mesh->vertex_owner[std::size_t(corners[c].vertex)] == crossblock::loop_tag(1))
                corners.erase(corners.begin() + std::ptrdiff_t(c));
        REQUIRE(corners.size() == 4);
        Separatrices none(&p.arena);
        std::string message;
        try {
            run(p, none);
        } catch (const Failure& f) {
            CHECK(f.status() == Status::stage);
            message = f.message();
        }
        CHECK(message.find("loop 1 has no corner") != std::string::npos);
    }
}

TEST_CASE("layout: random rectilinear domains split at their re-entrant corners give valid blocks, deterministically") {
    int32_t blocks = 0, merged = 0, t_junctions = 0;
    for (uint64_t seed = 1; seed <= 100; ++seed) {
        cbtest::Rng rng(seed * 7919);
        cbtest::DomainSpec spec = cbtest::random_rect_domain(rng);
        spec.size = 0;
        Pipeline p(rect_text(spec), 0.5);
        StraightTracer tracer(p, &p.arena);
        tracer.trace_reentrant_corners();
        t_junctions += tracer.out.t_junctions;
        CAPTURE(seed);
        std::optional<Layout> a, b;
        {
            cbtest::DefaultResourceGuard guard;
            a.emplace(run(p, tracer.out));
            b.emplace(run(p, tracer.out));
        }
        CHECK(a->blocks_valid);
        const double area = double(cbtest::spec_area_ld(spec));
        CHECK(std::fabs(check_blocks(*a) - area) <= 1e-9 * area);
        check_no_stale_nodes(*a);
        blocks += int32_t(a->blocks.size());
        merged += a->merged_arcs;
        // Deterministic: the same input, the same layout bit for bit.
        CHECK(a->nodes.size() == b->nodes.size());
        CHECK(a->arcs.size() == b->arcs.size());
        CHECK(a->points.size() == b->points.size());
        CHECK(a->blocks.size() == b->blocks.size());
        CHECK(a->block_arcs.size() == b->block_arcs.size());
        CHECK(a->merged_arcs == b->merged_arcs);
        if (a->points.size() == b->points.size())
            CHECK(std::memcmp(a->points.data(), b->points.data(), a->points.size() * sizeof(Vec2)) == 0);
        if (a->block_arcs.size() == b->block_arcs.size())
            CHECK(std::equal(a->block_arcs.begin(), a->block_arcs.end(), b->block_arcs.begin()));
        if (a->blocks.size() == b->blocks.size())
            for (std::size_t i = 0; i < a->blocks.size(); ++i) {
                CHECK(a->blocks[i].first == b->blocks[i].first);
                CHECK(std::memcmp(a->blocks[i].corners, b->blocks[i].corners, sizeof a->blocks[i].corners) == 0);
                CHECK(a->blocks[i].area == b->blocks[i].area);
            }
    }
    MESSAGE("100 rectilinear domains: " << blocks << " blocks after " << merged << " merges, " << t_junctions
                                        << " T-junctions");
    CHECK(blocks > 100);
    CHECK(merged > 0);
    CHECK(t_junctions > 0);
}
