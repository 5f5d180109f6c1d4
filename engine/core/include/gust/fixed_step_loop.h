// The fixed-timestep loop: how many physics steps each rendered frame runs.
//
// Physics advances in steps of a fixed dt; frames come every frame period P = 1/fps. An
// accumulator holds the simulated time not yet stepped; each frame adds its time, hands out
// floor(accumulator / dt) steps and keeps the rest, so that alpha = leftover / dt in [0, 1) can
// blend the previous and the current state for drawing (Fiedler, "Fix Your Timestep!",
// https://gafferongames.com/post/fix_your_timestep/):
//
//     drawn = previous * (1 - alpha) + current * alpha
//
// Offline mode (advance_frame) adds exactly one frame period per frame: deterministic, as fast as
// the machine allows, never capped. Realtime mode (advance(seconds), advance(Clock&)) adds the
// wall time that passed; a frame that would run more than max_substeps steps runs max_substeps
// and drops the rest (the spiral of death: stepping slower than real time makes the next frame
// longer still). Dropped time is counted in the telemetry, never silent.
//
// All bookkeeping is exact integer arithmetic. dt and P are rationals; time is counted in ticks of
// 1/D s, D = lcm(dt.den, P.den), so dt and P are whole numbers of ticks. dt = 1/240 with fps = 30
// runs exactly 8 steps every frame, dt = 1/100 with fps = 30 runs 3, 3, 4, 3, 3, 4, ... and after
// k frames exactly floor(k * P / dt) steps, for any k.
//
// Rejected alternative: a double accumulator (acc += 1/30.0; while (acc >= dt) ...). 1/30 and
// 1/240 are not representable, so frames of 7 and 9 steps appear wherever the rounding errors
// cross a step boundary, and the long-run count drifts; offline output would then depend on the
// accumulated error rather than on the scene.
#pragma once

#include <cstdint>
#include <optional>

namespace gust {

/// An exact positive rational number, num / den, kept in lowest terms.
struct Rational {
    std::int64_t num = 0;
    std::int64_t den = 1;

    /// num / den reduced to lowest terms; den must be non-zero.
    static Rational make(std::int64_t num, std::int64_t den);

    /// The simplest fraction (smallest denominator) within relative_tolerance of x, e.g.
    /// 0.004166667 -> 1/240, 29.97 -> 2997/100. nullopt when x is not finite and positive, or
    /// when the fraction would need a denominator above 2^31.
    static std::optional<Rational> from_double(double x, double relative_tolerance = 1e-6);

    double to_double() const { return double(num) / double(den); }

    friend bool operator==(const Rational&, const Rational&) = default;
};

/// A monotonic clock for realtime mode.
class Clock {
public:
    virtual ~Clock() = default;
    /// Monotonic time (unit: ns) from an arbitrary origin.
    virtual std::int64_t now_ns() = 0;
    /// Returns no earlier than now_ns() == t (unit: ns); returns at once if t has passed.
    virtual void sleep_until_ns(std::int64_t t) = 0;
};

/// std::chrono::steady_clock.
class SteadyClock final : public Clock {
public:
    std::int64_t now_ns() override;
    void sleep_until_ns(std::int64_t t) override;
};

struct FixedStepSettings {
    /// Physics step dt (unit: s), > 0.
    Rational step{1, 240};
    /// Time between two rendered frames, 1 / fps (unit: s), > 0.
    Rational frame_period{1, 30};
    /// Most steps one realtime frame may run (>= 1); the whole steps beyond it are dropped and
    /// counted in LoopTelemetry::dropped_seconds. Offline frames are never capped.
    int max_substeps = 16;
};

struct LoopTelemetry {
    /// Frames advanced (offline and realtime).
    std::int64_t frames = 0;
    /// Physics steps handed out.
    std::int64_t steps = 0;
    /// Fewest steps one frame ran (0 before the first frame).
    int min_substeps = 0;
    /// Most steps one frame ran.
    int max_substeps = 0;
    /// Frames that hit FixedStepSettings::max_substeps and dropped time.
    std::int64_t capped_frames = 0;
    /// Wall time the cap dropped, a whole number of steps (unit: s).
    double dropped_seconds = 0.0;
};

class FixedStepLoop {
public:
    /// Asserts that the settings are valid (step and frame period > 0, max_substeps >= 1).
    explicit FixedStepLoop(const FixedStepSettings& settings);

    /// Offline mode: simulated time advances by exactly one frame period. Returns the number of
    /// steps to run this frame; never capped, never drops time.
    [[nodiscard]] int advance_frame();

    /// Realtime mode: `frame_seconds` of wall time passed since the previous frame (rounded to
    /// whole nanoseconds). Returns the number of steps to run, at most max_substeps.
    [[nodiscard]] int advance(double frame_seconds);

    /// Realtime mode, as advance(double) with the elapsed time in whole nanoseconds (>= 0).
    [[nodiscard]] int advance_ns(std::int64_t elapsed_ns);

    /// Realtime mode fed from a clock: the elapsed time is the clock's time since the previous
    /// call. The first call starts the loop's time base and returns 0 (draw the initial state).
    [[nodiscard]] int advance(Clock& clock);

    /// Realtime pacing: the clock time (unit: ns) of the first frame slot (origin + k * frame
    /// period) after the last advance(Clock&); sleep until then before the next frame. A frame
    /// that comes late skips the slots it missed instead of bursting to catch up.
    std::int64_t next_frame_due_ns() const;

    /// Leftover simulated time over dt, in [0, 1): the interpolation weight of the current state.
    double alpha() const;

    /// Simulated time stepped so far: steps * dt (unit: s).
    double simulated_seconds() const;

    const FixedStepSettings& settings() const { return settings_; }
    const LoopTelemetry& telemetry() const { return telemetry_; }

private:
    int take_steps(bool capped);

    FixedStepSettings settings_;
    std::int64_t ticks_per_second_ = 1;  // D: one tick is 1/D s
    std::int64_t step_ticks_ = 1;        // dt in ticks
    std::int64_t frame_ticks_ = 1;       // frame period in ticks
    std::int64_t accumulator_ = 0;       // simulated time not yet stepped (unit: ticks)
    std::int64_t ns_carry_ = 0;          // remainder of ns -> ticks, in units of 1/(D * 1e9) s
    std::int64_t dropped_ticks_ = 0;
    std::optional<std::int64_t> clock_origin_ns_;
    std::int64_t clock_last_ns_ = 0;
    LoopTelemetry telemetry_;
};

}  // namespace gust
