#include "gust/fixed_step_loop.h"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <thread>

namespace gust {

namespace {

__extension__ typedef __int128 Int128;

constexpr std::int64_t kNsPerSecond = 1'000'000'000;

std::int64_t checked_int64(Int128 v) {
    assert(v >= std::numeric_limits<std::int64_t>::min() &&
           v <= std::numeric_limits<std::int64_t>::max() && "fixed-step tick count overflows");
    return std::int64_t(v);
}

}  // namespace

Rational Rational::make(std::int64_t num, std::int64_t den) {
    assert(den != 0 && "Rational with zero denominator");
    if (den < 0) {
        num = -num;
        den = -den;
    }
    const std::int64_t g = std::gcd(num, den);
    return g > 1 ? Rational{num / g, den / g} : Rational{num, den};
}

// The simplest rational in [lo, hi] has the continued fraction that the two ends share, ended by
// the smallest term that falls inside: at each level, if an integer lies in [lo, hi] the simplest
// one, ceil(lo), ends the fraction; otherwise the common integer part a = floor(lo) is a term
// and the search goes on in [1 / (hi - a), 1 / (lo - a)]. The convergents p/q follow the usual
// recurrence p_n = a_n p_{n-1} + p_{n-2} (Khinchin, "Continued Fractions", ch. 1).
std::optional<Rational> Rational::from_double(double x, double relative_tolerance) {
    if (!std::isfinite(x) || x <= 0.0 || !(relative_tolerance >= 0.0) ||
        relative_tolerance >= 1.0) {
        return std::nullopt;
    }
    constexpr std::int64_t kMaxDenominator = std::int64_t(1) << 31;
    long double lo = (long double)x * (1.0L - relative_tolerance);
    long double hi = (long double)x * (1.0L + relative_tolerance);
    std::int64_t p_prev = 1, q_prev = 0;    // p_{-1}, q_{-1}
    std::int64_t p_prev2 = 0, q_prev2 = 1;  // p_{-2}, q_{-2}
    for (int depth = 0; depth < 64; ++depth) {
        const long double floor_lo = std::floor(lo);
        const long double ceil_lo = std::ceil(lo);
        const bool integer_inside = ceil_lo <= hi;
        const long double term = integer_inside ? ceil_lo : floor_lo;
        if (term > (long double)kMaxDenominator) {
            return std::nullopt;
        }
        const auto a = std::int64_t(term);
        const Int128 p = Int128(a) * p_prev + p_prev2;
        const Int128 q = Int128(a) * q_prev + q_prev2;
        if (p > kMaxDenominator * kMaxDenominator || q > kMaxDenominator) {
            return std::nullopt;
        }
        p_prev2 = p_prev;
        q_prev2 = q_prev;
        p_prev = std::int64_t(p);
        q_prev = std::int64_t(q);
        if (integer_inside) {
            return Rational::make(p_prev, q_prev);
        }
        const long double new_lo = 1.0L / (hi - floor_lo);
        const long double new_hi = 1.0L / (lo - floor_lo);
        lo = new_lo;
        hi = new_hi;
    }
    return std::nullopt;
}

std::int64_t SteadyClock::now_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

void SteadyClock::sleep_until_ns(std::int64_t t) {
    std::this_thread::sleep_until(std::chrono::steady_clock::time_point(
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::nanoseconds(t))));
}

FixedStepLoop::FixedStepLoop(const FixedStepSettings& settings) : settings_(settings) {
    assert(settings.step.num > 0 && settings.step.den > 0 && "step must be > 0");
    assert(settings.frame_period.num > 0 && settings.frame_period.den > 0 &&
           "frame period must be > 0");
    assert(settings.max_substeps >= 1 && "max_substeps must be >= 1");
    settings_.step = Rational::make(settings.step.num, settings.step.den);
    settings_.frame_period = Rational::make(settings.frame_period.num, settings.frame_period.den);
    const Rational& dt = settings_.step;
    const Rational& period = settings_.frame_period;
    ticks_per_second_ = std::lcm(dt.den, period.den);
    step_ticks_ = checked_int64(Int128(dt.num) * (ticks_per_second_ / dt.den));
    frame_ticks_ = checked_int64(Int128(period.num) * (ticks_per_second_ / period.den));
}

int FixedStepLoop::take_steps(bool capped) {
    std::int64_t steps = accumulator_ / step_ticks_;
    accumulator_ -= steps * step_ticks_;
    if (capped && steps > settings_.max_substeps) {
        dropped_ticks_ += (steps - settings_.max_substeps) * step_ticks_;
        steps = settings_.max_substeps;
        ++telemetry_.capped_frames;
        telemetry_.dropped_seconds = double(dropped_ticks_) / double(ticks_per_second_);
    }
    const int n = int(steps);
    telemetry_.min_substeps = telemetry_.frames == 0 ? n : std::min(telemetry_.min_substeps, n);
    telemetry_.max_substeps = std::max(telemetry_.max_substeps, n);
    ++telemetry_.frames;
    telemetry_.steps += n;
    return n;
}

int FixedStepLoop::advance_frame() {
    accumulator_ += frame_ticks_;
    return take_steps(false);
}

int FixedStepLoop::advance(double frame_seconds) {
    assert(std::isfinite(frame_seconds) && frame_seconds >= 0.0 && "elapsed time must be >= 0");
    return advance_ns(std::llround(frame_seconds * double(kNsPerSecond)));
}

int FixedStepLoop::advance_ns(std::int64_t elapsed_ns) {
    assert(elapsed_ns >= 0 && "elapsed time must be >= 0");
    elapsed_ns = std::max<std::int64_t>(elapsed_ns, 0);
    // ticks = elapsed_ns * D / 1e9, the remainder carried so that no fraction of a tick is lost.
    const Int128 scaled = Int128(elapsed_ns) * ticks_per_second_ + ns_carry_;
    accumulator_ = checked_int64(accumulator_ + scaled / kNsPerSecond);
    ns_carry_ = std::int64_t(scaled % kNsPerSecond);
    return take_steps(true);
}

int FixedStepLoop::advance(Clock& clock) {
    const std::int64_t now = clock.now_ns();
    if (!clock_origin_ns_) {
        clock_origin_ns_ = now;
        clock_last_ns_ = now;
        return take_steps(true);
    }
    const std::int64_t elapsed = std::max<std::int64_t>(now - clock_last_ns_, 0);
    clock_last_ns_ = std::max(now, clock_last_ns_);
    return advance_ns(elapsed);
}

std::int64_t FixedStepLoop::next_frame_due_ns() const {
    const std::int64_t origin = clock_origin_ns_.value_or(0);
    const Rational& period = settings_.frame_period;
    // Slot k is at origin + k * num / den seconds; the next one after `last` is
    // k = floor((last - origin) * den / (num * 1e9)) + 1, rounded up to a whole ns.
    const Int128 period_num_ns = Int128(period.num) * kNsPerSecond;
    const Int128 k = Int128(clock_last_ns_ - origin) * period.den / period_num_ns + 1;
    return checked_int64(origin + (k * period_num_ns + period.den - 1) / period.den);
}

double FixedStepLoop::alpha() const {
    // The realtime nanosecond carry is a fraction of a tick: counting it keeps alpha continuous
    // when dt is a single tick (dt = 1/240 s at 60 fps: D = 240).
    const double leftover_ticks = double(accumulator_) + double(ns_carry_) / double(kNsPerSecond);
    const double a = leftover_ticks / double(step_ticks_);
    return a < 1.0 ? a : std::nextafter(1.0, 0.0);
}

double FixedStepLoop::simulated_seconds() const {
    return double(Int128(telemetry_.steps) * settings_.step.num) / double(settings_.step.den);
}

}  // namespace gust
