#include "bench/odeint_methods.h"

#include <algorithm>
#include <utility>

#include "bench/stopwatch.h"

#ifdef GUST_BENCH_ODEINT
#include <boost/numeric/odeint.hpp>
#endif

namespace gust::bench {

#ifdef GUST_BENCH_ODEINT
namespace {

namespace ode = boost::numeric::odeint;

template <typename T>
using State = std::vector<T>;

/// y' = (v, a(x, v)) over the 6n-vector.
template <typename T>
struct FirstOrderSystem {
    const AccuracyProblem* problem;
    std::size_t n3;
    void operator()(const State<T>& y, State<T>& dydt, T /*t*/) const {
        std::copy_n(y.data() + n3, n3, dydt.data());
        problem->acceleration(y.data(), y.data() + n3, dydt.data() + n3);
    }
};

/// x'' = a(x, v) for velocity Verlet.
template <typename T>
struct SecondOrderSystem {
    const AccuracyProblem* problem;
    void operator()(const State<T>& x, const State<T>& v, State<T>& a, T /*t*/) const {
        problem->acceleration(x.data(), v.data(), a.data());
    }
};

/// p' = a(q) for the symplectic steppers (q' = p is implied); the velocity is not read.
template <typename T>
struct MomentumSystem {
    const AccuracyProblem* problem;
    const State<T>* unused_velocity;
    void operator()(const State<T>& q, State<T>& dpdt) const {
        problem->acceleration(q.data(), unused_velocity->data(), dpdt.data());
    }
};

template <typename T>
State<T> initial(const BatchState& s) {
    State<T> y;
    for (const std::vector<double>* a : {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz})
        for (double value : *a)
            y.push_back(T(value));
    return y;
}

template <typename T>
void to_batch(const T* x, const T* v, std::size_t n, BatchState& out) {
    out.assign(n, x, x + n, x + 2 * n, v, v + n, v + 2 * n);
}

/// Steps `steps` times with do_step(system, state, t, dt), observing after each step.
template <typename T, typename Stepper, typename System, typename StateT, typename Observe>
MethodRun fixed(Stepper& stepper, System system, StateT& state, double dt, std::uint64_t steps,
                RunMode mode, Observe&& observe) {
    MethodRun result;
    result.steps = steps;
    const T h = T(dt);
    if (mode == RunMode::Timing) {
        Stopwatch clock;
        for (std::uint64_t k = 0; k < steps; ++k)
            stepper.do_step(system, state, T(double(k) * dt), h);
        result.seconds = clock.seconds();
        keep(state);
        return result;
    }
    for (std::uint64_t k = 0; k < steps; ++k) {
        stepper.do_step(system, state, T(double(k) * dt), h);
        observe(double(k + 1) * dt, k + 1 == steps);
    }
    return result;
}

template <typename T>
MethodRun run(const AccuracyProblem& problem, const std::string& method, double parameter,
              RunMode mode) {
    const WorldDesc desc = problem.desc();
    const BatchState start = initial_state(desc);
    const std::size_t n = start.size();
    const std::size_t n3 = 3 * n;
    const double duration = problem.duration();
    const std::uint64_t steps = steps_for(duration, parameter);
    const auto measure = problem.measure();
    BatchState batch;
    MethodRun result;

    // First-order form: one 6n-vector.
    if (method == "euler" || method == "runge_kutta4" || method == "runge_kutta_dopri5" ||
        method == "controlled_runge_kutta_dopri5") {
        State<T> y = initial<T>(start);
        const FirstOrderSystem<T> system{&problem, n3};
        auto observe = [&](double t, bool last) {
            if (measure->per_step() || last) {
                to_batch(y.data(), y.data() + n3, n, batch);
                if (last)
                    result.error = measure->finish(t, batch);
                else
                    measure->observe(t, batch);
            }
        };
        MethodRun r;
        if (method == "euler") {
            ode::euler<State<T>, T, State<T>, T> stepper;
            r = fixed<T>(stepper, system, y, parameter, steps, mode, observe);
        } else if (method == "runge_kutta4") {
            ode::runge_kutta4<State<T>, T, State<T>, T> stepper;
            r = fixed<T>(stepper, system, y, parameter, steps, mode, observe);
        } else if (method == "runge_kutta_dopri5") {
            ode::runge_kutta_dopri5<State<T>, T, State<T>, T> stepper;
            r = fixed<T>(stepper, system, y, parameter, steps, mode, observe);
        } else {
            using Dopri = ode::runge_kutta_dopri5<State<T>, T, State<T>, T>;
            auto stepper = ode::make_controlled(T(parameter), T(parameter), Dopri());
            const T t_end = T(duration);
            const T dt0 = T(duration / 100.0);
            if (mode == RunMode::Timing) {
                Stopwatch clock;
                r.steps = ode::integrate_adaptive(stepper, system, y, T(0), t_end, dt0);
                r.seconds = clock.seconds();
                keep(y);
            } else {
                auto observer = [&](const State<T>& state, T t) {
                    if (measure->per_step()) {
                        to_batch(state.data(), state.data() + n3, n, batch);
                        measure->observe(double(t), batch);
                    }
                };
                r.steps = ode::integrate_adaptive(stepper, system, y, T(0), t_end, dt0, observer);
                to_batch(y.data(), y.data() + n3, n, batch);
                result.error = measure->finish(duration, batch);
            }
        }
        r.error = result.error;
        return r;
    }

    // Second-order forms: (x, v) as a pair of 3n-vectors.
    std::pair<State<T>, State<T>> xv;
    {
        State<T> y = initial<T>(start);
        xv.first.assign(y.begin(), y.begin() + std::ptrdiff_t(n3));
        xv.second.assign(y.begin() + std::ptrdiff_t(n3), y.end());
    }
    auto observe = [&](double t, bool last) {
        if (measure->per_step() || last) {
            to_batch(xv.first.data(), xv.second.data(), n, batch);
            if (last)
                result.error = measure->finish(t, batch);
            else
                measure->observe(t, batch);
        }
    };
    const State<T> zero(n3, T(0));
    MethodRun r;
    if (method == "velocity_verlet") {
        ode::velocity_verlet<State<T>, State<T>, T, State<T>, T, T> stepper;
        r = fixed<T>(stepper, SecondOrderSystem<T>{&problem}, xv, parameter, steps, mode, observe);
    } else if (method == "symplectic_euler") {
        ode::symplectic_euler<State<T>, State<T>, T, State<T>, State<T>, T> stepper;
        r = fixed<T>(stepper, MomentumSystem<T>{&problem, &zero}, xv, parameter, steps, mode,
                     observe);
    } else if (method == "symplectic_rkn_sb3a_mclachlan") {
        ode::symplectic_rkn_sb3a_mclachlan<State<T>, State<T>, T, State<T>, State<T>, T> stepper;
        r = fixed<T>(stepper, MomentumSystem<T>{&problem, &zero}, xv, parameter, steps, mode,
                     observe);
    }
    r.error = result.error;
    return r;
}

}  // namespace

bool odeint_available() {
    return true;
}

std::vector<std::string> odeint_methods(const AccuracyProblem& problem) {
    if (problem.has_walls())
        return {};
    std::vector<std::string> out = {"euler", "runge_kutta4", "runge_kutta_dopri5",
                                    "controlled_runge_kutta_dopri5", "velocity_verlet"};
    if (problem.separable()) {
        out.push_back("symplectic_euler");
        out.push_back("symplectic_rkn_sb3a_mclachlan");
    }
    return out;
}

bool odeint_is_adaptive(const std::string& method) {
    return method == "controlled_runge_kutta_dopri5";
}

MethodRun run_odeint(const AccuracyProblem& problem, const std::string& method, Precision precision,
                     double parameter, RunMode mode) {
    return precision == Precision::Double ? run<double>(problem, method, parameter, mode)
                                          : run<float>(problem, method, parameter, mode);
}

#else  // no Boost: the comparison is left out, and says so.

bool odeint_available() {
    return false;
}
std::vector<std::string> odeint_methods(const AccuracyProblem&) {
    return {};
}
bool odeint_is_adaptive(const std::string&) {
    return false;
}
MethodRun run_odeint(const AccuracyProblem&, const std::string&, Precision, double, RunMode) {
    return {};
}

#endif

}  // namespace gust::bench
