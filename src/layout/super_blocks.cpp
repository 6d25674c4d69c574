// Super-block merging (paper §7, design §1): greedy removal of interior arcs between blocks whose union is a block, then the layout packed again.
#include "layout/super_blocks.hpp"

#include <cmath>

#include "core/constants.hpp"
#include "geometry/vec3_math.hpp"
#include "layout/faces.hpp"
#include "layout/layout_geometry.hpp"
#include "layout/sectors.hpp"

namespace crossblock {

namespace {

// Appends a copy of point k (with its point in space and normal on a surface).
void copy_point(Layout& layout, std::size_t k) {
    const Vec2 p = layout.points[k];
    layout.points.push_back(p);
    if (!layout.on_surface()) return;
    const Vec3 x = layout.space_points[k], n = layout.point_normals[k];
    layout.space_points.push_back(x);
    layout.point_normals.push_back(n);
}

// Removes node n if it is a landing or a T-junction left between two arcs of one loop or one
// separatrix: they become one arc.
void dissolve(Layout& layout, std::pmr::vector<uint8_t>& arc_alive, std::pmr::vector<uint8_t>& node_alive, int32_t n) {
    const LayoutNode node = layout.nodes[std::size_t(n)];
    if (node.kind != NodeKind::landing && node.kind != NodeKind::t_junction) return;
    int32_t incident[3] = {-1, -1, -1};
    int32_t degree = 0;
    for (int32_t a = 0; a < int32_t(layout.arcs.size()) && degree < 3; ++a) {
        if (!arc_alive[std::size_t(a)]) continue;
        const LayoutArc& arc = layout.arcs[std::size_t(a)];
        if (arc.from == n) incident[degree++] = a;
        if (arc.to == n && degree < 3) incident[degree++] = a;
    }
    if (degree != 2 || incident[0] == incident[1]) return;
    int32_t first = incident[0], second = incident[1];
    if (layout.arcs[std::size_t(first)].to != n) std::swap(first, second);
    const LayoutArc a = layout.arcs[std::size_t(first)], b = layout.arcs[std::size_t(second)];
    if (a.kind != b.kind || a.ref != b.ref) return;
    const bool a_reversed = a.to != n, b_reversed = b.from != n;
    // A loop's arcs keep the domain on their left: never turn one round.
    if (a.kind == ArcKind::boundary && (a_reversed || b_reversed)) return;
    LayoutArc joined;
    joined.from = a_reversed ? a.to : a.from;
    joined.to = b_reversed ? b.from : b.to;
    joined.kind = a.kind;
    joined.ref = a.ref;
    joined.first = int32_t(layout.points.size());
    for (int32_t i = 0; i < a.count; ++i) copy_point(layout, std::size_t(a.first + (a_reversed ? a.count - 1 - i : i)));
    for (int32_t i = 1; i < b.count; ++i) copy_point(layout, std::size_t(b.first + (b_reversed ? b.count - 1 - i : i)));
    joined.count = a.count + b.count - 1;
    layout.arcs.push_back(joined);
    // Its ends keep the sectors of the arcs they continue.
    layout.sector_quarters.push_back(layout.sector_quarters[std::size_t(2 * first + (a_reversed ? 1 : 0))]);
    layout.sector_quarters.push_back(layout.sector_quarters[std::size_t(2 * second + (b_reversed ? 0 : 1))]);
    arc_alive.push_back(1);
    arc_alive[std::size_t(first)] = 0;
    arc_alive[std::size_t(second)] = 0;
    node_alive[std::size_t(n)] = 0;
}

// How far a face is from a block: corners off four, a bad turn worse than any count.
int32_t defect(int32_t corners, int32_t bad) { return bad > 0 ? 1000 : corners > 4 ? corners - 4 : 4 - corners; }
int32_t defect(const FaceSet& f, int32_t c) {
    return f.holes[std::size_t(c)] > 0 ? 1000 : defect(f.corners[std::size_t(c)], f.bad_turns[std::size_t(c)]);
}

// A face's turn from h_in to h_out spans its quarter count to within 45 degrees.
bool turn_looks_right(const Layout& layout, int32_t h_in, int32_t h_out) {
    const double quarters = face_angle(layout, h_in, h_out) / (kPi / 2);
    return std::fabs(quarters - layout.sector_quarters[std::size_t(h_out)]) < 0.5;
}

// The most a merged block's side may turn, along its arcs and at the side vertices on it: a
// side round a quarter of a hole turns 90 degrees; a block that wraps round one (a C) cannot
// be filled by a transfinite grid, whose lines run straight across it and fold.
constexpr double kMostSideTurn = 2 * kPi / 3;

double polyline_turn(const Layout& layout, int32_t h) {
    const int32_t n = half_edge_point_count(layout, h);
    double turn = 0;
    for (int32_t i = 1; i + 1 < n; ++i) {
        if (layout.on_surface()) {
            // Seen from the side the surface's normal at the point faces.
            const Vec3 p = half_edge_space_point(layout, h, i);
            turn += turn_about(half_edge_normal(layout, h, i), space::sub(p, half_edge_space_point(layout, h, i - 1)),
                               space::sub(half_edge_space_point(layout, h, i + 1), p));
            continue;
        }
        const Vec2 a = half_edge_point(layout, h, i) - half_edge_point(layout, h, i - 1);
        const Vec2 b = half_edge_point(layout, h, i + 1) - half_edge_point(layout, h, i);
        turn += std::atan2(cross(a, b), dot(a, b));
    }
    return turn;
}

// Whether every side of the face (a cycle of half-edges, corners where the sector holds one
// quarter) turns by at most kMostSideTurn either way.
bool sides_turn_little(const Layout& layout, const int32_t* cycle, int32_t count) {
    int32_t start = -1;
    for (int32_t i = 0; i < count && start < 0; ++i)
        if (layout.sector_quarters[std::size_t(cycle[i])] == 1) start = i;
    if (start < 0) return false;
    double turn = 0;
    for (int32_t k = 0; k < count; ++k) {
        const int32_t i = (start + k) % count, h = cycle[i];
        if (layout.sector_quarters[std::size_t(h)] == 1) {
            turn = 0;
        } else {
            turn += kPi - face_angle(layout, cycle[(i + count - 1) % count], h);
        }
        turn += polyline_turn(layout, h);
        if (std::fabs(turn) > kMostSideTurn) return false;
    }
    return true;
}

}  // namespace

int32_t merge_super_blocks(Layout& layout, std::pmr::vector<uint8_t>& arc_alive, std::pmr::vector<uint8_t>& node_alive,
                           std::pmr::memory_resource* memory, bool repair) {
    int32_t merged = 0;
    FaceSet faces = build_faces(layout, arc_alive, memory);
    std::pmr::vector<int32_t> union_cycle(memory);
    std::pmr::vector<int32_t> node_stamp(layout.nodes.size(), -1, memory);
    std::pmr::vector<int32_t> arc_stamp(memory);
    int32_t stamp = 0;
    for (bool changed = true; changed;) {
        changed = false;
        for (int32_t a = 0; a < int32_t(layout.arcs.size()); ++a) {
            if (!arc_alive[std::size_t(a)] || layout.arcs[std::size_t(a)].kind != ArcKind::interior) continue;
            // A loop of one arc: its sectors would fold into themselves.
            if (layout.arcs[std::size_t(a)].from == layout.arcs[std::size_t(a)].to) continue;
            const int32_t fa = faces.face_of[2 * std::size_t(a)], fb = faces.face_of[2 * std::size_t(a) + 1];
            if (fa == fb || !faces.inside[std::size_t(fa)] || !faces.inside[std::size_t(fb)]) continue;
            if (repair && faces.holes[std::size_t(fa)] + faces.holes[std::size_t(fb)] > 0) continue;
            const bool both_blocks = faces.valid_block(fa) && faces.valid_block(fb);
            if (both_blocks == repair) continue;
            // The union's boundary: fa after the arc, then fb after its twin.
            union_cycle.clear();
            for (int32_t f : {fa, fb}) {
                const int32_t m = faces.size(f);
                int32_t at = 0;
                while (half_edge_arc(faces.at(f, at)) != a) ++at;
                for (int32_t i = 1; i < m; ++i) union_cycle.push_back(faces.at(f, (at + i) % m));
            }
            ++stamp;
            arc_stamp.resize(layout.arcs.size(), -1);
            bool simple = !union_cycle.empty();
            for (int32_t h : union_cycle) {
                int32_t& ns = node_stamp[std::size_t(half_edge_origin(layout, h))];
                int32_t& as = arc_stamp[std::size_t(half_edge_arc(h))];
                if (ns == stamp || as == stamp) simple = false;
                ns = stamp;
                as = stamp;
            }
            if (!simple) continue;
            // Tried with the arc's sectors absorbed by those before its half-edges round their
            // origins (the next of their twins), put back if the union is no block.
            const int32_t pred_from = faces.next[2 * std::size_t(a) + 1], pred_to = faces.next[2 * std::size_t(a)];
            const int8_t keep_from = layout.sector_quarters[std::size_t(pred_from)];
            const int8_t keep_to = layout.sector_quarters[std::size_t(pred_to)];
            absorb_sectors(layout, a, pred_from, pred_to);
            int32_t corners = 0, bad = 0;
            count_turns(layout, union_cycle.data(), int32_t(union_cycle.size()), corners, bad);
            // The sectors joined at the arc's ends must look like what they count: no 240-degree
            // "side" where three blocks met at a 3-valent singular point.
            bool shaped = true;
            for (std::size_t i = 0; i < union_cycle.size(); ++i) {
                const int32_t h = union_cycle[i];
                if (h == pred_from || h == pred_to)
                    shaped = shaped && turn_looks_right(layout, union_cycle[(i + union_cycle.size() - 1) % union_cycle.size()], h);
            }
            // Merging blocks must give a block that looks like one; a repair must bring the
            // faces nearer four corners (a 2-corner lens into a 6-corner face, 3 into 5), and
            // may leave a side that bends by more than 45 degrees.
            const bool take = repair ? defect(corners, bad) < defect(faces, fa) + defect(faces, fb)
                                     : corners == 4 && bad == 0 && shaped &&
                                           sides_turn_little(layout, union_cycle.data(), int32_t(union_cycle.size()));
            if (!take) {
                layout.sector_quarters[std::size_t(pred_to)] = keep_to;
                layout.sector_quarters[std::size_t(pred_from)] = keep_from;
                continue;
            }
            arc_alive[std::size_t(a)] = 0;
            ++merged;
            const int32_t from = layout.arcs[std::size_t(a)].from, to = layout.arcs[std::size_t(a)].to;
            dissolve(layout, arc_alive, node_alive, from);
            if (to != from) dissolve(layout, arc_alive, node_alive, to);
            faces = build_faces(layout, arc_alive, memory);
            changed = true;
        }
    }
    return merged;
}

void compact_layout(Layout& layout, const std::pmr::vector<uint8_t>& arc_alive,
                    const std::pmr::vector<uint8_t>& node_alive, std::pmr::memory_resource* memory) {
    std::pmr::vector<int32_t> renumber(layout.nodes.size(), -1, memory);
    std::pmr::vector<LayoutNode> nodes(memory);
    for (std::size_t n = 0; n < layout.nodes.size(); ++n) {
        if (!node_alive[n]) continue;
        renumber[n] = int32_t(nodes.size());
        nodes.push_back(layout.nodes[n]);
    }
    std::pmr::vector<LayoutArc> arcs(memory);
    std::pmr::vector<Vec2> points(memory);
    std::pmr::vector<Vec3> space_points(memory), normals(memory);
    std::pmr::vector<int8_t> quarters(memory);
    for (std::size_t a = 0; a < layout.arcs.size(); ++a) {
        if (!arc_alive[a]) continue;
        quarters.push_back(layout.sector_quarters[2 * a]);
        quarters.push_back(layout.sector_quarters[2 * a + 1]);
        LayoutArc arc = layout.arcs[a];
        const int32_t first = int32_t(points.size());
        for (int32_t i = 0; i < arc.count; ++i) {
            const std::size_t k = std::size_t(arc.first + i);
            points.push_back(layout.points[k]);
            if (!layout.on_surface()) continue;
            space_points.push_back(layout.space_points[k]);
            normals.push_back(layout.point_normals[k]);
        }
        arc.first = first;
        arc.from = renumber[std::size_t(arc.from)];
        arc.to = renumber[std::size_t(arc.to)];
        arcs.push_back(arc);
    }
    layout.nodes.swap(nodes);
    layout.arcs.swap(arcs);
    layout.points.swap(points);
    if (layout.on_surface()) {
        layout.space_points.swap(space_points);
        layout.point_normals.swap(normals);
    }
    layout.sector_quarters.swap(quarters);
}

}  // namespace crossblock
