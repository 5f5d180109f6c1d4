// What an emitter spawns: a pure function of (seed, emitter index, spawn index).
#pragma once

#include <cstdint>
#include <span>

#include "gust/vec3.h"
#include "gust/world_desc.h"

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

/// The same with the emitter at `position` facing `direction` (a unit vector) instead of where
/// its description puts it: a moving emitter, or a sub-emitter at its parent's event.
Emission sample_emission(const EmitterDesc& desc, const Vec3d& position, const Vec3d& direction,
                         std::uint64_t seed, std::uint64_t emitter, std::uint64_t spawn_index);

/// The position on a keyframed path at time t (s): linear between keys, clamped outside them.
/// `path` is non-empty, in increasing time.
Vec3d path_position(std::span<const PathKey> path, double t);

/// How many particles a continuous emitter that was never switched off has released by
/// simulated time t (s): floor(rate * elapsed), elapsed = clamp(t - start, 0, stop - start),
/// plus every burst with time < t, so the fraction of a particle carries from step to step and
/// the count never drifts. World counts the same through rate_emitted on the emitter's rate
/// clock, which stops while the emitter is off.
std::uint64_t emitted_by(const EmitterDesc& desc, double t);

/// The rate part of emitted_by for an emitter whose rate clock reads `clock` seconds (the time
/// it has been on inside its [start, stop] window): floor(rate * clock), with the relative 1e-12
/// that absorbs the rounding of k * dt.
std::uint64_t rate_emitted(const EmitterDesc& desc, double clock);

/// The clock reading at which the rate releases particle j (counted from 0): the smallest
/// clock with rate_emitted(desc, clock) > j, up to rounding. desc.rate > 0.
double rate_release_clock(const EmitterDesc& desc, std::uint64_t j);

}  // namespace gust
