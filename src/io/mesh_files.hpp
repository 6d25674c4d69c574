// Mesh files a CFD code or viewer reads: Gmsh MSH 4.1 ASCII and legacy VTK (design §7).
#pragma once
#include <memory_resource>
#include <string>

#include "divide/divisions.hpp"
#include "field/cross_field.hpp"
#include "geometry/domain.hpp"
#include "layout/layout.hpp"
#include "mesh/trimesh.hpp"

namespace crossblock {

// MSH 4.1: one surface entity (physical "domain"), one curve entity per loop and feature
// (physical: its name, "loop_<i>" or "feature_<j>" when it has none), line elements on
// them, triangles on the surface.
void write_trimesh_msh(const Domain& domain, const TriMesh& mesh, std::pmr::string& out);

// Legacy VTK unstructured grid of the triangles, z = 0, with cell data min_angle_deg. With a
// field (not null) also point data "cross" (vector) and "distance", cell data "singularity_index".
void write_trimesh_vtk(const Domain& domain, const TriMesh& mesh, const CrossField* field,
                       std::pmr::string& out);

// Legacy VTK unstructured grid of the block layout, z = 0: the points are the arcs' polylines,
// arc by arc; a VTK_POLY_LINE cell per arc, then a VTK_VERTEX cell per node (on the first or
// last point of an arc at it; a node no arc touches, which a valid layout has not, gets a
// point of its own after the arcs'). Cell data "arc_kind" (ArcKind) and "arc_ref" (loop,
// feature or separatrix), both -1 on node cells, and "node_kind" (NodeKind), -1 on arc cells.
// With divisions (not null) also "divisions" (int, the arc's n) and "target" (double), both
// -1 on node cells. Where a loop or feature has a name of its own (geometry/part_names.hpp),
// the dataset's field data (after CELL_TYPES) names every part: an int array per loop and
// feature, named as the part is, of one tuple of two components: its arc_kind and arc_ref.
void write_layout_vtk(const Domain& domain, const Layout& layout, const Divisions* divisions,
                      std::pmr::string& out);

}  // namespace crossblock
