// World<T>: the particle system. Build it from a WorldDesc, call step() at a fixed rate.
//
// T is the scalar type: float for games, double for accuracy work. Both are instantiated in
// world.cpp; there is nothing to instantiate in a consumer.
//
// The step runs in named stages, in this order (StepStage):
//   Emit      spawn the particles due this step (counter-based randomness, capacity-checked)
//   Integrate the plan's kernel: forces, the integrator, swept wall collisions and contact
//   Age       advance ages; particles at the end of their life are swap-removed
//   Validate  stop with a Failure if any position or velocity became non-finite (the kernels
//             without springs check the state as they write it, so this costs no extra pass;
//             WorldSettings::check_finite = false skips it)
// A step splits its particles between WorldSettings::threads threads; the results are the same
// bits for any count (every per-particle update reads only its own particle's state).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "engine/physics/particle_store.h"
#include "engine/physics/step_plan.h"
#include "engine/physics/world_desc.h"

namespace gust {

enum class StepStatus {
    Ok,
    CapacityReached,  // some spawns were dropped: raise WorldSettings::max_particles
    NonFinite,        // the state became NaN or infinite; see World::failure()
};

/// What went wrong when a step returned StepStatus::NonFinite.
struct Failure {
    std::uint64_t step = 0;         // the step (counted from 1) that produced it
    std::uint32_t particle_id = 0;  // the first free particle, in storage order, found
                                    // non-finite (a pinned one only when no free one is)
    std::string quantity;           // "position.x", "velocity.z", ...
};

struct Energy {
    double kinetic = 0.0;    // J, sum of m |v|^2 / 2
    double potential = 0.0;  // J, gravity (-m a . x) plus springs (k_s (|dx| - r)^2 / 2)
    double total() const { return kinetic + potential; }
};

template <typename T>
class World {
public:
    explicit World(const WorldDesc& desc);
    ~World();
    World(World&&) noexcept;
    World& operator=(World&&) noexcept;
    World(const World&) = delete;
    World& operator=(const World&) = delete;

    /// Advances by one fixed step of settings().dt. Allocates nothing once warm (the storage is
    /// reserved to capacity when built). After NonFinite the world stays where it stopped.
    [[nodiscard]] StepStatus step();

    const WorldSettings& settings() const { return settings_; }
    const StepPlan& plan() const { return plan_; }
    const ParticleStore<T>& particles() const { return store_; }
    std::size_t size() const { return store_.size(); }
    double time() const { return double(steps_) * settings_.dt; }
    std::uint64_t steps() const { return steps_; }
    /// Spawns dropped because the capacity was full, since the world was built.
    std::uint64_t dropped_spawns() const { return dropped_spawns_; }
    const Failure& failure() const { return failure_; }

    Energy energy() const;
    /// FNV-1a over the step count, the emitter state and ids, positions and velocities in
    /// storage order: equal hashes mean bit-identical state.
    std::uint64_t state_hash() const;

    // --- The Witkin-Baraff solver interface over the phase-space state ------------------------
    // The state vector is six blocks of size(): x, y, z, vx, vy, vz (the SoA arrays as they are).
    std::size_t dimension() const { return 6 * store_.size(); }
    void get_state(std::span<T> y) const;
    /// Sets positions and velocities from y at time t (s).
    void set_state(std::span<const T> y);
    /// dy/dt at the current state: clears the force accumulators, lets every force add into
    /// them, then gathers (v, f/m) into dydt.
    void derivative(std::span<T> dydt);
    /// Sets the simulated time used by time-dependent forces (the generic integrators' stages).
    void set_stage_time(double t) { stage_time_ = t; }

    /// Snapshot and restore of the whole dynamic state (particles, emitter counters, step count).
    std::vector<std::uint8_t> save_state() const;
    /// False when the bytes were not written by save_state of a world built from the same desc.
    [[nodiscard]] bool load_state(std::span<const std::uint8_t> bytes);

    /// Internal: the compiled forces, springs, walls, emitters and scratch (world_impl.h).
    struct Impl;

private:
    StepStatus emit();
    void spawn(std::size_t emitter, std::uint64_t index);
    void remove(std::size_t slot);
    bool integrate();  // true: the kernel found every particle finite (validate is skipped)
    void age();
    bool validate();

    WorldSettings settings_;
    StepPlan plan_;
    ParticleStore<T> store_;
    std::unique_ptr<Impl> impl_;
    std::uint64_t steps_ = 0;
    std::uint64_t dropped_spawns_ = 0;
    double stage_time_ = 0.0;
    Failure failure_;
};

extern template class World<float>;
extern template class World<double>;

}  // namespace gust
