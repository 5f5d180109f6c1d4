// Reading work-precision curves: observed orders and the cost of reaching an error.
#pragma once

#include <string>
#include <vector>

namespace gust::bench {

struct WorkPoint {
    double dt = 0.0;       // s (the mean step for an adaptive method)
    double error = 0.0;    // the problem's error measure
    double seconds = 0.0;  // wall seconds per simulated second
};

/// One method on one problem in one precision, points from the coarsest step to the finest.
struct WorkCurve {
    std::string problem;
    std::string method;     // "rk4", "odeint:runge_kutta4", ...
    std::string precision;  // "double" or "float"
    std::vector<WorkPoint> points;
};

/// The least-squares slope of log(error) against log(dt) over the points whose error is finite
/// and above `floor` (below it rounding, not the scheme, sets the error), the finest
/// `finest` of them when `finest` > 0 (the asymptotic range: the coarsest steps can be
/// outside it). NaN with fewer than two such points.
double observed_order(const WorkCurve& curve, double floor, std::size_t finest = 0);

/// The cost of reaching `target`: seconds per simulated second interpolated log-log between
/// the two runs whose errors bracket it. When the coarsest run is already below the target,
/// its cost (an upper bound; `bound` is set). NaN when no run reaches the target.
double seconds_at_error(const WorkCurve& curve, double target, bool* bound = nullptr);

/// The smallest finite error of the curve (its floor in that precision); NaN if none.
double best_error(const WorkCurve& curve);

}  // namespace gust::bench
