// CGAL's isotropic_remeshing on the same input and target as bench/remesh (issue 17's
// comparison): reads an OFF/OBJ file, splits the border to the target (as CGAL's own example
// does), remeshes with the border protected, and prints triangles, time per output triangle,
// edge-length percentiles and the least angle in bench/remesh's terms.
//
// Not built by `make bench` (CGAL is no dependency of crossblock); run_remesh_cgal.sh builds it
// when libcgal-dev is installed.   Usage: remesh_cgal FILE H [ITERATIONS]   (default 3)
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: %s FILE H [ITERATIONS]\n", argv[0]);
        return 2;
    }
    const double h = std::atof(argv[2]);
    const unsigned iterations = argc > 3 ? unsigned(std::atoi(argv[3])) : 3u;
    Mesh mesh;
    if (!PMP::IO::read_polygon_mesh(argv[1], mesh) || !CGAL::is_triangle_mesh(mesh)) {
        std::fprintf(stderr, "%s: not a triangle mesh\n", argv[1]);
        return 2;
    }
    const std::size_t in = num_faces(mesh);
    auto t0 = std::chrono::steady_clock::now();
    std::vector<Mesh::Halfedge_index> border;
    PMP::border_halfedges(faces(mesh), mesh, std::back_inserter(border));
    std::vector<Mesh::Edge_index> border_edges;
    for (auto b : border) border_edges.push_back(edge(b, mesh));
    PMP::split_long_edges(border_edges, h, mesh);  // no-op where there is no border
    PMP::isotropic_remeshing(faces(mesh), h, mesh,
                             CGAL::parameters::number_of_iterations(iterations).protect_constraints(true));
    auto t1 = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(t1 - t0).count();
    std::vector<double> lengths;
    for (auto e : edges(mesh)) {
        Point a = mesh.point(source(halfedge(e, mesh), mesh)), b = mesh.point(target(halfedge(e, mesh), mesh));
        lengths.push_back(std::sqrt(CGAL::squared_distance(a, b)) / h);
    }
    std::sort(lengths.begin(), lengths.end());
    auto pct = [&](double f) { return lengths[std::size_t(f * double(lengths.size() - 1))]; };
    std::size_t band = 0;
    for (double l : lengths) band += l >= 0.5 && l <= 1.5;
    double min_angle = 180;
    for (auto f : faces(mesh)) {
        std::vector<Point> p;
        for (auto v : vertices_around_face(halfedge(f, mesh), mesh)) p.push_back(mesh.point(v));
        for (int k = 0; k < 3; ++k) {
            auto u = p[(k + 1) % 3] - p[k], w = p[(k + 2) % 3] - p[k];
            double c = (u * w) / std::sqrt(u.squared_length() * w.squared_length());
            min_angle = std::min(min_angle, std::acos(std::max(-1.0, std::min(1.0, c))) * 180 / M_PI);
        }
    }
    const std::size_t out = num_faces(mesh);
    std::printf("CGAL %d.%d %-22s h %-8g it %u: %7zu -> %8zu tri, %7.3f s, %6.3f us/tri | edge/h p1 %.2f p5 %.2f "
                "p50 %.2f p95 %.2f p99 %.2f, in [0.5,1.5] %.3f | min angle %5.2f\n",
                CGAL_VERSION_MAJOR, CGAL_VERSION_MINOR, argv[1], h, iterations, in, out, seconds,
                1e6 * seconds / double(out), pct(0.01), pct(0.05), pct(0.5), pct(0.95), pct(0.99),
                double(band) / double(lengths.size()), min_angle);
    return 0;
}
