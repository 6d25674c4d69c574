// The triangulator's working mesh: compact triangle arrays and the Bowyer–Watson cavity, flip and walk every phase shares (paper §4.5).
#pragma once
#include <cmath>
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

// Triangle slots stay below this, so that an edge handle times 2 (see WorkMesh) fits an int32.
constexpr int64_t kMaxSlots = (int64_t(1) << 28) - 1;

// An input segment after it was cut at every input vertex lying on it, so that its interior
// holds none: the unit the refinement splits.
struct Segment {
    int32_t a = 0, b = 0;  // input vertices, in the direction of the loop or feature
    int32_t owner = 0;     // loop or feature, in the TriMesh tag encoding
};

// A neighbour entry (see WorkMesh): the twin's handle, or -1 for none, and the constraint bit.
inline int32_t encode_edge(int32_t twin, bool constrained) { return 2 * twin + (constrained ? 1 : 0); }

// An edge of a cavity's boundary; the boundary is kept in counter-clockwise order.
struct CavityEdge {
    int32_t a, b;   // vertices, the cavity on the left of a -> b
    int32_t outer;  // the handle of the same edge in the triangle outside, or -1
    int32_t constrained;
};

enum class CavityStatus { ok, encroaches, failed };

// Triangles are parallel int32 arrays, tv and tn of which become the TriMesh's triangles and
// neighbours in place (no second copy of the mesh is ever made), and no edge tag is stored: an
// edge knows only that it lies on a segment, and which one follows from its ends (segment_of). Edge i of triangle t, opposite tv[3t+i], runs from
// tv[3t+(i+1)%3] to tv[3t+(i+2)%3]; its handle is 3t + i. tn[h] holds (handle of the same edge
// in the neighbour) * 2 + (1 if the edge lies on a segment), or -2 for no neighbour and -1 for
// no neighbour on a segment (a boundary loop): tn[h] >> 1 is the neighbour's handle or -1 and
// tn[h] & 1 the constraint either way. A free slot has tv[3t] == -1 and chains through tn[3t].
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

    // The arrays are longer than the slots in use by the room kept ahead (so that making a
    // triangle is a counter bump); only [0, slots()) means anything.
    Vector<int32_t> tv, tn;
    Vector<int32_t> mark;  // per slot: stamps of cavity searches, or a phase's own state
    int32_t slot_count = 0;
    int32_t stamp = 0;
    int32_t free_head = -1;
    int32_t live = 0;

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

    int32_t slots() const { return slot_count; }
    bool alive(int32_t t) const { return tv[3 * std::size_t(t)] >= 0; }
    Vec2 at(int32_t v) const { return xy[std::size_t(v)]; }
    int32_t vertex(int32_t t, int32_t i) const { return tv[3 * std::size_t(t) + std::size_t(i)]; }
    // Of an edge handle h = 3t + i: the triangle, the neighbour's handle, the constraint, the
    // vertices it runs from and to, and the vertex opposite.
    static int32_t tri_of(int32_t h) { return h / 3; }
    int32_t twin(int32_t h) const { return tn[std::size_t(h)] >> 1; }
    bool constrained(int32_t h) const { return tn[std::size_t(h)] & 1; }
    int32_t origin(int32_t h) const { int32_t i = h % 3; return tv[std::size_t(h - i + next3(i))]; }
    int32_t dest(int32_t h) const { int32_t i = h % 3; return tv[std::size_t(h - i + prev3(i))]; }
    int32_t apex(int32_t h) const { return tv[std::size_t(h)]; }
    void set_constrained(int32_t h) { tn[std::size_t(h)] |= 1; }
    void set_twin(int32_t h, int32_t g, bool c) { tn[std::size_t(h)] = encode_edge(g, c); }

    int32_t add_vertex(Vec2 p, uint8_t f, int32_t seg);
    int32_t new_triangle();
    void free_triangle(int32_t t);
    void reserve(std::size_t vertices, std::size_t triangles);
    void grow_triangles(std::size_t slots_wanted);

    // Collects the triangles whose circumcircle holds p strictly, from start outwards, never
    // across a constrained edge except split_edge (a handle of the segment p splits, or -1),
    // whose other triangle joins the cavity as well. ok: the cavity is a disc that p sees every
    // boundary edge of (strictly), so fill_cavity may run. encroaches (only with
    // check_encroach): p lies inside the diametral circle of a constrained boundary edge, or
    // behind one; their handles are in `encroached`. failed: anything else (only rounding of
    // constructed points, or a point on a vertex, can get here). Nothing is modified.
    CavityStatus grow_cavity(Vec2 p, int32_t start, int32_t split_edge, bool check_encroach);

    // Replaces the cavity by triangles (a, b, v) over its boundary edges. With split_u >= 0 the
    // cavity came from splitting the segment split_u split_v, and the two new edges from v to
    // them are constrained.
    void fill_cavity(int32_t v, int32_t split_u, int32_t split_v);

    // Visibility walk from triangle start to one whose closure holds p (no constraints may be
    // in the way: used before any segment is recovered). -1 if p is outside the mesh.
    int32_t locate(Vec2 p, int32_t start);

    // Handle of the edge u -> v (the triangle on its left), or -1; needs vtri.
    int32_t find_edge(int32_t u, int32_t v) const;

    // Flips the unconstrained edge h (its quadrilateral must be strictly convex). With t = h/3 =
    // (a, b, c), h opposite a, and the other triangle (d, c, b): afterwards t = (a, b, d) and the
    // other (d, c, a), the new edge a-d being edge 1 of both.
    void flip(int32_t h);

    void rebuild_vtri();

    // The segment a constrained edge u-v lies on (index_segments must have run).
    int32_t segment_of(int32_t u, int32_t v) const;
    // Makes the segments findable by their end vertices; after recovery, when they are final.
    void index_segments();

private:
    struct SegmentKey {
        uint64_t key;
        int32_t segment;
    };
    Vector<SegmentKey> segment_index_;
    uint32_t walk_seed_ = 0x9e3779b9u;
};

// Scaled to the working coordinates: h(p) of the metric, isotropic; and, where the boundary
// curves, smaller sizes at input points that refinement grades away from them.
class SizeField {
public:
    // input_caps: per input vertex (or empty), a size limit; see curvature_size.hpp.
    SizeField(const Metric& metric, double scale, const std::pmr::vector<double>& input_caps)
        : metric_(metric), caps_(input_caps), scale_(scale), inverse_(1 / scale), uniform_(metric.uniform()),
          h_(metric.uniform_size() * scale) {
        for (double c : caps_) graded_ = graded_ || c < (uniform_ ? h_ : HUGE_VAL);
    }
    // One size everywhere: neither the metric nor the boundary's curvature varies it.
    bool uniform() const { return uniform_ && !graded_; }
    double uniform_size() const { return h_; }
    // Some input vertex has a limit below the metric: new vertices inherit sizes from their
    // neighbours' grown by kSizeGrading a unit of distance.
    bool graded() const { return graded_; }
    double input_cap(int32_t v) const { return std::size_t(v) < caps_.size() ? caps_[std::size_t(v)] : HUGE_VAL; }
    double at(Vec2 p) const {
        if (uniform_) return h_;
        return metric_.size_at(inverse_ * p) * scale_;
    }

private:
    const Metric& metric_;
    const std::pmr::vector<double>& caps_;
    double scale_, inverse_;
    bool uniform_, graded_ = false;
    double h_;
};

// How fast a curvature limit relaxes with distance: size <= limit + kSizeGrading * distance.
constexpr double kSizeGrading = 0.2;

// Progress reports of the whole stage; throws Failure(cancelled) when the callback says stop.
class Progress {
public:
    explicit Progress(const TriangulateOptions& o) : fn_(o.progress), user_(o.progress_user) {}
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
