// Real roots of polynomials of degree up to 4 on an interval: what the swept collision of a
// parabolic path against a quadric (a sphere, a cylinder) or a bilinear patch comes down to.
// Internal to gust::physics.
//
// Roots are isolated by the derivative: between two consecutive real roots of p' the
// polynomial is monotone, so each such interval holds at most one root of p, which a sign
// change brackets. The roots of p' come the same way from p'', down to a linear or constant
// polynomial. In each bracket the root is refined by Newton steps kept inside the bracket
// (bisection whenever a step would leave it or shrink it too little), to the last bits of T.
// No closed-form quartic formula: they lose all accuracy near double roots, which a grazing
// path produces.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <initializer_list>

namespace gust::detail {

/// p(s) = c[0] + c[1] s + ... + c[N] s^N.
template <typename T, std::size_t N>
struct Poly {
    std::array<T, N + 1> c{};

    T operator()(T s) const {
        T v = c[N];
        for (std::size_t k = N; k-- > 0;)
            v = v * s + c[k];
        return v;
    }
    Poly<T, (N > 0 ? N - 1 : 0)> derivative() const {
        Poly<T, (N > 0 ? N - 1 : 0)> d;
        for (std::size_t k = 1; k <= N; ++k)
            d.c[k - 1] = T(k) * c[k];
        return d;
    }
};

template <typename T, std::size_t A, std::size_t B>
Poly<T, (A > B ? A : B)> operator+(const Poly<T, A>& p, const Poly<T, B>& q) {
    Poly<T, (A > B ? A : B)> r;
    for (std::size_t k = 0; k <= A; ++k)
        r.c[k] += p.c[k];
    for (std::size_t k = 0; k <= B; ++k)
        r.c[k] += q.c[k];
    return r;
}

template <typename T, std::size_t A, std::size_t B>
Poly<T, A + B> operator*(const Poly<T, A>& p, const Poly<T, B>& q) {
    Poly<T, A + B> r;
    for (std::size_t i = 0; i <= A; ++i)
        for (std::size_t j = 0; j <= B; ++j)
            r.c[i + j] += p.c[i] * q.c[j];
    return r;
}

template <typename T, std::size_t N>
Poly<T, N> operator*(T s, const Poly<T, N>& p) {
    Poly<T, N> r;
    for (std::size_t k = 0; k <= N; ++k)
        r.c[k] = s * p.c[k];
    return r;
}

/// The root of p in [lo, hi], where p(lo) and p(hi) have opposite signs (or one is zero) and p
/// is monotone.
template <typename T, std::size_t N>
T refine_root(const Poly<T, N>& p, T lo, T hi, T p_lo) {
    const auto dp = p.derivative();
    const bool rising = p_lo < T(0);
    T s = lo + (hi - lo) / T(2);
    for (int iteration = 0; iteration < 200 && lo < hi; ++iteration) {
        const T v = p(s);
        if (v == T(0))
            return s;
        if ((v < T(0)) == rising)
            lo = s;
        else
            hi = s;
        const T slope = dp(s);
        T next = slope != T(0) ? s - v / slope : lo - T(1);
        // Bisect when Newton leaves the bracket or would not halve it.
        if (!(next > lo && next < hi) || std::abs(next - s) > (hi - lo) / T(2))
            next = lo + (hi - lo) / T(2);
        if (next == s || next <= lo || next >= hi)
            break;
        s = next;
    }
    // lo and hi are adjacent (or the cap was reached): the closest of the three.
    T best = s;
    for (const T candidate : {lo, hi})
        if (std::abs(p(candidate)) < std::abs(p(best)))
            best = candidate;
    return best;
}

/// Calls on_root(s, falling) for the sign changes of p in [lo, hi] in increasing order
/// (falling: p goes from >= 0 to < 0); stops when on_root returns true. Returns whether it
/// stopped. A root at lo counts when p falls from it, so a path starting on a surface and
/// entering it is seen.
template <typename T, std::size_t N, typename OnRoot>
bool for_each_root(const Poly<T, N>& p, T lo, T hi, OnRoot&& on_root) {
    if constexpr (N == 0) {
        return false;
    } else if constexpr (N == 1) {
        const T a = p(lo), b = p(hi);
        if ((a >= T(0)) != (b >= T(0)) || (a == T(0) && b < T(0)))
            return on_root(a == T(0) ? lo : refine_root(p, lo, hi, a), a >= T(0));
        return false;
    } else {
        // The turning points of p split [lo, hi] into monotone pieces.
        std::array<T, N + 1> cuts{};
        std::size_t count = 0;
        cuts[count++] = lo;
        for_each_root(p.derivative(), lo, hi, [&](T s, bool) {
            if (s > cuts[count - 1] && s < hi && count < N)
                cuts[count++] = s;
            return false;
        });
        cuts[count++] = hi;
        T a = p(cuts[0]);
        for (std::size_t k = 0; k + 1 < count; ++k) {
            const T b = p(cuts[k + 1]);
            const bool falls = a >= T(0) && b < T(0);
            const bool rises = a < T(0) && b >= T(0);
            if (falls || rises) {
                const T s = a == T(0) ? cuts[k] : refine_root(p, cuts[k], cuts[k + 1], a);
                if (on_root(s, falls))
                    return true;
            }
            a = b;
        }
        return false;
    }
}

/// The earliest s in [lo, hi] where p falls through zero (from >= 0 to < 0) and valid(s)
/// holds, or -1.
template <typename T, std::size_t N, typename Valid>
T first_fall(const Poly<T, N>& p, T lo, T hi, Valid&& valid) {
    T found = -T(1);
    for_each_root(p, lo, hi, [&](T s, bool falling) {
        if (falling && valid(s)) {
            found = s;
            return true;
        }
        return false;
    });
    return found;
}

}  // namespace gust::detail
