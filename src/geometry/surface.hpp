// A triangulated surface cleaned for the later stages (design §9, paper §6): welded, checked
// manifold, oriented, with its boundary loops, features, corners (Eq. 10) and curvature.
#pragma once
#include <cstdint>
#include <memory_resource>

#include "core/constants.hpp"
#include "core/vec3.hpp"
#include "geometry/domain.hpp"
#include "geometry/triangle_soup.hpp"

namespace crossblock {

// How a soup is cleaned. The C API sets these per context (cb_context_set_surface_options).
struct SurfaceOptions {
    double weld_tolerance = 0;      // > 0: points closer than this merge; 0: only equal points
    double feature_angle_deg = 60;  // an edge whose faces' normals differ by more is a feature; 0: none
};

// A boundary loop: the surface is on its left, seen from the side the normals point to.
struct SurfaceLoop {
    explicit SurfaceLoop(std::pmr::memory_resource* m) : vertices(m) {}
    Vector<int32_t> vertices;  // the last joins the first
};

// A polyline the cross-field must follow (paper §6: a "scratch" edge, a collapsed hole): a
// chain of sharp edges or of a line the file gave, from end to end (a feature end, a branch
// point, a boundary vertex, or where another line begins), or closed.
struct SurfaceFeature {
    explicit SurfaceFeature(std::pmr::memory_resource* m) : vertices(m) {}
    Vector<int32_t> vertices;
    bool closed = false;   // the last vertex joins the first
    int32_t line = -1;     // index into TriangleSoup::lines it comes from; -1: sharp edges
};

// A corner of the surface cut open along its loops and features: a fan of faces round a vertex
// between two cut edges, counter-clockwise from edge (vertex, from) to edge (vertex, to). A
// boundary vertex has one fan, an interior point of a feature two, a feature's free end one of
// the whole turn. Only fans with n != 2 are corners.
struct SurfaceCorner {
    int32_t vertex = -1;
    int32_t from = -1, to = -1;  // the other ends of the fan's first and last edges
    double angle = 0;            // intrinsic: the sum of the fan's triangle angles, radians
    int32_t n = 2;               // n_c = round(angle / (pi/2)) (Eq. 10), but at least 1
};

// Bits of Surface::vertex_flags.
constexpr uint8_t kSurfaceBoundary = 1;  // on a boundary loop
constexpr uint8_t kSurfaceFeature = 2;   // on a feature

struct Surface {
    explicit Surface(std::pmr::memory_resource* m)
        : points(m), source_point(m), vertex_flags(m), angle_defect(m), triangles(m),
          source_triangle(m), neighbours(m), edge_tags(m), loops(m), features(m), corners(m) {}

    // Per vertex: the welded points, in the order of their first input point.
    Vector<Vec3> points;
    Vector<int32_t> source_point;   // the (lowest) input point each vertex came from
    Vector<uint8_t> vertex_flags;   // kSurface* bits
    // Gaussian curvature as angle defect: 2 pi - sum of angles inside, and on a loop the
    // boundary's turning, pi - sum of angles (design §9).
    Vector<double> angle_defect;

    // Per triangle, 3 vertex indices each, oriented alike: each interior edge is run one way by
    // one face and the other way by the other; face 0 keeps its input orientation.
    Vector<int32_t> triangles;
    Vector<int32_t> source_triangle;  // the input triangle each came from
    // 3 per triangle, like TriMesh: entry 3t + i is about the edge opposite corner i (from
    // corner i + 1 to i + 2): the triangle across it (-1 on a loop), and its tag in the
    // TriMesh encoding (loop L >= 0, feature F as -2 - F, -1 nothing).
    Vector<int32_t> neighbours;
    Vector<int32_t> edge_tags;

    Vector<SurfaceLoop> loops;        // by their lowest vertex, each from that vertex
    Vector<SurfaceFeature> features;
    Vector<SurfaceCorner> corners;    // by vertex, then by the fan's first face

    // Issue 12 adds per vertex a normal and tangent frame and per edge the transport angle.

    int32_t input_points = 0;          // of the soup
    int32_t input_faces = 0;           // as the file counts them (a split polygon is one)
    int32_t welded_vertices = 0;       // input points merged into another
    int32_t unreferenced_points = 0;   // input points no triangle uses, dropped
    int32_t flipped_faces = 0;         // turned to agree with face 0
    int32_t sharp_edges = 0;           // feature edges from the dihedral angle
    int32_t euler_characteristic = 0;  // V - E + F
    int32_t components = 1;            // connected components (more are refused)
    double area = 0;
    double total_gaussian_curvature = 0;  // sum of the interior vertices' angle defects
    double total_boundary_turning = 0;    // sum over the loops' vertices of pi - angles
    double gauss_bonnet_error = 0;        // |curvature + turning - 2 pi chi|: rounding only
    double bounding_diagonal = 0;
    SurfaceOptions options;               // what it was cleaned with

    // Gauss-Bonnet to rounding: the residue within 1e-9 of the sum of all angles (pi F).
    bool gauss_bonnet_holds() const { return gauss_bonnet_error <= 1e-9 * kPi * double(triangles.size() / 3 + 1); }

    int32_t vertex_count() const { return int32_t(points.size()); }
    int32_t triangle_count() const { return int32_t(triangles.size() / 3); }
};

// Cleans a soup into a surface whose containers live on memory (scratch too): welds points,
// drops unreferenced ones, refuses what is no orientable connected manifold, orients the faces,
// finds loops, features and corners, measures curvature. Throws Failure(Status::geometry or
// Status::limit) naming the soup's element and its location, std::bad_alloc. Deterministic.
void build_surface(Surface& surface, const TriangleSoup& soup, const SurfaceOptions& options,
                   std::pmr::memory_resource* memory);

// Gives domain the surface cleaned from soup (on domain's memory): domain.surface set,
// validated, its area and target size (the given size, or the bounding-box diagonal / 20).
void make_surface_domain(Domain& domain, const TriangleSoup& soup, const SurfaceOptions& options,
                         std::pmr::memory_resource* memory);

// Sets a surface domain's target size after its size changed.
void update_surface_domain(Domain& domain);

}  // namespace crossblock
