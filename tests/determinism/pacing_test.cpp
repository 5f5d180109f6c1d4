// The fixed-step loop decides only how many steps a frame runs, never what a step does: paced by
// a jittering, stalling virtual clock (realtime mode, with capped frames that drop time) a world
// reaches the same state after N steps as in offline mode and as with no loop at all.
#include <catch2/catch.hpp>

#include <algorithm>

#include "gust/fixed_step_loop.h"
#include "engine/core/hash.h"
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

/// Steps the world as the loop hands out steps, frame by frame, until it has taken `steps`.
template <typename T, typename NextFrame>
void run_frames(World<T>& world, std::uint64_t steps, NextFrame&& next_frame) {
    while (world.steps() < steps) {
        const int n = next_frame();
        for (int k = 0; k < n && world.steps() < steps; ++k)
            REQUIRE(world.step() != StepStatus::NonFinite);
    }
}

template <typename T>
void check_pacing(const std::string& name) {
    constexpr std::uint64_t kSteps = 480;  // 2 s at dt = 1/240 s
    const scene::SceneDesc sc = load_demo(name);

    World<T> plain = World<T>::create(sc.world).value();
    step_to(plain, kSteps);
    const std::uint64_t expected = plain.state_hash();

    {
        // Offline at 144 frames/s: 5/3 steps a frame, so frames run 1 or 2 steps. (Every frame
        // rate through `gust run` itself: render_rate_test.cpp.)
        World<T> world = World<T>::create(sc.world).value();
        FixedStepLoop loop(loop_settings(sc.world.settings, Rational::make(1, 144)));
        run_frames(world, kSteps, [&] { return loop.advance_frame(); });
        INFO("offline at 144 frames/s");
        CHECK(hex64(world.state_hash()) == hex64(expected));
    }

    World<T> world = World<T>::create(sc.world).value();
    FixedStepLoop loop(loop_settings(sc.world.settings, Rational::make(1, 60)));
    JitterClock clock(42);
    run_frames(world, kSteps, [&] {
        clock.sleep_until_ns(loop.next_frame_due_ns());
        return loop.advance(clock);
    });
    const LoopTelemetry& t = loop.telemetry();
    INFO("realtime with a jittering clock: " << t.frames << " frames, " << t.min_substeps << "-"
                                             << t.max_substeps << " steps a frame, "
                                             << t.capped_frames << " capped");
    CHECK(t.min_substeps < t.max_substeps);
    CHECK(t.capped_frames > 0);
    CHECK(t.dropped_seconds > 0.0);
    CHECK(hex64(world.state_hash()) == hex64(expected));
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
