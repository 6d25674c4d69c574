// SVG pictures of the pipeline's stages, for a person to look at.
#pragma once
#include <memory_resource>
#include <string>

#include "geometry/domain.hpp"

namespace crossblock {

// The domain: loops filled (holes left empty), features, corners coloured by n_c.
void write_geometry_svg(const Domain& domain, std::pmr::string& out);

}  // namespace crossblock
