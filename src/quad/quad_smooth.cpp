// Untangling, guarded Laplacian smoothing and quality of the quad mesh (design §7): vertices on loops and features slide along the layout's polylines, a move that would invert a quad is not made.
//
// What it costs: every phase works on the quads round the vertex it moves, never on the whole
// mesh again. quality_ caches each quad's quality (in the sweeps, a lower bound that a move
// lowers by what it can cost, so that most guards measure nothing); a vertex's searches
// measure only what a move of it changes (the star), and refuse most places tried without a
// square root; the polish keeps its own list of the quads below polish_below. Every phase
// keeps the moves the plain measurement would keep, so the mesh is the same, bit for bit, as
// measuring everything every time would make it.
#include "quad/quad_smooth.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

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

// Edges shorter than this many target sizes count against a quad in the smoother's eyes.
constexpr double kShortEdge = 0.25;
// A boundary vertex slides along its arc at most kReach target sizes from its first place,
// and keeps at least kKeep of its first distance to the vertices before and after it on the
// arc: a boundary quad never shrinks to a sliver beside its neighbour. Against 1 and 0.35,
// 2 and 0.2 met the contract on 12 more of the adversarial seeds 0-599 (540) and 15 more of
// 600-1199 (535), none fewer elsewhere: the grid line from a narrow slit's end to a loop half
// a size away needs the loop's vertices to gather above it.
constexpr double kReach = 2.0;
constexpr double kKeep = 0.2;
// The repair and the polish make no move that leaves two neighbouring quads' areas (each over
// its target cell area) further apart than this, unless they were already: just inside the
// contract's 10 (a tighter guard forbids more good moves than it saves: 8 met the contract
// on 10 fewer of the adversarial seeds 0-599 than 9.5).
constexpr double kAreaJump = 9.5;
// keeps_areas pulls a refused place back toward the old one by halves down to this fraction.
constexpr double kPullBackLeast = 1.0 / 16;
// relieve_area_jumps: its passes, and the quality it may lower a quad to (none that was lower).
constexpr int32_t kAreaPasses = 8;
constexpr double kAreaKeepQuality = 0.4;
// make_room: the quality it may lower a quad to. The neighbours of a vertex whose better place
// the areas refused spread the areas round it, so that the next round may take that place:
// adversarial seeds 0-1199 meeting the contract, 1077 without, 1100 with it (0.4: 1100, 0.8: 1096).
constexpr double kRoomKeepQuality = 0.6;
// The repair, the polish, the area relief and the room, run again while a few quads are below
// repair_below: each leaves places the others can improve (a vertex the relief moved, a star
// the polish left once its neighbours moved).
// Adversarial seeds 0-599 and 600-1199 meeting the contract: 516 and 502 with one round,
// 543 and 535 with three, 545 and 535 with five (before make_room); with it, 556 and 544 with
// three rounds, 559 and 549 with six (560 and 547 once the area relief, too, keeps each quad's
// own floor rather than its star's worst).
constexpr int32_t kFinishRounds = 6;
// A round after the first only while the quads below repair_below are a few a round can mend:
// at most this share of the mesh's quads, or this many. Where a fifth of the quads are that
// bad (a block's grid folded through the S1223's annulus at 0.015 chord: 20,000 of 105,000),
// each round's polish cost 6-9 s and lifted 1-2 % of them.
constexpr double kRoundsBelowShare = 0.01;
constexpr int32_t kRoundsBelowLeast = 64;

class Smoother {
public:
    Smoother(QuadMesh& mesh, const Layout& layout, const Metric& metric, const SmoothOptions& options,
             std::pmr::memory_resource* memory)
        : mesh_(mesh), layout_(layout), options_(options), quad_start_(memory), quad_list_(memory), corner_list_(memory),
          neighbour_start_(memory), neighbour_list_(memory), along_(memory), parameter_(memory), parameter_place_(memory),
          window_of_(memory), windows_(memory), window_vertex_(memory), origin_of_(memory), origin_(memory),
          scratch_windows_(memory), areas_(memory), floors_(memory), refused_(memory),
          box_start_(memory), boxes_(memory), tensor_(memory), largest_size_(memory), quality_(memory), after_(memory),
          spokes_(memory), wings_(memory), work_(memory), next_work_(memory), inverted_(memory), low_(memory),
          mark_(memory), stale_(memory), was_inverted_(memory), order_(memory) {
        build_adjacency();
        build_metric_tensors(metric);
        measure_along_arcs();
        parameter_.assign(mesh_.vertices.size(), 0);
        parameter_place_.assign(mesh_.vertices.size(), Vec2{HUGE_VAL, HUGE_VAL});  // none measured yet
        build_arc_windows();
    }

    SmoothResult run() {
        SmoothResult result;
        const int32_t quads = mesh_.quad_count();
        // One pass over the quads for both what is inverted and the sweeps' first qualities.
        quality_.resize(std::size_t(quads));
        for (int32_t q = 0; q < quads; ++q) {
            std::array<double, 4> corners, edges;
            quad_values(q, corners, &edges);
            quality_[std::size_t(q)] = quality_of(corners, edges);
            if (std::min({1.0, corners[0], corners[1], corners[2], corners[3]}) <= 0) was_inverted_.push_back(q);
        }
        result.inverted_before = int32_t(was_inverted_.size());
        if (result.inverted_before > 0) untangle();
        result.sweeps = smooth();
        for (int32_t round = 0; round < kFinishRounds; ++round) {
            // The rounds after the first are for the quads below repair_below: their polish's
            // later passes take only those (30P30N in its box at 0.015 chord, one quad below
            // 0.4 at its slat's trailing edge: 50 passes over 1,000 quads below 0.5 each round,
            // the mesh stage 5.7 times the field; adversarial seeds 0-1199 keeping the
            // contract: 1125 polishing below 0.5 in every round, 1124 so).
            const double later_below = round == 0 ? options_.polish_later_below : options_.repair_below;
            const bool repaired = repair(), polished = polish(later_below), relieved = relieve_area_jumps(), roomed = make_room();
            if ((!repaired && !polished && !relieved && !roomed) || !few_below(options_.repair_below)) break;
        }
        if (any_inverted()) untangle();
        for (int32_t q : was_inverted_) result.untangled += quad_jacobian(q) > 0;
        return result;
    }

private:
    bool movable(int32_t v) const { return mesh_.vertex_kind[std::size_t(v)] != VertexKind::fixed; }

    void build_adjacency() {
        const std::size_t n = mesh_.vertices.size();
        const int32_t quads = mesh_.quad_count();
        // A counting sort: quad_start_[v + 1] counts v's corners, then is where v's list starts
        // (the fill's cursor), then where it ends.
        quad_start_.assign(n + 1, 0);
        for (int32_t v : mesh_.quads) ++quad_start_[std::size_t(v) + 1];
        for (std::size_t v = 0, start = 0; v < n; ++v) start += std::exchange(quad_start_[v + 1], int32_t(start));
        quad_list_.resize(mesh_.quads.size());
        corner_list_.resize(mesh_.quads.size());
        for (int32_t q = 0; q < quads; ++q) {
            const int32_t* c = mesh_.quads.data() + 4 * std::size_t(q);
            const bool distinct = c[0] != c[1] && c[0] != c[2] && c[0] != c[3] && c[1] != c[2] && c[1] != c[3] && c[2] != c[3];
            for (int32_t k = 0; k < 4; ++k) {
                const std::size_t i = std::size_t(quad_start_[std::size_t(c[k]) + 1]++);
                quad_list_[i] = q;
                corner_list_[i] = int8_t(distinct || std::count(c, c + 4, c[k]) == 1 ? k : -1);
            }
        }
        // Edge neighbours: the two quad neighbours of v in each quad round it, without repeats.
        neighbour_start_.assign(n + 1, 0);
        neighbour_list_.reserve(2 * mesh_.quads.size());
        for (std::size_t v = 0; v < n; ++v) {
            const auto first = neighbour_list_.begin() + std::ptrdiff_t(neighbour_list_.size());
            const auto add = [&](int32_t w) {
                if (w != int32_t(v) && std::find(first, neighbour_list_.end(), w) == neighbour_list_.end())
                    neighbour_list_.push_back(w);
            };
            for (int32_t i = quad_start_[v]; i < quad_start_[v + 1]; ++i) {
                const int32_t* q = mesh_.quads.data() + 4 * std::size_t(quad_list_[std::size_t(i)]);
                for (int32_t k = 0; k < 4; ++k)
                    if (corner_list_[std::size_t(i)] == k || (corner_list_[std::size_t(i)] < 0 && q[k] == int32_t(v))) {
                        add(q[(k + 1) & 3]);
                        add(q[(k + 3) & 3]);
                    }
            }
            neighbour_start_[v + 1] = int32_t(neighbour_list_.size());
        }
        mark_.assign(n, 0);
    }

    Vec2 at(int32_t v) const { return mesh_.vertices[std::size_t(v)]; }

    // scaled_jacobian(mesh_, q), from quad_values' corners.
    double quad_jacobian(int32_t q) const {
        std::array<double, 4> corners;
        quad_values(q, corners, nullptr);
        return std::min({1.0, corners[0], corners[1], corners[2], corners[3]});
    }

    // The metric length of edge uv, by the mean of its ends' metric tensors.
    double edge_length(int32_t u, int32_t v) const {
        const Vec2 d = at(v) - at(u);
        if (uniform_size_ > 0) return std::sqrt(dot(d, d)) / uniform_size_;
        const auto& a = tensor_[std::size_t(u)];
        const auto& b = tensor_[std::size_t(v)];
        const double m11 = 0.5 * (a[0] + b[0]), m12 = 0.5 * (a[1] + b[1]), m22 = 0.5 * (a[2] + b[2]);
        return std::sqrt(std::max(0.0, m11 * d.x * d.x + 2 * m12 * d.x * d.y + m22 * d.y * d.y));
    }

    // What the smoother raises: the least scaled Jacobian of the quad's corners, and the
    // shortest edge against kShortEdge, for a vanishing edge is as bad as a flat corner
    // though the scaled Jacobian does not see it (design §10).
    double quad_quality(int32_t quad) const {
        std::array<double, 4> corners, edges;
        quad_values(quad, corners, &edges);
        return quality_of(corners, edges);
    }

    static double quality_of(const std::array<double, 4>& corners, const std::array<double, 4>& edges) {
        double worst = 1;
        for (std::size_t k = 0; k < 4; ++k) worst = std::min({worst, corners[k], edges[k]});
        return worst;
    }

    // Corner k's scaled Jacobian and edge k's (from corner k to k + 1) metric length over
    // kShortEdge (edges may be null). Each edge's length is taken once for both corners at its
    // ends (and its metric length where the metric is uniform): the same values as
    // corner_scaled_jacobian's and edge_length's, a third of the square roots.
    void quad_values(int32_t quad, std::array<double, 4>& corners, std::array<double, 4>* edges) const {
        const int32_t* q = mesh_.quads.data() + 4 * std::size_t(quad);
        std::array<Vec2, 4> e;
        std::array<double, 4> length;
        for (std::size_t k = 0; k < 4; ++k) {
            e[k] = at(q[(k + 1) % 4]) - at(q[k]);
            length[k] = std::sqrt(dot(e[k], e[k]));
        }
        for (std::size_t k = 0; k < 4; ++k) {
            const Vec2 back = e[(k + 3) % 4];
            corners[k] = corner(e[k], {-back.x, -back.y}, length[k], length[(k + 3) % 4]);
            if (edges)
                (*edges)[k] = (uniform_size_ > 0 ? length[k] / uniform_size_ : edge_length(q[k], q[(k + 1) % 4])) / kShortEdge;
        }
    }

    // corner_scaled_jacobian from the corner's edge vectors and their lengths.
    static double corner(Vec2 next, Vec2 previous, double next_length, double previous_length) {
        if (!(next_length > 0) || !(previous_length > 0)) return 0;
        return cross(next, previous) / (next_length * previous_length);
    }

    // ---- Clearing a bound without a square root or a division. ----
    // A move is mostly refused or kept on whether the quality round v stays at or above some t;
    // its value is wanted only then. So: a corner's cross / (|e1| |e2|) >= t > 0 is cross > 0 and
    // cross^2 >= t^2 |e1|^2 |e2|^2; an edge's metric length / kShortEdge >= t is its squared
    // (unscaled) metric length >= edge_bound2(t). Up to rounding, the same answers.

    // (t kShortEdge)^2, in the units of raw_metric2_with; a bare "above 0" for t <= 0.
    double edge_bound2(double t) const {
        if (!(t > 0)) return 0;
        const double b = t * kShortEdge * (uniform_size_ > 0 ? uniform_size_ : 1);
        return b * b;
    }

    // The squared metric length of d under the tensor m (times uniform_size_^2 where uniform).
    static double raw_metric2_with(const std::array<double, 3>& m, Vec2 d) {
        return m[0] * d.x * d.x + 2 * m[1] * d.x * d.y + m[2] * d.y * d.y;
    }

    static bool corner_clears(Vec2 next, Vec2 previous, double next2, double previous2, double t2) {
        const double c = cross(next, previous);
        return c > 0 && c * c >= t2 * next2 * previous2;
    }

    // Whether some quads' quality is below t, but no more than kRoundsBelowShare of them (or
    // kRoundsBelowLeast), from quality_ as the polish leaves it (exact below polish_below; t
    // must not be above it).
    bool few_below(double t) const {
        const auto below = std::count_if(quality_.begin(), quality_.end(), [&](double q) { return q < t; });
        return below > 0 && double(below) <= std::max(double(kRoundsBelowLeast), kRoundsBelowShare * double(quality_.size()));
    }

    // Whether a quad is inverted, from quality_ as the polish leaves it (exact below
    // polish_below, and no quad above it is inverted): a quad is inverted exactly when its
    // quality is at most 0 (a corner at most 0, or an edge of no length, whose corners are 0).
    bool any_inverted() const {
        for (int32_t q = 0; q < mesh_.quad_count(); ++q)
            if (quality_[std::size_t(q)] <= 0 && quad_jacobian(q) <= 0) return true;
        return false;
    }

    // ---- The quality cache: quality_[q] is quad_quality(q) for the vertices as they are. ----
    // Measured once (run), then every move refreshes the quads round the vertex, so that a
    // vertex's worst quad costs four loads instead of four quads' worth of square roots. In
    // the sweeps and after them it is a lower bound where it is at or above the level the
    // phase asks about (smooth, measure_below).

    // After the sweeps' bounds: exact again wherever the bound is below `level`; above it a
    // bound is enough for whoever asks whether a quad is below level.
    void measure_below(double level) {
        for (int32_t q = 0; q < mesh_.quad_count(); ++q)
            if (quality_[std::size_t(q)] < level) quality_[std::size_t(q)] = quad_quality(q);
    }

    // The least quality of the quads round v, from the cache.
    double cached_worst(int32_t v) const {
        double worst = 1;
        for (int32_t i = quad_start_[std::size_t(v)]; i < quad_start_[std::size_t(v) + 1]; ++i)
            worst = std::min(worst, quality_[std::size_t(quad_list_[std::size_t(i)])]);
        return worst;
    }

    void refresh_round(int32_t v) {
        for (int32_t i = quad_start_[std::size_t(v)]; i < quad_start_[std::size_t(v) + 1]; ++i) {
            const int32_t q = quad_list_[std::size_t(i)];
            quality_[std::size_t(q)] = quad_quality(q);
        }
    }

    // Marks every vertex of the quads round v but v: what a move of v can change the outcome
    // of (a Laplacian target, a guard, a search's values). mark is stale_.
    void touch_round(int32_t v) {
        for (int32_t i = quad_start_[std::size_t(v)]; i < quad_start_[std::size_t(v) + 1]; ++i) {
            const int32_t* q = mesh_.quads.data() + 4 * std::size_t(quad_list_[std::size_t(i)]);
            for (int32_t k = 0; k < 4; ++k)
                if (q[k] != v) stale_[std::size_t(q[k])] = 1;
        }
    }

    // ---- The star: the quads round one vertex v, split by what a move of v changes. ----
    // Of each quad a move changes v's corner, its two neighbours' corners and the two edges at
    // v; the corner opposite v and the two far edges stay. So build_star measures those once
    // (a wing's floor), and star_worst, at each place tried, only the edges at v (the spokes,
    // each shared by two quads) and three corners a quad. Every value is computed from the same
    // operands in the same order as quad_quality, so star_worst gives the least quad_quality
    // round v bit for bit.

    struct Spoke {
        int32_t w = 0;                       // the vertex at the other end
        std::array<double, 3> tensor{};      // the mean of v's and w's metric tensors
        Vec2 d;                              // w - v, at the place tried
        double length = 0, metric = 0;       // |d|, and edge_length(v, w) / kShortEdge
        double length2 = 0;                  // |d|^2 (star_clears)
        int32_t place = 0;                   // star_clears: the place d and length2 are for
        bool clears = false;                 // ... and whether the edge clears the bound there
    };
    struct Wing {
        int32_t quad = 0;
        int32_t k = -1;          // v's corner in the quad; -1: v is twice in it
        int32_t a = -1, b = -1;  // spokes to the corners before and after v
        Vec2 bc, ac;             // c - b and c - a, c the corner opposite v
        double bc_length = 0, ac_length = 0;
        double bc2 = 0, ac2 = 0;  // their squares
        double c_corner = 0, bc_metric = 0, ca_metric = 0;  // c's scaled Jacobian, the far edges' metric / kShortEdge
        double floor = 1;        // min(1, the three)
        double quality = 0;      // the quad's quality where star_worst last measured it
    };

    int32_t spoke_to(int32_t v, int32_t w) {
        for (std::size_t i = 0; i < spokes_.size(); ++i)
            if (spokes_[i].w == w) return int32_t(i);
        Spoke s;
        s.w = w;
        if (uniform_size_ <= 0) {
            const auto& a = tensor_[std::size_t(w)];
            const auto& b = tensor_[std::size_t(v)];
            s.tensor = {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])};
        }
        spokes_.push_back(s);
        return int32_t(spokes_.size() - 1);
    }

    // The wings in the order of quad_list_, or with worst_first in order of their quads'
    // quality, worst first, so that an early exit comes at the first wing most of the time.
    void build_star(int32_t v, bool worst_first) {
        spokes_.clear();
        wings_.clear();
        place_ = 0;
        for (int32_t i = quad_start_[std::size_t(v)]; i < quad_start_[std::size_t(v) + 1]; ++i) {
            Wing wing;
            wing.quad = quad_list_[std::size_t(i)];
            const int32_t* q = mesh_.quads.data() + 4 * std::size_t(wing.quad);
            const int32_t k = wing.k = corner_list_[std::size_t(i)];
            if (k >= 0) {
                const int32_t a = q[(k + 3) & 3], b = q[(k + 1) & 3], c = q[(k + 2) & 3];
                wing.a = spoke_to(v, a);
                wing.b = spoke_to(v, b);
                wing.bc = at(c) - at(b);
                wing.ac = at(c) - at(a);
                wing.bc2 = dot(wing.bc, wing.bc);
                wing.ac2 = dot(wing.ac, wing.ac);
                wing.bc_length = std::sqrt(wing.bc2);
                wing.ac_length = std::sqrt(wing.ac2);
                wing.c_corner = corner_scaled_jacobian(at(b), at(c), at(a));
                wing.bc_metric = edge_length(b, c) / kShortEdge;
                wing.ca_metric = edge_length(c, a) / kShortEdge;
                wing.floor = std::min({1.0, wing.c_corner, wing.bc_metric, wing.ca_metric});
            }
            wings_.push_back(wing);
        }
        if (!worst_first) return;
        std::sort(wings_.begin(), wings_.end(), [&](const Wing& x, const Wing& y) {
            const double qx = quality_[std::size_t(x.quad)], qy = quality_[std::size_t(y.quad)];
            return qx < qy || (qx == qy && x.quad < y.quad);
        });
    }

    // The least a move of v can make its worst quad: the wings' floors.
    double star_floor() const {
        double floor = 1;
        for (const Wing& wing : wings_) floor = std::min(floor, wing.floor);
        return floor;
    }

    // Whether, with v where it is now, every value round v that a move of v changes (its corner,
    // its two neighbours' corners in each quad, the edges at v) is at least t > 0: the wings
    // worst first, each spoke measured when a wing first needs it; the wing that fails goes
    // first for the next place, which it most often fails too. What v does not move is left
    // out: the caller has checked the floors.
    bool star_clears(int32_t v, double t) {
        const double t2 = t * t, edge2 = edge_bound2(t);
        const Vec2 p = at(v);
        ++place_;
        const auto spoke_clears = [&](Spoke& s) {
            if (s.place != place_) {
                s.place = place_;
                s.d = at(s.w) - p;
                s.length2 = dot(s.d, s.d);
                const double m2 = uniform_size_ > 0 ? s.length2 : raw_metric2_with(s.tensor, s.d);
                s.clears = m2 > 0 && m2 >= edge2;
            }
            return s.clears;
        };
        for (std::size_t i = 0; i < wings_.size(); ++i) {
            const Wing& wing = wings_[i];
            bool clears;
            if (wing.a < 0) {
                const double value = quad_quality(wing.quad);
                clears = value > 0 && value >= t;
            } else {
                Spoke& a = spokes_[std::size_t(wing.a)];
                Spoke& b = spokes_[std::size_t(wing.b)];
                clears = spoke_clears(a) && spoke_clears(b) && corner_clears(b.d, a.d, b.length2, a.length2, t2) &&
                         corner_clears(wing.bc, {-b.d.x, -b.d.y}, wing.bc2, b.length2, t2) &&
                         corner_clears({-a.d.x, -a.d.y}, wing.ac, a.length2, wing.ac2, t2);
            }
            if (!clears) {
                if (i > 0) std::swap(wings_[0], wings_[i]);
                return false;
            }
        }
        return true;
    }

    // Keeps what star_worst measured last, every wing measured: v stays there. (The polish's:
    // low_ learns of the quads it leaves below polish_below.)
    void commit_star() {
        for (const Wing& wing : wings_) {
            quality_[std::size_t(wing.quad)] = wing.quality;
            if (wing.quality < options_.polish_below) low_.push_back(wing.quad);
        }
    }

    // The spokes' vectors, lengths and metric lengths with v where it is now.
    void measure_spokes(int32_t v) {
        const Vec2 p = at(v);
        for (Spoke& s : spokes_) {
            s.d = at(s.w) - p;
            s.length = std::sqrt(dot(s.d, s.d));
            const double metric =
                uniform_size_ > 0 ? s.length / uniform_size_ : std::sqrt(std::max(0.0, raw_metric2_with(s.tensor, s.d)));
            s.metric = metric / kShortEdge;
        }
    }

    // quad_values of a wing's quad from the spokes measured and what the wing keeps.
    void wing_values(const Wing& wing, std::array<double, 4>& corners, std::array<double, 4>& edges) const {
        if (wing.k < 0) {
            quad_values(wing.quad, corners, &edges);
            return;
        }
        const Spoke& a = spokes_[std::size_t(wing.a)];
        const Spoke& b = spokes_[std::size_t(wing.b)];
        const std::size_t k = std::size_t(wing.k);
        corners[k] = corner(b.d, a.d, b.length, a.length);
        corners[(k + 1) & 3] = corner(wing.bc, {-b.d.x, -b.d.y}, wing.bc_length, b.length);
        corners[(k + 2) & 3] = wing.c_corner;
        corners[(k + 3) & 3] = corner({-a.d.x, -a.d.y}, wing.ac, a.length, wing.ac_length);
        edges[k] = b.metric;
        edges[(k + 1) & 3] = wing.bc_metric;
        edges[(k + 2) & 3] = wing.ca_metric;
        edges[(k + 3) & 3] = a.metric;
    }

    // The least quality round v with v where it is now, the star built round v. Stops as soon as the worst
    // so far is at most `bound` (what a caller would refuse anyway) and returns it; when the
    // value returned is above bound every wing was measured, its quad's quality in its wing.
    double star_worst(int32_t v, double bound) {
        measure_spokes(v);
        double worst = 1;
        for (Wing& wing : wings_) {
            std::array<double, 4> corners, edges;
            wing_values(wing, corners, edges);
            double value = 1;
            for (std::size_t k = 0; k < 4; ++k) value = std::min({value, corners[k], edges[k]});
            wing.quality = value;
            worst = std::min(worst, value);
            if (worst <= bound) return worst;
        }
        return worst;
    }

    // What the untangler and the repair compare: first the corners round v that are inverted
    // (fewer is better), then the sum of every corner's and every edge's (over kShortEdge)
    // shortfall below `threshold` (nearer 0 is better). What v does not touch only adds a
    // constant.
    struct Score {
        int32_t inverted = 0;
        double shortfall = 0;
        bool better_than(const Score& o) const {
            if (inverted != o.inverted) return inverted < o.inverted;
            return shortfall > o.shortfall + 1e-12;
        }
    };
    static void add_score(Score& s, const std::array<double, 4>& corners, const std::array<double, 4>& edges, double threshold) {
        for (std::size_t k = 0; k < 4; ++k) {
            s.inverted += corners[k] <= 0;
            s.shortfall += std::min(corners[k] - threshold, 0.0);
            s.shortfall += std::min(edges[k] - threshold, 0.0);
        }
    }

    // The Score round v with v where it is now, the star built in quad_list_ order: every quad's
    // corners and edges, k = 0..3, as a plain measure would add them.
    Score star_score(int32_t v, double threshold) {
        measure_spokes(v);
        Score s;
        for (const Wing& wing : wings_) {
            std::array<double, 4> corners, edges;
            wing_values(wing, corners, edges);
            add_score(s, corners, edges, threshold);
        }
        return s;
    }

    // Arc length along the Layout's polylines: along_[i] for point i of its arc, from the arc's
    // first point.
    void measure_along_arcs() {
        along_.assign(layout_.points.size(), 0);
        for (const LayoutArc& a : layout_.arcs)
            for (int32_t i = a.first + 1; i < a.first + a.count; ++i) {
                const Vec2 d = layout_.points[std::size_t(i)] - layout_.points[std::size_t(i - 1)];
                along_[std::size_t(i)] = along_[std::size_t(i - 1)] + std::sqrt(dot(d, d));
            }
    }

    // Each on_arc vertex slides within a window round where it is, between the vertices before
    // and after it on the arc (on_arc or fixed, or the arc's ends) as they are now, by the
    // limits of kReach and kKeep. So the boundary keeps its order and, near enough, the
    // divisions' spacing. The windows are measured again between the phases (and the
    // polish's passes), so that a row of boundary vertices can shift together where one quad
    // needs it: a rung that leaves a corner of a block's side at a slant is put straight only
    // when the vertices beyond it on the opposite side make way.
    void build_arc_windows() {
        const bool first_time = origin_of_.empty();
        const std::size_t n = mesh_.vertices.size();
        if (first_time) origin_of_.assign(n, -1);
        window_of_.assign(n, -1);
        windows_.clear();
        window_vertex_.clear();
        double scale = 0;
        for (const Vec2& p : layout_.points) scale = std::max({scale, std::fabs(p.x), std::fabs(p.y)});
        // Entries ((arc, arc length), vertex): the on_arc vertices, and the fixed vertices on
        // their arc next to them (a collapse may fix one in an arc's middle).
        std::pmr::vector<std::pair<std::pair<int32_t, double>, int32_t>> entries(windows_.get_allocator());
        for (int32_t v = 0; v < int32_t(n); ++v) {
            if (mesh_.vertex_kind[std::size_t(v)] != VertexKind::on_arc) continue;
            const int32_t e = mesh_.vertex_ref[std::size_t(v)];
            entries.push_back({{e, arc_parameter(v)}, v});
            for (int32_t i = neighbour_start_[std::size_t(v)]; i < neighbour_start_[std::size_t(v) + 1]; ++i) {
                const int32_t u = neighbour_list_[std::size_t(i)];
                if (mesh_.vertex_kind[std::size_t(u)] != VertexKind::fixed) continue;
                Vec2 q;
                const double su = nearest_on_whole_arc(e, at(u), &q);
                const Vec2 d = q - at(u);
                if (dot(d, d) <= 1e-18 * scale * scale) entries.push_back({{e, su}, u});
            }
        }
        std::sort(entries.begin(), entries.end());
        for (std::size_t i = 0; i < entries.size(); ++i) {
            const int32_t v = entries[i].second, e = entries[i].first.first;
            if (mesh_.vertex_kind[std::size_t(v)] != VertexKind::on_arc) continue;
            const double here = entries[i].first.second;
            const double lo = i > 0 && entries[i - 1].first.first == e ? entries[i - 1].first.second : 0;
            const double hi = i + 1 < entries.size() && entries[i + 1].first.first == e
                                  ? entries[i + 1].first.second
                                  : arc_length(layout_.arcs[std::size_t(e)]);
            if (first_time) {
                origin_of_[std::size_t(v)] = int32_t(origin_.size());
                origin_.push_back({here, here - lo, hi - here});
            }
            const Origin& o = origin_[std::size_t(origin_of_[std::size_t(v)])];
            const double reach = kReach * local_size(v);
            // Half the slack to each neighbour, for it may move towards v in the same pass.
            const double slack_lo = std::max(0.0, here - lo - kKeep * o.gap_before);
            const double slack_hi = std::max(0.0, hi - here - kKeep * o.gap_after);
            Window w;
            w.lo = std::min(here, std::max(here - 0.5 * slack_lo, o.at - reach));
            w.hi = std::max(here, std::min(here + 0.5 * slack_hi, o.at + reach));
            w.first = first_piece(layout_.arcs[std::size_t(e)], w.lo);
            window_of_[std::size_t(v)] = int32_t(windows_.size());
            windows_.push_back(w);
            window_vertex_.push_back(v);
        }
    }

    // Where on_arc vertex v lies along its arc (nearest_on_whole_arc), measured again only once
    // it has moved: the windows are rebuilt every polish pass, and most vertices stay put.
    double arc_parameter(int32_t v) {
        if (!(parameter_place_[std::size_t(v)] == at(v))) {
            parameter_[std::size_t(v)] = nearest_on_whole_arc(mesh_.vertex_ref[std::size_t(v)], at(v), nullptr);
            parameter_place_[std::size_t(v)] = at(v);
        }
        return parameter_[std::size_t(v)];
    }

    // The smaller target size at v (its metric tensor's larger eigenvalue, inverted).
    double local_size(int32_t v) const {
        if (uniform_size_ > 0) return uniform_size_;
        const auto& m = tensor_[std::size_t(v)];
        const double mean = 0.5 * (m[0] + m[2]), half = std::hypot(0.5 * (m[0] - m[2]), m[1]);
        return 1 / std::sqrt(mean + half);
    }

    // Per vertex, the metric tensor M (m11, m12, m22) of its first place, so that an edge's
    // metric length costs no metric evaluation while the smoother tries places.
    void build_metric_tensors(const Metric& metric) {
        if (metric.uniform()) {
            uniform_size_ = metric.uniform_size();
            return;
        }
        tensor_.resize(mesh_.vertices.size());
        for (std::size_t v = 0; v < tensor_.size(); ++v) {
            const MetricValue m = metric.at(mesh_.vertices[v]);
            const double c = std::cos(m.angle), s = std::sin(m.angle);
            const double a = 1 / (m.h1 * m.h1), b = 1 / (m.h2 * m.h2);
            tensor_[v] = {c * c * a + s * s * b, c * s * (a - b), s * s * a + c * c * b};
        }
    }

    double arc_length(const LayoutArc& arc) const { return along_[std::size_t(arc.first + arc.count - 1)]; }

    // The nearest point to p on the arc's polyline between arc lengths lo and hi; returns its
    // arc length, the point into *out. The pieces are found by bisection on along_.
    double nearest_on_arc(const LayoutArc& arc, Vec2 p, double lo, double hi, Vec2* out) const {
        return nearest_on_arc(arc, p, lo, hi, first_piece(arc, lo), out);
    }

    // The piece of the arc's polyline where arc length lo falls.
    int32_t first_piece(const LayoutArc& arc, double lo) const {
        const double* s = along_.data() + arc.first;
        const int32_t first = int32_t(std::upper_bound(s, s + arc.count, lo) - s) - 1;
        return std::min(std::max(first, 0), arc.count - 2);
    }

    // The same from piece `first` (first_piece(arc, lo)): what the searches ask at each place
    // they try for an on_arc vertex, whose window's first piece is kept.
    double nearest_on_arc(const LayoutArc& arc, Vec2 p, double lo, double hi, int32_t first, Vec2* out) const {
        if (arc.count < 2) {
            if (out) *out = layout_.points[std::size_t(arc.first)];
            return 0;
        }
        Nearest n{lo, layout_.points[std::size_t(arc.first + first)]};
        scan_pieces(arc, p, lo, hi, first, arc.count - 1, n);
        if (out) *out = n.point;
        return n.s;
    }

    // The nearest point so far: its squared distance, arc length and place.
    struct Nearest {
        double s = 0;
        Vec2 point;
        double distance2 = HUGE_VAL;
    };

    // nearest_on_arc's pieces from..to - 1 (from the first, `first`, on while they start at or
    // before hi) into n: the first piece strictly nearer than n so far wins.
    void scan_pieces(const LayoutArc& arc, Vec2 p, double lo, double hi, int32_t first, int32_t to, Nearest& n,
                     int32_t from = -1) const {
        const Vec2* pts = layout_.points.data() + arc.first;
        const double* s = along_.data() + arc.first;
        for (int32_t i = from < 0 ? first : from; i < to && (i == first || s[i] <= hi); ++i) {
            const Vec2 a = pts[i], d = pts[i + 1] - pts[i];
            const double length = s[i + 1] - s[i];
            double t = length > 0 ? dot(p - a, d) / (length * length) : 0;
            // Keep to [lo, hi] on this piece.
            const double t_lo = length > 0 ? (lo - s[i]) / length : 0, t_hi = length > 0 ? (hi - s[i]) / length : 0;
            t = std::min(std::min(1.0, t_hi), std::max(std::max(0.0, t_lo), t));
            const Vec2 q = a + t * d, e = p - q;
            if (dot(e, e) < n.distance2) n.distance2 = dot(e, e), n.point = q, n.s = s[i] + t * length;
        }
    }

    // nearest_on_arc over the whole arc, for where the arcs' vertices are first found: the
    // arc's pieces go in runs of kRun, each in its bounding box, and a run whose box is
    // farther than a run already measured cannot hold the nearest piece; the rest are scanned
    // in order as nearest_on_arc would, so the answer is the same (a long loop has thousands
    // of pieces, and every vertex on it asks).
    static constexpr int32_t kRun = 16;

    double nearest_on_whole_arc(int32_t e, Vec2 p, Vec2* out) {
        const LayoutArc& arc = layout_.arcs[std::size_t(e)];
        const int32_t pieces = arc.count - 1;
        const double length = arc_length(arc);
        const int32_t first = first_piece(arc, 0);
        if (pieces < 2 * kRun) return nearest_on_arc(arc, p, 0, length, first, out);
        const std::array<double, 4>* boxes = run_boxes(e);
        const int32_t runs = (pieces + kRun - 1) / kRun;
        const auto box_distance2 = [&](int32_t r) {
            const std::array<double, 4>& b = boxes[r];
            const double dx = std::max({0.0, b[0] - p.x, p.x - b[2]}), dy = std::max({0.0, b[1] - p.y, p.y - b[3]});
            return dx * dx + dy * dy;
        };
        int32_t nearest_run = 0;
        for (int32_t r = 1; r < runs; ++r)
            if (box_distance2(r) < box_distance2(nearest_run)) nearest_run = r;
        Nearest probe{0, p};
        scan_pieces(arc, p, 0, length, first, std::min(pieces, (nearest_run + 1) * kRun), probe,
                    std::max(first, nearest_run * kRun));
        // A margin for the rounding of the distances (the box's is exact).
        const double farther = probe.distance2 * (1 + 1e-9);
        Nearest n{0, layout_.points[std::size_t(arc.first + first)]};
        for (int32_t r = first / kRun; r < runs; ++r)
            if (!(box_distance2(r) > farther))
                scan_pieces(arc, p, 0, length, first, std::min(pieces, (r + 1) * kRun), n, std::max(first, r * kRun));
        if (out) *out = n.point;
        return n.s;
    }

    // The bounding boxes (min x, min y, max x, max y) of arc e's runs of kRun pieces, made once.
    const std::array<double, 4>* run_boxes(int32_t e) {
        if (box_start_.empty()) box_start_.assign(layout_.arcs.size(), -1);
        if (box_start_[std::size_t(e)] < 0) {
            const LayoutArc& arc = layout_.arcs[std::size_t(e)];
            box_start_[std::size_t(e)] = int32_t(boxes_.size());
            for (int32_t r = 0; r * kRun < arc.count - 1; ++r) {
                std::array<double, 4> b{HUGE_VAL, HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
                for (int32_t i = r * kRun; i <= std::min(arc.count - 1, (r + 1) * kRun); ++i) {
                    const Vec2 q = layout_.points[std::size_t(arc.first + i)];
                    b = {std::min(b[0], q.x), std::min(b[1], q.y), std::max(b[2], q.x), std::max(b[3], q.y)};
                }
                boxes_.push_back(b);
            }
        }
        return boxes_.data() + box_start_[std::size_t(e)];
    }

    // Where v may go near p: p itself for an interior vertex; for an on_arc one the nearest
    // point of its arc within its window.
    Vec2 constrained(int32_t v, Vec2 p) const {
        if (mesh_.vertex_kind[std::size_t(v)] != VertexKind::on_arc) return p;
        const LayoutArc& arc = layout_.arcs[std::size_t(mesh_.vertex_ref[std::size_t(v)])];
        Vec2 out;
        const Window& w = windows_[std::size_t(window_of_[std::size_t(v)])];
        nearest_on_arc(arc, p, w.lo, w.hi, w.first, &out);
        return out;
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
    Vec2 compass_direction(int32_t n, int32_t d) const {
        return n == 8 ? eight_[std::size_t(d)] : sixteen_[std::size_t(d)];
    }

    static std::array<Vec2, 16> directions_round(int32_t n) {
        std::array<Vec2, 16> table{};
        for (int32_t d = 0; d < n; ++d) {
            const double angle = 2 * kPi / n * d;
            table[std::size_t(d)] = {std::cos(angle), std::sin(angle)};
        }
        return table;
    }

    // How a compass search goes: `directions` directions round the compass (8 or 16) at a step
    // that starts at a quarter of the vertex's mean edge and halves when none of them gives a
    // better value, until it is stop_fraction of its start, or after `iterations`.
    struct Compass {
        int32_t directions = 8;
        double stop_fraction = 1e-3;
        int32_t iterations = 60;
    };

    // A compass search on v's position from the value `current` where v is (better(a, b): a
    // beats b). v ends at the best place found; returns its value, and in *moved whether it
    // moved. evaluate(best) values v where it is; it may stop early with any value that does
    // not beat best.
    template <class Value, class Evaluate, class Better>
    Value compass_search(int32_t v, const Compass& compass, Value current, Evaluate&& evaluate, Better&& better, bool* moved) {
        double step = 0.25 * mean_edge(v);
        const double stop = compass.stop_fraction * step;
        Vec2& p = mesh_.vertices[std::size_t(v)];
        *moved = false;
        for (int32_t iteration = 0; iteration < compass.iterations && step > stop; ++iteration) {
            const Vec2 from = p;
            Vec2 best_at = from;
            Value best = current;
            Vec2 last = from;
            for (int32_t d = 0; d < compass.directions; ++d) {
                p = constrained(v, from + step * compass_direction(compass.directions, d));
                // An on_arc vertex's places often come out the same (its window's ends): the same
                // place as the last or as where v stands cannot beat the best so far.
                if (p == last || p == from) continue;
                last = p;
                const Value value = evaluate(best);
                if (better(value, best)) best = value, best_at = p;
            }
            p = best_at;
            if (best_at == from) {
                step *= 0.5;
            } else {
                current = best;
                *moved = true;
            }
        }
        return current;
    }

    // The best Score round v by a compass search of eight directions. Returns whether v moved.
    // With guard_areas, a move that leaves a jump of area round v (area_jump_round) above
    // kAreaJump and above what it was is not made.
    bool optimise_vertex(int32_t v, double threshold, bool guard_areas) {
        if (!movable(v)) return false;
        build_star(v, false);
        bool moved = false;
        const Compass compass;
        const Vec2 old = at(v);
        const Score start = star_score(v, threshold);
        compass_search<Score>(
            v, compass, start, [&](const Score&) { return star_score(v, threshold); },
            [](const Score& a, const Score& b) { return a.better_than(b); }, &moved);
        const auto beats_start = [&] { return star_score(v, threshold).better_than(start); };
        return moved && (!guard_areas || keeps_areas(v, old, beats_start));
    }

    // ---- Areas: the contract's neighbour area ratio (design §10), which the corners and edges
    // do not see: a boundary vertex slid for a better corner can leave a sliver beside a
    // full quad. ----

    // Whether v, moved from old to where it is, may stay where the areas allow: a jump above
    // kAreaJump that was not there before is refused, and v pulled back toward old by halves to
    // the first place that the areas allow and that still beats where v began (`beats`: the
    // search's goal, measured with v at the place). Else v goes back to old, and is one of the
    // refused_ that make_room spreads the areas round. A search's best place is often just past
    // such a jump; its first step usually is not.
    template <class Beats>
    bool keeps_areas(int32_t v, Vec2 old, Beats&& beats) {
        const double after = area_jump_round(v);
        if (!(after > kAreaJump)) return true;
        const Vec2 found = at(v);
        mesh_.vertices[std::size_t(v)] = old;
        const double before = area_jump_round(v);
        const auto allowed = [&](double jump) { return !(jump > kAreaJump) || jump <= before; };
        if (allowed(after)) {
            mesh_.vertices[std::size_t(v)] = found;
            return true;
        }
        for (double f = 0.5; f >= kPullBackLeast; f *= 0.5) {
            mesh_.vertices[std::size_t(v)] = constrained(v, old + f * (found - old));
            if (allowed(area_jump_round(v)) && beats()) return true;
        }
        mesh_.vertices[std::size_t(v)] = old;
        refused_.push_back(v);
        return false;
    }

    // The largest ratio of two quads' areas, each over its target cell area, across an edge of
    // a quad round v; an inverted or flat quad counts as infinitely far from any.
    double area_jump_round(int32_t v) const {
        double worst = 1;
        for (int32_t i = quad_start_[std::size_t(v)]; i < quad_start_[std::size_t(v) + 1]; ++i) {
            const int32_t q = quad_list_[std::size_t(i)];
            const int32_t* c = mesh_.quads.data() + 4 * std::size_t(q);
            const double aq = relative_area(q);
            for (int32_t k = 0; k < 4; ++k) {
                const int32_t a = c[k], b = c[(k + 1) & 3];
                for (int32_t j = quad_start_[std::size_t(a)]; j < quad_start_[std::size_t(a) + 1]; ++j) {
                    const int32_t r = quad_list_[std::size_t(j)];
                    const int32_t* d = mesh_.quads.data() + 4 * std::size_t(r);
                    if (r == q || std::find(d, d + 4, b) == d + 4) continue;
                    const double ar = relative_area(r);
                    worst = std::max(worst, aq > 0 && ar > 0 ? std::max(aq / ar, ar / aq) : HUGE_VAL);
                }
            }
        }
        return worst;
    }

    // The quad's area over its target cell area (h1 h2 by the mean of its corners' tensors).
    double relative_area(int32_t quad) const {
        const int32_t* c = mesh_.quads.data() + 4 * std::size_t(quad);
        const Vec2 d1 = at(c[2]) - at(c[0]), d2 = at(c[3]) - at(c[1]);
        const double area = 0.5 * cross(d1, d2);
        if (uniform_size_ > 0) return area / (uniform_size_ * uniform_size_);
        std::array<double, 3> m{0, 0, 0};
        for (int32_t k = 0; k < 4; ++k)
            for (std::size_t i = 0; i < 3; ++i) m[i] += 0.25 * tensor_[std::size_t(c[k])][i];
        return area * std::sqrt(std::max(0.0, m[0] * m[2] - m[1] * m[1]));
    }

    // Inverted quads first (design §7: never output one): their movable vertices are
    // optimised; when a pass makes no progress the set grows by a ring of neighbours. The mesh
    // is scanned once: after a pass only the quads round the vertices optimised can have
    // turned inverted or back. Keeps quality_ of the quads round each vertex moved.
    void untangle() {
        inverted_.clear();
        for (int32_t q = 0; q < mesh_.quad_count(); ++q)
            if (quad_jacobian(q) <= 0) inverted_.push_back(q);
        int32_t rings = 0, previous = int32_t(inverted_.size());
        for (int32_t pass = 0; pass < 40 && previous > 0; ++pass) {
            work_.clear();
            for (int32_t q : inverted_)
                for (int32_t k = 0; k < 4; ++k) add_work(mesh_.quads[std::size_t(4 * q + k)]);
            for (int32_t r = 0; r < rings; ++r) {
                next_work_.assign(work_.begin(), work_.end());
                for (int32_t v : next_work_)
                    for (int32_t i = neighbour_start_[std::size_t(v)]; i < neighbour_start_[std::size_t(v) + 1]; ++i)
                        add_work(neighbour_list_[std::size_t(i)]);
            }
            for (int32_t v : work_) mark_[std::size_t(v)] = 0;
            for (int32_t v : work_)
                if (optimise_vertex(v, 0.2, false)) refresh_round(v);
            // The inverted ones among the quads round the work (those inverted before are),
            // in the order of the mesh as a scan would find them.
            inverted_.clear();
            for (int32_t v : work_)
                for (int32_t i = quad_start_[std::size_t(v)]; i < quad_start_[std::size_t(v) + 1]; ++i)
                    inverted_.push_back(quad_list_[std::size_t(i)]);
            std::sort(inverted_.begin(), inverted_.end());
            inverted_.erase(std::unique(inverted_.begin(), inverted_.end()), inverted_.end());
            inverted_.erase(std::remove_if(inverted_.begin(), inverted_.end(), [&](int32_t q) { return quad_jacobian(q) > 0; }),
                            inverted_.end());
            const int32_t now = int32_t(inverted_.size());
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
    // The guard asks of most moves only whether the quads round the vertex stay above the
    // guard, and most are far above it: so during the sweeps quality_ holds a lower bound of
    // each quad's quality (exact where it was last measured), a move lowers the bounds round
    // the vertex by the most it can cost (MoveCost), and a quad is measured only when its bound
    // would fall below the guard. The moves kept are those measuring every time keeps.
    int32_t smooth() {
        const int32_t n = int32_t(mesh_.vertices.size());
        measure_largest_sizes();
        int32_t sweeps = 0;
        for (; sweeps < options_.max_sweeps; ++sweeps) {
            double largest_move = 0;
            for (int32_t v = 0; v < n; ++v) {
                if (!movable(v)) continue;
                const int32_t a = neighbour_start_[std::size_t(v)], b = neighbour_start_[std::size_t(v) + 1];
                if (b == a) continue;
                const Vec2 old = at(v);
                Vec2 sum{0, 0};
                double shortest2 = HUGE_VAL;  // v's shortest edge, squared
                for (int32_t i = a; i < b; ++i) {
                    const Vec2 w = at(neighbour_list_[std::size_t(i)]), d = w - old;
                    sum = sum + w;
                    shortest2 = std::min(shortest2, dot(d, d));
                }
                const Vec2 target = constrained(v, (b - a < kInverses ? inverses_[std::size_t(b - a)] : 1.0 / (b - a)) * sum);
                if (target == old) continue;
                if (!guarded_move(v, target, shortest2)) continue;
                // Only whether some move reaches 1e-4 matters: once one has, the rest are not measured.
                if (largest_move >= 1e-4) continue;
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

    // Upper bounds of sqrt(1 - b^2), the |cos| of an angle whose sine is at least b, from a table
    // on 1 - b^2: a square root for every quad of every move would cost more than the rest of
    // the sweeps' work. Entry i bounds 1 - b^2 < (i + 1) / kSteps.
    struct Cosines {
        static constexpr int32_t kSteps = 128;
        std::array<double, kSteps + 1> table{};

        Cosines() {
            for (int32_t i = 0; i <= kSteps; ++i) table[std::size_t(i)] = std::min(1.0, std::sqrt((i + 1.0) / kSteps));
        }
        double at_most(double b) const {
            if (!(b > 0)) return 1;
            return table[std::size_t(std::min(kSteps, int32_t((1 - b * b) * kSteps)))];
        }
    };

    // What a move of v by d can cost the quality of a quad round v. Of the quad it changes
    //  - the corners at v and at v's two neighbours in the quad. An edge at v of length l turns
    //    by at most asin(|d| / l) <= |d| / sqrt(l^2 - |d|^2), so with l the shortest edge at v
    //    (before the move) a corner's angle turns by at most twice that, `turn`; its scaled
    //    Jacobian, the sine, by at most |cos| turn + turn^2 / 2, and |cos| <= sqrt(1 - bound^2);
    //  - the edges at v: each stays at least l - |d| long, in metric length at least that over
    //    the largest target size round v (`edges`, over kShortEdge; left out where it is at
    //    least 1, above any bound, as it is for most moves).
    // The rest of the quad stays, at or above its bound. No bound for a move as long as l.
    struct MoveCost {
        const Cosines& cosines;
        bool bounded = false;
        double turn = 0, edges = HUGE_VAL;

        MoveCost(Vec2 d, double shortest2, double largest_size, const Cosines& table) : cosines(table) {
            const double move2 = dot(d, d);
            if (!(move2 < shortest2)) return;
            bounded = true;
            turn = 2 * std::sqrt(move2 / (shortest2 - move2));
            // |d| <= l / 2 and l / 2 >= kShortEdge size give edges >= 1 without a square root.
            const double reach = kShortEdge * largest_size;
            if (!(4 * move2 <= shortest2 && shortest2 >= 4 * reach * reach))
                edges = (std::sqrt(shortest2) - std::sqrt(move2)) / reach;
        }

        // A quad's bound after the move from its bound before; it grows with the bound. 1e-12:
        // more than any rounding in the quality itself.
        double lowered(double bound) const {
            if (!bounded) return -HUGE_VAL;
            return std::min(bound - cosines.at_most(bound) * turn - 0.5 * turn * turn - 1e-12, edges);
        }
    };

    // Moves v to target if the guard allows: the worst quality round v stays > 0 and at or above
    // least = min(what it was, guard). Returns whether v moved. Most often the worst bound round
    // v, lowered by the move's cost, clears the guard, and nothing is measured. Otherwise a quad
    // is measured where v goes only if its own lowered bound does not clear least, and where v
    // is only if its bound is below the guard (else it cannot lower least); what is measured
    // is kept, a full margin for the bounds again.
    bool guarded_move(int32_t v, Vec2 target, double shortest2) {
        const MoveCost cost(target - at(v), shortest2, largest_size(v), cosines_);
        const auto clears = [](double value, double least) { return value > 0 && value >= least; };
        const int32_t first = quad_start_[std::size_t(v)], end = quad_start_[std::size_t(v) + 1];
        double worst = 1;
        for (int32_t i = first; i < end; ++i) worst = std::min(worst, quality_[std::size_t(quad_list_[std::size_t(i)])]);
        if (clears(cost.lowered(worst), options_.guard)) {
            for (int32_t i = first; i < end; ++i) {
                double& bound = quality_[std::size_t(quad_list_[std::size_t(i)])];
                bound = cost.lowered(bound);
            }
            mesh_.vertices[std::size_t(v)] = target;
            return true;
        }
        double least = options_.guard;
        for (int32_t i = first; i < end; ++i) {
            const int32_t q = quad_list_[std::size_t(i)];
            if (quality_[std::size_t(q)] < options_.guard) least = std::min(least, quality_[std::size_t(q)] = quad_quality(q));
        }
        const Vec2 old = at(v);
        mesh_.vertices[std::size_t(v)] = target;
        after_.clear();
        for (int32_t i = first; i < end; ++i) {
            const int32_t q = quad_list_[std::size_t(i)];
            const double lowered = cost.lowered(quality_[std::size_t(q)]);
            const double after = clears(lowered, least) ? lowered : quad_quality(q);
            if (!clears(after, least)) {
                mesh_.vertices[std::size_t(v)] = old;
                return false;
            }
            after_.push_back(after);
        }
        for (int32_t i = first; i < end; ++i) quality_[std::size_t(quad_list_[std::size_t(i)])] = after_[std::size_t(i - first)];
        return true;
    }

    // The largest target size at v and its edge neighbours: a vertex's metric tensor's smaller
    // eigenvalue, inverted and rooted; no edge at v is shorter in metric length than its length
    // over this (the mean of two tensors has no smaller eigenvalue than both). Fixed, as the
    // tensors are, so measured once.
    void measure_largest_sizes() {
        if (uniform_size_ > 0) return;
        const std::size_t n = mesh_.vertices.size();
        std::pmr::vector<double> own(n, 0.0, largest_size_.get_allocator());
        for (std::size_t v = 0; v < n; ++v) {
            const auto& m = tensor_[v];
            const double smaller = 0.5 * (m[0] + m[2]) - std::hypot(0.5 * (m[0] - m[2]), m[1]);
            own[v] = smaller > 0 ? 1 / std::sqrt(smaller) : HUGE_VAL;
        }
        largest_size_.assign(n, 0);
        for (std::size_t v = 0; v < n; ++v) {
            double size = own[v];
            for (int32_t i = neighbour_start_[v]; i < neighbour_start_[v + 1]; ++i)
                size = std::max(size, own[std::size_t(neighbour_list_[std::size_t(i)])]);
            largest_size_[v] = size;
        }
    }

    double largest_size(int32_t v) const { return uniform_size_ > 0 ? uniform_size_ : largest_size_[std::size_t(v)]; }

    // What the sweeps left below the repair threshold, optimised a vertex at a time.
    // Returns whether it moved a vertex.
    bool repair() {
        build_arc_windows();
        measure_below(std::max(options_.repair_below, options_.polish_below));
        bool any = false;
        for (int32_t pass = 0; pass < 3; ++pass) {
            bool moved = false;
            for (int32_t v = 0; v < int32_t(mesh_.vertices.size()); ++v)
                if (movable(v) && cached_worst(v) < options_.repair_below && optimise_vertex(v, options_.repair_below, true)) {
                    refresh_round(v);
                    moved = true;
                }
            any = any || moved;
            if (!moved) break;
        }
        return any;
    }

    // The largest least quality of the quads round v, by a compass search of sixteen
    // directions. The quads beyond v do not change, so the mesh's least value never drops.
    // Returns the gain. The search is skipped when the corners and edges v cannot move already
    // hold the worst quad where it is (no place could beat it), and each place tried is
    // dropped at the first wing that shows it no better than the best so far (try_place).
    double maximise_worst(int32_t v) {
        if (!movable(v)) return 0;
        const auto better = [](double a, double b) { return a > b + 1e-12; };
        build_star(v, true);
        // Measured, not from quality_: a quad round v that a search nearby raised above
        // polish_below may hold only a bound there.
        const double start = star_worst(v, -HUGE_VAL);
        floor_ = star_floor();
        if (!better(floor_, start)) return 0;
        Compass compass;
        compass.directions = 16;
        compass.stop_fraction = 1e-4;
        compass.iterations = 80;
        bool moved = false;
        const Vec2 old = at(v);
        compass_search<double>(v, compass, start, [&](double so_far) { return try_place(v, so_far + 1e-12); }, better,
                               &moved);
        if (!moved || !keeps_areas(v, old, [&] { return better(star_worst(v, start), start); })) return 0;
        const double now = star_worst(v, -HUGE_VAL);
        commit_star();
        touch_round(v);
        return now - start;
    }

    // What the polish's search asks of a place: its least quality round v if above t, else any
    // value not above t. Most places fail a cheap test first.
    double try_place(int32_t v, double t) {
        if (t >= floor_) return t;
        if (t > 0 && !star_clears(v, t)) return t;
        return star_worst(v, t);
    }

    // Max-min passes: the movable vertices round quads below polish_below (after the first
    // pass, below later_below), worst first, each moved to raise the least quality round
    // it; until a pass gains nothing. The later passes carry the gain along chains of thin quads
    // to the worst ones; kept on every quad below polish_below, they raised a tenth of a mesh's
    // quads a little and pushed as many others below it, 50 passes at a time (the E387 in its
    // box at 0.015 chord: 12,000 vertices a pass, the mesh stage 30 times the field's). A vertex
    // whose last search left it where it was is searched again only once a vertex of its quads
    // has moved (stale_): the same neighbourhood gives the same search. The quads below
    // polish_below are found once (low_), then kept up by the searches' moves (commit_star), not
    // by a pass over the mesh each time. Returns whether it moved a vertex.
    bool polish(double later_below) {
        bool gained = false;
        stale_.assign(mesh_.vertices.size(), 1);
        low_.clear();
        for (int32_t q = 0; q < mesh_.quad_count(); ++q)
            if (quality_[std::size_t(q)] < options_.polish_below) low_.push_back(q);
        for (int32_t pass = 0; pass < options_.polish_passes; ++pass) {
            if (pass > 0) slide_windows_on();
            const double below = pass == 0 ? options_.polish_below : later_below;
            std::sort(low_.begin(), low_.end());
            low_.erase(std::unique(low_.begin(), low_.end()), low_.end());
            low_.erase(std::remove_if(low_.begin(), low_.end(),
                                      [&](int32_t q) { return !(quality_[std::size_t(q)] < below); }),
                       low_.end());
            work_.clear();
            for (int32_t q : low_)
                for (int32_t k = 0; k < 4; ++k) {
                    const int32_t v = mesh_.quads[std::size_t(4 * q + k)];
                    if (movable(v)) add_work(v);
                }
            for (int32_t v : work_) mark_[std::size_t(v)] = 0;
            if (work_.empty()) break;
            order_.clear();
            for (int32_t v : work_) order_.push_back({cached_worst(v), v});
            std::sort(order_.begin(), order_.end());
            double gain = 0;
            for (const auto& [worst, v] : order_) {
                if (!stale_[std::size_t(v)]) continue;
                const double g = maximise_worst(v);
                // A search that gained did move v: it may gain again from there.
                stale_[std::size_t(v)] = g > 0;
                gain = std::max(gain, g);
            }
            gained = gained || gain > 0;
            if (gain < 1e-6) break;
        }
        return gained;
    }

    // Area jumps the polish left (it sees no areas): the movable vertices of the quads on either
    // side of a jump above kAreaJump, each moved to lower the largest jump round it while its
    // worst quad stays at or above min(what it was, kAreaKeepQuality); a few passes, until
    // none is left or a pass moves nothing. The mesh is scanned once; after that only the
    // quads round what moved can have changed. Returns whether it moved a vertex.
    bool relieve_area_jumps() {
        bool relieved = false;
        // Two quads across an edge are both round its ends: so only round a vertex whose quads'
        // areas spread wider than kAreaJump can a jump be, and only their vertices are asked.
        const int32_t quads = mesh_.quad_count();
        areas_.resize(std::size_t(quads));
        for (int32_t q = 0; q < quads; ++q) areas_[std::size_t(q)] = relative_area(q);
        work_.clear();
        for (int32_t u = 0; u < int32_t(mesh_.vertices.size()); ++u) {
            double least = HUGE_VAL, most = 0;
            for (int32_t i = quad_start_[std::size_t(u)]; i < quad_start_[std::size_t(u) + 1]; ++i) {
                const double a = areas_[std::size_t(quad_list_[std::size_t(i)])];
                least = std::min(least, a);
                most = std::max(most, a);
            }
            if (!(least > 0 && most <= kAreaJump * least) && most > 0)
                for (int32_t i = quad_start_[std::size_t(u)]; i < quad_start_[std::size_t(u) + 1]; ++i)
                    for (int32_t k = 0; k < 4; ++k) {
                        const int32_t v = mesh_.quads[std::size_t(4 * quad_list_[std::size_t(i)] + k)];
                        if (movable(v) && !mark_[std::size_t(v)] && area_jump_round(v) > kAreaJump) add_work(v);
                    }
        }
        for (int32_t pass = 0; pass < kAreaPasses && !work_.empty(); ++pass) {
            next_work_.assign(work_.begin(), work_.end());
            for (int32_t v : next_work_) mark_[std::size_t(v)] = 0;
            work_.clear();
            for (int32_t v : next_work_) {
                if (!relieve_vertex(v, kAreaKeepQuality)) continue;
                relieved = true;
                // What it moved may have moved the jump to a neighbour.
                for (int32_t i = neighbour_start_[std::size_t(v)]; i < neighbour_start_[std::size_t(v) + 1]; ++i) {
                    const int32_t w = neighbour_list_[std::size_t(i)];
                    if (movable(w) && area_jump_round(w) > kAreaJump) add_work(w);
                }
                if (area_jump_round(v) > kAreaJump) add_work(v);
            }
        }
        for (int32_t v : work_) mark_[std::size_t(v)] = 0;
        work_.clear();
        return relieved;
    }

    // A compass search of v's place for the least area_jump_round, no quad round v lowered
    // below min(its quality, keep), none that was sound made flat.
    bool relieve_vertex(int32_t v, double keep) {
        build_star(v, false);
        const int32_t first = quad_start_[std::size_t(v)], last = quad_start_[std::size_t(v) + 1];
        floors_.clear();
        for (int32_t i = first; i < last; ++i) floors_.push_back(std::min(keep, quad_quality(quad_list_[std::size_t(i)])));
        const auto value = [&]() {
            for (int32_t i = first; i < last; ++i) {
                const double quality = quad_quality(quad_list_[std::size_t(i)]), floor = floors_[std::size_t(i - first)];
                if (quality < floor || (!(quality > 0) && floor > 0)) return -HUGE_VAL;
            }
            return -area_jump_round(v);
        };
        bool moved = false;
        compass_search<double>(
            v, Compass{}, -area_jump_round(v), [&](double) { return value(); }, [](double a, double b) { return a > b + 1e-9; },
            &moved);
        if (moved) refresh_round(v);
        return moved;
    }

    // The edge neighbours of the vertices whose better places the areas refused (refused_),
    // each moved to lower the largest jump round it (relieve_vertex, kRoomKeepQuality): a sliver
    // beside a full quad grows and its neighbour shrinks, so that the refused move fits in the
    // next round (the end quad of a slot that nearly meets a loop: its neighbours along the
    // strip must move with it). Returns whether it moved a vertex.
    bool make_room() {
        std::sort(refused_.begin(), refused_.end());
        refused_.erase(std::unique(refused_.begin(), refused_.end()), refused_.end());
        next_work_.assign(refused_.begin(), refused_.end());
        refused_.clear();
        bool moved = false;
        for (int32_t v : next_work_)
            for (int32_t i = neighbour_start_[std::size_t(v)]; i < neighbour_start_[std::size_t(v) + 1]; ++i) {
                const int32_t w = neighbour_list_[std::size_t(i)];
                if (movable(w) && relieve_vertex(w, kRoomKeepQuality)) moved = true;
            }
        return moved;
    }

    // The windows measured again from where the vertices are now; an on_arc vertex whose
    // window changed may gain from a search again.
    void slide_windows_on() {
        scratch_windows_.assign(windows_.begin(), windows_.end());
        build_arc_windows();
        for (std::size_t i = 0; i < windows_.size(); ++i)
            if (windows_[i].lo != scratch_windows_[i].lo || windows_[i].hi != scratch_windows_[i].hi)
                stale_[std::size_t(window_vertex_[i])] = 1;
    }

    QuadMesh& mesh_;
    const Layout& layout_;
    const std::array<Vec2, 16> eight_ = directions_round(8), sixteen_ = directions_round(16);
    // 1.0 / k, for the means of up to kInverses - 1 neighbours: the sweeps' one division.
    static constexpr int32_t kInverses = 16;
    const std::array<double, kInverses> inverses_ = [] {
        std::array<double, kInverses> inverse{};
        for (int32_t k = 1; k < kInverses; ++k) inverse[std::size_t(k)] = 1.0 / k;
        return inverse;
    }();
    const Cosines cosines_;
    SmoothOptions options_;
    std::pmr::vector<int32_t> quad_start_, quad_list_;          // vertex -> quads round it
    std::pmr::vector<int8_t> corner_list_;                      // ... and its corner in each (-1: it is twice in the quad)
    std::pmr::vector<int32_t> neighbour_start_, neighbour_list_;  // vertex -> edge neighbours
    std::pmr::vector<double> along_;                            // per Layout point: arc length from its arc's start
    std::pmr::vector<double> parameter_;                        // arc_parameter: per vertex, its arc length along its arc
    std::pmr::vector<Vec2> parameter_place_;                    // ... and where it stood when that was measured
    // An on_arc vertex's window: the arc lengths it may slide between, and the piece of its arc
    // where lo falls. Kept for the on_arc vertices only (window_of_: its index, or -1), a small
    // share of them, as touching fresh memory is no cheaper than the work done in it.
    struct Window {
        double lo = 0, hi = 0;
        int32_t first = 0;
    };
    std::pmr::vector<int32_t> window_of_;
    std::pmr::vector<Window> windows_;
    std::pmr::vector<int32_t> window_vertex_;                   // per window: its vertex
    // Per on_arc vertex (origin_of_: its index, or -1): where the arc's points first put it (its
    // arc length), and how far it was then from the entries before and after it on the arc.
    struct Origin {
        double at = 0, gap_before = 0, gap_after = 0;
    };
    std::pmr::vector<int32_t> origin_of_;
    std::pmr::vector<Origin> origin_;
    std::pmr::vector<Window> scratch_windows_;                  // slide_windows_on: the windows before
    std::pmr::vector<double> areas_;                            // relieve_area_jumps: relative_area per quad
    std::pmr::vector<double> floors_;                           // relieve_vertex: each quad's least quality
    std::pmr::vector<int32_t> refused_;                         // keeps_areas: the vertices it sent back
    std::pmr::vector<int32_t> box_start_;                       // per arc: its first run box in boxes_ (-1: none yet)
    std::pmr::vector<std::array<double, 4>> boxes_;             // run_boxes
    std::pmr::vector<std::array<double, 3>> tensor_;            // per vertex: its metric tensor (none when uniform)
    double uniform_size_ = 0;                                   // > 0: the metric is uniform at this size
    std::pmr::vector<double> largest_size_;                     // per vertex: largest_size (none when uniform)
    std::pmr::vector<double> quality_;                          // per quad: quad_quality, or a bound of it (see above)
    std::pmr::vector<double> after_;                            // guarded_move: the values for the quads round v
    std::pmr::vector<Spoke> spokes_;                            // the star round one vertex
    std::pmr::vector<Wing> wings_;
    int32_t place_ = 0;                                         // star_clears' count of places tried on the star
    double floor_ = 1;                                          // star_floor() of the star built
    std::pmr::vector<int32_t> work_, next_work_;                // the vertices a pass works on (marked in mark_)
    std::pmr::vector<int32_t> inverted_;                        // untangle: the inverted quads, in mesh order
    std::pmr::vector<int32_t> low_;                             // polish: the quads below polish_below (and some that were)
    std::pmr::vector<uint8_t> mark_;
    std::pmr::vector<uint8_t> stale_;                           // polish: the vertex's quads changed since its last search
    std::pmr::vector<int32_t> was_inverted_;                    // the quads inverted at first
    std::pmr::vector<std::pair<double, int32_t>> order_;
};

}  // namespace

SmoothResult untangle_and_smooth(QuadMesh& mesh, const Layout& layout, const Metric& metric, const SmoothOptions& options,
                                 std::pmr::memory_resource* memory) {
    Smoother smoother(mesh, layout, metric, options, memory);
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
