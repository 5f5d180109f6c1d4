// Curl noise (Bridson, Hourihan and Nordenstam, "Curl-noise for procedural fluid flow", 2007):
// the air velocity of a turbulence force, the curl of a smooth seeded vector potential, so that
// it is divergence-free by construction and particles it carries stay evenly spread. Internal to
// gust::physics; the law is documented in docs/physics.md ("Turbulence").
//
// Each component of the potential psi is gradient noise (Perlin's, with the quintic fade, so
// psi is C2 and its curl C1) on the integer lattice of xi = x / scale, with its own seed and
// sliding through the lattice along its own axis by `drift` cells (frequency t): the air
// changes in time without a fourth noise dimension. Octave k adds the curl of psi at 2^k xi,
// its velocity weighted 2^-k. The gradients are exact (analytic derivatives of the
// interpolant), not finite differences, so div u is zero up to rounding.
//
// Bit-reproducible: only +, -, *, floor and integer hashing, in a fixed order, no pow, no table,
// no branches on the data; an integer lattice hash rather than a permutation table, so that the
// vectorised evaluation (curl_noise.cpp) needs no gathers. It does the scalar operations lane by
// lane, in their order: the same bits in each instruction set it is compiled for.
#pragma once

#include <cmath>
#include <cstdint>

#include "gust/isa.h"
#include "gust/vec3.h"

namespace gust::detail {

/// A turbulence force as the kernels evaluate it.
template <typename T>
struct Turbulence {
    T speed = 0;      // m/s: the amplitude over the octaves' RMS curl (the air's RMS speed)
    T inv_scale = 0;  // 1/m
    T coupling = 0;   // 1/s
    T frequency = 0;  // lattice cells a second the potential slides
    T drift = 0;      // lattice cells it has slid: frequency times the time sampled (set_time)
    std::uint32_t seed = 0;
    std::uint32_t octaves = 1;
};

/// The RMS of one octave's curl over space, measured (1e6 samples; docs/physics.md): dividing
/// by it makes the amplitude the air's RMS speed.
inline constexpr double kCurlNoiseRms = 1.222;

/// The air velocity of a turbulence at x, m/s, in the kernels' instruction set (kernels.h):
/// the target's baseline (SSE2 on x86-64), AVX2 or AVX-512, each the same bits (no FMA;
/// curl_noise.cpp). Out of line (curl_noise.cpp): a few hundred vector operations an octave,
/// so a call costs little beside it, and the kernels' force variants do not each inline it
/// (inlined, each kernel unit took minutes to compile).
template <typename T>
Vec3<T> turbulence_velocity(const Turbulence<T>& t, const Vec3<T>& x);

/// The same in a given instruction set, which must be available (isa_available; the tests
/// compare them).
template <typename T>
Vec3<T> turbulence_velocity(const Turbulence<T>& t, const Vec3<T>& x, Isa isa);

/// The seed of a turbulence from the world's seed and the force's id.
std::uint32_t turbulence_seed(std::uint64_t world_seed, std::uint32_t force_id);

}  // namespace gust::detail
