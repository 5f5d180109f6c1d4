#include "gust/world.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>

#include "engine/core/fp_env.h"
#include "engine/core/hash.h"
#include "engine/physics/emitter.h"
#include "engine/physics/force_kinds.h"
#include "engine/physics/kernel_isa.h"
#include "engine/physics/validate_rules.h"
#include "engine/physics/world_checks.h"
#include "engine/physics/world_impl.h"

namespace gust {
namespace {

template <typename T>
Vec3<T> cast(const Vec3d& v) {
    return Vec3<T>(v);
}

/// Grows every array to n elements, keeping the first ones.
template <typename V>
void grow_all(std::size_t n, std::initializer_list<AlignedVector<V>*> arrays) {
    for (AlignedVector<V>* a : arrays) {
        if (a->size() < n)
            a->resize(n, V(0));
    }
}

#if GUST_VALIDATE
/// What every step must leave true, checked after each step in GUST_VALIDATE builds (the test
/// builds of scripts/test): the arrays agree on the capacity, the id map holds exactly the live
/// particles at their slots, and ages stay in [0, lifetime). A violation is a bug in the step:
/// it is printed and the process aborts, so that every test that steps a world catches it,
/// whatever that test itself checks. O(n) a step with one id-map probe a particle.
template <typename T>
void check_step_invariants(const ParticleStore<T>& s, const detail::IdMap& ids,
                           std::uint64_t step) {
    // `value`: the slot, or the size, that breaks the rule.
    auto violated = [&](const char* what, std::size_t value) {
        std::fprintf(stderr, "gust: GUST_VALIDATE: after step %llu: %s (%zu; %zu particles)\n",
                     static_cast<unsigned long long>(step), what, value, s.count);
        std::abort();
    };
    const std::size_t capacity = s.capacity();
    if (s.count > capacity)
        violated("more particles than the capacity", s.count);
    for (const std::size_t size :
         {s.y.size(), s.z.size(), s.vx.size(), s.vy.size(), s.vz.size(), s.id.size()}) {
        if (size != capacity)
            violated("a particle array is not of the capacity", size);
    }
    // The arrays the plan allocates only when the scene needs them.
    for (const std::size_t size :
         {s.fx.size(), s.fy.size(), s.fz.size(), s.inv_mass.size(), s.mass.size(), s.charge.size(),
          s.age.size(), s.lifetime.size(), s.born.size(), s.emitter.size(), s.radius.size()}) {
        if (size != 0 && size != capacity)
            violated("an optional particle array is neither empty nor of the capacity", size);
    }
    if (ids.size() != s.count)
        violated("the id map does not hold one entry a live particle", ids.size());
    for (std::size_t i = 0; i < s.count; ++i) {
        const auto slot = ids.find(s.id[i]);
        if (!slot || *slot != i)
            violated("a live particle's id does not map to its slot", i);
        if (s.has_age() && !(s.age[i] >= T(0) && s.age[i] < s.lifetime[i]))
            violated("a live particle's age is outside [0, lifetime)", i);
    }
}
#endif

using detail::check_velocity;  // engine/physics/world_checks.h, shared with world_colliders.cpp
using detail::throw_if;

/// The index of an id in a vector of ids, or throws std::out_of_range.
std::size_t index_of(const std::vector<std::uint32_t>& ids, std::uint32_t id, const char* what) {
    const auto it = std::find(ids.begin(), ids.end(), id);
    if (it == ids.end())
        throw std::out_of_range(std::string("no ") + what + " with id " + std::to_string(id));
    return std::size_t(it - ids.begin());
}

bool any_charge(const WorldDesc& d, const SpawnedTraits& spawned) {
    bool any = spawned.charge;
    for (const ParticleDesc& p : d.particles)
        any |= p.charge != 0.0;
    for (const EmitterDesc& e : d.emitters)
        any |= e.charge.min != 0.0 || e.charge.max != 0.0;
    return any;
}

}  // namespace

template <typename T>
Created<World<T>> World<T>::create(const WorldDesc& desc) {
    std::vector<DescError> errors = gust::validate(desc);
    if (!errors.empty())
        return Created<World<T>>(std::move(errors));
    (void)detail::kernel_isa();  // a GUST_ISA that cannot be honoured throws here, not at a step
    return Created<World<T>>(World<T>(desc));
}

template <typename T>
World<T>::World(const WorldDesc& desc) : settings_(desc.settings), impl_(std::make_unique<Impl>()) {
    assert(settings_.dt > 0.0 && "WorldSettings::dt must be positive");
    Impl& im = *impl_;
    im.dt = settings_.dt;
    im.desc = desc;
    im.origin = detail::fingerprint(desc);
    for (std::size_t k = 0; k < desc.forces.size(); ++k)
        im.force_ids.push_back(im.next_force_id++);
    for (std::size_t k = 0; k < desc.planes.size(); ++k)
        im.plane_state.push_back({im.next_plane_id++, {}, 0});
    for (const ColliderDesc& c : desc.colliders)
        im.collider_state.push_back({im.next_collider_id[c.index()]++, {}, 0});
    for (const EmitterDesc& e : desc.emitters)
        im.emitter_state.push_back(detail::new_emitter_state(e));

    compile();
    for (const ParticleDesc& p : desc.particles)
        append(p);
    im.explicit_count = std::uint32_t(store_.count);
    compile_springs();
}

template <typename T>
World<T>::~World() = default;
template <typename T>
World<T>::World(World&&) noexcept = default;
template <typename T>
World<T>& World<T>::operator=(World&&) noexcept = default;

// --- Compiling the live description -------------------------------------------------------

template <typename T>
void World<T>::compile() {
    Impl& im = *impl_;
    const WorldDesc& desc = im.desc;
    const std::size_t old_capacity = store_.capacity();
    plan_ = make_step_plan(desc, im.spawned_traits);
    // The capacity never shrinks; without max_particles it grows with what the emitters can
    // keep alive (growing reallocates the arrays: spans into particles() are then stale).
    if (desc.settings.max_particles == 0)
        plan_.capacity = std::max(plan_.capacity, old_capacity);
    plan_.capacity = std::max(plan_.capacity, store_.count);
    allocate(plan_.capacity);

    im.forces = detail::compile_forces<T>(desc, im.force_ids, plan_);
    im.terms = {plan_.gravity, plan_.drag, plan_.magnetic, plan_.fields || plan_.attractors};

    // The walls at the [collisions] radius, and a copy at each radius of their own (their
    // values in T, so that a particle's radius finds its walls).
    im.walls.tol = {T(settings_.contact_distance), T(settings_.contact_speed)};
    im.walls.radius = T(common_radius());
    im.walls.sized.clear();
    for (const double r : plan_.radii) {
        const T radius = T(r);
        if (radius == im.walls.radius ||
            (!im.walls.sized.empty() && im.walls.sized.back().radius == radius))
            continue;
        im.walls.sized.push_back({radius, {}});
        im.walls.sized.back().walls.tol = im.walls.tol;
        im.walls.sized.back().walls.radius = radius;
    }
    im.walls.radii = store_.has_radius() ? store_.radius.data() : nullptr;
    place_planes();
    place_colliders();

    for (std::size_t e = 0; e < desc.emitters.size(); ++e) {
        im.emitter_state[e].bursts = desc.emitters[e].bursts;
        std::stable_sort(im.emitter_state[e].bursts.begin(), im.emitter_state[e].bursts.end(),
                         [](const Burst& a, const Burst& b) { return a.time < b.time; });
    }

    im.uniform_mass = plan_.uniform_mass;
    im.mass0 = T(plan_.mass);
    im.inv_mass0 = plan_.uniform_mass ? T(1.0 / plan_.mass) : T(0);
    im.constant_kernel = plan_.constant_acceleration && !plan_.pinned;
    im.check_finite = settings_.check_finite;
    const unsigned threads = settings_.threads != 0
                                 ? settings_.threads
                                 : std::max(1u, std::thread::hardware_concurrency());
    if (threads > 1 && !im.pool)
        im.pool = std::make_unique<ThreadPool>(threads);

    // Events: what the selection asks for, and what the sub-emitters need to see.
    im.record = settings_.events;
    for (const EmitterDesc& e : desc.emitters) {
        im.record.death |= e.trigger == EmitterTrigger::Death;
        im.record.impact |= e.trigger == EmitterTrigger::Impact;
    }
    const unsigned parts = im.pool ? im.pool->size() : 1;
    im.part_events.resize(parts);
    im.logs.resize(parts);
    for (std::vector<Event>& part : im.part_events)
        part.reserve(64);

    // Scratch for the chosen scheme, so that step() never allocates.
    const std::size_t cap = plan_.capacity;
    const Integrator integ = plan_.integrator;
    const bool generic =
        integ == Integrator::Euler || integ == Integrator::Midpoint || integ == Integrator::Rk4;
    if (generic) {
        grow_all<T>(6 * cap, {&im.k1, &im.yt});
    } else if (integ == Integrator::ImplicitEuler) {
        // (the solver's arrays are sized with the springs, in compile_springs)
        if (plan_.planes || plan_.colliders)
            grow_all<T>(6 * cap, {&im.start});
    } else if (plan_.springs) {
        grow_all<T>(cap, {&im.sx, &im.sy, &im.sz, &im.hx, &im.hy, &im.hz});
        if (plan_.planes || plan_.colliders)
            grow_all<T>(6 * cap, {&im.start});
    }
    if (plan_.collisions) {
        const CollisionsDesc& c = *desc.collisions;
        detail::ContactSettings<T> settings{T(c.radius), T(c.restitution), T(c.friction),
                                            T(plan_.rest_speed), plan_.contact_iterations};
        settings.largest =
            T(plan_.radii.empty() ? c.radius : std::max(c.radius, plan_.radii.back()));
        settings.sized = !plan_.radii.empty();
        settings.drift = T(constant_force_drift(plan_.integrator));
        im.contacts.configure(settings, cap, parts);
    }
    // The forces, springs or scheme may have changed: a_n is recomputed before the next kick.
    im.accel_valid = 0;
    compile_springs();
}

template <typename T>
void World<T>::allocate(std::size_t cap) {
    Impl& im = *impl_;
    ParticleStore<T>& s = store_;
    grow_all<T>(cap,
                {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.fx, &s.fy, &s.fz, &s.inv_mass, &s.mass});
    grow_all<std::uint32_t>(cap, {&s.id});
    // Optional arrays appear when something needs them, filled for the live particles with
    // what they would have held: no charge, an endless life, no emitter.
    if (any_charge(im.desc, im.spawned_traits) || plan_.needs_charge)
        grow_all<T>(cap, {&s.charge});
    if (plan_.needs_age) {
        const bool fresh = s.age.empty();
        grow_all<T>(cap, {&s.age, &s.lifetime});
        grow_all<double>(cap, {&s.born});
        if (fresh) {
            std::fill(s.lifetime.begin(), s.lifetime.end(), std::numeric_limits<T>::infinity());
            std::fill_n(s.born.begin(), s.count, time());
        }
    }
    if (plan_.emitters)
        grow_all<std::uint32_t>(cap, {&s.emitter});
    if (!plan_.radii.empty()) {
        const bool fresh = s.radius.empty();
        grow_all<T>(cap, {&s.radius});
        if (fresh)
            std::fill_n(s.radius.begin(), s.count, T(common_radius()));
    }
    im.id_map.reserve(cap);
}

template <typename T>
void World<T>::compile_springs() {
    Impl& im = *impl_;
    detail::SpringSet<T>& sp = im.springs;
    sp = {};
    for (const SpringDesc& d : im.desc.springs) {
        // Springs join explicit particles, whose ids are their indices; a killed end drops it.
        const auto a = im.id_map.find(d.a);
        const auto b = im.id_map.find(d.b);
        if (!a || !b)
            continue;
        double rest = d.rest_length;
        if (rest < 0.0)
            rest = length(im.desc.particles[d.a].position - im.desc.particles[d.b].position);
        sp.add(*a, *b, T(d.stiffness), T(d.damping), T(rest));
    }
    sp.index_runs();
    sp.index_split(im.pool ? im.pool->size() : 1);
    if (plan_.integrator == Integrator::ImplicitEuler)
        im.implicit.reserve(plan_.capacity, sp.size());
    im.springs_moved = false;
}

template <typename T>
double World<T>::common_radius() const {
    return impl_->desc.collisions ? impl_->desc.collisions->radius : 0.0;
}

template <typename T>
void World<T>::place_planes() {
    Impl& im = *impl_;
    const auto place = [&](detail::Walls<T>& walls, double radius) {
        walls.planes.clear();
        for (std::size_t k = 0; k < im.desc.planes.size(); ++k) {
            const PlaneDesc& p = im.desc.planes[k];
            const detail::Motion& m = im.plane_state[k];
            const Vec3d n = normalized(p.normal);
            // Where it is now: from the point where it was set, at its velocity since (in
            // double, from the step count, so that a moving wall does not drift by a rounding
            // a step).
            const double moved = double(steps_ - m.since) * settings_.dt;
            Vec3d point = m.velocity == Vec3d{} ? p.point : p.point + moved * m.velocity;
            if (im.desc.collisions)
                point += radius * n;  // met at the particles' radius
            T speed = T(dot(m.velocity, n));
            if (speed == T(0))
                speed = T(0);  // +0: a static wall's distances keep their bits
            walls.planes.push_back(
                {cast<T>(point), cast<T>(n), T(p.restitution), T(p.friction), speed, m.id});
        }
    };
    place(im.walls, common_radius());
    for (detail::SizedWalls<T>& sized : im.walls.sized)
        place(sized.walls, double(sized.radius));
}

template <typename T>
void World<T>::place_colliders() {
    Impl& im = *impl_;
    im.walls.colliders.clear();
    for (detail::SizedWalls<T>& sized : im.walls.sized)
        sized.walls.colliders.clear();
    for (std::size_t k = 0; k < im.desc.colliders.size(); ++k) {
        const detail::Motion& m = im.collider_state[k];
        // Where it is now, as for planes: from where it was set, in double, from the step count.
        const double moved = double(steps_ - m.since) * settings_.dt;
        const Vec3d offset = m.velocity == Vec3d{} ? Vec3d{} : moved * m.velocity;
        im.walls.colliders.add(im.desc.colliders[k], {offset, m.velocity, m.id, common_radius()});
        for (detail::SizedWalls<T>& sized : im.walls.sized) {
            sized.walls.colliders.add(im.desc.colliders[k],
                                      {offset, m.velocity, m.id, double(sized.radius)});
        }
    }
}

// --- The step -------------------------------------------------------------------------------

template <typename T>
StepStatus World<T>::step() {
    if (!failure_.quantity.empty())
        return StepStatus::NonFinite;
    DenormalFlushGuard flush;
    Impl& im = *impl_;
    im.events.clear();
    im.fresh_finite = true;
    if (std::any_of(im.plane_state.begin(), im.plane_state.end(),
                    [](const detail::Motion& m) { return m.velocity != Vec3d{}; })) {
        place_planes();
    }
    if (std::any_of(im.collider_state.begin(), im.collider_state.end(),
                    [](const detail::Motion& m) { return m.velocity != Vec3d{}; })) {
        place_colliders();
    }
    kill_pending();
    im.forces.set_time(detail::force_sample_time(plan_.integrator, time(), settings_.dt));
    bool checked = integrate();
    if (plan_.collisions) {
        im.contacts.resolve(store_, im.walls, T(settings_.dt), im.pool.get());
        // The contacts moved particles after the kernel's check, and its cached a_n is of
        // positions and velocities they changed.
        checked = false;
        im.accel_valid = 0;
    }
    const StepStatus emitted = emit();
    age();  // removes particles, so it keeps the kernel's check true
    for (detail::EmitterState& e : im.emitter_state) {
        if (e.moving) {
            e.position = e.target_position;
            e.direction = e.target_direction;
            e.moving = false;
        }
    }
    ++steps_;
    // Sub-emitters may have recorded kinds nobody selected.
    const EventSelection& want = settings_.events;
    if (want.birth != im.record.birth || want.death != im.record.death ||
        want.impact != im.record.impact) {
        std::erase_if(im.events, [&](const Event& e) {
            return (e.kind == EventKind::Birth && !want.birth) ||
                   (e.kind == EventKind::Death && !want.death) ||
                   (e.kind == EventKind::Impact && !want.impact);
        });
    }
#if GUST_VALIDATE
    check_step_invariants(store_, im.id_map, steps_);
#endif
    if (settings_.check_finite && !(checked && im.fresh_finite) && !validate())
        return StepStatus::NonFinite;
    return emitted;
}

template <typename T>
void World<T>::kill_pending() {
    Impl& im = *impl_;
    if (im.pending_kills.empty())
        return;
    ParticleStore<T>& s = store_;
    for (const ParticleId id : im.pending_kills) {
        const auto slot = im.id_map.find(id.value);
        if (!slot)
            continue;
        if (im.record.death)
            im.events.push_back(death_event(*slot, time()));
        remove(*slot);
    }
    im.pending_kills.clear();
    im.accel_valid = std::min(im.accel_valid, s.count);
    if (im.springs_moved)
        compile_springs();
}

template <typename T>
Event World<T>::death_event(std::size_t slot, double t) const {
    const ParticleStore<T>& s = store_;
    Event e;
    e.kind = EventKind::Death;
    e.particle = ParticleId{s.id[slot]};
    e.step = steps_ + 1;
    e.time = t;
    e.position = {double(s.x[slot]), double(s.y[slot]), double(s.z[slot])};
    e.velocity = {double(s.vx[slot]), double(s.vy[slot]), double(s.vz[slot])};
    if (s.has_emitter() && s.emitter[slot] != 0)
        e.source = EmitterId{s.emitter[slot] - 1};
    return e;
}

template <typename T>
bool World<T>::integrate() {
    Impl& im = *impl_;
    const double t = time();
    // One impact log per range of the kernel's split, each into a buffer of its own; merged
    // in range order they list the impacts by slot, whatever the thread count.
    const bool impacts = im.record.impact && im.walls.any();
    for (std::size_t p = 0; p < im.logs.size(); ++p) {
        im.part_events[p].clear();
        im.logs[p] = {&im.part_events[p],
                      store_.id.data(),
                      store_.has_emitter() ? store_.emitter.data() : nullptr,
                      steps_ + 1,
                      t,
                      time_after(steps_ + 1)};
    }
    im.impact_logs = impacts ? im.logs.data() : nullptr;
    bool checked = false;
    switch (plan_.integrator) {
        case Integrator::SymplecticEuler:
        case Integrator::Verlet:
        case Integrator::Boris:
            checked = detail::integrate_fused(*this, im, store_, plan_.integrator, t);
            break;
        case Integrator::Euler:
        case Integrator::Midpoint:
        case Integrator::Rk4:
            checked = detail::integrate_generic(*this, im, store_, plan_.integrator, t);
            break;
        case Integrator::ImplicitEuler:
            detail::integrate_implicit<T>(im, store_, settings_, t);
            break;
        case Integrator::Auto:
            assert(false && "the plan resolves auto");
            break;
    }
    if (impacts) {
        for (const std::vector<Event>& part : im.part_events)
            im.events.insert(im.events.end(), part.begin(), part.end());
    }
    return checked;
}

template <typename T>
void World<T>::remove(std::size_t slot) {
    Impl& im = *impl_;
    ParticleStore<T>& s = store_;
    const std::size_t last = --s.count;
    im.id_map.erase(s.id[slot]);
    // Springs hold slots: a removal that takes or moves an explicit particle re-derives them.
    if (!im.desc.springs.empty() &&
        (s.id[slot] < im.explicit_count || s.id[last] < im.explicit_count))
        im.springs_moved = true;
    if (slot == last)
        return;
    auto move = [&](auto& a) {
        if (!a.empty())
            a[slot] = a[last];
    };
    s.for_each_array(move);
    im.id_map.set(s.id[slot], std::uint32_t(slot));
    // A particle without a cached acceleration moved into a slot that has one.
    if (last >= im.accel_valid && slot < im.accel_valid)
        im.accel_valid = slot;
}

template <typename T>
void World<T>::age() {
    ParticleStore<T>& s = store_;
    Impl& im = *impl_;
    if (!s.has_age())
        return;
    // The age is (k dt - born), k the steps completed, each rounded once (a running sum of dt
    // would drift by a rounding a step and move deaths across step boundaries). A particle
    // dies at the end of the step in which its age reaches its lifetime.
    const double now = time_after(steps_ + 1);
    const std::size_t deaths_from = im.events.size();
    for (std::size_t i = s.count; i-- > 0;) {
        s.age[i] = T(now - s.born[i]);
        if (s.age[i] >= s.lifetime[i]) {
            if (im.record.death)
                im.events.push_back(death_event(i, now));
            remove(i);
        }
    }
    im.accel_valid = std::min(im.accel_valid, s.count);
    if (im.springs_moved)
        compile_springs();
    if (im.record.death)
        spawn_triggered(deaths_from);
}

template <typename T>
bool World<T>::validate() {
    const ParticleStore<T>& s = store_;
    const AlignedVector<T>* arrays[6] = {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz};
    static constexpr const char* kNames[6] = {"position.x", "position.y", "position.z",
                                              "velocity.x", "velocity.y", "velocity.z"};
    // One branch-free pass per array; the rare failure is located after.
    bool ok = true;
    for (const AlignedVector<T>* a : arrays)
        ok &= detail::all_finite(a->data(), s.count);
    if (ok)
        return true;
    // Name a free particle if one is bad: a pinned particle only turns non-finite when the
    // forces on it did, and the particle that blew up is the one to report.
    for (const bool free_only : {true, false}) {
        for (std::size_t i = 0; i < s.count; ++i) {
            if (free_only && s.inv_mass[i] == T(0))
                continue;
            for (int k = 0; k < 6; ++k) {
                if (!std::isfinite((*arrays[k])[i])) {
                    failure_ = {steps_, s.id[i], kNames[k]};
                    return false;
                }
            }
        }
    }
    return true;
}

template <typename T>
Energy World<T>::energy() const {
    const ParticleStore<T>& s = store_;
    const Impl& im = *impl_;
    Energy e;
    const Vec3d g(im.forces.gravity);
    for (std::size_t i = 0; i < s.count; ++i) {
        const double m = s.mass[i];
        const Vec3d v{double(s.vx[i]), double(s.vy[i]), double(s.vz[i])};
        e.kinetic += 0.5 * m * dot(v, v);
        e.potential -= m * dot(g, Vec3d{double(s.x[i]), double(s.y[i]), double(s.z[i])});
    }
    e.potential += im.springs.potential(s.x.data(), s.y.data(), s.z.data());
    return e;
}

template <typename T>
std::uint64_t World<T>::state_hash() const {
    const ParticleStore<T>& s = store_;
    Fnv1a h;
    h.add(steps_);
    h.add(std::uint64_t(s.count));
    h.add(impl_->next_id);
    for (const detail::EmitterState& e : impl_->emitter_state)
        h.add(e.spawned);
    h.add_span(s.live(s.id));
    for (const AlignedVector<T>* a : {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz})
        h.add_span(s.live(*a));
    if (plan_.needs_age)  // not has_age(): arrays a change grew and a load left unused
        h.add_span(s.live(s.age));
    if (!plan_.radii.empty())
        h.add_span(s.live(s.radius));
    return h.value();
}

// --- Run-time control -------------------------------------------------------------------------

template <typename T>
ParticleId World<T>::spawn(const ParticleDesc& particle) {
    Impl& im = *impl_;
    std::vector<DescError> errors;
    detail::check_particle(particle, im.desc.collisions.has_value(), "particle", errors);
    throw_if(errors);
    // A radius of its own that no particle has had yet: walls compiled for it too.
    const double common = common_radius();
    const bool new_radius =
        particle.radius > 0.0 && particle.radius != common &&
        !std::binary_search(plan_.radii.begin(), plan_.radii.end(), particle.radius);
    if (new_radius && plan_.radii.size() == kMaxRadii) {
        throw std::invalid_argument("particle: radius: a world's particles may have at most " +
                                    std::to_string(kMaxRadii) + " radii of their own");
    }
    if (new_radius)
        detail::check_room(im.desc, particle.radius, "particle", errors);
    throw_if(errors);
    ParticleStore<T>& s = store_;
    if (im.next_id == ParticleId::kNone)
        return ParticleId{};  // every id has been given out
    if (s.count == s.capacity()) {
        if (settings_.max_particles != 0)
            return ParticleId{};
        allocate(std::max<std::size_t>(16, 2 * s.capacity()));
        plan_.capacity = s.capacity();
        compile();
    }
    // What the plan assumed of every particle may no longer hold.
    SpawnedTraits& t = im.spawned_traits;
    const SpawnedTraits before = t;
    t.charge |= particle.charge != 0.0;
    t.pinned |= particle.pinned;
    if (!particle.pinned) {
        if (!t.mass)
            t.mass = particle.mass;
        t.mixed_mass |= *t.mass != particle.mass;
    }
    if (new_radius)
        t.radii.push_back(particle.radius);
    const bool breaks_plan =
        new_radius || t.charge != before.charge || t.pinned != before.pinned ||
        t.mixed_mass != before.mixed_mass ||
        (plan_.uniform_mass && !particle.pinned && particle.mass != plan_.mass);
    if (breaks_plan)
        compile();

    return ParticleId{store_.id[append(particle)]};
}

template <typename T>
std::size_t World<T>::append(const ParticleDesc& p) {
    Impl& im = *impl_;
    ParticleStore<T>& s = store_;
    const std::size_t i = s.count++;
    s.x[i] = T(p.position.x);
    s.y[i] = T(p.position.y);
    s.z[i] = T(p.position.z);
    s.vx[i] = p.pinned ? T(0) : T(p.velocity.x);
    s.vy[i] = p.pinned ? T(0) : T(p.velocity.y);
    s.vz[i] = p.pinned ? T(0) : T(p.velocity.z);
    s.fx[i] = s.fy[i] = s.fz[i] = T(0);
    // A pinned particle has no weight and no inverse mass: every force on it is finite and its
    // acceleration f * inv_mass is exactly zero.
    s.mass[i] = p.pinned ? T(0) : T(p.mass);
    s.inv_mass[i] = p.pinned ? T(0) : T(1.0 / p.mass);
    s.id[i] = im.next_id++;
    if (s.has_charge())
        s.charge[i] = T(p.charge);
    if (s.has_age()) {
        s.age[i] = T(0);
        s.lifetime[i] = std::numeric_limits<T>::infinity();
        s.born[i] = time();
    }
    if (s.has_emitter())
        s.emitter[i] = 0;
    if (s.has_radius())
        s.radius[i] = T(p.radius > 0.0 ? p.radius : common_radius());
    im.id_map.set(s.id[i], std::uint32_t(i));
    return i;
}

template <typename T>
bool World<T>::kill(ParticleId id) {
    Impl& im = *impl_;
    if (!id.valid() || !im.id_map.find(id.value) || im.id_map.marked(id.value))
        return false;
    im.id_map.mark(id.value);  // killed: a second kill is refused in O(1)
    im.pending_kills.push_back(id);
    return true;
}

template <typename T>
std::optional<std::size_t> World<T>::find(ParticleId id) const {
    if (!id.valid())
        return std::nullopt;
    if (const auto slot = impl_->id_map.find(id.value))
        return std::size_t(*slot);
    return std::nullopt;
}

template <typename T>
detail::EmitterState& World<T>::emitter_state(EmitterId id) {
    Impl& im = *impl_;
    if (id.value >= im.emitter_state.size())
        throw std::out_of_range("no emitter with id " + std::to_string(id.value));
    return im.emitter_state[id.value];
}

template <typename T>
void World<T>::emit(EmitterId emitter, std::uint32_t count) {
    detail::EmitterState& e = emitter_state(emitter);
    e.pending += count;
    // Without max_particles the capacity makes room for the burst (up to the default capacity,
    // as for the emitters' own bound); past it the step drops and counts the rest.
    if (settings_.max_particles != 0)
        return;
    std::uint64_t pending = 0;
    for (const detail::EmitterState& st : impl_->emitter_state)
        pending += st.pending;
    const std::size_t want = std::size_t(std::min<std::uint64_t>(
        store_.size() + pending, std::max<std::size_t>(store_.capacity(), kDefaultCapacity)));
    if (want > store_.capacity()) {
        allocate(want);
        compile();
    }
}

template <typename T>
void World<T>::set_emitter_transform(EmitterId emitter, const Vec3d& position,
                                     const Vec3d& direction) {
    detail::EmitterState& e = emitter_state(emitter);
    EmitterDesc& d = impl_->desc.emitters[emitter.value];
    std::vector<DescError> errors;
    EmitterDesc moved = d;
    moved.position = position;
    moved.direction = direction;
    moved.path.clear();
    detail::check_emitter(moved, impl_->desc.emitters.size(),
                          "emitters[" + std::to_string(emitter.value) + "]", errors);
    throw_if(errors);
    if (!d.path.empty()) {
        // The path hands over where it has the emitter now.
        e.position = path_position(d.path, time());
        d.path.clear();
    }
    e.moving = true;
    e.target_position = position;
    e.target_direction = normalized(direction);
}

template <typename T>
void World<T>::set_emitter_active(EmitterId emitter, bool active) {
    emitter_state(emitter).active = active;
}

template <typename T>
EmitterId World<T>::add_emitter(const EmitterDesc& emitter) {
    Impl& im = *impl_;
    std::vector<DescError> errors;
    const std::size_t e = im.desc.emitters.size();
    detail::check_emitter(emitter, e + 1, "emitters[" + std::to_string(e) + "]", errors);
    throw_if(errors);
    im.desc.emitters.push_back(emitter);
    im.emitter_state.push_back(detail::new_emitter_state(emitter));
    // Its rate clock starts now: an emitter added late does not release what it would have
    // released since t = 0.
    im.emitter_state.back().paused =
        std::clamp(time() - emitter.start, 0.0, std::max(0.0, emitter.stop - emitter.start));
    compile();
    return EmitterId{std::uint32_t(e)};
}

template <typename T>
ForceId World<T>::add_force(const ForceDesc& force) {
    Impl& im = *impl_;
    std::vector<DescError> errors;
    detail::check_force(force, "forces[" + std::to_string(im.desc.forces.size()) + "]", errors);
    throw_if(errors);
    im.desc.forces.push_back(force);
    im.force_ids.push_back(im.next_force_id++);
    compile();
    return ForceId{im.force_ids.back()};
}

template <typename T>
void World<T>::set_force(ForceId id, const ForceDesc& force) {
    Impl& im = *impl_;
    const std::size_t k = index_of(im.force_ids, id.value, "force");
    std::vector<DescError> errors;
    detail::check_force(force, "forces[" + std::to_string(k) + "]", errors);
    throw_if(errors);
    im.desc.forces[k] = force;
    compile();
}

template <typename T>
void World<T>::remove_force(ForceId id) {
    Impl& im = *impl_;
    const std::size_t k = index_of(im.force_ids, id.value, "force");
    im.desc.forces.erase(im.desc.forces.begin() + std::ptrdiff_t(k));
    im.force_ids.erase(im.force_ids.begin() + std::ptrdiff_t(k));
    compile();
}

template <typename T>
PlaneId World<T>::add_plane(const PlaneDesc& plane, const Vec3d& velocity) {
    Impl& im = *impl_;
    std::vector<DescError> errors;
    const std::string path = "planes[" + std::to_string(im.desc.planes.size()) + "]";
    detail::check_plane(plane, path, errors);
    check_velocity(velocity, path + ".velocity", errors);
    throw_if(errors);
    im.desc.planes.push_back(plane);
    im.plane_state.push_back({im.next_plane_id++, velocity, steps_});
    compile();
    return PlaneId{im.plane_state.back().id};
}

template <typename T>
std::size_t World<T>::plane_index(PlaneId id) const {
    const auto& planes = impl_->plane_state;
    const auto it = std::find_if(planes.begin(), planes.end(),
                                 [&](const detail::Motion& m) { return m.id == id.value; });
    if (it == planes.end())
        throw std::out_of_range("no plane with id " + std::to_string(id.value));
    return std::size_t(it - planes.begin());
}

template <typename T>
void World<T>::set_plane(PlaneId id, const PlaneDesc& plane, const Vec3d& velocity) {
    Impl& im = *impl_;
    const std::size_t k = plane_index(id);
    std::vector<DescError> errors;
    const std::string path = "planes[" + std::to_string(k) + "]";
    detail::check_plane(plane, path, errors);
    check_velocity(velocity, path + ".velocity", errors);
    throw_if(errors);
    im.desc.planes[k] = plane;
    im.plane_state[k].velocity = velocity;
    im.plane_state[k].since = steps_;
    compile();
}

template <typename T>
void World<T>::remove_plane(PlaneId id) {
    Impl& im = *impl_;
    const std::size_t k = plane_index(id);
    im.desc.planes.erase(im.desc.planes.begin() + std::ptrdiff_t(k));
    im.plane_state.erase(im.plane_state.begin() + std::ptrdiff_t(k));
    compile();
}

template <typename T>
std::span<const Event> World<T>::events() const {
    return impl_->events;
}

// --- Solver interface -----------------------------------------------------------------------

template <typename T>
void World<T>::get_state(std::span<T> y) const {
    const ParticleStore<T>& s = store_;
    const std::size_t n = s.count;
    assert(y.size() >= 6 * n);
    const AlignedVector<T>* arrays[6] = {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz};
    for (int k = 0; k < 6; ++k)
        std::copy_n(arrays[k]->data(), n, y.data() + k * n);
}

template <typename T>
void World<T>::set_state(std::span<const T> y) {
    ParticleStore<T>& s = store_;
    const std::size_t n = s.count;
    assert(y.size() >= 6 * n);
    AlignedVector<T>* arrays[6] = {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz};
    for (int k = 0; k < 6; ++k)
        std::copy_n(y.data() + k * n, n, arrays[k]->data());
    impl_->accel_valid = 0;
}

template <typename T>
void World<T>::derivative(std::span<T> dydt) {
    ParticleStore<T>& s = store_;
    Impl& im = *impl_;
    const std::size_t n = s.count;
    assert(dydt.size() >= 6 * n);
    // 1. Clear the accumulators.
    std::fill_n(s.fx.data(), n, T(0));
    std::fill_n(s.fy.data(), n, T(0));
    std::fill_n(s.fz.data(), n, T(0));
    // 2. Every force adds into them: springs, then the per-particle forces (a turbulence's air
    // at the stage time).
    im.forces.set_time(stage_time_);
    im.springs.accumulate(s.x.data(), s.y.data(), s.z.data(), s.vx.data(), s.vy.data(), s.vz.data(),
                          s.fx.data(), s.fy.data(), s.fz.data());
    detail::dispatch_terms(im.terms, [&]<bool G, bool D, bool M, bool F>() {
        for (std::size_t i = 0; i < n; ++i) {
            const Vec3<T> x{s.x[i], s.y[i], s.z[i]};
            const Vec3<T> v{s.vx[i], s.vy[i], s.vz[i]};
            const T q = M ? s.charge[i] : T(0);
            const Vec3<T> f = detail::total_force<G, D, M, F>(im.forces, x, v, s.mass[i], q,
                                                              Vec3<T>{s.fx[i], s.fy[i], s.fz[i]});
            s.fx[i] = f.x;
            s.fy[i] = f.y;
            s.fz[i] = f.z;
        }
    });
    // 3. Gather (v, f/m).
    T* out = dydt.data();
    std::copy_n(s.vx.data(), n, out);
    std::copy_n(s.vy.data(), n, out + n);
    std::copy_n(s.vz.data(), n, out + 2 * n);
    for (std::size_t i = 0; i < n; ++i) {
        out[3 * n + i] = s.fx[i] * s.inv_mass[i];
        out[4 * n + i] = s.fy[i] * s.inv_mass[i];
        out[5 * n + i] = s.fz[i] * s.inv_mass[i];
    }
    impl_->accel_valid = 0;  // f now holds forces, not the fused kernels' accelerations
}

template class World<float>;
template class World<double>;

}  // namespace gust
