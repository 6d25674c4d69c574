// Cross angles modulo pi/2: the arithmetic of §4.7 and §4.8 that every field step shares.
#pragma once
#include <cmath>

#include "core/constants.hpp"

namespace crossblock {

constexpr double kQuarterTurn = kPi / 2;  // a cross looks the same after a quarter turn

// x reduced into (-pi/4, pi/4]: the smallest rotation taking one cross onto another (§4.8).
inline double reduce_quarter(double x) {
    double r = x - kQuarterTurn * std::ceil(x / kQuarterTurn - 0.5);
    // ceil(...) can land one step off for x within an ulp of a half-step boundary.
    if (r <= -kPi / 4) r += kQuarterTurn;
    if (r > kPi / 4) r -= kQuarterTurn;
    return r;
}

// The representative of a cross angle in [0, pi/2).
inline double canonical_cross(double x) {
    double r = x - kQuarterTurn * std::floor(x / kQuarterTurn);
    if (r >= kQuarterTurn || r < 0) r = 0;
    return r;
}

// The representative of x (modulo pi/2) nearest to ref: how neighbours' crosses are brought
// together before they are combined linearly (§4.6).
inline double nearest_representative(double x, double ref) { return ref + reduce_quarter(x - ref); }

// Hertzmann's misalignment of two crosses, Eq. 15: 0 when aligned, 1 at pi/4 apart.
inline double misalignment(double a, double b) { return 0.5 * (1 - std::cos(4 * (a - b))); }

}  // namespace crossblock
