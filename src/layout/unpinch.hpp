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
// The kite the point makes with the tip is the right block, only too small. So such a point
// slides away from the tip along the corner's bisector, to the first place where two landings
// shot from there (kLandingTurn either side of the bisector: nearly square across the wedge)
// are both at least kClear target sizes long and land on the curves the old ones landed on,
// each on its side. The landings become those straight segments; the third line starts there
// and joins its old path where that passes the new place (a withdrawn one stays withdrawn).
// A point is left alone if no place within kMaxSlide sizes and half the way to the wall ahead
// will do, if a new segment would cross another separatrix, or if a separatrix stops on the
// point, on a landing or on the part of the third line that goes.
// The kite's corner at the new place is then about 170 degrees (the two landings nearly square
// across the wedge): the mesh's smoothing moves the point, which is an interior vertex, and
// this measured better than a symmetric star's 120 (docs/layout.md).
// Returns how many points moved; each one's separatrices start at its new place.
int32_t unpinch_singularities(const TriMesh& mesh, const CrossField& field, const Metric& metric,
                              Separatrices& separatrices);

}  // namespace crossblock
