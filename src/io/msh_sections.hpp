// What the triangle and the quad MSH 4.1 writers share: bounding boxes, and the loops' and features' curves.
#pragma once
#include <algorithm>
#include <cmath>
#include <memory_resource>
#include <string>

#include "geometry/domain.hpp"
#include "geometry/part_names.hpp"
#include "io/text.hpp"

namespace crossblock {

// A bounding box, written as "x0 y0 0 x1 y1 0 " as an entity's line wants it.
struct MshBox {
    double x0 = HUGE_VAL, y0 = HUGE_VAL, x1 = -HUGE_VAL, y1 = -HUGE_VAL;
    void add(Vec2 p) {
        x0 = std::min(x0, p.x); y0 = std::min(y0, p.y);
        x1 = std::max(x1, p.x); y1 = std::max(y1, p.y);
    }
    void put(std::pmr::string& out) const {
        for (double v : {x0, y0, 0.0, x1, y1, 0.0}) {
            append_number(out, v);
            out += ' ';
        }
    }
};

template <class Points>
MshBox msh_box(const Points& points) {
    MshBox box;
    for (Vec2 p : points) box.add(p);
    return box;
}

// Curve c + 1 is loop c, or feature c - loops. Its $PhysicalNames line: "1 <c+1> "<its name>"",
// "loop_<c>" for a loop without a name of its own (part_names.hpp).
inline void write_msh_curve_names(const Domain& d, std::pmr::string& out) {
    const int32_t loops = int32_t(d.loops.size()), curves = loops + int32_t(d.features.size());
    for (int32_t c = 0; c < curves; ++c) {
        out += "1 ";
        append_integer(out, c + 1);
        out += " \"";
        if (c < loops)
            append_loop_name(d, c, out);
        else
            append_feature_name(d, c - loops, out);
        out += "\"\n";
    }
}

// The curves' $Entities lines: tag, the loop's or feature's box, its one physical tag, no
// bounding points.
inline void write_msh_curve_entities(const Domain& d, std::pmr::string& out) {
    const int32_t loops = int32_t(d.loops.size()), curves = loops + int32_t(d.features.size());
    for (int32_t c = 0; c < curves; ++c) {
        append_integer(out, c + 1);
        out += ' ';
        msh_box(c < loops ? d.loops[std::size_t(c)].points : d.features[std::size_t(c - loops)].points).put(out);
        append_integer_line(out, {1, c + 1, 0});
    }
}

}  // namespace crossblock
