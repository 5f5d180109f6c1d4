// Snapshots: World::save_state and load_state.
//
// A snapshot holds what a world created from the original description needs to continue bit
// for bit: the live description as run-time changes left it (forces, planes and colliders with
// their motion, emitters with their state), the pending kills and what spawns brought in, then the
// particle arrays. One function lists the fields (io), for writing and for reading alike, so
// the two cannot drift apart; a force's or a collider's fields are its schema's (gust/schema.h),
// so a new kind needs nothing here. Reading parses and checks everything before it changes the
// world: a short, long or foreign file leaves the world as it was.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>
#include <variant>

#include "engine/core/hash.h"
#include "engine/physics/validate_rules.h"
#include "engine/physics/world_impl.h"

namespace gust {
namespace {

constexpr std::uint32_t kSnapshotMagic = 0x54535547;  // "GUST"
// 4: colliders, 5: contact impulses, 6: radii of their own, contact rows in cell order
constexpr std::uint32_t kSnapshotVersion = 6;

class Writer {
public:
    explicit Writer(std::vector<std::uint8_t>& out) : out_(out) {}
    static constexpr bool kReading = false;
    bool ok() const { return true; }
    void fail() {}
    template <typename V>
    void raw(const V* data, std::size_t n) {
        static_assert(std::is_trivially_copyable_v<V>);
        const std::size_t at = out_.size();
        out_.resize(at + n * sizeof(V));
        if (n != 0)
            std::memcpy(out_.data() + at, data, n * sizeof(V));
    }
    template <typename V>
    void size(const std::vector<V>& v) {
        const std::uint64_t n = v.size();
        raw(&n, 1);
    }

private:
    std::vector<std::uint8_t>& out_;
};

class Reader {
public:
    explicit Reader(std::span<const std::uint8_t> in) : in_(in) {}
    static constexpr bool kReading = true;
    bool ok() const { return ok_; }
    void fail() { ok_ = false; }
    template <typename V>
    void raw(V* data, std::size_t n) {
        if (!ok_ || (in_.size() - pos_) / sizeof(V) < n) {
            ok_ = false;
            return;
        }
        if (n != 0)
            std::memcpy(data, in_.data() + pos_, n * sizeof(V));
        pos_ += n * sizeof(V);
    }
    /// Reads a vector's length and sizes it; a length the rest of the input cannot hold fails.
    /// Every element type here encodes to at least max(4, sizeof / 8) bytes, so what a file
    /// makes the reader allocate is bounded by 8 times its size.
    template <typename V>
    void size(std::vector<V>& v) {
        std::uint64_t n = 0;
        raw(&n, 1);
        constexpr std::size_t kLeast = std::max<std::size_t>(4, sizeof(V) / 8);
        if (!ok_ || n > (in_.size() - pos_) / kLeast) {
            ok_ = false;
            return;
        }
        v.resize(std::size_t(n));
    }
    std::size_t remaining() const { return in_.size() - pos_; }
    std::span<const std::uint8_t> rest() const { return in_.subspan(pos_); }

private:
    std::span<const std::uint8_t> in_;
    std::size_t pos_ = 0;
    bool ok_ = true;
};

// --- The fields, listed once --------------------------------------------------------------

template <typename A, typename V>
requires std::is_arithmetic_v<V> || std::is_enum_v<V>
void io(A& a, V& v) {
    a.raw(&v, 1);
}
template <typename A>
void io(A& a, bool& b) {
    std::uint8_t v = b ? 1 : 0;
    a.raw(&v, 1);
    b = v != 0;
}
template <typename A>
void io(A& a, Vec3d& v) {
    io(a, v.x), io(a, v.y), io(a, v.z);
}
template <typename A>
void io(A& a, Range& r) {
    io(a, r.min), io(a, r.max);
}
template <typename A>
void io(A& a, Burst& b) {
    io(a, b.time), io(a, b.count);
}
template <typename A>
void io(A& a, PathKey& k) {
    io(a, k.time), io(a, k.position);
}
template <typename A, typename V, std::size_t N>
void io(A& a, std::array<V, N>& v) {
    for (V& item : v)
        io(a, item);
}
template <typename A, typename V>
void io(A& a, std::vector<V>& v) {
    a.size(v);
    for (V& item : v)
        io(a, item);
}
template <typename A, typename V>
void io(A& a, std::optional<V>& o) {
    bool has = o.has_value();
    io(a, has);
    if (A::kReading && has && !o)
        o.emplace();
    if (has)
        io(a, *o);
    else
        o.reset();
}
template <typename A>
void io(A& a, EmitterId& id) {
    io(a, id.value);
}

/// A force or a collider: the fields of its schema, in order (gust/schema.h).
template <typename A, typename Desc>
requires described<Desc>
void io(A& a, Desc& d) {
    for_each_field(d, [&a](const auto&, auto& value) { io(a, value); });
}

/// The alternative with index `index`, default-constructed, or false past the last one.
template <typename Variant, std::size_t I = 0>
bool emplace_index(Variant& v, std::size_t index) {
    if constexpr (I < std::variant_size_v<Variant>) {
        if (index == I) {
            v.template emplace<I>();
            return true;
        }
        return emplace_index<Variant, I + 1>(v, index);
    }
    return false;
}

/// A variant (ForceDesc, ColliderDesc): the alternative's index, then the alternative.
template <typename A, typename... Alt>
void io(A& a, std::variant<Alt...>& v) {
    std::uint32_t index = std::uint32_t(v.index());
    io(a, index);
    if (A::kReading && !emplace_index(v, index)) {
        a.fail();
        return;
    }
    std::visit([&](auto& alt) { io(a, alt); }, v);
}

template <typename A>
void io(A& a, PlaneDesc& p) {
    io(a, p.point), io(a, p.normal), io(a, p.restitution), io(a, p.friction);
}
template <typename A>
void io(A& a, CollisionsDesc& c) {
    io(a, c.radius), io(a, c.restitution), io(a, c.friction);
}
template <typename A>
void io(A& a, detail::Motion& m) {
    io(a, m.id), io(a, m.velocity), io(a, m.since);
}
template <typename A>
void io(A& a, EmitterDesc& e) {
    io(a, e.shape), io(a, e.position), io(a, e.direction), io(a, e.radius);
    io(a, e.half_extents), io(a, e.spread), io(a, e.rate), io(a, e.bursts);
    io(a, e.start), io(a, e.stop), io(a, e.speed), io(a, e.lifetime), io(a, e.mass);
    io(a, e.charge), io(a, e.trigger), io(a, e.parent), io(a, e.count);
    io(a, e.inherit_velocity), io(a, e.path);
}
template <typename A>
void io(A& a, detail::EmitterState& e) {
    io(a, e.active), io(a, e.position), io(a, e.direction), io(a, e.moving);
    io(a, e.target_position), io(a, e.target_direction), io(a, e.paused);
    io(a, e.spawned), io(a, e.pending);
}
template <typename A>
void io(A& a, ParticleId& id) {
    io(a, id.value);
}
template <typename A>
void io(A& a, SpawnedTraits& t) {
    io(a, t.charge), io(a, t.pinned), io(a, t.mass), io(a, t.mixed_mass), io(a, t.radii);
}

template <typename A>
void io(A& a, ParticleDesc& p) {
    io(a, p.position), io(a, p.velocity), io(a, p.mass), io(a, p.charge), io(a, p.pinned);
}
template <typename A>
void io(A& a, SpringDesc& s) {
    io(a, s.a), io(a, s.b), io(a, s.stiffness), io(a, s.damping), io(a, s.rest_length);
}
template <typename A>
void io(A& a, WorldSettings& s) {
    // Not threads, check_finite or events: they change what a step is watched by, not what it
    // computes (every thread count gives the same bits), so a snapshot resumes under any.
    io(a, s.dt), io(a, s.integrator), io(a, s.seed), io(a, s.max_particles);
    io(a, s.contact_distance), io(a, s.contact_speed), io(a, s.cg_max_iterations);
    io(a, s.cg_tolerance);
}

/// The live description and the counters beside the particle arrays.
struct Header {
    std::uint32_t magic = kSnapshotMagic;
    std::uint32_t version = kSnapshotVersion;
    std::uint32_t scalar = 0;  // sizeof(T)
    std::uint64_t origin = 0;  // fingerprint() of the description the world was created from
    std::uint64_t capacity = 0;
    std::uint64_t steps = 0;
    std::uint64_t dropped = 0;
    std::uint64_t count = 0;
    std::uint32_t next_id = 0;
    std::uint64_t accel_valid = 0;
    std::uint64_t explicit_count = 0;
    std::vector<ForceDesc> forces;
    std::vector<std::uint32_t> force_ids;
    std::uint32_t next_force_id = 0;
    std::vector<PlaneDesc> planes;
    std::vector<detail::Motion> plane_state;
    std::uint32_t next_plane_id = 0;
    std::vector<ColliderDesc> colliders;
    std::vector<detail::Motion> collider_state;
    std::array<std::uint32_t, kColliderKinds> next_collider_id{};
    std::vector<EmitterDesc> emitters;
    std::vector<detail::EmitterState> emitter_state;
    std::vector<ParticleId> pending_kills;
    SpawnedTraits spawned;
    // Which optional arrays follow (charge, age + lifetime + born, emitter, radius).
    bool charge = false, age = false, emitter = false, radius = false;
    // With [collisions]: the last step's contact impulses (ParticleContacts::Memory), in double.
    std::vector<std::uint32_t> contact_owner, contact_start, contact_other, contact_row;
    std::vector<double> contact_lambda, contact_friction;
};

template <typename A>
void io(A& a, Header& h) {
    io(a, h.magic), io(a, h.version), io(a, h.scalar);
    if (A::kReading && (h.magic != kSnapshotMagic || h.version != kSnapshotVersion)) {
        a.fail();
        return;
    }
    io(a, h.origin), io(a, h.capacity), io(a, h.steps), io(a, h.dropped), io(a, h.count),
        io(a, h.next_id);
    io(a, h.accel_valid), io(a, h.explicit_count);
    io(a, h.forces), io(a, h.force_ids), io(a, h.next_force_id);
    io(a, h.planes), io(a, h.plane_state), io(a, h.next_plane_id);
    io(a, h.colliders), io(a, h.collider_state), io(a, h.next_collider_id);
    io(a, h.emitters), io(a, h.emitter_state), io(a, h.pending_kills), io(a, h.spawned);
    io(a, h.charge), io(a, h.age), io(a, h.emitter), io(a, h.radius);
    io(a, h.contact_owner), io(a, h.contact_start), io(a, h.contact_other), io(a, h.contact_row);
    io(a, h.contact_lambda), io(a, h.contact_friction);
}

/// Whether the colliders' run-time state is one a world could have reached: each id below the
/// next id of its kind and used once within it (or a later add_collider would give an id twice),
/// each velocity finite (as the mutators require). collider_state is as long as colliders.
bool colliders_consistent(const Header& h) {
    std::vector<std::pair<std::size_t, std::uint32_t>> ids;  // (kind, id)
    for (std::size_t k = 0; k < h.colliders.size(); ++k) {
        const std::size_t kind = h.colliders[k].index();
        const detail::Motion& m = h.collider_state[k];
        if (m.id >= h.next_collider_id[kind] || !std::isfinite(m.velocity.x) ||
            !std::isfinite(m.velocity.y) || !std::isfinite(m.velocity.z)) {
            return false;
        }
        ids.emplace_back(kind, m.id);
    }
    std::sort(ids.begin(), ids.end());
    return std::adjacent_find(ids.begin(), ids.end()) == ids.end();
}

/// The particle arrays of a store, in snapshot order, with whether each is present.
template <typename T, typename Fn>
void for_each_array(ParticleStore<T>& s, const Header& h, Fn&& fn) {
    for (AlignedVector<T>* v :
         {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.fx, &s.fy, &s.fz, &s.inv_mass, &s.mass})
        fn(*v, true);
    fn(s.id, true);
    fn(s.charge, h.charge);
    fn(s.age, h.age);
    fn(s.lifetime, h.age);
    fn(s.born, h.age);
    fn(s.emitter, h.emitter);
    fn(s.radius, h.radius);
}

/// Element i of the array of `V` that starts `offset` bytes into `bytes`.
template <typename V>
V element(std::span<const std::uint8_t> bytes, std::size_t offset, std::size_t i) {
    V v;
    std::memcpy(&v, bytes.data() + offset + i * sizeof(V), sizeof(V));
    return v;
}

/// Whether the particle arrays of a snapshot (`arrays`, in for_each_array's order, exactly the
/// header's count long) hold what every step keeps true (world.cpp, check_step_invariants):
/// one distinct id a particle, each below next_id; ages in [0, lifetime) and finite birth times
/// no later than the snapshot's time `now` (as every step leaves them: a birth is in the step
/// that makes it, at its end at the latest);
/// emitter indices of the snapshot's emitters; radii that the world has walls for (`radii`,
/// in T). Read from the bytes, before the world changes.
template <typename T>
bool particles_consistent(std::span<const std::uint8_t> arrays, const Header& h, double now,
                          const std::vector<T>& radii) {
    const std::size_t n = std::size_t(h.count);
    std::size_t offset = 11 * n * sizeof(T);  // x, y, z, vx, vy, vz, fx, fy, fz, inv_mass, mass
    std::vector<std::uint32_t> ids(n);
    for (std::size_t i = 0; i < n; ++i) {
        ids[i] = element<std::uint32_t>(arrays, offset, i);
        if (ids[i] >= h.next_id)
            return false;
    }
    std::sort(ids.begin(), ids.end());
    if (std::adjacent_find(ids.begin(), ids.end()) != ids.end())
        return false;
    offset += n * sizeof(std::uint32_t) + (h.charge ? n * sizeof(T) : 0);
    if (h.age) {
        const std::size_t lifetimes = offset + n * sizeof(T);
        const std::size_t births = lifetimes + n * sizeof(T);
        for (std::size_t i = 0; i < n; ++i) {
            const T age = element<T>(arrays, offset, i);
            if (!(age >= T(0) && age < element<T>(arrays, lifetimes, i)))
                return false;
            const double born = element<double>(arrays, births, i);
            if (!(std::isfinite(born) && born <= now))
                return false;
        }
        offset = births + n * sizeof(double);
    }
    if (h.emitter) {
        for (std::size_t i = 0; i < n; ++i) {
            if (element<std::uint32_t>(arrays, offset, i) > h.emitters.size())
                return false;
        }
        offset += n * sizeof(std::uint32_t);
    }
    if (h.radius) {
        for (std::size_t i = 0; i < n; ++i) {
            const T r = element<T>(arrays, offset, i);
            if (std::find(radii.begin(), radii.end(), r) == radii.end())
                return false;
        }
    }
    return true;
}

}  // namespace

std::uint64_t detail::fingerprint(const WorldDesc& desc) {
    WorldDesc copy = desc;
    std::vector<std::uint8_t> bytes;
    Writer w(bytes);
    io(w, copy.settings), io(w, copy.particles), io(w, copy.springs), io(w, copy.forces);
    io(w, copy.planes), io(w, copy.colliders), io(w, copy.emitters);
    if (copy.collisions)  // absent, the description's fingerprint is what it was before them
        io(w, *copy.collisions);
    // As for [collisions]: only a description with radii of their own has them in its print.
    std::vector<double> radii;
    for (const ParticleDesc& p : copy.particles)
        radii.push_back(p.radius);
    if (std::any_of(radii.begin(), radii.end(), [](double r) { return r != 0.0; }))
        io(w, radii);
    Fnv1a h;
    h.add_bytes(bytes.data(), bytes.size());
    return h.value();
}

template <typename T>
std::vector<std::uint8_t> World<T>::save_state() const {
    ParticleStore<T>& s = const_cast<ParticleStore<T>&>(store_);
    const Impl& im = *impl_;
    Header h;
    h.scalar = sizeof(T);
    h.origin = im.origin;
    h.capacity = s.capacity();
    h.steps = steps_;
    h.dropped = dropped_spawns_;
    h.count = s.count;
    h.next_id = im.next_id;
    h.accel_valid = im.accel_valid;
    h.explicit_count = im.explicit_count;
    h.forces = im.desc.forces;
    h.force_ids = im.force_ids;
    h.next_force_id = im.next_force_id;
    h.planes = im.desc.planes;
    h.plane_state = im.plane_state;
    h.next_plane_id = im.next_plane_id;
    h.colliders = im.desc.colliders;
    h.collider_state = im.collider_state;
    h.next_collider_id = im.next_collider_id;
    h.emitters = im.desc.emitters;
    h.emitter_state = im.emitter_state;
    h.pending_kills = im.pending_kills;
    h.spawned = im.spawned_traits;
    h.charge = s.has_charge();
    h.age = s.has_age();
    h.emitter = s.has_emitter();
    h.radius = s.has_radius();
    const auto& memory = im.contacts.memory();
    h.contact_owner = memory.owner;
    h.contact_start = memory.start;
    h.contact_other = memory.other;
    h.contact_row = memory.row;
    h.contact_lambda.assign(memory.lambda.begin(), memory.lambda.end());
    h.contact_friction.assign(memory.friction.begin(), memory.friction.end());
    std::vector<std::uint8_t> out;
    Writer w(out);
    io(w, h);
    for_each_array(s, h, [&](auto& v, bool present) {
        if (present)
            w.raw(v.data(), s.count);
    });
    return out;
}

template <typename T>
bool World<T>::load_state(std::span<const std::uint8_t> bytes) {
    Impl& im = *impl_;
    Reader r(bytes);
    Header h;
    io(r, h);
    // A capacity beyond what the world could have grown to is refused before it allocates.
    const std::uint64_t most_capacity = std::max<std::uint64_t>(
        {store_.capacity(), plan_.capacity, 2 * h.count + 16, kDefaultCapacity});
    if (!r.ok() || h.scalar != sizeof(T) || h.origin != im.origin || h.count > h.capacity ||
        h.capacity > most_capacity || h.accel_valid > h.count ||
        h.explicit_count != im.explicit_count || h.force_ids.size() != h.forces.size() ||
        h.plane_state.size() != h.planes.size() || h.collider_state.size() != h.colliders.size() ||
        h.emitter_state.size() != h.emitters.size() || !colliders_consistent(h)) {
        return false;
    }
    // The run-time changes it carries keep the rules create() and the mutators keep.
    std::vector<DescError> errors;
    for (const ForceDesc& f : h.forces)
        detail::check_force(f, "forces", errors);
    for (const PlaneDesc& p : h.planes)
        detail::check_plane(p, "planes", errors);
    for (const ColliderDesc& c : h.colliders)
        detail::check_collider(c, "colliders", errors);
    for (const EmitterDesc& e : h.emitters)
        detail::check_emitter(e, h.emitters.size(), "emitters", errors);
    if (!errors.empty())
        return false;
    typename detail::ParticleContacts<T>::Memory contacts;
    contacts.owner = std::move(h.contact_owner);
    contacts.start = std::move(h.contact_start);
    contacts.other = std::move(h.contact_other);
    contacts.row = std::move(h.contact_row);
    contacts.lambda.assign(h.contact_lambda.begin(), h.contact_lambda.end());
    contacts.friction.assign(h.contact_friction.begin(), h.contact_friction.end());
    if (!contacts.consistent(std::size_t(h.capacity)) ||
        (!plan_.collisions && !contacts.owner.empty()))
        return false;
    // The arrays must be exactly what is left.
    std::size_t per_particle = 11 * sizeof(T) + sizeof(std::uint32_t);
    per_particle += h.charge ? sizeof(T) : 0;
    per_particle += h.age ? 2 * sizeof(T) + sizeof(double) : 0;
    per_particle += h.emitter ? sizeof(std::uint32_t) : 0;
    per_particle += h.radius ? sizeof(T) : 0;
    if (r.remaining() / per_particle < h.count || r.remaining() != h.count * per_particle)
        return false;
    // Radii of their own: those of the description and the spawned ones, each with walls.
    const auto finite_positive = [](double x) { return std::isfinite(x) && x > 0.0; };
    if (h.spawned.radii.size() > kMaxRadii ||
        !std::all_of(h.spawned.radii.begin(), h.spawned.radii.end(), finite_positive))
        return false;
    const std::vector<double> own = own_radii(im.desc, h.spawned);
    if (own.size() > kMaxRadii || h.radius != !own.empty())
        return false;
    std::vector<T> radii{T(common_radius())};
    for (const double r : own)
        radii.push_back(T(r));
    if (!particles_consistent<T>(r.rest(), h, time_after(h.steps), radii))
        return false;

    // Room first: if that fails (it throws), the world is still as it was, only bigger.
    allocate(std::size_t(h.capacity));
    // Everything checks: the world becomes the snapshot's.
    im.events.clear();
    im.desc.forces = std::move(h.forces);
    im.force_ids = std::move(h.force_ids);
    im.next_force_id = h.next_force_id;
    im.desc.planes = std::move(h.planes);
    im.plane_state = std::move(h.plane_state);
    im.next_plane_id = h.next_plane_id;
    im.desc.colliders = std::move(h.colliders);
    im.collider_state = std::move(h.collider_state);
    im.next_collider_id = h.next_collider_id;
    im.desc.emitters = std::move(h.emitters);
    im.emitter_state = std::move(h.emitter_state);
    im.pending_kills = std::move(h.pending_kills);
    im.spawned_traits = h.spawned;
    steps_ = h.steps;
    dropped_spawns_ = h.dropped;
    failure_ = {};
    store_.count = 0;
    compile();
    ParticleStore<T>& s = store_;
    s.count = h.count;
    Reader arrays(r.rest());
    for_each_array(s, h, [&](auto& v, bool present) {
        using V = typename std::decay_t<decltype(v)>::value_type;
        if (present && !v.empty()) {
            arrays.raw(v.data(), s.count);
        } else if (present) {
            std::vector<V> skip(s.count);      // the world keeps no such array (cannot happen when
            arrays.raw(skip.data(), s.count);  // the snapshot came from the same description)
        }
    });
    // Arrays this world grew after the snapshot was taken hold what they would have held then:
    // no charge, an endless life, no emitter.
    if (!h.charge && s.has_charge())
        std::fill_n(s.charge.begin(), s.count, T(0));
    if (!h.age && s.has_age()) {
        std::fill_n(s.age.begin(), s.count, T(0));
        std::fill_n(s.lifetime.begin(), s.count, std::numeric_limits<T>::infinity());
        std::fill_n(s.born.begin(), s.count, time());
    }
    if (!h.emitter && s.has_emitter())
        std::fill_n(s.emitter.begin(), s.count, 0u);
    if (!h.radius && s.has_radius())
        std::fill_n(s.radius.begin(), s.count, T(common_radius()));
    im.id_map.clear();
    for (std::size_t i = 0; i < s.count; ++i)
        im.id_map.set(s.id[i], std::uint32_t(i));
    for (const ParticleId id : im.pending_kills)
        im.id_map.mark(id.value);
    im.next_id = h.next_id;
    im.accel_valid = h.accel_valid;
    im.contacts.memory() = std::move(contacts);
    compile_springs();
    return true;
}

template std::vector<std::uint8_t> World<float>::save_state() const;
template std::vector<std::uint8_t> World<double>::save_state() const;
template bool World<float>::load_state(std::span<const std::uint8_t>);
template bool World<double>::load_state(std::span<const std::uint8_t>);

}  // namespace gust
