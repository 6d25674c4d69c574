// SVG pictures of the pipeline's stages, for a person to look at.
#pragma once
#include <memory_resource>
#include <string>

#include "geometry/domain.hpp"
#include "mesh/trimesh.hpp"

namespace crossblock {

// The domain: loops filled (holes left empty), features, corners coloured by n_c.
void write_geometry_svg(const Domain& domain, std::pmr::string& out);

// The triangulation: its edges under the loops, features and corners.
void write_trimesh_svg(const Domain& domain, const TriMesh& mesh, std::pmr::string& out);

}  // namespace crossblock
