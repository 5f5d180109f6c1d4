#include "bench/work_precision.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gust::bench {

double observed_order(const WorkCurve& curve, double floor, std::size_t finest) {
    std::vector<WorkPoint> used;
    for (const WorkPoint& p : curve.points) {
        if (std::isfinite(p.error) && p.error > floor && p.dt > 0.0)
            used.push_back(p);
    }
    std::sort(used.begin(), used.end(),
              [](const WorkPoint& a, const WorkPoint& b) { return a.dt < b.dt; });
    if (finest > 0 && used.size() > finest)
        used.resize(finest);
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const WorkPoint& p : used) {
        const double x = std::log(p.dt);
        const double y = std::log(p.error);
        n += 1, sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    const double denominator = n * sxx - sx * sx;
    if (n < 2 || denominator <= 0.0)
        return std::numeric_limits<double>::quiet_NaN();
    return (n * sxy - sx * sy) / denominator;
}

double seconds_at_error(const WorkCurve& curve, double target, bool* bound) {
    if (bound != nullptr)
        *bound = false;
    const auto& p = curve.points;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (!(std::isfinite(p[i].error) && p[i].error <= target))
            continue;
        if (i == 0 || !std::isfinite(p[i - 1].error) || p[i - 1].error <= p[i].error ||
            p[i].error <= 0.0) {
            if (bound != nullptr)
                *bound = i == 0 || p[i].error <= 0.0;
            return p[i].seconds;
        }
        // log-log interpolation between run i-1 (above the target) and run i (at or below).
        const double e0 = std::log(p[i - 1].error), e1 = std::log(p[i].error);
        const double s0 = std::log(p[i - 1].seconds), s1 = std::log(p[i].seconds);
        const double f = (std::log(target) - e0) / (e1 - e0);
        return std::exp(s0 + f * (s1 - s0));
    }
    return std::numeric_limits<double>::quiet_NaN();
}

double best_error(const WorkCurve& curve) {
    double best = std::numeric_limits<double>::quiet_NaN();
    for (const WorkPoint& p : curve.points) {
        if (std::isfinite(p.error) && !(p.error >= best))
            best = p.error;
    }
    return best;
}

}  // namespace gust::bench
