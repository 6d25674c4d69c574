// Quarter turns per sector round each layout node, from the field's corners and singularities (paper §5, §7).
#include "layout/sectors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/constants.hpp"
#include "geometry/vec3_math.hpp"
#include "layout/faces.hpp"
#include "layout/layout_geometry.hpp"

namespace crossblock {

namespace {

constexpr double kDirectionTolerance = 1e-6;  // radians: a fan's first arc against its field corner's start

// On a surface: the chart direction at mesh vertex v (field.edge_direction) of the loop or
// feature edge the chord v -> b leaves along, the edge whose direction in space is nearest
// the chord's. A loop or feature arc runs along mesh edges, so the chord lies on one, and that
// edge's direction in v's chart is the start of the fan it begins: no projection of the chord
// into a tangent plane, whose angles are not the chart's at a vertex with curvature.
double chord_chart_direction(const TriMesh& mesh, const CrossField& field, int32_t v, const Vec3& b) {
    const MeshEdges& e = field.edges;
    const Vec3 p = mesh.positions[std::size_t(v)];
    const Vec3 d = space::unit(space::sub(b, p));
    double best = -HUGE_VAL, direction = 0;
    for_each_cut_edge_at(e, v, [&](int32_t edge, int32_t other) {
        const Vec3 w = space::unit(space::sub(mesh.positions[std::size_t(other)], p));
        const double cosine = space::dot(w, d);
        if (cosine > best) {
            best = cosine;
            const std::size_t side = e.edge_vertices[2 * std::size_t(edge)] == v ? 0 : 1;
            direction = field.edge_direction[2 * std::size_t(edge) + side];
        }
    });
    return direction;
}

bool is_cut(const Layout& layout, int32_t h) {
    const ArcKind k = layout.arcs[std::size_t(half_edge_arc(h))].kind;
    return k == ArcKind::boundary || k == ArcKind::feature;
}

// A loop arc leaving its origin backwards has the domain on its right: the fan that begins
// there, counter-clockwise, lies outside.
bool outside_fan(const Layout& layout, int32_t h) {
    return half_edge_reversed(h) && layout.arcs[std::size_t(half_edge_arc(h))].kind == ArcKind::boundary;
}

double angle_gap(double a, double b) {
    double d = std::fmod(std::fabs(a - b), 2 * kPi);
    return std::min(d, 2 * kPi - d);
}

// How far the direction of a chord from a to b may be from the exact one: its ends carry a
// few roundings of their largest coordinate each (a landing is interpolated inside a mesh
// edge), so a short chord far from the origin points off by far more than 1e-6. A domain
// 1e-3 across shifted by 1e4 has points good to 2e-12, and a loop arc from a corner to a
// landing 1e-6 away points 2e-6 off.
double chord_direction_tolerance(Vec2 a, Vec2 b) {
    const double largest = std::max({std::fabs(a.x), std::fabs(a.y), std::fabs(b.x), std::fabs(b.y)});
    const Vec2 d = b - a;
    const double length = std::sqrt(dot(d, d));
    const double rounding = 16 * std::numeric_limits<double>::epsilon() * largest;
    return length > 0 ? std::max(kDirectionTolerance, rounding / length) : kDirectionTolerance;
}

// The n_c of the field corner at mesh vertex `vertex` whose fan begins in direction `start`
// (within `tolerance`, far below the least angle between two cut edges); 2 if the field lists
// none there.
int32_t fan_quarters(const CrossField& field, const std::pmr::vector<int32_t>& corners_by_vertex, int32_t vertex,
                     double start, double tolerance) {
    auto it = std::lower_bound(corners_by_vertex.begin(), corners_by_vertex.end(), vertex,
                               [&](int32_t c, int32_t v) { return field.corners[std::size_t(c)].vertex < v; });
    int32_t best = -1;
    double best_gap = tolerance;
    for (; it != corners_by_vertex.end() && field.corners[std::size_t(*it)].vertex == vertex; ++it) {
        double gap = angle_gap(field.corners[std::size_t(*it)].start, start);
        if (gap < best_gap) best_gap = gap, best = *it;
    }
    return best >= 0 ? field.corners[std::size_t(best)].n : 2;
}

// Shares q quarters among the sectors with the given angles: in proportion, largest
// remainder first, none below `floor_each`.
void apportion(const double* angle, int32_t count, int32_t q, int32_t floor_each, int32_t* out) {
    double total = 0;
    for (int32_t i = 0; i < count; ++i) total += angle[i];
    auto raw = [&](int32_t i) { return total > 0 ? angle[i] * q / total : double(q) / count; };
    int32_t sum = 0;
    for (int32_t i = 0; i < count; ++i) {
        out[i] = std::max(floor_each, int32_t(std::floor(raw(i))));
        sum += out[i];
    }
    while (sum < q) {
        int32_t best = 0;
        for (int32_t i = 1; i < count; ++i)
            if (raw(i) - out[i] > raw(best) - out[best]) best = i;
        ++out[best], ++sum;
    }
    while (sum > q) {
        int32_t best = -1;
        for (int32_t i = 0; i < count; ++i)
            if (out[i] > floor_each && (best < 0 || raw(i) - out[i] < raw(best) - out[best])) best = i;
        if (best < 0) break;
        --out[best], --sum;
    }
}

}  // namespace

void assign_sector_quarters(const TriMesh& mesh, const CrossField& field, Layout& layout,
                            std::pmr::memory_resource* memory) {
    const std::pmr::vector<uint8_t> all(memory);
    const Rotation r = build_rotation(layout, all, memory);
    layout.sector_quarters.assign(2 * layout.arcs.size(), 0);

    std::pmr::vector<int32_t> corners_by_vertex(memory);
    for (int32_t c = 0; c < int32_t(field.corners.size()); ++c) corners_by_vertex.push_back(c);
    std::sort(corners_by_vertex.begin(), corners_by_vertex.end(), [&](int32_t a, int32_t b) {
        int32_t va = field.corners[std::size_t(a)].vertex, vb = field.corners[std::size_t(b)].vertex;
        return va != vb ? va < vb : a < b;
    });

    std::pmr::vector<double> angle(memory);
    std::pmr::vector<int32_t> share(memory);
    for (int32_t v = 0; v < int32_t(layout.nodes.size()); ++v) {
        const int32_t d = r.degree(v);
        if (d == 0) continue;
        const LayoutNode& node = layout.nodes[std::size_t(v)];
        int32_t first = -1;  // a cut half-edge, where fans begin
        for (int32_t i = 0; i < d && first < 0; ++i)
            if (is_cut(layout, r.at(v, i))) first = i;
        if (first < 0 && node.kind == NodeKind::t_junction && d == 3) {
            // The stopped trace's last arc, and straight on (two quarters) across from it.
            int32_t arriving = -1;
            for (int32_t i = 0; i < d; ++i) {
                const int32_t h = r.at(v, i);
                const LayoutArc& arc = layout.arcs[std::size_t(half_edge_arc(h))];
                if (half_edge_reversed(h) && arc.ref == node.ref && (arriving < 0 || h > r.at(v, arriving)))
                    arriving = i;
            }
            if (arriving >= 0) {
                for (int32_t i = 0; i < d; ++i) layout.sector_quarters[std::size_t(r.at(v, i))] = 1;
                layout.sector_quarters[std::size_t(r.at(v, (arriving + 1) % d))] = 2;
                continue;
            }
        }
        const int32_t vertex = node.kind == NodeKind::corner ? field.corners[std::size_t(node.ref)].vertex : -1;
        for (int32_t i = 0; i < d;) {
            // The fan from sector i: up to the next cut half-edge (all the way round if none).
            const int32_t begin = first < 0 ? 0 : (first + i) % d;
            int32_t count = 1;
            while (count < d && !(first >= 0 && is_cut(layout, r.at(v, (begin + count) % d)))) ++count;
            const int32_t h0 = r.at(v, begin);
            int32_t q;
            if (first < 0)
                q = 4 + (node.kind == NodeKind::singularity ? field.singularities[std::size_t(node.ref)].k : 0);
            else if (outside_fan(layout, h0))
                q = 0;
            else if (vertex < 0)
                q = 2;
            else {
                if (layout.on_surface()) {
                    q = fan_quarters(field, corners_by_vertex, vertex,
                                     chord_chart_direction(mesh, field, vertex, half_edge_space_point(layout, h0, 1)),
                                     kDirectionTolerance);
                } else {
                    const Vec2 a = half_edge_point(layout, h0, 0), b = half_edge_point(layout, h0, 1);
                    const Vec2 p = b - a;
                    q = fan_quarters(field, corners_by_vertex, vertex, std::atan2(p.y, p.x), chord_direction_tolerance(a, b));
                }
            }
            angle.assign(std::size_t(count), 0);
            share.assign(std::size_t(count), 0);
            for (int32_t k = 0; k < count; ++k)
                angle[std::size_t(k)] = sector_angle(layout, r.at(v, (begin + k) % d), r.at(v, (begin + k + 1) % d));
            apportion(angle.data(), count, q, q > 0 && count <= q ? 1 : 0, share.data());
            for (int32_t k = 0; k < count; ++k)
                layout.sector_quarters[std::size_t(r.at(v, (begin + k) % d))] = int8_t(share[std::size_t(k)]);
            i += count;
        }
    }
}

void absorb_sectors(Layout& layout, int32_t arc, int32_t pred_from, int32_t pred_to) {
    auto& q = layout.sector_quarters;
    const int32_t h = 2 * arc;
    if (pred_from != h) q[std::size_t(pred_from)] = int8_t(q[std::size_t(pred_from)] + q[std::size_t(h)]);
    if (pred_to != h + 1) q[std::size_t(pred_to)] = int8_t(q[std::size_t(pred_to)] + q[std::size_t(h + 1)]);
}

}  // namespace crossblock
