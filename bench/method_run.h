// Running one method on one accuracy problem: the gust integrators through World<T>, and the
// Boost.Odeint steppers on the same equations (odeint_methods.h).
#pragma once

#include <cstdint>
#include <limits>
#include <string_view>

#include "bench/accuracy_problem.h"
#include "gust/integrator.h"

namespace gust::bench {

enum class Precision { Double, Float };

/// "double" or "float", as the CSV files write it.
constexpr std::string_view precision_name(Precision p) {
    return p == Precision::Double ? "double" : "float";
}

/// An error run measures (observing every step where the problem needs it) and is not timed;
/// a timing run only steps.
enum class RunMode { Error, Timing };

struct MethodRun {
    double error = std::numeric_limits<double>::quiet_NaN();    // the problem's error measure
    double seconds = std::numeric_limits<double>::quiet_NaN();  // wall time of the stepping, s
    std::uint64_t steps = 0;                                    // steps taken
};

/// One run of a gust integrator from t = 0 to the problem's duration at step dt (s): the
/// World is built first, and only the stepping is timed. A run that became non-finite has
/// error infinity.
MethodRun run_gust(const AccuracyProblem& problem, const WorldDesc& desc, Integrator integrator,
                   Precision precision, double dt, RunMode mode);

/// The number of fixed steps of size dt that cover `duration` (rounded to the nearest).
std::uint64_t steps_for(double duration, double dt);

}  // namespace gust::bench
