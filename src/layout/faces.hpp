// The faces of the layout's planar arc graph: half-edges sorted by angle round each node, face cycles by next = previous-in-rotation, which faces lie inside the domain, and their corners (paper §5, §7, Fig. 20).
#pragma once
#include <cstdint>
#include <memory_resource>
#include <vector>

#include "core/vec2.hpp"
#include "layout/layout.hpp"

namespace crossblock {

// Half-edge h runs arc h / 2 forward (h even) or backward (h odd): the encoding of
// LayoutBlock's block_arcs.
inline int32_t half_edge_arc(int32_t h) { return h >> 1; }
inline bool half_edge_reversed(int32_t h) { return (h & 1) != 0; }
int32_t half_edge_origin(const Layout& layout, int32_t h);
int32_t half_edge_target(const Layout& layout, int32_t h);
int32_t half_edge_point_count(const Layout& layout, int32_t h);
Vec2 half_edge_point(const Layout& layout, int32_t h, int32_t i);  // i-th point along h

// Interior angle of a face at the node between incoming half-edge h_in and outgoing h_out,
// measured inside the face (on the left), in (0, 2 pi].
double face_angle(const Layout& layout, int32_t h_in, int32_t h_out);
// The counter-clockwise angle from outgoing half-edge h to outgoing half-edge g round their
// common origin, in (0, 2 pi]; 2 pi when g == h.
double sector_angle(const Layout& layout, int32_t h, int32_t g);

// The living outgoing half-edges round each node, counter-clockwise from the -x direction:
// node v's are out[start[v] .. start[v + 1]); position[h] is h's place among them (-1 if dead).
struct Rotation {
    explicit Rotation(std::pmr::memory_resource* m) : start(m), out(m), position(m) {}
    std::pmr::vector<int32_t> start, out, position;
    int32_t degree(int32_t v) const { return start[std::size_t(v) + 1] - start[std::size_t(v)]; }
    int32_t at(int32_t v, int32_t i) const { return out[std::size_t(start[std::size_t(v)] + i)]; }
};
Rotation build_rotation(const Layout& layout, const std::pmr::vector<uint8_t>& arc_alive,
                        std::pmr::memory_resource* memory);

// The face structure of the arcs whose alive flag is set (all when alive is empty).
struct FaceSet {
    explicit FaceSet(std::pmr::memory_resource* m)
        : next(m), face_of(m), cycle_start(m), cycle(m), area(m), inside(m), holes(m), corners(m),
          bad_turns(m) {}
    std::pmr::vector<int32_t> next;         // per half-edge; -1 for a dead arc's
    std::pmr::vector<int32_t> face_of;      // per half-edge: its cycle; -1 for a dead arc's
    std::pmr::vector<int32_t> cycle_start;  // cycle c is cycle[cycle_start[c] .. cycle_start[c + 1])
    std::pmr::vector<int32_t> cycle;        // starting at its lowest half-edge
    std::pmr::vector<double> area;          // signed, of the cycle's polyline
    std::pmr::vector<uint8_t> inside;       // 1: a face of the domain (area > 0, not outside a loop)
    std::pmr::vector<int32_t> holes;        // per cycle: inside cycles of area <= 0 it surrounds
    std::pmr::vector<int32_t> corners;      // per cycle: nodes where the field turns a quarter
    std::pmr::vector<int32_t> bad_turns;    // per cycle: nodes where it turns 0, 3 or 4 quarters
    int32_t cycle_count() const { return int32_t(cycle_start.size()) - 1; }
    int32_t size(int32_t c) const { return cycle_start[std::size_t(c) + 1] - cycle_start[std::size_t(c)]; }
    int32_t at(int32_t c, int32_t i) const { return cycle[std::size_t(cycle_start[std::size_t(c)] + i)]; }
    // A block: inside, simply connected, four corners, no other turn.
    bool valid_block(int32_t c) const {
        return inside[std::size_t(c)] && holes[std::size_t(c)] == 0 && corners[std::size_t(c)] == 4 &&
               bad_turns[std::size_t(c)] == 0;
    }
};

FaceSet build_faces(const Layout& layout, const std::pmr::vector<uint8_t>& arc_alive,
                    std::pmr::memory_resource* memory);

// Signed area (shoelace) of a closed sequence of half-edges.
double cycle_area(const Layout& layout, const int32_t* halves, int32_t count);
// Counts the corners (sectors of one quarter turn, Layout::sector_quarters) and the bad turns
// (neither one nor two) of a closed sequence of half-edges.
void count_turns(const Layout& layout, const int32_t* halves, int32_t count, int32_t& corners, int32_t& bad);
// A point strictly inside the polygon of a closed sequence of half-edges (of positive area).
Vec2 point_inside(const Layout& layout, const int32_t* halves, int32_t count, std::pmr::memory_resource* memory);

}  // namespace crossblock
