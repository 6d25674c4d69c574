// The mesh contract (design §10): metric edge lengths, closest vertices, scaled Jacobians with their sharp-wedge allowance, neighbouring areas; what the input itself makes short is not held against the mesh.
#include "quad/mesh_contract.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/constants.hpp"
#include "core/failure.hpp"
#include "quad/quad_smooth.hpp"

namespace crossblock {

namespace {

double distance(Vec2 a, Vec2 b) { return std::hypot(b.x - a.x, b.y - a.y); }

Vec2 nearest_on_segment(Vec2 p, Vec2 a, Vec2 b) {
    const Vec2 d = b - a;
    const double dd = dot(d, d);
    double t = dd > 0 ? dot(p - a, d) / dd : 0;
    t = std::min(1.0, std::max(0.0, t));
    return a + t * d;
}

double segment_distance(Vec2 p, Vec2 a, Vec2 b) { return distance(p, nearest_on_segment(p, a, b)); }

// A piece of the input a mesh vertex lies on: one of a curve's points, or one of its segments.
struct InputPiece {
    int32_t curve = -1;  // a loop index, or loops + a feature index; -1: not on the input
    bool point = false;
    int32_t index = 0;   // the point, or the segment from point index to the next
};

// The domain's loops and features as curves of points, for telling what the input makes short.
class InputCurves {
public:
    explicit InputCurves(const Domain& domain) : domain_(domain) {
        double scale = domain.target_size;
        for (const Loop& l : domain.loops)
            for (const Vec2& p : l.points) scale = std::max({scale, std::fabs(p.x), std::fabs(p.y)});
        on_input_ = 1e-9 * scale;
    }

    int32_t curves() const { return int32_t(domain_.loops.size() + domain_.features.size()); }
    int32_t loops() const { return int32_t(domain_.loops.size()); }
    bool closed(int32_t c) const { return c < loops(); }
    const Vector<Vec2>& points(int32_t c) const {
        return closed(c) ? domain_.loops[std::size_t(c)].points
                         : domain_.features[std::size_t(c) - domain_.loops.size()].points;
    }
    int32_t segments(int32_t c) const { return int32_t(points(c).size()) - (closed(c) ? 0 : 1); }
    Vec2 point(int32_t c, int32_t i) const {
        const auto& p = points(c);
        return p[std::size_t(i) % p.size()];
    }

    // Where on curve c the point p lies; curve -1 when it is off it (a merged vertex).
    InputPiece locate(Vec2 p, int32_t c) const {
        InputPiece piece;
        if (c < 0) return piece;
        const auto& pts = points(c);
        for (std::size_t i = 0; i < pts.size(); ++i)
            if (distance(p, pts[i]) <= on_input_) return {c, true, int32_t(i)};
        double best = HUGE_VAL;
        for (int32_t s = 0; s < segments(c); ++s) {
            const double d = segment_distance(p, point(c, s), point(c, s + 1));
            if (d < best) best = d, piece = {c, false, s};
        }
        if (!(best <= on_input_)) piece.curve = -1;
        return piece;
    }

    // Two pieces that touch (the same, or sharing a point) are one place of the input, so two
    // vertices close on them are the mesh's doing; two that do not touch are the input's. On
    // two curves they touch where an end of one lies on the other: a feature from a loop's
    // vertex or side, two features from one point.
    bool touch(const InputPiece& u, const InputPiece& v) const {
        if (u.curve != v.curve) return meet(u, v) || meet(v, u);
        const int32_t c = u.curve, n = int32_t(points(c).size());
        auto ends = [&](const InputPiece& s, int32_t point) {
            return s.index == point || (s.index + 1) % n == point;
        };
        if (u.point && v.point) return u.index == v.index;
        if (u.point) return ends(v, u.index);
        if (v.point) return ends(u, v.index);
        if (u.index == v.index) return true;
        return ends(u, v.index) || ends(u, (v.index + 1) % n);
    }

    // Whether an end of piece a (its point, or either end of its segment) lies on piece b.
    bool meet(const InputPiece& a, const InputPiece& b) const {
        const Vec2 ends[2] = {point(a.curve, a.index), point(a.curve, a.index + 1)};
        for (int32_t k = 0; k < (a.point ? 1 : 2); ++k) {
            const double d = b.point ? distance(ends[k], point(b.curve, b.index))
                                     : segment_distance(ends[k], point(b.curve, b.index), point(b.curve, b.index + 1));
            if (d <= on_input_) return true;
        }
        return false;
    }

    // The angle of the input wedge at p that holds direction `inside` (a quad corner's
    // bisector): the directions of every input segment through p, sorted, and the gap
    // between the two round `inside`. 2 pi where no input passes through p.
    double wedge(Vec2 p, Vec2 inside) const {
        double angles[64];
        int32_t n = 0;
        auto add = [&](Vec2 towards) {
            if (n < 64) angles[n++] = std::atan2(towards.y - p.y, towards.x - p.x);
        };
        for (int32_t c = 0; c < curves(); ++c)
            for (int32_t s = 0; s < segments(c); ++s) {
                const Vec2 a = point(c, s), b = point(c, s + 1);
                if (distance(p, a) <= on_input_) add(b);
                else if (distance(p, b) <= on_input_) add(a);
                else if (segment_distance(p, a, b) <= on_input_) add(a), add(b);
            }
        if (n == 0) return 2 * kPi;
        std::sort(angles, angles + n);
        const double at = std::atan2(inside.y, inside.x);
        for (int32_t k = 0; k < n; ++k) {
            const double from = angles[k], to = k + 1 < n ? angles[k + 1] : angles[0] + 2 * kPi;
            const double shifted = at < from ? at + 2 * kPi : at;
            if (shifted >= from && shifted <= to) return to - from;
        }
        return 2 * kPi;
    }

private:
    const Domain& domain_;
    double on_input_ = 0;
};

// A quad edge seen from one of its quads: counting-sorted by its lower vertex, the two
// quads of an interior edge come together.
struct HalfEdge {
    int32_t high = 0;
    int32_t quad = 0;
    int8_t side = 0;
};

class ContractCheck {
public:
    ContractCheck(const QuadMesh& mesh, const Layout& layout, const Domain& domain, const Metric& metric,
                  const ContractLimits& limits, std::pmr::memory_resource* memory)
        : mesh_(mesh), layout_(layout), metric_(metric), limits_(limits), input_(domain), memory_(memory),
          result_(memory), edge_start_(memory), edges_(memory), quad_edge_length_(memory), lengths_(memory),
          curve_of_(memory), marked_(memory) {}

    MeshContract run() {
        // A mesh of no quad (every block collapsed) covers nothing of the domain.
        if (mesh_.quad_count() == 0) {
            breach(BreachKind::uncovered, -1, -1, -1, layout_.nodes.empty() ? Vec2{0, 0} : layout_.nodes[0].at, 0);
            return std::move(result_);
        }
        curve_of_vertices();
        sort_half_edges();
        measure_edges();
        measure_quads();
        find_close_vertices();
        find_moved_input();
        collect_marked();
        return std::move(result_);
    }

private:
    Vec2 at(int32_t v) const { return mesh_.vertices[std::size_t(v)]; }
    int32_t corner(int32_t q, int32_t k) const { return mesh_.quads[std::size_t(4 * q + ((k % 4) + 4) % 4)]; }

    void breach(BreachKind kind, int32_t quad, int32_t a, int32_t b, Vec2 where, double value) {
        ContractBreach& c = result_.breaches[int(kind)];
        if (c.count++ == 0) c.quad = quad, c.a = a, c.b = b, c.at = where, c.value = value;
        if (marked_.empty()) marked_.assign(mesh_.vertices.size(), 0);
        if (a >= 0) marked_[std::size_t(a)] = 1;
        if (b >= 0) marked_[std::size_t(b)] = 1;
    }

    // The input curve each boundary vertex lies on, from the layout's loop and feature arcs.
    void curve_of_vertices() {
        curve_of_.assign(mesh_.vertices.size(), -1);
        for (std::size_t e = 0; e < layout_.arcs.size(); ++e) {
            const LayoutArc& a = layout_.arcs[e];
            if (a.kind == ArcKind::interior) continue;
            const int32_t curve = a.kind == ArcKind::boundary ? a.ref : input_.loops() + a.ref;
            for (int32_t k = mesh_.arc_vertex_start[e]; k < mesh_.arc_vertex_start[e + 1]; ++k) {
                int32_t& c = curve_of_[std::size_t(mesh_.arc_vertices[std::size_t(k)])];
                if (c < 0) c = curve;
            }
        }
    }

    // Two vertices the input itself puts this close: both on the input, on pieces of it that
    // do not touch (the two points of a blunt trailing edge, the sides of a thin gap).
    bool input_short(int32_t u, int32_t v) {
        if (++exemption_checks_ > kMaxExemptionChecks) return false;  // a mesh this broken is refused anyway
        const InputPiece pu = input_.locate(at(u), curve_of_[std::size_t(u)]);
        const InputPiece pv = input_.locate(at(v), curve_of_[std::size_t(v)]);
        return pu.curve >= 0 && pv.curve >= 0 && !input_.touch(pu, pv);
    }

    void sort_half_edges() {
        const std::size_t nv = mesh_.vertices.size();
        edge_start_.assign(nv + 1, 0);
        const int32_t quads = mesh_.quad_count();
        for (int32_t q = 0; q < quads; ++q)
            for (int32_t k = 0; k < 4; ++k) ++edge_start_[std::size_t(std::min(corner(q, k), corner(q, k + 1))) + 1];
        for (std::size_t v = 0; v < nv; ++v) edge_start_[v + 1] += edge_start_[v];
        edges_.resize(std::size_t(4 * quads));
        std::pmr::vector<int32_t> fill(edge_start_.begin(), edge_start_.end() - 1, memory_);
        for (int32_t q = 0; q < quads; ++q)
            for (int32_t k = 0; k < 4; ++k) {
                const int32_t a = corner(q, k), b = corner(q, k + 1);
                edges_[std::size_t(fill[std::size_t(std::min(a, b))]++)] = {std::max(a, b), q, int8_t(k)};
            }
        // A vertex has a handful of edges: insertion sort by the other end, then by quad.
        for (std::size_t v = 0; v < nv; ++v)
            for (int32_t i = edge_start_[v] + 1; i < edge_start_[v + 1]; ++i)
                for (int32_t j = i; j > edge_start_[v] && before(edges_[std::size_t(j)], edges_[std::size_t(j - 1)]); --j)
                    std::swap(edges_[std::size_t(j)], edges_[std::size_t(j - 1)]);
    }
    static bool before(const HalfEdge& x, const HalfEdge& y) {
        return x.high != y.high ? x.high < y.high : x.quad < y.quad;
    }

    bool joined(int32_t u, int32_t v) const {
        const int32_t lo = std::min(u, v), hi = std::max(u, v);
        for (int32_t i = edge_start_[std::size_t(lo)]; i < edge_start_[std::size_t(lo) + 1]; ++i)
            if (edges_[std::size_t(i)].high == hi) return true;
        return false;
    }

    // Every edge once: its metric length, into the distribution and onto its quads' sides.
    void measure_edges() {
        quad_edge_length_.assign(mesh_.quads.size(), 0);
        lengths_.reserve(mesh_.quads.size() / 2 + mesh_.vertices.size());  // edges: 2 per quad, and the boundary's
        MeshFigures& f = result_.figures;
        f.min_edge_metric_length = HUGE_VAL;
        const std::size_t nv = mesh_.vertices.size();
        for (std::size_t v = 0; v < nv; ++v) {
            for (int32_t i = edge_start_[v]; i < edge_start_[v + 1]; ++i) {
                const HalfEdge& h = edges_[std::size_t(i)];
                const bool first = i == edge_start_[v] || edges_[std::size_t(i - 1)].high != h.high;
                double length = 0;
                if (first) {
                    length = metric_.length(at(int32_t(v)), at(h.high));
                    lengths_.push_back(length);
                    if (length < limits_.min_edge && input_short(int32_t(v), h.high)) {
                        // the input's own short segment: not the mesh's shortest edge
                    } else {
                        f.min_edge_metric_length = std::min(f.min_edge_metric_length, length);
                        if (length < limits_.min_edge)
                            breach(BreachKind::short_edge, h.quad, int32_t(v), h.high,
                                   0.5 * (at(int32_t(v)) + at(h.high)), length);
                    }
                } else {
                    length = quad_edge_length_[std::size_t(4 * edges_[std::size_t(i - 1)].quad + edges_[std::size_t(i - 1)].side)];
                }
                quad_edge_length_[std::size_t(4 * h.quad + h.side)] = length;
                const bool alone = first && (i + 1 == edge_start_[v + 1] || edges_[std::size_t(i + 1)].high != h.high);
                if (alone) check_covered(h.quad, int32_t(v), h.high);
            }
        }
        if (lengths_.empty()) return;
        const std::size_t n = lengths_.size();
        // Each percentile by selection, in rising order, each within what the last left above
        // it: the same values as sorting, in linear time.
        auto from = lengths_.begin();
        auto percentile = [&](double p) {
            const auto at = lengths_.begin() + std::ptrdiff_t(std::min(n - 1, std::size_t(p * double(n - 1) + 0.5)));
            std::nth_element(from, at, lengths_.end());
            from = at;
            return *at;
        };
        f.edge_length_p05 = percentile(0.05);
        f.edge_length_p50 = percentile(0.5);
        f.edge_length_p95 = percentile(0.95);
        const double lo = std::sqrt(0.5), hi = std::sqrt(2.0);
        const auto near = std::count_if(lengths_.begin(), lengths_.end(), [&](double l) { return l >= lo && l <= hi; });
        f.edge_share_near_target = double(near) / double(n);
    }

    // An edge of one quad is where the mesh ends: on the loops (or a feature beside a collapse),
    // both its ends on the input. An end inside the domain means quads are missing beyond it.
    void check_covered(int32_t quad, int32_t a, int32_t b) {
        const bool a_inside = mesh_.vertex_kind[std::size_t(a)] == VertexKind::interior;
        const bool b_inside = mesh_.vertex_kind[std::size_t(b)] == VertexKind::interior;
        if (a_inside || b_inside) breach(BreachKind::uncovered, quad, a, b, a_inside ? at(a) : at(b), 0);
    }

    // Scaled Jacobians with the sharp-wedge allowance, edge ratios, and each quad's area over
    // its target cell, compared across every interior edge.
    void measure_quads() {
        MeshFigures& f = result_.figures;
        const int32_t quads = mesh_.quad_count();
        std::pmr::vector<double> relative_area(std::size_t(quads), 0, memory_);
        for (int32_t q = 0; q < quads; ++q) {
            double shortest = HUGE_VAL, longest = 0, area2 = 0;
            Vec2 centre{0, 0};
            const Vec2 origin = at(corner(q, 0));  // coordinates far from 0 lose nothing to rounding
            for (int32_t k = 0; k < 4; ++k) {
                const double l = quad_edge_length_[std::size_t(4 * q + k)];
                shortest = std::min(shortest, l), longest = std::max(longest, l);
                const Vec2 p = at(corner(q, k)), n = at(corner(q, k + 1));
                area2 += cross(p - origin, n - origin);
                centre = centre + 0.25 * p;
            }
            f.max_edge_ratio = std::max(f.max_edge_ratio, shortest > 0 ? longest / shortest : HUGE_VAL);
            const MetricValue m = metric_.at(centre);
            relative_area[std::size_t(q)] = 0.5 * area2 / (m.h1 * m.h2);
            check_corners(q);
        }
        const std::size_t nv = mesh_.vertices.size();
        for (std::size_t v = 0; v < nv; ++v)
            for (int32_t i = edge_start_[v] + 1; i < edge_start_[v + 1]; ++i) {
                const HalfEdge& h = edges_[std::size_t(i)];
                const HalfEdge& g = edges_[std::size_t(i - 1)];
                if (g.high != h.high) continue;
                const double a = relative_area[std::size_t(g.quad)], b = relative_area[std::size_t(h.quad)];
                const double ratio = a > 0 && b > 0 ? std::max(a / b, b / a) : HUGE_VAL;
                f.max_neighbour_area_ratio = std::max(f.max_neighbour_area_ratio, ratio);
                if (ratio > limits_.max_area_ratio)
                    breach(BreachKind::area_jump, g.quad, int32_t(v), h.high, 0.5 * (at(int32_t(v)) + at(h.high)), ratio);
            }
    }

    void check_corners(int32_t q) {
        for (int32_t k = 0; k < 4; ++k) {
            const int32_t v = corner(q, k);
            const Vec2 p = at(v), prev = at(corner(q, k - 1)), next = at(corner(q, k + 1));
            const double sj = corner_scaled_jacobian(prev, p, next);
            if (sj >= limits_.min_scaled_jacobian) continue;
            if (sj > 0 && mesh_.vertex_kind[std::size_t(v)] == VertexKind::fixed &&
                ++exemption_checks_ <= kMaxExemptionChecks) {
                // An input wedge sharper than the limit: the corner may be as sharp as the wedge.
                const Vec2 a = next - p, b = prev - p;
                const Vec2 inside = (1 / std::hypot(a.x, a.y)) * a + (1 / std::hypot(b.x, b.y)) * b;
                const double wedge = input_.wedge(p, inside);
                if (wedge < limits_.sharp_wedge && sj >= std::sin(wedge) * (1 - 1e-9)) continue;
            }
            breach(BreachKind::low_scaled_jacobian, q, v, -1, p, sj);
            for (int32_t m = 1; m < 4; ++m) marked_[std::size_t(corner(q, k + m))] = 1;  // the whole quad is at fault
        }
    }

    // Vertices joined by no edge yet closer than the limit: binned in cells twice as wide as
    // the longest such distance can be, each compared with those of the 2 x 2 cells nearest it
    // (they hold the disc of that radius round it). A bin keeps its members' cells beside
    // them, so that a look into a bin reads one run of memory: with millions of vertices the
    // bins' random reads were the check's cost.
    void find_close_vertices() {
        const std::size_t nv = mesh_.vertices.size();
        double reach = 0;
        if (metric_.uniform()) {
            reach = limits_.min_edge * metric_.uniform_size();
        } else {
            for (std::size_t v = 0; v < nv; ++v) {
                const MetricValue m = metric_.at(at(int32_t(v)));
                reach = std::max(reach, limits_.min_edge * std::max(m.h1, m.h2));
            }
        }
        MeshFigures& f = result_.figures;
        f.min_vertex_metric_distance = HUGE_VAL;
        if (!(reach > 0) || nv < 2) return;
        std::size_t buckets = 1;
        while (buckets < 2 * nv) buckets *= 2;
        struct Binned {
            int64_t x, y;  // the cell
            int32_t v;
        };
        std::pmr::vector<int32_t> start(buckets + 1, 0, memory_);
        std::pmr::vector<Binned> members(nv, Binned{0, 0, 0}, memory_), cell_of(nv, Binned{0, 0, 0}, memory_);
        const double width = 2 * reach;
        auto cell = [&](double x) {
            const double c = std::floor(x / width);
            return int64_t(std::max(-4e18, std::min(4e18, c)));
        };
        // Towards the nearer neighbour cell: -1 in the cell's lower half, else +1.
        auto side = [&](double x, int64_t c) { return x - double(c) * width < reach ? -1 : 1; };
        auto bucket = [&](int64_t x, int64_t y) {
            uint64_t h = uint64_t(x) * 0x9E3779B97F4A7C15ull ^ (uint64_t(y) + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full;
            return std::size_t((h ^ (h >> 29)) & (buckets - 1));
        };
        for (std::size_t v = 0; v < nv; ++v) {
            const Vec2 p = at(int32_t(v));
            cell_of[v] = {cell(p.x), cell(p.y), int32_t(v)};
            ++start[bucket(cell_of[v].x, cell_of[v].y) + 1];
        }
        for (std::size_t b = 0; b < buckets; ++b) start[b + 1] += start[b];
        std::pmr::vector<int32_t> fill(start.begin(), start.end() - 1, memory_);
        for (std::size_t v = 0; v < nv; ++v) members[std::size_t(fill[bucket(cell_of[v].x, cell_of[v].y)]++)] = cell_of[v];
        for (std::size_t u = 0; u < nv; ++u) {
            const Binned& c = cell_of[u];
            const int64_t sx = side(at(int32_t(u)).x, c.x), sy = side(at(int32_t(u)).y, c.y);
            for (int64_t x : {c.x, c.x + sx})
                for (int64_t y : {c.y, c.y + sy}) {
                    const std::size_t b = bucket(x, y);
                    for (int32_t i = start[b]; i < start[b + 1]; ++i) {
                        const Binned& m = members[std::size_t(i)];
                        if (m.v <= int32_t(u) || m.x != x || m.y != y) continue;
                        compare_vertices(int32_t(u), m.v, reach);
                    }
                }
        }
    }

    void compare_vertices(int32_t u, int32_t v, double reach) {
        const Vec2 p = at(u), q = at(v);
        if (distance(p, q) >= reach || joined(u, v)) return;
        const double d = metric_.length(p, q);
        if (d >= limits_.min_edge) {
            result_.figures.min_vertex_metric_distance = std::min(result_.figures.min_vertex_metric_distance, d);
            return;
        }
        if (input_short(u, v)) return;
        result_.figures.min_vertex_metric_distance = std::min(result_.figures.min_vertex_metric_distance, d);
        const bool first = result_.breaches[int(BreachKind::close_vertices)].count == 0;
        breach(BreachKind::close_vertices, first ? quad_of(u) : -1, u, v, 0.5 * (p + q), d);
    }

    // A collapse merges layout nodes into one vertex at one member's place. A corner of the
    // input moved from its place by more than a tenth of a target size (two corners across a
    // gap of that width merged) is a piece of the input lost. (A landing is not the input's:
    // it slides along its loop.)
    void find_moved_input() {
        for (std::size_t n = 0; n < layout_.nodes.size() && n < mesh_.node_vertex.size(); ++n) {
            const LayoutNode& node = layout_.nodes[n];
            if (node.kind != NodeKind::corner) continue;
            const int32_t v = mesh_.node_vertex[n];
            const double moved = metric_.length(node.at, at(v));
            if (moved > kMovedCorner) breach(BreachKind::moved_input, -1, v, -1, node.at, moved);
        }
        // A collapse can also merge a vertex inside a loop's or feature's arc with one away
        // from it (across a block wider than a gap the mesh may close): the curve then runs
        // through that vertex, and the quads leave the land between uncovered. The arcs'
        // own vertices (on_arc) keep to them; the merged ones (fixed) are measured.
        for (std::size_t e = 0; e < layout_.arcs.size(); ++e) {
            const LayoutArc& a = layout_.arcs[e];
            if (a.kind == ArcKind::interior) continue;
            for (int32_t k = mesh_.arc_vertex_start[e] + 1; k + 1 < mesh_.arc_vertex_start[e + 1]; ++k) {
                const int32_t v = mesh_.arc_vertices[std::size_t(k)];
                if (mesh_.vertex_kind[std::size_t(v)] != VertexKind::fixed) continue;
                const double moved = distance_to_arc(a, at(v));
                if (moved > kMovedCorner) breach(BreachKind::moved_input, -1, v, -1, at(v), moved);
            }
        }
    }

    // The metric distance from p to the nearest point of arc a's polyline.
    double distance_to_arc(const LayoutArc& a, Vec2 p) const {
        double best = HUGE_VAL;
        Vec2 nearest = p;
        for (int32_t i = a.first; i + 1 < a.first + a.count; ++i) {
            const Vec2 q = nearest_on_segment(p, layout_.points[std::size_t(i)], layout_.points[std::size_t(i + 1)]);
            const double d = distance(p, q);
            if (d < best) best = d, nearest = q;
        }
        return metric_.length(nearest, p);
    }

    // A quad of v, for the message: a scan, made once.
    int32_t quad_of(int32_t v) const {
        for (int32_t i = 0; i < int32_t(mesh_.quads.size()); ++i)
            if (mesh_.quads[std::size_t(i)] == v) return i / 4;
        return -1;
    }

    void collect_marked() {
        for (std::size_t v = 0; v < marked_.size(); ++v)
            if (marked_[v]) result_.breach_vertices.push_back(int32_t(v));
    }

    static constexpr int32_t kMaxExemptionChecks = 4096;
    static constexpr double kMovedCorner = 0.1;

    const QuadMesh& mesh_;
    const Layout& layout_;
    const Metric& metric_;
    const ContractLimits& limits_;
    InputCurves input_;
    std::pmr::memory_resource* memory_;
    MeshContract result_;
    std::pmr::vector<int32_t> edge_start_;
    std::pmr::vector<HalfEdge> edges_;
    std::pmr::vector<double> quad_edge_length_;  // per quad side k: the metric length of edge (k, k + 1)
    std::pmr::vector<double> lengths_;           // every edge once
    std::pmr::vector<int32_t> curve_of_;         // per vertex: an input curve it lies on, or -1
    std::pmr::vector<uint8_t> marked_;
    int32_t exemption_checks_ = 0;
};

const char* const kBreachNames[] = {"a quad edge shorter than 1/20 of its target size",
                                    "two vertices closer than 1/20 of their target size",
                                    "a quad corner of scaled Jacobian below the limit",
                                    "neighbouring quads whose areas (over their target cells) differ too much",
                                    "a gap in the domain that no quad covers (an edge of one quad off the loops)",
                                    "a corner or loop vertex of the input merged into a vertex away from it"};

}  // namespace

bool MeshContract::kept() const { return breach_count() == 0; }

int32_t MeshContract::breach_count() const {
    int32_t n = 0;
    for (const ContractBreach& b : breaches) n += b.count;
    return n;
}

MeshContract check_mesh_contract(const QuadMesh& mesh, const Layout& layout, const Domain& domain, const Metric& metric,
                                 const ContractLimits& limits, std::pmr::memory_resource* memory) {
    return ContractCheck(mesh, layout, domain, metric, limits, memory).run();
}

void require_mesh_contract(const MeshContract& contract, const ContractLimits& limits) {
    const double limit[] = {limits.min_edge, limits.min_edge, limits.min_scaled_jacobian, limits.max_area_ratio, 0, 0.1};
    for (int kind = 0; kind < int(BreachKind::count); ++kind) {
        const ContractBreach& b = contract.breaches[kind];
        if (b.count == 0) continue;
        char quad[32] = "";
        if (b.quad >= 0) std::snprintf(quad, sizeof quad, " in quad %d", b.quad);
        fail(Status::stage, {}, "mesh: %s (%d in all): the first%s near (%.9g, %.9g), %.3g against %.3g", kBreachNames[kind],
             b.count, quad, b.at.x, b.at.y, b.value, limit[kind]);
    }
}

}  // namespace crossblock
