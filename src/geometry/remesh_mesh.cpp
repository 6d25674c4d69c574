// The remesher's half-edge operations (geometry/remesh_mesh.hpp). Each writes the faces it
// changes in full from saved values, then relinks the twins outside and resets out[] of every
// vertex whose half-edges moved, so that no vertex points into a changed or dead slot.
#include "geometry/remesh_mesh.hpp"

#include "core/failure.hpp"

namespace crossblock {

int32_t EditMesh::ring_start(int32_t v) const {
    const int32_t first = out[std::size_t(v)];
    if (!boundary[std::size_t(v)]) return first;  // a closed ring starts anywhere
    int32_t h = first;
    // Clockwise until the loop edge, or all the way round.
    for (int32_t steps = 0;; ++steps) {
        const int32_t t = twin[std::size_t(h)];
        if (t < 0) return h;
        h = next(t);
        if (h == first) return h;
        if (steps > int32_t(from.size())) fail(Status::internal, {}, "remesh: the ring of vertex %d does not close", int(v));
    }
}

int32_t EditMesh::find_halfedge(int32_t a, int32_t b) const {
    int32_t found = -1;
    for_each_out(
        a,
        [&](int32_t h) {
            if (to(h) != b) return true;
            found = h;
            return false;
        },
        [](int32_t) {});
    return found;
}

void EditMesh::load(const Surface& s, std::size_t face_capacity, std::size_t vertex_capacity) {
    const int32_t nt = s.triangle_count();
    const int32_t nv = s.vertex_count();
    for (Vector<int32_t>* v : {&from, &twin, &tag}) v->reserve(3 * face_capacity);
    face_alive.reserve(face_capacity);
    pos.reserve(vertex_capacity);
    for (Vector<int32_t>* v : {&out, &valence, &curve, &hint, &origin}) v->reserve(vertex_capacity);
    kind.reserve(vertex_capacity);
    boundary.reserve(vertex_capacity);
    vertex_alive.reserve(vertex_capacity);

    from.assign(s.triangles.begin(), s.triangles.end());
    twin.assign(std::size_t(3 * nt), -1);
    tag.assign(std::size_t(3 * nt), -1);
    face_alive.assign(std::size_t(nt), 1);
    for (int32_t t = 0; t < nt; ++t)
        for (int32_t i = 0; i < 3; ++i) {
            // Half-edge i of t is the Surface's edge opposite corner i + 2.
            const std::size_t slot = std::size_t(3 * t + (i + 2) % 3);
            tag[std::size_t(3 * t + i)] = s.edge_tags[slot];
            const int32_t u = s.neighbours[slot];
            if (u < 0) continue;
            const int32_t a = from[std::size_t(3 * t + i)], b = from[std::size_t(3 * t + (i + 1) % 3)];
            for (int32_t j = 0; j < 3; ++j)
                if (from[std::size_t(3 * u + j)] == b && from[std::size_t(3 * u + (j + 1) % 3)] == a)
                    twin[std::size_t(3 * t + i)] = 3 * u + j;
        }
    pos.assign(s.points.begin(), s.points.end());
    out.assign(std::size_t(nv), -1);
    valence.assign(std::size_t(nv), 0);
    kind.assign(std::size_t(nv), VertexKind::free);
    boundary.assign(std::size_t(nv), 0);
    curve.assign(std::size_t(nv), -1);
    hint.assign(std::size_t(nv), -1);
    origin.resize(std::size_t(nv));
    vertex_alive.assign(std::size_t(nv), 1);
    for (int32_t v = 0; v < nv; ++v) origin[std::size_t(v)] = v;
    for (int32_t h = 0; h < 3 * nt; ++h) {
        const int32_t v = from[std::size_t(h)];
        out[std::size_t(v)] = h;
        ++valence[std::size_t(v)];
        if (twin[std::size_t(h)] < 0) {
            ++valence[std::size_t(to(h))];
            boundary[std::size_t(v)] = boundary[std::size_t(to(h))] = 1;
        }
    }
}

int32_t EditMesh::add_vertex(const Vec3& p, VertexKind k, int32_t curve_id, bool on_loop, int32_t hint_id) {
    pos.push_back(p);
    out.push_back(-1);
    valence.push_back(0);
    kind.push_back(k);
    boundary.push_back(on_loop ? 1 : 0);
    curve.push_back(curve_id);
    hint.push_back(hint_id);
    origin.push_back(-1);
    vertex_alive.push_back(1);
    return int32_t(pos.size()) - 1;
}

int32_t EditMesh::add_face(int32_t a, int32_t b, int32_t c) {
    const int32_t f = int32_t(face_alive.size());
    face_alive.push_back(1);
    for (int32_t v : {a, b, c}) {
        from.push_back(v);
        twin.push_back(-1);
        tag.push_back(-1);
    }
    return f;
}

void EditMesh::split(int32_t h, int32_t m) {
    const int32_t h1 = next(h), h2 = prev(h);
    const int32_t a = from[std::size_t(h)], b = from[std::size_t(h1)], c = from[std::size_t(h2)];
    const int32_t g = twin[std::size_t(h)];
    const int32_t edge_tag = tag[std::size_t(h)];
    const int32_t bc_twin = twin[std::size_t(h1)], bc_tag = tag[std::size_t(h1)];
    // (a, b, c) becomes (a, m, c) in place and (m, b, c) new.
    const int32_t f1 = add_face(m, b, c);
    from[std::size_t(h1)] = m;
    tag[std::size_t(h1)] = -1;
    link(h1, 3 * f1 + 2);
    tag[std::size_t(3 * f1)] = edge_tag;
    tag[std::size_t(3 * f1 + 1)] = bc_tag;
    link(3 * f1 + 1, bc_twin);
    out[std::size_t(a)] = h;
    out[std::size_t(b)] = 3 * f1 + 1;
    out[std::size_t(c)] = h2;
    out[std::size_t(m)] = h1;
    ++valence[std::size_t(c)];
    if (g < 0) {
        twin[std::size_t(h)] = -1;
        valence[std::size_t(m)] = 3;
        return;
    }
    // Across, (b, a, d) becomes (b, m, d) in place and (m, a, d) new.
    const int32_t g1 = next(g), g2 = prev(g);
    const int32_t d = from[std::size_t(g2)];
    const int32_t ad_twin = twin[std::size_t(g1)], ad_tag = tag[std::size_t(g1)];
    const int32_t f2 = add_face(m, a, d);
    from[std::size_t(g1)] = m;
    tag[std::size_t(g1)] = -1;
    link(g1, 3 * f2 + 2);
    tag[std::size_t(3 * f2)] = edge_tag;
    tag[std::size_t(3 * f2 + 1)] = ad_tag;
    link(3 * f2 + 1, ad_twin);
    link(h, 3 * f2);
    link(3 * f1, g);
    out[std::size_t(d)] = g2;
    ++valence[std::size_t(d)];
    valence[std::size_t(m)] = 4;
}

void EditMesh::collapse(int32_t h, bool remove_to) {
    const int32_t a = from[std::size_t(h)], b = to(h);
    const int32_t removed = remove_to ? b : a, kept = remove_to ? a : b;
    const int32_t h1 = next(h), h2 = prev(h);
    const int32_t c = from[std::size_t(h2)];
    const int32_t g = twin[std::size_t(h)];
    const int32_t x = twin[std::size_t(h1)], y = twin[std::size_t(h2)];
    const int32_t merged = tag[std::size_t(h1)] != -1 ? tag[std::size_t(h1)] : tag[std::size_t(h2)];
    int32_t p = -1, q = -1, d = -1, merged2 = -1;
    if (g >= 0) {
        const int32_t g1 = next(g), g2 = prev(g);
        d = from[std::size_t(g2)];
        p = twin[std::size_t(g1)];
        q = twin[std::size_t(g2)];
        merged2 = tag[std::size_t(g2)] != -1 ? tag[std::size_t(g2)] : tag[std::size_t(g1)];
    }
    // The faces round the removed vertex keep their slots; only the vertex changes. The
    // bookkeeping below is the same whichever end goes.
    for_each_out(
        removed,
        [&](int32_t e) {
            from[std::size_t(e)] = kept;
            return true;
        },
        [](int32_t) {});
    link(x, y);
    if (x >= 0) tag[std::size_t(x)] = merged;
    if (y >= 0) tag[std::size_t(y)] = merged;
    face_alive[std::size_t(h / 3)] = 0;
    valence[std::size_t(kept)] += valence[std::size_t(removed)] - (g >= 0 ? 4 : 3);
    --valence[std::size_t(c)];
    out[std::size_t(kept)] = y >= 0 ? y : next(x);
    out[std::size_t(c)] = x >= 0 ? x : next(y);
    if (g >= 0) {
        link(p, q);
        if (p >= 0) tag[std::size_t(p)] = merged2;
        if (q >= 0) tag[std::size_t(q)] = merged2;
        face_alive[std::size_t(g / 3)] = 0;
        --valence[std::size_t(d)];
        out[std::size_t(d)] = p >= 0 ? p : next(q);
    }
    vertex_alive[std::size_t(removed)] = 0;
}

void EditMesh::flip(int32_t h) {
    const int32_t g = twin[std::size_t(h)];
    const int32_t h1 = next(h), h2 = prev(h), g1 = next(g), g2 = prev(g);
    const int32_t a = from[std::size_t(h)], b = from[std::size_t(h1)], c = from[std::size_t(h2)];
    const int32_t d = from[std::size_t(g2)];
    const int32_t t_ad = twin[std::size_t(g1)], t_ca = twin[std::size_t(h2)], t_bc = twin[std::size_t(h1)],
                  t_db = twin[std::size_t(g2)];
    const int32_t l_ad = tag[std::size_t(g1)], l_ca = tag[std::size_t(h2)], l_bc = tag[std::size_t(h1)],
                  l_db = tag[std::size_t(g2)];
    const int32_t f = 3 * (h / 3), f2 = 3 * (g / 3);
    // (a, d, c) and (b, c, d).
    const int32_t fa[3] = {a, d, c}, fb[3] = {b, c, d};
    for (int32_t i = 0; i < 3; ++i) {
        from[std::size_t(f + i)] = fa[i];
        from[std::size_t(f2 + i)] = fb[i];
    }
    link(f, t_ad);
    tag[std::size_t(f)] = l_ad;
    link(f + 1, f2 + 1);
    tag[std::size_t(f + 1)] = tag[std::size_t(f2 + 1)] = -1;
    link(f + 2, t_ca);
    tag[std::size_t(f + 2)] = l_ca;
    link(f2, t_bc);
    tag[std::size_t(f2)] = l_bc;
    link(f2 + 2, t_db);
    tag[std::size_t(f2 + 2)] = l_db;
    --valence[std::size_t(a)];
    --valence[std::size_t(b)];
    ++valence[std::size_t(c)];
    ++valence[std::size_t(d)];
    out[std::size_t(a)] = f;
    out[std::size_t(d)] = f + 1;
    out[std::size_t(c)] = f + 2;
    out[std::size_t(b)] = f2;
}

void EditMesh::compact(Vector<int32_t>& face_map, Vector<int32_t>& vertex_map) {
    const int32_t nf = face_count(), nv = vertex_count();
    face_map.assign(std::size_t(nf), -1);
    vertex_map.assign(std::size_t(nv), -1);
    int32_t faces = 0, vertices = 0;
    for (int32_t f = 0; f < nf; ++f)
        if (face_alive[std::size_t(f)]) face_map[std::size_t(f)] = faces++;
    for (int32_t v = 0; v < nv; ++v)
        if (vertex_alive[std::size_t(v)]) vertex_map[std::size_t(v)] = vertices++;
    auto half = [&](int32_t h) { return h < 0 ? -1 : 3 * face_map[std::size_t(h / 3)] + h % 3; };
    for (int32_t f = 0; f < nf; ++f) {
        const int32_t to_f = face_map[std::size_t(f)];
        if (to_f < 0) continue;
        for (int32_t i = 0; i < 3; ++i) {
            const std::size_t s = std::size_t(3 * f + i), d = std::size_t(3 * to_f + i);
            from[d] = vertex_map[std::size_t(from[s])];
            twin[d] = half(twin[s]);
            tag[d] = tag[s];
        }
        face_alive[std::size_t(to_f)] = 1;
    }
    from.resize(std::size_t(3 * faces));
    twin.resize(std::size_t(3 * faces));
    tag.resize(std::size_t(3 * faces));
    face_alive.resize(std::size_t(faces));
    for (int32_t v = 0; v < nv; ++v) {
        const int32_t to_v = vertex_map[std::size_t(v)];
        if (to_v < 0) continue;
        const std::size_t s = std::size_t(v), d = std::size_t(to_v);
        pos[d] = pos[s];
        out[d] = half(out[s]);
        valence[d] = valence[s];
        kind[d] = kind[s];
        boundary[d] = boundary[s];
        curve[d] = curve[s];
        hint[d] = hint[s];
        origin[d] = origin[s];
        vertex_alive[d] = 1;
    }
    for (auto* v : {&out, &valence, &curve, &hint, &origin}) v->resize(std::size_t(vertices));
    pos.resize(std::size_t(vertices));
    kind.resize(std::size_t(vertices));
    boundary.resize(std::size_t(vertices));
    vertex_alive.resize(std::size_t(vertices));
}

}  // namespace crossblock
