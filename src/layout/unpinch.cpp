// Pinched singular points moved out of sharp wedges (see unpinch.hpp).
#include "layout/unpinch.hpp"

#include <cmath>
#include <cstddef>

#include "core/predicates.hpp"

namespace crossblock {

namespace {

constexpr double kClear = 0.1;       // target sizes: the least landing length, twice the contract's shortest edge
constexpr double kSlideStep = 0.05;  // target sizes: the step of a straight slide
constexpr double kMaxSlide = 4.0;    // target sizes: how far along the third separatrix a point may go

double metric_length(const Metric& metric, const std::pmr::vector<Vec2>& p, std::size_t end) {
    double s = 0;
    for (std::size_t i = 1; i < end; ++i) s += metric.length(p[i - 1], p[i]);
    return s;
}

double euclidean_length(const std::pmr::vector<Vec2>& p) {
    double s = 0;
    for (std::size_t i = 1; i < p.size(); ++i) s += std::hypot(p[i].x - p[i - 1].x, p[i].y - p[i - 1].y);
    return s;
}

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
        if (!(t > 0) || u < 0 || u > 1 || t >= best.t) continue;
        best = Hit{e, u, a + u * ab, t};
    }
    return best;
}

bool segments_meet(Vec2 p, Vec2 q, Vec2 a, Vec2 b) {
    const int o1 = orient2d_sign(p, q, a), o2 = orient2d_sign(p, q, b);
    const int o3 = orient2d_sign(a, b, p), o4 = orient2d_sign(a, b, q);
    return o1 * o2 <= 0 && o3 * o4 <= 0 && (o1 | o2 | o3 | o4) != 0;
}

// Whether segment pq meets a separatrix other than the three of the point being moved.
bool crosses_others(const Separatrices& s, std::size_t first, Vec2 p, Vec2 q) {
    for (std::size_t l = 0; l < s.lines.size(); ++l) {
        if (l >= first && l < first + 3) continue;
        const std::pmr::vector<Vec2>& pts = s.lines[l].points;
        for (std::size_t i = 1; i < pts.size(); ++i)
            if (segments_meet(p, q, pts[i - 1], pts[i])) return true;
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

Vec2 unit(double angle) { return {std::cos(angle), std::sin(angle)}; }

// Where the point could go: the points of its third separatrix in order (keep: the index of
// the point, which becomes the line's first), or, where that line was withdrawn (a spike's axis
// meets its sides at a shallow angle), points along `away`, the bisector of the wedge the
// landings leave free.
struct Place {
    Vec2 at;
    double heading;    // the third line's direction there
    std::size_t keep;  // 0 on a straight slide
};

template <class Visit>
void for_each_place(const TriMesh& mesh, const MeshEdges& edges, const Metric& metric, const Separatrix& third,
                    Vec2 away, Visit visit) {
    const std::pmr::vector<Vec2>& pts = third.points;
    if (third.end != SeparatrixEnd::withdrawn) {
        const double limit = std::fmin(0.5 * metric_length(metric, pts, pts.size()), kMaxSlide);
        double along = 0;
        for (std::size_t j = 1; j + 1 < pts.size(); ++j) {
            along += metric.length(pts[j - 1], pts[j]);
            if (along > limit) return;
            const Vec2 ahead = pts[j + 1] - pts[j];
            if (visit(Place{pts[j], std::atan2(ahead.y, ahead.x), j})) return;
        }
        return;
    }
    const Vec2 start = pts.front(), u = away;
    const Hit wall = cast_onto_curves(mesh, edges, start, u);
    if (wall.edge < 0) return;
    const double step = kSlideStep * metric.size_at(start);
    for (double t = step; t < 0.5 * wall.t; t += step) {
        const Vec2 p = start + t * u;
        if (metric.length(start, p) > kMaxSlide) return;
        if (visit(Place{p, third.direction, 0})) return;
    }
}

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

        // Two short landings and a third line.
        std::size_t shorts[2] = {0, 0}, third = 0;
        int32_t short_count = 0;
        for (std::size_t i = group; i < group + 3; ++i) {
            const Separatrix& l = lines[i];
            const bool pinched = l.end == SeparatrixEnd::boundary && metric_length(metric, l.points, l.points.size()) < kClear;
            if (pinched && short_count < 2) shorts[short_count++] = i;
            else third = i;
        }
        if (short_count != 2) continue;

        // The first place where both landings, shot again in their directions relative to the
        // third line, are long enough and land on the curves they landed on.
        Place chosen{{0, 0}, 0, 0};
        Hit hits[2];
        bool found = false;
        const Vec2 away = -1.0 * (unit(lines[shorts[0]].direction) + unit(lines[shorts[1]].direction));
        const double away_length = std::hypot(away.x, away.y);
        if (!(away_length > 0)) continue;
        for_each_place(mesh, edges, metric, lines[third], (1 / away_length) * away, [&](const Place& place) {
            for (int32_t k = 0; k < 2; ++k) {
                const Separatrix& s = lines[shorts[k]];
                hits[k] = cast_onto_curves(mesh, edges, place.at, unit(place.heading + s.direction - lines[third].direction));
                if (hits[k].edge < 0 || edges.edge_tags[std::size_t(hits[k].edge)] != edges.edge_tags[std::size_t(s.end_ref)] ||
                    metric.length(place.at, hits[k].at) < kClear)
                    return false;
            }
            chosen = place;
            return found = true;
        });
        const Vec2 p = chosen.at;
        if (!found || crosses_others(separatrices, group, p, hits[0].at) ||
            crosses_others(separatrices, group, p, hits[1].at) ||
            disturbs_others(separatrices, group, third, chosen.keep, head.source_index))
            continue;

        for (int32_t k = 0; k < 2; ++k) {
            Separatrix& s = lines[shorts[k]];
            const Vec2 d = hits[k].at - p;
            s.points.clear();
            s.points.push_back(p);
            s.points.push_back(hits[k].at);
            s.direction = std::atan2(d.y, d.x);
            s.end_ref = hits[k].edge;
            s.end_param = hits[k].param;
            s.length = euclidean_length(s.points);
        }
        Separatrix& g = lines[third];
        if (g.end == SeparatrixEnd::withdrawn) {
            g.points.assign(1, p);
        } else {
            g.points.erase(g.points.begin(), g.points.begin() + std::ptrdiff_t(chosen.keep));
            g.length = euclidean_length(g.points);
            g.direction = chosen.heading;
            for (Separatrix& l : lines)
                if (l.end == SeparatrixEnd::t_junction && std::size_t(l.end_ref) == third)
                    l.end_segment -= int32_t(chosen.keep);
        }
        ++moved;
    }
    return moved;
}

}  // namespace crossblock
