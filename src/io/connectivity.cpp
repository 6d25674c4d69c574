// Block connectivity writer beside the PLOT3D grid: which run of which grid side meets which (design §7, docs/connectivity.md).
//
// The format, version 1 (docs/connectivity.md has an example). Line-based text, tokens split
// by single spaces, every index 1-based like PLOT3D's:
//
//   # crossblock block connectivity 1
//   <number of grids>
//   then one line per run, grid by grid (g = 1, 2, ...), side by side (1..4), along the side:
//   g s i1 i2 -> grid g2 s2 k1 k2           shared with a run of grid g2's side s2
//   g s i1 i2 -> grid g2 s2 k1 k2 feature F the same, the run lying on feature F
//   g s i1 i2 -> boundary loop L            on loop L (0 the outer, then the holes)
//   g s i1 i2 -> boundary feature F         on feature F, with quads on this side only
//                                           (beside a collapsed block)
//   and after "loop L" or "feature F" the part's name where it has one of its own (issue 16):
//   g s i1 i2 -> boundary loop 1 wall
//
// Grid g is PLOT3D block g (mesh.grids[g - 1]), of (ni + 1) x (nj + 1) points. Its sides:
// 1 is j = 1, 2 is i = ni + 1, 3 is j = nj + 1, 4 is i = 1. A point of a side is numbered by
// the grid index that runs along it: i on sides 1 and 3, j on sides 2 and 4. A run covers
// the points i1 < i2 of its side; point i1 is the partner side's point k1 and i2 is k2, the
// points between following linearly: k1 > k2 means the partner runs the other way. Loop
// and feature numbers are 0-based, as in the geometry text. Every edge of every grid side
// is in exactly one run; a run is maximal (the next edge has another partner, or continues
// the partner's side elsewhere, or leaves the feature). A grid-grid run has its mirror line.
#include <algorithm>

#include "core/failure.hpp"
#include "io/quad_files.hpp"
#include "io/text.hpp"

namespace crossblock {

namespace {

constexpr int32_t kNone = -1;

// A grid side's edge, as both a key (its undirected end ids) and a place (grid, side, position).
struct SideEdge {
    int32_t low = 0, high = 0;
    int32_t grid = 0, side = 0, position = 0;  // side 0..3 (written 1..4), position 0-based
    bool starts_low = false;                   // the side runs from `low` to `high` here
};

// An edge of a loop or feature arc: where an edge of no partner, or a feature's, lies.
struct CurveEdge {
    int32_t low = 0, high = 0;
    ArcKind kind = ArcKind::boundary;
    int32_t ref = 0;
};

bool key_less(int32_t a_low, int32_t a_high, int32_t b_low, int32_t b_high) {
    return a_low != b_low ? a_low < b_low : a_high < b_high;
}

int32_t side_edge_count(const StructuredGrid& g, int32_t side) { return side % 2 == 0 ? g.ni : g.nj; }

// The mesh vertex at point t (0-based) along a side, in the side's own index direction.
int32_t side_vertex(const QuadMesh& m, const StructuredGrid& g, int32_t side, int32_t t) {
    int32_t i = 0, j = 0;
    switch (side) {
        case 0: i = t, j = 0; break;
        case 1: i = g.ni, j = t; break;
        case 2: i = t, j = g.nj; break;
        default: i = 0, j = t; break;
    }
    return m.grid_vertices[std::size_t(g.first + j * (g.ni + 1) + i)];
}

// What one edge of a side meets: another grid's edge (its points matching this edge's two),
// or a loop, or a feature seen from one side only.
struct Target {
    enum Kind { grid, loop, lone_feature } kind = grid;
    int32_t grid_index = kNone, side = kNone;
    int32_t at_start = 0, at_end = 0;  // partner points (0-based) of this edge's first and second point
    int32_t ref = kNone;               // loop, or lone feature
    int32_t feature = kNone;           // the feature a grid-grid edge lies on
};

bool continues(const Target& run, const Target& next) {
    if (run.kind != next.kind || run.ref != next.ref || run.feature != next.feature) return false;
    if (run.kind != Target::grid) return true;
    // The same partner side, carrying on from the run's last point in the run's direction.
    return run.grid_index == next.grid_index && run.side == next.side && next.at_start == run.at_end &&
           next.at_end - next.at_start == run.at_end - run.at_start;
}

class ConnectivityWriter {
public:
    ConnectivityWriter(const Domain& domain, const Layout& layout, const QuadMesh& mesh, std::pmr::memory_resource* r)
        : domain_(domain), layout_(layout), mesh_(mesh), edges_(r), order_(r), partner_(r), side_start_(r),
          curve_edges_(r) {}

    void write(std::pmr::string& out) {
        collect_side_edges();
        pair_side_edges();
        collect_curve_edges();
        out += "# crossblock block connectivity 1\n";
        append_integer(out, int64_t(mesh_.grids.size()));
        out += '\n';
        for (int32_t g = 0; g < int32_t(mesh_.grids.size()); ++g)
            for (int32_t side = 0; side < 4; ++side) write_side(g, side, out);
    }

private:
    void collect_side_edges() {
        for (int32_t g = 0; g < int32_t(mesh_.grids.size()); ++g) {
            const StructuredGrid& grid = mesh_.grids[std::size_t(g)];
            for (int32_t side = 0; side < 4; ++side) {
                side_start_.push_back(int32_t(edges_.size()));
                for (int32_t p = 0; p < side_edge_count(grid, side); ++p) {
                    const int32_t a = side_vertex(mesh_, grid, side, p), b = side_vertex(mesh_, grid, side, p + 1);
                    if (a == b)
                        fail(Status::internal, {}, "connectivity: grid %d side %d has an edge of one vertex at point %d",
                             g + 1, side + 1, p + 1);
                    edges_.push_back({std::min(a, b), std::max(a, b), g, side, p, a < b});
                }
            }
        }
    }

    // Sorting by key puts the (at most two) uses of an undirected edge next to each other.
    void pair_side_edges() {
        order_.resize(edges_.size());
        for (std::size_t k = 0; k < order_.size(); ++k) order_[k] = int32_t(k);
        std::sort(order_.begin(), order_.end(), [&](int32_t a, int32_t b) {
            const SideEdge &x = edges_[std::size_t(a)], &y = edges_[std::size_t(b)];
            return key_less(x.low, x.high, y.low, y.high) || (x.low == y.low && x.high == y.high && a < b);
        });
        partner_.assign(edges_.size(), kNone);
        for (std::size_t k = 0; k < order_.size();) {
            std::size_t end = k + 1;
            const SideEdge& e = edges_[std::size_t(order_[k])];
            while (end < order_.size() && edges_[std::size_t(order_[end])].low == e.low &&
                   edges_[std::size_t(order_[end])].high == e.high)
                ++end;
            if (end - k > 2)
                fail(Status::internal, {}, "connectivity: the edge of vertices %d and %d is on %d grid sides", e.low, e.high,
                     int(end - k));
            if (end - k == 2) {
                partner_[std::size_t(order_[k])] = order_[k + 1];
                partner_[std::size_t(order_[k + 1])] = order_[k];
            }
            k = end;
        }
    }

    void collect_curve_edges() {
        for (std::size_t e = 0; e + 1 < mesh_.arc_vertex_start.size() && e < layout_.arcs.size(); ++e) {
            const LayoutArc& arc = layout_.arcs[e];
            if (arc.kind == ArcKind::interior) continue;
            for (int32_t k = mesh_.arc_vertex_start[e]; k + 1 < mesh_.arc_vertex_start[e + 1]; ++k) {
                const int32_t a = mesh_.arc_vertices[std::size_t(k)], b = mesh_.arc_vertices[std::size_t(k + 1)];
                if (a != b) curve_edges_.push_back({std::min(a, b), std::max(a, b), arc.kind, arc.ref});
            }
        }
        // Loops before features on one edge, so a lookup finds the loop first.
        std::sort(curve_edges_.begin(), curve_edges_.end(), [](const CurveEdge& x, const CurveEdge& y) {
            if (x.low != y.low || x.high != y.high) return key_less(x.low, x.high, y.low, y.high);
            return x.kind != y.kind ? x.kind < y.kind : x.ref < y.ref;
        });
    }

    // The first loop or feature arc edge of kind `kind` between the two ids, or kNone.
    int32_t curve_of(const SideEdge& e, ArcKind kind) const {
        auto it = std::lower_bound(curve_edges_.begin(), curve_edges_.end(), e, [](const CurveEdge& c, const SideEdge& s) {
            return key_less(c.low, c.high, s.low, s.high);
        });
        for (; it != curve_edges_.end() && it->low == e.low && it->high == e.high; ++it)
            if (it->kind == kind) return it->ref;
        return kNone;
    }

    Target target_of(int32_t index) const {
        const SideEdge& e = edges_[std::size_t(index)];
        Target t;
        t.feature = curve_of(e, ArcKind::feature);
        const int32_t other = partner_[std::size_t(index)];
        if (other != kNone) {
            const SideEdge& o = edges_[std::size_t(other)];
            t.grid_index = o.grid;
            t.side = o.side;
            const bool same_way = o.starts_low == e.starts_low;
            t.at_start = same_way ? o.position : o.position + 1;
            t.at_end = same_way ? o.position + 1 : o.position;
            return t;
        }
        t.ref = curve_of(e, ArcKind::boundary);
        if (t.ref != kNone) {
            t.kind = Target::loop;
            t.feature = kNone;
            return t;
        }
        if (t.feature != kNone) {
            t.kind = Target::lone_feature;
            t.ref = t.feature;
            t.feature = kNone;
            return t;
        }
        fail(Status::internal, {}, "connectivity: edge %d of grid %d side %d (vertices %d, %d) has no other grid and is on no loop",
             e.position + 1, e.grid + 1, e.side + 1, e.low, e.high);
    }

    void write_side(int32_t g, int32_t side, std::pmr::string& out) const {
        const int32_t first = side_start_[std::size_t(4 * g + side)];
        const int32_t count = side_edge_count(mesh_.grids[std::size_t(g)], side);
        for (int32_t p = 0; p < count;) {
            const Target run = target_of(first + p);
            Target last = run;
            int32_t q = p + 1;
            for (; q < count; ++q) {
                const Target next = target_of(first + q);
                if (!continues(last, next)) break;
                last = next;
            }
            write_run(g, side, p, q, run, last, out);
            p = q;
        }
    }

    // " F", or " F NAME" for a part with a name of its own: unnamed parts keep the lines they had.
    void put_part(bool feature, int32_t index, std::pmr::string& out) const {
        out += ' ';
        append_integer(out, index);
        const bool named = feature ? domain_.features[std::size_t(index)].named : domain_.loops[std::size_t(index)].named;
        if (!named) return;
        out += ' ';
        out += feature ? domain_.features[std::size_t(index)].name : domain_.loops[std::size_t(index)].name;
    }

    // The run of edges [p, q) of the side: points p .. q, 1-based on the page.
    void write_run(int32_t g, int32_t side, int32_t p, int32_t q, const Target& first, const Target& last,
                   std::pmr::string& out) const {
        for (int32_t v : {g + 1, side + 1, p + 1, q + 1}) {
            append_integer(out, v);
            out += ' ';
        }
        out += "-> ";
        switch (first.kind) {
            case Target::grid:
                out += "grid";
                for (int32_t v : {first.grid_index + 1, first.side + 1, first.at_start + 1, last.at_end + 1}) {
                    out += ' ';
                    append_integer(out, v);
                }
                if (first.feature != kNone) {
                    out += " feature";
                    put_part(true, first.feature, out);
                }
                break;
            case Target::loop:
                out += "boundary loop";
                put_part(false, first.ref, out);
                break;
            case Target::lone_feature:
                out += "boundary feature";
                put_part(true, first.ref, out);
                break;
        }
        out += '\n';
    }

    const Domain& domain_;
    const Layout& layout_;
    const QuadMesh& mesh_;
    std::pmr::vector<SideEdge> edges_;      // grid by grid, side by side, along the side
    std::pmr::vector<int32_t> order_;       // edges_ indices sorted by key
    std::pmr::vector<int32_t> partner_;     // per edges_ entry: the other side's edge, or kNone
    std::pmr::vector<int32_t> side_start_;  // per (grid, side): its first edges_ entry
    std::pmr::vector<CurveEdge> curve_edges_;
};

}  // namespace

void write_connectivity(const Domain& domain, const Layout& layout, const QuadMesh& mesh, std::pmr::string& out) {
    ConnectivityWriter(domain, layout, mesh, out.get_allocator().resource()).write(out);
}

}  // namespace crossblock
