// Corners moved between two faces at a node they share, from too many to too few: the repair of layout/move_corners.hpp.
#include "layout/move_corners.hpp"

#include "layout/faces.hpp"

namespace crossblock {

int32_t move_corners(Layout& layout, std::pmr::memory_resource* memory) {
    const std::pmr::vector<uint8_t> all(memory);
    FaceSet f = build_faces(layout, all, memory);
    const Rotation r = build_rotation(layout, all, memory);
    auto usable = [&](int32_t c) {
        return f.inside[std::size_t(c)] && f.holes[std::size_t(c)] == 0 && f.bad_turns[std::size_t(c)] == 0;
    };
    int32_t moved = 0;
    // The sector from outgoing half-edge h is where face_of[h] turns at h's origin.
    for (int32_t v = 0; v < int32_t(layout.nodes.size()); ++v)
        for (int32_t i = 0; i < r.degree(v); ++i)
            for (int32_t j = 0; j < r.degree(v); ++j) {
                const int32_t many = r.at(v, i), few = r.at(v, j);
                const int32_t fm = f.face_of[std::size_t(many)], ff = f.face_of[std::size_t(few)];
                if (i == j || fm == ff || !usable(fm) || !usable(ff)) continue;
                if (f.corners[std::size_t(fm)] <= 4 || f.corners[std::size_t(ff)] >= 4) continue;
                if (layout.sector_quarters[std::size_t(many)] != 1 || layout.sector_quarters[std::size_t(few)] != 2)
                    continue;
                layout.sector_quarters[std::size_t(many)] = 2;
                layout.sector_quarters[std::size_t(few)] = 1;
                --f.corners[std::size_t(fm)];
                ++f.corners[std::size_t(ff)];
                ++moved;
            }
    return moved;
}

}  // namespace crossblock
