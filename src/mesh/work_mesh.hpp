// The triangulator's working mesh: compact triangle arrays and the Bowyer–Watson cavity, flip and walk every phase shares (paper §4.5).
#pragma once
#include <cstdint>
#include <memory_resource>

#include "core/vec2.hpp"
#include "geometry/domain.hpp"
#include "geometry/metric.hpp"
#include "mesh/triangulate.hpp"

namespace crossblock {
namespace tri {

inline int32_t next3(int32_t i) { return i == 2 ? 0 : i + 1; }
inline int32_t prev3(int32_t i) { return i == 0 ? 2 : i - 1; }

// Internal flag bit, cleared before the mesh is handed out: the apex of an input angle below
// 90 degrees, where segments are split on concentric shells (Ruppert; Shewchuk).
constexpr uint8_t kVertexAcute = 0x80;

// An input segment after it was cut at every input vertex lying on it, so that its interior
// holds none: the unit the refinement splits (edge tags name these while the mesh is built).
struct Segment {
    int32_t a = 0, b = 0;  // input vertices, in the direction of the loop or feature
    int32_t owner = 0;     // loop or feature, in the TriMesh tag encoding
};

// An edge of a cavity's boundary; the boundary is kept in counter-clockwise order.
struct CavityEdge {
    int32_t a, b;   // vertices, the cavity on the left of a -> b
    int32_t outer;  // the handle of the same edge in the triangle outside, or -1
    int32_t tag;    // its segment, or -1
};

enum class CavityStatus { ok, encroaches, failed };

// Triangles live in three parallel arrays of 3 int32 each (vertices, neighbours, tags). Edge i of
// triangle t, opposite vertex i, runs from vertex (i+1)%3 to vertex (i+2)%3 and has the handle
// 3t + i; neighbour entries hold the handle of the same edge seen from the other side, so no
// search is needed to step across an edge. A free triangle has tv[3t] == -1 and is chained
// through tn[3t].
class WorkMesh {
public:
    explicit WorkMesh(std::pmr::memory_resource* m);

    std::pmr::memory_resource* memory;

    // Vertices. [0, input_count) are the input points, then the 4 corners of the enclosing box
    // (dropped from the output), then whatever refinement adds.
    Vector<Vec2> xy;
    Vector<uint8_t> flags;  // kVertex* bits and kVertexAcute
    Vector<int32_t> vseg;   // a vertex refinement put on a segment: that segment; else -1
    int32_t input_count = 0;
    int32_t box_first = 0;
    // Per input vertex: the loop or feature it lies on (tag encoding), loops first.
    Vector<int32_t> input_owner;

    Vector<int32_t> tv, tn, tag;
    Vector<int32_t> mark;  // per triangle: stamps of cavity searches, or a phase's own state
    int32_t stamp = 0;
    int32_t free_head = -1;
    int32_t live = 0;  // live triangles

    // A triangle at each vertex, maintained by fill and flip only while track_vtri is set (the
    // constraining phase needs edges by their end vertices; refinement does not).
    Vector<int32_t> vtri;
    bool track_vtri = false;

    Vector<Segment> segments;

    // Scratch of the cavity search, reused by every insertion.
    Vector<int32_t> cavity;
    Vector<CavityEdge> boundary;
    Vector<int32_t> stack;
    Vector<int32_t> created;     // the triangles fill_cavity made, in boundary order
    Vector<int32_t> encroached;  // handles of constrained boundary edges the point encroaches
    int32_t open_at = -1;        // the boundary entry of a split boundary segment, or -1

    int32_t slots() const { return int32_t(tv.size() / 3); }
    bool alive(int32_t t) const { return tv[3 * std::size_t(t)] >= 0; }
    Vec2 at(int32_t v) const { return xy[std::size_t(v)]; }
    int32_t vertex(int32_t t, int32_t i) const { return tv[3 * std::size_t(t) + std::size_t(i)]; }

    int32_t add_vertex(Vec2 p, uint8_t f, int32_t seg);
    int32_t new_triangle();
    void free_triangle(int32_t t);
    void reserve(std::size_t vertices, std::size_t triangles);

    // Collects the triangles whose circumcircle holds p strictly, from start outwards, never
    // across a constrained edge except split_edge (a handle of the segment p splits, or -1),
    // whose other triangle joins the cavity as well. ok: the cavity is a disc that p sees every
    // boundary edge of (strictly), so fill_cavity may run. encroaches (only with
    // check_encroach): p lies inside the diametral circle of a constrained boundary edge, or
    // behind one; their handles are in `encroached`. failed: anything else (only rounding of
    // constructed points, or a point on a vertex, can get here). Nothing is modified.
    CavityStatus grow_cavity(Vec2 p, int32_t start, int32_t split_edge, bool check_encroach);

    // Replaces the cavity by triangles (a, b, v) over its boundary edges. The two new edges at
    // split_u and split_v get split_tag (the halves of a split segment; -1 for none).
    void fill_cavity(int32_t v, int32_t split_u, int32_t split_v, int32_t split_tag);

    // Visibility walk from triangle start to one whose closure holds p (no constraints may be
    // in the way: used before any segment is recovered).
    int32_t locate(Vec2 p, int32_t start);

    // Handle of the edge u -> v (the triangle on its left), or -1; needs vtri.
    int32_t find_edge(int32_t u, int32_t v) const;

    // Flips the edge with handle h (its quadrilateral must be strictly convex); afterwards
    // triangle h/3 is (a, b, d) and the other (d, c, a), where t was (a, b, c) with h opposite a.
    void flip(int32_t h);

    void rebuild_vtri();

private:
    uint32_t walk_seed_ = 0x9e3779b9u;
};

// Scaled to the working coordinates: h(p) of the metric, isotropic.
class SizeField {
public:
    SizeField(const Metric& metric, double scale)
        : metric_(metric), scale_(scale), inverse_(1 / scale), uniform_(metric.uniform()),
          h_(metric.uniform_size() * scale) {}
    bool uniform() const { return uniform_; }
    double uniform_size() const { return h_; }
    double at(Vec2 p) const {
        if (uniform_) return h_;
        return metric_.size_at(inverse_ * p) * scale_;
    }

private:
    const Metric& metric_;
    double scale_, inverse_;
    bool uniform_;
    double h_;
};

// Progress reports mapped into [lo, hi] of the whole stage; throws Failure(cancelled) on request.
class Progress {
public:
    Progress(const TriangulateOptions& o) : fn_(o.progress), user_(o.progress_user) {}
    void report(double fraction);
    bool active() const { return fn_ != nullptr; }

private:
    TriangulateProgressFn fn_;
    void* user_;
    double last_ = 0;
};

// --- the phases, in the order triangulate runs them ---

// pslg.cpp: the input points (scaled by a power of two, duplicates merged), their flags and
// owners, and the segments of every loop and feature. Returns the scale.
double build_input(WorkMesh& m, const Domain& domain, Vector<int32_t>& input_vertices);
// pslg.cpp: marks input vertices whose smallest input angle is below 60 (kVertexSmallAngle) and
// 90 degrees (kVertexAcute); needs the segments cut at their collinear input vertices.
void classify_input_angles(WorkMesh& m);

// delaunay.cpp: the Delaunay triangulation of the input points inside an enclosing box.
void triangulate_points(WorkMesh& m);

// constrain.cpp: every segment made a union of edges (cutting segments at input vertices on
// them), then everything outside the domain removed.
void recover_segments(WorkMesh& m);
void remove_exterior(WorkMesh& m);

// refine.cpp: Delaunay refinement to the angle bound and the size field.
struct RefineStats {
    int64_t triangle_splits = 0, segment_splits = 0, rejected = 0, given_up = 0, lost_causes = 0;
};
RefineStats refine(WorkMesh& m, const SizeField& size, const TriangulateOptions& options,
                   Progress& progress, double area);

}  // namespace tri
}  // namespace crossblock
