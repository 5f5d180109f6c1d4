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
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace gust {

template <typename T>
struct ParticleStore {
    // Hot: 40 bytes a particle in float, 80 in double.
    std::vector<T> x, y, z;     // position, m
    std::vector<T> vx, vy, vz;  // velocity, m/s
    std::vector<T> fx, fy, fz;  // force accumulator, N (the fused kernels keep f/m here)
    std::vector<T> inv_mass;    // 1/kg; 0 for a pinned particle

    // Cold.
    std::vector<T> mass;                 // kg (infinite for a pinned particle)
    std::vector<std::uint32_t> id;       // stable: explicit particles 0..n-1, then emitted ones
    std::vector<T> charge;               // C, only with charged particles
    std::vector<T> age;                  // s since spawn, only with finite lifetimes
    std::vector<T> lifetime;             // s, only with finite lifetimes
    std::vector<double> born;            // s, the time it was spawned at, with finite lifetimes
    std::vector<std::uint32_t> emitter;  // emitter index + 1, 0 for explicit; only with emitters
    std::vector<T> radius;               // m, with [collisions] and radii of their own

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

    std::span<const T> live(const std::vector<T>& a) const { return {a.data(), count}; }
    std::span<const std::uint32_t> live(const std::vector<std::uint32_t>& a) const {
        return {a.data(), count};
    }
};

}  // namespace gust
