// Adaptive exact-sign orient2d/incircle: error-bounded float filter, then exact float expansions.
#include "core/predicates.hpp"

#include <cassert>
#include <cfloat>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

// The error-free transformations below are error-free only under IEEE binary64 arithmetic with
// round-to-nearest-even and no excess precision. Refuse to build where that is known not to hold
// instead of silently returning wrong signs.
#if defined(__FAST_MATH__)
#error "predicates.cpp must not be compiled with -ffast-math: it relies on exact IEEE rounding"
#endif
#if defined(FLT_EVAL_METHOD) && (FLT_EVAL_METHOD == 1 || FLT_EVAL_METHOD == 2)
#error "predicates.cpp needs double expressions evaluated in double (no x87 excess precision)"
#endif

namespace crossblock {
namespace {

static_assert(std::numeric_limits<double>::is_iec559, "IEEE-754 doubles required");
static_assert(std::numeric_limits<double>::radix == 2 && std::numeric_limits<double>::digits == 53,
              "binary64 doubles required");

// ---------------------------------------------------------------------------------------------
// Filter error bounds.
//
// Model: each +, - or * on doubles (fused into an FMA or not) returns the exact result times
// (1 + d) with |d| <= u = 2^-53; a product that lands in the subnormal range may in addition be off
// by at most eta = 2^-1075 (a sum landing there is exact). Ignore eta for now.
//
// Expand the determinant into monomials m_i, each a product of exact coordinate differences.
// Every rounding a monomial passes through multiplies it by one (1 + d), so the computed value is
// sum m_i (1 + t_i) with |t_i| <= g_k = k u / (1 - k u), where k counts the roundings on the
// monomial's way (both operands' counts plus one at a product; FMA only removes roundings). Hence
//     |computed - exact| <= g_k * sum |m_i|.
// The "permanent" (same expression with every term made non-negative) suffers the same k roundings
// and no cancellation, so permanent >= (1 - g_k) sum |m_i|, and errbound = fl(fl(C * permanent) +
// guard) >= C (1 - g_k)(1 - u)^2 sum |m_i|. Choosing
//     C >= g_k / ((1 - g_k)(1 - u)^2) = k u / ((1 - 2 k u)(1 - u)^2)
//        = k u + (2k^2 + 2k) u^2 + O(u^3)
// makes errbound >= |computed - exact|, so |computed| > errbound proves the sign.
//   orient2d: (ax-cx) and (by-cy) rounded (1 each), their product (1), the final difference (1):
//             k = 4, need 4u + 40u^2 + O(u^3); we use 4u + 64u^2.
//   incircle: a lift dx*dx + dy*dy and a cross product dx*ey - ex*dy both reach k = 4, their
//             product 4 + 4 + 1 = 9, at most two more additions: k = 11, need 11u + 264u^2 +
//             O(u^3); we use 11u + 512u^2.
// Underflow (eta): in orient2d the two products add at most 2 eta (1 + u) plus eta lost if C *
// permanent underflows, far below the guard 2^-1022. In incircle an eta in a degree-2 product is
// later multiplied by a lift or a cross product, so the extra error is below
// 4 eta (1 + sum of lifts + sum of cross-product magnitudes); the guard 2^-1022 times that sum
// covers it with room to spare. The guard is a normal number so the hot path never touches
// subnormals; it only matters for inputs whose products are near the underflow threshold.
// Overflow: an inf or NaN anywhere makes errbound inf or NaN, the comparison fails, and the exact
// stage (which rescales) takes over.
constexpr double kEpsilon = 0x1p-53;
constexpr double kOrientErrBound = (4.0 + 64.0 * kEpsilon) * kEpsilon;
constexpr double kIncircleErrBound = (11.0 + 512.0 * kEpsilon) * kEpsilon;
constexpr double kUnderflowGuard = 0x1p-1022;

// ---------------------------------------------------------------------------------------------
// Exact-stage rescaling.
//
// The expansion arithmetic is exact as long as no intermediate overflows and every exact partial
// product is a multiple of 2^-1074 (then its rounding error is representable, even as a
// subnormal). A double of magnitude >= 2^m is a multiple of 2^(m-52), so:
//   orient2d: with all |coordinates| < 2^500, differences < 2^501, products < 2^1002: no overflow;
//             nonzero |coordinates| >= 2^-485 are multiples of 2^-537, products of 2^-1074.
//   incircle: with all |coordinates| < 2^250, differences < 2^251, degree-4 terms < 2^1006;
//             nonzero |coordinates| >= 2^-216 are multiples of 2^-268, degree-4 terms of 2^-1072.
// Inputs outside those windows are multiplied by 2^s (exact, and the sign of a homogeneous
// determinant does not change) so that the largest coordinate lands just under the upper limit.
constexpr double kOrientMaxMagnitude = 0x1p500;
constexpr double kOrientMinMagnitude = 0x1p-485;
constexpr int kOrientTargetExponent = 499;
constexpr double kIncircleMaxMagnitude = 0x1p250;
constexpr double kIncircleMinMagnitude = 0x1p-216;
constexpr int kIncircleTargetExponent = 249;

// Longest expansion compress() is asked to shrink (a lift or a cross product in incircle).
constexpr int kMaxCompress = 16;

// ---------------------------------------------------------------------------------------------
// Error-free transformations.

// s = fl(a + b) and e = (a + b) - s exactly (Knuth's branch-free two-sum; no ordering needed).
inline void two_sum(double a, double b, double& s, double& e) {
    s = a + b;
    const double b_part = s - a;
    const double a_part = s - b_part;
    e = (a - a_part) + (b - b_part);
}

// p = fl(a * b) and e = a * b - p exactly. std::fma rounds once, so e is the exact residual whether
// or not the compiler contracts elsewhere; without hardware FMA the library call is still exact.
inline void two_product(double a, double b, double& p, double& e) {
    p = a * b;
    e = std::fma(a, b, -p);
}

// ---------------------------------------------------------------------------------------------
// Expansions: arrays of doubles, nonoverlapping, in increasing magnitude, zeros removed (an empty
// expansion is zero). Because each component is larger than the sum of all smaller ones, the last
// component carries the sign of the exact sum. Outputs must not alias inputs.

// a - b as an expansion of at most 2 components.
int difference(double a, double b, double* h) {
    double hi = 0.0;
    double lo = 0.0;
    two_sum(a, -b, hi, lo);
    int n = 0;
    if (lo != 0.0) h[n++] = lo;
    if (hi != 0.0) h[n++] = hi;
    return n;
}

// Takes the smaller-magnitude head of e[i..] and f[j..] (one of them must be non-empty).
inline double take_smaller(const double* e, int elen, int& i, const double* f, int flen, int& j) {
    if (j == flen || (i < elen && std::fabs(e[i]) < std::fabs(f[j]))) return e[i++];
    return f[j++];
}

// e + f, at most elen + flen components. Merging by magnitude before the two-sum sweep is what
// keeps the output nonoverlapping (with round-to-nearest-even, as Priest and Shewchuk showed); the
// sum is exact regardless, because every step is an error-free transformation.
int expansion_sum(const double* e, int elen, const double* f, int flen, double* h) {
    if (elen + flen == 0) return 0;
    int i = 0;
    int j = 0;
    int n = 0;
    // Starting from the first component (not from 0) also keeps the output length within
    // elen + flen when, against the rescaling's design, an inf or NaN ever got here.
    double q = take_smaller(e, elen, i, f, flen, j);
    while (i < elen || j < flen) {
        const double g = take_smaller(e, elen, i, f, flen, j);
        double s = 0.0;
        double err = 0.0;
        two_sum(q, g, s, err);
        if (err != 0.0) h[n++] = err;
        q = s;
    }
    if (q != 0.0) h[n++] = q;
    return n;
}

// e * b, at most 2 * elen components: each component's exact product is folded into a running sum,
// low parts first so the emitted pieces come out in increasing magnitude.
int scale_expansion(const double* e, int elen, double b, double* h) {
    if (elen == 0 || b == 0.0) return 0;
    int n = 0;
    double q = 0.0;
    double low = 0.0;
    two_product(e[0], b, q, low);
    if (low != 0.0) h[n++] = low;
    for (int i = 1; i < elen; ++i) {
        double p_hi = 0.0;
        double p_lo = 0.0;
        two_product(e[i], b, p_hi, p_lo);
        double s = 0.0;
        double err = 0.0;
        two_sum(q, p_lo, s, err);
        if (err != 0.0) h[n++] = err;
        two_sum(p_hi, s, q, err);
        if (err != 0.0) h[n++] = err;
    }
    if (q != 0.0) h[n++] = q;
    return n;
}

// e * f, by scaling e by each component of f and accumulating. The capacities size the stack
// buffers: e has at most kMaxE components, f at most kMaxF, and h must hold 2 * kMaxE * kMaxF.
template <int kMaxE, int kMaxF>
int expansion_product(const double* e, int elen, const double* f, int flen, double* h) {
    assert(elen <= kMaxE && flen <= kMaxF);
    double partial[2 * kMaxE];
    double scratch[2 * kMaxE * kMaxF];
    if (flen == 0) return 0;
    double* acc = h;
    double* spare = scratch;
    int acc_len = scale_expansion(e, elen, f[0], acc);
    for (int j = 1; j < flen; ++j) {
        const int partial_len = scale_expansion(e, elen, f[j], partial);
        const int sum_len = expansion_sum(acc, acc_len, partial, partial_len, spare);
        std::swap(acc, spare);
        acc_len = sum_len;
    }
    if (acc != h) {
        for (int k = 0; k < acc_len; ++k) h[k] = acc[k];
    }
    return acc_len;
}

// The same value in as few components as the bits allow: a top-down sweep carries each partial sum
// downwards and keeps only pieces that did not fit, then a bottom-up sweep re-merges neighbours
// (the compression idea from Priest's and Shewchuk's work). Exact, since it is made only of
// two-sums; it matters because the exact in-circle multiplies expansions, at a cost quadratic in
// their lengths, and zero elimination alone leaves many small components.
int compress(const double* e, int elen, double* h) {
    if (elen == 0) return 0;
    double g[kMaxCompress];
    assert(elen <= kMaxCompress);
    int bottom = elen - 1;
    double q = e[elen - 1];
    for (int i = elen - 2; i >= 0; --i) {
        double s = 0.0;
        double err = 0.0;
        two_sum(q, e[i], s, err);
        if (err != 0.0) {
            g[bottom--] = s;
            q = err;
        } else {
            q = s;
        }
    }
    g[bottom] = q;
    int n = 0;
    q = g[bottom];
    for (int i = bottom + 1; i < elen; ++i) {
        double s = 0.0;
        double err = 0.0;
        two_sum(g[i], q, s, err);
        if (err != 0.0) h[n++] = err;
        q = s;
    }
    if (q != 0.0) h[n++] = q;
    return n;
}

void negate(double* e, int elen) {
    for (int i = 0; i < elen; ++i) e[i] = -e[i];
}

// A double close to the expansion's value with the same sign: summing upwards is accurate, but
// rounding could in principle cancel to zero or flip when the top component is a power of two,
// in which case the top component itself is a fine approximation.
double estimate(const double* e, int elen) {
    if (elen == 0) return 0.0;
    double sum = 0.0;
    for (int i = 0; i < elen; ++i) sum += e[i];
    const double top = e[elen - 1];
    if (sum == 0.0 || (sum > 0.0) != (top > 0.0)) return top;
    return sum;
}

// ---------------------------------------------------------------------------------------------
// Rescaling helpers.

template <std::size_t N>
bool all_finite(const double (&v)[N]) {
    for (double x : v) {
        if (!std::isfinite(x)) return false;
    }
    return true;
}

// The power of two to multiply every coordinate by so that the exact stage is exact (see the
// window comment above); 0 when the input already sits inside the window.
template <std::size_t N>
int rescale_exponent(const double (&v)[N], double max_magnitude, double min_magnitude,
                     int target_exponent) {
    double largest = 0.0;
    double smallest = std::numeric_limits<double>::infinity();
    for (double x : v) {
        const double m = std::fabs(x);
        if (m > largest) largest = m;
        if (m != 0.0 && m < smallest) smallest = m;
    }
    if (largest < max_magnitude && smallest >= min_magnitude) return 0;  // all-zero lands here too
    return target_exponent - std::ilogb(largest);
}

// Undo a rescale of the determinant by 2^exponent without letting the sign information vanish:
// a nonzero result never becomes 0, and never becomes infinite.
double unscale(double value, int exponent) {
    if (exponent == 0 || value == 0.0) return value;
    const double r = std::ldexp(value, exponent);
    if (r == 0.0) return std::copysign(std::numeric_limits<double>::denorm_min(), value);
    if (std::isinf(r)) return std::copysign(std::numeric_limits<double>::max(), value);
    return r;
}

// ---------------------------------------------------------------------------------------------
// Exact stages. Kept out of line and marked cold so the filters' fast path stays a short straight
// run of code. Worst-case stack use of incircle_exact is about 34 KB (fixed arrays, no heap).

#if defined(__GNUC__) || defined(__clang__)
#define CROSSBLOCK_PREDICATES_COLD __attribute__((noinline, cold))
#else
#define CROSSBLOCK_PREDICATES_COLD
#endif

CROSSBLOCK_PREDICATES_COLD double orient2d_exact(Vec2 a, Vec2 b, Vec2 c, double filtered) {
    const double coords[6] = {a.x, a.y, b.x, b.y, c.x, c.y};
    if (!all_finite(coords)) return filtered;
    const int shift =
        rescale_exponent(coords, kOrientMaxMagnitude, kOrientMinMagnitude, kOrientTargetExponent);
    if (shift != 0) {
        a = {std::ldexp(a.x, shift), std::ldexp(a.y, shift)};
        b = {std::ldexp(b.x, shift), std::ldexp(b.y, shift)};
        c = {std::ldexp(c.x, shift), std::ldexp(c.y, shift)};
    }

    // (a - c) x (b - c) with each difference held exactly as a 2-component expansion.
    double acx[2];
    double acy[2];
    double bcx[2];
    double bcy[2];
    const int acx_len = difference(a.x, c.x, acx);
    const int acy_len = difference(a.y, c.y, acy);
    const int bcx_len = difference(b.x, c.x, bcx);
    const int bcy_len = difference(b.y, c.y, bcy);

    double left[8];
    double right[8];
    const int left_len = expansion_product<2, 2>(acx, acx_len, bcy, bcy_len, left);
    const int right_len = expansion_product<2, 2>(acy, acy_len, bcx, bcx_len, right);
    negate(right, right_len);

    double det[16];
    const int det_len = expansion_sum(left, left_len, right, right_len, det);
    return unscale(estimate(det, det_len), -2 * shift);
}

// One row's contribution, lift(p) * (q x r), with p, q, r the exact differences to d.
// Sizes: differences 2, products of two differences 8, lift and cross product 16, term 512.
int incircle_term(const double* px, int px_len, const double* py, int py_len, const double* qx,
                  int qx_len, const double* qy, int qy_len, const double* rx, int rx_len,
                  const double* ry, int ry_len, double* term) {
    double xx[8];
    double yy[8];
    const int xx_len = expansion_product<2, 2>(px, px_len, px, px_len, xx);
    const int yy_len = expansion_product<2, 2>(py, py_len, py, py_len, yy);
    double lift_raw[16];
    double lift[16];
    const int lift_raw_len = expansion_sum(xx, xx_len, yy, yy_len, lift_raw);
    const int lift_len = compress(lift_raw, lift_raw_len, lift);

    double qr[8];
    double rq[8];
    const int qr_len = expansion_product<2, 2>(qx, qx_len, ry, ry_len, qr);
    const int rq_len = expansion_product<2, 2>(rx, rx_len, qy, qy_len, rq);
    negate(rq, rq_len);
    double cross_raw[16];
    double cross[16];
    const int cross_raw_len = expansion_sum(qr, qr_len, rq, rq_len, cross_raw);
    const int cross_len = compress(cross_raw, cross_raw_len, cross);

    // The work grows with the square of the second operand's length, so loop over the shorter.
    if (lift_len <= cross_len) {
        return expansion_product<16, 16>(cross, cross_len, lift, lift_len, term);
    }
    return expansion_product<16, 16>(lift, lift_len, cross, cross_len, term);
}

CROSSBLOCK_PREDICATES_COLD double incircle_exact(Vec2 a, Vec2 b, Vec2 c, Vec2 d, double filtered) {
    const double coords[8] = {a.x, a.y, b.x, b.y, c.x, c.y, d.x, d.y};
    if (!all_finite(coords)) return filtered;
    const int shift = rescale_exponent(coords, kIncircleMaxMagnitude, kIncircleMinMagnitude,
                                       kIncircleTargetExponent);
    if (shift != 0) {
        a = {std::ldexp(a.x, shift), std::ldexp(a.y, shift)};
        b = {std::ldexp(b.x, shift), std::ldexp(b.y, shift)};
        c = {std::ldexp(c.x, shift), std::ldexp(c.y, shift)};
        d = {std::ldexp(d.x, shift), std::ldexp(d.y, shift)};
    }

    double adx[2];
    double ady[2];
    double bdx[2];
    double bdy[2];
    double cdx[2];
    double cdy[2];
    const int adx_len = difference(a.x, d.x, adx);
    const int ady_len = difference(a.y, d.y, ady);
    const int bdx_len = difference(b.x, d.x, bdx);
    const int bdy_len = difference(b.y, d.y, bdy);
    const int cdx_len = difference(c.x, d.x, cdx);
    const int cdy_len = difference(c.y, d.y, cdy);

    // det = lift(a) (b x c) + lift(b) (c x a) + lift(c) (a x b), relative to d.
    double term[512];
    double first[512];
    const int first_len = incircle_term(adx, adx_len, ady, ady_len, bdx, bdx_len, bdy, bdy_len, cdx,
                                        cdx_len, cdy, cdy_len, first);
    const int second_len = incircle_term(bdx, bdx_len, bdy, bdy_len, cdx, cdx_len, cdy, cdy_len,
                                         adx, adx_len, ady, ady_len, term);
    double two[1024];
    const int two_len = expansion_sum(first, first_len, term, second_len, two);
    const int third_len = incircle_term(cdx, cdx_len, cdy, cdy_len, adx, adx_len, ady, ady_len, bdx,
                                        bdx_len, bdy, bdy_len, term);
    double det[1536];
    const int det_len = expansion_sum(two, two_len, term, third_len, det);
    return unscale(estimate(det, det_len), -4 * shift);
}

#undef CROSSBLOCK_PREDICATES_COLD

int sign_of(double value) { return (value > 0.0) - (value < 0.0); }

}  // namespace

double orient2d(Vec2 a, Vec2 b, Vec2 c) {
    const Vec2 ac = a - c;
    const Vec2 bc = b - c;
    const double left = ac.x * bc.y;
    const double right = ac.y * bc.x;
    const double det = left - right;
    const double errbound =
        kOrientErrBound * (std::fabs(left) + std::fabs(right)) + kUnderflowGuard;
    // One well-predicted comparison (testing det > errbound and -det > errbound separately costs a
    // coin-flip branch); a NaN det or errbound compares false and falls through to the exact stage.
    if (std::fabs(det) > errbound) return det;
    return orient2d_exact(a, b, c, det);
}

double incircle(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
    const Vec2 ad = a - d;
    const Vec2 bd = b - d;
    const Vec2 cd = c - d;

    const double b_cross_c_pos = bd.x * cd.y;
    const double b_cross_c_neg = cd.x * bd.y;
    const double c_cross_a_pos = cd.x * ad.y;
    const double c_cross_a_neg = ad.x * cd.y;
    const double a_cross_b_pos = ad.x * bd.y;
    const double a_cross_b_neg = bd.x * ad.y;

    const double a_lift = ad.x * ad.x + ad.y * ad.y;
    const double b_lift = bd.x * bd.x + bd.y * bd.y;
    const double c_lift = cd.x * cd.x + cd.y * cd.y;

    const double det = a_lift * (b_cross_c_pos - b_cross_c_neg) +
                       b_lift * (c_cross_a_pos - c_cross_a_neg) +
                       c_lift * (a_cross_b_pos - a_cross_b_neg);

    const double a_mag = std::fabs(b_cross_c_pos) + std::fabs(b_cross_c_neg);
    const double b_mag = std::fabs(c_cross_a_pos) + std::fabs(c_cross_a_neg);
    const double c_mag = std::fabs(a_cross_b_pos) + std::fabs(a_cross_b_neg);
    const double permanent = a_lift * a_mag + b_lift * b_mag + c_lift * c_mag;
    const double guard =
        kUnderflowGuard * (((1.0 + a_lift) + (b_lift + c_lift)) + ((a_mag + b_mag) + c_mag));
    const double errbound = kIncircleErrBound * permanent + guard;
    if (std::fabs(det) > errbound) return det;
    return incircle_exact(a, b, c, d, det);
}

int orient2d_sign(Vec2 a, Vec2 b, Vec2 c) { return sign_of(orient2d(a, b, c)); }

int incircle_sign(Vec2 a, Vec2 b, Vec2 c, Vec2 d) { return sign_of(incircle(a, b, c, d)); }

}  // namespace crossblock
