// The mesh stage (design §1, §7, paper Fig. 21, 22): shared arc points by metric length, collapses by union-find, transfinite grids per block, the six-patch transition template.
#include "quad/mesh_stage.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/failure.hpp"
#include "quad/quad_smooth.hpp"

namespace crossblock {

namespace {

double distance(Vec2 a, Vec2 b) { return std::hypot(b.x - a.x, b.y - a.y); }

// spread_landings: the spacing (target sizes) a landing's short arc is given, the room (target
// sizes) below which an arc counts as short, and how far into either arc a landing may go.
constexpr double kSpreadSpacing = 0.3;
constexpr double kSpreadReach = 1.0;
constexpr double kSpreadStay = 0.9;

int32_t find_root(std::pmr::vector<int32_t>& parent, int32_t v) {
    while (parent[std::size_t(v)] != v) {
        parent[std::size_t(v)] = parent[std::size_t(parent[std::size_t(v)])];
        v = parent[std::size_t(v)];
    }
    return v;
}

// The smaller index becomes the root, so the result does not depend on the order of unions.
void unite(std::pmr::vector<int32_t>& parent, int32_t a, int32_t b) {
    a = find_root(parent, a);
    b = find_root(parent, b);
    if (a == b) return;
    if (a < b) std::swap(a, b);
    parent[std::size_t(a)] = b;
}

// A block side as mesh vertices from its first corner to its last: divisions + 1 of them.
struct SideRun {
    const int32_t* v = nullptr;
    int32_t divisions = 0;
    int32_t at(int32_t k) const { return v[k]; }
};

class MeshBuilder {
public:
    MeshBuilder(const Layout& layout, const Divisions& divisions, const Metric& metric, std::pmr::memory_resource* memory)
        : layout_(layout), divisions_(divisions), metric_(metric), memory_(memory), proto_at_(memory), proto_kind_(memory),
          proto_ref_(memory), arc_first_(memory), parent_(memory), final_id_(memory), lengths_(memory),
          slide_arcs_(memory), extend_(memory), arc_length_(memory),
          side_(4, memory), rotated_(4, memory), line_(11, memory) {}

    QuadMesh build() {
        check_sizes();
        place_proto_vertices();
        identify_collapses();
        QuadMesh mesh(memory_);
        const std::size_t added = reserve_grids(mesh);
        merge_into(mesh, added);
        mesh.node_vertex.assign(final_id_.begin(), final_id_.begin() + std::ptrdiff_t(layout_.nodes.size()));
        record_arc_vertices(mesh);
        for (int32_t b = 0; b < int32_t(layout_.blocks.size()); ++b) mesh_block(mesh, b);
        return mesh;
    }

private:
    void check_sizes() const {
        if (divisions_.n.size() != layout_.arcs.size() || divisions_.transition.size() != layout_.blocks.size())
            fail(Status::stage, {}, "mesh: the divisions (%zu arcs, %zu blocks) are not of this layout (%zu arcs, %zu blocks)",
                 divisions_.n.size(), divisions_.transition.size(), layout_.arcs.size(), layout_.blocks.size());
    }

    int32_t arc_n(int32_t arc) const { return divisions_.n[std::size_t(arc)]; }

    // Point k (0..n) of an arc run from `from` to `to`, as a proto vertex.
    int32_t arc_vertex(int32_t arc, int32_t k) const {
        const LayoutArc& a = layout_.arcs[std::size_t(arc)];
        const int32_t n = arc_n(arc);
        if (k == 0) return a.from;
        if (k == n) return a.to;
        return arc_first_[std::size_t(arc)] + k - 1;
    }

    // One proto vertex per layout node, n - 1 per arc; a node on a loop or feature is fixed.
    void place_proto_vertices() {
        const std::size_t nodes = layout_.nodes.size();
        std::size_t total = nodes;
        for (std::size_t e = 0; e < layout_.arcs.size(); ++e) {
            if (divisions_.n[e] < 0) fail(Status::stage, {}, "mesh: arc %zu has %d divisions", e, divisions_.n[e]);
            total += std::size_t(std::max(divisions_.n[e] - 1, 0));
        }
        proto_at_.reserve(total);
        proto_kind_.reserve(total);
        proto_ref_.reserve(total);
        for (const LayoutNode& node : layout_.nodes) {
            proto_at_.push_back(node.at);
            proto_kind_.push_back(VertexKind::interior);
            proto_ref_.push_back(-1);
        }
        for (const LayoutArc& a : layout_.arcs)
            if (a.kind != ArcKind::interior) {
                proto_kind_[std::size_t(a.from)] = VertexKind::fixed;
                proto_kind_[std::size_t(a.to)] = VertexKind::fixed;
            }
        let_landings_slide();
        arc_length_.assign(layout_.arcs.size(), -1);
        spread_landings();
        arc_first_.resize(layout_.arcs.size());
        for (int32_t e = 0; e < int32_t(layout_.arcs.size()); ++e) {
            arc_first_[std::size_t(e)] = int32_t(proto_at_.size());
            place_arc_points(e);
        }
        parent_.resize(proto_at_.size());
        for (std::size_t v = 0; v < parent_.size(); ++v) parent_[v] = int32_t(v);
    }

    // A landing inside a loop or feature (between two of its arcs) is where a separatrix
    // happened to arrive, not a point of the input: it slides along the longer of its two
    // arcs, so that the smoother can move it off a corner or another landing it arrived
    // beside, instead of leaving a cell edge as short as the gap.
    void let_landings_slide() {
        const std::size_t nodes = layout_.nodes.size();
        std::pmr::vector<int32_t> first(nodes, -1, memory_), second(nodes, -1, memory_), count(nodes, 0, memory_);
        for (int32_t e = 0; e < int32_t(layout_.arcs.size()); ++e) {
            const LayoutArc& a = layout_.arcs[std::size_t(e)];
            if (a.kind == ArcKind::interior) continue;
            for (int32_t node : {a.from, a.to}) {
                int32_t& c = count[std::size_t(node)];
                (c == 0 ? first : second)[std::size_t(node)] = e;
                ++c;
            }
        }
        slide_arcs_.assign(2 * nodes, -1);
        for (std::size_t v = 0; v < nodes; ++v) {
            if (layout_.nodes[v].kind != NodeKind::landing || count[v] != 2) continue;
            const LayoutArc& a = layout_.arcs[std::size_t(first[v])];
            const LayoutArc& b = layout_.arcs[std::size_t(second[v])];
            if (a.kind != b.kind || a.ref != b.ref || first[v] == second[v]) continue;
            if (arc_n(first[v]) == 0 || arc_n(second[v]) == 0) continue;
            const int32_t along = divisions_.target[std::size_t(first[v])] >= divisions_.target[std::size_t(second[v])]
                                      ? first[v] : second[v];
            proto_kind_[v] = VertexKind::on_arc;
            proto_ref_[v] = along;
            slide_arcs_[2 * v] = first[v];
            slide_arcs_[2 * v + 1] = second[v];
        }
    }

    // The metric length of an arc's polyline (its plain length where that is none).
    double arc_length(int32_t arc) {
        double& length = arc_length_[std::size_t(arc)];
        if (length >= 0) return length;
        const LayoutArc& a = layout_.arcs[std::size_t(arc)];
        const Vec2* p = layout_.points.data() + a.first;
        double metric = 0, plain = 0;
        for (int32_t i = 0; i + 1 < a.count; ++i) metric += metric_.length(p[i], p[i + 1]), plain += distance(p[i], p[i + 1]);
        return length = metric > 0 ? metric : plain;
    }

    // The point of an arc's polyline a metric length `at` from its first point (clamped).
    Vec2 point_along(int32_t arc, double at) const {
        const LayoutArc& a = layout_.arcs[std::size_t(arc)];
        const Vec2* p = layout_.points.data() + a.first;
        double run = 0;
        for (int32_t i = 0; i + 1 < a.count; ++i) {
            const double piece = metric_.length(p[i], p[i + 1]);
            if (run + piece >= at && piece > 0) return p[i] + std::max(0.0, (at - run) / piece) * (p[i + 1] - p[i]);
            run += piece;
        }
        return p[a.count - 1];
    }

    // The point a metric length d from node `node` along arc `arc` (one of whose ends it is).
    Vec2 from_node(int32_t arc, int32_t node, double d) {
        return layout_.arcs[std::size_t(arc)].from == node ? point_along(arc, d) : point_along(arc, arc_length(arc) - d);
    }

    // The other loop arc of the sliding landing at `node`.
    int32_t beyond(int32_t arc, int32_t node) const {
        const int32_t a = slide_arcs_[2 * std::size_t(node)], b = slide_arcs_[2 * std::size_t(node) + 1];
        return a == arc ? b : a;
    }

    // A landing a separatrix left within a size of a corner or of another landing, on an arc
    // of more divisions than that room holds (a block side of three divisions in a fifteenth
    // of a size beside a corner, adversarial seed 423), moves along the loop away from that
    // end until the short arc's spacing is kSpreadSpacing, or both arcs' spacings are equal if
    // that is nearer: design §10 wants no layout node that close where the divisions do not
    // say so, and the smoother cannot slide an arc's own vertices off its polyline. Landings
    // go in node order, each with the arcs as the ones before left them (extend_), and stay
    // within their two arcs. The separatrix's vertices are free and follow in the smoothing.
    // Adversarial seeds 0-1199 keeping the contract: 1124 without, 1136 with (spacing 0.25:
    // 1131, 0.35: 1129; every short arc, not only those under a size: 1135, and the S1223 in
    // its box at 0.03 chord broke, a landing moved 6.5 sizes along its aerofoil); the first
    // generator's 300: 292, 296.
    void spread_landings() {
        extend_.assign(2 * layout_.arcs.size(), 0);
        for (int32_t v = 0; v < int32_t(layout_.nodes.size()); ++v) {
            const int32_t a = slide_arcs_[2 * std::size_t(v)], b = slide_arcs_[2 * std::size_t(v) + 1];
            if (a < 0) continue;
            const std::size_t at_a = 2 * std::size_t(a) + (layout_.arcs[std::size_t(a)].from == v ? 0 : 1);
            const std::size_t at_b = 2 * std::size_t(b) + (layout_.arcs[std::size_t(b)].from == v ? 0 : 1);
            const double far_a = extend_[at_a ^ 1], far_b = extend_[at_b ^ 1];  // what the far ends' landings did
            const double span_a = arc_length(a) + far_a, span_b = arc_length(b) + far_b;
            const double na = arc_n(a), nb = arc_n(b);
            const bool a_short = span_a / na < span_b / nb;
            if (std::min(span_a / na, span_b / nb) >= kSpreadSpacing || (a_short ? span_a : span_b) >= kSpreadReach) continue;
            const double equal = (span_a + span_b) * na / (na + nb) - span_a;  // the shift into b that evens them
            double shift = a_short ? std::min(equal, kSpreadSpacing * na - span_a) : std::max(equal, span_b - kSpreadSpacing * nb);
            shift = std::max(-kSpreadStay * (arc_length(a) + std::min(0.0, far_a)),
                             std::min(shift, kSpreadStay * (arc_length(b) + std::min(0.0, far_b))));
            extend_[at_a] += shift;
            extend_[at_b] -= shift;
            proto_at_[std::size_t(v)] = shift >= 0 ? from_node(b, v, shift) : from_node(a, v, -shift);
            proto_ref_[std::size_t(v)] = shift >= 0 ? b : a;
        }
    }

    // Points 1 .. n - 1 of an arc at equal steps of metric length along its polyline, or along
    // the span a moved landing left it (spread_landings: past an end onto the next arc of the
    // loop, each such point sliding on that arc, or short of it).
    void place_arc_points(int32_t arc) {
        const LayoutArc& a = layout_.arcs[std::size_t(arc)];
        const int32_t n = arc_n(arc);
        if (n < 2) return;
        const Vec2* p = layout_.points.data() + a.first;
        lengths_.clear();
        double total = 0;
        for (int32_t i = 0; i + 1 < a.count; ++i) {
            lengths_.push_back(metric_.length(p[i], p[i + 1]));
            total += lengths_.back();
        }
        // A polyline of no metric length (never from a valid layout): plain length instead.
        if (!(total > 0)) {
            total = 0;
            for (int32_t i = 0; i + 1 < a.count; ++i) total += lengths_[std::size_t(i)] = distance(p[i], p[i + 1]);
        }
        const VertexKind kind = a.kind == ArcKind::interior ? VertexKind::interior : VertexKind::on_arc;
        const int32_t ref = a.kind == ArcKind::interior ? -1 : arc;
        const double before = extend_.empty() ? 0 : extend_[2 * std::size_t(arc)], after = extend_.empty() ? 0 : extend_[2 * std::size_t(arc) + 1];
        const double span = total + before + after;
        int32_t piece = 0;
        double run = 0;  // metric length before piece
        for (int32_t k = 1; k < n; ++k) {
            const double wanted = span * double(k) / double(n) - before;
            if (wanted < 0 || wanted > total) {
                // Beyond an end that a landing left: on the arc past it.
                const int32_t node = wanted < 0 ? a.from : a.to, next = beyond(arc, node);
                proto_at_.push_back(from_node(next, node, wanted < 0 ? -wanted : wanted - total));
                proto_kind_.push_back(kind);
                proto_ref_.push_back(next);
                continue;
            }
            while (piece + 2 < a.count && run + lengths_[std::size_t(piece)] < wanted) run += lengths_[std::size_t(piece++)];
            const double piece_length = a.count > 1 ? lengths_[std::size_t(piece)] : 0;
            double t = piece_length > 0 ? (wanted - run) / piece_length : 0;
            t = std::min(1.0, std::max(0.0, t));
            const Vec2 q = a.count > 1 ? p[piece] + t * (p[piece + 1] - p[piece]) : p[0];
            proto_at_.push_back(q);
            proto_kind_.push_back(kind);
            proto_ref_.push_back(ref);
        }
    }

    // Side s of block b as proto vertices, its first corner first: the arcs' points in the
    // block's counter-clockwise order. An arc of no division adds no point (its ends are one).
    void side_protos(int32_t b, int32_t s, std::pmr::vector<int32_t>& out) const {
        const LayoutBlock& block = layout_.blocks[std::size_t(b)];
        out.clear();
        if (block.side_start[s] >= block.side_start[s + 1])
            fail(Status::stage, {}, "mesh: side %d of block %d has no arc", s, b);
        const int32_t first_entry = layout_.block_arcs[std::size_t(block.first + block.side_start[s])];
        const LayoutArc& first_arc = layout_.arcs[std::size_t(first_entry >> 1)];
        out.push_back((first_entry & 1) ? first_arc.to : first_arc.from);
        for (int32_t i = block.side_start[s]; i < block.side_start[s + 1]; ++i) {
            const int32_t entry = layout_.block_arcs[std::size_t(block.first + i)];
            const int32_t arc = entry >> 1, n = arc_n(arc);
            const bool reversed = entry & 1;
            for (int32_t k = 1; k <= n; ++k) out.push_back(arc_vertex(arc, reversed ? n - k : k));
        }
    }

    int32_t side_sum(int32_t b, int32_t s) const {
        const LayoutBlock& block = layout_.blocks[std::size_t(b)];
        int32_t sum = 0;
        for (int32_t i = block.side_start[s]; i < block.side_start[s + 1]; ++i)
            sum += arc_n(layout_.block_arcs[std::size_t(block.first + i)] >> 1);
        return sum;
    }

    // Fig. 22: the ends of a zero arc are one vertex, and the two long sides of a collapsed
    // block are one line of vertices, pairwise, so the blocks beyond both conform.
    void identify_collapses() {
        for (std::size_t e = 0; e < layout_.arcs.size(); ++e)
            if (divisions_.n[e] == 0) unite(parent_, layout_.arcs[e].from, layout_.arcs[e].to);
        for (int32_t b = 0; b < int32_t(layout_.blocks.size()); ++b) {
            if (divisions_.transition[std::size_t(b)]) continue;
            const int32_t ni = side_sum(b, 0), nj = side_sum(b, 1);
            if (ni != 0 && nj != 0) continue;
            const int32_t long_side = ni == 0 ? 1 : 0;
            side_protos(b, long_side, side_[0]);
            side_protos(b, long_side + 2, side_[1]);
            if (side_[0].size() != side_[1].size())
                fail(Status::stage, {}, "mesh: collapsed block %d has long sides of %zu and %zu divisions", b,
                     side_[0].size() - 1, side_[1].size() - 1);
            const std::size_t m = side_[0].size() - 1;
            for (std::size_t k = 0; k <= m; ++k) unite(parent_, side_[0][k], side_[1][m - k]);
        }
    }

    // One mesh vertex per class of proto vertices, at one member's place so that it stays on
    // the input: a corner of the input first, else the first fixed member (a landing, a
    // feature end); members sliding on one arc keep sliding on it at their mean; sliding on
    // different arcs (the two sides of a thin gap) the vertex is fixed at the first one's place.
    // Interior members alone: their mean.
    void merge_into(QuadMesh& mesh, std::size_t added) {
        const std::size_t n = proto_at_.size();
        final_id_.assign(n, -1);
        int32_t count = 0;
        for (std::size_t v = 0; v < n; ++v)
            if (find_root(parent_, int32_t(v)) == int32_t(v)) final_id_[v] = count++;
        for (std::size_t v = 0; v < n; ++v) final_id_[v] = final_id_[std::size_t(find_root(parent_, int32_t(v)))];
        struct Merge {
            Vec2 arc_sum{0, 0}, free_sum{0, 0};
            int32_t fixed = -1, on_arc = 0, free = 0, arc = -1, first_on_arc = -1, landings = 0, landing = -1, members = 0;
            bool corner = false, one_arc = true;
        };
        std::pmr::vector<Merge> merge(std::size_t(count), memory_);
        const std::size_t nodes = layout_.nodes.size();
        for (std::size_t v = 0; v < n; ++v) {
            Merge& m = merge[std::size_t(final_id_[v])];
            const Vec2 p = proto_at_[v];
            ++m.members;
            switch (proto_kind_[v]) {
                case VertexKind::fixed: {
                    const bool corner = v < nodes && layout_.nodes[v].kind == NodeKind::corner;
                    if (m.fixed < 0 || (corner && !m.corner)) m.fixed = int32_t(v), m.corner = corner;
                    break;
                }
                case VertexKind::on_arc:
                    // A sliding landing merged with other nodes (a collapse brought them onto
                    // the loop there) holds them: the class is fixed at the landing.
                    if (v < nodes) ++m.landings, m.landing = int32_t(v);
                    m.arc_sum = m.arc_sum + p, ++m.on_arc;
                    if (m.arc >= 0 && m.arc != proto_ref_[v]) m.one_arc = false;
                    if (m.first_on_arc < 0) m.first_on_arc = int32_t(v);
                    m.arc = proto_ref_[v];
                    break;
                case VertexKind::interior: m.free_sum = m.free_sum + p, ++m.free; break;
            }
        }
        const std::size_t expected = std::size_t(count) + added;
        mesh.vertices.reserve(expected);
        mesh.vertex_kind.reserve(expected);
        mesh.vertex_ref.reserve(expected);
        for (const Merge& m : merge) {
            if (m.fixed >= 0) {
                mesh.vertices.push_back(proto_at_[std::size_t(m.fixed)]);
                mesh.vertex_kind.push_back(VertexKind::fixed);
                mesh.vertex_ref.push_back(-1);
            } else if (m.landings > 0 && m.members > 1) {
                mesh.vertices.push_back(proto_at_[std::size_t(m.landing)]);
                mesh.vertex_kind.push_back(VertexKind::fixed);
                mesh.vertex_ref.push_back(-1);
            } else if (m.on_arc > 0) {
                mesh.vertices.push_back(m.one_arc ? (1.0 / m.on_arc) * m.arc_sum : proto_at_[std::size_t(m.first_on_arc)]);
                mesh.vertex_kind.push_back(m.one_arc ? VertexKind::on_arc : VertexKind::fixed);
                mesh.vertex_ref.push_back(m.one_arc ? m.arc : -1);
            } else {
                mesh.vertices.push_back((1.0 / m.free) * m.free_sum);
                mesh.vertex_kind.push_back(VertexKind::interior);
                mesh.vertex_ref.push_back(-1);
            }
        }
    }

    // Grids and quads are counted first so that their vectors grow once; returns how many
    // vertices the grids add inside the blocks (at most).
    std::size_t reserve_grids(QuadMesh& mesh) const {
        std::size_t grids = 0, quads = 0, grid_vertices = 0, interior = 0;
        for (int32_t b = 0; b < int32_t(layout_.blocks.size()); ++b) {
            int32_t a[4];
            for (int32_t s = 0; s < 4; ++s) a[s] = side_sum(b, s);
            if (divisions_.transition[std::size_t(b)]) {
                grids += 6;
                // The six patches hold at most the block's (max side + 1)^2 points each way.
                const std::size_t m = std::size_t(std::max({a[0], a[1], a[2], a[3]})) + 1;
                quads += m * m;
                grid_vertices += 6 * m * m;
                interior += m * m;
            } else if (a[0] > 0 && a[1] > 0) {
                grids += 1;
                quads += std::size_t(a[0]) * std::size_t(a[1]);
                grid_vertices += std::size_t(a[0] + 1) * std::size_t(a[1] + 1);
                interior += std::size_t(std::max(a[0] - 1, 0)) * std::size_t(std::max(a[1] - 1, 0));
            }
        }
        mesh.grids.reserve(grids);
        mesh.quads.reserve(4 * quads);
        mesh.quad_block.reserve(quads);
        mesh.quad_grid.reserve(quads);
        mesh.grid_vertices.reserve(grid_vertices);
        return interior;
    }

    void record_arc_vertices(QuadMesh& mesh) const {
        const int32_t arcs = int32_t(layout_.arcs.size());
        mesh.arc_vertex_start.reserve(std::size_t(arcs) + 1);
        std::size_t total = 0;
        for (int32_t e = 0; e < arcs; ++e) total += std::size_t(arc_n(e)) + 1;
        mesh.arc_vertices.reserve(total);
        for (int32_t e = 0; e < arcs; ++e) {
            mesh.arc_vertex_start.push_back(int32_t(mesh.arc_vertices.size()));
            for (int32_t k = 0; k <= arc_n(e); ++k) mesh.arc_vertices.push_back(final_id_[std::size_t(arc_vertex(e, k))]);
        }
        mesh.arc_vertex_start.push_back(int32_t(mesh.arc_vertices.size()));
    }

    void side_vertices(int32_t b, int32_t s, std::pmr::vector<int32_t>& out) const {
        side_protos(b, s, out);
        for (int32_t& v : out) v = final_id_[std::size_t(v)];
    }

    void mesh_block(QuadMesh& mesh, int32_t b) {
        for (int32_t s = 0; s < 4; ++s) side_vertices(b, s, side_[s]);
        int32_t a[4];
        for (int32_t s = 0; s < 4; ++s) a[s] = int32_t(side_[s].size()) - 1;
        if (divisions_.transition[std::size_t(b)]) {
            mesh_transition(mesh, b, a);
            return;
        }
        if (a[0] != a[2] || a[1] != a[3])
            fail(Status::stage, {}, "mesh: block %d has sides of %d, %d, %d, %d divisions: no grid", b, a[0], a[1], a[2], a[3]);
        if (a[0] == 0 || a[1] == 0) return;  // collapsed: a line of vertices its neighbours share
        const SideRun sides[4] = {{side_[0].data(), a[0]}, {side_[1].data(), a[1]}, {side_[2].data(), a[2]},
                                  {side_[3].data(), a[3]}};
        add_grid(mesh, b, 0, sides);
    }

    Vec2 at(const QuadMesh& mesh, int32_t v) const { return mesh.vertices[std::size_t(v)]; }

    int32_t new_vertex(QuadMesh& mesh, Vec2 p) const {
        mesh.vertices.push_back(p);
        mesh.vertex_kind.push_back(VertexKind::interior);
        mesh.vertex_ref.push_back(-1);
        return int32_t(mesh.vertices.size()) - 1;
    }

    // Normalised cumulative length along a run of vertices, into lengths_ from `offset`;
    // equal steps where the run has no length.
    void run_parameters(const QuadMesh& mesh, const int32_t* v, int32_t divisions, bool reversed, std::size_t offset) {
        lengths_.resize(offset + std::size_t(divisions) + 1);
        double* u = lengths_.data() + offset;
        u[0] = 0;
        for (int32_t k = 1; k <= divisions; ++k) {
            const int32_t a = reversed ? v[divisions - k + 1] : v[k - 1], c = reversed ? v[divisions - k] : v[k];
            u[k] = u[k - 1] + distance(at(mesh, a), at(mesh, c));
        }
        const double total = u[divisions];
        for (int32_t k = 0; k <= divisions; ++k) u[k] = total > 0 ? u[k] / total : double(k) / double(divisions);
    }

    // A structured grid by transfinite interpolation (a Coons patch on discrete sides): the
    // blend parameters come from cumulative length along opposite sides, so the grid lines
    // follow the boundary spacing rather than the index.
    void add_grid(QuadMesh& mesh, int32_t block, int32_t patch, const SideRun sides[4]) {
        const int32_t ni = sides[0].divisions, nj = sides[1].divisions;
        if (sides[2].divisions != ni || sides[3].divisions != nj || ni < 1 || nj < 1)
            fail(Status::internal, {}, "mesh: patch %d of block %d has sides of %d, %d, %d, %d divisions", patch, block, ni, nj,
                 sides[2].divisions, sides[3].divisions);
        StructuredGrid grid;
        grid.block = block;
        grid.patch = patch;
        grid.ni = ni;
        grid.nj = nj;
        grid.first = int32_t(mesh.grid_vertices.size());
        const int32_t grid_index = int32_t(mesh.grids.size());
        mesh.grids.push_back(grid);
        const std::size_t row = std::size_t(ni) + 1;
        const std::size_t first = mesh.grid_vertices.size();
        mesh.grid_vertices.resize(first + row * std::size_t(nj + 1), -1);
        int32_t* g = mesh.grid_vertices.data() + first;
        auto cell = [&](int32_t i, int32_t j) -> int32_t& { return g[std::size_t(j) * row + std::size_t(i)]; };
        // Side 0 is j = 0 left to right, side 1 is i = ni upwards, side 2 is j = nj right to
        // left, side 3 is i = 0 downwards: the block's counter-clockwise order.
        for (int32_t i = 0; i <= ni; ++i) cell(i, 0) = sides[0].at(i);
        for (int32_t j = 0; j <= nj; ++j) cell(ni, j) = sides[1].at(j);
        for (int32_t i = 0; i <= ni; ++i) cell(i, nj) = sides[2].at(ni - i);
        for (int32_t j = 0; j <= nj; ++j) cell(0, j) = sides[3].at(nj - j);
        if (ni > 1 && nj > 1) {
            // Parameters: bottom, top (both by i), left, right (both by j).
            const std::size_t bottom = 0, top = bottom + row, left = top + row, right = left + std::size_t(nj) + 1;
            run_parameters(mesh, sides[0].v, ni, false, bottom);
            run_parameters(mesh, sides[2].v, ni, true, top);
            run_parameters(mesh, sides[3].v, nj, true, left);
            run_parameters(mesh, sides[1].v, nj, false, right);
            const Vec2 p00 = at(mesh, cell(0, 0)), p10 = at(mesh, cell(ni, 0)), p11 = at(mesh, cell(ni, nj)),
                       p01 = at(mesh, cell(0, nj));
            for (int32_t j = 1; j < nj; ++j) {
                for (int32_t i = 1; i < ni; ++i) {
                    const double ub = lengths_[bottom + std::size_t(i)], ut = lengths_[top + std::size_t(i)];
                    const double vl = lengths_[left + std::size_t(j)], vr = lengths_[right + std::size_t(j)];
                    // u = (1 - v) ub + v ut and v = (1 - u) vl + u vr, solved together.
                    const double det = 1 - (ut - ub) * (vr - vl);
                    const double u = (ub + vl * (ut - ub)) / det, v = (vl + ub * (vr - vl)) / det;
                    const Vec2 b = at(mesh, cell(i, 0)), t = at(mesh, cell(i, nj)), l = at(mesh, cell(0, j)),
                               r = at(mesh, cell(ni, j));
                    const Vec2 p = (1 - v) * b + v * t + (1 - u) * l + u * r -
                                   ((1 - u) * (1 - v) * p00 + u * (1 - v) * p10 + u * v * p11 + (1 - u) * v * p01);
                    cell(i, j) = new_vertex(mesh, p);
                }
            }
        }
        for (int32_t j = 0; j < nj; ++j)
            for (int32_t i = 0; i < ni; ++i) {
                const int32_t q[4] = {cell(i, j), cell(i + 1, j), cell(i + 1, j + 1), cell(i, j + 1)};
                mesh.quads.insert(mesh.quads.end(), q, q + 4);
                mesh.quad_block.push_back(block);
                mesh.quad_grid.push_back(grid_index);
            }
    }

    // The point a fraction f of the way along a run of vertices, by length.
    Vec2 along(const QuadMesh& mesh, const std::pmr::vector<int32_t>& run, double f) const {
        double total = 0;
        for (std::size_t k = 1; k < run.size(); ++k) total += distance(at(mesh, run[k - 1]), at(mesh, run[k]));
        double wanted = f * total, sum = 0;
        for (std::size_t k = 1; k < run.size(); ++k) {
            const Vec2 a = at(mesh, run[k - 1]), c = at(mesh, run[k]);
            const double piece = distance(a, c);
            if (sum + piece >= wanted && piece > 0) return a + ((wanted - sum) / piece) * (c - a);
            sum += piece;
        }
        return at(mesh, run.back());
    }

    double fraction(const QuadMesh& mesh, const std::pmr::vector<int32_t>& run, int32_t k) const {
        double total = 0, before = 0;
        for (std::size_t m = 1; m < run.size(); ++m) {
            const double piece = distance(at(mesh, run[m - 1]), at(mesh, run[m]));
            total += piece;
            if (int32_t(m) <= k) before += piece;
        }
        return total > 0 ? before / total : double(k) / double(run.size() - 1);
    }

    // The Coons patch of the rotated block's four sides at (u, t): u along side 0' (from
    // corner c0), t from side 0' towards side 2'.
    Vec2 coons(const QuadMesh& mesh, double u, double t) const {
        const Vec2 b = along(mesh, rotated_[0], u), r = along(mesh, rotated_[1], t), top = along(mesh, rotated_[2], 1 - u),
                   l = along(mesh, rotated_[3], 1 - t);
        const Vec2 c0 = at(mesh, rotated_[0].front()), c1 = at(mesh, rotated_[1].front()), c2 = at(mesh, rotated_[2].front()),
                   c3 = at(mesh, rotated_[3].front());
        return (1 - t) * b + t * top + (1 - u) * l + u * r -
               ((1 - u) * (1 - t) * c0 + u * (1 - t) * c1 + u * t * c2 + (1 - u) * t * c3);
    }

    // A straight run of `divisions` edges from vertex a to vertex c, new vertices inside.
    void straight_run(QuadMesh& mesh, int32_t a, int32_t c, int32_t divisions, std::pmr::vector<int32_t>& out) {
        out.clear();
        out.push_back(a);
        const Vec2 pa = at(mesh, a), pc = at(mesh, c);
        for (int32_t k = 1; k < divisions; ++k) out.push_back(new_vertex(mesh, pa + (double(k) / divisions) * (pc - pa)));
        out.push_back(c);
    }

    // A sub-run of a side from index k0 to k1 (either direction), into out.
    static void sub_run(const std::pmr::vector<int32_t>& side, int32_t k0, int32_t k1, std::pmr::vector<int32_t>& out) {
        out.clear();
        if (k0 <= k1)
            for (int32_t k = k0; k <= k1; ++k) out.push_back(side[std::size_t(k)]);
        else
            for (int32_t k = k0; k >= k1; --k) out.push_back(side[std::size_t(k)]);
    }

    // Fig. 21 and division_problem.hpp: rotate so that sides 0' and 1' are the longer ones
    // (they meet at corner c1), then W (5-valent) and V (3-valent) inside, and six patches:
    //   1 (c0, P0, W, P3)   2 (P0, Q0, V, W)   3 (Q0, c1, Q1, V)
    //   4 (W, V, Q1, P1)    5 (P1, c2, P2, W)  6 (P3, W, P2, c3)
    // with P0 = S0'[a], Q0 = S0'[a + 1], Q1 = S1'[b], P1 = S1'[b + 1], P2 = S2'[C - a],
    // P3 = S3'[D - b], C = side 2', D = side 3', a and b about half of them.
    void mesh_transition(QuadMesh& mesh, int32_t block, const int32_t a[4]) {
        int32_t r = -1;
        for (int32_t s = 0; s < 4 && r < 0; ++s)
            if (a[s] == a[(s + 2) % 4] + 1 && a[(s + 1) % 4] == a[(s + 3) % 4] + 1) r = s;
        if (r < 0 || std::min({a[0], a[1], a[2], a[3]}) < 2)
            fail(Status::stage, {}, "mesh: transition block %d has sides of %d, %d, %d, %d divisions: no template", block, a[0],
                 a[1], a[2], a[3]);
        for (int32_t k = 0; k < 4; ++k) rotated_[k] = side_[(r + k) % 4];
        const int32_t C = a[(r + 2) % 4], D = a[(r + 3) % 4];
        const int32_t ca = C / 2, db = D / 2;  // a and b of the comment: each of 1 .. C - 1, 1 .. D - 1
        const auto& S0 = rotated_[0];
        const auto& S1 = rotated_[1];
        const auto& S2 = rotated_[2];
        const auto& S3 = rotated_[3];
        const int32_t P0 = S0[std::size_t(ca)], Q0 = S0[std::size_t(ca + 1)], Q1 = S1[std::size_t(db)],
                      P1 = S1[std::size_t(db + 1)], P2 = S2[std::size_t(C - ca)], P3 = S3[std::size_t(D - db)];
        // W where the spokes to P0, P2 and to P3, P1 would cross; V half a cell towards c1.
        const double uw = 0.5 * (fraction(mesh, S0, ca) + 1 - fraction(mesh, S2, C - ca));
        const double tw = 0.5 * (1 - fraction(mesh, S3, D - db) + fraction(mesh, S1, db + 1));
        const double uv = uw + 0.5 / double(C + 1), tv = tw - 0.5 / double(D + 1);
        const int32_t W = new_vertex(mesh, coons(mesh, uw, tw));
        const int32_t V = new_vertex(mesh, coons(mesh, std::min(uv, 1.0), std::max(tv, 0.0)));
        // The inner runs, each a straight line.
        auto& w_p0 = line_[0];
        auto& w_p3 = line_[1];
        auto& v_q0 = line_[2];
        auto& v_q1 = line_[3];
        auto& w_p1 = line_[4];
        auto& w_p2 = line_[5];
        auto& w_v = line_[6];
        straight_run(mesh, W, P0, db, w_p0);
        straight_run(mesh, W, P3, ca, w_p3);
        straight_run(mesh, V, Q0, db, v_q0);
        straight_run(mesh, V, Q1, C - ca, v_q1);
        straight_run(mesh, W, P1, C - ca, w_p1);
        straight_run(mesh, W, P2, D - db, w_p2);
        straight_run(mesh, W, V, 1, w_v);
        // Each patch's sides, counter-clockwise from its first corner, built into scratch runs.
        auto& s0 = line_[7];
        auto& s1 = line_[8];
        auto& s2 = line_[9];
        auto& s3 = line_[10];
        auto patch = [&](int32_t index) {
            const SideRun sides[4] = {{s0.data(), int32_t(s0.size()) - 1},
                                      {s1.data(), int32_t(s1.size()) - 1},
                                      {s2.data(), int32_t(s2.size()) - 1},
                                      {s3.data(), int32_t(s3.size()) - 1}};
            add_grid(mesh, block, index, sides);
        };
        auto reversed = [](const std::pmr::vector<int32_t>& in, std::pmr::vector<int32_t>& out) {
            out.assign(in.rbegin(), in.rend());
        };
        // 1 (c0, P0, W, P3)
        sub_run(S0, 0, ca, s0);
        reversed(w_p0, s1);
        s2 = w_p3;
        sub_run(S3, D - db, D, s3);
        patch(0);
        // 2 (P0, Q0, V, W)
        sub_run(S0, ca, ca + 1, s0);
        reversed(v_q0, s1);
        reversed(w_v, s2);
        s3 = w_p0;
        patch(1);
        // 3 (Q0, c1, Q1, V)
        sub_run(S0, ca + 1, C + 1, s0);
        sub_run(S1, 0, db, s1);
        reversed(v_q1, s2);
        s3 = v_q0;
        patch(2);
        // 4 (W, V, Q1, P1)
        s0 = w_v;
        s1 = v_q1;
        sub_run(S1, db, db + 1, s2);
        reversed(w_p1, s3);
        patch(3);
        // 5 (P1, c2, P2, W)
        sub_run(S1, db + 1, D + 1, s0);
        sub_run(S2, 0, C - ca, s1);
        reversed(w_p2, s2);
        s3 = w_p1;
        patch(4);
        // 6 (P3, W, P2, c3)
        reversed(w_p3, s0);
        s1 = w_p2;
        sub_run(S2, C - ca, C, s2);
        sub_run(S3, 0, D - db, s3);
        patch(5);
    }

    const Layout& layout_;
    const Divisions& divisions_;
    const Metric& metric_;
    std::pmr::memory_resource* memory_;
    std::pmr::vector<Vec2> proto_at_;
    std::pmr::vector<VertexKind> proto_kind_;
    std::pmr::vector<int32_t> proto_ref_;
    std::pmr::vector<int32_t> arc_first_;  // per arc: the proto vertex of its point 1
    std::pmr::vector<int32_t> parent_;     // union-find over proto vertices
    std::pmr::vector<int32_t> final_id_;   // per proto vertex: its mesh vertex
    std::pmr::vector<double> lengths_;     // reused: piece lengths, grid parameters
    std::pmr::vector<int32_t> slide_arcs_; // per node: the two loop arcs a sliding landing lies between (-1: none)
    std::pmr::vector<double> extend_;      // per arc end (2 e + 0: from, + 1: to): how far its vertices reach past it
    std::pmr::vector<double> arc_length_;  // arc_length's cache (-1: not measured)
    // Reused: the current block's sides, rotated sides, the transition's spokes. Vectors of
    // vectors so that the inner ones take the arena too (assigning a pmr vector keeps its
    // old resource).
    std::pmr::vector<std::pmr::vector<int32_t>> side_;
    std::pmr::vector<std::pmr::vector<int32_t>> rotated_;
    std::pmr::vector<std::pmr::vector<int32_t>> line_;
};

// The quad and its position in its grid, for an error message.
[[noreturn]] void fail_inverted(const QuadMesh& mesh, const Layout& layout, int32_t quad) {
    int32_t first_quad = 0;
    const int32_t g = mesh.quad_grid[std::size_t(quad)];
    for (int32_t k = 0; k < g; ++k) first_quad += mesh.grids[std::size_t(k)].ni * mesh.grids[std::size_t(k)].nj;
    const StructuredGrid& grid = mesh.grids[std::size_t(g)];
    const int32_t local = quad - first_quad;
    Vec2 centre{0, 0};
    for (int32_t k = 0; k < 4; ++k) centre = centre + 0.25 * mesh.vertices[std::size_t(mesh.quads[std::size_t(4 * quad + k)])];
    // An untangling that failed may leave the quad far off: then the block's corners say where.
    Vec2 lo{HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL};
    for (const Vec2& p : layout.points) lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)}, hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
    if (!(centre.x >= lo.x && centre.x <= hi.x && centre.y >= lo.y && centre.y <= hi.y)) {
        centre = {0, 0};
        for (int32_t c : layout.blocks[std::size_t(grid.block)].corners) centre = centre + 0.25 * layout.nodes[std::size_t(c)].at;
    }
    // A corner no smoothing can mend: its vertex and both neighbours fixed (where a collapse
    // merged a block corner onto a loop, say).
    const int32_t* q = mesh.quads.data() + 4 * std::size_t(quad);
    auto fixed = [&](int32_t k) { return mesh.vertex_kind[std::size_t(q[(k + 4) % 4])] == VertexKind::fixed; };
    int32_t pinned = -1;
    for (int32_t k = 0; k < 4 && pinned < 0; ++k)
        if (fixed(k - 1) && fixed(k) && fixed(k + 1) &&
            corner_scaled_jacobian(mesh.vertices[std::size_t(q[(k + 3) % 4])], mesh.vertices[std::size_t(q[k])],
                                   mesh.vertices[std::size_t(q[(k + 1) % 4])]) <= 0)
            pinned = k;
    char why[160] = "";
    if (pinned >= 0) {
        const Vec2 p = mesh.vertices[std::size_t(q[pinned])];
        std::snprintf(why, sizeof why, "; its corner at (%.6g, %.6g) and both neighbours are fixed vertices (layout nodes, collapses)",
                      p.x, p.y);
    }
    fail(Status::stage, {},
         "mesh: %d quads are inverted after untangling; the first, quad %d, is cell (%d, %d) of patch %d of block %d, "
         "near (%.6g, %.6g), scaled Jacobian %.3g%s",
         mesh.quality.inverted, quad, grid.ni > 0 ? local % grid.ni : 0, grid.ni > 0 ? local / grid.ni : 0, grid.patch,
         grid.block, centre.x, centre.y, scaled_jacobian(mesh, quad), why);
}

}  // namespace

double scaled_jacobian(const QuadMesh& mesh, int32_t quad) {
    const int32_t* q = mesh.quads.data() + 4 * std::size_t(quad);
    double worst = 1;
    for (int32_t k = 0; k < 4; ++k)
        worst = std::min(worst, corner_scaled_jacobian(mesh.vertices[std::size_t(q[(k + 3) % 4])], mesh.vertices[std::size_t(q[k])],
                                                       mesh.vertices[std::size_t(q[(k + 1) % 4])]));
    return worst;
}

QuadMesh build_quad_mesh(const Layout& layout, const Divisions& divisions, const Metric& metric, const MeshOptions& options,
                         std::pmr::memory_resource* memory) {
    MeshBuilder builder(layout, divisions, metric, memory);
    QuadMesh mesh = builder.build();
    SmoothOptions smooth;
    smooth.max_sweeps = std::max(options.smoothing_sweeps, 0);
    const SmoothResult result = untangle_and_smooth(mesh, layout, metric, smooth, memory);
    mesh.smoothing_sweeps = result.sweeps;
    mesh.untangled = result.untangled;
    measure_quality(mesh, memory);
    return mesh;
}

void require_no_inverted_quad(const QuadMesh& mesh, const Layout& layout) {
    if (mesh.quality.inverted > 0)
        for (int32_t q = 0; q < mesh.quad_count(); ++q)
            if (scaled_jacobian(mesh, q) <= 0) fail_inverted(mesh, layout, q);
}

QuadMesh compute_quad_mesh(const Layout& layout, const Divisions& divisions, const Metric& metric, const MeshOptions& options,
                           std::pmr::memory_resource* memory) {
    QuadMesh mesh = build_quad_mesh(layout, divisions, metric, options, memory);
    require_no_inverted_quad(mesh, layout);
    return mesh;
}

}  // namespace crossblock
