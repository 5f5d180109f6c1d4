// World<T>'s private parts, shared by the files that implement its stages. Internal.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <span>
#include <type_traits>
#include <vector>

#include "engine/core/thread_pool.h"
#include "engine/physics/collision.h"
#include "engine/physics/force_set.h"
#include "engine/physics/id_map.h"
#include "engine/physics/implicit_solver.h"
#include "engine/physics/ivdep.h"
#include "engine/physics/particle_contacts.h"
#include "engine/physics/spring_set.h"
#include "gust/world.h"

namespace gust {

namespace detail {

/// A plane or collider of the live description as it moves: its description's position is
/// where it was at step `since`, and it moves at `velocity` from then on.
struct Motion {
    std::uint32_t id = 0;
    Vec3d velocity;  // m/s (only the part along the normal matters)
    std::uint64_t since = 0;
};

/// An emitter as it is now: its pose, its rate clock, its counter and its pending burst.
struct EmitterState {
    bool active = true;
    Vec3d position;         // m, at the start of the next step (from set_emitter_transform)
    Vec3d direction;        // unit
    bool moving = false;    // a target pose was set for the next step
    Vec3d target_position;  // m, reached at the end of the next step
    Vec3d target_direction;
    double paused = 0.0;        // s of its [start, stop] window spent inactive
    std::uint64_t spawned = 0;  // particles spawned so far (the random stream's counter)
    std::uint64_t pending = 0;  // World::emit, spawned at the next step's start
    std::vector<Burst> bursts;  // the description's, in time order
};

/// Where the wall stage writes the impacts of one range of particles (World::Impl::logs).
/// Kernels get a null log when the world records no impacts: then nothing is written, and the
/// only cost is a test of the pointer in the rare branch where a particle is at a wall.
template <typename T>
struct ImpactLog {
    std::vector<Event>* out = nullptr;
    const std::uint32_t* ids = nullptr;       // ParticleStore::id
    const std::uint32_t* emitters = nullptr;  // ParticleStore::emitter, null without emitters
    std::uint64_t step = 0;                   // the step being taken, counted from 1
    double t0 = 0.0;                          // s, the time at its start
    double t1 = 0.0;                          // s, the time at its end, (steps + 1) dt

    /// An impact of the particle in `slot` at `at` seconds into the step.
    void record(std::size_t slot, T at, const Vec3<T>& x, const Vec3<T>& v_before,
                const Vec3<T>& v_after, const Plane<T>& p) const {
        Event e;
        e.kind = EventKind::Impact;
        e.particle = ParticleId{ids[slot]};
        e.step = step;
        // No later than the step's end: `at` is in T, and the step h = T(dt) may round above dt
        // (a sub-emitter's particle born after t1 would start with a negative age).
        e.time = std::min(t0 + double(at), t1);
        e.position = Vec3d(x);
        e.velocity = Vec3d(v_before);
        e.normal = Vec3d(p.normal);
        e.collider = {p.kind, p.id};
        e.velocity_after = Vec3d(v_after);
        if (emitters != nullptr && emitters[slot] != 0)
            e.source = EmitterId{emitters[slot] - 1};
        out->push_back(e);
    }
};

/// A hash of everything in a description that decides what a step computes (not the settings
/// threads, check_finite and events): snapshots carry the one of the description their world
/// was created from, and a world created from another refuses them (world_snapshot.cpp).
std::uint64_t fingerprint(const WorldDesc& desc);

/// The state of an emitter when it is added: at its description's pose, with nothing spawned.
inline EmitterState new_emitter_state(const EmitterDesc& desc) {
    EmitterState e;
    e.position = desc.path.empty() ? desc.position : desc.path.front().position;
    e.direction = normalized(desc.direction);
    return e;
}

}  // namespace detail

template <typename T>
struct World<T>::Impl {
    double dt = 0.0;  // s, the fixed step
    detail::ForceSet<T> forces;
    detail::Terms terms;
    detail::SpringSet<T> springs;
    detail::Walls<T> walls;  // the planes and colliders where they are, and the tolerances
    detail::ParticleContacts<T> contacts;  // with [collisions]: particles meeting particles

    // --- The live description: what create() was given, with every run-time change ---------
    WorldDesc desc;                           // settings, explicit particles, springs, and the rest
    std::uint64_t origin = 0;                 // fingerprint() of the description create() was given
    std::vector<std::uint32_t> force_ids;     // ForceId of desc.forces[k]
    std::vector<detail::Motion> plane_state;  // of desc.planes[k]: id, velocity, when set
    std::vector<detail::Motion> collider_state;       // of desc.colliders[k]: id in its kind, ...
    std::vector<detail::EmitterState> emitter_state;  // of desc.emitters[e] (EmitterId e)
    std::uint32_t next_force_id = 0;
    std::uint32_t next_plane_id = 0;
    std::array<std::uint32_t, kColliderKinds> next_collider_id{};  // by collider_kind_index
    SpawnedTraits spawned_traits;  // what World::spawn brought in that the description had not

    std::uint32_t next_id = 0;
    std::uint32_t explicit_count = 0;
    detail::IdMap id_map;                   // ParticleId -> slot
    std::vector<ParticleId> pending_kills;  // World::kill, applied at the next step's start
    bool springs_moved = false;             // a removal moved a particle with springs

    // --- Events ---------------------------------------------------------------------------
    EventSelection record;      // what the step records: settings.events, and what
                                // the sub-emitters need
    std::vector<Event> events;  // the step's, in order
    std::vector<std::vector<Event>> part_events;        // the kernels' impacts, by range index
    std::vector<detail::ImpactLog<T>> logs;             // one per range index, into part_events
    const detail::ImpactLog<T>* impact_logs = nullptr;  // logs, or null: this step records none
    bool fresh_finite = true;                           // every particle born in the step is finite

    /// Slots [0, accel_valid) hold a valid acceleration cache in f (Verlet's a_n); particles
    /// spawned or set since are recomputed before the next kick. Only the kernels that keep
    /// the cache use it (with springs or fields); the others recompute a_n from (x_n, v_n).
    std::size_t accel_valid = 0;

    /// Every particle has mass `mass0` (StepPlan::uniform_mass): kernels read no mass arrays.
    bool uniform_mass = false;
    T mass0 = 0, inv_mass0 = 0;
    /// Only constant forces and nothing pinned: a = g for every particle, no mass is read.
    bool constant_kernel = false;
    /// WorldSettings::check_finite: the kernels check the state they write.
    bool check_finite = true;
    /// The step's worker threads (WorldSettings::threads > 1), null on one thread.
    std::unique_ptr<ThreadPool> pool;

    // Scratch, sized to capacity when built, only for the plans that use it.
    AlignedVector<T> k1, yt;  // generic integrators: 6 * capacity each (RK4's k sum, stage state)
    AlignedVector<T> sx, sy, sz;          // spring force of the fused kernels
    AlignedVector<T> hx, hy, hz;          // half-step velocities (Verlet with damped springs)
    AlignedVector<T> start;               // 6 * capacity: the step-start state (multi-pass + walls)
    detail::ImplicitScratch<T> implicit;  // implicit Euler (implicit_solver.h)
};

namespace detail {

/// The top bit of special_bits(v) is set when v is infinite or NaN: with the sign cleared,
/// adding one to the exponent field carries into the top bit only from the all-ones exponent.
/// Integer and, add and or: branch-free, vectorised with SSE2 in float and double alike (a
/// 64-bit compare is not in SSE2), and quiet (a floating-point comparison with a NaN raises
/// FE_INVALID, which the tests trap).
template <typename T>
inline auto special_bits(T v) {
    using Bits = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;
    constexpr Bits kAbs = ~Bits(0) >> 1;
    constexpr Bits kExponentOne = Bits(1) << (sizeof(T) == 4 ? 23 : 52);
    Bits b;
    std::memcpy(&b, &v, sizeof b);
    return (b & kAbs) + kExponentOne;
}

/// True when the or of special_bits() values saw no infinite or NaN value.
template <typename Bits>
inline bool none_special(Bits acc) {
    return (acc >> (8 * sizeof(Bits) - 1)) == 0;
}

/// special_bits of a vector's components, and of a particle's state.
template <typename T>
inline auto special(const Vec3<T>& v) {
    return special_bits(v.x) | special_bits(v.y) | special_bits(v.z);
}
template <typename T>
inline auto special(const Vec3<T>& x, const Vec3<T>& v) {
    return special(x) | special(v);
}

/// True when no element of p[0, n) is infinite or NaN.
template <typename T>
bool all_finite(const T* p, std::size_t n) {
    decltype(special_bits(T(0))) acc = 0;
    for (std::size_t i = 0; i < n; ++i)
        acc |= special_bits(p[i]);
    return none_special(acc);
}

/// Six arrays of particle state, n elements each: positions x, y, z and velocities vx, vy, vz.
/// The store's arrays (state_of), a block of scratch or the blocks of a 6n-vector (blocks): the
/// one view of a state that every stage takes. StateView<const T> only reads.
template <typename T>
struct StateView {
    using Scalar = std::remove_const_t<T>;
    T* a[6];

    Vec3<Scalar> pos(std::size_t i) const { return {a[0][i], a[1][i], a[2][i]}; }
    Vec3<Scalar> vel(std::size_t i) const { return {a[3][i], a[4][i], a[5][i]}; }
    void set(std::size_t i, const Vec3<Scalar>& x, const Vec3<Scalar>& v) const {
        a[0][i] = x.x, a[1][i] = x.y, a[2][i] = x.z;
        a[3][i] = v.x, a[4][i] = v.y, a[5][i] = v.z;
    }
    /// The same arrays from element k on.
    StateView from(std::size_t k) const {
        return {{a[0] + k, a[1] + k, a[2] + k, a[3] + k, a[4] + k, a[5] + k}};
    }
    operator StateView<const Scalar>() const { return {{a[0], a[1], a[2], a[3], a[4], a[5]}}; }
};

template <typename T>
StateView<T> state_of(ParticleStore<T>& s) {
    return {{s.x.data(), s.y.data(), s.z.data(), s.vx.data(), s.vy.data(), s.vz.data()}};
}

/// Six consecutive blocks of n at p: a 6n-vector of scratch.
template <typename T>
StateView<T> blocks(T* p, std::size_t n) {
    return {{p, p + n, p + 2 * n, p + 3 * n, p + 4 * n, p + 5 * n}};
}

/// Copies particles [b, e) of `from` into `to` from element `at` on: how every kernel keeps
/// the step-start state that the wall stage sweeps from.
template <typename T>
void copy_state(const StateView<const T>& from, std::size_t b, std::size_t e,
                const StateView<T>& to, std::size_t at) {
    for (int k = 0; k < 6; ++k)
        std::copy(from.a[k] + b, from.a[k] + e, to.a[k] + at);
}

/// The step-start state of a block of N particles, on the stack: the one-pass kernels' walls.
template <typename T, std::size_t N>
struct BlockState {
    std::array<T, 6 * N> data;
    StateView<T> view() { return blocks(data.data(), N); }

    /// Copies particles [b, e), e - b <= N, of `from` in. A whole block is copied with a size
    /// known when compiled, which the compiler inlines as vector moves, not copy_state's six
    /// calls of memmove.
    void keep(const StateView<const T>& from, std::size_t b, std::size_t e) {
        if (e - b != N) {
            copy_state<T>(from, b, e, view(), 0);
            return;
        }
        for (std::size_t k = 0; k < 6; ++k)
            std::memcpy(data.data() + k * N, from.a[k] + b, N * sizeof(T));
    }
    /// Keeps one particle's state as the k-th of the block. Always inlined: the kernels call it
    /// in their update loops, which must stay in their instruction set and vectorise.
    [[gnu::always_inline]] void set(std::size_t k, const Vec3<T>& x, const Vec3<T>& v) {
        data[k] = x.x, data[N + k] = x.y, data[2 * N + k] = x.z;
        data[3 * N + k] = v.x, data[4 * N + k] = v.y, data[5 * N + k] = v.z;
    }
};

/// A reference to a callable of one particle index, called through one pointer; empty when
/// there is nothing to call. The wall stage's rare path (collide_near) is compiled once per
/// scalar type (world_walls.cpp), not once per kernel, and calls back into the kernel that ran
/// it through this, only for a particle a wall changed. It does not own the callable, which
/// must outlive it.
class IndexCallback {
public:
    IndexCallback() = default;
    template <typename Fn>
    requires(!std::is_same_v<std::remove_cvref_t<Fn>, IndexCallback>)
        IndexCallback(const Fn& fn)  // NOLINT(google-explicit-constructor): a lambda passes as is
        : object_(&fn),
          call_([](const void* f, std::size_t i) { (*static_cast<const Fn*>(f))(i); }) {}

    explicit operator bool() const { return call_ != nullptr; }
    void operator()(std::size_t i) const { call_(object_, i); }

private:
    const void* object_ = nullptr;
    void (*call_)(const void*, std::size_t) = nullptr;
};

/// The wall stage's sub-blocks: a mask a particle, set where it may be at a wall.
template <typename T>
using WallMask = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;
constexpr std::size_t kWallSub = 128;

/// The wall stage's test of a particle of the walls' radius against plane p, from x0 to x1:
/// non-zero where it starts in contact (d(x0) below the contact distance) or ends behind the
/// plane (d(x1) < moved, p's speed times the step: measured to where a moving plane is at the
/// end).
template <typename T>
[[gnu::always_inline]] inline WallMask<T> near_plane(const Plane<T>& p, T moved, T distance,
                                                     const Vec3<T>& x0, const Vec3<T>& x1) {
    using Mask = WallMask<T>;
    return Mask(signed_distance(p, x1) < moved) |
           Mask(signed_distance(p, x0) < contact_distance(p, x0, distance));
}

/// The wall stage's test against the planes for the particles [first, first + len), len <=
/// kWallSub, of `now` (indexed by slot) from their step-start state s0 (indexed from first):
/// near[k] is non-zero where particle first + k starts in contact with a plane (d(x0) below
/// the contact distance) or ends behind it (d(x1) < 0, measured to where a moving plane is at
/// the end). Branch-free over the sub-block, so it vectorises in the kernel it is inlined into.
/// Particles of radii of their own (walls.sized) are tested against the widest walls, with
/// room for the rounding of the distances to the others. Returns the or of near.
template <typename T>
[[gnu::always_inline]] inline WallMask<T> near_planes(const Walls<T>& walls, T h,
                                                      const StateView<T>& now, std::size_t first,
                                                      std::size_t len, const StateView<const T>& s0,
                                                      WallMask<T>* near) {
    using Mask = WallMask<T>;
    const Walls<T>& widest = walls.widest();
    const T distance = walls.tol.distance;
    const bool sized = !walls.sized.empty();
    std::fill_n(near, len, Mask(0));
    widest.for_each_plane([&](const Plane<T>& p) __attribute__((always_inline)) {
        // d(x1) - speed h < 0 as d(x1) < speed h: the same test but where the subtraction
        // would flush a tiny difference to zero, where it only lets one more particle by.
        const T moved = p.speed * h;
        if (sized) {
            // A particle is no further from these than from its own walls but for the
            // rounding of the two distances, within a contact distance.
            for (std::size_t k = 0; k < len; ++k) {
                const Vec3<T> x1 = now.pos(first + k);
                const Vec3<T> x0 = s0.pos(k);
                const T band1 = contact_distance(p, x1, distance);
                const T band0 = contact_distance(p, x0, distance);
                near[k] |= Mask(signed_distance(p, x1) < moved + band1) |
                           Mask(signed_distance(p, x0) < band0 + band0);
            }
            return;
        }
        GUST_IVDEP
        for (std::size_t k = 0; k < len; ++k)
            near[k] |= near_plane(p, moved, distance, s0.pos(k), now.pos(first + k));
    });
    Mask any = 0;
    for (std::size_t k = 0; k < len; ++k)
        any |= near[k];
    return any;
}

/// The rest of the wall stage for a sub-block that near_planes() tested (arguments as there):
/// the colliders' test (a collider's may_touch() for the particle's path) for the particles
/// no plane is near, then collide() for every particle that some test let by, skipping the
/// pinned ones (inverse mass 0; inv_mass is null when none is). collide() changes only such a
/// particle, so this gives the bits of calling it on every particle. Each changed particle is
/// passed to on_change(i), when it is not empty, so a kernel can refresh its caches; its
/// impacts go to `log` when there is one. Out of line, once per scalar type (world_walls.cpp):
/// it is the rare path, and collide() and its colliders are most of the wall stage's code.
template <typename T>
void collide_near(const Walls<T>& walls, T h, const StateView<T>& now, std::size_t first,
                  std::size_t len, const StateView<const T>& s0, WallMask<T>* near,
                  const T* inv_mass, IndexCallback on_change, const ImpactLog<T>* log);

/// The wall stage of every integrator: the particles [begin, end) of `now` (their end-of-step
/// state, indexed by slot) against their step-start state `s0` (indexed from begin), by
/// sub-blocks of kWallSub: near_planes(), and where it or a collider lets a particle by,
/// collide_near(). A particle whose inverse mass is 0 is pinned and skipped; inv_mass is null
/// when none is. Always inlined, near_planes() and the plane loop with it: defined outside the
/// kernels' instruction-set regions (kernel_isa.h), GCC would otherwise call one baseline copy
/// of it from every kernel, and the test every particle pays would run in SSE2, with a call a
/// block (the fountain: 0.89 against 1.44 ns a particle-step under AVX-512).
template <typename T>
[[gnu::always_inline]] inline void collide_range(const Walls<T>& walls, T h,
                                                 const StateView<T>& now, std::size_t begin,
                                                 std::size_t end, const StateView<const T>& s0,
                                                 const T* inv_mass, IndexCallback on_change,
                                                 const ImpactLog<T>* log) {
    const bool shapes = !walls.colliders.only_faces();
    std::array<WallMask<T>, kWallSub> near;
    for (std::size_t first = begin; first < end; first += kWallSub) {
        const std::size_t len = std::min(kWallSub, end - first);
        const StateView<const T> from = s0.from(first - begin);
        if (near_planes(walls, h, now, first, len, from, near.data()) != 0 || shapes)
            collide_near(walls, h, now, first, len, from, near.data(), inv_mass, on_change, log);
    }
}

/// The step-start state of the kernels that keep one for the whole store (Impl::start).
template <typename T>
StateView<T> start_view(typename World<T>::Impl& im) {
    return blocks(im.start.data(), im.start.size() / 6);
}

/// Fused kernels (world_fused.cpp). Returns true when the kernel checked every particle's
/// position and velocity and found them finite (World::step then skips its own pass); false
/// when it did not check, or found a non-finite value.
template <typename T>
bool integrate_fused(World<T>& world, typename World<T>::Impl& impl, ParticleStore<T>& store,
                     Integrator integrator, double t);
/// Explicit Euler, midpoint and RK4 over the solver interface (world_generic.cpp). Returns true
/// when every particle is finite after the step, as integrate_fused does.
template <typename T>
bool integrate_generic(World<T>& world, typename World<T>::Impl& impl, ParticleStore<T>& store,
                       Integrator integrator, double t);
/// Baraff-Witkin implicit Euler (world_implicit.cpp).
template <typename T>
void integrate_implicit(typename World<T>::Impl& impl, ParticleStore<T>& store,
                        const WorldSettings& settings, double t);

}  // namespace detail
}  // namespace gust
