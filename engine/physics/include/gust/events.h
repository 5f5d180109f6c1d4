// What game code names things by, and what a step tells it: ids that survive swap-removal,
// the colliders an impact can name, and the events a step records.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "gust/vec3.h"

namespace gust {

/// A particle, for as long as it lives: explicit particles are 0..n-1 in WorldDesc order, then
/// every spawn (emitted or World::spawn) takes the next id. Ids are never reused in a world, and
/// survive the swap-removal that moves particles between slots (World::find gives the slot).
struct ParticleId {
    static constexpr std::uint32_t kNone = 0xffffffffu;
    std::uint32_t value = kNone;
    bool valid() const { return value != kNone; }
    friend bool operator==(const ParticleId&, const ParticleId&) = default;
};

/// The description's emitters, forces and planes are ids 0..n-1 in their vectors' order; each
/// add_* returns the next id. Ids are never reused within a world.
struct EmitterId {
    std::uint32_t value = 0;
    friend bool operator==(const EmitterId&, const EmitterId&) = default;
};
struct ForceId {
    std::uint32_t value = 0;
    friend bool operator==(const ForceId&, const ForceId&) = default;
};
struct PlaneId {
    std::uint32_t value = 0;
    friend bool operator==(const PlaneId&, const PlaneId&) = default;
};

/// What a particle hit. Prints (to_string) as "plane:0", "sphere:2", "particle:17"; None as "".
struct ColliderRef {
    enum class Kind : std::uint8_t { None, Plane, Sphere, Box, Capsule, Heightfield, Particle };
    Kind kind = Kind::None;
    std::uint32_t index = 0;  // the plane's id, the collider's index, or the particle's id
    friend bool operator==(const ColliderRef&, const ColliderRef&) = default;
};
std::string to_string(const ColliderRef& collider);

enum class EventKind : std::uint8_t {
    Birth,   // an emitter spawned the particle (World::spawn records none)
    Death,   // the particle reached the end of its lifetime, or was killed
    Impact,  // the particle hit a collider (resting or sliding contact is not an impact)
};

/// The name in `gust simulate --events`: "birth", "death", "impact".
const char* event_kind_name(EventKind kind);

/// Which events a step records (WorldSettings::events). All off by default, and then
/// recording costs nothing.
struct EventSelection {
    bool birth = false;
    bool death = false;
    bool impact = false;
    bool any() const { return birth || death || impact; }
};

/// One thing that happened in a step. World::events() lists the last step's, in an order that
/// does not depend on the thread count: the deaths of killed particles, the integrated
/// particles' impacts by storage slot and then time, the births in spawn order each followed by
/// its own impacts, then the deaths of age (docs/physics.md, "Events").
struct Event {
    EventKind kind = EventKind::Birth;
    ParticleId particle;
    std::uint64_t step = 0;  // the step that produced it, counted from 1
    double time = 0.0;       // s: spawn time, death time, or time of impact inside the step
    Vec3d position;          // m: spawn point, last position, or contact point
    Vec3d velocity;          // m/s: initial, last, or just before the impact
    Vec3d normal;            // unit: the collider's normal at the contact (impacts)
    ColliderRef collider;    // impacts: what was hit
    Vec3d velocity_after;    // m/s, impacts: just after the bounce (what sub-emitters inherit)
    std::optional<EmitterId> source;  // the emitter that spawned the particle, if one did
};

}  // namespace gust
