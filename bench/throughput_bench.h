// `gust bench throughput --out DIR`: nanoseconds per particle-step of World<float> on the
// scenes below, against a hand-written fused loop for the same physics and a bandwidth probe
// (handwritten_kernels.h), measured interleaved in the same process.
//
//   gravity_only         gravity alone (auto: the exact Verlet update)
//   gravity_zero_forces  the same with six declared zero-strength forces: drag 0, magnetic
//                        field 0, vortex magnitude 0, tornado with no swirl, lift or inflow,
//                        attractor strength 0, turbulence amplitude 0 (measured interleaved
//                        with gravity_only)
//   gravity_unchecked    gravity_only with WorldSettings::check_finite = false: no Validate
//                        stage, which the hand-written loop does not have either
//   fountain             gravity, drag 0.0004 kg/s on 1 g droplets, a floor with restitution
//                        0.25 and friction 0.4 (assets/scenes/fountain.toml's forces and wall)
//   tornado              gravity, assets/scenes/tornado.toml's tornado and floor
//   turbulence           the tornado's dust in three octaves of turbulence instead
//   cloth                a square cloth of structural springs (w_max dt = 0.83 at 1/240 s, so
//                        auto picks Verlet), drag, gravity, two pinned corners
// The particles of the first five are a burst of a box emitter (so N = 10M needs no 10M
// descriptions); every scene steps at dt = 1/240 s. Each repeat restores the state saved
// after two warm-up steps and times the next four, at every n: the particles are in flight
// (a few hit the floor), so the work per particle is the same at every n. Small worlds get
// more repeats (at least 7, up to 101, until the gust samples add up to 50 ms).
//
//   DIR/throughput.csv            scene,n,threads,ns_per_particle_step,ratio_vs_handwritten,
//                                 ratio_vs_probe
//       ns: the median over the repeats; the ratios: the median of the per-repeat ratios
//       (each repeat times gust, the hand-written loop and the probe back to back).
//   DIR/throughput_reference.csv  scene,n,threads,handwritten_ns_per_particle_step,
//                                 probe_ns_per_particle_step,probe_gb_per_s
//   DIR/zero_forces.csv           n,threads,ns_without,ns_with,ratio
//   DIR/throughput_summary.md
// Every measurement runs at each thread count of --threads (default 1 and 2): the gust worlds
// with WorldSettings::threads, the hand-written loop and the probe split the same way.
#pragma once

#include <string>
#include <vector>

#include "bench/bench_options.h"

namespace gust::bench {

/// The scene names, in the order they run: gravity_only (with gravity_zero_forces), fountain,
/// tornado, cloth.
std::vector<std::string> throughput_scenes();

/// Runs the benchmark; returns a BenchStatus (1 when a file could not be written).
int run_throughput(const BenchOptions& options);

}  // namespace gust::bench
