// Singular points pinched in a sharp corner's wedge, moved out to where the wedge is wide enough for cells (issue 15).
#pragma once
#include <cstdint>

#include "field/cross_field.hpp"
#include "geometry/metric.hpp"
#include "layout/separatrices.hpp"
#include "mesh/trimesh.hpp"

namespace crossblock {

// Eq. 10 gives a corner sharper than 45 degrees n_c = 1, and Poincare-Hopf then puts a k = -1
// point on the wedge's bisector a fraction of a cell from the tip. Two of its three separatrices
// land on the wedge's sides after a few hundredths of a cell: arcs no division number can mesh
// (n = 1 is a sliver, n = 0 merges the point into the side and leaves a flat block corner).
// The kite the point makes with the tip is the right shape, only too small. So such a point
// slides away from the tip, along its third separatrix (or, where that one was withdrawn, as a
// spike's axis meets the sides at a shallow angle, straight along the bisector of the two
// landings' free side), to the first place where the two landings, shot again in their first
// directions relative to the third line, are both at least kClear target sizes long and land
// on the curves they landed on; the landings become those straight segments and the third
// line starts there. A point is left alone if no place within half of its third line (or of
// the straight way to a wall) and kMaxSlide sizes will do, if a new landing would cross
// another separatrix, or if a separatrix stops on the point or on a part that changes.
// Returns how many points moved; each one's separatrices start at its new place.
int32_t unpinch_singularities(const TriMesh& mesh, const CrossField& field, const Metric& metric,
                              Separatrices& separatrices);

}  // namespace crossblock
