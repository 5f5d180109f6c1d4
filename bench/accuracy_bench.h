// `gust bench accuracy --out DIR`: run time against error on the problems with closed forms
// (accuracy_problem.h), for every gust integrator and the Boost.Odeint steppers, in double and
// float, with dt halving from 1/30 s to 1/3840 s.
//
// Writes
//   DIR/work_precision.csv     problem,method,precision,dt,error,seconds_per_sim_second
//                              (seconds: the median of the timed runs after a warm-up)
//   DIR/accuracy_summary.md    observed orders, the fastest method at errors 1e-3, 1e-6 and
//                              1e-9, each gust integrator against its odeint counterpart
//   DIR/work_precision_PROBLEM.png, DIR/work_precision_PROBLEM_float.png
//                              log-log error against time, one line per method (gnuplot)
//   DIR/plots/                 the gnuplot scripts and data behind the PNG files
#pragma once

#include "bench/bench_options.h"

namespace gust::bench {

/// Runs the benchmark; returns a BenchStatus (1 when a file could not be written).
int run_accuracy(const BenchOptions& options);

}  // namespace gust::bench
