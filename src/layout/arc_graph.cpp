// The layout's planar graph from the traced separatrices (paper §5, §7, Fig. 20): nodes merged where they coincide exactly, loops and features walked over the mesh and cut at the nodes on them, separatrices cut at the T-junctions that land on them, joined pairs as one arc.
#include "layout/arc_graph.hpp"

#include <algorithm>
#include <array>
#include <map>
#include <utility>

#include "core/failure.hpp"
#include "geometry/surface.hpp"
#include "geometry/vec3_math.hpp"

namespace crossblock {

namespace {

// Points are in space throughout: a planar domain is the surface z = 0 (design §9), and its
// layout points are the (x, y) of these, bit for bit.
struct Station {
    Vec3 at;
    int32_t node;
    int32_t vertex = -1;    // the mesh vertex it is, if any
    int32_t triangle = -1;  // else, on a surface, the triangle it lies in
};

inline bool operator==(const Vec3& a, const Vec3& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }

// A point where another separatrix stops on separatrix `line`: (segment, param), param in
// [0, 1); param 0 is the segment's first point.
struct Cut {
    int32_t line, segment;
    double param;
    int32_t node;
};

// A landing inside mesh edge `edge`, param along it.
struct EdgeLanding {
    int32_t edge;
    double param;
    int32_t node;
};

Vec3 lerp(const Vec3& a, const Vec3& b, double t) {
    return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.z + t * (b.z - a.z)};
}

// Separatrix l's path: in the plane its points at z = 0, on a surface its points in space.
int32_t path_size(const Separatrix& l) { return int32_t(l.space_points.empty() ? l.points.size() : l.space_points.size()); }
Vec3 path_point(const Separatrix& l, std::size_t i) {
    if (!l.space_points.empty()) return l.space_points[i];
    return Vec3{l.points[i].x, l.points[i].y, 0};
}
int32_t path_triangle(const Separatrix& l, std::size_t i) {
    return i < l.space_triangles.size() ? l.space_triangles[i] : -1;
}

class GraphBuilder {
public:
    GraphBuilder(const Domain& domain, const TriMesh& mesh, const CrossField& field, Layout& layout,
                 std::pmr::memory_resource* memory)
        : domain_(domain), mesh_(mesh), field_(field), edges_(field.edges), layout_(layout), memory_(memory),
          by_position_(memory), vertex_node_(std::size_t(mesh.vertex_count()), -1, memory),
          corner_node_(field.corners.size(), -1, memory), start_node_(memory), end_node_(memory),
          start_at_(memory), end_at_(memory), end_state_(memory), cuts_(memory), landings_(memory),
          stations_(memory), other_(memory), loop_out_(memory), surface_(mesh.is_surface()) {}

    void run() {
        const auto& lines = layout_.separatrices.lines;
        const std::size_t n = lines.size();
        start_node_.assign(n, -1);
        end_node_.assign(n, -1);
        start_at_.assign(n, Vec3{});
        end_at_.assign(n, Vec3{});
        end_state_.assign(n, 0);
        check_lines();
        make_corner_nodes();
        make_singularity_nodes();
        make_landing_nodes();
        for (std::size_t s = 0; s < n; ++s) resolve_end(int32_t(s));
        std::sort(cuts_.begin(), cuts_.end(), [](const Cut& a, const Cut& b) {
            if (a.line != b.line) return a.line < b.line;
            if (a.segment != b.segment) return a.segment < b.segment;
            if (a.param != b.param) return a.param < b.param;
            return a.node < b.node;
        });
        std::sort(landings_.begin(), landings_.end(), [](const EdgeLanding& a, const EdgeLanding& b) {
            if (a.edge != b.edge) return a.edge < b.edge;
            if (a.param != b.param) return a.param < b.param;
            return a.node < b.node;
        });
        for (int32_t l = 0; l < loop_count(); ++l) walk_loop(l);
        for (int32_t f = 0; f < feature_count(); ++f) walk_feature(f);
        for (std::size_t s = 0; s < n; ++s) separatrix_arcs(int32_t(s));
    }

private:
    const Domain& domain_;
    const TriMesh& mesh_;
    const CrossField& field_;
    const MeshEdges& edges_;
    Layout& layout_;
    std::pmr::memory_resource* memory_;
    std::pmr::map<std::array<double, 3>, int32_t> by_position_;
    std::pmr::vector<int32_t> vertex_node_, corner_node_, start_node_, end_node_;
    std::pmr::vector<Vec3> start_at_, end_at_;
    std::pmr::vector<uint8_t> end_state_;  // 0 unknown, 1 being resolved, 2 known
    std::pmr::vector<Cut> cuts_;
    std::pmr::vector<EdgeLanding> landings_;
    std::pmr::vector<Station> stations_, other_;
    std::pmr::vector<int32_t> loop_out_;  // per vertex: the loop edge leaving it, domain on its left
    bool surface_;  // points in space, each with the surface's normal there

    Vec3 vertex_point(int32_t v) const {
        if (mesh_.is_surface()) return mesh_.positions[std::size_t(v)];
        return Vec3{mesh_.vertices[std::size_t(v)].x, mesh_.vertices[std::size_t(v)].y, 0};
    }
    // The surface's unit normal at a point on it: at a mesh vertex the vertex's (its frame's,
    // from all its triangles: at the corner of a cube no one face's normal sees the three
    // edges apart), elsewhere the normal of the triangle it lies in (design §9).
    Vec3 normal_at(int32_t vertex, int32_t triangle) const {
        if (vertex >= 0) return field_.frames[std::size_t(vertex)].n;
        if (triangle < 0) fail(Status::internal, {}, "layout: a point on the surface with no triangle");
        const int32_t* t = &mesh_.triangles[3 * std::size_t(triangle)];
        const Vec3 &a = mesh_.positions[std::size_t(t[0])], &b = mesh_.positions[std::size_t(t[1])],
                   &c = mesh_.positions[std::size_t(t[2])];
        return space::unit(space::cross(space::sub(b, a), space::sub(c, a)));
    }

    int32_t loop_count() const {
        return domain_.is_surface() ? int32_t(domain_.surface->loops.size()) : int32_t(domain_.loops.size());
    }
    int32_t feature_count() const {
        return domain_.is_surface() ? int32_t(domain_.surface->features.size()) : int32_t(domain_.features.size());
    }

    int32_t add_node(const Vec3& at, NodeKind kind, int32_t ref, int32_t vertex, int32_t triangle) {
        const std::array<double, 3> key{at.x, at.y, at.z};
        auto it = by_position_.find(key);
        if (it != by_position_.end()) return it->second;
        int32_t index = int32_t(layout_.nodes.size());
        LayoutNode node;
        node.at = Vec2{at.x, at.y};
        node.kind = kind;
        node.ref = ref;
        if (surface_) {
            node.space_at = at;
            node.normal = normal_at(vertex, triangle);
        }
        layout_.nodes.push_back(node);
        by_position_.emplace(key, index);
        return index;
    }

    const Separatrix& line(int32_t s) const { return layout_.separatrices.lines[std::size_t(s)]; }
    int32_t line_count() const { return int32_t(layout_.separatrices.lines.size()); }

    void check_lines() const {
        for (int32_t s = 0; s < line_count(); ++s) {
            const Separatrix& l = line(s);
            const int32_t n = path_size(l);
            if (l.end == SeparatrixEnd::withdrawn) continue;
            if (n < 2) fail(Status::stage, {}, "layout: separatrix %d has %d points", s, n);
            if (l.source == SeparatrixSource::corner &&
                (l.source_index < 0 || l.source_index >= int32_t(field_.corners.size())))
                fail(Status::stage, {}, "layout: separatrix %d leaves from corner %d, which does not exist", s,
                     l.source_index);
            if (l.source == SeparatrixSource::singularity &&
                (l.source_index < 0 || l.source_index >= int32_t(field_.singularities.size())))
                fail(Status::stage, {}, "layout: separatrix %d leaves from singularity %d, which does not exist", s,
                     l.source_index);
            switch (l.end) {
            case SeparatrixEnd::boundary:
                if (l.end_ref < 0 || l.end_ref >= edges_.edge_count() ||
                    !edge_is_cut(edges_.edge_tags[std::size_t(l.end_ref)]))
                    fail(Status::stage, {}, "layout: separatrix %d ends on edge %d, which is no loop or feature edge",
                         s, l.end_ref);
                break;
            case SeparatrixEnd::singularity:
                if (l.end_ref < 0 || l.end_ref >= int32_t(field_.singularities.size()))
                    fail(Status::stage, {}, "layout: separatrix %d ends at singularity %d, which does not exist", s,
                         l.end_ref);
                break;
            case SeparatrixEnd::joined:
                if (l.end_ref < 0 || l.end_ref >= line_count() || l.end_ref == s ||
                    line(l.end_ref).end != SeparatrixEnd::joined || line(l.end_ref).end_ref != s)
                    fail(Status::stage, {}, "layout: separatrix %d is joined to %d, which is not joined to it", s,
                         l.end_ref);
                break;
            case SeparatrixEnd::t_junction:
                if (l.end_ref < 0 || l.end_ref >= line_count() || l.end_ref == s || l.end_segment < 0 ||
                    l.end_segment + 1 >= path_size(line(l.end_ref)))
                    fail(Status::stage, {}, "layout: separatrix %d stops on segment %d of separatrix %d, which does not exist",
                         s, l.end_segment, l.end_ref);
                break;
            case SeparatrixEnd::withdrawn:
                break;
            case SeparatrixEnd::length_limit:
                fail(Status::stage, {},
                     "layout: separatrix %d was cut at the length limit (a spiral): it ends nowhere, so the layout has no blocks there",
                     s);
            }
        }
    }

    void make_corner_nodes() {
        for (std::size_t c = 0; c < field_.corners.size(); ++c) {
            int32_t v = field_.corners[c].vertex;
            int32_t node = add_node(vertex_point(v), NodeKind::corner, int32_t(c), v, -1);
            corner_node_[c] = node;
            vertex_node_[std::size_t(v)] = node;
        }
        for (int32_t s = 0; s < line_count(); ++s) {
            if (line(s).source != SeparatrixSource::corner) continue;
            start_node_[std::size_t(s)] = corner_node_[std::size_t(line(s).source_index)];
        }
    }

    void make_singularity_nodes() {
        std::pmr::vector<int32_t> node_of(field_.singularities.size(), -1, memory_);
        std::pmr::vector<uint8_t> used(field_.singularities.size(), 0, memory_);
        // In the plane, where the point is: where its separatrices start (layout/unpinch.hpp may
        // have moved it from the field's centroid).
        std::pmr::vector<Vec2> at(field_.singularities.size(), Vec2{0, 0}, memory_);
        for (std::size_t k = 0; k < at.size(); ++k) at[k] = {field_.singularities[k].at.x, field_.singularities[k].at.y};
        for (int32_t s = 0; s < line_count(); ++s) {
            if (line(s).source == SeparatrixSource::singularity && !line(s).points.empty())
                at[std::size_t(line(s).source_index)] = line(s).points.front();
            if (line(s).end == SeparatrixEnd::withdrawn) continue;
            if (line(s).source == SeparatrixSource::singularity) used[std::size_t(line(s).source_index)] = 1;
            if (line(s).end == SeparatrixEnd::singularity) used[std::size_t(line(s).end_ref)] = 1;
        }
        for (std::size_t k = 0; k < used.size(); ++k) {
            if (!used[k]) continue;
            const Vec3& c = field_.singularities[k].at;
            node_of[k] = add_node(surface_ ? c : Vec3{at[k].x, at[k].y, 0}, NodeKind::singularity, int32_t(k), -1,
                                  field_.singularities[k].triangle);
        }
        for (int32_t s = 0; s < line_count(); ++s) {
            const Separatrix& l = line(s);
            if (l.end == SeparatrixEnd::withdrawn) continue;
            if (l.source == SeparatrixSource::singularity)
                start_node_[std::size_t(s)] = node_of[std::size_t(l.source_index)];
            start_at_[std::size_t(s)] = node_point(start_node_[std::size_t(s)]);
            if (l.end == SeparatrixEnd::singularity) {
                end_node_[std::size_t(s)] = node_of[std::size_t(l.end_ref)];
                end_at_[std::size_t(s)] = node_point(end_node_[std::size_t(s)]);
                end_state_[std::size_t(s)] = 2;
            }
        }
    }

    void make_landing_nodes() {
        for (int32_t s = 0; s < line_count(); ++s) {
            const Separatrix& l = line(s);
            if (l.end == SeparatrixEnd::joined) {
                // Both halves end at one point: the lower index's last point.
                const Separatrix& first = line(std::min(s, l.end_ref));
                end_at_[std::size_t(s)] = path_point(first, std::size_t(path_size(first) - 1));
                end_state_[std::size_t(s)] = 2;
                continue;
            }
            if (l.end != SeparatrixEnd::boundary) continue;
            const std::size_t e = std::size_t(l.end_ref);
            const int32_t a = edges_.edge_vertices[2 * e], b = edges_.edge_vertices[2 * e + 1];
            int32_t node;
            if (l.end_param <= 0 || l.end_param >= 1) {
                int32_t v = l.end_param <= 0 ? a : b;
                node = add_node(vertex_point(v), NodeKind::landing, s, v, -1);
                vertex_node_[std::size_t(v)] = node;
            } else {
                const int32_t side = edges_.edge_triangles[2 * e] >= 0 ? edges_.edge_triangles[2 * e]
                                                                        : edges_.edge_triangles[2 * e + 1];
                node = add_node(lerp(vertex_point(a), vertex_point(b), l.end_param), NodeKind::landing, s, -1, side);
                landings_.push_back(EdgeLanding{int32_t(e), l.end_param, node});
            }
            end_node_[std::size_t(s)] = node;
            end_at_[std::size_t(s)] = node_point(node);
            end_state_[std::size_t(s)] = 2;
        }
    }

    Vec3 node_point(int32_t node) const {
        const LayoutNode& n = layout_.nodes[std::size_t(node)];
        return surface_ ? n.space_at : Vec3{n.at.x, n.at.y, 0};
    }

    // Point i of separatrix s, its ends moved onto their nodes.
    Vec3 point(int32_t s, int32_t i) {
        const Separatrix& l = line(s);
        if (i == 0) return start_at_[std::size_t(s)];
        if (i + 1 == path_size(l)) {
            resolve_end(s);
            return end_at_[std::size_t(s)];
        }
        return path_point(l, std::size_t(i));
    }

    // A T-junction's node lies on its target, whose own end may be a T-junction: resolved
    // depth first.
    void resolve_end(int32_t s) {
        uint8_t& state = end_state_[std::size_t(s)];
        if (state == 2) return;
        if (line(s).end == SeparatrixEnd::withdrawn) {
            state = 2;
            return;
        }
        if (state == 1) fail(Status::stage, {}, "layout: separatrices stop on each other in a circle (at separatrix %d)", s);
        state = 1;
        const Separatrix& l = line(s);
        int32_t segment = l.end_segment;
        double t = l.end_param;
        if (t >= 1) ++segment, t = 0;
        if (t <= 0) t = 0;
        Vec3 at = t == 0 ? point(l.end_ref, segment) : lerp(point(l.end_ref, segment), point(l.end_ref, segment + 1), t);
        // On the segment of l.end_ref from its point `segment`: that point's triangle.
        int32_t node = add_node(at, NodeKind::t_junction, s, -1, path_triangle(line(l.end_ref), std::size_t(segment)));
        cuts_.push_back(Cut{l.end_ref, segment, t, node});
        end_node_[std::size_t(s)] = node;
        end_at_[std::size_t(s)] = node_point(node);
        end_state_[std::size_t(s)] = 2;
    }

    static void push(std::pmr::vector<Station>& s, const Vec3& at, int32_t node, int32_t vertex = -1,
                     int32_t triangle = -1) {
        if (!s.empty() && s.back().at == at) {
            if (s.back().node < 0) s.back().node = node;
            return;
        }
        s.push_back(Station{at, node, vertex, triangle});
    }

    // One arc between each two consecutive stations that are nodes; the first and last are.
    void emit(const std::pmr::vector<Station>& s, ArcKind kind, int32_t ref) {
        std::size_t begin = 0;
        for (std::size_t i = 1; i < s.size(); ++i) {
            if (s[i].node < 0) continue;
            LayoutArc arc;
            arc.from = s[begin].node;
            arc.to = s[i].node;
            arc.kind = kind;
            arc.ref = ref;
            arc.first = int32_t(layout_.points.size());
            arc.count = int32_t(i - begin + 1);
            for (std::size_t k = begin; k <= i; ++k) {
                layout_.points.push_back(Vec2{s[k].at.x, s[k].at.y});
                if (!surface_) continue;
                layout_.space_points.push_back(s[k].at);
                // A node's point has the node's normal, so every arc at it agrees.
                layout_.point_normals.push_back(s[k].node >= 0 ? layout_.nodes[std::size_t(s[k].node)].normal
                                                               : normal_at(s[k].vertex, s[k].triangle));
            }
            layout_.arcs.push_back(arc);
            begin = i;
        }
    }

    // The landings inside edge e, in the order met when walking it from vertex `from`.
    void push_edge_landings(std::pmr::vector<Station>& s, int32_t e, int32_t from) {
        auto lo = std::lower_bound(landings_.begin(), landings_.end(), e,
                                   [](const EdgeLanding& a, int32_t edge) { return a.edge < edge; });
        auto hi = lo;
        while (hi != landings_.end() && hi->edge == e) ++hi;
        if (from == edges_.edge_vertices[2 * std::size_t(e)]) {
            for (auto it = lo; it != hi; ++it) push(s, node_point(it->node), it->node);
        } else {
            for (auto it = hi; it != lo;) {
                --it;
                push(s, node_point(it->node), it->node);
            }
        }
    }

    void walk_loop(int32_t loop) {
        // The loop's edges run with the domain on their left: from the vertex before the
        // edge's left triangle.
        if (loop_out_.empty()) {
            loop_out_.assign(std::size_t(mesh_.vertex_count()), -1);
            for (int32_t e = 0; e < edges_.edge_count(); ++e) {
                if (!tag_is_loop(edges_.edge_tags[std::size_t(e)])) continue;
                int32_t a = edges_.edge_vertices[2 * std::size_t(e)], b = edges_.edge_vertices[2 * std::size_t(e) + 1];
                loop_out_[std::size_t(edges_.edge_triangles[2 * std::size_t(e)] >= 0 ? a : b)] = e;
            }
        }
        const std::pmr::vector<int32_t>& out = loop_out_;
        const int32_t edge_total = edges_.edge_count();
        const int32_t start = loop_start(loop);
        stations_.clear();
        int32_t v = start;
        for (int32_t step = 0;; ++step) {
            if (step > edge_total || out[std::size_t(v)] < 0 ||
                edges_.edge_tags[std::size_t(out[std::size_t(v)])] != loop_tag(loop))
                fail(Status::internal, {}, "layout: loop %d is not a closed chain of mesh edges", loop);
            push(stations_, vertex_point(v), vertex_node_[std::size_t(v)], v);
            int32_t e = out[std::size_t(v)];
            push_edge_landings(stations_, e, v);
            int32_t a = edges_.edge_vertices[2 * std::size_t(e)], b = edges_.edge_vertices[2 * std::size_t(e) + 1];
            v = v == a ? b : a;
            if (v == start) break;
        }
        std::size_t first = 0;
        while (first < stations_.size() && stations_[first].node < 0) ++first;
        // On a surface this is a tube (an annulus with no corner and no separatrix, issue 19):
        // its blocks need a seam from loop to loop, not written yet.
        if (first == stations_.size() && surface_)
            fail(Status::not_implemented, {},
                 "layout: loop %d has no corner, landing point or other node on it: on a surface the seam that cuts "
                 "such a tube open is not implemented yet",
                 loop);
        if (first == stations_.size())
            fail(Status::stage, {}, "layout: loop %d has no corner, landing point or other node on it", loop);
        other_.clear();
        for (std::size_t i = 0; i <= stations_.size(); ++i) {
            const Station& st = stations_[(first + i) % stations_.size()];
            other_.push_back(st);  // not push(): the closing station repeats the first
        }
        emit(other_, ArcKind::boundary, loop);
    }

    void walk_feature(int32_t feature) {
        const int32_t tag = feature_tag(feature);
        int32_t start = -1, last = -1;
        feature_ends(feature, start, last);
        // Feature edges round each vertex, found by scanning: features are short next to the mesh.
        stations_.clear();
        int32_t v = start, previous = -1;
        push(stations_, vertex_point(v), vertex_node_[std::size_t(v)], v);
        for (int32_t step = 0; v != last; ++step) {
            if (step > edges_.edge_count())
                fail(Status::internal, {}, "layout: feature %d is not a chain of mesh edges", feature);
            int32_t next_edge = -1;
            for (int32_t i = edges_.vertex_triangle_start[std::size_t(v)];
                 i < edges_.vertex_triangle_start[std::size_t(v) + 1] && next_edge < 0; ++i) {
                int32_t t = edges_.vertex_triangles[std::size_t(i)];
                for (int32_t j = 0; j < 3; ++j) {
                    int32_t e = edges_.triangle_edges[3 * std::size_t(t) + std::size_t(j)];
                    if (e == previous || edges_.edge_tags[std::size_t(e)] != tag) continue;
                    int32_t a = edges_.edge_vertices[2 * std::size_t(e)], b = edges_.edge_vertices[2 * std::size_t(e) + 1];
                    if (a != v && b != v) continue;
                    if (next_edge < 0 || e < next_edge) next_edge = e;
                }
            }
            if (next_edge < 0) fail(Status::internal, {}, "layout: feature %d is not a chain of mesh edges", feature);
            push_edge_landings(stations_, next_edge, v);
            int32_t a = edges_.edge_vertices[2 * std::size_t(next_edge)],
                    b = edges_.edge_vertices[2 * std::size_t(next_edge) + 1];
            v = v == a ? b : a;
            previous = next_edge;
            push(stations_, vertex_point(v), vertex_node_[std::size_t(v)], v);
        }
        if (stations_.front().node < 0 || stations_.back().node < 0)
            fail(Status::stage, {}, "layout: an end of feature %d is not a field corner", feature);
        emit(stations_, ArcKind::feature, feature);
    }

    // The mesh vertex loop `loop` starts from: its first input point, or on a surface its
    // first vertex.
    int32_t loop_start(int32_t loop) const {
        if (domain_.is_surface()) return domain_.surface->loops[std::size_t(loop)].vertices[0];
        std::size_t k = 0;
        for (int32_t l = 0; l < loop; ++l) k += domain_.loops[std::size_t(l)].points.size();
        return mesh_.input_vertices[k];
    }

    void feature_ends(int32_t feature, int32_t& start, int32_t& last) const {
        if (domain_.is_surface()) {
            const SurfaceFeature& fe = domain_.surface->features[std::size_t(feature)];
            if (fe.closed)
                fail(Status::not_implemented, {},
                     "layout: feature %d is closed: a closed feature on a surface is not implemented yet", feature);
            start = fe.vertices.front();
            last = fe.vertices.back();
            return;
        }
        const Feature& fe = domain_.features[std::size_t(feature)];
        start = mesh_.input_vertices[std::size_t(feature_offset(feature))];
        last = mesh_.input_vertices[std::size_t(feature_offset(feature)) + fe.points.size() - 1];
    }

    int32_t feature_offset(int32_t f) const {
        std::size_t k = 0;
        for (const Loop& l : domain_.loops) k += l.points.size();
        for (int32_t g = 0; g < f; ++g) k += domain_.features[std::size_t(g)].points.size();
        return int32_t(k);
    }

    // Stations along separatrix s: its points, the T-junctions on it between them.
    void line_stations(int32_t s, std::pmr::vector<Station>& out) {
        out.clear();
        const int32_t n = path_size(line(s));
        auto ci = std::lower_bound(cuts_.begin(), cuts_.end(), s, [](const Cut& c, int32_t l) { return c.line < l; });
        auto attach = [&](int32_t node) {
            if (out.back().node < 0) out.back().node = node;
        };
        push(out, point(s, 0), start_node_[std::size_t(s)]);
        for (int32_t i = 0; i + 1 < n; ++i) {
            for (; ci != cuts_.end() && ci->line == s && ci->segment == i; ++ci) {
                if (ci->param == 0)
                    attach(ci->node);
                else
                    push(out, node_point(ci->node), ci->node);
            }
            push(out, point(s, i + 1), i + 2 == n ? end_node_[std::size_t(s)] : -1, -1,
                 path_triangle(line(s), std::size_t(i + 1)));
        }
        for (; ci != cuts_.end() && ci->line == s; ++ci) attach(ci->node);
    }

    void separatrix_arcs(int32_t s) {
        const Separatrix& l = line(s);
        if (l.end == SeparatrixEnd::withdrawn) return;
        if (l.end == SeparatrixEnd::joined && l.end_ref < s) return;  // its partner made the arc
        line_stations(s, stations_);
        if (l.end == SeparatrixEnd::joined) {
            line_stations(l.end_ref, other_);
            for (std::size_t i = other_.size(); i-- > 0;)
                push(stations_, other_[i].at, other_[i].node, other_[i].vertex, other_[i].triangle);
        }
        emit(stations_, ArcKind::interior, s);
    }
};

}  // namespace

void build_arc_graph(const Domain& domain, const TriMesh& mesh, const CrossField& field, Layout& layout,
                     std::pmr::memory_resource* memory) {
    GraphBuilder builder(domain, mesh, field, layout, memory);
    builder.run();
}

}  // namespace crossblock
