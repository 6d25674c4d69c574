// Exact-sign geometric predicates on doubles: orientation of 3 points, in-circle test of 4.
#pragma once

#include "core/vec2.hpp"

namespace crossblock {

// Both predicates are adaptive: a plain floating-point evaluation is accepted when a proven error
// bound says its sign cannot be wrong (almost always), otherwise the determinant is recomputed
// exactly with floating-point expansions on the stack. No heap allocation, no mutable global state,
// so they are safe to call from any number of threads.
//
// What is guaranteed, and its limits:
//   * The SIGN is exact for every finite input whose nonzero coordinates span
//     max|coordinate| / min|nonzero coordinate| <= 2^984 (about 1e296) for orient2d, or <= 2^465
//     (about 1e140) for incircle. Magnitudes themselves are unrestricted (up to DBL_MAX, down to
//     subnormals): the exact stage rescales by a power of two, which cannot change a sign. Beyond
//     that spread the low-order bits of the exact products of coordinate differences (degree 2
//     resp. 4) can fall below double's range, and the sign may be wrong (e.g. incircle with one
//     coordinate 2^-1074 and the others near 2^296).
//   * The returned MAGNITUDE is only an approximation of the determinant; within the guarantee it
//     is zero exactly when the determinant is (a nonzero value too small or too large for a double
//     is clamped, not flushed to zero).
//   * Non-finite input (inf, NaN) gives an unspecified result (never undefined behaviour); the
//     *_sign functions then return -1, 0 or +1 without meaning.
//   * Requires IEEE-754 binary64 with round-to-nearest-even, no excess precision (x87), no
//     flush-to-zero/denormals-are-zero, and no -ffast-math; predicates.cpp refuses to compile
//     where that is detectably not the case. Contraction of a*b+c into FMA is harmless.

// Sign-exact orientation: > 0 if a, b, c turn counter-clockwise, < 0 clockwise, 0 if collinear.
// The value approximates twice the signed area of the triangle abc.
double orient2d(Vec2 a, Vec2 b, Vec2 c);

// Sign-exact in-circle: > 0 if d lies inside the circle through a, b, c (given CCW), < 0 outside,
// 0 on it. With a, b, c clockwise the sign is reversed. The value approximates the lifted
// determinant | ax-dx  ay-dy  (ax-dx)^2+(ay-dy)^2 ; same for b ; same for c |.
double incircle(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

// Convenience: the sign, -1, 0 or +1.
int orient2d_sign(Vec2 a, Vec2 b, Vec2 c);
int incircle_sign(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

}  // namespace crossblock
