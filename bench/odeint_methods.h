// Boost.Odeint's steppers on the accuracy problems, as methods named `odeint:NAME`:
//   euler, runge_kutta4, runge_kutta_dopri5           fixed step, first-order form y' = (v, a)
//   controlled_runge_kutta_dopri5                     adaptive, abs = rel tolerance; its dt
//                                                     column is the mean step T / steps
//   velocity_verlet                                   second-order form a(x, v, t); odeint
//                                                     evaluates a(x1, v0): first order with
//                                                     velocity-dependent forces
//   symplectic_euler, symplectic_rkn_sb3a_mclachlan   separable systems only, a(x)
// Problems with walls have no odeint rows: odeint has no collision events. The state is a
// std::vector<T> in World::get_state's layout with odeint's default range algebra, the way an
// odeint user would write it. Built only when Boost's headers are found (GUST_BENCH_ODEINT).
#pragma once

#include <string>
#include <vector>

#include "bench/method_run.h"

namespace gust::bench {

/// Whether this build has the odeint comparison.
bool odeint_available();

/// The odeint methods (without the "odeint:" prefix) that can run `problem`, in a fixed order;
/// empty when odeint is not built or the problem has walls.
std::vector<std::string> odeint_methods(const AccuracyProblem& problem);

/// Whether `method` is the adaptive one (its parameter is a tolerance, not a step).
bool odeint_is_adaptive(const std::string& method);

/// One run from 0 to the problem's duration: fixed step `parameter` (s), or for the adaptive
/// method the tolerance `parameter`. Only the stepping is timed.
MethodRun run_odeint(const AccuracyProblem& problem, const std::string& method, Precision precision,
                     double parameter, RunMode mode);

}  // namespace gust::bench
