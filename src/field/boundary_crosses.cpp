// Step 2 of Alg. 1: crosses fixed on loops and features, aligned with the boundary, and Eq. 10 at corners (paper §4.2).
#include <algorithm>
#include <cmath>

#include "core/failure.hpp"
#include "field/angles.hpp"
#include "field/field_steps.hpp"
#include "geometry/surface.hpp"

namespace crossblock {

namespace {

// The angle at v of triangle t, between its edges to a and b.
double angle_at(Vec2 v, Vec2 a, Vec2 b) {
    Vec2 p = a - v, q = b - v;
    return std::atan2(cross(p, q), dot(p, q));
}

struct Fan {
    double start = 0;  // direction of the first edge
    double angle = 0;  // counter-clockwise through the domain to the last edge
    double end = 0;    // on a surface: direction of the last edge, as its last triangle sees it
    int32_t first_edge = -1, last_edge = -1;
};

// The fans round v: maximal runs of triangles joined across edges that are not cut. A fan
// starts at the triangle whose clockwise edge is cut, so fans come in the order of their first
// triangles in the vertex's triangle list: deterministic.
template <class Visit>
void for_each_fan(const TriMesh& m, const CrossField& f, int32_t v, Visit&& visit) {
    const MeshEdges& e = f.edges;
    const int32_t begin = e.vertex_triangle_start[std::size_t(v)];
    const int32_t end = e.vertex_triangle_start[std::size_t(v) + 1];
    const Vec2 pv = m.vertices[std::size_t(v)];
    for (int32_t s = begin; s < end; ++s) {
        int32_t t = e.vertex_triangles[std::size_t(s)];
        int32_t i = corner_of(m, t, v);
        // Triangle (v, a, b) turns counter-clockwise from edge va to edge vb; va is opposite b.
        if (!edge_is_cut(m.edge_tags[std::size_t(3 * t + (i + 2) % 3)])) continue;
        Fan fan;
        fan.first_edge = e.triangle_edges[std::size_t(3 * t + (i + 2) % 3)];
        fan.start = f.planar ? direction_in_frame(f, v, pv, m.vertices[std::size_t(m.triangles[std::size_t(3 * t + (i + 1) % 3)])])
                             : f.corner_direction[std::size_t(3 * t + i)];
        for (int32_t steps = 0;; ++steps) {
            if (steps > end - begin)
                throw Failure(Status::internal, {}, "field: a fan round a boundary vertex does not close");
            if (f.planar) {
                Vec2 a = m.vertices[std::size_t(m.triangles[std::size_t(3 * t + (i + 1) % 3)])];
                Vec2 b = m.vertices[std::size_t(m.triangles[std::size_t(3 * t + (i + 2) % 3)])];
                fan.angle += angle_at(pv, a, b);
            } else {
                fan.angle += f.corner_angle[std::size_t(3 * t + i)];  // in v's chart, as the start
            }
            std::size_t vb = std::size_t(3 * t + (i + 1) % 3);  // edge vb is opposite a
            if (edge_is_cut(m.edge_tags[vb])) {
                fan.last_edge = e.triangle_edges[vb];
                if (!f.planar) fan.end = f.corner_direction[std::size_t(3 * t + i)] + f.corner_angle[std::size_t(3 * t + i)];
                break;
            }
            t = m.neighbours[vb];
            i = corner_of(m, t, v);
        }
        visit(fan);
    }
}

// The quarter turns a cross makes across a fan, seen from the boundary on both sides:
// angle - (misfit at the first edge) + (misfit at the last) is a whole number of quarter turns.
// The misfits are those find_singularities gives the cut edges, so Poincare-Hopf adds up.
int32_t quarter_turns(const TriMesh& m, const CrossField& f, int32_t v, const Fan& fan) {
    if (!f.planar) {
        // Each side of a cut is its own edge of the cut surface: the misfits as the fan's own
        // triangles see them (find_singularities reads them the same way).
        const double theta = f.theta[std::size_t(v)];
        return int32_t(std::lround((fan.angle - reduce_quarter(theta - fan.start) + reduce_quarter(theta - fan.end)) /
                                   kQuarterTurn));
    }
    double misfit_first = boundary_misfit(m, f, v, fan.first_edge);
    double misfit_last = boundary_misfit(m, f, v, fan.last_edge);
    return int32_t(std::lround((fan.angle - misfit_first + misfit_last) / kQuarterTurn));
}

// One cross serves every fan round a feature vertex, and their n_c add up to 4 (each cut edge's
// misfit enters one fan with + and the other with -). Eq. 10 on the widest fan alone leaves
// the wedge inside a sharp bend (under 45 degrees) with n_c = 0: a face corner where the
// field does not turn, which no block can have. A sharp bend is a corner of the feature on
// both sides, so the wedge gets what validate_domain gives a sharp loop corner, n_c = 1 (an
// acute block corner), and the reflex side the 3 that remain. Tried fan by fan, narrowest
// first; a vertex where Eq. 10 on the widest fan leaves no fan empty keeps that cross.
void no_empty_fan(const TriMesh& m, CrossField& f, int32_t v, const std::pmr::vector<Fan>& fans) {
    auto all_turn = [&]() {
        for (const Fan& fan : fans)
            if (quarter_turns(m, f, v, fan) < 1) return false;
        return true;
    };
    if (all_turn()) return;
    const double kept = f.theta[std::size_t(v)];
    // Fans in order of (angle, index): each pass takes the least one after the last tried.
    auto after = [&](std::size_t i, std::size_t j) {
        return fans[i].angle > fans[j].angle || (fans[i].angle == fans[j].angle && i > j);
    };
    std::size_t last = fans.size();
    for (std::size_t pass = 0; pass < fans.size(); ++pass) {
        std::size_t next = fans.size();
        for (std::size_t i = 0; i < fans.size(); ++i)
            if ((last == fans.size() || after(i, last)) && (next == fans.size() || after(next, i))) next = i;
        last = next;
        const Fan& fan = fans[next];
        const int32_t n = std::max(1, int32_t(std::lround(fan.angle / kQuarterTurn)));
        f.theta[std::size_t(v)] = canonical_cross(fan.start + 0.5 * fan.angle + (n % 2 ? kPi / 4 : 0.0));
        if (all_turn()) return;
    }
    f.theta[std::size_t(v)] = kept;
}

}  // namespace

double boundary_misfit(const TriMesh& m, const CrossField& f, int32_t v, int32_t edge) {
    if (!f.planar) {
        // The edge from v, in v's chart (the planar code's direction a -> b is this or its
        // reverse: the same modulo pi/2).
        return reduce_quarter(f.theta[std::size_t(v)] - edge_direction_at(f, v, edge));
    }
    const int32_t a = f.edges.edge_vertices[std::size_t(2 * edge)], b = f.edges.edge_vertices[std::size_t(2 * edge + 1)];
    return reduce_quarter(f.theta[std::size_t(v)] -
                          direction_in_frame(f, v, m.vertices[std::size_t(a)], m.vertices[std::size_t(b)]));
}

void assign_boundary_crosses(const Domain& domain, const TriMesh& m, CrossField& f,
                             std::pmr::memory_resource* memory) {
    const std::size_t nv = m.vertices.size();
    f.theta.assign(nv, 0.0);
    f.fixed.assign(nv, 0);
    f.corners.clear();

    // Loop point k of loop l is vertex input_vertices[(points of loops before l) + k].
    std::pmr::vector<int32_t> domain_corner(nv, -1, memory);
    {
        std::pmr::vector<int32_t> loop_start(domain.loops.size() + 1, 0, memory);
        for (std::size_t l = 0; l < domain.loops.size(); ++l)
            loop_start[l + 1] = loop_start[l] + int32_t(domain.loops[l].points.size());
        for (std::size_t c = 0; c < domain.corners.size(); ++c) {
            const Corner& k = domain.corners[c];
            int32_t v = m.input_vertices[std::size_t(loop_start[std::size_t(k.loop)] + k.vertex)];
            domain_corner[std::size_t(v)] = int32_t(c);
        }
    }

    // On a surface the loop corners come from the Surface (Eq. 10 on intrinsic angles).
    std::pmr::vector<int32_t> surface_corner_n(memory);
    if (domain.is_surface()) {
        surface_corner_n.assign(nv, -1);
        for (const SurfaceCorner& c : domain.surface->corners)
            if (std::size_t(c.vertex) < nv) surface_corner_n[std::size_t(c.vertex)] = c.n;
    }

    // Euler characteristic of the surface cut along loops and features: a vertex counts once
    // per fan, a feature edge twice (once per side).
    int64_t cut_vertices = 0;
    std::pmr::vector<Fan> fans(memory);
    for (std::size_t v = 0; v < nv; ++v) {
        const bool has_triangles = f.edges.vertex_triangle_start[v + 1] > f.edges.vertex_triangle_start[v];
        if (!(m.vertex_flags[v] & (kVertexLoop | kVertexFeature))) {
            cut_vertices += has_triangles;
            continue;
        }
        fans.clear();
        for_each_fan(m, f, int32_t(v), [&](const Fan& fan) { fans.push_back(fan); });
        if (fans.empty())
            throw Failure(Status::internal, {}, "field: a loop or feature vertex has no cut edge");
        cut_vertices += int64_t(fans.size());

        // One cross per vertex: Eq. 10 on its widest fan (the only one on a loop), bisector
        // aligned for even n_c, offset by pi/4 for odd.
        std::size_t widest = 0;
        for (std::size_t i = 1; i < fans.size(); ++i)
            if (fans[i].angle > fans[widest].angle) widest = i;
        const Fan& w = fans[widest];
        const int32_t corner = domain_corner[v];
        // On a loop alone the Domain has decided (validate_domain: Eq. 10 on the exact input
        // angle, 2 where it is no corner); rounding the fan's angle again could disagree at a
        // tie such as 135 degrees.
        const bool loop_only = fans.size() == 1 && !(m.vertex_flags[v] & kVertexFeature);
        const int32_t surface_n = surface_corner_n.empty() ? -1 : surface_corner_n[v];
        int32_t n = corner >= 0 && fans.size() == 1   ? domain.corners[std::size_t(corner)].n
                    : loop_only && surface_n >= 0     ? surface_n
                    : loop_only                       ? 2
                                                      : int32_t(std::lround(w.angle / kQuarterTurn));
        double c = w.start + 0.5 * w.angle + (n % 2 ? kPi / 4 : 0.0);
        f.theta[v] = canonical_cross(c);
        f.fixed[v] = 1;
        if (fans.size() > 1) no_empty_fan(m, f, int32_t(v), fans);

        for (const Fan& fan : fans) {
            FieldCorner fc;
            fc.vertex = int32_t(v);
            fc.angle = fan.angle;
            fc.start = fan.start;
            fc.n = quarter_turns(m, f, int32_t(v), fan);
            fc.domain_corner = corner;
            if (fc.n != 2 || corner >= 0 || surface_n >= 0) f.corners.push_back(fc);
        }
    }

    int64_t cut_edges = 0;
    for (int32_t tag : f.edges.edge_tags) cut_edges += 1 + tag_is_feature(tag);
    f.euler_characteristic = int32_t(cut_vertices - cut_edges + m.triangle_count());
}

}  // namespace crossblock
