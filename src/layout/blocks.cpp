// Blocks from the faces of the arc graph (paper §5, §7): validity (four corners, simply connected, covering the domain) and the LayoutBlock records.
#include "layout/blocks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/failure.hpp"

namespace crossblock {

namespace {

constexpr double kRelativeArea = 1e-9;  // of the domain's area: the sum of many shoelaces
constexpr double kRoundings = 8;        // coordinate roundings a boundary point of a block may carry

// How far the blocks' area may be from the domain's. Their boundary is not the loops' exact
// polygon: Steiner points on loop edges and landings inside mesh edges are interpolated, each
// off its edge by a few roundings of a coordinate, that is of the largest coordinate M (not of
// the domain's size: a domain 1e-3 across, 1e4 from the origin, knows its points to 5e-9 of
// its size). Moving every point of a boundary of length P by r changes the area by at most
// r P. Both terms scale with the square of a uniform scaling; the second grows with a shift,
// as the precision of the points shrinks.
double area_tolerance(const Domain& domain) {
    double perimeter = 0, largest = 0;
    for (const Loop& loop : domain.loops) {
        const std::size_t n = loop.points.size();
        for (std::size_t i = 0; i < n; ++i) {
            const Vec2 a = loop.points[i], b = loop.points[(i + 1) % n];
            perimeter += std::sqrt(dot(b - a, b - a));
            largest = std::max({largest, std::fabs(a.x), std::fabs(a.y)});
        }
    }
    const double rounding = kRoundings * std::numeric_limits<double>::epsilon() * largest;
    return kRelativeArea * std::fabs(domain.area) + rounding * perimeter;
}

}  // namespace

void require_valid_blocks(const Domain& domain, const Layout& layout, const FaceSet& faces,
                          std::pmr::memory_resource* memory) {
    double total = 0;
    int32_t index = 0;
    for (int32_t c = 0; c < faces.cycle_count(); ++c) {
        if (!faces.inside[std::size_t(c)]) continue;
        if (!faces.valid_block(c) && layout.on_surface()) {
            // A point of its boundary in space: the first node round it.
            const Vec3 p = layout.nodes[std::size_t(half_edge_origin(layout, faces.at(c, 0)))].space_at;
            int32_t holes = faces.holes[std::size_t(c)];
            fail(Status::stage, {},
                 "layout: block %d is not a quad: %d corners, %d other turns%s, a corner of it at (%.9g, %.9g, %.9g)",
                 index, faces.corners[std::size_t(c)], faces.bad_turns[std::size_t(c)],
                 holes > 0 ? ", not simply connected (a hole inside)" : "", p.x, p.y, p.z);
        }
        if (!faces.valid_block(c)) {
            Vec2 p = point_inside(layout, &faces.cycle[std::size_t(faces.cycle_start[std::size_t(c)])], faces.size(c),
                                  memory);
            int32_t holes = faces.holes[std::size_t(c)];
            fail(Status::stage, {},
                 "layout: block %d is not a quad: %d corners, %d other turns%s, a point inside it (%.9g, %.9g)", index,
                 faces.corners[std::size_t(c)], faces.bad_turns[std::size_t(c)],
                 holes > 0 ? ", not simply connected (a hole inside)" : "", p.x, p.y);
        }
        total += faces.area[std::size_t(c)];
        ++index;
    }
    // On a surface a block's area is that of its boundary seen along its mean normal, not of
    // the surface inside: no sum to compare with the surface's area.
    if (layout.on_surface()) return;
    if (!(std::fabs(total - domain.area) <= area_tolerance(domain)))
        fail(Status::stage, {}, "layout: the %d blocks cover an area of %.17g, the domain's is %.17g", index, total,
             domain.area);
}

void fill_blocks(Layout& layout, const FaceSet& faces) {
    layout.blocks.clear();
    layout.block_arcs.clear();
    for (int32_t c = 0; c < faces.cycle_count(); ++c) {
        if (!faces.inside[std::size_t(c)]) continue;
        const int32_t m = faces.size(c);
        int32_t at[4] = {0, 0, 0, 0}, k = 0;
        for (int32_t i = 0; i < m && k < 4; ++i)
            if (layout.sector_quarters[std::size_t(faces.at(c, i))] == 1) at[k++] = i;
        int32_t lowest = 0;
        for (int32_t s = 1; s < 4; ++s)
            if (half_edge_origin(layout, faces.at(c, at[s])) < half_edge_origin(layout, faces.at(c, at[lowest])))
                lowest = s;
        LayoutBlock b;
        b.first = int32_t(layout.block_arcs.size());
        b.count = m;
        const int32_t start = at[lowest];
        for (int32_t i = 0; i < m; ++i) layout.block_arcs.push_back(faces.at(c, (start + i) % m));
        for (int32_t s = 0; s < 4; ++s) {
            int32_t pos = at[(lowest + s) % 4];
            b.corners[s] = half_edge_origin(layout, faces.at(c, pos));
            b.side_start[s] = (pos - start + m) % m;
        }
        b.side_start[4] = m;
        for (int32_t s = 0; s < 4; ++s) {
            const int32_t pos = b.side_start[s];
            const double angle = face_angle(layout, layout.block_arcs[std::size_t(b.first + (pos + m - 1) % m)],
                                            layout.block_arcs[std::size_t(b.first + pos)]);
            if (layout.blocks.empty() && s == 0) layout.min_corner_angle = angle;
            layout.min_corner_angle = std::min(layout.min_corner_angle, angle);
        }
        b.area = faces.area[std::size_t(c)];
        layout.blocks.push_back(b);
    }
}

}  // namespace crossblock
