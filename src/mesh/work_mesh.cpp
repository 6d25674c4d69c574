// Primitives of the working mesh: Bowyer–Watson cavities (Bowyer 1981, Watson 1981), edge flips, walks (paper §4.5).
#include "mesh/work_mesh.hpp"

#include "core/failure.hpp"
#include "core/predicates.hpp"

namespace crossblock {
namespace tri {

WorkMesh::WorkMesh(std::pmr::memory_resource* m)
    : memory(m), xy(m), flags(m), vseg(m), input_owner(m), tv(m), tn(m), tag(m), mark(m), vtri(m), segments(m),
      cavity(m), boundary(m), stack(m), created(m), encroached(m) {}

void WorkMesh::reserve(std::size_t vertices, std::size_t triangles) {
    xy.reserve(vertices);
    flags.reserve(vertices);
    vseg.reserve(vertices);
    tv.reserve(3 * triangles);
    tn.reserve(3 * triangles);
    tag.reserve(3 * triangles);
    mark.reserve(triangles);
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
    int32_t t = slots();
    std::size_t n = tv.size() + 3;
    tv.resize(n, -1);
    tn.resize(n, -1);
    tag.resize(n, -1);
    mark.push_back(0);
    return t;
}

void WorkMesh::free_triangle(int32_t t) {
    --live;
    std::size_t k = 3 * std::size_t(t);
    tv[k] = -1;
    tn[k] = free_head;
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
    stamp += 2;
    const int32_t in = stamp, out = stamp + 1;
    const int32_t split_twin = split_edge >= 0 ? tn[std::size_t(split_edge)] : -2;

    mark[std::size_t(start)] = in;
    cavity.push_back(start);
    // A frame is (triangle, next edge | edges left << 2). Visiting the edges of each triangle in
    // counter-clockwise order and descending at once makes a tour of the cavity's dual tree,
    // which meets the boundary edges in counter-clockwise order round the cavity.
    stack.push_back(start);
    stack.push_back(0 | (3 << 2));
    while (!stack.empty()) {
        std::size_t top = stack.size() - 1;
        int32_t state = stack[top];
        int32_t left = state >> 2;
        if (left == 0) {
            stack.resize(top - 1);
            continue;
        }
        int32_t t = stack[top - 1];
        int32_t i = state & 3;
        stack[top] = next3(i) | ((left - 1) << 2);
        int32_t h = 3 * t + i;
        int32_t g = tn[std::size_t(h)];
        bool enter = false;
        if (h == split_edge && g < 0) {
            // A boundary segment being split: the fan round p stays open there.
            std::size_t k = 3 * std::size_t(t);
            boundary.push_back({tv[k + std::size_t(next3(i))], tv[k + std::size_t(prev3(i))], -1, -2});
            open_at = int32_t(boundary.size()) - 1;
            continue;
        }
        if (g >= 0) {
            int32_t n = g / 3;
            int32_t mn = mark[std::size_t(n)];
            if (mn == in) return CavityStatus::failed;  // the cavity would not be a disc
            if (h == split_edge || h == split_twin) {
                enter = true;
            } else if (tag[std::size_t(h)] < 0 && mn != out) {
                std::size_t k = 3 * std::size_t(n);
                if (incircle(xy[std::size_t(tv[k])], xy[std::size_t(tv[k + 1])],
                             xy[std::size_t(tv[k + 2])], p) > 0)
                    enter = true;
                else
                    mark[std::size_t(n)] = out;
            }
            if (enter) {
                mark[std::size_t(n)] = in;
                cavity.push_back(n);
                stack.push_back(n);
                stack.push_back(next3(g - 3 * n) | (2 << 2));
                continue;
            }
        }
        std::size_t k = 3 * std::size_t(t);
        int32_t a = tv[k + std::size_t(next3(i))], b = tv[k + std::size_t(prev3(i))];
        int32_t edge_tag = tag[std::size_t(h)];
        boundary.push_back({a, b, g, edge_tag});
        Vec2 pa = xy[std::size_t(a)], pb = xy[std::size_t(b)];
        bool sees = orient2d(pa, pb, p) > 0;
        if (edge_tag >= 0 && check_encroach) {
            if (!sees || encroaches(pa, pb, p)) encroached.push_back(h);
        } else if (!sees) {
            return CavityStatus::failed;
        }
    }
    std::size_t nb = boundary.size();
    if (nb != cavity.size() + 2) return CavityStatus::failed;
    for (std::size_t j = 0; j + 1 < nb; ++j)
        if (boundary[j].b != boundary[j + 1].a) return CavityStatus::failed;
    if (boundary[nb - 1].b != boundary[0].a) return CavityStatus::failed;
    return encroached.empty() ? CavityStatus::ok : CavityStatus::encroaches;
}

void WorkMesh::fill_cavity(int32_t v, int32_t split_u, int32_t split_v, int32_t split_tag) {
    const std::size_t k = boundary.size(), m = cavity.size();
    // Closed fan: a triangle per boundary edge. Open fan (a boundary segment split): none over
    // the segment itself, and the fan starts just after it.
    const bool open = open_at >= 0;
    const std::size_t first = open ? std::size_t(open_at) + 1 : 0;
    const std::size_t count = open ? k - 1 : k;
    created.resize(count);
    for (std::size_t j = 0; j < count; ++j) created[j] = j < m ? cavity[j] : new_triangle();
    for (std::size_t j = 0; j < count; ++j) {
        const int32_t t = created[j];
        std::size_t at = first + j;
        if (at >= k) at -= k;
        const CavityEdge& e = boundary[at];
        const std::size_t q = 3 * std::size_t(t);
        tv[q] = e.a;
        tv[q + 1] = e.b;
        tv[q + 2] = v;
        // Edge 2 is the old boundary edge, edge 0 (b, v) meets edge 1 (v, a) of the next one.
        tn[q + 2] = e.outer;
        if (e.outer >= 0) tn[std::size_t(e.outer)] = int32_t(q) + 2;
        tag[q + 2] = e.tag;
        if (j + 1 < count || !open) {
            const int32_t next = created[j + 1 == count ? 0 : j + 1];
            tn[q] = 3 * next + 1;
            tn[3 * std::size_t(next) + 1] = int32_t(q);
            int32_t spoke = (split_tag >= 0 && (e.b == split_u || e.b == split_v)) ? split_tag : -1;
            tag[q] = spoke;
            tag[3 * std::size_t(next) + 1] = spoke;
        } else {
            tn[q] = -1;
            tag[q] = split_tag;
        }
        if (j == 0 && open) {
            tn[q + 1] = -1;
            tag[q + 1] = split_tag;
        }
    }
    if (track_vtri) {
        for (std::size_t j = 0; j < count; ++j) vtri[std::size_t(tv[3 * std::size_t(created[j])])] = created[j];
        vtri[std::size_t(v)] = created[0];
        if (open) vtri[std::size_t(tv[3 * std::size_t(created[count - 1]) + 1])] = created[count - 1];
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
        int32_t first = int32_t(walk_seed_ % 3u);
        std::size_t q = 3 * std::size_t(t);
        bool moved = false;
        for (int32_t s = 0; s < 3; ++s) {
            int32_t i = first + s;
            if (i >= 3) i -= 3;
            int32_t h = int32_t(q) + i;
            if (h == from) continue;
            Vec2 a = xy[std::size_t(tv[q + std::size_t(next3(i))])];
            Vec2 b = xy[std::size_t(tv[q + std::size_t(prev3(i))])];
            if (orient2d(a, b, p) < 0) {
                int32_t g = tn[std::size_t(h)];
                if (g < 0) return -1;  // outside the triangulated region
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
    int32_t t = t0;
    for (;;) {
        std::size_t q = 3 * std::size_t(t);
        int32_t k = tv[q] == u ? 0 : tv[q + 1] == u ? 1 : 2;
        if (tv[q + std::size_t(next3(k))] == v) return int32_t(q) + prev3(k);
        int32_t g = tn[q + std::size_t(next3(k))];
        if (g < 0) break;
        t = g / 3;
        if (t == t0) return -1;
    }
    t = t0;
    for (;;) {
        std::size_t q = 3 * std::size_t(t);
        int32_t k = tv[q] == u ? 0 : tv[q + 1] == u ? 1 : 2;
        if (tv[q + std::size_t(next3(k))] == v) return int32_t(q) + prev3(k);
        int32_t g = tn[q + std::size_t(prev3(k))];
        if (g < 0) return -1;
        t = g / 3;
        if (t == t0) return -1;
    }
}

void WorkMesh::flip(int32_t h) {
    const int32_t t = h / 3, i = h - 3 * (h / 3);
    const int32_t g = tn[std::size_t(h)];
    const int32_t s = g / 3, j = g - 3 * s;
    const std::size_t qt = 3 * std::size_t(t), qs = 3 * std::size_t(s);
    const int32_t a = tv[qt + std::size_t(i)], b = tv[qt + std::size_t(next3(i))];
    const int32_t c = tv[qt + std::size_t(prev3(i))], d = tv[qs + std::size_t(j)];
    const int32_t n_ca = tn[qt + std::size_t(next3(i))], g_ca = tag[qt + std::size_t(next3(i))];
    const int32_t n_ab = tn[qt + std::size_t(prev3(i))], g_ab = tag[qt + std::size_t(prev3(i))];
    const int32_t n_bd = tn[qs + std::size_t(next3(j))], g_bd = tag[qs + std::size_t(next3(j))];
    const int32_t n_dc = tn[qs + std::size_t(prev3(j))], g_dc = tag[qs + std::size_t(prev3(j))];
    // t = (a, b, d): edge 0 (b, d), edge 1 (d, a) the new diagonal, edge 2 (a, b).
    tv[qt] = a;
    tv[qt + 1] = b;
    tv[qt + 2] = d;
    tn[qt] = n_bd;
    tag[qt] = g_bd;
    tn[qt + 1] = int32_t(qs) + 1;
    tag[qt + 1] = -1;
    tn[qt + 2] = n_ab;
    tag[qt + 2] = g_ab;
    // s = (d, c, a): edge 0 (c, a), edge 1 (a, d) the new diagonal, edge 2 (d, c).
    tv[qs] = d;
    tv[qs + 1] = c;
    tv[qs + 2] = a;
    tn[qs] = n_ca;
    tag[qs] = g_ca;
    tn[qs + 1] = int32_t(qt) + 1;
    tag[qs + 1] = -1;
    tn[qs + 2] = n_dc;
    tag[qs + 2] = g_dc;
    if (n_bd >= 0) tn[std::size_t(n_bd)] = int32_t(qt);
    if (n_ab >= 0) tn[std::size_t(n_ab)] = int32_t(qt) + 2;
    if (n_ca >= 0) tn[std::size_t(n_ca)] = int32_t(qs);
    if (n_dc >= 0) tn[std::size_t(n_dc)] = int32_t(qs) + 2;
    if (track_vtri) {
        vtri[std::size_t(a)] = t;
        vtri[std::size_t(b)] = t;
        vtri[std::size_t(d)] = t;
        vtri[std::size_t(c)] = s;
    }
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
