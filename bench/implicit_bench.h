// `gust bench implicit --out DIR`: the linear solve of implicit Euler on cloths of about 400,
// 10 000 and 100 000 particles (a side x side grid of the cloth demo's structural, shear and
// bend springs, two pinned corners, gravity and drag, World<double> at dt = 1/240 s), against
// Eigen's ConjugateGradient on the same matrix and right-hand side to the same relative
// residual, from the same first guess; and the position error that the CG tolerance adds.
//
//   DIR/implicit.csv            n,solver,iterations,residual,ms_per_step
//       solvers: gust (build_implicit + solve_implicit on one thread: the springs' blocks,
//       the right-hand side, the block-Jacobi preconditioner and CG from the last step's
//       solution, as World steps), gust_2_threads (the same on two threads, the same bits),
//       gust_cold (one thread, from dv = 0), eigen_cg (ConjugateGradient<SparseMatrix<double>,
//       Lower|Upper> with its diagonal preconditioner, compute + solveWithGuess from the same
//       guess, the matrix given), eigen_cg_assembled (the same plus setFromTriplets of A from
//       for_each_entry). iterations: the median over the repeats; residual: the largest
//       ||b - A dv|| / ||b|| over the repeats, recomputed from each solution with the same
//       product; ms_per_step: the median. Each repeat solves the system of the world's next
//       step, after 60 steps of swinging.
//   DIR/implicit_tolerance.csv  tolerance,ms_per_step,position_error_m,error_from_solve_m
//       the 400-particle cloth for 1 s at each tolerance (World::step, one thread):
//       position_error_m the largest distance
//       from a reference run at dt/16 (tolerance 1e-12), error_from_solve_m the largest
//       distance from the run at tolerance 1e-12 and the same dt (what the tolerance adds).
// With Eigen missing (Debian libeigen3-dev, found when gust is configured) the eigen_* rows are
// left out and the run says so.
#pragma once

#include "bench/bench_options.h"

namespace gust::bench {

/// Runs the benchmark; returns a BenchStatus (1 when a file could not be written, 2 for a cloth
/// of more than a million particles).
int run_implicit(const BenchOptions& options);

/// Whether the eigen_* rows are built in (Eigen was found when gust was configured).
bool eigen_available();

}  // namespace gust::bench
