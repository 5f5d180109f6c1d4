// The contact stage of colliding particles: see particle_contacts.h.
#include "engine/physics/particle_contacts.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <type_traits>
#include <utility>

namespace gust::detail {
namespace {

/// A coordinate's cell index, clamped far beyond any scene (and NaN put at the low end), so
/// that a lost particle costs no more than any other.
template <typename T>
std::int64_t cell_of(T coordinate, T inv_cell) {
    constexpr double kFar = 4.0e18;
    const double q = std::floor(double(coordinate) * double(inv_cell));
    if (!(q > -kFar))
        return std::int64_t(-kFar);
    return std::int64_t(std::min(q, kFar));
}

/// A cell as one 64-bit key, 21 bits a coordinate. Cells 2^21 apart share a key: their
/// particles are tested as neighbours and found too far apart.
std::uint64_t key_of(std::int64_t ix, std::int64_t iy, std::int64_t iz) {
    constexpr std::uint64_t kBits = 0x1fffff;
    return (std::uint64_t(ix) & kBits) | ((std::uint64_t(iy) & kBits) << 21) |
           ((std::uint64_t(iz) & kBits) << 42);
}

/// A cell's bucket: the key mixed (splitmix64's finaliser), then masked.
std::uint32_t bucket_of(std::uint64_t key, std::uint64_t mask) {
    key ^= key >> 30;
    key *= 0xbf58476d1ce4e5b9ull;
    key ^= key >> 27;
    key *= 0x94d049bb133111ebull;
    key ^= key >> 31;
    return std::uint32_t(key & mask);
}

// A particle's position and velocity, in the world's store or the stage's copy of it.
template <typename S>
auto position(const S& s, std::size_t i) {
    using T = std::remove_cvref_t<decltype(s.x[i])>;
    return Vec3<T>{s.x[i], s.y[i], s.z[i]};
}
template <typename S>
auto velocity(const S& s, std::size_t i) {
    using T = std::remove_cvref_t<decltype(s.vx[i])>;
    return Vec3<T>{s.vx[i], s.vy[i], s.vz[i]};
}
template <typename S, typename T>
void set_position(S& s, std::size_t i, const Vec3<T>& x) {
    s.x[i] = x.x, s.y[i] = x.y, s.z[i] = x.z;
}
template <typename S, typename T>
void set_velocity(S& s, std::size_t i, const Vec3<T>& v) {
    s.vx[i] = v.x, s.vy[i] = v.y, s.vz[i] = v.z;
}

/// The unit vector along d, divided (so that an axis is exactly an axis); along +y for
/// coincident centres, so that they part.
template <typename T>
Vec3<T> direction(const Vec3<T>& d, T length) {
    if (!(length > T(0)))
        return {T(0), T(1), T(0)};
    return {d.x / length, d.y / length, d.z / length};
}

/// A friction impulse f brought back onto the Coulomb disc of radius `bound` if it is outside it.
template <typename T>
Vec3<T> within_disc(const Vec3<T>& f, T bound) {
    const T size = length(f);
    return size > bound ? (bound / size) * f : f;
}

// The speculative margin, as a fraction of the contact distance: pairs this close are
// found, and may approach at most as fast as closes their gap in a step.
constexpr double kMargin = 0.05;
// Bounds on one particle's share of the pair search, so that no radius and no position makes
// it unbounded (a radius as large as the scene puts every particle in one cell): at most this
// many pairs of its own (a ball touches 12 others without overlapping; a crush deeper than
// this loses the extra contacts), and this many candidates looked at.
constexpr std::size_t kMaxPairsPerParticle = 64;
constexpr std::size_t kMaxCandidates = 4096;
// Parts of a split: below this many particles a part, the pool costs more than it saves.
constexpr std::size_t kParticlesPerPart = 8192;
// The fastest the resting contacts part two particles, m/s (Box2D's contact push velocity is
// 3 m/s): an overlap deeper than a step's worth, such as two particles born inside each
// other, is taken apart over several steps instead of flinging them apart.
constexpr double kMaxPushSpeed = 3.0;
// Slabs of the Gauss-Seidel split: enough for two threads to share the even (or odd) ones
// evenly, few enough that a slab's work pays for its share of a pool job.
constexpr std::int64_t kMaxSlabs = 64;
// A grid of at most this many cells a particle (of the power of two above the count) is
// stored whole, a bucket a cell: a pile is about one particle a cell.
constexpr std::size_t kDenseCellsPerParticle = 2;

}  // namespace

template <typename T>
void ParticleContacts<T>::configure(const ContactSettings<T>& settings, std::size_t capacity,
                                    unsigned parts) {
    set_ = settings;
    // A cell is as wide as the reach of the largest pair: the contact distance and the margin.
    inv_cell_ = T(1) / (T(2) * settings.largest * T(1.0 + kMargin));
    max_parts_ = std::max(1u, parts);
    const std::size_t buckets = std::bit_ceil(std::max<std::size_t>(capacity, 1));
    key_.resize(capacity);
    bucket_.resize(capacity);
    order_.resize(capacity);
    sorted_.resize(capacity);
    for (AlignedVector<T>* a :
         {&local_.x, &local_.y, &local_.z, &local_.vx, &local_.vy, &local_.vz, &local_.inv_mass,
          &local_.support_x, &local_.support_y, &local_.support_z})
        a->resize(capacity);
    local_.id.resize(capacity);
    local_.row.resize(capacity);
    row_counts_.reserve(capacity * max_parts_);
    part_sums_.resize(max_parts_);
    start_.reserve(kDenseCellsPerParticle * buckets + 1);
    counts_.reserve(kDenseCellsPerParticle * buckets * max_parts_);
    bounds_.resize(max_parts_);
    part_pairs_.resize(max_parts_);
    part_walls_.resize(max_parts_);
    part_wall_contacts_.resize(max_parts_);
    slab_start_.reserve(kMaxSlabs + 1);
    slab_bounces_.resize(kMaxSlabs);
    slab_counts_.reserve(std::size_t(kMaxSlabs) * max_parts_);
    memory_.owner.reserve(capacity);
    memory_.row.reserve(capacity);
    memory_.start.reserve(capacity + 1);
}

template <typename T>
template <typename Fn>
void ParticleContacts<T>::for_each_range(ThreadPool* pool, Fn&& fn) const {
    const auto range = [&](unsigned p) { fn(p, n_ * p / parts_, n_ * (p + 1) / parts_); };
    if (parts_ > 1)
        pool->run(parts_, range);
    else
        range(0);
}

template <typename T>
void ParticleContacts<T>::sort_offsets(ThreadPool* pool, std::uint32_t* counts, std::size_t bins,
                                       std::uint32_t* start) {
    const unsigned parts = parts_;
    const auto each_run = [&](auto&& fn) {
        const auto run = [&](unsigned p) { fn(p, bins * p / parts, bins * (p + 1) / parts); };
        if (parts > 1)
            pool->run(parts, run);
        else
            run(0);
    };
    // Where each run of bins begins: the counts of the runs before it.
    part_sums_[0] = 0;
    if (parts > 1) {
        each_run([&](unsigned p, std::size_t begin, std::size_t end) {
            std::uint32_t sum = 0;
            for (std::size_t b = begin; b < end; ++b)
                for (unsigned q = 0; q < parts; ++q)
                    sum += counts[q * bins + b];
            part_sums_[p] = sum;
        });
        std::uint32_t running = 0;
        for (unsigned p = 0; p < parts; ++p)
            running += std::exchange(part_sums_[p], running);
    }
    each_run([&](unsigned p, std::size_t begin, std::size_t end) {
        std::uint32_t at = part_sums_[p];
        for (std::size_t b = begin; b < end; ++b) {
            start[b] = at;
            for (unsigned q = 0; q < parts; ++q)
                at += std::exchange(counts[q * bins + b], at);
        }
        if (end == bins)
            start[bins] = at;
    });
}

template <typename T>
std::uint32_t ParticleContacts<T>::bucket_at(std::int64_t ix, std::int64_t iy,
                                             std::int64_t iz) const {
    if (!dense_)
        return bucket_of(key_of(ix, iy, iz), mask_);
    const std::int64_t x = ix - low_cell_[0], y = iy - low_cell_[1], z = iz - low_cell_[2];
    if (x < 0 || y < 0 || z < 0 || x >= extent_[0] || y >= extent_[1] || z >= extent_[2])
        return kNoBucket;
    return std::uint32_t((x * extent_[1] + y) * extent_[2] + z);
}

template <typename T>
void ParticleContacts<T>::build_grid(const ParticleStore<T>& s, ThreadPool* pool) {
    // The cells, and the box of cells they span.
    for_each_range(pool, [&](unsigned p, std::size_t begin, std::size_t end) {
        Bounds bounds;
        bounds.low.fill(std::numeric_limits<std::int64_t>::max());
        bounds.high.fill(std::numeric_limits<std::int64_t>::min());
        for (std::size_t i = begin; i < end; ++i) {
            const std::int64_t c[3] = {cell_of(s.x[i], inv_cell_), cell_of(s.y[i], inv_cell_),
                                       cell_of(s.z[i], inv_cell_)};
            key_[i] = key_of(c[0], c[1], c[2]);
            for (int a = 0; a < 3; ++a) {
                bounds.low[a] = std::min(bounds.low[a], c[a]);
                bounds.high[a] = std::max(bounds.high[a], c[a]);
            }
        }
        bounds_[p] = bounds;
    });
    double cells = 1.0;  // in the box; no overflow
    for (int a = 0; a < 3; ++a) {
        low_cell_[a] = std::numeric_limits<std::int64_t>::max();
        std::int64_t high = std::numeric_limits<std::int64_t>::min();
        for (unsigned p = 0; p < parts_; ++p) {
            low_cell_[a] = std::min(low_cell_[a], bounds_[p].low[a]);
            high = std::max(high, bounds_[p].high[a]);
        }
        const double span = double(high) - double(low_cell_[a]) + 1.0;
        cells *= span;
        extent_[a] = std::int64_t(std::min(span, 4.0e18));
    }
    // A box of few enough cells is the grid itself, a bucket a cell (neighbouring cells are
    // neighbours in memory; a bucket is a 32-bit index); a sparse one is hashed into as many
    // buckets as particles.
    const std::size_t hashed = std::bit_ceil(std::max<std::size_t>(n_, 1));
    dense_ = cells <= double(kDenseCellsPerParticle * hashed) && cells < 4294967295.0;
    const std::size_t buckets = dense_ ? std::size_t(cells) : hashed;
    mask_ = hashed - 1;
    counts_.assign(buckets * parts_, 0);
    start_.resize(buckets + 1);
    for_each_range(pool, [&](unsigned p, std::size_t begin, std::size_t end) {
        std::uint32_t* count = counts_.data() + p * buckets;
        for (std::size_t i = begin; i < end; ++i) {
            if (dense_) {
                bucket_[i] = bucket_at(cell_of(s.x[i], inv_cell_), cell_of(s.y[i], inv_cell_),
                                       cell_of(s.z[i], inv_cell_));
            } else {
                bucket_[i] = bucket_of(key_[i], mask_);
            }
            ++count[bucket_[i]];
        }
    });
    // Offsets in (bucket, part) order: a stable sort, by slot within a bucket.
    sort_offsets(pool, counts_.data(), buckets, start_.data());
    for_each_range(pool, [&](unsigned p, std::size_t begin, std::size_t end) {
        std::uint32_t* next = counts_.data() + p * buckets;
        for (std::size_t i = begin; i < end; ++i) {
            const std::uint32_t at = next[bucket_[i]]++;
            order_[at] = std::uint32_t(i);
            sorted_[at] = {key_[i], s.x[i], s.y[i], s.z[i], set_.sized ? s.radius[i] : T(0)};
        }
    });

    // Slabs along x, of whole cells, at most kMaxSlabs of them.
    x_low_ = low_cell_[0];
    slab_cells_ = std::int64_t(std::max(1.0, std::ceil(double(extent_[0]) / double(kMaxSlabs))));
    slabs_ = std::uint32_t(
        std::min<double>(kMaxSlabs, std::ceil(double(extent_[0]) / double(slab_cells_))));
}

template <typename T>
void ParticleContacts<T>::find_pairs(ThreadPool* pool) {
    const T grow = T(1.0 + kMargin);
    const T reach = (set_.radius + set_.radius) * grow;  // of two balls of the [collisions] radius
    const T reach2 = reach * reach;
    // A pair is in its finder's slab: the other particle's cell is in the same x column of
    // cells or the next (the stencil below), and slabs are runs of whole columns in x order.
    const auto slab_of = [&](T x) {
        const std::int64_t cells = cell_of(x, inv_cell_) - x_low_;
        return std::uint32_t(std::min<std::int64_t>(slabs_ - 1, cells / slab_cells_));
    };
    slab_counts_.assign(std::size_t(parts_) * slabs_, 0);
    // The dense grid's buckets are the cells, so a bucket holds no other cell (no key to
    // compare) and a neighbour's bucket is the finder's plus an offset.
    // (Only the dense grid's box is small enough for its product: a sparse one spans up to
    // 4e18 cells an axis.)
    const std::int64_t column = dense_ ? extent_[1] * extent_[2] : 0;
    const auto search = [&]<bool kDense>(unsigned p, std::size_t begin, std::size_t end) {
        std::vector<Found>& out = part_pairs_[p];
        std::uint32_t* count = slab_counts_.data() + std::size_t(p) * slabs_;
        out.clear();
        // The finders in cell order: their pairs are, and the sweeps go through the particles'
        // copy in that order.
        for (std::size_t at = begin; at < end; ++at) {
            const Candidate& me = sorted_[at];
            const std::uint32_t i = order_[at];
            const Vec3<T> xi{me.x, me.y, me.z};
            const T ri = me.radius;
            const std::int64_t ix = cell_of(xi.x, inv_cell_);
            const std::int64_t iy = cell_of(xi.y, inv_cell_);
            const std::int64_t iz = cell_of(xi.z, inv_cell_);
            const std::uint32_t slab = slab_of(xi.x);
            std::int64_t x = 0, y = 0, z = 0, base = 0;  // in the dense grid's box; its bucket
            if constexpr (kDense) {
                x = ix - low_cell_[0], y = iy - low_cell_[1], z = iz - low_cell_[2];
                base = (x * extent_[1] + y) * extent_[2] + z;
            }
            std::size_t found = 0, looked = 0;
            // Its own cell (the others of higher slot) and the 13 cells after it in (x, y, z)
            // order, the dense grid's memory order: each pair is found once, by the particle in
            // the earlier cell, and the finder's first pair is with the cell next to it in
            // memory. Rejected: the 13 after it in (z, y, x) order (the first version), whose
            // last pair was with the next cell, so the next finder's first pair waited for it:
            // one chain of dependent pairs through every sweep, 1.5 times as long.
            for (std::int64_t dx = 0; dx <= 1; ++dx) {
                for (std::int64_t dy = dx == 0 ? 0 : -1; dy <= 1; ++dy) {
                    for (std::int64_t dz = dx == 0 && dy == 0 ? 0 : -1; dz <= 1; ++dz) {
                        const bool own = dz == 0 && dy == 0 && dx == 0;
                        std::uint32_t b;
                        std::uint64_t key = 0;
                        if constexpr (kDense) {
                            if (x + dx >= extent_[0] || y + dy < 0 || y + dy >= extent_[1] ||
                                z + dz < 0 || z + dz >= extent_[2])
                                continue;
                            b = std::uint32_t(base + dx * column + dy * extent_[2] + dz);
                        } else {
                            key = key_of(ix + dx, iy + dy, iz + dz);
                            b = bucket_of(key, mask_);
                        }
                        for (std::uint32_t k = start_[b]; k < start_[b + 1]; ++k) {
                            const Candidate& c = sorted_[k];
                            const std::uint32_t j = order_[k];
                            if ((!kDense && c.key != key) || (own && j <= i))
                                continue;
                            if (++looked > kMaxCandidates || found == kMaxPairsPerParticle)
                                break;
                            const Vec3<T> d = Vec3<T>{c.x, c.y, c.z} - xi;
                            const T within = set_.sized ? (ri + c.radius) * grow : reach;
                            if (dot(d, d) < (set_.sized ? within * within : reach2)) {
                                const std::uint32_t place = std::uint32_t(at);
                                if (i < j)
                                    out.push_back({place, k, slab});
                                else
                                    out.push_back({k, place, slab});
                                ++count[slab];
                                ++found;
                            }
                        }
                    }
                }
            }
        }
    };
    for_each_range(pool, [&](unsigned p, std::size_t begin, std::size_t end) {
        if (dense_)
            search.template operator()<true>(p, begin, end);
        else
            search.template operator()<false>(p, begin, end);
    });
    // By slab, stably: within a slab in the order found (the finders' sorted order). Each part
    // places its own pairs, from offsets in (slab, part) order.
    slab_start_.assign(slabs_ + 1, 0);
    std::uint32_t running = 0;
    for (std::uint32_t k = 0; k < slabs_; ++k) {
        slab_start_[k] = running;
        for (unsigned p = 0; p < parts_; ++p) {
            std::uint32_t& count = slab_counts_[std::size_t(p) * slabs_ + k];
            const std::uint32_t c = count;
            count = running;
            running += c;
        }
    }
    slab_start_[slabs_] = running;
    // Grown by half again when it must: a pile whose pairs grow one by one reallocates rarely.
    if (running > links_.capacity()) {
        const std::size_t room = running + running / 2;
        links_.reserve(room), contacts_.reserve(room);
    }
    links_.resize(running), contacts_.resize(running);
    for_each_range(pool, [&](unsigned p, std::size_t, std::size_t) {
        std::uint32_t* next = slab_counts_.data() + std::size_t(p) * slabs_;
        for (const Found& f : part_pairs_[p]) {
            const std::uint32_t q = next[f.slab]++;
            Link& link = links_[q];
            link.a = f.a, link.b = f.b;
            link.reach =
                set_.sized ? sorted_[f.a].radius + sorted_[f.b].radius : set_.radius + set_.radius;
        }
    });
}

template <typename T>
template <typename Fn>
void ParticleContacts<T>::for_each_slab(ThreadPool* pool, Fn&& fn) {
    for (std::uint32_t parity = 0; parity < 2; ++parity) {
        const auto slab = [&](unsigned k) { fn(std::uint32_t(2 * k + parity)); };
        const unsigned count = (slabs_ + 1 - parity) / 2;
        if (parts_ > 1 && count > 1)
            pool->run(count, slab);
        else
            for (unsigned k = 0; k < count; ++k)
                slab(k);
    }
}

template <typename T>
template <typename Fn>
void ParticleContacts<T>::for_each_pair_by_slab(ThreadPool* pool, Fn&& fn) {
    for_each_slab(pool, [&](std::uint32_t slab) {
        for (std::uint32_t q = slab_start_[slab]; q < slab_start_[slab + 1]; ++q)
            fn(q);
    });
}

template <typename T>
void ParticleContacts<T>::resolve(ParticleStore<T>& s, const Walls<T>& walls, T h,
                                  ThreadPool* pool) {
    n_ = s.count;
    links_.clear(), contacts_.clear();
    if (n_ < 2) {
        memory_.clear();
        return;
    }
    parts_ = pool ? unsigned(std::clamp<std::size_t>(n_ / kParticlesPerPart, 1, max_parts_)) : 1;
    build_grid(s, pool);
    find_pairs(pool);
    if (links_.empty()) {
        memory_.clear();
        return;
    }

    // The sweeps run on a copy in cell order (order_): a slab's particles are together in
    // memory, and two threads' slabs share no cache line but at their ends. The same
    // arithmetic on the same values in the same order: the bits do not depend on it.
    ContactState<T>& l = local_;
    for_each_range(pool, [&](unsigned, std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k) {
            const std::uint32_t i = order_[k];
            l.x[k] = s.x[i], l.y[k] = s.y[i], l.z[k] = s.z[i];
            l.vx[k] = s.vx[i], l.vy[k] = s.vy[i], l.vz[k] = s.vz[i];
            l.inv_mass[k] = s.inv_mass[i];
            l.id[k] = s.id[i];
            l.row[k] = i < memory_.row.size() ? memory_.row[i] : Memory::kNoRow;
        }
    });

    const AlignedVector<T>& w = l.inv_mass;
    // A particle's radius, and the walls it meets.
    const auto radius_of = [&](std::size_t k) {
        return set_.sized ? sorted_[k].radius : set_.radius;
    };
    const auto walls_of = [&](std::size_t k) -> const Walls<T>& {
        return set_.sized ? walls.at_radius(sorted_[k].radius) : walls;
    };

    // Impacts at their time inside the step.
    const auto impact = [&](std::uint32_t q, std::vector<Bounce>& bounces) {
        const Link& c = links_[q];
        const Vec3<T> d = position(l, c.b) - position(l, c.a);
        const T dist2 = dot(d, d);
        const Vec3<T> rel = velocity(l, c.b) - velocity(l, c.a);
        const T closing = dot(d, rel);
        const T weight = w[c.a] + w[c.b];
        const T reach2 = c.reach * c.reach;
        // Apart (or just touching) and approaching faster than resting: the bounce that the
        // speculative sweeps would stop, given back after them (Box2D's restitution pass). The
        // approach is the particles' own, before any impulse (the impacts are the first).
        if (!(dist2 < reach2)) {
            const T approach = -closing / std::sqrt(dist2);
            const T parting = set_.restitution * approach;
            if (approach >= set_.rest_speed && parting > T(0))
                bounces.push_back({q, parting});
            return;
        }
        if (!(closing < T(0)) || weight == T(0))
            return;
        // |d - rel s| = reach, the root s > 0 of |rel|^2 s^2 - 2 closing s + dist2 - reach2,
        // in the form without cancellation.
        const T gap = dist2 - reach2;
        const T root = std::sqrt(closing * closing - dot(rel, rel) * gap);
        const T ago = -gap / (root - closing);
        if (!(ago <= h))
            return;  // in contact since before the step: resting
        const Vec3<T> at = d - ago * rel;
        const Vec3<T> n = direction(at, length(at));
        const T normal = dot(rel, n);
        if (!(-normal >= set_.rest_speed))
            return;
        const T bounce = -(T(1) + set_.restitution) * normal;
        const Vec3<T> tangent = rel - normal * n;
        const T slip = length(tangent);
        const T stop = std::min(slip, set_.friction * bounce);
        const Vec3<T> change = bounce * n - (slip > T(0) ? (stop / slip) * tangent : Vec3<T>{});
        const T ci = w[c.a] / weight, cj = w[c.b] / weight;
        set_velocity(l, c.a, velocity(l, c.a) - ci * change);
        set_velocity(l, c.b, velocity(l, c.b) + cj * change);
        set_position(l, c.a, position(l, c.a) - (ci * ago) * change);
        set_position(l, c.b, position(l, c.b) + (cj * ago) * change);
    };
    for_each_slab(pool, [&](std::uint32_t slab) {
        std::vector<Bounce>& bounces = slab_bounces_[slab];
        bounces.clear();
        for (std::uint32_t q = slab_start_[slab]; q < slab_start_[slab + 1]; ++q)
            impact(q, bounces);
    });

    // The velocities before the warm start, to tell the support it gives (below).
    for_each_range(pool, [&](unsigned, std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k)
            l.support_x[k] = l.vx[k], l.support_y[k] = l.vy[k], l.support_z[k] = l.vz[k];
    });
    // Resting contacts, velocities: sequential impulses, warm-started from the impulses the
    // same pair needed a step ago. lambda is the change of the pair's relative velocity
    // along the normal (kept >= 0: contacts push), friction the change across it (kept within
    // the Coulomb disc of friction * lambda).
    const T inv_h = T(1) / h;
    for_each_pair_by_slab(pool, [&](std::uint32_t q) {
        Link& c = links_[q];
        Contact& k = contacts_[q];
        const Vec3<T> d = position(l, c.b) - position(l, c.a);
        const T dist = length(d);
        k.normal = direction(d, dist);
        k.gap = dist - c.reach;
        const T weight = w[c.a] + w[c.b];
        k.touching = k.gap < T(kMargin) * c.reach && weight > T(0);
        c.share_i = c.share_j = T(0);
        if (weight > T(0))
            c.share_i = w[c.a] / weight, c.share_j = w[c.b] / weight;
        if (!k.touching) {
            k.lambda = T(0), k.friction = {};
            return;
        }
        warm_start(c, k);
        const Vec3<T> change = k.lambda * k.normal + k.friction;
        apply(l, c, change);
    });
    // The walls take their share of the warm start before the sweeps: a ball on the floor
    // passes its neighbours' weight on to it, and the sweeps see a supported ball.
    // Only the particles near a wall visit the walls: within the margin and a diameter (what
    // the position sweeps may push a particle by, but in a crush; one pushed further is put
    // back by the next step's walls). Those within the margin of a wall keep it as a contact
    // for the velocity sweeps, which move no particle.
    if (walls.any()) {
        for_each_range(pool, [&](unsigned p, std::size_t begin, std::size_t end) {
            std::vector<std::uint32_t>& list = part_walls_[p];
            std::vector<WallContact>& contacts = part_wall_contacts_[p];
            list.clear();
            contacts.clear();
            for (std::size_t i = begin; i < end; ++i) {
                const T diameter = T(2) * radius_of(i);
                const T near = T(kMargin) * diameter;  // the speculative margin
                const T close = near + diameter;
                Vec3<T> x = position(l, i);
                bool near_one = false;
                for_each_wall_seen(
                    walls_of(i), h, x,
                    [&](T dist, const Vec3<T>& normal, const Vec3<T>&, const auto& approach,
                        T friction) {
                        near_one |= dist < close;
                        if (!(dist < near && w[i] > T(0)))
                            return;
                        // Apart and approaching faster than resting, the particle is left to the
                        // next step's wall stage, which bounces it at its time. (Its velocity
                        // before any impulse is the store's, read only for the few this close.)
                        const Vec3<T> v = velocity(s, order_[i]);
                        if (!(dist >= T(0) && -approach(v) >= set_.rest_speed)) {
                            const T bias = approach(Vec3<T>{}) + std::max(dist, T(0)) * inv_h;
                            contacts.push_back(
                                {std::uint32_t(i), normal, bias, friction, T(0), {}});
                        }
                    });
                if (near_one)
                    list.push_back(std::uint32_t(i));
            }
        });
    }
    const auto for_each_near_wall = [&](auto&& fn) {
        if (!walls.any())
            return;
        for_each_range(pool, [&](unsigned p, std::size_t, std::size_t) {
            for (const std::uint32_t i : part_walls_[p])
                fn(i);
        });
    };
    const auto stop_all_at_walls = [&] {
        if (!walls.any())
            return;
        for_each_range(pool, [&](unsigned p, std::size_t, std::size_t) {
            for (WallContact& c : part_wall_contacts_[p])
                stop_at_wall(l, c);
        });
    };
    stop_all_at_walls();
    // The support: what the warm start and the walls' share of it changed. In a resting pile
    // it is the step's weight carried, a sustained force; the scheme's drift already moved the
    // particle under gravity alone, so it moves the particle back as the scheme would have
    // under the force: by drift * h times the change (1/2 h for Verlet). Without this each step
    // sank a supported particle by the drift's a h^2, and the position sweeps pushed it back
    // along the contacts' normals, not up: the pile crept down and in, 2 cm/s at its top,
    // however many sweeps or however much friction. The sweeps' own corrections are impulses at
    // the step's end and move nothing. The move is made here, before the velocity sweeps: they
    // read the normals and gaps found above, not the positions.
    for_each_range(pool, [&](unsigned, std::size_t begin, std::size_t end) {
        const T drift = set_.drift * h;
        for (std::size_t k = begin; k < end; ++k) {
            l.x[k] += drift * (l.vx[k] - l.support_x[k]);
            l.y[k] += drift * (l.vy[k] - l.support_y[k]);
            l.z[k] += drift * (l.vz[k] - l.support_z[k]);
        }
    });
    for (int it = 0; it < set_.iterations; ++it) {
        for_each_pair_by_slab(pool, [&](std::uint32_t q) {
            Contact& k = contacts_[q];
            if (!k.touching)
                return;
            const Link& c = links_[q];
            const Vec3<T> rel = velocity(l, c.b) - velocity(l, c.a);
            const T normal = dot(rel, k.normal);
            // Apart by a gap, they may close it in the step; overlapping, they may not approach.
            const T allowed = std::max(k.gap, T(0)) * inv_h;
            const T lambda = std::max(k.lambda - (normal + allowed), T(0));
            Vec3<T> change = (lambda - k.lambda) * k.normal;
            k.lambda = lambda;
            // Friction: stop the slip, within the disc.
            const Vec3<T> slip = rel - normal * k.normal;
            const Vec3<T> friction = within_disc(k.friction - slip, set_.friction * lambda);
            change += friction - k.friction;
            k.friction = friction;
            apply(l, c, change);
        });
        stop_all_at_walls();
    }
    // Restitution: a pair that met approaching faster than resting, and that the sweeps
    // stopped (lambda > 0), parts at its bounce speed. Only the pairs with a bounce are
    // visited, in pair order.
    if (set_.restitution > T(0)) {
        for_each_slab(pool, [&](std::uint32_t slab) {
            for (const Bounce& bounce : slab_bounces_[slab]) {
                Contact& k = contacts_[bounce.q];
                if (!k.touching || !(k.lambda > T(0)))
                    continue;
                const Link& c = links_[bounce.q];
                const T normal = dot(velocity(l, c.b) - velocity(l, c.a), k.normal);
                const T lambda = std::max(k.lambda + (bounce.speed - normal), T(0));
                apply(l, c, (lambda - k.lambda) * k.normal);
                k.lambda = lambda;
            }
        });
    }

    // Resting contacts, positions: what overlaps is moved apart, and out of the walls, with
    // no change of velocity (the impulses above already stopped the approach).
    const T most = T(kMaxPushSpeed) * h / T(set_.iterations);  // a pair's move in one sweep
    for (int it = 0; it < set_.iterations; ++it) {
        for_each_pair_by_slab(pool, [&](std::uint32_t q) {
            const Link& c = links_[q];
            const Vec3<T> d = position(l, c.b) - position(l, c.a);
            const T dist2 = dot(d, d);
            if (!(dist2 < c.reach * c.reach) || (c.share_i == T(0) && c.share_j == T(0)))
                return;
            const T dist = std::sqrt(dist2);
            const Vec3<T> n = direction(d, dist);
            const T overlap = std::min(c.reach - dist, most);
            set_position(l, c.a, position(l, c.a) - (overlap * c.share_i) * n);
            set_position(l, c.b, position(l, c.b) + (overlap * c.share_j) * n);
        });
        for_each_near_wall([&](std::uint32_t i) {
            Vec3<T> x = position(l, i);
            if (put_outside(walls_of(i), h, x, [](const Vec3<T>&, const auto&) {}))
                set_position(l, i, x);
        });
    }
    for_each_range(pool, [&](unsigned, std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k) {
            const std::uint32_t i = order_[k];
            s.x[i] = l.x[k], s.y[i] = l.y[k], s.z[i] = l.z[k];
            s.vx[i] = l.vx[k], s.vy[i] = l.vy[k], s.vz[i] = l.vz[k];
        }
    });
    remember(pool);
}

template <typename T>
void ParticleContacts<T>::stop_at_wall(ContactState<T>& s, WallContact& c) {
    // As for pairs: a wall within the margin may be approached as fast as closes the gap, the
    // accumulated push kept >= 0; the friction takes off the slip (the wall's own tangential
    // motion aside) within the Coulomb disc of the accumulated push.
    Vec3<T> v = velocity(s, c.i);
    const T vn = dot(v, c.normal) + c.bias;
    const T lambda = std::max(c.lambda - vn, T(0));
    v += (lambda - c.lambda) * c.normal;
    c.lambda = lambda;
    const Vec3<T> slip = v - dot(v, c.normal) * c.normal;
    const Vec3<T> friction = within_disc(c.tangent - slip, c.friction * lambda);
    v += friction - c.tangent;
    c.tangent = friction;
    set_velocity(s, c.i, v);
}

template <typename T>
void ParticleContacts<T>::warm_start(const Link& link, Contact& c) const {
    const Memory& m = memory_;
    const ContactState<T>& l = local_;
    c.lambda = T(0);
    c.friction = {};
    const std::uint32_t row = l.row[link.a];
    if (row >= m.owner.size() || m.owner[row] != l.id[link.a])
        return;
    const std::uint32_t other = l.id[link.b];
    for (std::uint32_t k = m.start[row]; k < m.start[row + 1]; ++k) {
        if (m.other[k] == other) {
            c.lambda = m.lambda[k];
            // The friction impulse, turned into this step's tangent plane.
            const Vec3<T> f{m.friction[3 * k], m.friction[3 * k + 1], m.friction[3 * k + 2]};
            c.friction = f - dot(f, c.normal) * c.normal;
            return;
        }
    }
}

template <typename T>
void ParticleContacts<T>::remember(ThreadPool* pool) {
    Memory& m = memory_;
    const ContactState<T>& l = local_;
    const std::size_t total = links_.size();
    m.owner.resize(n_);
    m.row.resize(n_);
    m.start.resize(n_ + 1);
    m.other.resize(total);
    m.lambda.resize(total);
    m.friction.resize(3 * total);
    // A row a place, its particle's pairs in pair-list order (any order would do: a row is
    // searched). A pair is in the row of its lower slot, `a`. Each part counts and places a
    // run of the pairs, after those of the parts before it in each row (a counting sort, as
    // the grid's): the same rows for any number of parts.
    row_counts_.resize(std::size_t(parts_) * n_);
    const auto pairs_of = [&](unsigned p) {
        return std::pair{total * p / parts_, total * (p + 1) / parts_};
    };
    for_each_range(pool, [&](unsigned p, std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k) {
            m.owner[k] = l.id[k];
            m.row[order_[k]] = std::uint32_t(k);
        }
        std::uint32_t* count = row_counts_.data() + std::size_t(p) * n_;
        std::fill(count, count + n_, 0u);
        const auto [first, last] = pairs_of(p);
        for (std::size_t q = first; q < last; ++q)
            ++count[links_[q].a];
    });
    sort_offsets(pool, row_counts_.data(), n_, m.start.data());
    for_each_range(pool, [&](unsigned p, std::size_t, std::size_t) {
        std::uint32_t* next = row_counts_.data() + std::size_t(p) * n_;
        const auto [first, last] = pairs_of(p);
        for (std::size_t q = first; q < last; ++q) {
            const Link& link = links_[q];
            const Contact& c = contacts_[q];
            const std::uint32_t at = next[link.a]++;
            m.other[at] = l.id[link.b];
            m.lambda[at] = c.touching ? c.lambda : T(0);
            const Vec3<T> f = c.touching ? c.friction : Vec3<T>{};
            m.friction[3 * at] = f.x;
            m.friction[3 * at + 1] = f.y;
            m.friction[3 * at + 2] = f.z;
        }
    });
}

template <typename T>
bool ParticleContacts<T>::Memory::consistent(std::size_t capacity) const {
    if (owner.empty()) {
        return start.empty() && other.empty() && row.empty() && lambda.empty() && friction.empty();
    }
    if (owner.size() > capacity || start.size() != owner.size() + 1 || start.front() != 0 ||
        start.back() != other.size() || lambda.size() != other.size() ||
        friction.size() != 3 * other.size() || row.size() > capacity) {
        return false;
    }
    if (std::any_of(row.begin(), row.end(), [&](std::uint32_t r) { return r >= owner.size(); }))
        return false;
    for (std::size_t i = 0; i + 1 < start.size(); ++i) {
        if (start[i] > start[i + 1])
            return false;
    }
    return true;
}

template class ParticleContacts<float>;
template class ParticleContacts<double>;

}  // namespace gust::detail
