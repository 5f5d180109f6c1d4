// s^a for s > 0, in additions, multiplications, one division and integer operations on the
// bits of doubles: no libm call, so a loop over particles that raises a distance to a power
// (the vortex and tornado fields' (R^2 + R_c^2)^(tightness / 2)) vectorises, in every
// instruction set, and every instruction set computes the same bits (no FMA contraction:
// -ffp-contract=off). std::pow is a scalar call into libm: in the tornado's kernel it was
// most of the step, and its result depends on the libm.
//
// Computed in double for float and double alike: s = 2^e m with m in [sqrt(1/2), sqrt(2)),
// ln m = 2 atanh(f) with f = (m - 1) / (m + 1), a series in f^2 (|f| <= 0.1716); then
// y = a (e ln 2 + ln m), reduced to y = k ln 2 + r with |r| <= ln(2) / 2 (ln 2 split in two,
// Cody and Waite, so that k ln2_hi is exact), e^r by its Taylor series, and 2^k built in two
// halves so that a result near the ends of double's range rounds as it should. The series are
// as long as T needs. In float the double result is within about 1e-10 of s^a relative, so
// rounding it to float gives the correctly rounded s^a but in about one case in 4 000, where
// s^a lies that close to half a unit: at most 0.503 units in the last place (glibc's powf:
// 0.502). In double the error grows with |y|, the rounding of y itself: at most
// 1.8 (1 + |y|) units in the last place, so below 10 for |y| < 4 and 130 at |y| = 160
// (tests/physics/positive_pow_test.cpp measures both against long double's powl).
//
// s^0 is exactly 1 for every s > 0, +inf included (a field of tightness 0 needs no branch);
// +inf^a is +inf for a > 0, and a NaN s gives NaN. s must be > 0: s = 0 and s < 0 give
// meaningless values, not pow's. Overflow and underflow of the result are as pow's.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <type_traits>

namespace gust::detail {

namespace pow_detail {

inline double from_bits(std::uint64_t b) {
    return std::bit_cast<double>(b);
}
inline std::uint64_t to_bits(double d) {
    return std::bit_cast<std::uint64_t>(d);
}

// 1.5 2^52: x + kRound - kRound is x rounded to an integer (to nearest, ties to even) for
// |x| < 2^51, and the low bits of x + kRound hold that integer.
constexpr double kRound = 0x1.8p52;
constexpr std::uint64_t kRoundBits = 0x4338000000000000;

/// a where `take_a` is all ones, b where it is zero: a select in integer operations, which
/// GCC keeps branch-free (a ?: on doubles it may turn into a branch, and the loop then does
/// not vectorise).
inline double select(std::uint64_t take_a, double a, double b) {
    return from_bits((to_bits(a) & take_a) | (to_bits(b) & ~take_a));
}

/// All ones where c holds, else zero.
inline std::uint64_t mask(bool c) {
    return std::uint64_t(0) - std::uint64_t(c);
}

/// 2^k for an integer-valued k in [-1022, 1023].
inline double exp2_integer(double k) {
    return from_bits((to_bits(k + kRound) - kRoundBits + 1023) << 52);
}

/// sum_{j <= J} x^j / (2j + 1), the series of atanh(f) / f in x = f^2, by Horner's rule.
template <int J>
inline double atanh_series(double x) {
    constexpr auto c = [] {
        std::array<double, J + 1> c{};
        for (int j = 0; j <= J; ++j)
            c[j] = 1.0 / double(2 * j + 1);
        return c;
    }();
    double p = c[J];
    for (int j = J - 1; j >= 0; --j)
        p = p * x + c[j];
    return p;
}

/// sum_{j <= N} r^j / j!, by Horner's rule.
template <int N>
inline double exp_series(double r) {
    constexpr auto c = [] {
        std::array<double, N + 1> c{};
        double factorial = 1.0;  // exact: 13! < 2^53
        for (int j = 0; j <= N; ++j) {
            factorial *= j > 1 ? double(j) : 1.0;
            c[j] = 1.0 / factorial;
        }
        return c;
    }();
    double q = c[N];
    for (int j = N - 1; j >= 0; --j)
        q = q * r + c[j];
    return q;
}

}  // namespace pow_detail

/// s^a for s > 0 (see the top of this file for its accuracy). Always inlined, so that the loop
/// that calls it vectorises.
template <typename T>
[[gnu::always_inline]] inline T positive_pow(T s, T a) {
    using namespace pow_detail;
    static_assert(std::is_same_v<T, float> || std::is_same_v<T, double>);
    constexpr bool kDouble = std::is_same_v<T, double>;
    // Terms of the two series: truncation below 2e-17 (double) or 1e-10 (float) relative.
    constexpr int kAtanhTerms = kDouble ? 11 : 6;
    constexpr int kExpTerms = kDouble ? 13 : 8;
    constexpr double kLn2Hi = 0x1.62e42feep-1;  // ln 2 to 32 bits: k kLn2Hi is exact
    constexpr double kLn2Lo = 0x1.a39ef35793c76p-33;
    constexpr double kInvLn2 = 0x1.71547652b82fep0;
    constexpr double kSqrt2 = 0x1.6a09e667f3bcdp0;
    constexpr double kMostY = 1100.0;  // e^1100 and e^-1100 are beyond double either way

    double d = double(s);
    double e_shift = 0.0;
    if constexpr (kDouble) {
        // A subnormal s has no leading bit in its significand: scale it up first.
        const bool tiny = d < 0x1p-1020;
        d *= tiny ? 0x1p64 : 1.0;
        e_shift = tiny ? -64.0 : 0.0;
    }
    // s = 2^e m, m in [1, 2), e as a double (its 11 bits in the significand of 2^52 + e).
    const std::uint64_t b = to_bits(d);
    const double field = from_bits(((b >> 52) & 0x7ff) | 0x4330000000000000) - 0x1p52;
    double e = (field - 1023.0) + e_shift;
    double m = from_bits((b & 0x000fffffffffffff) | 0x3ff0000000000000);
    // m to [sqrt(1/2), sqrt(2)): ln m is then smallest.
    const bool high = m > kSqrt2;
    m *= high ? 0.5 : 1.0;
    e += high ? 1.0 : 0.0;
    const double f = (m - 1.0) / (m + 1.0);
    const double ln_m = (2.0 * f) * atanh_series<kAtanhTerms>(f * f);
    double ln_s = e * kLn2Hi + (ln_m + e * kLn2Lo);
    ln_s = field == 2047.0 ? d : ln_s;         // +inf stays inf, NaN stays NaN
    ln_s = ln_s > 0x1p1000 ? 0x1p1000 : ln_s;  // +inf: y is then 0 for a = 0, not NaN

    double y = double(a) * ln_s;
    y = y > kMostY ? kMostY : y;
    y = y < -kMostY ? -kMostY : y;
    const double k = (y * kInvLn2 + kRound) - kRound;
    const double r = (y - k * kLn2Hi) - k * kLn2Lo;
    // 2^k as 2^k1 2^k2, each within double's normal range for |k| <= 1587.
    const double k1 = (k * 0.5 + kRound) - kRound;
    const double k2 = k - k1;
    return T((exp_series<kExpTerms>(r) * exp2_integer(k1)) * exp2_integer(k2));
}

}  // namespace gust::detail
