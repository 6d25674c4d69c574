// Blocks from the faces of the arc graph (paper §5, §7): validity (four corners, simply connected, covering the domain) and the LayoutBlock records.
#include "layout/blocks.hpp"

#include <algorithm>
#include <cmath>

#include "core/failure.hpp"

namespace crossblock {

void require_valid_blocks(const Domain& domain, const Layout& layout, const FaceSet& faces,
                          std::pmr::memory_resource* memory) {
    double total = 0;
    int32_t index = 0;
    for (int32_t c = 0; c < faces.cycle_count(); ++c) {
        if (!faces.inside[std::size_t(c)]) continue;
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
    if (!(std::fabs(total - domain.area) <= 1e-9 * std::fabs(domain.area)))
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
