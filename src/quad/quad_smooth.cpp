// Untangling, guarded Laplacian smoothing and quality of the quad mesh (design §7): vertices on loops and features slide along the layout's polylines, a move that would invert a quad is not made.
#include "quad/quad_smooth.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "quad/mesh_stage.hpp"

namespace crossblock {

double corner_scaled_jacobian(Vec2 previous, Vec2 at, Vec2 next) {
    const Vec2 a = next - at, b = previous - at;
    const double la = std::sqrt(dot(a, a)), lb = std::sqrt(dot(b, b));
    if (!(la > 0) || !(lb > 0)) return 0;
    return cross(a, b) / (la * lb);
}

namespace {

constexpr double kPi = 3.14159265358979323846;

class Smoother {
public:
    Smoother(QuadMesh& mesh, const Layout& layout, const SmoothOptions& options, std::pmr::memory_resource* memory)
        : mesh_(mesh), layout_(layout), options_(options), quad_start_(memory), quad_list_(memory), neighbour_start_(memory),
          neighbour_list_(memory), along_(memory), s_(memory), bound_lo_(memory), bound_hi_(memory), before_(memory),
          after_(memory), work_(memory), next_work_(memory), mark_(memory),
          was_inverted_(memory), order_(memory) {
        build_adjacency();
        build_arc_order();
    }

    SmoothResult run() {
        SmoothResult result;
        const int32_t quads = mesh_.quad_count();
        was_inverted_.assign(std::size_t(quads), 0);
        for (int32_t q = 0; q < quads; ++q)
            if (quad_jacobian(q) <= 0) was_inverted_[std::size_t(q)] = 1, ++result.inverted_before;
        if (result.inverted_before > 0) untangle();
        result.sweeps = smooth();
        repair();
        polish();
        if (inverted_quads() > 0) untangle();
        for (int32_t q = 0; q < quads; ++q) result.untangled += was_inverted_[std::size_t(q)] && quad_jacobian(q) > 0;
        return result;
    }

private:
    bool movable(int32_t v) const { return mesh_.vertex_kind[std::size_t(v)] != VertexKind::fixed; }

    void build_adjacency() {
        const std::size_t n = mesh_.vertices.size();
        const int32_t quads = mesh_.quad_count();
        quad_start_.assign(n + 1, 0);
        for (int32_t v : mesh_.quads) ++quad_start_[std::size_t(v) + 1];
        for (std::size_t v = 0; v < n; ++v) quad_start_[v + 1] += quad_start_[v];
        quad_list_.resize(mesh_.quads.size());
        work_.assign(quad_start_.begin(), quad_start_.end() - 1);
        for (int32_t q = 0; q < quads; ++q)
            for (int32_t k = 0; k < 4; ++k) {
                const int32_t v = mesh_.quads[std::size_t(4 * q + k)];
                quad_list_[std::size_t(work_[std::size_t(v)]++)] = q;
            }
        // Edge neighbours: the two quad neighbours of v in each quad round it, without repeats.
        neighbour_start_.assign(n + 1, 0);
        neighbour_list_.reserve(2 * mesh_.quads.size());
        for (std::size_t v = 0; v < n; ++v) {
            const std::size_t first = neighbour_list_.size();
            for (int32_t i = quad_start_[v]; i < quad_start_[v + 1]; ++i) {
                const int32_t* q = mesh_.quads.data() + 4 * std::size_t(quad_list_[std::size_t(i)]);
                for (int32_t k = 0; k < 4; ++k)
                    if (q[k] == int32_t(v))
                        for (int32_t w : {q[(k + 1) % 4], q[(k + 3) % 4]})
                            if (w != int32_t(v) &&
                                std::find(neighbour_list_.begin() + std::ptrdiff_t(first), neighbour_list_.end(), w) ==
                                    neighbour_list_.end())
                                neighbour_list_.push_back(w);
            }
            neighbour_start_[v + 1] = int32_t(neighbour_list_.size());
        }
        mark_.assign(n, 0);
    }

    Vec2 at(int32_t v) const { return mesh_.vertices[std::size_t(v)]; }

    double quad_jacobian(int32_t q) const { return scaled_jacobian(mesh_, q); }

    int32_t inverted_quads() const {
        int32_t count = 0;
        for (int32_t q = 0; q < mesh_.quad_count(); ++q) count += quad_jacobian(q) <= 0;
        return count;
    }

    // The least scaled Jacobian of the quads round v.
    double local_worst(int32_t v) const {
        double worst = 1;
        for (int32_t i = quad_start_[std::size_t(v)]; i < quad_start_[std::size_t(v) + 1]; ++i)
            worst = std::min(worst, quad_jacobian(quad_list_[std::size_t(i)]));
        return worst;
    }

    // What the optimiser compares: first the corners round v that are inverted (fewer is
    // better), then the sum of every corner's shortfall below `threshold` (nearer 0 is
    // better). Corners v does not touch only add a constant.
    struct Score {
        int32_t inverted = 0;
        double shortfall = 0;
        bool better_than(const Score& o) const {
            if (inverted != o.inverted) return inverted < o.inverted;
            return shortfall > o.shortfall + 1e-12;
        }
    };
    Score local_score(int32_t v, double threshold) const {
        Score s;
        for (int32_t i = quad_start_[std::size_t(v)]; i < quad_start_[std::size_t(v) + 1]; ++i) {
            const int32_t* q = mesh_.quads.data() + 4 * std::size_t(quad_list_[std::size_t(i)]);
            for (int32_t k = 0; k < 4; ++k) {
                const double j = corner_scaled_jacobian(at(q[(k + 3) % 4]), at(q[k]), at(q[(k + 1) % 4]));
                s.inverted += j <= 0;
                s.shortfall += std::min(j - threshold, 0.0);
            }
        }
        return s;
    }

    // Arc length along the Layout's polylines: along_[i] for point i of its arc, from the arc's
    // first point. Each on_arc vertex keeps its place among the vertices on its arc: it slides
    // between the arc lengths of the one before and the one after (the arc's ends for the
    // first and the last), never onto or past them, so no boundary edge folds back.
    void build_arc_order() {
        along_.assign(layout_.points.size(), 0);
        for (const LayoutArc& a : layout_.arcs)
            for (int32_t i = a.first + 1; i < a.first + a.count; ++i) {
                const Vec2 d = layout_.points[std::size_t(i)] - layout_.points[std::size_t(i - 1)];
                along_[std::size_t(i)] = along_[std::size_t(i - 1)] + std::sqrt(dot(d, d));
            }
        const std::size_t n = mesh_.vertices.size();
        s_.assign(n, 0);
        before_.assign(n, -1);
        after_.assign(n, -1);
        bound_lo_.assign(n, 0);
        bound_hi_.assign(n, 0);
        double scale = 0;
        for (const Vec2& p : layout_.points) scale = std::max({scale, std::fabs(p.x), std::fabs(p.y)});
        // Entries ((arc, arc length), vertex): the on_arc vertices, and the fixed vertices on
        // their arc next to them (a collapse may fix one in an arc's middle).
        std::pmr::vector<std::pair<std::pair<int32_t, double>, int32_t>> entries(s_.get_allocator());
        for (int32_t v = 0; v < int32_t(n); ++v) {
            if (mesh_.vertex_kind[std::size_t(v)] != VertexKind::on_arc) continue;
            const int32_t e = mesh_.vertex_ref[std::size_t(v)];
            const LayoutArc& arc = layout_.arcs[std::size_t(e)];
            bound_hi_[std::size_t(v)] = arc_length(arc);
            s_[std::size_t(v)] = nearest_on_arc(arc, at(v), 0, arc_length(arc), nullptr);
            entries.push_back({{e, s_[std::size_t(v)]}, v});
            for (int32_t i = neighbour_start_[std::size_t(v)]; i < neighbour_start_[std::size_t(v) + 1]; ++i) {
                const int32_t u = neighbour_list_[std::size_t(i)];
                if (mesh_.vertex_kind[std::size_t(u)] != VertexKind::fixed) continue;
                Vec2 q;
                const double su = nearest_on_arc(arc, at(u), 0, arc_length(arc), &q);
                const Vec2 d = q - at(u);
                if (dot(d, d) <= 1e-18 * scale * scale) entries.push_back({{e, su}, u});
            }
        }
        std::sort(entries.begin(), entries.end());
        for (std::size_t i = 0; i < entries.size(); ++i) {
            const int32_t v = entries[i].second, e = entries[i].first.first;
            if (mesh_.vertex_kind[std::size_t(v)] != VertexKind::on_arc) continue;
            if (i > 0 && entries[i - 1].first.first == e) {
                const int32_t u = entries[i - 1].second;
                if (mesh_.vertex_kind[std::size_t(u)] == VertexKind::on_arc) before_[std::size_t(v)] = u;
                else bound_lo_[std::size_t(v)] = entries[i - 1].first.second;
            }
            if (i + 1 < entries.size() && entries[i + 1].first.first == e) {
                const int32_t u = entries[i + 1].second;
                if (mesh_.vertex_kind[std::size_t(u)] == VertexKind::on_arc) after_[std::size_t(v)] = u;
                else bound_hi_[std::size_t(v)] = entries[i + 1].first.second;
            }
        }
    }

    double arc_length(const LayoutArc& arc) const { return along_[std::size_t(arc.first + arc.count - 1)]; }

    // The nearest point to p on the arc's polyline between arc lengths lo and hi; returns its
    // arc length, the point into *out. The pieces are found by bisection on along_.
    double nearest_on_arc(const LayoutArc& arc, Vec2 p, double lo, double hi, Vec2* out) const {
        const Vec2* pts = layout_.points.data() + arc.first;
        const double* s = along_.data() + arc.first;
        const int32_t pieces = arc.count - 1;
        if (pieces < 1) {
            if (out) *out = pts[0];
            return 0;
        }
        int32_t first = int32_t(std::upper_bound(s, s + arc.count, lo) - s) - 1;
        first = std::min(std::max(first, 0), pieces - 1);
        double best = HUGE_VAL, best_s = lo;
        Vec2 best_point = pts[first];
        for (int32_t i = first; i < pieces && (i == first || s[i] <= hi); ++i) {
            const Vec2 a = pts[i], d = pts[i + 1] - pts[i];
            const double length = s[i + 1] - s[i];
            double t = length > 0 ? dot(p - a, d) / (length * length) : 0;
            // Keep to [lo, hi] on this piece.
            const double t_lo = length > 0 ? (lo - s[i]) / length : 0, t_hi = length > 0 ? (hi - s[i]) / length : 0;
            t = std::min(std::min(1.0, t_hi), std::max(std::max(0.0, t_lo), t));
            const Vec2 q = a + t * d, e = p - q;
            if (dot(e, e) < best) best = dot(e, e), best_point = q, best_s = s[i] + t * length;
        }
        if (out) *out = best_point;
        return best_s;
    }

    // Where v may go near p: p itself for an interior vertex; for an on_arc one the nearest
    // point of its arc strictly between its neighbours along the arc (a hundredth of the gap
    // from each), its arc length into *s.
    Vec2 constrained(int32_t v, Vec2 p, double* s = nullptr) const {
        if (mesh_.vertex_kind[std::size_t(v)] != VertexKind::on_arc) return p;
        const LayoutArc& arc = layout_.arcs[std::size_t(mesh_.vertex_ref[std::size_t(v)])];
        const int32_t b = before_[std::size_t(v)], a = after_[std::size_t(v)];
        const double lo = b >= 0 ? s_[std::size_t(b)] : bound_lo_[std::size_t(v)];
        const double hi = a >= 0 ? s_[std::size_t(a)] : bound_hi_[std::size_t(v)];
        const double margin = 0.01 * std::max(hi - lo, 0.0);
        Vec2 out;
        const double at_s = nearest_on_arc(arc, p, lo + margin, std::max(hi - margin, lo + margin), &out);
        if (s) *s = at_s;
        return out;
    }

    // Moves v to q, a place constrained() gave, and keeps its arc length.
    void place(int32_t v, Vec2 q, double s) {
        mesh_.vertices[std::size_t(v)] = q;
        if (mesh_.vertex_kind[std::size_t(v)] == VertexKind::on_arc) s_[std::size_t(v)] = s;
    }

    double mean_edge(int32_t v) const {
        double sum = 0;
        const int32_t a = neighbour_start_[std::size_t(v)], b = neighbour_start_[std::size_t(v) + 1];
        for (int32_t i = a; i < b; ++i) {
            const Vec2 d = at(neighbour_list_[std::size_t(i)]) - at(v);
            sum += std::sqrt(dot(d, d));
        }
        return b > a ? sum / (b - a) : 0;
    }

    // Direction d of n (8 or 16) round the compass, from a table: the searches ask for them
    // millions of times.
    static Vec2 compass_direction(int32_t n, int32_t d) {
        static const std::array<Vec2, 16> eight = directions_round(8), sixteen = directions_round(16);
        return n == 8 ? eight[std::size_t(d)] : sixteen[std::size_t(d)];
    }

    static std::array<Vec2, 16> directions_round(int32_t n) {
        std::array<Vec2, 16> table{};
        for (int32_t d = 0; d < n; ++d) {
            const double angle = 2 * kPi / n * d;
            table[std::size_t(d)] = {std::cos(angle), std::sin(angle)};
        }
        return table;
    }

    // A compass search on v's position: `directions` directions at a step that starts at a
    // quarter of v's mean edge and halves when none of them gives a better value
    // (better(a, b): a beats b), until it is stop_fraction of that or after `iterations`. v
    // ends at the best place found; returns its value, and in *moved whether it moved.
    template <class Value, class Evaluate, class Better>
    Value compass_search(int32_t v, int32_t directions, double stop_fraction, int32_t iterations, Evaluate&& evaluate,
                         Better&& better, bool* moved) {
        double step = 0.25 * mean_edge(v);
        const double stop = stop_fraction * step;
        Vec2& p = mesh_.vertices[std::size_t(v)];
        Value current = evaluate();
        double best_s = s_[std::size_t(v)];
        *moved = false;
        for (int32_t iteration = 0; iteration < iterations && step > stop; ++iteration) {
            const Vec2 from = p;
            Vec2 best_at = from;
            Value best = current;
            for (int32_t d = 0; d < directions; ++d) {
                double s = 0;
                p = constrained(v, from + step * compass_direction(directions, d), &s);
                const Value value = evaluate();
                if (better(value, best)) best = value, best_at = p, best_s = s;
            }
            p = best_at;
            if (best_at == from) {
                step *= 0.5;
            } else {
                current = best;
                *moved = true;
            }
        }
        if (*moved) place(v, p, best_s);
        return current;
    }

    // The best Score round v by a compass search of eight directions. Returns whether v moved.
    bool optimise_vertex(int32_t v, double threshold) {
        if (!movable(v)) return false;
        bool moved = false;
        compass_search<Score>(
            v, 8, 1e-3, 60, [&] { return local_score(v, threshold); },
            [](const Score& a, const Score& b) { return a.better_than(b); }, &moved);
        return moved;
    }

    // Inverted quads first (design §7: never output one): their movable vertices are
    // optimised; when a pass makes no progress the set grows by a ring of neighbours.
    void untangle() {
        int32_t rings = 0, previous = inverted_quads();
        for (int32_t pass = 0; pass < 40 && previous > 0; ++pass) {
            work_.clear();
            for (int32_t q = 0; q < mesh_.quad_count(); ++q)
                if (quad_jacobian(q) <= 0)
                    for (int32_t k = 0; k < 4; ++k) add_work(mesh_.quads[std::size_t(4 * q + k)]);
            for (int32_t r = 0; r < rings; ++r) {
                next_work_.assign(work_.begin(), work_.end());
                for (int32_t v : next_work_)
                    for (int32_t i = neighbour_start_[std::size_t(v)]; i < neighbour_start_[std::size_t(v) + 1]; ++i)
                        add_work(neighbour_list_[std::size_t(i)]);
            }
            for (int32_t v : work_) mark_[std::size_t(v)] = 0;
            for (int32_t v : work_) optimise_vertex(v, 0.2);
            const int32_t now = inverted_quads();
            if (now >= previous) rings = std::min(rings + 1, 4);
            previous = now;
        }
    }

    void add_work(int32_t v) {
        if (mark_[std::size_t(v)]) return;
        mark_[std::size_t(v)] = 1;
        work_.push_back(v);
    }

    // Laplacian sweeps: each movable vertex to the mean of its edge neighbours (then back onto
    // its arc), kept only if no quad round it inverts and the worst of them stays at or above
    // the guard, or does not get worse where it was below. Stops early once nothing moves.
    int32_t smooth() {
        const int32_t n = int32_t(mesh_.vertices.size());
        int32_t sweeps = 0;
        for (; sweeps < options_.max_sweeps; ++sweeps) {
            double largest_move = 0;
            for (int32_t v = 0; v < n; ++v) {
                if (!movable(v)) continue;
                const int32_t a = neighbour_start_[std::size_t(v)], b = neighbour_start_[std::size_t(v) + 1];
                if (b == a) continue;
                Vec2 sum{0, 0};
                for (int32_t i = a; i < b; ++i) sum = sum + at(neighbour_list_[std::size_t(i)]);
                const Vec2 old = at(v);
                const double before = local_worst(v);
                double s = 0;
                const Vec2 target = constrained(v, (1.0 / (b - a)) * sum, &s);
                mesh_.vertices[std::size_t(v)] = target;
                const double after = local_worst(v);
                if (!(after > 0) || after < std::min(before, options_.guard)) {
                    mesh_.vertices[std::size_t(v)] = old;
                    continue;
                }
                place(v, target, s);
                const double scale = mean_edge(v);
                const Vec2 d = target - old;
                if (scale > 0) largest_move = std::max(largest_move, std::sqrt(dot(d, d)) / scale);
            }
            if (largest_move < 1e-4) {
                ++sweeps;
                break;
            }
        }
        return sweeps;
    }

    // What the sweeps left below the repair threshold, optimised a vertex at a time.
    void repair() {
        for (int32_t pass = 0; pass < 3; ++pass) {
            bool moved = false;
            for (int32_t v = 0; v < int32_t(mesh_.vertices.size()); ++v)
                if (movable(v) && local_worst(v) < options_.repair_below) moved |= optimise_vertex(v, options_.repair_below);
            if (!moved) break;
        }
    }

    // The largest least scaled Jacobian of the quads round v (each of their four corners), by
    // a compass search of sixteen directions. The quads beyond v do not change, so the mesh's
    // least value never drops. Returns the gain.
    double maximise_worst(int32_t v) {
        if (!movable(v)) return 0;
        const double start = local_worst(v);
        bool moved = false;
        const double best = compass_search<double>(
            v, 16, 1e-4, 80, [&] { return local_worst(v); }, [](double a, double b) { return a > b + 1e-12; }, &moved);
        return best - start;
    }

    // Max-min passes: the movable vertices round quads below polish_below, worst first, each
    // moved to raise the least scaled Jacobian round it; until a pass gains nothing.
    void polish() {
        for (int32_t pass = 0; pass < options_.polish_passes; ++pass) {
            work_.clear();
            for (int32_t q = 0; q < mesh_.quad_count(); ++q)
                if (quad_jacobian(q) < options_.polish_below)
                    for (int32_t k = 0; k < 4; ++k) {
                        const int32_t v = mesh_.quads[std::size_t(4 * q + k)];
                        if (movable(v)) add_work(v);
                    }
            for (int32_t v : work_) mark_[std::size_t(v)] = 0;
            if (work_.empty()) break;
            order_.clear();
            for (int32_t v : work_) order_.push_back({local_worst(v), v});
            std::sort(order_.begin(), order_.end());
            double gain = 0;
            for (const auto& [worst, v] : order_) gain = std::max(gain, maximise_worst(v));
            if (gain < 1e-6) break;
        }
    }

    QuadMesh& mesh_;
    const Layout& layout_;
    SmoothOptions options_;
    std::pmr::vector<int32_t> quad_start_, quad_list_;          // vertex -> quads round it
    std::pmr::vector<int32_t> neighbour_start_, neighbour_list_;  // vertex -> edge neighbours
    std::pmr::vector<double> along_;                            // per Layout point: arc length from its arc's start
    std::pmr::vector<double> s_;                                // on_arc: its arc length
    std::pmr::vector<double> bound_lo_, bound_hi_;              // on_arc: the fixed bounds of its slide
    std::pmr::vector<int32_t> before_, after_;                  // on_arc: its on_arc neighbours along the arc, or -1
    std::pmr::vector<int32_t> work_, next_work_;
    std::pmr::vector<uint8_t> mark_;
    std::pmr::vector<uint8_t> was_inverted_;
    std::pmr::vector<std::pair<double, int32_t>> order_;
};

}  // namespace

SmoothResult untangle_and_smooth(QuadMesh& mesh, const Layout& layout, const SmoothOptions& options,
                                 std::pmr::memory_resource* memory) {
    Smoother smoother(mesh, layout, options, memory);
    return smoother.run();
}

void measure_quality(QuadMesh& mesh, std::pmr::memory_resource* memory) {
    MeshQuality q;
    const int32_t quads = mesh.quad_count();
    double sum = 0;
    q.min_scaled_jacobian = quads > 0 ? 1 : 0;
    for (int32_t k = 0; k < quads; ++k) {
        const double j = scaled_jacobian(mesh, k);
        q.min_scaled_jacobian = std::min(q.min_scaled_jacobian, j);
        sum += j;
        q.inverted += j <= 0;
    }
    q.mean_scaled_jacobian = quads > 0 ? sum / quads : 0;
    std::pmr::vector<int32_t> valence(mesh.vertices.size(), 0, memory);
    for (int32_t v : mesh.quads) ++valence[std::size_t(v)];
    for (std::size_t v = 0; v < valence.size(); ++v)
        q.irregular_vertices += mesh.vertex_kind[v] == VertexKind::interior && valence[v] > 0 && valence[v] != 4;
    mesh.quality = q;
}

}  // namespace crossblock
