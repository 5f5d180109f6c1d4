#include "gust/fixed_step_loop.h"

#include <catch2/catch.hpp>

#include <cstdint>
#include <limits>
#include <vector>

#include "engine/core/hash.h"

namespace {

using gust::FixedStepLoop;
using gust::FixedStepSettings;
using gust::Rational;

/// A clock the test moves by hand; sleeping jumps to the deadline.
class VirtualClock final : public gust::Clock {
public:
    explicit VirtualClock(std::int64_t start_ns) : now_(start_ns) {}
    std::int64_t now_ns() override { return now_; }
    void sleep_until_ns(std::int64_t t) override { now_ = t > now_ ? t : now_; }
    void advance_ns(std::int64_t d) { now_ += d; }

private:
    std::int64_t now_;
};

/// floor(frames * period / step), the step count after `frames` offline frames, computed
/// directly from the fractions.
std::int64_t exact_steps(std::int64_t frames, Rational step, Rational period) {
    __extension__ typedef __int128 Int128;
    const Int128 numer = Int128(frames) * period.num * step.den;
    const Int128 denom = Int128(period.den) * step.num;
    return std::int64_t(numer / denom);
}

}  // namespace

TEST_CASE("rationals are read from decimals as the simplest nearby fraction", "[loop]") {
    CHECK(Rational::from_double(0.004166667) == Rational{1, 240});
    CHECK(Rational::from_double(1.0 / 240.0) == Rational{1, 240});
    CHECK(Rational::from_double(29.97) == Rational{2997, 100});
    CHECK(Rational::from_double(0.01) == Rational{1, 100});
    CHECK(Rational::from_double(30.0) == Rational{30, 1});
    CHECK(Rational::from_double(1.0 / 3.0) == Rational{1, 3});
    CHECK(Rational::from_double(0.004, 1e-12) == Rational{1, 250});
    // 0.004 is not exactly 1/250 as a double: no tolerance, no short fraction.
    CHECK_FALSE(Rational::from_double(0.004, 0.0));
    CHECK_FALSE(Rational::from_double(0.0));
    CHECK_FALSE(Rational::from_double(-1.0));
    CHECK_FALSE(Rational::from_double(std::numeric_limits<double>::infinity()));
    CHECK_FALSE(Rational::from_double(std::numeric_limits<double>::quiet_NaN()));
    CHECK(Rational::make(6, -8) == Rational{-3, 4});
}

TEST_CASE("dt 1/240 at 30 fps runs exactly 8 steps every frame", "[loop]") {
    FixedStepLoop loop({.step = {1, 240}, .frame_period = {1, 30}, .max_substeps = 4});
    for (int frame = 0; frame < 200000; ++frame) {
        const int steps = loop.advance_frame();
        if (steps != 8) {
            FAIL("frame " << frame << " ran " << steps << " steps");
        }
        REQUIRE(loop.alpha() == 0.0);
    }
    CHECK(loop.telemetry().steps == 8 * 200000);
    CHECK(loop.telemetry().min_substeps == 8);
    CHECK(loop.telemetry().max_substeps == 8);
    CHECK(loop.telemetry().capped_frames == 0);
    CHECK(loop.telemetry().dropped_seconds == 0.0);
}

TEST_CASE("the scene's decimal dt 0.004166667 at 30 fps also runs 8 steps every frame", "[loop]") {
    const auto step = Rational::from_double(0.004166667);
    REQUIRE(step);
    FixedStepLoop loop({.step = *step, .frame_period = {1, 30}});
    for (int frame = 0; frame < 10000; ++frame) {
        REQUIRE(loop.advance_frame() == 8);
    }
}

TEST_CASE("non-integer step ratios give the exact long-run step count with no drift", "[loop]") {
    struct Case {
        Rational step;
        Rational period;
    };
    const std::vector<Case> cases = {
        {{1, 100}, {1, 30}},      // 3.33 steps a frame: 3, 3, 4
        {{1, 240}, {100, 2997}},  // 29.97 fps
        {{1, 60}, {1, 144}},      // more frames than steps: 0 or 1 step a frame
        {{3, 1000}, {1, 25}},     // 13.33 steps a frame
        {{1, 7}, {1, 3}},         // 2.33
    };
    for (const Case& c : cases) {
        CAPTURE(c.step.num, c.step.den, c.period.num, c.period.den);
        FixedStepLoop loop({.step = c.step, .frame_period = c.period});
        const std::int64_t lo = exact_steps(1, c.step, c.period);
        std::int64_t total = 0;
        for (std::int64_t frame = 1; frame <= 300000; ++frame) {
            const int steps = loop.advance_frame();
            total += steps;
            // Every frame runs floor(P/dt) or floor(P/dt) + 1 steps ...
            REQUIRE((steps == lo || steps == lo + 1));
            // ... and after k frames exactly floor(k P / dt) steps have run.
            if (total != exact_steps(frame, c.step, c.period)) {
                FAIL("after frame " << frame << ": " << total << " steps, expected "
                                    << exact_steps(frame, c.step, c.period));
            }
            // alpha = (k P - steps dt) / dt, exactly representable as a fraction.
            const double expected_alpha =
                double(std::int64_t(frame) * c.period.num * c.step.den * 1 -
                       total * c.step.num * c.period.den) /
                double(c.step.num * c.period.den);
            REQUIRE(loop.alpha() >= 0.0);
            REQUIRE(loop.alpha() < 1.0);
            REQUIRE(loop.alpha() == Approx(expected_alpha).margin(1e-12));
        }
        CHECK(loop.telemetry().frames == 300000);
        CHECK(loop.telemetry().steps == total);
        CHECK(loop.simulated_seconds() == Approx(double(total) * c.step.to_double()));
    }
}

TEST_CASE("dt 1/100 at 30 fps repeats the pattern 3, 3, 4", "[loop]") {
    FixedStepLoop loop({.step = {1, 100}, .frame_period = {1, 30}});
    for (int cycle = 0; cycle < 1000; ++cycle) {
        REQUIRE(loop.advance_frame() == 3);
        REQUIRE(loop.alpha() == Approx(1.0 / 3.0));
        REQUIRE(loop.advance_frame() == 3);
        REQUIRE(loop.alpha() == Approx(2.0 / 3.0));
        REQUIRE(loop.advance_frame() == 4);
        REQUIRE(loop.alpha() == 0.0);
    }
    CHECK(loop.telemetry().min_substeps == 3);
    CHECK(loop.telemetry().max_substeps == 4);
}

TEST_CASE("offline frames are never capped", "[loop]") {
    FixedStepLoop loop({.step = {1, 240}, .frame_period = {1, 30}, .max_substeps = 2});
    CHECK(loop.advance_frame() == 8);
    CHECK(loop.telemetry().capped_frames == 0);
    CHECK(loop.telemetry().dropped_seconds == 0.0);
}

TEST_CASE("a long realtime frame is capped and the dropped time is counted", "[loop]") {
    FixedStepLoop loop({.step = {1, 100}, .frame_period = {1, 60}, .max_substeps = 4});
    // A 0.5 s hitch wants 50 steps: 4 run, 46 are dropped.
    CHECK(loop.advance(0.5) == 4);
    CHECK(loop.telemetry().capped_frames == 1);
    CHECK(loop.telemetry().dropped_seconds == Approx(0.46));
    CHECK(loop.alpha() == 0.0);
    // The loop recovers: an ordinary frame runs its steps, nothing more is dropped.
    CHECK(loop.advance(0.015) == 1);
    CHECK(loop.alpha() == Approx(0.5));
    CHECK(loop.advance(0.015) == 2);
    CHECK(loop.alpha() == Approx(0.0).margin(1e-12));
    CHECK(loop.telemetry().capped_frames == 1);
    CHECK(loop.telemetry().dropped_seconds == Approx(0.46));
    CHECK(loop.telemetry().steps == 7);
    CHECK(loop.telemetry().max_substeps == 4);
    CHECK(loop.telemetry().min_substeps == 1);
}

TEST_CASE("realtime steps follow a jittering clock exactly, cap and drop included", "[loop]") {
    const FixedStepSettings settings{.step = {1, 240}, .frame_period = {1, 60}, .max_substeps = 8};
    FixedStepLoop loop(settings);
    VirtualClock clock(123'456'789);
    const std::int64_t start = clock.now_ns();
    REQUIRE(loop.advance(clock) == 0);  // the first call starts the time base
    constexpr std::int64_t kFrameNs = 16'666'667;
    std::int64_t capped = 0;
    for (std::uint64_t frame = 0; frame < 20000; ++frame) {
        // 1/60 s +- 30 %, and a 100 ms hitch every 997 frames.
        const double u = gust::unit_double(gust::counter_hash(7, 0, frame, 0));
        std::int64_t elapsed = kFrameNs + std::int64_t((u - 0.5) * 0.6 * double(kFrameNs));
        if (frame % 997 == 500) {
            elapsed = 100'000'000;
            ++capped;
        }
        clock.advance_ns(elapsed);
        const int steps = loop.advance(clock);
        REQUIRE(steps >= 0);
        REQUIRE(steps <= settings.max_substeps);
        REQUIRE(loop.alpha() >= 0.0);
        REQUIRE(loop.alpha() < 1.0);
        // The cap drops whole steps only, so alpha is the fractional part of elapsed / dt.
        const std::int64_t scaled = (clock.now_ns() - start) * 240;
        const double fraction = double(scaled % 1'000'000'000) / 1e9;
        REQUIRE(loop.alpha() == Approx(fraction).margin(1e-9));
    }
    // Every whole step of wall time is either run or dropped, none lost or invented:
    // steps + dropped / dt == floor(elapsed / dt), elapsed in ns and dt = 1/240 s.
    const std::int64_t elapsed_ns = clock.now_ns() - start;
    const std::int64_t whole_steps = elapsed_ns * 240 / 1'000'000'000;
    const auto& t = loop.telemetry();
    const std::int64_t dropped_steps = std::llround(t.dropped_seconds * 240.0);
    CHECK(t.steps + dropped_steps == whole_steps);
    CHECK(t.capped_frames == capped);
    CHECK(dropped_steps == capped * (24 - 8));
    CHECK(t.max_substeps == 8);
    CHECK(t.frames == 20001);
}

TEST_CASE("realtime pacing waits for the next frame slot and skips missed ones", "[loop]") {
    FixedStepLoop loop({.step = {1, 240}, .frame_period = {1, 30}, .max_substeps = 32});
    VirtualClock clock(1'000);
    REQUIRE(loop.advance(clock) == 0);
    // Slot 1 is 1/30 s after the origin, rounded up to a whole ns.
    CHECK(loop.next_frame_due_ns() == 1'000 + 33'333'334);
    clock.sleep_until_ns(loop.next_frame_due_ns());
    CHECK(loop.advance(clock) == 8);
    CHECK(loop.alpha() == Approx(0.0).margin(1e-6));
    CHECK(loop.next_frame_due_ns() == 1'000 + 66'666'667);
    // A frame that comes at 3.5 periods, missing slots 2 and 3, waits for slot 4 next instead
    // of bursting to catch up.
    clock.advance_ns(83'333'333);
    CHECK(loop.advance(clock) == 20);
    CHECK(loop.next_frame_due_ns() == 1'000 + 133'333'334);
}
