// Structure-of-arrays particle storage.
//
// Hot arrays (read and written by every step) are kept apart from cold ones (read by a few
// forces, the emitters and the renderer). Every array is sized to capacity() when the world is
// built, so spawning never allocates; only [0, size()) holds live particles. A particle that
// dies is swap-removed: the last live particle moves into its slot, so the arrays stay dense
// and storage order changes, but ids do not.
//
// Optional arrays are empty unless something needs them: `charge` only with charged particles
// (so that a magnetic field added at run time finds their charges), `age`/`lifetime`/`born`
// only with finite lifetimes, `emitter` only with emitters, `radius` only with [collisions]
// and particles of radii of their own.
//
// Every array starts on a 64-byte boundary (AlignedVector, gust/aligned_vector.h), so that the
// kernels' 64-byte vectors never straddle two cache lines.
#pragma once

#include <cstdint>
#include <span>

#include "gust/aligned_vector.h"

namespace gust {

template <typename T>
struct ParticleStore {
    // Hot: 40 bytes a particle in float, 80 in double.
    AlignedVector<T> x, y, z;     // position, m
    AlignedVector<T> vx, vy, vz;  // velocity, m/s
    AlignedVector<T> fx, fy, fz;  // force accumulator, N (the fused kernels keep f/m here)
    AlignedVector<T> inv_mass;    // 1/kg; 0 for a pinned particle

    // Cold.
    AlignedVector<T> mass;                 // kg (infinite for a pinned particle)
    AlignedVector<std::uint32_t> id;       // stable: explicit particles 0..n-1, then emitted ones
    AlignedVector<T> charge;               // C, only with charged particles
    AlignedVector<T> age;                  // s since spawn, only with finite lifetimes
    AlignedVector<T> lifetime;             // s, only with finite lifetimes
    AlignedVector<double> born;            // s, the time it was spawned at, with finite lifetimes
    AlignedVector<std::uint32_t> emitter;  // emitter index + 1, 0 for explicit; only with emitters
    AlignedVector<T> radius;               // m, with [collisions] and radii of their own

    std::size_t count = 0;

    std::size_t size() const { return count; }
    std::size_t capacity() const { return x.size(); }
    bool has_charge() const { return !charge.empty(); }
    bool has_age() const { return !age.empty(); }
    bool has_emitter() const { return !emitter.empty(); }
    bool has_radius() const { return !radius.empty(); }

    /// fn(array) for every per-particle array, hot then cold, optional ones included (empty
    /// when absent): the one list of them, for what treats them all alike (a removal moves an
    /// element of each, a snapshot writes each in this order).
    template <typename Fn>
    void for_each_array(Fn&& fn) {
        fn(x), fn(y), fn(z), fn(vx), fn(vy), fn(vz), fn(fx), fn(fy), fn(fz), fn(inv_mass);
        fn(mass), fn(id), fn(charge), fn(age), fn(lifetime), fn(born), fn(emitter), fn(radius);
    }

    std::span<const T> live(const AlignedVector<T>& a) const { return {a.data(), count}; }
    std::span<const std::uint32_t> live(const AlignedVector<std::uint32_t>& a) const {
        return {a.data(), count};
    }
};

}  // namespace gust
