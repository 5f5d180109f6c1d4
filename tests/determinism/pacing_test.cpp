// The fixed-step loop decides only how many steps a frame runs, never what a step does: paced by
// a jittering, stalling virtual clock (realtime mode, with capped frames that drop time) a world
// reaches the same state after N steps as in offline mode and as with no loop at all.
#include <catch2/catch.hpp>

#include <algorithm>
#include <optional>

#include "engine/core/hash.h"
#include "gust/fixed_step_loop.h"
#include "tests/determinism/demo_worlds.h"

namespace {

using namespace gust;
using namespace gust::test;

/// A clock that a test drives: sleeping until t wakes up late by a pseudo-random 0-12 ms, and
/// every 23rd sleep stalls for 200 ms (more than max_substeps steps), so frames run uneven step
/// counts and some are capped.
class JitterClock final : public Clock {
public:
    explicit JitterClock(std::uint64_t seed) : seed_(seed) {}
    std::int64_t now_ns() override { return now_; }
    void sleep_until_ns(std::int64_t t) override {
        ++sleeps_;
        const std::int64_t late = std::int64_t(counter_hash(seed_, 0, sleeps_, 0) % 12'000'000);
        const std::int64_t stall = sleeps_ % 23 == 0 ? 200'000'000 : 0;
        now_ = std::max(now_, t) + late + stall;
    }

private:
    std::uint64_t seed_;
    std::uint64_t sleeps_ = 0;
    std::int64_t now_ = 1'000'000'000;
};

FixedStepSettings loop_settings(const WorldSettings& world, Rational frame_period) {
    FixedStepSettings s;
    const auto step = Rational::from_double(world.dt, 1e-9);
    REQUIRE(step);
    s.step = *step;
    s.frame_period = frame_period;
    return s;
}

/// Steps the world exactly the steps the loop hands out, frame by frame, until the loop has
/// handed out at least `steps` in all; returns that total (the world has taken every one).
template <typename T, typename NextFrame>
std::uint64_t run_frames(World<T>& world, std::uint64_t steps, NextFrame&& next_frame) {
    std::uint64_t handed_out = 0;
    while (handed_out < steps) {
        const int n = next_frame();
        REQUIRE(n >= 0);
        for (int k = 0; k < n; ++k)
            REQUIRE(world.step() != StepStatus::NonFinite);
        handed_out += std::uint64_t(n);
    }
    REQUIRE(world.steps() == handed_out);
    return handed_out;
}

/// The state hash of a world stepped `steps` times with no loop at all.
template <typename T>
std::uint64_t plain_hash(const scene::SceneDesc& sc, std::uint64_t steps) {
    World<T> plain = World<T>::create(sc.world).value();
    step_to(plain, steps);
    return plain.state_hash();
}

template <typename T>
void check_pacing(const std::string& name) {
    constexpr std::uint64_t kSteps = 480;  // 2 s at dt = 1/240 s
    const scene::SceneDesc sc = load_demo(name);

    {
        // Offline at 144 frames/s: 5/3 steps a frame, so frames run 1 or 2 steps, and 288
        // frames are exactly 480 steps. (Every frame rate through `gust run` itself:
        // render_rate_test.cpp.)
        World<T> world = World<T>::create(sc.world).value();
        FixedStepLoop loop(loop_settings(sc.world.settings, Rational::make(1, 144)));
        const std::uint64_t steps = run_frames(world, kSteps, [&] { return loop.advance_frame(); });
        INFO("offline at 144 frames/s");
        CHECK(loop.telemetry().frames == 288);
        CHECK(steps == kSteps);
        CHECK(hex64(world.state_hash()) == hex64(plain_hash<T>(sc, steps)));
    }

    // Realtime: the loop decides the step count from the clock; the world takes exactly those
    // steps and must match a plain run of the same number.
    World<T> world = World<T>::create(sc.world).value();
    FixedStepLoop loop(loop_settings(sc.world.settings, Rational::make(1, 60)));
    JitterClock clock(42);
    std::optional<std::int64_t> first_frame_ns;
    const std::uint64_t steps = run_frames(world, kSteps, [&] {
        clock.sleep_until_ns(loop.next_frame_due_ns());
        first_frame_ns = first_frame_ns.value_or(clock.now_ns());
        return loop.advance(clock);
    });
    const LoopTelemetry& t = loop.telemetry();
    // The loop's own count: the clock's time since the first frame, less the time the cap
    // dropped, is the steps it handed out plus a remainder of less than one step.
    const double elapsed = double(clock.now_ns() - *first_frame_ns) * 1e-9;
    const double remainder = elapsed - t.dropped_seconds - double(steps) * sc.world.settings.dt;
    CHECK(remainder > -1e-9);
    CHECK(remainder < sc.world.settings.dt + 1e-9);
    INFO("realtime with a jittering clock: " << t.frames << " frames, " << steps << " steps, "
                                             << t.min_substeps << "-" << t.max_substeps
                                             << " steps a frame, " << t.capped_frames << " capped");
    CHECK(std::uint64_t(t.steps) == steps);
    CHECK(t.min_substeps < t.max_substeps);
    CHECK(t.capped_frames > 0);
    CHECK(t.dropped_seconds > 0.0);
    CHECK(hex64(world.state_hash()) == hex64(plain_hash<T>(sc, steps)));
}

}  // namespace

TEMPLATE_TEST_CASE(
    "aurora steps the same offline at 144 frames/s and under a jittering realtime clock",
    "[determinism]", float, double) {
    check_pacing<TestType>("aurora");
}

TEMPLATE_TEST_CASE(
    "box steps the same offline at 144 frames/s and under a jittering realtime clock",
    "[determinism]", float, double) {
    check_pacing<TestType>("box");
}

TEMPLATE_TEST_CASE(
    "cloth steps the same offline at 144 frames/s and under a jittering realtime clock",
    "[determinism]", float, double) {
    check_pacing<TestType>("cloth");
}

TEMPLATE_TEST_CASE(
    "fountain steps the same offline at 144 frames/s and under a jittering realtime clock",
    "[determinism]", float, double) {
    check_pacing<TestType>("fountain");
}

TEMPLATE_TEST_CASE(
    "tornado steps the same offline at 144 frames/s and under a jittering realtime clock",
    "[determinism]", float, double) {
    check_pacing<TestType>("tornado");
}
