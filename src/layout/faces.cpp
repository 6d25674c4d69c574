// The faces of the layout's arc graph (paper §5, §7): rotation order round each node, face cycles, inside/outside, holes and corners of each face.
#include "layout/faces.hpp"

#include <algorithm>
#include <cmath>

#include "core/constants.hpp"
#include "geometry/vec3_math.hpp"
#include "layout/layout_geometry.hpp"

namespace crossblock {

namespace {


Vec2 arc_point(const Layout& layout, int32_t arc, int32_t i) {
    return layout.points[std::size_t(layout.arcs[std::size_t(arc)].first + i)];
}

// Direction angle from the start of h to its k-th point (k >= 1, clamped to its last); on a
// surface in the tangent plane of h's origin node.
double leaving_angle(const Layout& layout, int32_t h, int32_t k) {
    int32_t n = half_edge_point_count(layout, h);
    if (layout.on_surface()) {
        const Vec3 d = space::sub(half_edge_space_point(layout, h, std::min(k, n - 1)), half_edge_space_point(layout, h, 0));
        return tangent_angle(layout.nodes[std::size_t(half_edge_origin(layout, h))].normal, d);
    }
    Vec2 d = half_edge_point(layout, h, std::min(k, n - 1)) - half_edge_point(layout, h, 0);
    return std::atan2(d.y, d.x);
}

// On a surface: the mean of the normals at a cycle's points, the direction its area is
// measured along (the cycle's points seen from there, as if flat).
Vec3 cycle_normal(const Layout& layout, const int32_t* halves, int32_t count) {
    Vec3 sum{};
    for (int32_t k = 0; k < count; ++k)
        for (int32_t i = 0; i + 1 < half_edge_point_count(layout, halves[k]); ++i) {
            const Vec3 n = half_edge_normal(layout, halves[k], i);
            sum = Vec3{sum.x + n.x, sum.y + n.y, sum.z + n.z};
        }
    return space::unit(sum);
}

// Point i along h as seen along a cycle's normal on a surface (in a plane across it); the
// point itself in the plane.
struct CycleView {
    const Layout& layout;
    Vec3 u, v;
    bool surface;
    CycleView(const Layout& l, const int32_t* halves, int32_t count) : layout(l), surface(l.on_surface()) {
        if (surface) tangent_axes(cycle_normal(l, halves, count), u, v);
    }
    Vec2 at(int32_t h, int32_t i) const {
        if (!surface) return half_edge_point(layout, h, i);
        const Vec3 p = half_edge_space_point(layout, h, i);
        return Vec2{space::dot(p, u), space::dot(p, v)};
    }
};

// Even-odd containment of p in the polyline of a closed half-edge sequence (on a surface,
// both seen along the cycle's normal).
bool cycle_contains(const Layout& layout, const int32_t* halves, int32_t count, int32_t probe_h) {
    const CycleView view(layout, halves, count);
    const Vec2 p = view.at(probe_h, 0);
    bool in = false;
    for (int32_t k = 0; k < count; ++k) {
        int32_t n = half_edge_point_count(layout, halves[k]);
        for (int32_t i = 0; i + 1 < n; ++i) {
            Vec2 a = view.at(halves[k], i), b = view.at(halves[k], i + 1);
            if ((a.y > p.y) != (b.y > p.y)) {
                double x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
                if (x > p.x) in = !in;
            }
        }
    }
    return in;
}

}  // namespace

int32_t half_edge_origin(const Layout& layout, int32_t h) {
    const LayoutArc& a = layout.arcs[std::size_t(half_edge_arc(h))];
    return half_edge_reversed(h) ? a.to : a.from;
}

int32_t half_edge_target(const Layout& layout, int32_t h) {
    const LayoutArc& a = layout.arcs[std::size_t(half_edge_arc(h))];
    return half_edge_reversed(h) ? a.from : a.to;
}

int32_t half_edge_point_count(const Layout& layout, int32_t h) {
    return layout.arcs[std::size_t(half_edge_arc(h))].count;
}

Vec2 half_edge_point(const Layout& layout, int32_t h, int32_t i) {
    int32_t a = half_edge_arc(h);
    return half_edge_reversed(h) ? arc_point(layout, a, layout.arcs[std::size_t(a)].count - 1 - i)
                                 : arc_point(layout, a, i);
}

// The face's sector runs counter-clockwise from h_out to the way back along h_in (all the
// way round the tip of a dangling arc).
double face_angle(const Layout& layout, int32_t h_in, int32_t h_out) { return sector_angle(layout, h_out, h_in ^ 1); }

double sector_angle(const Layout& layout, int32_t h, int32_t g) {
    if (g == h) return 2 * kPi;
    double a = leaving_angle(layout, g, 1) - leaving_angle(layout, h, 1);
    while (a <= 0) a += 2 * kPi;
    while (a > 2 * kPi) a -= 2 * kPi;
    return a;
}

double cycle_area(const Layout& layout, const int32_t* halves, int32_t count) {
    if (count == 0) return 0;
    const CycleView view(layout, halves, count);
    Vec2 o = view.at(halves[0], 0);
    double sum = 0;
    for (int32_t k = 0; k < count; ++k) {
        int32_t n = half_edge_point_count(layout, halves[k]);
        for (int32_t i = 0; i + 1 < n; ++i)
            sum += cross(view.at(halves[k], i) - o, view.at(halves[k], i + 1) - o);
    }
    return sum / 2;
}

void count_turns(const Layout& layout, const int32_t* halves, int32_t count, int32_t& corners, int32_t& bad) {
    corners = 0;
    bad = 0;
    for (int32_t i = 0; i < count; ++i) {
        // The face turns at the origin of halves[i] through the sector from it to the twin of the one before.
        int32_t q = layout.sector_quarters[std::size_t(halves[i])];
        if (q == 1)
            ++corners;
        else if (q != 2)
            ++bad;
    }
}

Vec2 point_inside(const Layout& layout, const int32_t* halves, int32_t count, std::pmr::memory_resource* memory) {
    std::pmr::vector<double> ys(memory), xs(memory);
    for (int32_t k = 0; k < count; ++k) {
        int32_t n = half_edge_point_count(layout, halves[k]);
        for (int32_t i = 0; i + 1 < n; ++i) ys.push_back(half_edge_point(layout, halves[k], i).y);
    }
    if (ys.empty()) return {};
    std::sort(ys.begin(), ys.end());
    ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
    if (ys.size() < 2) return half_edge_point(layout, halves[0], 0);
    // Halfway across the widest gap between vertex heights: the line meets no vertex.
    std::size_t best = 0;
    for (std::size_t i = 1; i + 1 < ys.size(); ++i)
        if (ys[i + 1] - ys[i] > ys[best + 1] - ys[best]) best = i;
    double y = (ys[best] + ys[best + 1]) / 2;
    for (int32_t k = 0; k < count; ++k) {
        int32_t n = half_edge_point_count(layout, halves[k]);
        for (int32_t i = 0; i + 1 < n; ++i) {
            Vec2 a = half_edge_point(layout, halves[k], i), b = half_edge_point(layout, halves[k], i + 1);
            if ((a.y < y) != (b.y < y)) xs.push_back(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
        }
    }
    std::sort(xs.begin(), xs.end());
    if (xs.size() < 2) return half_edge_point(layout, halves[0], 0);
    std::size_t widest = 0;
    for (std::size_t i = 0; i + 1 < xs.size(); i += 2)
        if (xs[i + 1] - xs[i] > xs[widest + 1] - xs[widest]) widest = i;
    return {(xs[widest] + xs[widest + 1]) / 2, y};
}

Rotation build_rotation(const Layout& layout, const std::pmr::vector<uint8_t>& arc_alive,
                        std::pmr::memory_resource* memory) {
    Rotation r(memory);
    const int32_t halves = 2 * int32_t(layout.arcs.size());
    const std::size_t nodes = layout.nodes.size();
    auto alive = [&](int32_t a) { return arc_alive.empty() || arc_alive[std::size_t(a)] != 0; };
    r.start.assign(nodes + 1, 0);
    r.position.assign(std::size_t(halves), -1);
    for (int32_t h = 0; h < halves; ++h)
        if (alive(half_edge_arc(h))) ++r.start[std::size_t(half_edge_origin(layout, h)) + 1];
    for (std::size_t v = 0; v < nodes; ++v) r.start[v + 1] += r.start[v];
    r.out.assign(std::size_t(r.start[nodes]), -1);
    {
        std::pmr::vector<int32_t> fill(r.start.begin(), r.start.end() - 1, memory);
        for (int32_t h = 0; h < halves; ++h)
            if (alive(half_edge_arc(h))) r.out[std::size_t(fill[std::size_t(half_edge_origin(layout, h))]++)] = h;
    }
    struct Key {
        double first, second;
        int32_t h;
    };
    std::pmr::vector<Key> keys(memory);
    for (std::size_t v = 0; v < nodes; ++v) {
        keys.clear();
        for (int32_t i = r.start[v]; i < r.start[v + 1]; ++i) {
            int32_t h = r.out[std::size_t(i)];
            keys.push_back({leaving_angle(layout, h, 1), leaving_angle(layout, h, 2), h});
        }
        std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
            if (a.first != b.first) return a.first < b.first;
            if (a.second != b.second) return a.second < b.second;
            return a.h < b.h;
        });
        for (std::size_t i = 0; i < keys.size(); ++i) {
            r.out[std::size_t(r.start[v]) + i] = keys[i].h;
            r.position[std::size_t(keys[i].h)] = int32_t(i);
        }
    }
    return r;
}

FaceSet build_faces(const Layout& layout, const std::pmr::vector<uint8_t>& arc_alive,
                    std::pmr::memory_resource* memory) {
    FaceSet f(memory);
    const int32_t arcs = int32_t(layout.arcs.size());
    const int32_t halves = 2 * arcs;
    auto alive = [&](int32_t a) { return arc_alive.empty() || arc_alive[std::size_t(a)] != 0; };
    const Rotation r = build_rotation(layout, arc_alive, memory);

    // The face on the left of h continues with the outgoing half-edge just before h's twin
    // in counter-clockwise order: the sharpest left turn.
    f.next.assign(std::size_t(halves), -1);
    f.face_of.assign(std::size_t(halves), -1);
    for (int32_t h = 0; h < halves; ++h) {
        if (!alive(half_edge_arc(h))) continue;
        const int32_t v = half_edge_target(layout, h);
        const int32_t deg = r.degree(v);
        f.next[std::size_t(h)] = r.at(v, (r.position[std::size_t(h ^ 1)] + deg - 1) % deg);
    }
    f.cycle_start.push_back(0);
    for (int32_t h = 0; h < halves; ++h) {
        if (!alive(half_edge_arc(h)) || f.face_of[std::size_t(h)] >= 0) continue;
        int32_t c = f.cycle_count();
        int32_t g = h;
        do {
            f.face_of[std::size_t(g)] = c;
            f.cycle.push_back(g);
            g = f.next[std::size_t(g)];
        } while (g != h && f.face_of[std::size_t(g)] < 0);
        f.cycle_start.push_back(int32_t(f.cycle.size()));
    }

    // Scale for what counts as zero area: a cycle round a tree of arcs.
    double lo_x = HUGE_VAL, hi_x = -HUGE_VAL, lo_y = HUGE_VAL, hi_y = -HUGE_VAL;
    for (const Vec2& p : layout.points) {
        lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x);
        lo_y = std::min(lo_y, p.y), hi_y = std::max(hi_y, p.y);
    }
    double extent = std::max(hi_x - lo_x, hi_y - lo_y);
    if (layout.on_surface()) {
        double lo_z = HUGE_VAL, hi_z = -HUGE_VAL;
        for (const Vec3& p : layout.space_points) lo_z = std::min(lo_z, p.z), hi_z = std::max(hi_z, p.z);
        extent = std::max(extent, hi_z - lo_z);
    }
    const double zero_area = 1e-12 * extent * extent;

    const int32_t cycles = f.cycle_count();
    f.area.assign(std::size_t(cycles), 0);
    f.inside.assign(std::size_t(cycles), 0);
    f.holes.assign(std::size_t(cycles), 0);
    f.corners.assign(std::size_t(cycles), 0);
    f.bad_turns.assign(std::size_t(cycles), 0);
    std::pmr::vector<uint8_t> domain_side(std::size_t(cycles), 0, memory);
    for (int32_t c = 0; c < cycles; ++c) {
        const int32_t* hs = &f.cycle[std::size_t(f.cycle_start[std::size_t(c)])];
        f.area[std::size_t(c)] = cycle_area(layout, hs, f.size(c));
        bool outside = false;
        for (int32_t i = 0; i < f.size(c); ++i)
            if (half_edge_reversed(hs[i]) && layout.arcs[std::size_t(half_edge_arc(hs[i]))].kind == ArcKind::boundary)
                outside = true;
        domain_side[std::size_t(c)] = !outside;
        f.inside[std::size_t(c)] = !outside && f.area[std::size_t(c)] > zero_area;
        count_turns(layout, hs, f.size(c), f.corners[std::size_t(c)], f.bad_turns[std::size_t(c)]);
    }
    // A domain-side cycle that encloses nothing is the inner boundary of the face round it.
    for (int32_t c = 0; c < cycles; ++c) {
        if (!domain_side[std::size_t(c)] || f.inside[std::size_t(c)]) continue;
        const int32_t probe = f.at(c, 0);
        int32_t best = -1;
        for (int32_t d = 0; d < cycles; ++d) {
            if (!f.inside[std::size_t(d)]) continue;
            if (best >= 0 && f.area[std::size_t(d)] >= f.area[std::size_t(best)]) continue;
            if (cycle_contains(layout, &f.cycle[std::size_t(f.cycle_start[std::size_t(d)])], f.size(d), probe)) best = d;
        }
        if (best >= 0) ++f.holes[std::size_t(best)];
    }
    return f;
}

}  // namespace crossblock
