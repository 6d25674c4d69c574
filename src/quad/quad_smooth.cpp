// Untangling, guarded Laplacian smoothing and quality of the quad mesh (design §7): vertices on loops and features slide along the layout's polylines, a move that would invert a quad is not made.
#include "quad/quad_smooth.hpp"

#include <algorithm>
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
          neighbour_list_(memory), segment_hint_(memory), work_(memory), next_work_(memory), mark_(memory),
          was_inverted_(memory), order_(memory) {
        build_adjacency();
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
        segment_hint_.assign(n, -1);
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

    // The nearest point to p on v's arc polyline; the search starts at the piece found last
    // time and walks while it gets nearer, so that sliding costs little on long loops.
    Vec2 project(int32_t v, Vec2 p) {
        const LayoutArc& arc = layout_.arcs[std::size_t(mesh_.vertex_ref[std::size_t(v)])];
        const Vec2* pts = layout_.points.data() + arc.first;
        const int32_t pieces = arc.count - 1;
        if (pieces < 1) return pts[0];
        auto nearest_on = [&](int32_t s, Vec2& out) {
            const Vec2 a = pts[s], d = pts[s + 1] - pts[s];
            const double dd = dot(d, d);
            double t = dd > 0 ? dot(p - a, d) / dd : 0;
            t = std::min(1.0, std::max(0.0, t));
            out = a + t * d;
            const Vec2 e = p - out;
            return dot(e, e);
        };
        int32_t& hint = segment_hint_[std::size_t(v)];
        int32_t lo, hi;
        if (hint < 0 || hint >= pieces)
            lo = 0, hi = pieces - 1;
        else
            lo = std::max(hint - 4, 0), hi = std::min(hint + 4, pieces - 1);
        Vec2 best_point = pts[0], q;
        double best = HUGE_VAL;
        int32_t best_piece = lo;
        for (int32_t s = lo; s <= hi; ++s) {
            const double d = nearest_on(s, q);
            if (d < best) best = d, best_point = q, best_piece = s;
        }
        for (int32_t s = lo - 1; s >= 0 && best_piece == s + 1; --s) {
            const double d = nearest_on(s, q);
            if (d < best) best = d, best_point = q, best_piece = s;
        }
        for (int32_t s = hi + 1; s < pieces && best_piece == s - 1; ++s) {
            const double d = nearest_on(s, q);
            if (d < best) best = d, best_point = q, best_piece = s;
        }
        hint = best_piece;
        return best_point;
    }

    Vec2 constrained(int32_t v, Vec2 p) {
        return mesh_.vertex_kind[std::size_t(v)] == VertexKind::on_arc ? project(v, p) : p;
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

    // A compass search on v's position for the best Score: eight directions at a step that
    // halves when none of them helps. Returns whether v moved.
    bool optimise_vertex(int32_t v, double threshold) {
        if (!movable(v)) return false;
        double step = 0.25 * mean_edge(v);
        const double stop = 1e-3 * step;
        Vec2& p = mesh_.vertices[std::size_t(v)];
        const int32_t hint = segment_hint_[std::size_t(v)];
        Score current = local_score(v, threshold);
        bool moved = false;
        for (int32_t iteration = 0; iteration < 60 && step > stop; ++iteration) {
            const Vec2 from = p;
            Vec2 best_at = from;
            Score best = current;
            for (int32_t d = 0; d < 8; ++d) {
                const double angle = kPi / 4 * d;
                p = constrained(v, from + step * Vec2{std::cos(angle), std::sin(angle)});
                const Score s = local_score(v, threshold);
                if (s.better_than(best)) best = s, best_at = p;
            }
            p = best_at;
            if (best_at == from) {
                step *= 0.5;
            } else {
                current = best;
                moved = true;
            }
        }
        if (!moved) segment_hint_[std::size_t(v)] = hint;
        else if (mesh_.vertex_kind[std::size_t(v)] == VertexKind::on_arc) project(v, p);  // the hint of where it is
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
                const int32_t hint = segment_hint_[std::size_t(v)];
                const double before = local_worst(v);
                const Vec2 target = constrained(v, (1.0 / (b - a)) * sum);
                mesh_.vertices[std::size_t(v)] = target;
                const double after = local_worst(v);
                if (!(after > 0) || after < std::min(before, options_.guard)) {
                    mesh_.vertices[std::size_t(v)] = old;
                    segment_hint_[std::size_t(v)] = hint;
                    continue;
                }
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

    // A compass search on v's position for the largest least scaled Jacobian of the quads
    // round v (each of their four corners): sixteen directions, a step that halves when none
    // of them helps. The quads beyond v do not change, so the mesh's least value never drops.
    // Returns the gain.
    double maximise_worst(int32_t v) {
        if (!movable(v)) return 0;
        double step = 0.25 * mean_edge(v);
        const double stop = 1e-4 * step;
        Vec2& p = mesh_.vertices[std::size_t(v)];
        const int32_t hint = segment_hint_[std::size_t(v)];
        const double start = local_worst(v);
        double current = start;
        bool moved = false;
        for (int32_t iteration = 0; iteration < 80 && step > stop; ++iteration) {
            const Vec2 from = p;
            Vec2 best_at = from;
            double best = current;
            for (int32_t d = 0; d < 16; ++d) {
                const double angle = kPi / 8 * d;
                p = constrained(v, from + step * Vec2{std::cos(angle), std::sin(angle)});
                const double s = local_worst(v);
                if (s > best + 1e-12) best = s, best_at = p;
            }
            p = best_at;
            if (best_at == from) {
                step *= 0.5;
            } else {
                current = best;
                moved = true;
            }
        }
        if (!moved) segment_hint_[std::size_t(v)] = hint;
        else if (mesh_.vertex_kind[std::size_t(v)] == VertexKind::on_arc) project(v, p);
        return current - start;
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
    std::pmr::vector<int32_t> segment_hint_;                    // on_arc: its polyline piece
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
