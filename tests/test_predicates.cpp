// Property tests for the exact-sign predicates against an independent big-integer reference.
#include "core/predicates.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

using crossblock::incircle;
using crossblock::incircle_sign;
using crossblock::orient2d;
using crossblock::orient2d_sign;
using crossblock::Vec2;

namespace {

// ---------------------------------------------------------------------------------------------
// Exact reference: every finite double is an integer times a power of two, so after choosing the
// smallest such power among the inputs each coordinate becomes an exact (big) integer and the
// determinants are plain integer polynomials. Nothing here shares code with the predicates.

class BigInt {
public:
    BigInt() = default;

    // x * 2^-base_exponent as an integer; base_exponent must not exceed lsb_exponent(x).
    static BigInt from_double(double x, int base_exponent) {
        BigInt r;
        if (x == 0.0) return r;
        int exponent = 0;
        const double fraction = std::frexp(std::fabs(x), &exponent);  // |x| = fraction * 2^exponent
        const auto mantissa = static_cast<std::uint64_t>(std::ldexp(fraction, 53));
        const int shift = exponent - 53 - base_exponent;
        if (shift < 0) throw std::logic_error("BigInt::from_double: base exponent too large");
        const int limb_shift = shift / 32;
        const int bit_shift = shift % 32;
        r.mag_.assign(static_cast<std::size_t>(limb_shift), 0u);
        // mantissa < 2^53 shifted by < 32 bits spans at most three limbs.
        const std::uint64_t low = mantissa << bit_shift;
        const std::uint64_t high = bit_shift == 0 ? 0 : mantissa >> (64 - bit_shift);
        r.mag_.push_back(static_cast<std::uint32_t>(low));
        r.mag_.push_back(static_cast<std::uint32_t>(low >> 32));
        r.mag_.push_back(static_cast<std::uint32_t>(high));
        r.negative_ = x < 0.0;
        r.trim();
        return r;
    }

    int sign() const { return mag_.empty() ? 0 : (negative_ ? -1 : 1); }

    friend BigInt operator+(const BigInt& a, const BigInt& b) {
        BigInt r;
        if (a.negative_ == b.negative_) {
            r.mag_ = add_magnitudes(a.mag_, b.mag_);
            r.negative_ = a.negative_;
        } else {
            const int order = compare_magnitudes(a.mag_, b.mag_);
            if (order == 0) return r;
            if (order > 0) {
                r.mag_ = subtract_magnitudes(a.mag_, b.mag_);
                r.negative_ = a.negative_;
            } else {
                r.mag_ = subtract_magnitudes(b.mag_, a.mag_);
                r.negative_ = b.negative_;
            }
        }
        r.trim();
        return r;
    }

    friend BigInt operator-(const BigInt& a, const BigInt& b) {
        BigInt negated = b;
        negated.negative_ = !b.negative_;
        negated.trim();
        return a + negated;
    }

    friend BigInt operator*(const BigInt& a, const BigInt& b) {
        BigInt r;
        if (a.mag_.empty() || b.mag_.empty()) return r;
        std::vector<std::uint64_t> acc(a.mag_.size() + b.mag_.size() + 1, 0);
        for (std::size_t i = 0; i < a.mag_.size(); ++i) {
            std::uint64_t carry = 0;
            for (std::size_t j = 0; j < b.mag_.size(); ++j) {
                const std::uint64_t t =
                    acc[i + j] + static_cast<std::uint64_t>(a.mag_[i]) * b.mag_[j] + carry;
                acc[i + j] = t & 0xffffffffu;
                carry = t >> 32;
            }
            std::size_t k = i + b.mag_.size();
            while (carry != 0) {
                const std::uint64_t t = acc[k] + carry;
                acc[k] = t & 0xffffffffu;
                carry = t >> 32;
                ++k;
            }
        }
        r.mag_.resize(acc.size());
        for (std::size_t k = 0; k < acc.size(); ++k) r.mag_[k] = static_cast<std::uint32_t>(acc[k]);
        r.negative_ = a.negative_ != b.negative_;
        r.trim();
        return r;
    }

private:
    using Limbs = std::vector<std::uint32_t>;

    void trim() {
        while (!mag_.empty() && mag_.back() == 0) mag_.pop_back();
        if (mag_.empty()) negative_ = false;
    }

    static int compare_magnitudes(const Limbs& a, const Limbs& b) {
        if (a.size() != b.size()) return a.size() < b.size() ? -1 : 1;
        for (std::size_t i = a.size(); i-- > 0;) {
            if (a[i] != b[i]) return a[i] < b[i] ? -1 : 1;
        }
        return 0;
    }

    static Limbs add_magnitudes(const Limbs& a, const Limbs& b) {
        Limbs r(std::max(a.size(), b.size()) + 1, 0);
        std::uint64_t carry = 0;
        for (std::size_t i = 0; i < r.size(); ++i) {
            const std::uint64_t t = carry + (i < a.size() ? a[i] : 0u) + (i < b.size() ? b[i] : 0u);
            r[i] = static_cast<std::uint32_t>(t);
            carry = t >> 32;
        }
        return r;
    }

    // |a| - |b| for |a| >= |b|.
    static Limbs subtract_magnitudes(const Limbs& a, const Limbs& b) {
        Limbs r(a.size(), 0);
        std::int64_t borrow = 0;
        for (std::size_t i = 0; i < a.size(); ++i) {
            std::int64_t t = static_cast<std::int64_t>(a[i]) - borrow -
                             static_cast<std::int64_t>(i < b.size() ? b[i] : 0u);
            borrow = t < 0 ? 1 : 0;
            if (t < 0) t += (std::int64_t{1} << 32);
            r[i] = static_cast<std::uint32_t>(t);
        }
        return r;
    }

    bool negative_ = false;
    Limbs mag_;
};

// Exponent of the last bit of the 53-bit integer mantissa: |x| = m * 2^lsb_exponent(x).
int lsb_exponent(double x) {
    int exponent = 0;
    std::frexp(x, &exponent);
    return exponent - 53;
}

template <std::size_t N>
std::array<BigInt, N> to_exact(const std::array<double, N>& v) {
    int base = std::numeric_limits<int>::max();
    for (double x : v) {
        if (x != 0.0) base = std::min(base, lsb_exponent(x));
    }
    if (base == std::numeric_limits<int>::max()) base = 0;
    std::array<BigInt, N> r;
    for (std::size_t i = 0; i < N; ++i) r[i] = BigInt::from_double(v[i], base);
    return r;
}

int reference_orient(Vec2 a, Vec2 b, Vec2 c) {
    const auto v = to_exact(std::array<double, 6>{a.x, a.y, b.x, b.y, c.x, c.y});
    const BigInt acx = v[0] - v[4];
    const BigInt acy = v[1] - v[5];
    const BigInt bcx = v[2] - v[4];
    const BigInt bcy = v[3] - v[5];
    return (acx * bcy - acy * bcx).sign();
}

int reference_incircle(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
    const auto v = to_exact(std::array<double, 8>{a.x, a.y, b.x, b.y, c.x, c.y, d.x, d.y});
    const BigInt adx = v[0] - v[6];
    const BigInt ady = v[1] - v[7];
    const BigInt bdx = v[2] - v[6];
    const BigInt bdy = v[3] - v[7];
    const BigInt cdx = v[4] - v[6];
    const BigInt cdy = v[5] - v[7];
    const BigInt alift = adx * adx + ady * ady;
    const BigInt blift = bdx * bdx + bdy * bdy;
    const BigInt clift = cdx * cdx + cdy * cdy;
    const BigInt det = alift * (bdx * cdy - cdx * bdy) + blift * (cdx * ady - adx * cdy) +
                       clift * (adx * bdy - bdx * ady);
    return det.sign();
}

// ---------------------------------------------------------------------------------------------
// Deterministic randomness (std distributions are not specified bit-for-bit across libraries).

class Rng {
public:
    explicit Rng(std::uint64_t seed) : engine_(seed) {}
    double unit() { return static_cast<double>(engine_() >> 11) * 0x1p-53; }  // [0, 1)
    double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
    std::int64_t integer(std::int64_t lo, std::int64_t hi) {  // [lo, hi]
        return lo + static_cast<std::int64_t>(engine_() % static_cast<std::uint64_t>(hi - lo + 1));
    }
    Vec2 point(double lo, double hi) { return {uniform(lo, hi), uniform(lo, hi)}; }

private:
    std::mt19937_64 engine_;
};

double up(double x) { return std::nextafter(x, std::numeric_limits<double>::infinity()); }
double down(double x) { return std::nextafter(x, -std::numeric_limits<double>::infinity()); }

// The point itself and its eight one-ulp neighbours.
std::array<Vec2, 9> ulp_neighbourhood(Vec2 p) {
    const double xs[3] = {down(p.x), p.x, up(p.x)};
    const double ys[3] = {down(p.y), p.y, up(p.y)};
    std::array<Vec2, 9> r;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) r[static_cast<std::size_t>(3 * i + j)] = {xs[i], ys[j]};
    }
    return r;
}

Vec2 scaled(Vec2 p, double s) { return {p.x * s, p.y * s}; }

std::string describe(std::initializer_list<Vec2> points) {
    std::ostringstream out;
    out << std::hexfloat;
    for (Vec2 p : points) out << "(" << p.x << ", " << p.y << ") ";
    return out.str();
}

// Counts cases and keeps the first failure, so a broken predicate reports one readable case
// instead of thousands.
struct Tally {
    int cases = 0;
    int failures = 0;
    std::string first_failure;

    void record(bool ok, const std::string& what) {
        ++cases;
        if (!ok && failures++ == 0) first_failure = what;
    }
};

// One orientation case: exact reference, consistency of value and _sign, and the permutation
// rules (antisymmetric under a swap, invariant under a cyclic shift).
bool finite(std::initializer_list<Vec2> points) {
    for (Vec2 p : points) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y)) return false;
    }
    return true;
}

void check_orient(Tally& t, Vec2 a, Vec2 b, Vec2 c) {
    if (!finite({a, b, c})) FAIL("generator bug, non-finite input " << describe({a, b, c}));
    const int want = reference_orient(a, b, c);
    const int got = orient2d_sign(a, b, c);
    const double value = orient2d(a, b, c);
    const bool ok = got == want && (value > 0) - (value < 0) == want &&
                    orient2d_sign(b, a, c) == -want && orient2d_sign(a, c, b) == -want &&
                    orient2d_sign(b, c, a) == want && orient2d_sign(c, a, b) == want;
    if (!ok) {
        t.record(false, "orient2d " + describe({a, b, c}) + " want " + std::to_string(want) +
                            " got " + std::to_string(got));
    } else {
        t.record(true, {});
    }
}

// One in-circle case: exact reference, value/_sign consistency, invariance under a cyclic shift of
// a, b, c, and sign flips under swapping two of a, b, c or swapping d with one of them (the lifted
// 4x4 determinant is alternating in its rows).
void check_incircle(Tally& t, Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
    if (!finite({a, b, c, d})) FAIL("generator bug, non-finite input " << describe({a, b, c, d}));
    const int want = reference_incircle(a, b, c, d);
    const int got = incircle_sign(a, b, c, d);
    const double value = incircle(a, b, c, d);
    const bool ok = got == want && (value > 0) - (value < 0) == want &&
                    incircle_sign(b, c, a, d) == want && incircle_sign(c, a, b, d) == want &&
                    incircle_sign(b, a, c, d) == -want && incircle_sign(a, c, b, d) == -want &&
                    incircle_sign(d, b, c, a) == -want;
    if (!ok) {
        t.record(false, "incircle " + describe({a, b, c, d}) + " want " + std::to_string(want) +
                            " got " + std::to_string(got));
    } else {
        t.record(true, {});
    }
}

void require_clean(const Tally& t, int min_cases) {
    INFO(t.first_failure);
    CHECK(t.failures == 0);
    CHECK(t.cases >= min_cases);
}

// Scales covering the ordinary range, huge and tiny magnitudes (decimal and power-of-two, up to
// coordinates whose differences overflow and down to subnormals).
// Point generators keep unit-space coordinates within 2 in magnitude, so 7e307 is the largest
// scale that stays finite.
const double kScales[] = {1.0,   1e-150, 1e150, 1e300,     1e-300, 0x1p1020,
                          7e307, 1e-75,  1e75,  0x1p-1040, 1e-200, 1e200};

}  // namespace

TEST_CASE("orient2d matches the exact reference on random and small-integer points") {
    Rng rng(0x5eed0001);
    Tally t;
    for (int i = 0; i < 2000; ++i) {
        check_orient(t, rng.point(-1, 1), rng.point(-1, 1), rng.point(-1, 1));
    }
    int zeros = 0;
    for (int i = 0; i < 2000; ++i) {
        auto small = [&] {
            return Vec2{static_cast<double>(rng.integer(-4, 4)),
                        static_cast<double>(rng.integer(-4, 4))};
        };
        const Vec2 a = small();
        const Vec2 b = small();
        const Vec2 c = small();
        zeros += reference_orient(a, b, c) == 0;
        check_orient(t, a, b, c);
    }
    require_clean(t, 4000);
    CHECK(zeros > 100);  // the integer family really exercises exact collinearity
}

TEST_CASE("orient2d on points collinear to the last bit, perturbed by one ulp, at many scales") {
    Rng rng(0x5eed0002);
    Tally t;
    int zeros = 0;
    for (double scale : kScales) {
        for (int i = 0; i < 60; ++i) {
            // Build in unit space (so b - a cannot overflow), then scale the points. One time in
            // three use a dyadic grid and a dyadic parameter, which makes c exactly collinear.
            const bool dyadic = i % 3 == 0;
            auto coordinate = [&] {
                return dyadic ? std::ldexp(double(rng.integer(-(1 << 18), 1 << 18)), -20)
                              : rng.uniform(-0.25, 0.25);
            };
            const Vec2 a0 = {coordinate(), coordinate()};
            const Vec2 b0 = {coordinate(), coordinate()};
            const double dyadic_params[] = {-1.0, 0.25, 0.5, 2.0, 3.0};
            const double s = dyadic ? dyadic_params[rng.integer(0, 4)] : rng.uniform(-1.5, 2.5);
            const Vec2 c0 = {a0.x + s * (b0.x - a0.x), a0.y + s * (b0.y - a0.y)};
            const Vec2 a = scaled(a0, scale);
            const Vec2 b = scaled(b0, scale);
            for (Vec2 c : ulp_neighbourhood(scaled(c0, scale))) {
                zeros += reference_orient(a, b, c) == 0;
                check_orient(t, a, b, c);
            }
        }
    }
    require_clean(t, 6000);
    CHECK(zeros > 0);
}

TEST_CASE("orient2d on a one-ulp grid near the line through (12,12) and (24,24)") {
    Tally t;
    int signs[3] = {0, 0, 0};
    const double ulp = std::nextafter(0.5, 1.0) - 0.5;
    for (int i = 0; i < 64; ++i) {
        for (int j = 0; j < 64; ++j) {
            const Vec2 p = {0.5 + i * ulp, 0.5 + j * ulp};
            const Vec2 q = {12.0, 12.0};
            const Vec2 r = {24.0, 24.0};
            ++signs[orient2d_sign(p, q, r) + 1];
            check_orient(t, p, q, r);
        }
    }
    require_clean(t, 4096);
    CHECK(signs[0] > 0);
    CHECK(signs[1] == 64);  // exactly the diagonal i == j is collinear
    CHECK(signs[2] > 0);
}

TEST_CASE("orient2d with large offsets and differences only in the low bits") {
    Rng rng(0x5eed0003);
    Tally t;
    const double offsets[] = {1e6, -3.75e6, 1e15, 0x1p52};
    for (double offset : offsets) {
        const double ulp = std::nextafter(offset, 2 * offset) - offset;
        for (int i = 0; i < 400; ++i) {
            // Points on an integer grid in units of the offset's ulp: often exactly collinear.
            auto near = [&] {
                return Vec2{offset + ulp * static_cast<double>(rng.integer(-6, 6)),
                            offset + ulp * static_cast<double>(rng.integer(-6, 6))};
            };
            check_orient(t, near(), near(), near());
            // And 1e6 + tiny, with tiny far below the offset's ulp scale for one coordinate.
            const Vec2 a = {offset + rng.uniform(-1e-6, 1e-6) * std::fabs(offset), offset};
            const Vec2 b = {offset, offset + rng.uniform(-1e-6, 1e-6) * std::fabs(offset)};
            const Vec2 c = {a.x + 0.5 * (b.x - a.x), a.y + 0.5 * (b.y - a.y)};
            for (Vec2 cc : ulp_neighbourhood(c)) check_orient(t, a, b, cc);
        }
    }
    require_clean(t, 16000);
}

TEST_CASE("orient2d across a wide spread of magnitudes") {
    Rng rng(0x5eed0004);
    Tally t;
    auto wild = [&] {
        const double m = std::pow(10.0, rng.uniform(-140, 140));
        return (rng.unit() < 0.5 ? -m : m) * (rng.unit() < 0.1 ? 0.0 : 1.0);
    };
    for (int i = 0; i < 800; ++i) {
        const Vec2 a = {wild(), wild()};
        const Vec2 b = {wild(), wild()};
        check_orient(t, a, b, {wild(), wild()});
        const Vec2 c = {a.x + 0.25 * (b.x - a.x), a.y + 0.25 * (b.y - a.y)};
        for (Vec2 cc : ulp_neighbourhood(c)) check_orient(t, a, b, cc);
    }
    require_clean(t, 8000);
}

TEST_CASE("incircle matches the exact reference on random and small-integer points") {
    Rng rng(0x5eed0005);
    Tally t;
    for (int i = 0; i < 2000; ++i) {
        check_incircle(t, rng.point(-1, 1), rng.point(-1, 1), rng.point(-1, 1), rng.point(-1, 1));
    }
    int zeros = 0;
    for (int i = 0; i < 2000; ++i) {
        auto small = [&] {
            return Vec2{static_cast<double>(rng.integer(-3, 3)),
                        static_cast<double>(rng.integer(-3, 3))};
        };
        const Vec2 a = small();
        const Vec2 b = small();
        const Vec2 c = small();
        const Vec2 d = small();
        zeros += reference_incircle(a, b, c, d) == 0;
        check_incircle(t, a, b, c, d);
    }
    require_clean(t, 4000);
    CHECK(zeros > 100);
}

TEST_CASE("incircle on cocircular lattice points and their one-ulp perturbations") {
    // All integer points on x^2 + y^2 = 65^2 (65 = 5 * 13 has many representations).
    std::vector<Vec2> circle;
    for (int x = -65; x <= 65; ++x) {
        for (int y = -65; y <= 65; ++y) {
            if (x * x + y * y == 65 * 65) circle.push_back({double(x), double(y)});
        }
    }
    REQUIRE(circle.size() >= 30);
    Rng rng(0x5eed0006);
    Tally t;
    int exact_zero_cases = 0;
    int exact_zero_ok = 0;
    const double pow2_scales[] = {1.0, 0x1p-600, 0x1p-1060, 0x1p600, 0x1p1010, 0x1p-30};
    for (double scale : pow2_scales) {
        for (int i = 0; i < 90; ++i) {
            // Shift by an integer (exact), then scale by a power of two (exact): still cocircular.
            const Vec2 shift = {double(rng.integer(-1000, 1000)), double(rng.integer(-1000, 1000))};
            Vec2 p[4];
            for (Vec2& q : p) {
                const Vec2 on =
                    circle[static_cast<std::size_t>(rng.integer(0, int(circle.size()) - 1))];
                q = scaled(on + shift, scale);
            }
            if (p[0] == p[1] || p[0] == p[2] || p[1] == p[2]) continue;
            ++exact_zero_cases;
            exact_zero_ok += incircle(p[0], p[1], p[2], p[3]) == 0.0 &&
                             reference_incircle(p[0], p[1], p[2], p[3]) == 0;
            for (Vec2 d : ulp_neighbourhood(p[3])) check_incircle(t, p[0], p[1], p[2], d);
        }
    }
    require_clean(t, 4000);
    CHECK(exact_zero_ok == exact_zero_cases);
    CHECK(exact_zero_cases > 400);
}

TEST_CASE("incircle on rectangle corners, which are always cocircular") {
    Rng rng(0x5eed0007);
    Tally t;
    for (double scale : kScales) {
        for (int i = 0; i < 40; ++i) {
            const double x0 = rng.uniform(-1, 1) * scale;
            const double x1 = rng.uniform(-1, 1) * scale;
            const double y0 = rng.uniform(-1, 1) * scale;
            const double y1 = rng.uniform(-1, 1) * scale;
            const Vec2 a = {x0, y0};
            const Vec2 b = {x1, y0};
            const Vec2 c = {x1, y1};
            CHECK(incircle_sign(a, b, c, {x0, y1}) == 0);
            for (Vec2 d : ulp_neighbourhood({x0, y1})) check_incircle(t, a, b, c, d);
        }
    }
    require_clean(t, 4000);
}

TEST_CASE("incircle on rounded points of circles at many scales and offsets") {
    Rng rng(0x5eed0008);
    Tally t;
    auto family = [&](double scale, double offset) {
        for (int i = 0; i < 30; ++i) {
            const Vec2 center = rng.point(-1, 1);
            const double radius = rng.uniform(1e-3, 1.0);
            Vec2 p[4];
            for (Vec2& q : p) {
                const double angle = rng.uniform(0, 6.283185307179586);
                q = {center.x + radius * std::cos(angle), center.y + radius * std::sin(angle)};
                q = Vec2{offset, offset} + scaled(q, scale);
            }
            for (Vec2 d : ulp_neighbourhood(p[3])) check_incircle(t, p[0], p[1], p[2], d);
        }
    };
    for (double scale : kScales) family(scale, 0.0);
    family(1e-3, 1e6);  // 1e6 + tiny: only the low bits differ
    family(1e-6, -3.75e6);
    family(1.0, 0x1p40);
    require_clean(t, 4000);
}

TEST_CASE("incircle on a one-ulp grid around a point of the circle through (0,0), (1,0), (0,1)") {
    Tally t;
    int signs[3] = {0, 0, 0};
    const double ulp = std::nextafter(1.0, 2.0) - 1.0;
    for (int i = -16; i <= 16; ++i) {
        for (int j = -16; j <= 16; ++j) {
            // 1 + i * 2^-52 is exact for these i on both sides of 1; (1, 1) is on the circle.
            const Vec2 d = {1.0 + i * ulp, 1.0 + j * ulp};
            ++signs[incircle_sign({0, 0}, {1, 0}, {0, 1}, d) + 1];
            check_incircle(t, {0, 0}, {1, 0}, {0, 1}, d);
        }
    }
    require_clean(t, 33 * 33);
    CHECK(signs[0] > 0);
    CHECK(signs[1] >= 1);
    CHECK(signs[2] > 0);
}

TEST_CASE("incircle across a wide spread of magnitudes") {
    Rng rng(0x5eed0009);
    Tally t;
    auto wild = [&] {
        const double m = std::pow(10.0, rng.uniform(-60, 60));
        return (rng.unit() < 0.5 ? -m : m) * (rng.unit() < 0.1 ? 0.0 : 1.0);
    };
    for (int i = 0; i < 100; ++i) {
        const Vec2 a = {wild(), wild()};
        const Vec2 b = {wild(), wild()};
        const Vec2 c = {wild(), wild()};
        check_incircle(t, a, b, c, {wild(), wild()});
        // The corners a, (b.x, a.y), b, (a.x, b.y) of a rectangle are cocircular; wiggle the last.
        const Vec2 d = {a.x, b.y};
        for (Vec2 dd : ulp_neighbourhood(d)) check_incircle(t, a, {b.x, a.y}, b, dd);
    }
    require_clean(t, 1000);
}

TEST_CASE("translation by exact offsets and power-of-two scaling preserve the signs") {
    Rng rng(0x5eed000a);
    int cases = 0;
    int failures = 0;
    int orient_zeros = 0;
    int circle_zeros = 0;
    std::string first;
    for (int i = 0; i < 3000; ++i) {
        auto small = [&] {
            return Vec2{double(rng.integer(-(1 << 20), 1 << 20)),
                        double(rng.integer(-(1 << 20), 1 << 20))};
        };
        Vec2 p[4] = {small(), small(), small(), small()};
        if (i % 3 == 0) {  // rectangle corners: cocircular
            p[2] = {p[1].x, p[0].y};
            p[3] = {p[0].x, p[1].y};
        } else if (i % 3 == 1) {  // p[2] on the line through p[0] and p[1]
            p[2] = {p[0].x + 2 * (p[1].x - p[0].x), p[0].y + 2 * (p[1].y - p[0].y)};
        }
        const int orient = orient2d_sign(p[0], p[1], p[2]);
        const int circle = incircle_sign(p[0], p[1], p[2], p[3]);
        orient_zeros += orient == 0;
        circle_zeros += circle == 0;
        // Shift by a power of two: integers below 2^53 stay exact.
        const double offset =
            std::ldexp(1.0, int(rng.integer(0, 31))) * (rng.unit() < 0.5 ? -1 : 1);
        Vec2 q[4];
        for (int k = 0; k < 4; ++k) q[k] = p[k] + Vec2{offset, -offset};
        // Scale by a power of two that keeps every coordinate representable exactly (|q| < 2^32).
        const double factor = std::ldexp(1.0, int(rng.integer(-1050, 990)));
        Vec2 s[4];
        for (int k = 0; k < 4; ++k) s[k] = scaled(q[k], factor);
        const bool ok = orient2d_sign(q[0], q[1], q[2]) == orient &&
                        incircle_sign(q[0], q[1], q[2], q[3]) == circle &&
                        orient2d_sign(s[0], s[1], s[2]) == orient &&
                        incircle_sign(s[0], s[1], s[2], s[3]) == circle &&
                        orient == reference_orient(p[0], p[1], p[2]) &&
                        circle == reference_incircle(p[0], p[1], p[2], p[3]);
        ++cases;
        if (!ok && failures++ == 0) {
            first = describe({p[0], p[1], p[2], p[3]}) + "offset " + std::to_string(offset) +
                    " factor " + std::to_string(factor);
        }
    }
    INFO(first);
    CHECK(failures == 0);
    CHECK(cases == 3000);
    CHECK(orient_zeros >= 1000);
    CHECK(circle_zeros >= 1000);
}

TEST_CASE("values are exact on small integers and repeated points are degenerate") {
    Rng rng(0x5eed000b);
    int mismatches = 0;
    for (int i = 0; i < 2000; ++i) {
        std::int64_t v[8];
        for (std::int64_t& x : v) x = rng.integer(-100, 100);
        const Vec2 a = {double(v[0]), double(v[1])};
        const Vec2 b = {double(v[2]), double(v[3])};
        const Vec2 c = {double(v[4]), double(v[5])};
        const Vec2 d = {double(v[6]), double(v[7])};
        const std::int64_t o = (v[0] - v[4]) * (v[3] - v[5]) - (v[1] - v[5]) * (v[2] - v[4]);
        const std::int64_t adx = v[0] - v[6], ady = v[1] - v[7];
        const std::int64_t bdx = v[2] - v[6], bdy = v[3] - v[7];
        const std::int64_t cdx = v[4] - v[6], cdy = v[5] - v[7];
        const std::int64_t ic = (adx * adx + ady * ady) * (bdx * cdy - cdx * bdy) +
                                (bdx * bdx + bdy * bdy) * (cdx * ady - adx * cdy) +
                                (cdx * cdx + cdy * cdy) * (adx * bdy - bdx * ady);
        mismatches += orient2d(a, b, c) != double(o);
        mismatches += incircle(a, b, c, d) != double(ic);
        mismatches += orient2d(a, a, b) != 0.0;
        mismatches += orient2d(a, b, a) != 0.0;
        mismatches += incircle(a, b, c, a) != 0.0;
        mismatches += incircle(a, a, c, d) != 0.0;
    }
    CHECK(mismatches == 0);
}

TEST_CASE("non-finite inputs are tolerated") {
    const double inf = std::numeric_limits<double>::infinity();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const Vec2 bad[] = {{inf, 0}, {0, -inf}, {nan, 1}, {inf, inf}};
    for (Vec2 p : bad) {
        const int o = orient2d_sign(p, {0, 0}, {1, 1});
        const int c = incircle_sign({0, 0}, {1, 0}, {0, 1}, p);
        CHECK((o >= -1 && o <= 1));
        CHECK((c >= -1 && c <= 1));
    }
}
