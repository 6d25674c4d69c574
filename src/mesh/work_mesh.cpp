// Primitives of the working mesh: Bowyer–Watson cavities (Bowyer 1981, Watson 1981), edge flips, walks (paper §4.5).
#include "mesh/work_mesh.hpp"

#include <algorithm>

#include "core/failure.hpp"
#include "core/predicates.hpp"

namespace crossblock {
namespace tri {

WorkMesh::WorkMesh(std::pmr::memory_resource* m)
    : memory(m), xy(m), flags(m), vseg(m), input_owner(m), tv(m), tn(m), mark(m), vtri(m), segments(m),
      cavity(m), boundary(m), stack(m), created(m), encroached(m), segment_index_(m) {}

void WorkMesh::reserve(std::size_t vertices, std::size_t triangles) {
    xy.reserve(vertices);
    flags.reserve(vertices);
    vseg.reserve(vertices);
    if (triangles > std::size_t(kMaxSlots)) triangles = std::size_t(kMaxSlots);
    if (triangles > mark.size()) grow_triangles(triangles);
}

void WorkMesh::grow_triangles(std::size_t slots_wanted) {
    tv.resize(3 * slots_wanted, -1);
    tn.resize(3 * slots_wanted, -2);
    mark.resize(slots_wanted, 0);
}

int32_t WorkMesh::add_vertex(Vec2 p, uint8_t f, int32_t seg) {
    int32_t v = int32_t(xy.size());
    xy.push_back(p);
    flags.push_back(f);
    vseg.push_back(seg);
    if (track_vtri) vtri.push_back(-1);
    return v;
}

int32_t WorkMesh::new_triangle() {
    ++live;
    if (free_head >= 0) {
        int32_t t = free_head;
        free_head = tn[3 * std::size_t(t)];
        return t;
    }
    if (std::size_t(slot_count) == mark.size()) {
        if (int64_t(slot_count) >= kMaxSlots)
            throw Failure(Status::limit, {}, "triangulate: more triangles than the mesh can index");
        // Half as much again: on the arena a block outgrown is not given back.
        std::size_t n = mark.size() < 64 ? 128 : mark.size() + mark.size() / 2;
        grow_triangles(std::min(n, std::size_t(kMaxSlots)));
    }
    int32_t t = slot_count++;
    mark[std::size_t(t)] = 0;
    return t;
}

void WorkMesh::free_triangle(int32_t t) {
    --live;
    tv[3 * std::size_t(t)] = -1;
    tn[3 * std::size_t(t)] = free_head;
    free_head = t;
}

namespace {

// p strictly inside the diametral circle of ab: the angle apb is obtuse. A constructed point
// that is a hair off either way only moves where a segment gets split, never the topology.
inline bool encroaches(Vec2 a, Vec2 b, Vec2 p) { return dot(a - p, b - p) < 0; }

}  // namespace

CavityStatus WorkMesh::grow_cavity(Vec2 p, int32_t start, int32_t split_edge, bool check_encroach) {
    cavity.clear();
    boundary.clear();
    stack.clear();
    encroached.clear();
    open_at = -1;
    if (stamp > (1 << 30)) {  // long before it could overflow: start the stamps afresh
        std::fill(mark.begin(), mark.begin() + slot_count, 0);
        stamp = 0;
    }
    stamp += 2;
    const int32_t in = stamp, out = stamp + 1;
    const int32_t split_twin = split_edge >= 0 ? twin(split_edge) : -2;
    const int32_t* const vs = tv.data();
    const int32_t* const ns = tn.data();
    int32_t* const marks = mark.data();
    const Vec2* const pts = xy.data();

    marks[start] = in;
    cavity.push_back(start);
    // A frame is (triangle, next edge | edges left << 2). Visiting the edges of each triangle in
    // counter-clockwise order and descending at once makes a tour of the cavity's dual tree,
    // which meets the boundary edges in counter-clockwise order round the cavity.
    stack.push_back(start);
    stack.push_back(0 | (3 << 2));
    while (!stack.empty()) {
        const std::size_t top = stack.size() - 1;
        const int32_t state = stack[top];
        const int32_t left = state >> 2;
        if (left == 0) {
            stack.resize(top - 1);
            continue;
        }
        const int32_t t = stack[top - 1];
        const int32_t i = state & 3;
        stack[top] = next3(i) | ((left - 1) << 2);
        const int32_t h = 3 * t + i;
        const int32_t code = ns[h];
        const int32_t g = code >> 1;
        const bool fixed = code & 1;
        if (g >= 0) {
            const int32_t n = g / 3;
            const int32_t mn = marks[n];
            if (mn == in) return CavityStatus::failed;  // the cavity would not be a disc
            bool enter = false;
            if (h == split_edge || h == split_twin) {
                enter = true;
            } else if (!fixed && mn != out) {
                const int32_t* w = vs + 3 * n;
                if (incircle(pts[w[0]], pts[w[1]], pts[w[2]], p) > 0)
                    enter = true;
                else
                    marks[n] = out;
            }
            if (enter) {
                marks[n] = in;
                cavity.push_back(n);
                stack.push_back(n);
                stack.push_back(next3(g - 3 * n) | (2 << 2));
                continue;
            }
        }
        const int32_t a = vs[3 * t + next3(i)], b = vs[3 * t + prev3(i)];
        if (h == split_edge) {
            // A boundary segment being split: the fan round p stays open there.
            boundary.push_back({a, b, -1, 1});
            open_at = int32_t(boundary.size()) - 1;
            continue;
        }
        boundary.push_back({a, b, g, fixed ? 1 : 0});
        const Vec2 pa = pts[a], pb = pts[b];
        const bool sees = orient2d(pa, pb, p) > 0;
        if (fixed && check_encroach) {
            if (!sees || encroaches(pa, pb, p)) encroached.push_back(h);
        } else if (!sees) {
            return CavityStatus::failed;
        }
    }
    const std::size_t nb = boundary.size();
    if (nb != cavity.size() + 2) return CavityStatus::failed;
    for (std::size_t j = 0; j + 1 < nb; ++j)
        if (boundary[j].b != boundary[j + 1].a) return CavityStatus::failed;
    if (boundary[nb - 1].b != boundary[0].a) return CavityStatus::failed;
    return encroached.empty() ? CavityStatus::ok : CavityStatus::encroaches;
}

void WorkMesh::fill_cavity(int32_t v, int32_t split_u, int32_t split_v) {
    const std::size_t k = boundary.size(), m = cavity.size();
    // Closed fan: a triangle per boundary edge. Open fan (a boundary segment split): none over
    // the segment itself, and the fan starts just after it.
    const bool open = open_at >= 0;
    const std::size_t first = open ? std::size_t(open_at) + 1 : 0;
    const std::size_t count = open ? k - 1 : k;
    created.resize(count);
    for (std::size_t j = 0; j < count; ++j) created[j] = j < m ? cavity[j] : new_triangle();
    int32_t* const vs = tv.data();
    int32_t* const ns = tn.data();
    for (std::size_t j = 0; j < count; ++j) {
        const int32_t t = created[j];
        std::size_t at = first + j;
        if (at >= k) at -= k;
        const CavityEdge& e = boundary[at];
        const int32_t q = 3 * t;
        vs[q] = e.a;
        vs[q + 1] = e.b;
        vs[q + 2] = v;
        // Edge 2 is the old boundary edge, edge 0 (b, v) meets edge 1 (v, a) of the next one.
        ns[q + 2] = encode_edge(e.outer, e.constrained);
        if (e.outer >= 0) ns[e.outer] = encode_edge(q + 2, e.constrained);
        if (j + 1 < count || !open) {
            const int32_t next = created[j + 1 == count ? 0 : j + 1];
            const bool spoke = split_u >= 0 && (e.b == split_u || e.b == split_v);
            ns[q] = encode_edge(3 * next + 1, spoke);
            ns[3 * next + 1] = encode_edge(q, spoke);
        } else {
            ns[q] = encode_edge(-1, true);
        }
        if (j == 0 && open) ns[q + 1] = encode_edge(-1, true);
    }
    if (track_vtri) {
        for (std::size_t j = 0; j < count; ++j) vtri[std::size_t(vs[3 * created[j]])] = created[j];
        vtri[std::size_t(v)] = created[0];
        if (open) vtri[std::size_t(vs[3 * created[count - 1] + 1])] = created[count - 1];
    }
}

int32_t WorkMesh::locate(Vec2 p, int32_t t) {
    int32_t from = -1;
    // A walk that always tries the edges in the same order can circle forever in a
    // non-Delaunay triangulation; varying the first edge (deterministically) cannot.
    std::size_t guard = 0, limit = 8 * std::size_t(slots()) + 64;
    for (;;) {
        if (++guard > limit) throw Failure(Status::internal, {}, "triangulate: point location did not end");
        walk_seed_ ^= walk_seed_ << 13;
        walk_seed_ ^= walk_seed_ >> 17;
        walk_seed_ ^= walk_seed_ << 5;
        const int32_t first = int32_t(walk_seed_ % 3u);
        const std::size_t q = 3 * std::size_t(t);
        bool moved = false;
        for (int32_t s = 0; s < 3; ++s) {
            int32_t i = first + s;
            if (i >= 3) i -= 3;
            const int32_t h = int32_t(q) + i;
            if (h == from) continue;
            if (orient2d(at(tv[q + std::size_t(next3(i))]), at(tv[q + std::size_t(prev3(i))]), p) < 0) {
                const int32_t g = tn[std::size_t(h)] >> 1;
                if (g < 0) return -1;
                from = g;
                t = g / 3;
                moved = true;
                break;
            }
        }
        if (!moved) return t;
    }
}

void WorkMesh::rebuild_vtri() {
    vtri.assign(xy.size(), -1);
    for (int32_t t = 0; t < slots(); ++t) {
        if (!alive(t)) continue;
        for (int32_t i = 0; i < 3; ++i) vtri[std::size_t(vertex(t, i))] = t;
    }
}

int32_t WorkMesh::find_edge(int32_t u, int32_t v) const {
    const int32_t t0 = vtri[std::size_t(u)];
    if (t0 < 0) return -1;
    // Counter-clockwise round u first; if the fan is open (a boundary), clockwise from t0.
    for (int32_t direction = 0; direction < 2; ++direction) {
        int32_t t = t0;
        for (;;) {
            const std::size_t q = 3 * std::size_t(t);
            const int32_t k = tv[q] == u ? 0 : tv[q + 1] == u ? 1 : 2;
            if (tv[q + std::size_t(next3(k))] == v) return int32_t(q) + prev3(k);
            // Counter-clockwise: across the edge (v[k+2], u); clockwise: across (u, v[k+1]).
            const int32_t g = tn[q + std::size_t(direction == 0 ? next3(k) : prev3(k))] >> 1;
            if (g < 0) break;
            t = g / 3;
            if (t == t0) return -1;
        }
    }
    return -1;
}

void WorkMesh::flip(int32_t h) {
    const int32_t t = h / 3, i = h - 3 * t;
    const int32_t g = twin(h);
    const int32_t s = g / 3, j = g - 3 * s;
    const std::size_t qt = 3 * std::size_t(t), qs = 3 * std::size_t(s);
    const int32_t a = tv[qt + std::size_t(i)], b = tv[qt + std::size_t(next3(i))];
    const int32_t c = tv[qt + std::size_t(prev3(i))], d = tv[qs + std::size_t(j)];
    const int32_t n_ca = tn[qt + std::size_t(next3(i))], n_ab = tn[qt + std::size_t(prev3(i))];
    const int32_t n_bd = tn[qs + std::size_t(next3(j))], n_dc = tn[qs + std::size_t(prev3(j))];
    // t = (a, b, d): edge 0 (b, d), edge 1 (d, a) the new diagonal, edge 2 (a, b).
    tv[qt] = a;
    tv[qt + 1] = b;
    tv[qt + 2] = d;
    tn[qt] = n_bd;
    tn[qt + 1] = encode_edge(int32_t(qs) + 1, false);
    tn[qt + 2] = n_ab;
    // s = (d, c, a): edge 0 (c, a), edge 1 (a, d) the new diagonal, edge 2 (d, c).
    tv[qs] = d;
    tv[qs + 1] = c;
    tv[qs + 2] = a;
    tn[qs] = n_ca;
    tn[qs + 1] = encode_edge(int32_t(qt) + 1, false);
    tn[qs + 2] = n_dc;
    auto relink = [&](int32_t code, int32_t handle) {
        int32_t other = code >> 1;
        if (other >= 0) tn[std::size_t(other)] = encode_edge(handle, code & 1);
    };
    relink(n_bd, int32_t(qt));
    relink(n_ab, int32_t(qt) + 2);
    relink(n_ca, int32_t(qs));
    relink(n_dc, int32_t(qs) + 2);
    if (track_vtri) {
        vtri[std::size_t(a)] = t;
        vtri[std::size_t(b)] = t;
        vtri[std::size_t(d)] = t;
        vtri[std::size_t(c)] = s;
    }
}

void WorkMesh::index_segments() {
    segment_index_.clear();
    for (std::size_t s = 0; s < segments.size(); ++s) {
        uint32_t a = uint32_t(segments[s].a), b = uint32_t(segments[s].b);
        if (a > b) std::swap(a, b);
        segment_index_.push_back({(uint64_t(a) << 32) | b, int32_t(s)});
    }
    std::sort(segment_index_.begin(), segment_index_.end(),
              [](const SegmentKey& x, const SegmentKey& y) { return x.key < y.key; });
}

int32_t WorkMesh::segment_of(int32_t u, int32_t v) const {
    // A vertex refinement put on a segment knows it; an edge between two input vertices is a
    // whole segment, found by its ends.
    if (!(flags[std::size_t(u)] & kVertexInput)) return vseg[std::size_t(u)];
    if (!(flags[std::size_t(v)] & kVertexInput)) return vseg[std::size_t(v)];
    uint32_t a = uint32_t(u), b = uint32_t(v);
    if (a > b) std::swap(a, b);
    const uint64_t key = (uint64_t(a) << 32) | b;
    auto it = std::lower_bound(segment_index_.begin(), segment_index_.end(), key,
                               [](const SegmentKey& x, uint64_t k) { return x.key < k; });
    if (it == segment_index_.end() || it->key != key)
        throw Failure(Status::internal, {}, "triangulate: a constrained edge on no segment (an internal error)");
    return it->segment;
}

void Progress::report(double fraction) {
    if (!fn_) return;
    if (fraction < last_) fraction = last_;
    if (fraction > 1) fraction = 1;
    last_ = fraction;
    if (!fn_(user_, fraction))
        throw Failure(Status::cancelled, {}, "triangulate: cancelled by the progress callback");
}

}  // namespace tri
}  // namespace crossblock
