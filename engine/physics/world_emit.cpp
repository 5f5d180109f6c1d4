// The Emit stage, and the births of the sub-emitters.
//
// A particle due at time t_k inside the step [t0, t1] starts where its emitter is at t_k (a
// moving emitter is interpolated between the step's start and end poses, a keyframed one is on
// its path at t_k) and is advanced from t_k to t1 on its own, by one velocity-Verlet step of
// length t1 - t_k under the world's per-particle forces (the Verlet kernel's update, exact
// under constant forces) and the swept walls over [t_k, t1]. From the next step on it is
// integrated with everybody else. So a fast or moving emitter leaves an even stream instead of
// a clump once a step, and a spark born on an impact inside the step flies the rest of it.
// Rejected: spawning at the step's start and integrating a full step (today's clumps), and
// per-particle step lengths in the kernels (every kernel would pay for what only births need).
//
// Order, the same on any thread count: each emitter in id order, its particles in time order
// (the emit() burst at t0 first, then the rate's and the scheduled bursts' as they fall due,
// the rate's first on a tie), then the sub-emitters of the step's events in event order.
#include <algorithm>
#include <cstring>
#include <utility>

#include "engine/core/hash.h"
#include "engine/physics/emitter.h"
#include "engine/physics/world_impl.h"

namespace gust {
namespace detail {
namespace {

/// Advances the particle in slot i, born `tb` seconds into the step, by the rest r of it:
/// velocity Verlet with the implicit linear half-kick (world_fused.h, "Velocity Verlet"),
/// then the walls over [tb, tb + r]. Leaves a(x, v) in f, as the Verlet kernels cache it, and
/// returns false when the result is not finite.
template <typename T>
bool advance_fresh(typename World<T>::Impl& im, ParticleStore<T>& s, std::size_t i, T r, T tb,
                   const ImpactLog<T>* log) {
    const ForceView<T> fs = im.forces.view();
    const T m = s.mass[i];
    const T inv_m = s.inv_mass[i];
    Vec3<T> x{s.x[i], s.y[i], s.z[i]};
    Vec3<T> v{s.vx[i], s.vy[i], s.vz[i]};
    dispatch_terms(im.terms, [&]<bool G, bool D, bool M, bool F>() {
        const T q = M ? s.charge[i] : T(0);
        if (r > T(0)) {
            const T c = linear_damping<D, F>(fs, m);
            const T half = r / T(2);
            const Vec3<T> a0 =
                add_linear<D, M, F>(position_force<G, F>(fs, x, m), c, v, q, fs.magnetic) * inv_m;
            const Vec3<T> v_half = v + half * a0;
            Vec3<T> x1 = x + r * v_half;
            const Vec3<T> fp = position_force<G, F>(fs, x1, m);
            Vec3<T> v1 = implicit_half_kick<D, M, F>(half, inv_m, c, q, fs.magnetic,
                                                     v_half + (half * inv_m) * fp);
            if (im.walls.any()) {
                collide<T>(im.walls, r, x, v, x1, v1, tb,
                           [&](T at, const Vec3<T>& xc, const Vec3<T>& vb, const Vec3<T>& va,
                               const Plane<T>& p) {
                               if (log != nullptr)
                                   log->record(i, at, xc, vb, va, p);
                           });
            }
            x = x1;
            v = v1;
        }
        const Vec3<T> f = total_force<G, D, M, F>(fs, x, v, m, q, Vec3<T>{});
        s.fx[i] = f.x * inv_m, s.fy[i] = f.y * inv_m, s.fz[i] = f.z * inv_m;
    });
    s.x[i] = x.x, s.y[i] = x.y, s.z[i] = x.z;
    s.vx[i] = v.x, s.vy[i] = v.y, s.vz[i] = v.z;
    const auto bits = special_bits(x.x) | special_bits(x.y) | special_bits(x.z) |
                      special_bits(v.x) | special_bits(v.y) | special_bits(v.z);
    return none_special(bits);
}

/// The spawn index of the j-th particle a sub-emitter spawns at an event: keyed on the parent
/// and the event (its kind, time and collider), not on how many events came before, so a
/// replay, a snapshot or another thread count gives the same particles.
std::uint64_t event_key(const Event& e, std::uint32_t j) {
    std::uint64_t time_bits = 0;
    std::memcpy(&time_bits, &e.time, sizeof time_bits);
    std::uint64_t h = mix64(std::uint64_t(e.particle.value) + 0x9e3779b97f4a7c15ULL);
    h = mix64(h ^ time_bits);
    h = mix64(h ^ (std::uint64_t(e.kind) << 40 | std::uint64_t(e.collider.kind) << 32 |
                   e.collider.index));
    return h + j;
}

struct Pose {
    Vec3d position;
    Vec3d direction;  // unit
};

/// Where emitter d (in state st) is at time t of the step [t0, t0 + dt].
Pose pose_at(const EmitterDesc& d, const EmitterState& st, double t, double t0, double dt) {
    if (!d.path.empty())
        return {path_position(d.path, t), st.direction};
    if (!st.moving)
        return {st.position, st.direction};
    const double w = (t - t0) / dt;
    const Vec3d dir = (1.0 - w) * st.direction + w * st.target_direction;
    const double len = length(dir);
    return {st.position + w * (st.target_position - st.position),
            len > 0.0 ? dir * (1.0 / len) : st.target_direction};
}

}  // namespace
}  // namespace detail

template <typename T>
bool World<T>::full() const {
    return store_.count == store_.capacity() || impl_->next_id == ParticleId::kNone;
}

template <typename T>
bool World<T>::give_birth(std::uint32_t emitter, const Emission& em, double t) {
    Impl& im = *impl_;
    ParticleStore<T>& s = store_;
    if (full()) {
        ++dropped_spawns_;
        return false;
    }
    const double t0 = time();
    const double t1 = time_after(steps_ + 1);
    const std::size_t i = s.count++;
    s.x[i] = T(em.position.x);
    s.y[i] = T(em.position.y);
    s.z[i] = T(em.position.z);
    s.vx[i] = T(em.velocity.x);
    s.vy[i] = T(em.velocity.y);
    s.vz[i] = T(em.velocity.z);
    s.mass[i] = T(em.mass);
    s.inv_mass[i] = T(1.0 / em.mass);
    s.id[i] = im.next_id++;
    if (s.has_charge())
        s.charge[i] = T(em.charge);
    if (s.has_age()) {
        s.age[i] = T(0);
        s.lifetime[i] = T(em.lifetime);
        s.born[i] = t;
    }
    s.emitter[i] = emitter + 1;
    if (s.has_radius())
        s.radius[i] = T(common_radius());  // emitted particles have the [collisions] radius
    im.id_map.set(s.id[i], std::uint32_t(i));
    if (im.record.birth) {
        Event e;
        e.kind = EventKind::Birth;
        e.particle = ParticleId{s.id[i]};
        e.step = steps_ + 1;
        e.time = t;
        e.position = em.position;
        e.velocity = em.velocity;
        e.source = EmitterId{emitter};
        im.events.push_back(e);
    }
    detail::ImpactLog<T> log{&im.events, s.id.data(), s.emitter.data(), steps_ + 1, t0, t1};
    const bool impacts = im.record.impact && im.walls.any();
    im.fresh_finite &=
        detail::advance_fresh<T>(im, s, i, T(t1 - t), T(t - t0), impacts ? &log : nullptr);
    return true;
}

template <typename T>
StepStatus World<T>::emit() {
    Impl& im = *impl_;
    const double dt = settings_.dt;
    const double t0 = time();
    const double t1 = time_after(steps_ + 1);
    const std::uint64_t dropped_before = dropped_spawns_;
    const bool cache_complete = im.accel_valid >= store_.count;

    for (std::uint32_t e = 0; e < im.emitter_state.size(); ++e) {
        const EmitterDesc& d = im.desc.emitters[e];
        detail::EmitterState& st = im.emitter_state[e];
        // Every spawn of this emitter in this step: n of them at time `at`; a full world drops
        // the rest at once, so the work is bounded by the capacity, not by the numbers asked.
        auto spawn_n = [&](std::uint64_t n, double at) {
            for (; n > 0; --n) {
                if (full()) {
                    dropped_spawns_ += n;
                    st.spawned += n;
                    return;
                }
                const detail::Pose pose = detail::pose_at(d, st, at, t0, dt);
                const Emission em = sample_emission(d, pose.position, pose.direction,
                                                    settings_.seed, e, st.spawned++);
                give_birth(e, em, at);
            }
        };
        spawn_n(std::exchange(st.pending, 0), t0);
        if (d.trigger != EmitterTrigger::Continuous)
            continue;
        // The rate clock: the time spent on inside [start, stop].
        const double window = std::max(0.0, d.stop - d.start);
        const double before = std::clamp(t0 - d.start, 0.0, window);
        const double after = std::clamp(t1 - d.start, 0.0, window);
        if (!st.active) {
            st.paused += after - before;
            continue;
        }
        std::uint64_t j = rate_emitted(d, before - st.paused);
        const std::uint64_t j_end = rate_emitted(d, after - st.paused);
        auto b = std::lower_bound(st.bursts.begin(), st.bursts.end(), t0,
                                  [](const Burst& x, double t) { return x.time < t; });
        const auto b_end = std::lower_bound(b, st.bursts.end(), t1,
                                            [](const Burst& x, double t) { return x.time < t; });
        while (j < j_end || b != b_end) {
            if (full()) {
                // Full: the rest of the step's spawns are dropped at once, however many.
                std::uint64_t rest = j_end - j;
                for (; b != b_end; ++b)
                    rest += b->count;
                dropped_spawns_ += rest;
                st.spawned += rest;
                break;
            }
            const double rate_at =
                j < j_end ? std::clamp(d.start + st.paused + rate_release_clock(d, j), t0, t1) : t1;
            if (j < j_end && (b == b_end || rate_at <= b->time)) {
                spawn_n(1, rate_at);
                ++j;
            } else {
                spawn_n(b->count, b->time);
                ++b;
            }
        }
    }
    spawn_triggered(0);
    // The births' accelerations were cached as they were placed.
    if (cache_complete)
        im.accel_valid = store_.count;
    return dropped_spawns_ == dropped_before ? StepStatus::Ok : StepStatus::CapacityReached;
}

template <typename T>
void World<T>::spawn_triggered(std::size_t first) {
    Impl& im = *impl_;
    bool any = false;
    for (const EmitterDesc& d : im.desc.emitters)
        any |= d.trigger != EmitterTrigger::Continuous;
    if (!any)
        return;
    // Births add events (their impacts), which may trigger more: the list is the work list.
    for (std::size_t k = first; k < im.events.size(); ++k) {
        const Event ev = im.events[k];  // a copy: births append to the list
        if (ev.kind == EventKind::Birth)
            continue;
        const EmitterTrigger trigger =
            ev.kind == EventKind::Death ? EmitterTrigger::Death : EmitterTrigger::Impact;
        for (std::uint32_t e = 0; e < im.emitter_state.size(); ++e) {
            const EmitterDesc& d = im.desc.emitters[e];
            detail::EmitterState& st = im.emitter_state[e];
            if (d.trigger != trigger || !st.active)
                continue;
            if (d.parent && !(ev.source && *ev.source == *d.parent))
                continue;
            const Vec3d inherited =
                d.inherit_velocity *
                (ev.kind == EventKind::Impact ? ev.velocity_after : ev.velocity);
            for (std::uint32_t j = 0; j < d.count; ++j) {
                if (full()) {
                    dropped_spawns_ += d.count - j;
                    st.spawned += d.count - j;
                    break;
                }
                Emission em = sample_emission(d, ev.position, st.direction, settings_.seed, e,
                                              detail::event_key(ev, j));
                em.velocity += inherited;
                ++st.spawned;
                give_birth(e, em, ev.time);
            }
        }
    }
}

template StepStatus World<float>::emit();
template StepStatus World<double>::emit();
template void World<float>::spawn_triggered(std::size_t);
template bool World<float>::full() const;
template bool World<double>::full() const;
template bool World<float>::give_birth(std::uint32_t, const Emission&, double);
template bool World<double>::give_birth(std::uint32_t, const Emission&, double);
template void World<double>::spawn_triggered(std::size_t);

}  // namespace gust
