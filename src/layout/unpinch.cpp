// Pinched singular points moved out of sharp wedges (see unpinch.hpp).
#include "layout/unpinch.hpp"

#include <cmath>
#include <cstddef>

#include "core/predicates.hpp"

namespace crossblock {

namespace {

constexpr double kClear = 0.1;       // target sizes: the least landing length, twice the contract's shortest edge
constexpr double kSharp = kPi / 4;   // a wedge under this has n_c = 1 by Eq. 10's floor (docs/layout.md)
constexpr double kSlideStep = 0.05;  // target sizes: the step of the slide
constexpr double kMaxSlide = 4.0;    // target sizes: how far from where the field put it a point may go
constexpr double kEnds = 1e-9;       // of an edge: how far past its ends a ray still meets it
constexpr double kLandingTurn = 95 * kPi / 180;  // from the bisector: the new landings cross the wedge
                                                // nearly square, just enough past it that the kite stays convex

double metric_length(const Metric& metric, const std::pmr::vector<Vec2>& p) {
    double s = 0;
    for (std::size_t i = 1; i < p.size(); ++i) s += metric.length(p[i - 1], p[i]);
    return s;
}

double euclidean_length(const std::pmr::vector<Vec2>& p) {
    double s = 0;
    for (std::size_t i = 1; i < p.size(); ++i) s += std::hypot(p[i].x - p[i - 1].x, p[i].y - p[i - 1].y);
    return s;
}

Vec2 unit(double angle) { return {std::cos(angle), std::sin(angle)}; }

struct Hit {
    int32_t edge = -1;
    double param = 0;  // along the edge, from its first vertex
    Vec2 at{0, 0};
    double t = HUGE_VAL;
};

// The first loop or feature edge the ray from p along d meets.
Hit cast_onto_curves(const TriMesh& mesh, const MeshEdges& edges, Vec2 p, Vec2 d) {
    Hit best;
    for (int32_t e = 0; e < edges.edge_count(); ++e) {
        if (!edge_is_cut(edges.edge_tags[std::size_t(e)])) continue;
        const Vec2 a = mesh.vertices[std::size_t(edges.edge_vertices[2 * std::size_t(e)])];
        const Vec2 b = mesh.vertices[std::size_t(edges.edge_vertices[2 * std::size_t(e) + 1])];
        const Vec2 ab = b - a, ap = a - p;
        const double den = cross(d, ab);
        if (den == 0) continue;
        const double t = cross(ap, ab) / den, u = cross(ap, d) / den;
        // A ray through a mesh vertex meets both its edges a rounding error outside them.
        if (!(t > 0) || u < -kEnds || u > 1 + kEnds || t >= best.t) continue;
        const double on = std::fmin(1.0, std::fmax(0.0, u));
        best = Hit{e, on, a + on * ab, t};
    }
    return best;
}

bool segments_meet(Vec2 p, Vec2 q, Vec2 a, Vec2 b) {
    const int o1 = orient2d_sign(p, q, a), o2 = orient2d_sign(p, q, b);
    const int o3 = orient2d_sign(a, b, p), o4 = orient2d_sign(a, b, q);
    return o1 * o2 <= 0 && o3 * o4 <= 0 && (o1 | o2 | o3 | o4) != 0;
}

// Whether segment pq meets the path pts from its point `from` on.
bool crosses_path(const std::pmr::vector<Vec2>& pts, std::size_t from, Vec2 p, Vec2 q) {
    for (std::size_t i = from + 1; i < pts.size(); ++i)
        if (segments_meet(p, q, pts[i - 1], pts[i])) return true;
    return false;
}

// Whether segment pq meets a separatrix other than the three of the point being moved.
bool crosses_others(const Separatrices& s, std::size_t first, Vec2 p, Vec2 q) {
    for (std::size_t l = 0; l < s.lines.size(); ++l) {
        if (l >= first && l < first + 3) continue;
        if (crosses_path(s.lines[l].points, 0, p, q)) return true;
    }
    return false;
}

// Whether another separatrix stops where the move changes things: on the singular point, on
// either landing, or on the part of the third line before its point `keep`.
bool disturbs_others(const Separatrices& s, std::size_t first, std::size_t third, std::size_t keep, int32_t singular) {
    for (const Separatrix& l : s.lines) {
        if (l.end == SeparatrixEnd::singularity && l.end_ref == singular) return true;
        if (l.end != SeparatrixEnd::t_junction && l.end != SeparatrixEnd::joined) continue;
        const std::size_t target = std::size_t(l.end_ref);
        if (target < first || target >= first + 3) continue;
        if (target != third) return true;
        if (l.end == SeparatrixEnd::t_junction && std::size_t(l.end_segment) < keep) return true;
    }
    return false;
}

// The sharp corner whose wedge holds p, nearest first: a field corner with n_c = 1 and an
// angle under kSharp, p within its angle and kMaxSlide sizes of its tip. -1 if none.
int32_t wedge_holding(const TriMesh& mesh, const CrossField& field, const Metric& metric, Vec2 p) {
    int32_t best = -1;
    double best_distance = kMaxSlide;
    for (std::size_t c = 0; c < field.corners.size(); ++c) {
        const FieldCorner& fc = field.corners[c];
        if (fc.n != 1 || !(fc.angle < kSharp)) continue;
        const Vec2 tip = mesh.vertices[std::size_t(fc.vertex)], d = p - tip;
        const double off = std::remainder(std::atan2(d.y, d.x) - (fc.start + 0.5 * fc.angle), 2 * kPi);
        const double distance = metric.length(tip, p);
        if (std::fabs(off) < 0.5 * fc.angle && distance < best_distance) {
            best = int32_t(c);
            best_distance = distance;
        }
    }
    return best;
}

// A new place for the point: on the wedge's bisector, the landings shot from there.
struct Place {
    Vec2 at;
    Hit landing[2];    // for shorts[0], shorts[1]
    std::size_t keep;  // the third line goes on from its point keep (0 when it is withdrawn)
};

}  // namespace

int32_t unpinch_singularities(const TriMesh& mesh, const CrossField& field, const Metric& metric,
                              Separatrices& separatrices) {
    if (mesh.is_surface()) return 0;  // the move is planar geometry; surfaces keep their points
    std::pmr::vector<Separatrix>& lines = separatrices.lines;
    const MeshEdges& edges = field.edges;
    int32_t moved = 0;
    for (std::size_t first = 0; first < lines.size();) {
        const Separatrix& head = lines[first];
        if (head.source != SeparatrixSource::singularity) break;  // the corners' lines follow
        std::size_t count = 1;
        while (first + count < lines.size() && lines[first + count].source == SeparatrixSource::singularity &&
               lines[first + count].source_index == head.source_index)
            ++count;
        const std::size_t group = first;
        first += count;
        if (count != 3 || field.singularities[std::size_t(head.source_index)].k != -1) continue;

        // Two short landings and a third line, in a sharp wedge.
        std::size_t shorts[2] = {0, 0}, third = 0;
        int32_t short_count = 0;
        for (std::size_t i = group; i < group + 3; ++i) {
            const Separatrix& l = lines[i];
            if (l.end == SeparatrixEnd::boundary && short_count < 2 && metric_length(metric, l.points) < kClear)
                shorts[short_count++] = i;
            else
                third = i;
        }
        if (short_count != 2) continue;
        const Vec2 s = head.points.front();
        const int32_t corner = wedge_holding(mesh, field, metric, s);
        if (corner < 0) continue;
        const FieldCorner& fc = field.corners[std::size_t(corner)];
        const Vec2 tip = mesh.vertices[std::size_t(fc.vertex)];
        const double bisector = fc.start + 0.5 * fc.angle;
        const Vec2 b = unit(bisector);
        const Hit wall = cast_onto_curves(mesh, edges, s, b);
        const double step = kSlideStep * metric.size_at(s);
        if (wall.edge < 0 || !(step > 0)) continue;
        // One landing on each side of the wedge: left of the bisector (the fan's last edge,
        // counter-clockwise) or right of it (its first).
        bool left[2];
        for (int32_t k = 0; k < 2; ++k) {
            const double side = cross(b, lines[shorts[k]].points.back() - tip);
            left[k] = side > 0;
            if (side == 0) left[1 - k] = left[k];  // on the bisector: no side, refused below
        }
        if (left[0] == left[1]) continue;

        // The first place along the bisector, beyond the point, where the landings (kLandingTurn
        // either side of the bisector) are long enough and land on the wedge's own sides: the
        // curves the old ones landed on, seen from the tip within half the wedge's angle of its
        // side (not a later piece of the same loop).
        const Separatrix& g = lines[third];
        const double from = dot(s - tip, b);
        Place chosen{{0, 0}, {}, 0};
        bool found = false;
        for (double t = from + step; t < from + 0.5 * wall.t && !found; t += step) {
            const Vec2 p = tip + t * b;
            if (metric.length(s, p) > kMaxSlide) break;
            Place place{p, {}, 0};
            bool clear = true;
            for (int32_t k = 0; k < 2 && clear; ++k) {
                const Separatrix& l = lines[shorts[k]];
                const Hit h = cast_onto_curves(mesh, edges, p, unit(bisector + (left[k] ? kLandingTurn : -kLandingTurn)));
                const double side_direction = fc.start + (left[k] ? fc.angle : 0.0);
                clear = h.edge >= 0 && edges.edge_tags[std::size_t(h.edge)] == edges.edge_tags[std::size_t(l.end_ref)] &&
                        metric.length(p, h.at) >= kClear &&
                        std::fabs(std::remainder(std::atan2(h.at.y - tip.y, h.at.x - tip.x) - side_direction, 2 * kPi)) <
                            0.5 * fc.angle;
                place.landing[k] = h;
            }
            if (!clear) continue;
            if (g.end != SeparatrixEnd::withdrawn) {  // the third line goes on beyond the new place
                while (place.keep < g.points.size() && dot(g.points[place.keep] - tip, b) <= t) ++place.keep;
                if (place.keep + 1 >= g.points.size()) break;
            }
            chosen = place;
            found = true;
        }
        if (!found) continue;
        const Vec2 p = chosen.at;
        if (crosses_others(separatrices, group, p, chosen.landing[0].at) ||
            crosses_others(separatrices, group, p, chosen.landing[1].at) ||
            (chosen.keep > 0 && crosses_others(separatrices, group, p, g.points[chosen.keep])) ||
            (chosen.keep > 0 && (crosses_path(g.points, chosen.keep, p, chosen.landing[0].at) ||
                                 crosses_path(g.points, chosen.keep, p, chosen.landing[1].at))) ||
            disturbs_others(separatrices, group, third, chosen.keep, head.source_index))
            continue;

        for (int32_t k = 0; k < 2; ++k) {
            Separatrix& l = lines[shorts[k]];
            const Hit& h = chosen.landing[k];
            l.points.clear();
            l.points.push_back(p);
            l.points.push_back(h.at);
            l.direction = std::atan2(h.at.y - p.y, h.at.x - p.x);
            l.end_ref = h.edge;
            l.end_param = h.param;
            l.length = euclidean_length(l.points);
        }
        Separatrix& rest = lines[third];
        if (rest.end == SeparatrixEnd::withdrawn) {
            rest.points.assign(1, p);
        } else {
            // Points [keep, ...) stay, after the new start: old point j is now j - keep + 1.
            rest.points.erase(rest.points.begin(), rest.points.begin() + std::ptrdiff_t(chosen.keep - 1));
            rest.points.front() = p;
            rest.length = euclidean_length(rest.points);
            rest.direction = std::atan2(rest.points[1].y - p.y, rest.points[1].x - p.x);
            for (Separatrix& l : lines)
                if (l.end == SeparatrixEnd::t_junction && std::size_t(l.end_ref) == third)
                    l.end_segment -= int32_t(chosen.keep) - 1;
        }
        ++moved;
    }
    return moved;
}

}  // namespace crossblock
