// What an emitter spawns: a pure function of (seed, emitter index, spawn index).
#pragma once

#include <cstdint>

#include "engine/core/vec3.h"
#include "engine/physics/world_desc.h"

namespace gust {

struct Emission {
    Vec3d position;   // m
    Vec3d velocity;   // m/s
    double lifetime;  // s
    double mass;      // kg
    double charge;    // C
};

/// The spawn_index-th particle of emitter `emitter` (its index in WorldDesc::emitters) under
/// `seed`. Draw k of a particle is counter_hash(seed, emitter, spawn_index, k), so the result
/// does not depend on when, in which step, or after how many other particles it is spawned.
/// `desc.direction` must be a unit vector.
Emission sample_emission(const EmitterDesc& desc, std::uint64_t seed, std::uint64_t emitter,
                         std::uint64_t spawn_index);

/// How many particles a continuous emitter has released by simulated time t (s):
/// floor(rate * elapsed), elapsed = clamp(t - start, 0, stop - start), plus every burst with
/// time < t. A step from t0 to t1 spawns emitted_by(t1) - emitted_by(t0), so the fraction of a
/// particle carries from step to step and the count never drifts.
std::uint64_t emitted_by(const EmitterDesc& desc, double t);

}  // namespace gust
