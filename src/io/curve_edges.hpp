// The quad mesh's edges along the loops and features, curve by curve: what the MSH lines and the SU2 markers hold.
#pragma once
#include <cstdint>
#include <memory_resource>

#include "io/groups.hpp"
#include "layout/layout.hpp"
#include "quad/quad_mesh.hpp"

namespace crossblock {

// Curve c is loop c, or feature c - loops; an interior arc lies on none (-1).
inline int32_t curve_of_arc(const LayoutArc& a, int32_t loops) {
    return a.kind == ArcKind::boundary ? a.ref : a.kind == ArcKind::feature ? loops + a.ref : -1;
}

// The layout's arcs grouped by the curve they lie on, in arc order within a curve.
inline Groups arcs_by_curve(const Layout& l, int32_t loops, int32_t curves, std::pmr::memory_resource* r) {
    return group_by(int32_t(l.arcs.size()), curves,
                    [&](int32_t arc) { return curve_of_arc(l.arcs[std::size_t(arc)], loops); }, r);
}

// The mesh edges along an arc on a loop or feature: consecutive vertices of the arc, those of
// no length (both ends one vertex, where a side collapsed) left out. A loop's arcs run with
// the domain on their left, so its edges do too.
template <class Visit>
void arc_edges(const QuadMesh& m, int32_t arc, Visit&& visit) {
    for (int32_t k = m.arc_vertex_start[std::size_t(arc)]; k + 1 < m.arc_vertex_start[std::size_t(arc) + 1]; ++k) {
        int32_t a = m.arc_vertices[std::size_t(k)], b = m.arc_vertices[std::size_t(k) + 1];
        if (a != b) visit(a, b);
    }
}

// Every mesh edge of curve c (visit(a, b) with its two vertices), arc by arc.
template <class Visit>
void curve_edges(const QuadMesh& m, const Groups& curve_arcs, int32_t c, Visit&& visit) {
    for (int32_t i = curve_arcs.start[std::size_t(c)]; i < curve_arcs.start[std::size_t(c) + 1]; ++i)
        arc_edges(m, curve_arcs.order[std::size_t(i)], visit);
}

}  // namespace crossblock
