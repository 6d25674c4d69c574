// Files of the block-structured quad mesh a CFD code or viewer reads (design §7, issue 7):
// Gmsh MSH 4.1, legacy VTK, PLOT3D multiblock with its block connectivity, SU2.
#pragma once
#include <memory_resource>
#include <string>

#include "geometry/domain.hpp"
#include "layout/layout.hpp"
#include "quad/quad_mesh.hpp"

namespace crossblock {

// Gmsh MSH 4.1 ASCII: a surface entity per layout block that has quads (physical
// "block_<b>"), a curve entity per loop and feature (physical: its name, part_names.hpp,
// "loop_<i>" or "feature_<j>" when it has none) with the mesh edges along it as 2-node
// lines, the quads (type 3) on their block's surface.
// Every mesh vertex is written once (node tags 1-based, vertex v is node v + 1), z = 0.
void write_quadmesh_msh(const Domain& domain, const Layout& layout, const QuadMesh& mesh, std::pmr::string& out);

// Legacy VTK unstructured grid of the quads (VTK_QUAD, type 9), z = 0: points in vertex
// order, cells in quad order; cell data "block" (layout block), "grid" (StructuredGrid) and
// "scaled_jacobian" (the quad's least corner value); point data "vertex_kind" (VertexKind).
void write_quadmesh_vtk(const QuadMesh& mesh, std::pmr::string& out);

// PLOT3D multiblock grid, whole (no iblank), formatted (ASCII), 2D: the number of grids,
// then "ni nj" per grid (its vertex counts, StructuredGrid ni + 1 and nj + 1), then for each
// grid all its x then all its y, i fastest. PLOT3D block g (1-based) is mesh.grids[g - 1].
void write_plot3d(const QuadMesh& mesh, std::pmr::string& out);

// The block connectivity file beside the PLOT3D grid (format in docs/connectivity.md):
// for every side of every grid, its edges split into runs, each run either shared with a run
// of another grid's side (that grid, side, index range, orientation) or on a boundary loop;
// a run on a feature says so too, and a run on a loop or feature with a name of its own
// names it. Indices 1-based like PLOT3D's.
void write_connectivity(const Domain& domain, const Layout& layout, const QuadMesh& mesh, std::pmr::string& out);

// SU2 native mesh (.su2), ASCII, 2D: NDIME= 2; NELEM= the quads as type 9 elements in quad
// order, counter-clockwise, each line ending with its index; NPOIN= the vertices, "x y index";
// NMARK= a marker per loop, then per feature (MARKER_TAG= its name as in the MSH file), its
// MARKER_ELEMS= the mesh edges along it as type 3 lines, a loop's with the domain on their
// left. Point and element indices are 0-based, as SU2's.
void write_su2(const Domain& domain, const Layout& layout, const QuadMesh& mesh, std::pmr::string& out);

}  // namespace crossblock
