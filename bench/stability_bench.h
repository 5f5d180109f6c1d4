// `gust bench stability --out DIR`: where each integrator stops being stable, measured by
// running World<double>, against theory; and the stress tests of issue 4.
//
//   DIR/stability.csv          integrator,zeta,measured,theory
//       measured: the largest stable w*dt found by bisection on a particle hanging from a pinned
//       anchor on a spring (w = 1 rad/s, damping ratio zeta from the spring's k_d), where a
//       run of `steps` steps is unstable when it becomes non-finite, leaves the linear range,
//       or its amplitude sqrt(d^2 + (v/w)^2) is larger in the last quarter of the run than in
//       the first (by 1e-4 relative). `inf`: stable up to w*dt = 1e4.
//       theory: the closed forms (symplectic Euler 2(sqrt(1+z^2)-z), Verlet 2 and RK4 2 sqrt 2
//       undamped, explicit Euler 2z), else the spectral radius of the scheme's amplification
//       matrix (gust::stability_limit); `inf` for the A-stable implicit Euler.
//   DIR/energy.csv             integrator,h_omega,steps,max_rel_energy_error,theory,
//                              early_window_max,late_window_max
//       velocity Verlet's energy error over 1e6 steps against (h w)^2/4, and the first tenth
//       of the run against the last (no drift).
//   DIR/stiffness_warning.csv  integrator,zeta,warning_threshold,measured,relative_difference
//       the w*dt at which the scene loader starts warning that a spring is too stiff, found by
//       bisection on generated scene text, against the measured limit.
//   DIR/checks.csv             check,integrator,precision,measured,limit,passed
//       stiff chains and cloth with mass ratios 1:1e6 under implicit Euler (finite, the
//       energy never rises), 10 000 particles at up to 1000 m/s in a box (none escapes), a
//       spring past each integrator's limit (reported NonFinite, never a NaN state with Ok).
//   DIR/stability_summary.md   the tables of docs/benchmarks.md
#pragma once

#include "bench/bench_options.h"

namespace gust::bench {

/// Runs the benchmark; returns a BenchStatus (1 when a file could not be written).
int run_stability(const BenchOptions& options);

}  // namespace gust::bench
