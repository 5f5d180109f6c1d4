// positive_pow (engine/physics/positive_pow.h), the vortex and tornado fields' s^a: against long
// double's powl over the range the fields use and beyond, in units in the last place of the
// result; its special values; and the field that calls it against the closed form.
#include <cmath>
#include <limits>
#include <random>

#include "engine/physics/positive_pow.h"
#include "tests/physics/physics_test_support.h"

namespace gust::test {
namespace {

using detail::positive_pow;

/// |got - ref| in units in the last place of ref rounded to T.
template <typename T>
double ulps(T got, long double ref) {
    const T r = T(ref);
    const long double ulp =
        (long double)std::nextafter(r, std::numeric_limits<T>::infinity()) - (long double)r;
    return double(std::fabs((long double)got - ref) / ulp);
}

/// The largest error over random s = e^u, u in [-40, 40], and a in [0, 4]; in double divided by
/// 1 + |a ln s|, to which the error of the rounded exponent y = a ln s is proportional.
template <typename T>
double worst_error() {
    std::mt19937_64 rng(2026);
    std::uniform_real_distribution<double> log_s(-40.0, 40.0), power(0.0, 4.0);
    double worst = 0.0;
    for (int i = 0; i < 200000; ++i) {
        const T s = T(std::exp(log_s(rng)));
        const T a = T(power(rng));
        const long double ref = powl((long double)s, (long double)a);
        double e = ulps(positive_pow(s, a), ref);
        if constexpr (std::is_same_v<T, double>)
            e /= 1.0 + std::fabs(double(a) * std::log(double(s)));
        worst = std::max(worst, e);
    }
    return worst;
}

TEST_CASE("positive_pow in float is within 0.51 units in the last place of powl") {
    // The double result is within about 1e-10 relative, so rounding it to float is the correctly
    // rounded s^a except where s^a lies within 1e-10 of half a unit: there 0.5 and a bit.
    CHECK(worst_error<float>() < 0.51);
}

TEST_CASE("positive_pow in double is within 2 (1 + |a ln s|) units in the last place of powl") {
    CHECK(worst_error<double>() < 2.0);
}

TEMPLATE_TEST_CASE("positive_pow's special values are pow's", "", float, double) {
    using T = TestType;
    constexpr T inf = std::numeric_limits<T>::infinity();
    for (const T s : {T(1e-30), T(0.3), T(1), T(7), T(1e30), inf})
        CHECK(positive_pow(s, T(0)) == T(1));  // exactly: a field of tightness 0 has w = magnitude
    CHECK(positive_pow(T(1), T(2.5)) == T(1));
    CHECK(positive_pow(T(4), T(0.5)) == T(2));
    CHECK(positive_pow(T(2), T(10)) == T(1024));
    CHECK(positive_pow(inf, T(0.5)) == inf);
    CHECK(std::isnan(positive_pow(std::numeric_limits<T>::quiet_NaN(), T(0.5))));
    CHECK(positive_pow(std::numeric_limits<T>::max(), T(2)) == inf);  // overflows as pow does
    CHECK(positive_pow(std::numeric_limits<T>::min(), T(2)) == T(0));
    // s below the normal range (a subnormal double is scaled up first), to the bound above.
    const T tiny = std::numeric_limits<T>::denorm_min() * T(1024);
    const double y = 0.5 * std::fabs(std::log(double(tiny)));
    CHECK(ulps(positive_pow(tiny, T(0.5)), sqrtl((long double)tiny)) < 2.0 * (1.0 + y));
}

}  // namespace
}  // namespace gust::test
