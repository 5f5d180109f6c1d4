#include "engine/physics/world.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <thread>
#include <type_traits>

#include "engine/core/fp_env.h"
#include "engine/core/hash.h"
#include "engine/physics/emitter.h"
#include "engine/physics/world_impl.h"

namespace gust {
namespace {

template <typename T>
Vec3<T> cast(const Vec3d& v) {
    return Vec3<T>(v);
}

template <typename T>
void resize_all(std::size_t n, std::initializer_list<std::vector<T>*> arrays) {
    for (std::vector<T>* a : arrays)
        a->assign(n, T(0));
}

}  // namespace

template <typename T>
World<T>::World(const WorldDesc& desc)
    : settings_(desc.settings), plan_(make_step_plan(desc)), impl_(std::make_unique<Impl>()) {
    assert(settings_.dt > 0.0 && "WorldSettings::dt must be positive");
    Impl& im = *impl_;
    ParticleStore<T>& s = store_;
    const std::size_t cap = plan_.capacity;
    im.dt = settings_.dt;

    resize_all<T>(
        cap, {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.fx, &s.fy, &s.fz, &s.inv_mass, &s.mass});
    s.id.assign(cap, 0);
    if (plan_.needs_charge)
        s.charge.assign(cap, T(0));
    if (plan_.needs_age) {
        resize_all<T>(cap, {&s.age, &s.lifetime});
        s.birth.assign(cap, 0);
    }
    if (plan_.emitters)
        s.emitter.assign(cap, 0);

    for (const ParticleDesc& p : desc.particles) {
        const std::size_t i = s.count++;
        s.x[i] = T(p.position.x);
        s.y[i] = T(p.position.y);
        s.z[i] = T(p.position.z);
        s.vx[i] = p.pinned ? T(0) : T(p.velocity.x);
        s.vy[i] = p.pinned ? T(0) : T(p.velocity.y);
        s.vz[i] = p.pinned ? T(0) : T(p.velocity.z);
        // A pinned particle has no weight and no inverse mass: every force on it is finite
        // and its acceleration f * inv_mass is exactly zero.
        s.mass[i] = p.pinned ? T(0) : T(p.mass);
        s.inv_mass[i] = p.pinned ? T(0) : T(1.0 / p.mass);
        s.id[i] = std::uint32_t(i);
        if (plan_.needs_charge)
            s.charge[i] = T(p.charge);
        if (plan_.needs_age)
            s.lifetime[i] = std::numeric_limits<T>::infinity();
    }
    im.explicit_count = std::uint32_t(s.count);
    im.next_id = im.explicit_count;

    // Forces: the uniform ones as the plan merged them, the fields and attractors one by one.
    detail::ForceSet<T>& fs = im.forces;
    for (const ForceDesc& force : desc.forces) {
        const VortexDesc* v = nullptr;
        detail::Field<T> f;
        if (const auto* vd = std::get_if<VortexDesc>(&force)) {
            v = vd;
            if (vd->magnitude == 0.0)
                v = nullptr;
        }
        if (const auto* td = std::get_if<TornadoDesc>(&force)) {
            v = &td->vortex;
            f.lift = T(td->lift);
            f.inv_lift_radius2 = T(1.0 / (td->lift_radius * td->lift_radius));
            f.inflow = T(td->inflow);
            if (td->vortex.magnitude == 0.0 && td->lift == 0.0 && td->inflow == 0.0)
                v = nullptr;
        }
        if (v != nullptr && v->coupling != 0.0) {
            f.center = cast<T>(v->center);
            f.axis = cast<T>(normalized(v->axis));
            f.magnitude = T(v->magnitude);
            f.half_tightness = T(v->tightness / 2.0);
            f.core = T(v->core_radius);
            f.core2 = T(v->core_radius * v->core_radius);
            f.coupling = T(v->coupling);
            fs.fields.push_back(f);
            fs.coupling_sum += f.coupling;
        }
        if (const auto* a = std::get_if<AttractorDesc>(&force); a && a->strength != 0.0) {
            fs.attractors.push_back(
                {cast<T>(a->center), T(a->strength), T(a->softening * a->softening)});
        }
    }
    fs.gravity = cast<T>(plan_.gravity_acceleration);
    fs.drag = T(plan_.drag_coefficient);
    fs.magnetic = cast<T>(plan_.magnetic_field);
    im.terms = {plan_.gravity, plan_.drag, plan_.magnetic, plan_.fields || plan_.attractors};

    // Springs.
    for (const SpringDesc& sp : desc.springs) {
        assert(sp.a < s.count && sp.b < s.count && "spring index out of range");
        im.springs.a.push_back(sp.a);
        im.springs.b.push_back(sp.b);
        im.springs.stiffness.push_back(T(sp.stiffness));
        im.springs.damping.push_back(T(sp.damping));
        double rest = sp.rest_length;
        if (rest < 0.0)
            rest = length(desc.particles[sp.a].position - desc.particles[sp.b].position);
        im.springs.rest.push_back(T(rest));
        im.springs.damped |= sp.damping != 0.0;
    }

    for (const PlaneDesc& p : desc.planes) {
        im.planes.push_back(
            {cast<T>(p.point), cast<T>(normalized(p.normal)), T(p.restitution), T(p.friction)});
    }
    im.tolerances = {T(settings_.contact_distance), T(settings_.contact_speed)};

    for (const EmitterDesc& e : desc.emitters) {
        EmitterDesc copy = e;
        copy.direction = normalized(e.direction);
        im.emitters.push_back(std::move(copy));
    }
    im.spawned.assign(im.emitters.size(), 0);

    im.uniform_mass = plan_.uniform_mass;
    im.mass0 = T(plan_.mass);
    im.inv_mass0 = plan_.uniform_mass ? T(1.0 / plan_.mass) : T(0);
    im.constant_kernel = plan_.constant_acceleration && !plan_.pinned;
    im.check_finite = settings_.check_finite;
    const unsigned threads = settings_.threads != 0
                                 ? settings_.threads
                                 : std::max(1u, std::thread::hardware_concurrency());
    if (threads > 1)
        im.pool = std::make_unique<ThreadPool>(threads);

    // Scratch for the chosen scheme, so that step() never allocates.
    const Integrator integ = plan_.integrator;
    const bool generic =
        integ == Integrator::Euler || integ == Integrator::Midpoint || integ == Integrator::Rk4;
    if (generic) {
        resize_all<T>(6 * cap, {&im.k1, &im.yt});
    } else if (integ == Integrator::ImplicitEuler) {
        resize_all<T>(3 * cap,
                      {&im.cg_r, &im.cg_z, &im.cg_p, &im.cg_q, &im.cg_x, &im.cg_b, &im.cg_diag});
        im.cg_damping.assign(cap, T(0));
        im.jacobians.resize(im.springs.size());
        if (plan_.planes)
            resize_all<T>(cap, {&im.px0, &im.py0, &im.pz0, &im.pvx0, &im.pvy0, &im.pvz0});
    } else if (plan_.springs) {
        resize_all<T>(cap, {&im.sx, &im.sy, &im.sz});
        if (im.springs.damped)
            resize_all<T>(cap, {&im.hx, &im.hy, &im.hz});
        if (plan_.planes)
            resize_all<T>(cap, {&im.px0, &im.py0, &im.pz0, &im.pvx0, &im.pvy0, &im.pvz0});
    }
}

template <typename T>
World<T>::~World() = default;
template <typename T>
World<T>::World(World&&) noexcept = default;
template <typename T>
World<T>& World<T>::operator=(World&&) noexcept = default;

template <typename T>
StepStatus World<T>::step() {
    if (!failure_.quantity.empty())
        return StepStatus::NonFinite;
    DenormalFlushGuard flush;
    const StepStatus emitted = emit();
    const bool checked = integrate();
    age();  // removes particles, so it keeps the kernel's check true
    ++steps_;
    if (settings_.check_finite && !checked && !validate())
        return StepStatus::NonFinite;
    return emitted;
}

template <typename T>
StepStatus World<T>::emit() {
    Impl& im = *impl_;
    StepStatus status = StepStatus::Ok;
    const double t0 = time();
    const double t1 = double(steps_ + 1) * settings_.dt;
    for (std::size_t e = 0; e < im.emitters.size(); ++e) {
        const std::uint64_t due = emitted_by(im.emitters[e], t1) - emitted_by(im.emitters[e], t0);
        for (std::uint64_t k = 0; k < due; ++k) {
            const std::uint64_t index = im.spawned[e]++;
            if (store_.count == store_.capacity()) {
                ++dropped_spawns_;
                status = StepStatus::CapacityReached;
                continue;
            }
            spawn(e, index);
        }
    }
    return status;
}

template <typename T>
void World<T>::spawn(std::size_t emitter, std::uint64_t index) {
    Impl& im = *impl_;
    ParticleStore<T>& s = store_;
    const Emission em = sample_emission(im.emitters[emitter], settings_.seed, emitter, index);
    const std::size_t i = s.count++;
    s.x[i] = T(em.position.x);
    s.y[i] = T(em.position.y);
    s.z[i] = T(em.position.z);
    s.vx[i] = T(em.velocity.x);
    s.vy[i] = T(em.velocity.y);
    s.vz[i] = T(em.velocity.z);
    s.fx[i] = s.fy[i] = s.fz[i] = T(0);
    s.mass[i] = T(em.mass);
    s.inv_mass[i] = T(1.0 / em.mass);
    s.id[i] = im.next_id++;
    if (s.has_charge())
        s.charge[i] = T(em.charge);
    if (s.has_age()) {
        s.age[i] = T(0);
        s.lifetime[i] = T(em.lifetime);
        s.birth[i] = steps_;
    }
    s.emitter[i] = std::uint32_t(emitter + 1);
}

template <typename T>
bool World<T>::integrate() {
    Impl& im = *impl_;
    const double t = time();
    switch (plan_.integrator) {
        case Integrator::SymplecticEuler:
        case Integrator::Verlet:
        case Integrator::Boris:
            return detail::integrate_fused(*this, im, store_, plan_.integrator, t);
        case Integrator::Euler:
        case Integrator::Midpoint:
        case Integrator::Rk4:
            detail::integrate_generic(*this, im, store_, plan_.integrator, t);
            break;
        case Integrator::ImplicitEuler:
            detail::integrate_implicit<T>(im, store_, settings_, t);
            break;
        case Integrator::Auto:
            assert(false && "the plan resolves auto");
            break;
    }
    return false;
}

template <typename T>
void World<T>::remove(std::size_t slot) {
    ParticleStore<T>& s = store_;
    const std::size_t last = --s.count;
    if (slot == last)
        return;
    auto move = [&](auto& a) {
        if (!a.empty())
            a[slot] = a[last];
    };
    move(s.x), move(s.y), move(s.z), move(s.vx), move(s.vy), move(s.vz);
    move(s.fx), move(s.fy), move(s.fz), move(s.inv_mass), move(s.mass), move(s.id);
    move(s.charge), move(s.age), move(s.lifetime), move(s.birth), move(s.emitter);
}

template <typename T>
void World<T>::age() {
    ParticleStore<T>& s = store_;
    if (!s.has_age())
        return;
    // The age is k dt for a particle k steps old, rounded once (a running sum of dt would
    // drift by a rounding a step and move deaths across step boundaries). A particle dies at
    // the end of the step in which its age reaches its lifetime.
    const std::uint64_t now = steps_ + 1;  // this step is being completed
    const double dt = settings_.dt;
    for (std::size_t i = s.count; i-- > 0;) {
        s.age[i] = T(double(now - s.birth[i]) * dt);
        if (s.age[i] >= s.lifetime[i])
            remove(i);
    }
    impl_->accel_valid = std::min(impl_->accel_valid, s.count);
}

template <typename T>
bool World<T>::validate() {
    const ParticleStore<T>& s = store_;
    const std::vector<T>* arrays[6] = {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz};
    static constexpr const char* kNames[6] = {"position.x", "position.y", "position.z",
                                              "velocity.x", "velocity.y", "velocity.z"};
    // One branch-free pass per array; the rare failure is located after.
    bool ok = true;
    for (const std::vector<T>* a : arrays)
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
    h.add_span(std::span<const std::uint64_t>(impl_->spawned));
    h.add_span(s.live(s.id));
    for (const std::vector<T>* a : {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz})
        h.add_span(s.live(*a));
    if (s.has_age())
        h.add_span(s.live(s.age));
    return h.value();
}

// --- Solver interface -----------------------------------------------------------------------

template <typename T>
void World<T>::get_state(std::span<T> y) const {
    const ParticleStore<T>& s = store_;
    const std::size_t n = s.count;
    assert(y.size() >= 6 * n);
    const std::vector<T>* arrays[6] = {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz};
    for (int k = 0; k < 6; ++k)
        std::copy_n(arrays[k]->data(), n, y.data() + k * n);
}

template <typename T>
void World<T>::set_state(std::span<const T> y) {
    ParticleStore<T>& s = store_;
    const std::size_t n = s.count;
    assert(y.size() >= 6 * n);
    std::vector<T>* arrays[6] = {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz};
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
    // 2. Every force adds into them: springs, then the per-particle forces.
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

// --- Snapshot ---------------------------------------------------------------------------------

namespace {

constexpr std::uint32_t kSnapshotMagic = 0x54535547;  // "GUST"
constexpr std::uint32_t kSnapshotVersion = 2;

class Writer {
public:
    explicit Writer(std::vector<std::uint8_t>& out) : out_(out) {}
    template <typename V>
    void put(const V& v) {
        append(&v, sizeof(V));
    }
    template <typename V>
    void put_array(const std::vector<V>& a, std::size_t n) {
        if (!a.empty())
            append(a.data(), n * sizeof(V));
    }

private:
    void append(const void* data, std::size_t size) {
        const std::size_t at = out_.size();
        out_.resize(at + size);
        std::memcpy(out_.data() + at, data, size);
    }
    std::vector<std::uint8_t>& out_;
};

class Reader {
public:
    explicit Reader(std::span<const std::uint8_t> in) : in_(in) {}
    template <typename V>
    bool get(V& v) {
        if (in_.size() - pos_ < sizeof(V))
            return false;
        std::memcpy(&v, in_.data() + pos_, sizeof(V));
        pos_ += sizeof(V);
        return true;
    }
    template <typename V>
    bool get_array(std::vector<V>& a, std::size_t n) {
        if (a.empty())
            return true;
        if (n > a.size() || (in_.size() - pos_) / sizeof(V) < n)
            return false;
        std::memcpy(a.data(), in_.data() + pos_, n * sizeof(V));
        pos_ += n * sizeof(V);
        return true;
    }
    bool done() const { return pos_ == in_.size(); }
    std::size_t remaining() const { return in_.size() - pos_; }

private:
    std::span<const std::uint8_t> in_;
    std::size_t pos_ = 0;
};

}  // namespace

template <typename T>
std::vector<std::uint8_t> World<T>::save_state() const {
    const ParticleStore<T>& s = store_;
    const Impl& im = *impl_;
    std::vector<std::uint8_t> out;
    Writer w(out);
    w.put(kSnapshotMagic);
    w.put(kSnapshotVersion);
    w.put(std::uint32_t(sizeof(T)));
    w.put(std::uint64_t(s.capacity()));
    w.put(std::uint64_t(im.spawned.size()));
    w.put(steps_);
    w.put(dropped_spawns_);
    w.put(std::uint64_t(s.count));
    w.put(im.next_id);
    w.put(std::uint64_t(im.accel_valid));
    w.put_array(im.spawned, im.spawned.size());
    for (const std::vector<T>* a : {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.fx, &s.fy, &s.fz,
                                    &s.inv_mass, &s.mass, &s.charge, &s.age, &s.lifetime}) {
        w.put_array(*a, s.count);
    }
    w.put_array(s.id, s.count);
    w.put_array(s.emitter, s.count);
    w.put_array(s.birth, s.count);
    return out;
}

template <typename T>
bool World<T>::load_state(std::span<const std::uint8_t> bytes) {
    ParticleStore<T>& s = store_;
    Impl& im = *impl_;
    Reader r(bytes);
    std::uint32_t magic = 0, version = 0, scalar = 0, next_id = 0;
    std::uint64_t capacity = 0, emitters = 0, steps = 0, dropped = 0, count = 0, valid = 0;
    if (!r.get(magic) || !r.get(version) || !r.get(scalar) || !r.get(capacity) ||
        !r.get(emitters) || !r.get(steps) || !r.get(dropped) || !r.get(count) || !r.get(next_id) ||
        !r.get(valid)) {
        return false;
    }
    if (magic != kSnapshotMagic || version != kSnapshotVersion || scalar != sizeof(T) ||
        capacity != s.capacity() || emitters != im.spawned.size() || count > capacity ||
        valid > count) {
        return false;
    }
    // Check the size of every array first, so that a short or long file leaves the world as it
    // was, then read straight into the store (no allocation, no copy of the store).
    std::size_t per_particle = 0;
    for (const std::vector<T>* a : {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.fx, &s.fy, &s.fz,
                                    &s.inv_mass, &s.mass, &s.charge, &s.age, &s.lifetime}) {
        per_particle += a->empty() ? 0 : sizeof(T);
    }
    per_particle += s.id.empty() ? 0 : sizeof(std::uint32_t);
    per_particle += s.emitter.empty() ? 0 : sizeof(std::uint32_t);
    per_particle += s.birth.empty() ? 0 : sizeof(std::uint64_t);
    if (r.remaining() != im.spawned.size() * sizeof(std::uint64_t) + count * per_particle)
        return false;
    [[maybe_unused]] bool ok = r.get_array(im.spawned, im.spawned.size());
    for (std::vector<T>* a : {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.fx, &s.fy, &s.fz,
                              &s.inv_mass, &s.mass, &s.charge, &s.age, &s.lifetime}) {
        ok = ok && r.get_array(*a, count);
    }
    ok = ok && r.get_array(s.id, count) && r.get_array(s.emitter, count) &&
         r.get_array(s.birth, count) && r.done();
    assert(ok && "the sizes were checked");
    s.count = count;
    im.next_id = next_id;
    im.accel_valid = valid;
    steps_ = steps;
    dropped_spawns_ = dropped;
    failure_ = {};
    return true;
}

template class World<float>;
template class World<double>;

}  // namespace gust
