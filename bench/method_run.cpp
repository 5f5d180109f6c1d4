#include "bench/method_run.h"

#include <cmath>

#include "bench/stopwatch.h"
#include "gust/world.h"

namespace gust::bench {
namespace {

template <typename T>
void copy_state(const World<T>& world, BatchState& out) {
    const ParticleStore<T>& s = world.particles();
    out.assign(s.size(), s.x.data(), s.y.data(), s.z.data(), s.vx.data(), s.vy.data(), s.vz.data());
}

template <typename T>
MethodRun run(const AccuracyProblem& problem, const WorldDesc& base, Integrator integrator,
              double dt, RunMode mode) {
    WorldDesc desc = base;
    desc.settings.dt = dt;
    desc.settings.integrator = integrator;
    World<T> world = World<T>::create(desc).value();
    MethodRun result;
    result.steps = steps_for(problem.duration(), dt);
    if (mode == RunMode::Timing) {
        bool unstable = false;
        Stopwatch clock;
        for (std::uint64_t k = 0; k < result.steps; ++k)
            unstable |= world.step() == StepStatus::NonFinite;
        result.seconds = clock.seconds();
        keep(unstable);
        return result;
    }
    const auto measure = problem.measure();
    BatchState state;
    for (std::uint64_t k = 0; k < result.steps; ++k) {
        if (world.step() == StepStatus::NonFinite) {
            result.error = kInfinity;
            return result;
        }
        if (measure->per_step()) {
            copy_state(world, state);
            measure->observe(world.time(), state);
        }
    }
    copy_state(world, state);
    result.error = measure->finish(world.time(), state);
    return result;
}

}  // namespace

std::uint64_t steps_for(double duration, double dt) {
    return static_cast<std::uint64_t>(std::llround(duration / dt));
}

MethodRun run_gust(const AccuracyProblem& problem, const WorldDesc& desc, Integrator integrator,
                   Precision precision, double dt, RunMode mode) {
    return precision == Precision::Double ? run<double>(problem, desc, integrator, dt, mode)
                                          : run<float>(problem, desc, integrator, dt, mode);
}

}  // namespace gust::bench
