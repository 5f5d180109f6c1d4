// World<T>'s private parts, shared by the files that implement its stages. Internal.
#pragma once

#include <vector>

#include "engine/physics/force_set.h"
#include "engine/physics/plane_collision.h"
#include "engine/physics/spring_set.h"
#include "engine/physics/world.h"

namespace gust {

template <typename T>
struct World<T>::Impl {
    double dt = 0.0;  // s, the fixed step
    detail::ForceSet<T> forces;
    detail::Terms terms;
    detail::SpringSet<T> springs;
    std::vector<detail::Plane<T>> planes;
    detail::ContactTolerances<T> tolerances;

    std::vector<EmitterDesc> emitters;
    std::vector<std::uint64_t> spawned;  // particles spawned so far, per emitter (the counter)
    std::uint32_t next_id = 0;
    std::uint32_t explicit_count = 0;

    /// Slots [0, accel_valid) hold a valid acceleration cache in f (Verlet's a_n); particles
    /// spawned or set since are recomputed before the next kick.
    std::size_t accel_valid = 0;

    // Scratch, sized to capacity when built, only for the plans that use it.
    std::vector<T> y0, k1, k2, k3, k4, yt;  // generic integrators: 6 * capacity each
    std::vector<T> sx, sy, sz;              // spring force of the fused kernels
    std::vector<T> hx, hy, hz;              // half-step velocities (Verlet with damped springs)
    std::vector<T> px0, py0, pz0, pvx0, pvy0, pvz0;  // step-start state (multi-pass + walls)
    std::vector<T> cg_r, cg_z, cg_p, cg_q, cg_x, cg_b, cg_diag;  // implicit Euler: 3 * capacity
    std::vector<T> cg_damping;                                   // implicit Euler: capacity
    std::vector<detail::SpringJacobian<T>> jacobians;            // implicit Euler: per spring
};

namespace detail {

/// Fused kernels (world_fused.cpp).
template <typename T>
void integrate_fused(World<T>& world, typename World<T>::Impl& impl, ParticleStore<T>& store,
                     Integrator integrator, double t);
/// Explicit Euler, midpoint and RK4 over the solver interface (world_generic.cpp).
template <typename T>
void integrate_generic(World<T>& world, typename World<T>::Impl& impl, ParticleStore<T>& store,
                       Integrator integrator, double t);
/// Baraff-Witkin implicit Euler (world_implicit.cpp).
template <typename T>
void integrate_implicit(typename World<T>::Impl& impl, ParticleStore<T>& store,
                        const WorldSettings& settings, double t);
/// Walls applied after a generic step, from the step-start state in the 6-block vector y0.
template <typename T>
void collide_after_step(typename World<T>::Impl& impl, ParticleStore<T>& store, T h,
                        const std::vector<T>& y0);

}  // namespace detail
}  // namespace gust
