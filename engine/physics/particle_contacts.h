// Particles that collide with each other ([collisions]): the contact stage, run after the
// integrator and the walls have taken a step. Internal to gust::physics.
//
// Every particle is a ball: of the [collisions] radius, or of its own (ParticleStore::radius).
// Two meet at the sum of their radii. The stage, on the step's end state:
//  1. Neighbours. A uniform grid of cells as wide as the largest pair's reach (twice the
//     largest radius and the margin of step 3), its cells hashed into buckets and the
//     particles counting-sorted by bucket (stable: by slot within a bucket), each with a copy
//     of its cell, position and radius. Each particle looks in its own cell (for later slots)
//     and the 13 cells after it in (x, y, z) order, the dense grid's memory order (half the
//     stencil of 27, so each pair is found once; the first pair is with the next cell), the
//     finders taken in the sorted order, and the pair list is in that order whatever the
//     threads; a particle's search stops at 64 pairs or 4096 candidates.
//  2. Impacts. A pair that overlaps at the step's end and came into contact inside the step
//     (the relative motion, swept back from the end, reaches the contact distance less than
//     a step ago) and approaches faster than resting gets an impulse along the line of centres
//     at that contact (restitution, Coulomb friction), and both particles move on from there
//     with their new velocities: exact for particles under the same uniform force, whose
//     relative motion is straight.
//  3. Resting contact, velocities: sequential impulses (Catto), a fixed number of Gauss-
//     Seidel sweeps over the pairs that overlap or are about to (within a margin of 5% of
//     the contact distance, where the approach may close the gap in a step: speculative
//     contact, so a ball resting on a falling one is caught the step it touches), each
//     impulse kept pushing (>= 0) and its friction within the Coulomb disc, each sweep also
//     stopping what moves into a wall, with impulses accumulated over the sweeps as for
//     pairs (the friction's bound is the wall's whole normal impulse, not one sweep's).
//     Warm-started: a pair starts from the impulse it needed a step ago (found by the
//     particles' ids), so a pile's weight is carried from the first sweep and the sweeps only
//     correct the change.
//  4. Resting contact, positions: the overlaps left are removed by moving both particles
//     apart along the line of centres in inverse proportion to their masses, and out of the
//     walls, the same number of sweeps, without touching velocities (split impulses: the
//     correction adds no energy), at most 3 m/s a pair.
//
// Gauss-Seidel over threads, with the same bits for any thread count: the pairs are sorted by
// slab (a slice of grid cells along x, at least one cell wide); a pair is in the slab of its
// particle nearer -x, so it moves particles of that slab and the next only. The even slabs
// are solved in parallel, then the odd ones, each in pair-list order.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "engine/core/thread_pool.h"
#include "engine/physics/collision.h"
#include "gust/particle_store.h"

namespace gust::detail {

template <typename T>
struct ContactSettings {
    T radius = T(0.05);    // m, every particle's but those of their own
    T restitution = T(0);  // of an impact
    T friction = T(0);     // Coulomb coefficient between particles
    T rest_speed = T(0);   // m/s: an approach slower than this is resting contact, no bounce
    int iterations = 8;    // Gauss-Seidel sweeps of the resting contacts
    T largest = radius;    // m, the largest radius a particle may have (own ones included)
    bool sized = false;    // whether particles may have radii of their own
    T drift = T(0);        // the scheme's constant_force_drift: how the support moves a particle
};

/// What the contact sweeps read and write of each particle, copied into the grid's cell order.
template <typename T>
struct ContactState {
    AlignedVector<T> x, y, z, vx, vy, vz, inv_mass;
    /// The velocities before the warm start: what the warm start (and the walls' share of it)
    /// changes is the contacts' sustained force over the step, which moves the particle too.
    AlignedVector<T> support_x, support_y, support_z;
    std::vector<std::uint32_t> id;   // the particle's
    std::vector<std::uint32_t> row;  // its row in the last step's Memory, or Memory::kNoRow
};

template <typename T>
class ParticleContacts {
public:
    /// Sizes the scratch for `capacity` particles split into at most `parts` ranges, so that
    /// resolve() allocates only when the pair count grows past what it has seen.
    void configure(const ContactSettings<T>& settings, std::size_t capacity, unsigned parts);

    /// Resolves the contacts among the live particles of s at the end of a step of h seconds;
    /// walls (already met at the radius, walls.of(slot) for radii of their own) are where the
    /// particles are kept out of.
    void resolve(ParticleStore<T>& s, const Walls<T>& walls, T h, ThreadPool* pool);

    /// The pairs within reach that the last resolve() found.
    std::size_t pairs() const { return links_.size(); }

    /// What a step leaves for the next one's warm starts: the step's pairs as rows, a row a
    /// particle in the step's cell order (row r is other[start[r], start[r + 1]): the pairs
    /// whose lower slot is that particle's), with the id of each row's particle (`owner`), the
    /// other particle's id, the impulses (friction: 3 per pair), and the row of the particle
    /// each slot held (`row`). In cell order, the next step reads the rows in the order it
    /// meets the pairs. Part of the world's state: a snapshot carries it, so that a replay has
    /// the same bits.
    struct Memory {
        static constexpr std::uint32_t kNoRow = 0xffffffffu;
        std::vector<std::uint32_t> owner, start, other, row;
        std::vector<T> lambda, friction;
        /// Whether the rows index what they hold (a snapshot's may be anything), for a world
        /// of `capacity` slots. There may be more rows than live particles: a step's deaths
        /// come after its contacts, and a row whose owner id no longer matches is never read.
        /// The impulses may be anything a step can make, non-finite ones included (a mass so
        /// small that its inverse overflows): like positions, they are state, not input.
        bool consistent(std::size_t capacity) const;
        void clear() {
            owner.clear(), start.clear(), other.clear(), row.clear(), lambda.clear();
            friction.clear();
        }
    };
    Memory& memory() { return memory_; }
    const Memory& memory() const { return memory_; }

private:
    // A pair, in two parts by who reads them, so that each sweep streams only what it needs:
    // every sweep the link, the velocity sweeps the contact too.
    struct Link {
        std::uint32_t a = 0, b = 0;        // places in the cell order (the sweeps' copy)
        T share_i = T(0), share_j = T(0);  // of a change of relative motion: w_i / (w_i + w_j)
        T reach = T(0);                    // m, the contact distance: the sum of the radii
    };
    struct Contact {
        Vec3<T> normal;         // unit, from a to b
        T gap = T(0);           // m, how far apart the balls are (< 0: overlapping)
        T lambda = T(0);        // m/s, the normal impulse (as a change of relative velocity)
        Vec3<T> friction;       // m/s, the tangential one
        bool touching = false;  // within the speculative margin, and not both pinned
    };
    /// A pair apart (or just touching) and approaching faster than resting at the step's end,
    /// for the restitution pass: the speed they part at if the sweeps stop them.
    struct Bounce {
        std::uint32_t q = 0;  // the pair's place in links_
        T speed = T(0);       // m/s, restitution times the approach, > 0
    };

    void build_grid(const ParticleStore<T>& s, ThreadPool* pool);
    void find_pairs(ThreadPool* pool);
    template <typename Fn>
    void for_each_slab(ThreadPool* pool, Fn&& fn);  // fn(slab): the even ones, then the odd
    template <typename Fn>
    void for_each_pair_by_slab(ThreadPool* pool, Fn&& fn);
    template <typename Fn>
    void for_each_range(ThreadPool* pool, Fn&& fn) const;
    /// The offsets of a stable counting sort in (bin, part) order from counts (parts x bins,
    /// each part's bins together), in place; start[bin] is where the bin begins, start[bins]
    /// the total. In parallel over runs of bins, with the same result for any number of parts.
    void sort_offsets(ThreadPool* pool, std::uint32_t* counts, std::size_t bins,
                      std::uint32_t* start);
    static void apply(ContactState<T>& s, const Link& c, const Vec3<T>& change) {
        s.vx[c.a] -= c.share_i * change.x, s.vy[c.a] -= c.share_i * change.y;
        s.vz[c.a] -= c.share_i * change.z;
        s.vx[c.b] += c.share_j * change.x, s.vy[c.b] += c.share_j * change.y;
        s.vz[c.b] += c.share_j * change.z;
    }
    /// A particle within the speculative margin of a wall, for the velocity sweeps: the wall
    /// as it is seen from where the particle is (positions do not change in those sweeps),
    /// and the impulses the sweeps have given so far, accumulated as for pairs.
    struct WallContact {
        std::uint32_t i = 0;  // its place in the cell order
        Vec3<T> normal;       // the wall's outward normal
        T bias = T(0);        // m/s: approach(v) + the gap closed in a step = dot(v, normal) + bias
        T friction = T(0);    // the wall's Coulomb coefficient
        T lambda = T(0);      // m/s, the normal impulse, >= 0
        Vec3<T> tangent;      // m/s, the friction impulse, within friction * lambda
    };
    static void stop_at_wall(ContactState<T>& s, WallContact& c);
    void warm_start(const Link& link, Contact& c) const;
    void remember(ThreadPool* pool);

    ContactSettings<T> set_;
    T inv_cell_ = T(0);
    unsigned max_parts_ = 1;
    unsigned parts_ = 1;  // of this resolve()
    std::size_t n_ = 0;
    std::uint64_t mask_ = 0;  // buckets - 1

    std::vector<std::uint64_t> key_;     // per slot: its cell
    std::vector<std::uint32_t> bucket_;  // per slot: its cell's bucket
    std::vector<std::uint32_t> order_;   // slots, by bucket
    struct Candidate {
        std::uint64_t key;  // its cell
        T x, y, z;          // its position
        T radius;  // its own, with radii of their own (else unset); the sweeps read it here
    };
    std::vector<Candidate> sorted_;          // per place in order_: the slot's cell and position
    ContactState<T> local_;                  // the particles in order_'s order, for the sweeps
    std::vector<std::uint32_t> row_counts_;  // parts x places: the part's pairs in each row
    std::vector<std::uint32_t> start_;   // buckets + 1: where each bucket's slots begin in order_
    std::vector<std::uint32_t> counts_;  // parts x buckets
    std::vector<std::uint32_t> part_sums_;  // per part: the count of its run of bins
    struct Bounds {
        std::array<std::int64_t, 3> low, high;
    };
    std::vector<Bounds> bounds_;  // per part: the box of cells its particles are in
    std::array<std::int64_t, 3> low_cell_{}, extent_{};  // the box of every particle's cell
    bool dense_ = false;  // the buckets are the box's cells, x slowest (else: hashed cells)
    static constexpr std::uint32_t kNoBucket = 0xffffffffu;
    std::uint32_t bucket_at(std::int64_t ix, std::int64_t iy, std::int64_t iz) const;
    std::int64_t x_low_ = 0, slab_cells_ = 1;
    std::uint32_t slabs_ = 1;
    struct Found {  // a pair as the search finds it: its places (a: the lower slot's) and slab
        std::uint32_t a, b, slab;
    };
    std::vector<std::vector<Found>> part_pairs_;          // per part: the pairs its particles found
    std::vector<std::vector<std::uint32_t>> part_walls_;  // per part: its places near a wall
    std::vector<std::vector<WallContact>> part_wall_contacts_;  // per part: within the margin
    std::vector<Link> links_;                                   // the pairs by slab, then as found
    std::vector<Contact> contacts_;                             // of each pair
    std::vector<std::uint32_t> slab_start_;                     // slabs + 1
    std::vector<std::vector<Bounce>> slab_bounces_;  // per slab: its pairs that may bounce
    std::vector<std::uint32_t> slab_counts_;         // parts x slabs: where each part's pairs go
    Memory memory_;                                  // the last step's impulses
};

extern template class ParticleContacts<float>;
extern template class ParticleContacts<double>;

}  // namespace gust::detail
