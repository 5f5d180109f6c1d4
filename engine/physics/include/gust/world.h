// World<T>: the particle system. Create it from a WorldDesc (World::create checks the whole
// description first), call step() at a fixed rate, and drive it between steps from game code.
//
// T is the scalar type: float for games, double for accuracy work. Both are instantiated in
// world.cpp; there is nothing to instantiate in a consumer.
//
// The step runs in named stages, in this order (docs/physics.md, "The step"):
//   Kill      the particles killed since the last step are removed (death events)
//   Integrate the plan's kernel over the particles alive at the step's start: forces, the
//             integrator, swept wall collisions and contact (impact events)
//   Emit      the particles due inside the step, each placed where its emitter is at its spawn
//             time t_k and advanced from t_k to the step's end; bursts from emit(); the
//             sub-emitters of this step's impacts (birth and impact events)
//   Age       advance ages; particles at the end of their life are swap-removed (death
//             events), and the sub-emitters of those deaths spawn at the step's end
//   Validate  stop with a Failure if any position or velocity became non-finite (the kernels
//             without springs check the state as they write it, so this costs no extra pass;
//             WorldSettings::check_finite = false skips it)
// A step splits its particles between WorldSettings::threads threads; the results, events
// included, are the same bits for any count (every per-particle update reads only its own
// particle's state).
//
// Between steps, game code may spawn and kill particles, fire bursts, move emitters, and add,
// change or remove forces and planes. A change that needs other kernels or arrays (a force
// appears, a spawned particle breaks the uniform mass) recompiles the step plan then; the
// steady state allocates nothing.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "gust/events.h"

#include "gust/particle_store.h"
#include "gust/step_plan.h"
#include "gust/world_desc.h"

namespace gust {

struct Emission;
namespace detail {
struct EmitterState;
}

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

/// One broken rule of a description: where (the field's path, "planes[0].normal",
/// "particles[3].mass", "springs[2].b", "emitters[1].lifetime") and what.
struct DescError {
    std::string path;
    std::string message;
};

/// Every broken rule of desc, in field order (settings, particles, springs, forces, planes,
/// emitters); empty when World<T>::create will succeed. The scene loader maps these paths to
/// file:line:col, so a file and a description filled in code are checked by the same rules.
std::vector<DescError> validate(const WorldDesc& desc);

/// "path: message" lines, one per error, for an exception or a log.
std::string format_errors(const std::vector<DescError>& errors);

/// What World<T>::create returns: the world, or every error of the description.
template <typename W>
class [[nodiscard]] Created {
public:
    explicit Created(W world) : world_(std::move(world)) {}
    explicit Created(std::vector<DescError> errors) : errors_(std::move(errors)) {}

    bool ok() const { return world_.has_value(); }
    explicit operator bool() const { return ok(); }
    const std::vector<DescError>& errors() const { return errors_; }
    /// The world; throws std::invalid_argument listing the errors when !ok().
    W value() && {
        check();
        return std::move(*world_);
    }
    W& value() & {
        check();
        return *world_;
    }

private:
    void check() const {
        if (!world_)
            throw std::invalid_argument("invalid WorldDesc:\n" + format_errors(errors_));
    }
    std::optional<W> world_;
    std::vector<DescError> errors_;
};

template <typename T>
class World {
public:
    /// Checks desc (validate()) and builds the world, or returns every error. Throws
    /// std::runtime_error when GUST_ISA asks for an instruction set that this build or this CPU
    /// does not have (gust/isa.h).
    static Created<World> create(const WorldDesc& desc);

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
    double time() const { return time_after(steps_); }
    std::uint64_t steps() const { return steps_; }
    /// Spawns dropped because the capacity was full, since the world was built.
    std::uint64_t dropped_spawns() const { return dropped_spawns_; }

    // --- Run-time control (between steps) ----------------------------------------------------
    // Descriptions passed here are checked by the same rules as create(); a broken one throws
    // std::invalid_argument naming the field (e.g. "planes[2].normal: must be non-zero") and
    // changes nothing. An unknown or removed id throws std::out_of_range.

    /// A new particle, alive at once in slot size() - 1, with the next id. Returns an invalid
    /// id (ParticleId::valid() false) when the world is at WorldSettings::max_particles; with
    /// max_particles 0 the capacity grows instead (an allocation, outside the steady state).
    ParticleId spawn(const ParticleDesc& particle);
    /// Removes the particle before the next step moves it (a death event in that step). False
    /// when it is not alive (or already killed).
    bool kill(ParticleId id);
    /// The particle's slot in particles() while it is alive; O(1).
    std::optional<std::size_t> find(ParticleId id) const;

    /// `count` more particles from the emitter at the start of the next step (a burst).
    void emit(EmitterId emitter, std::uint32_t count);
    /// The emitter reaches this pose at the end of the next step; the particles due during that
    /// step start along the way, at their spawn times (position linear, direction normalised
    /// linear). Replaces the emitter's path, if it had one.
    void set_emitter_transform(EmitterId emitter, const Vec3d& position, const Vec3d& direction);
    /// An inactive emitter's rate and scheduled bursts spawn nothing (emit() still fires, and
    /// an inactive sub-emitter ignores its events); its rate clock stops while it is off, so
    /// switching it back on releases no backlog.
    void set_emitter_active(EmitterId emitter, bool active);
    EmitterId add_emitter(const EmitterDesc& emitter);

    ForceId add_force(const ForceDesc& force);
    void set_force(ForceId id, const ForceDesc& force);
    void remove_force(ForceId id);

    PlaneId add_plane(const PlaneDesc& plane, const Vec3d& velocity = {});
    /// Replaces the plane from the next step on; `velocity` (m/s) moves it (its part along the
    /// normal: an infinite plane sliding along itself is the same plane), and collisions see
    /// it where it is at each moment of a step.
    void set_plane(PlaneId id, const PlaneDesc& plane, const Vec3d& velocity = {});
    void remove_plane(PlaneId id);

    /// Colliders (gust/colliders.h), as planes: add_collider returns the next id of its kind;
    /// `velocity` (m/s) translates it from the next step on, and collisions see it where it is
    /// at each moment of a step. Errors in the description throw DescErrors, as for planes.
    template <typename Desc>
    ColliderId<Desc> add_collider(const Desc& collider, const Vec3d& velocity = {});
    template <typename Desc>
    void set_collider(ColliderId<Desc> id, const Desc& collider, const Vec3d& velocity = {});
    template <typename Desc>
    void remove_collider(ColliderId<Desc> id);
    SphereId add_sphere(const SphereDesc& s, const Vec3d& v = {}) { return add_collider(s, v); }
    void set_sphere(SphereId id, const SphereDesc& s, const Vec3d& v = {}) {
        set_collider(id, s, v);
    }
    void remove_sphere(SphereId id) { remove_collider(id); }
    BoxId add_box(const BoxDesc& b, const Vec3d& v = {}) { return add_collider(b, v); }
    void set_box(BoxId id, const BoxDesc& b, const Vec3d& v = {}) { set_collider(id, b, v); }
    void remove_box(BoxId id) { remove_collider(id); }
    CapsuleId add_capsule(const CapsuleDesc& c, const Vec3d& v = {}) { return add_collider(c, v); }
    void set_capsule(CapsuleId id, const CapsuleDesc& c, const Vec3d& v = {}) {
        set_collider(id, c, v);
    }
    void remove_capsule(CapsuleId id) { remove_collider(id); }
    HeightfieldId add_heightfield(const HeightfieldDesc& h, const Vec3d& v = {}) {
        return add_collider(h, v);
    }
    void set_heightfield(HeightfieldId id, const HeightfieldDesc& h, const Vec3d& v = {}) {
        set_collider(id, h, v);
    }
    void remove_heightfield(HeightfieldId id) { remove_collider(id); }

    /// What the last step produced, as selected by WorldSettings::events, in an order that does
    /// not depend on the thread count (docs/physics.md, "Events").
    std::span<const Event> events() const;
    const Failure& failure() const { return failure_; }

    Energy energy() const;
    /// FNV-1a over the step count, the particle count, the next id, each emitter's spawn
    /// counter, and the ids, positions, velocities (and ages) in storage order: equal hashes
    /// mean bit-identical particles.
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
    /// Sets the simulated time at which derivative() evaluates time-dependent forces (a
    /// turbulence's air); step() samples them once a step, when its scheme evaluates them.
    void set_stage_time(double t) { stage_time_ = t; }

    /// Snapshot and restore of the whole dynamic state: particles, emitters as they are now
    /// (pose, activity, counters, pending bursts), forces and planes with every run-time change,
    /// pending kills, the step count. A world created from the original description continues
    /// bit-identically after load_state.
    std::vector<std::uint8_t> save_state() const;
    /// False when the bytes were not written by save_state of a world built from the same desc.
    [[nodiscard]] bool load_state(std::span<const std::uint8_t> bytes);

    /// Internal: the compiled forces, springs, walls, emitters and scratch (world_impl.h).
    struct Impl;

private:
    /// s, the time after `steps` steps: k dt rounded once, never a running sum. Every step-end
    /// time (ages, births, impacts, the snapshot check) comes from here, so they agree to the bit.
    double time_after(std::uint64_t steps) const { return double(steps) * settings_.dt; }
    /// Builds from a description that validate() accepts: only create() calls it.
    explicit World(const WorldDesc& desc);
    /// (Re)builds the plan, the compiled forces, planes and springs, and the arrays and
    /// scratch they need, from the live description; keeps every particle.
    void compile();
    void allocate(std::size_t capacity);
    void compile_springs();
    /// m: the [collisions] radius, 0 without [collisions].
    double common_radius() const;
    void place_planes();
    /// Compiles the live description's colliders where they are now (engine/physics/colliders).
    void place_colliders();
    /// The index in desc.colliders of the collider of kind Desc with this id.
    template <typename Desc>
    std::size_t collider_index(ColliderId<Desc> id) const;  // throws std::out_of_range
    detail::EmitterState& emitter_state(EmitterId id);
    std::size_t plane_index(PlaneId id) const;  // throws std::out_of_range
    /// No room for another particle: the store is full, or every id has been given out.
    bool full() const;

    // The stages of step().
    void kill_pending();
    bool integrate();  // true: the kernel found every particle finite (validate is skipped)
    StepStatus emit();
    void age();
    bool validate();

    /// Spawns the sub-emitters' particles for the events from index `first` on (and for the
    /// events those spawns add).
    void spawn_triggered(std::size_t first);
    /// A particle of `emitter` born at time t inside the step, advanced to its end; false (and
    /// counted as dropped) when the world is full.
    bool give_birth(std::uint32_t emitter, const Emission& em, double t);
    Event death_event(std::size_t slot, double t) const;
    /// Stores a particle in the next slot with the next id; returns the slot.
    std::size_t append(const ParticleDesc& particle);
    void remove(std::size_t slot);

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
