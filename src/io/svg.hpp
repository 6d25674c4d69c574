// SVG pictures of the pipeline's stages, for a person to look at.
#pragma once
#include <memory_resource>
#include <string>

#include "divide/divisions.hpp"
#include "field/cross_field.hpp"
#include "geometry/domain.hpp"
#include "layout/layout.hpp"
#include "mesh/trimesh.hpp"
#include "quad/quad_mesh.hpp"

namespace crossblock {

// The domain: loops filled (holes left empty), features, corners coloured by n_c.
void write_geometry_svg(const Domain& domain, std::pmr::string& out);

// The triangulation: its edges under the loops, features and corners.
void write_trimesh_svg(const Domain& domain, const TriMesh& mesh, std::pmr::string& out);

// The cross-field: a cross at the vertices (a regular subset of at most about
// kFieldSvgMaxCrosses), singularities as dots (k = -1 blue, +1 red), the field's corners as
// squares coloured by n_c; the triangles faintly underneath while they are few enough.
constexpr int32_t kFieldSvgMaxCrosses = 6000;
void write_field_svg(const Domain& domain, const TriMesh& mesh, const CrossField& field,
                     std::pmr::string& out);

// The block layout: each block a <polygon> of its own light colour (golden-angle hues, so
// neighbours differ), interior arcs as thin dark lines, loops and features black and
// thicker, singular points as dots (k = -1 blue, +1 red), field corners as squares coloured
// by n_c, T-junctions and landing points as small white circles. With divisions (not null)
// also a "(target, n)" label at the middle of each arc (paper Fig. 22), arcs of n = 0
// dashed, and the transition blocks outlined thick and hatched, their group titled with
// their indices.
void write_layout_svg(const Domain& domain, const TriMesh& mesh, const CrossField& field, const Layout& layout,
                      const Divisions* divisions, std::pmr::string& out);

// The quad mesh: each quad a polygon filled in its block's colour (the layout picture's),
// quad edges thin, block boundaries (the layout's arcs) darker, loops and features black and
// thicker, irregular interior vertices as dots (3-valent blue, 5-valent red, others black).
void write_quadmesh_svg(const Domain& domain, const Layout& layout, const QuadMesh& mesh, std::pmr::string& out);

}  // namespace crossblock
