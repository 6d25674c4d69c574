// The editable triangle mesh of the remesher (geometry/remesh.hpp): corner-based half-edges
// with split, collapse and flip, each keeping twins, tags and valences consistent. The guards
// that say whether an operation is allowed live with the passes (remesh.cpp); here only the
// topology, which trusts its caller.
#pragma once
#include <cstdint>
#include <memory_resource>

#include "core/vec3.hpp"
#include "geometry/domain.hpp"
#include "geometry/surface.hpp"

namespace crossblock {

// What a vertex may do.
enum class VertexKind : uint8_t {
    free = 0,    // inside the surface: moves in its tangent plane, projected onto the reference
    curve = 1,   // on one loop or feature: slides along it, projected onto its polyline
    pinned = 2,  // a corner, a curve's end or bend, ...: never moves, never removed
};

// Half-edge h = 3f + i runs from corner i of face f to corner i + 1; its twin is the half-edge
// of the face across, -1 on a loop. Dead faces and vertices stay until compact().
struct EditMesh {
    explicit EditMesh(std::pmr::memory_resource* m)
        : from(m), twin(m), tag(m), face_alive(m), pos(m), out(m), valence(m), kind(m), boundary(m),
          curve(m), hint(m), origin(m), vertex_alive(m) {}

    // per half-edge
    Vector<int32_t> from;  // the vertex it starts at
    Vector<int32_t> twin;
    Vector<int32_t> tag;   // the reference's edge tag: loop L >= 0, feature F as -2 - F, -1 none
    // per face
    Vector<uint8_t> face_alive;
    // per vertex
    Vector<Vec3> pos;
    Vector<int32_t> out;      // some half-edge leaving it
    Vector<int32_t> valence;  // edges at it
    Vector<VertexKind> kind;
    Vector<uint8_t> boundary;  // on a loop
    Vector<int32_t> curve;     // curve (CurveLocator numbering) of a curve vertex, else -1
    Vector<int32_t> hint;      // reference triangle (free) or segment (curve) it projected to
    Vector<int32_t> origin;    // reference vertex it is, or -1 for a new one
    Vector<uint8_t> vertex_alive;

    static int32_t next(int32_t h) { return h % 3 == 2 ? h - 2 : h + 1; }
    static int32_t prev(int32_t h) { return h % 3 == 0 ? h + 2 : h - 1; }
    int32_t to(int32_t h) const { return from[std::size_t(next(h))]; }
    int32_t face_count() const { return int32_t(face_alive.size()); }
    int32_t vertex_count() const { return int32_t(pos.size()); }

    // The first half-edge leaving v counter-clockwise: on a loop the loop edge leaving v.
    int32_t ring_start(int32_t v) const;
    // Calls f(h) for each half-edge h leaving v, counter-clockwise from ring_start(v), then, on
    // a loop, g(h) once for the loop half-edge arriving at v. Stops early when f returns false.
    template <class F, class G>
    void for_each_out(int32_t v, F&& f, G&& g) const;
    // The half-edge from a to b, or -1.
    int32_t find_halfedge(int32_t a, int32_t b) const;

    // Loads the reference's faces and vertices (faces keep their orientation).
    void load(const Surface& s, std::size_t face_capacity, std::size_t vertex_capacity);
    // New vertex at p with the attributes given; returns its index.
    int32_t add_vertex(const Vec3& p, VertexKind k, int32_t curve_id, bool on_loop, int32_t hint_id);

    // Splits the edge of h at new vertex m (already added): two faces become four (one, two
    // on a loop). m's valence is set.
    void split(int32_t h, int32_t m);
    // Removes from(h) (to(h) when remove_to), joining it to the other end, which keeps its
    // position. The caller checked the link condition and tags.
    void collapse(int32_t h, bool remove_to = false);
    // Turns the edge of h (not on a loop) into the other diagonal of its two faces.
    void flip(int32_t h);
    // Drops dead faces and vertices, keeping the order of the rest (the maps are scratch).
    void compact(Vector<int32_t>& face_map, Vector<int32_t>& vertex_map);

private:
    void link(int32_t a, int32_t b) {
        if (a >= 0) twin[std::size_t(a)] = b;
        if (b >= 0) twin[std::size_t(b)] = a;
    }
    int32_t add_face(int32_t a, int32_t b, int32_t c);
};

template <class F, class G>
void EditMesh::for_each_out(int32_t v, F&& f, G&& g) const {
    const int32_t start = ring_start(v);
    int32_t h = start;
    for (;;) {
        if (!f(h)) return;
        const int32_t in = prev(h);
        const int32_t t = twin[std::size_t(in)];
        if (t < 0) {
            g(in);
            return;
        }
        h = t;
        if (h == start) return;
    }
}

}  // namespace crossblock
