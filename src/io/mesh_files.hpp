// Mesh files a CFD code or viewer reads: Gmsh MSH 4.1 ASCII and legacy VTK (design §7).
#pragma once
#include <memory_resource>
#include <string>

#include "field/cross_field.hpp"
#include "geometry/domain.hpp"
#include "mesh/trimesh.hpp"

namespace crossblock {

// MSH 4.1: one surface entity (physical "domain"), one curve entity per loop and feature
// (physicals "loop_<i>", "feature_<j>"), line elements on them, triangles on the surface.
void write_trimesh_msh(const Domain& domain, const TriMesh& mesh, std::pmr::string& out);

// Legacy VTK unstructured grid of the triangles, z = 0, with cell data min_angle_deg. With a
// field (not null) also point data "cross" (vector) and "distance", cell data "singularity_index".
void write_trimesh_vtk(const Domain& domain, const TriMesh& mesh, const CrossField* field,
                       std::pmr::string& out);

}  // namespace crossblock
