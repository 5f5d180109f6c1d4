// The step plan: a scene compiled once into the work its step needs and nothing else.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "gust/integrator.h"
#include "gust/world_desc.h"

namespace gust {

/// particles: the most that a world without WorldSettings::max_particles reserves for its
/// emitters (and grows to for World::emit bursts); World::spawn grows past it.
inline constexpr std::size_t kDefaultCapacity = std::size_t(1) << 20;
/// particles: the most WorldSettings::max_particles may ask for (134 217 728: 10.7 GB of
/// particle arrays in double), so that no number in a description allocates without bound.
inline constexpr std::size_t kMaxCapacity = std::size_t(1) << 27;
/// With [collisions]: the most radii of their own the particles of a world may have between
/// them (the walls are compiled once for each radius, and moved each step for each).
inline constexpr std::size_t kMaxRadii = 64;

struct StepPlan {
    Integrator requested = Integrator::Auto;
    Integrator integrator = Integrator::Verlet;  // resolved: never Auto
    std::string reason;                          // why this integrator (for auto: the rule)

    // Forces after merging and dropping the ones that cost nothing: all gravity terms are one
    // acceleration, all drag one coefficient, all magnetic fields one field.
    bool gravity = false;
    bool drag = false;
    bool magnetic = false;
    Vec3d gravity_acceleration;     // m/s^2, the sum of every gravity force
    double drag_coefficient = 0.0;  // kg/s, the sum of every drag force
    Vec3d magnetic_field;     // T, the sum of every magnetic field (zero when nothing is charged)
    bool fields = false;      // vortex, tornado and turbulence fields whose air moves particles
    bool attractors = false;  // attractors of non-zero strength
    bool springs = false;
    bool planes = false;
    bool colliders = false;   // spheres, boxes, capsules, height fields
    bool collisions = false;  // particles collide with each other ([collisions])
    /// With collisions: the Gauss-Seidel sweeps of resting contacts a step makes, and the
    /// approach speed below which two particles meet as resting contact, without a bounce.
    int contact_iterations = 0;
    double rest_speed = 0.0;  // m/s
    /// With collisions: the radii of their own that particles have, increasing, none the
    /// [collisions] radius (empty: every particle has that one, and no radius array exists).
    std::vector<double> radii;
    bool emitters = false;

    bool needs_charge = false;  // a charge array is allocated
    bool needs_age = false;     // age and lifetime arrays are allocated
    /// Only constant forces (gravity, or nothing): the update x += v h + a h^2/2, v += a h is
    /// the exact solution, whatever the integrator.
    bool constant_acceleration = false;
    /// Some force depends on the velocity (drag, magnetic, fields, spring damping).
    bool velocity_dependent = false;
    /// Some explicit particle is pinned (emitted particles never are).
    bool pinned = false;
    /// Every particle, explicit or emitted, has the same mass (`mass`), none is pinned: the
    /// kernels without springs then read no mass arrays.
    bool uniform_mass = false;
    double mass = 0.0;  // kg, the common mass when uniform_mass

    double spring_omega_bound = 0.0;  // rad/s, Gershgorin bound on the largest spring frequency
    std::size_t capacity = 0;         // particles

    /// One line a field, for `gust simulate --verbose` and the docs.
    std::string describe() const;
};

/// What a force reads besides the particle's mass, so that the plan knows which stages and
/// arrays the force needs: a force that reads the velocity makes the step velocity-dependent
/// (Verlet and Boris solve its linear part implicitly), one that reads the charge needs the
/// charge array. No force reads the time at each stage: a turbulence's air changes in time but
/// is sampled once a step, when the scheme's kernel evaluates its forces (force_sample_time in
/// engine/physics/force_set.h; docs/physics.md, "Turbulence"), except through derivative(),
/// which samples it at the stage time that World::set_stage_time gives.
struct ForceReads {
    bool position = false;
    bool velocity = false;
    bool time = false;
    bool charge = false;
};

/// gravity: nothing; drag: velocity; magnetic: velocity and charge; vortex and tornado:
/// position and velocity (a relaxation towards the air's velocity); attractor: position.
ForceReads force_reads(const ForceDesc& force);

/// What particles added at run time (World::spawn) bring into a plan beyond the description.
struct SpawnedTraits {
    bool charge = false;         // one has a non-zero charge
    bool pinned = false;         // one is pinned
    std::optional<double> mass;  // kg, the first one's mass
    bool mixed_mass = false;     // their masses differ
    std::vector<double> radii;   // m, with [collisions]: radii of their own, as for StepPlan
};

/// With [collisions]: the distinct radii of their own that the description's particles and
/// the spawned ones have, increasing, leaving out the [collisions] radius (StepPlan::radii).
std::vector<double> own_radii(const WorldDesc& desc, const SpawnedTraits& spawned = {});

/// Builds the plan for a description (World does this; exposed for the loader and tests),
/// with what run-time spawns brought in.
StepPlan make_step_plan(const WorldDesc& desc, const SpawnedTraits& spawned = {});

/// Upper bound on the largest angular frequency of the spring network, rad/s: Gershgorin's
/// theorem on M^-1/2 K M^-1/2 with K the stiffness matrix at rest, so
///   w_max^2 <= max_i sum_{springs s at i} k_s (1/m_i + 1/sqrt(m_i m_j)).
/// Pinned particles count as infinitely heavy.
double spring_frequency_bound(const WorldDesc& desc);

/// The largest stable w*h of an integrator on the damped oscillator x'' + 2 zeta w x' + w^2 x = 0
/// (from each scheme's amplification factor; docs/physics.md derives them). Infinite for
/// implicit Euler, which is A-stable.
double stability_limit(Integrator integrator, double zeta);

}  // namespace gust
