// Damped springs: each spring's ends, stiffness and rest length in one record, its damping
// beside. Internal to gust::physics.
//
// Force law (Witkin and Baraff, "Physically Based Modeling", course notes, Particle System
// Dynamics, section 4.2 "Damped springs"), with dx = x_a - x_b, dv = v_a - v_b, L = |dx|:
//   f_a = -[k_s (L - r) + k_d (dv . dx) / L] dx / L,   f_b = -f_a.
// A spring of zero length has no direction and exerts no force.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "engine/physics/ivdep.h"
#include "gust/vec3.h"

namespace gust::detail {

template <typename T>
class SpringSet {
public:
    /// What an undamped spring's force reads, in one record (16 bytes in float). The force
    /// loops stream one array and hold one pointer for it: with an array for each field,
    /// the scatter's pointers outnumbered the registers, and what GCC spilled made the cloth
    /// 25-70% slower under AVX-512 than under AVX2 (docs/benchmarks.md, "The springs in one
    /// record"). Read a record through a reference: copied, GCC loads its two parameters as
    /// one integer and splits it into vector registers (RK4 on springs 15% slower).
    struct Spring {
        std::uint32_t a, b;  // storage slots (explicit particles never move slot)
        T stiffness;         // N/m
        T rest;              // m
    };
    /// The sum split between threads (index_split, sum_split): the slots [0, slots) in runs,
    /// one a part; a part's inner springs (both ends in its run) in spring order, as ranges of
    /// consecutive springs [first, last); its border slots (a spring to another run's), each
    /// with all its springs in spring order (kEndB set where the slot is the spring's b end).
    struct Split {
        static constexpr std::uint32_t kEndB = 0x80000000u;
        struct Range {
            std::uint32_t first, last;
        };
        unsigned parts = 0;
        std::vector<std::uint32_t> slot_begin;            // parts + 1
        std::vector<std::uint32_t> inner_begin;           // parts + 1
        std::vector<Range> inner;                         // of springs
        std::vector<std::uint32_t> border_begin, border;  // parts + 1; slots
        std::vector<std::uint32_t> ends_begin, ends;      // border + 1; springs | kEndB

        /// Part p's run of the n slots of the store, [first, last): the last part's runs to n.
        std::pair<std::size_t, std::size_t> slots(unsigned p, std::size_t n) const {
            const std::size_t first = std::min<std::size_t>(slot_begin[p], n);
            const std::size_t last =
                p + 1 == parts ? n : std::min<std::size_t>(slot_begin[p + 1], n);
            return {first, last};
        }
    };

    /// Springs [first, last) whose ends, the lower slot first, are lo + stride k and
    /// hi + stride k for the k-th of them: with stride 1, hi - lo >= last - first; with
    /// stride 2, hi = lo + 1 (pairs of neighbouring slots). No slot is an end twice in a run,
    /// so its force loop loads and stores the ends as vectors (ForceTerm::run), with the bits
    /// of the scatter, spring by spring: a spring's force is the same with its ends swapped,
    /// and each slot gets one term of the run, in spring order among its other springs'.
    /// Its stiffnesses and rest lengths are copied into arrays (the loop reads no record:
    /// GCC vectorises loads from the 24-byte double record, but a third slower, measured).
    struct Run {
        std::uint32_t first, last;  // springs
        std::uint32_t lo, hi;       // the first spring's ends, lo < hi
        std::uint32_t stride;       // 1 or 2
        std::uint32_t param;        // its first spring's place in the parameter arrays
    };
    /// Runs shorter than this are left to the scatter's spring-by-spring loop.
    static constexpr std::size_t kMinRun = 4;

    /// Appends a spring of stiffness k_s, damping k_d and rest length r. Its b end is never
    /// its a end (World refuses such a spring): scatter holds the a end's sum in registers.
    void add(std::uint32_t a, std::uint32_t b, T stiffness, T damping, T rest) {
        springs_.push_back({a, b, stiffness, rest});
        damping_.push_back(damping);
        damped_ = damped_ || damping != T(0);
    }

    std::size_t size() const { return springs_.size(); }
    const Spring& operator[](std::size_t s) const { return springs_[s]; }
    const Spring* data() const { return springs_.data(); }
    /// The damping coefficients k_d, N s/m, one a spring.
    const T* damping() const { return damping_.data(); }
    /// Whether some spring has k_d != 0 (force<true> then; force<false> reads no velocity).
    bool damped() const { return damped_; }
    /// The split of index_split.
    const Split& split() const { return split_; }

    /// Spring s's force on its a end at positions p and velocities v into f, or false for a
    /// spring of zero length, which has no direction and exerts no force. Without Damped (for
    /// a set with no damped spring) the damping term is left out and v is not read: k_d = 0
    /// times a finite number is a zero, which adds nothing but the sign of a zero sum.
    template <bool Damped = true>
    bool force(std::size_t s, const T* px, const T* py, const T* pz, const T* vx, const T* vy,
               const T* vz, Vec3<T>& f) const {
        const Spring& sp = springs_[s];
        const std::uint32_t i = sp.a;
        const std::uint32_t j = sp.b;
        const Vec3<T> dx{px[i] - px[j], py[i] - py[j], pz[i] - pz[j]};
        const T len = length(dx);
        if (len == T(0))
            return false;
        const T inv_len = T(1) / len;
        T magnitude = sp.stiffness * (len - sp.rest);
        if constexpr (Damped) {
            const Vec3<T> dv{vx[i] - vx[j], vy[i] - vy[j], vz[i] - vz[j]};
            magnitude = magnitude + damping_[s] * dot(dv, dx) * inv_len;
        }
        f = (-magnitude * inv_len) * dx;
        return true;
    }

    /// The spring forces as a term of scatter: term(s, f) = force<Damped>(s, p, v, f), and
    /// run(), the same terms of a run's springs in a loop over vectors.
    template <bool Damped>
    struct ForceTerm {
        /// scatter_range hands a run's springs to run_forces (a term's type may hide it with
        /// one of its own: add_spring_forces, spring_sum.h).
        static constexpr bool kVectorRuns = true;
        const SpringSet* set;
        const T *px, *py, *pz, *vx, *vy, *vz;

        bool operator()(std::size_t s, Vec3<T>& f) const {
            return set->template force<Damped>(s, px, py, pz, vx, vy, vz, f);
        }

        /// run<stride>.
        __attribute__((always_inline)) void run_forces(const Run& r, std::size_t first,
                                                       std::size_t last, T* __restrict fx,
                                                       T* __restrict fy, T* __restrict fz) const {
            if (r.stride == 2)
                run<2>(r, first, last, fx, fy, fz);
            else
                run<1>(r, first, last, fx, fy, fz);
        }

        /// What scatter<false>(*this) adds into f for the springs [first, last) of run r, in
        /// its instruction set: for each spring, f[lo] + F and f[hi] - F, F its force on lo,
        /// and nothing for a spring of zero length. Its F is force()'s, operation by
        /// operation; a lane of zero length gets F = c dx with c = 0, a zero added in place of
        /// nothing, the same bits where f holds no -0 (its callers zero f, and sums from +0
        /// are never -0). The division's guard is arithmetic: a select of the divisor was
        /// compiled as a select of two divisions, which traps (rest_on_plane, world_fused.h).
        template <int Stride>
        __attribute__((always_inline)) void run(const Run& r, std::size_t first, std::size_t last,
                                                T* __restrict fx, T* __restrict fy,
                                                T* __restrict fz) const {
            static_assert(Stride == 1 || Stride == 2);
            const std::size_t k0 = first - r.first;
            const std::size_t lo = r.lo + Stride * k0;
            // The b ends: for pairs, one slot on (p[2 k + 1]: GCC loads and stores the two
            // ends as one interleaved group); else their own pointers.
            const std::size_t to_hi = Stride == 2 ? 1 : r.hi - r.lo;
            const T* __restrict stiffness = set->run_stiffness_.data() + r.param + k0;
            const T* __restrict rest = set->run_rest_.data() + r.param + k0;
            const T* __restrict damping = set->damping_.data() + first;
            // (restrict locals, one a line: GCC honours no restrict on struct members)
            const T* __restrict ax = px + lo;
            const T* __restrict ay = py + lo;
            const T* __restrict az = pz + lo;
            const T* __restrict bx = ax + to_hi;
            const T* __restrict by = ay + to_hi;
            const T* __restrict bz = az + to_hi;
            // (undamped, v is not read and may be null)
            const T* __restrict avx = Damped ? vx + lo : nullptr;
            const T* __restrict avy = Damped ? vy + lo : nullptr;
            const T* __restrict avz = Damped ? vz + lo : nullptr;
            const T* __restrict bvx = Damped ? avx + to_hi : nullptr;
            const T* __restrict bvy = Damped ? avy + to_hi : nullptr;
            const T* __restrict bvz = Damped ? avz + to_hi : nullptr;
            T* __restrict fax = fx + lo;
            T* __restrict fay = fy + lo;
            T* __restrict faz = fz + lo;
            T* __restrict fbx = fax + to_hi;
            T* __restrict fby = fay + to_hi;
            T* __restrict fbz = faz + to_hi;
            const auto one = [](bool c) { return c ? T(1) : T(0); };
            const std::size_t count = last - first;
            GUST_IVDEP
            for (std::size_t k = 0; k < count; ++k) {
                const std::size_t i = Stride * k;
                const Vec3<T> dx{ax[i] - bx[i], ay[i] - by[i], az[i] - bz[i]};
                const T len = length(dx);
                const bool zero = len == T(0);
                const T inv_len = T(1) / (len + one(zero));
                T magnitude = stiffness[k] * (len - rest[k]);
                if constexpr (Damped) {
                    const Vec3<T> dv{avx[i] - bvx[i], avy[i] - bvy[i], avz[i] - bvz[i]};
                    magnitude = magnitude + damping[k] * dot(dv, dx) * inv_len;
                }
                const T c = zero ? T(0) : -magnitude * inv_len;
                const Vec3<T> f = c * dx;
                fax[i] += f.x, fay[i] += f.y, faz[i] += f.z;
                fbx[i] -= f.x, fby[i] -= f.y, fbz[i] -= f.z;
            }
        }
    };

    /// fn(term) with the ForceTerm of positions p and velocities v, Damped as the set is.
    template <typename Fn>
    void with_force_term(const T* px, const T* py, const T* pz, const T* vx, const T* vy,
                         const T* vz, Fn&& fn) const {
        if (damped_)
            fn(ForceTerm<true>{this, px, py, pz, vx, vy, vz});
        else
            fn(ForceTerm<false>{this, px, py, pz, vx, vy, vz});
    }

    /// Finds the runs (Run) of kMinRun springs or more, greedily in spring order. Run again
    /// whenever the springs change; without it every spring goes through the scatter's loop.
    void index_runs() {
        runs_.clear();
        run_stiffness_.clear();
        run_rest_.clear();
        if (size() > std::numeric_limits<std::uint32_t>::max())
            return;  // (a Run's springs are 32-bit indices)
        const auto ends = [&](std::size_t s) {
            const Spring& e = springs_[s];
            return std::pair<std::uint64_t, std::uint64_t>{std::min(e.a, e.b), std::max(e.a, e.b)};
        };
        const std::size_t n = size();
        std::size_t s = 0;
        while (s < n) {
            const auto [lo, hi] = ends(s);
            std::uint64_t stride = 0;
            if (s + 1 < n) {
                const auto [lo1, hi1] = ends(s + 1);
                if (hi == lo + 1 && lo1 == lo + 2 && hi1 == lo1 + 1)
                    stride = 2;
                else if (lo1 == lo + 1 && hi1 == hi + 1 && hi - lo >= 2)
                    stride = 1;
            }
            std::size_t e = s + 1;
            if (stride != 0) {
                for (; e < n; ++e) {
                    const std::uint64_t k = e - s;
                    if (ends(e) != std::pair{lo + stride * k, hi + stride * k} ||
                        (stride == 1 && k + 1 > hi - lo))
                        break;
                }
            }
            if (e - s < kMinRun) {
                ++s;
                continue;
            }
            runs_.push_back({std::uint32_t(s), std::uint32_t(e), std::uint32_t(lo),
                             std::uint32_t(hi), std::uint32_t(stride),
                             std::uint32_t(run_stiffness_.size())});
            for (std::size_t k = s; k < e; ++k) {
                run_stiffness_.push_back(springs_[k].stiffness);
                run_rest_.push_back(springs_[k].rest);
            }
            s = e;
        }
    }

    /// The runs index_runs found, in spring order.
    const std::vector<Run>& runs() const { return runs_; }

    /// Splits the sum into `parts` runs of slots (parts < 2: no split). Run again whenever
    /// the springs change.
    void index_split(unsigned parts) {
        Split& sp = split_;
        sp = {};
        if (parts < 2 || size() == 0 || size() >= Split::kEndB)
            return;  // (a spring's index must leave kEndB free)
        std::uint32_t slots = 0;
        for (const Spring& s : springs_)
            slots = std::max({slots, s.a + 1, s.b + 1});
        sp.parts = parts;
        sp.slot_begin.resize(parts + 1);
        for (unsigned p = 0; p <= parts; ++p)
            sp.slot_begin[p] = std::uint32_t(std::uint64_t(slots) * p / parts);
        const auto part_of = [&](std::uint32_t slot) {
            return unsigned(std::upper_bound(sp.slot_begin.begin() + 1, sp.slot_begin.end(), slot) -
                            (sp.slot_begin.begin() + 1));
        };
        std::vector<std::uint8_t> on_border(slots, 0);
        std::vector<std::vector<typename Split::Range>> inner(parts);
        for (std::size_t s = 0; s < size(); ++s) {
            const Spring& e = springs_[s];
            const unsigned pa = part_of(e.a), pb = part_of(e.b);
            if (pa != pb) {
                on_border[e.a] = on_border[e.b] = 1;
            } else if (!inner[pa].empty() && inner[pa].back().last == s) {
                ++inner[pa].back().last;
            } else {
                inner[pa].push_back({std::uint32_t(s), std::uint32_t(s + 1)});
            }
        }
        sp.inner_begin.assign(1, 0);
        sp.border_begin.assign(1, 0);
        for (unsigned p = 0; p < parts; ++p) {
            sp.inner.insert(sp.inner.end(), inner[p].begin(), inner[p].end());
            sp.inner_begin.push_back(std::uint32_t(sp.inner.size()));
            for (std::uint32_t i = sp.slot_begin[p]; i < sp.slot_begin[p + 1]; ++i) {
                if (on_border[i])
                    sp.border.push_back(i);
            }
            sp.border_begin.push_back(std::uint32_t(sp.border.size()));
        }
        // Each border slot's springs, in spring order.
        std::vector<std::uint32_t> place(slots, 0xffffffffu);
        for (std::size_t k = 0; k < sp.border.size(); ++k)
            place[sp.border[k]] = std::uint32_t(k);
        sp.ends_begin.assign(sp.border.size() + 1, 0);
        for (const Spring& e : springs_) {
            for (const std::uint32_t end : {e.a, e.b}) {
                if (on_border[end])
                    ++sp.ends_begin[place[end] + 1];
            }
        }
        for (std::size_t k = 0; k < sp.border.size(); ++k)
            sp.ends_begin[k + 1] += sp.ends_begin[k];
        sp.ends.resize(sp.ends_begin.back());
        std::vector<std::uint32_t> next(sp.ends_begin.begin(), sp.ends_begin.end() - 1);
        for (std::size_t s = 0; s < size(); ++s) {
            const Spring& e = springs_[s];
            if (on_border[e.a])
                sp.ends[next[place[e.a]]++] = std::uint32_t(s);
            if (on_border[e.b])
                sp.ends[next[place[e.b]]++] = std::uint32_t(s) | Split::kEndB;
        }
    }

    /// Adds every spring's force into f, evaluated at positions p and velocities v
    /// (arrays of the store, indexed by slot). f holds no -0 (its callers zero it: a run's
    /// springs of zero length add zeros, ForceTerm::run). In the kernels' instruction set:
    /// add_spring_forces (spring_sum.h).
    /// No array may alias another (restrict: the loads need not be repeated after each store).
    void accumulate(const T* __restrict px, const T* __restrict py, const T* __restrict pz,
                    const T* __restrict vx, const T* __restrict vy, const T* __restrict vz,
                    T* __restrict fx, T* __restrict fy, T* __restrict fz) const {
        with_force_term(px, py, pz, vx, vy, vz,
                        [&](const auto& term) { scatter(term, fx, fy, fz); });
    }

    /// The sums accumulate() adds into zeroed f, bit for bit, split between threads
    /// (sum_split_of).
    template <typename RunParts>
    void sum_split(const T* __restrict px, const T* __restrict py, const T* __restrict pz,
                   const T* __restrict vx, const T* __restrict vy, const T* __restrict vz,
                   T* __restrict fx, T* __restrict fy, T* __restrict fz, std::size_t n,
                   RunParts&& run_parts) const {
        with_force_term(px, py, pz, vx, vy, vz,
                        [&](const auto& term) { sum_split_of(term, fx, fy, fz, n, run_parts); });
    }

    /// Adds each spring's term on its a end, of(s, f) (false: none), into f[a], and its
    /// negation into f[b] (kSameSign: f itself), spring by spring. The one order that
    /// sum_split_of reproduces. The sum of the a end is held in registers while the next
    /// springs share that end (a cloth's springs are listed particle by particle: five in six
    /// share it in the demo's): the same additions in the same order as one spring at a time,
    /// less the store and reload through memory whose chain bounds the loop (8-10% faster on
    /// the implicit solver's product, docs/benchmarks.md). A spring's b end is never its a end
    /// (World refuses such a spring), so no b end is the sum held. `of` should capture by
    /// value: it is copied into a local, so that what it reads stays in registers across the
    /// stores to f (as in for_each_block, world_fused.h); a capture by reference is reloaded
    /// after every store.
    template <bool kSameSign = false, typename Of>
    __attribute__((always_inline)) void scatter(const Of& of, T* __restrict fx, T* __restrict fy,
                                                T* __restrict fz) const {
        scatter_range<kSameSign>(of, 0, springs_.size(), fx, fy, fz);
    }

    /// The sums scatter<kSameSign>(of) adds into zeroed f, bit for bit, for the n slots of the
    /// store, split into the parts of index_split, which run_parts(parts, fn) calls fn(p) for
    /// between threads: a part scatters its inner springs, in spring order, into its run of
    /// slots (the additions of the scatter, in its order, into the slots off the border, whose
    /// springs are all inner ones), then sums each border slot's springs afresh, in spring
    /// order (the same additions again); the slots past every spring's get 0.
    template <bool kSameSign = false, typename Of, typename RunParts>
    void sum_split_of(const Of& of, T* __restrict fx, T* __restrict fy, T* __restrict fz,
                      std::size_t n, RunParts&& run_parts) const {
        const Split& sp = split_;
        // Always inlined: into a lambda of the caller's that run_parts hands to the threads,
        // the part takes the caller's instruction set (spring_forces, world_fused.h).
        const auto part = [&](unsigned p) __attribute__((always_inline)) {
            const Of term = of;  // (scatter: in registers across the stores)
            const auto [first, last] = sp.slots(p, n);
            std::fill(fx + first, fx + last, T(0));
            std::fill(fy + first, fy + last, T(0));
            std::fill(fz + first, fz + last, T(0));
            // Both ends of an inner spring are in this part's run: what the scatter adds to
            // a border slot is overwritten below, and no other part writes the run.
            for (std::uint32_t k = sp.inner_begin[p]; k < sp.inner_begin[p + 1]; ++k)
                scatter_range<kSameSign>(term, sp.inner[k].first, sp.inner[k].last, fx, fy, fz);
            for (std::uint32_t k = sp.border_begin[p]; k < sp.border_begin[p + 1]; ++k) {
                Vec3<T> sum{};
                for (std::uint32_t e = sp.ends_begin[k]; e < sp.ends_begin[k + 1]; ++e) {
                    Vec3<T> f;
                    if (!term(sp.ends[e] & ~Split::kEndB, f))
                        continue;
                    if ((sp.ends[e] & Split::kEndB) && !kSameSign)
                        sum = sum - f;
                    else
                        sum = sum + f;
                }
                const std::uint32_t i = sp.border[k];
                fx[i] = sum.x, fy[i] = sum.y, fz[i] = sum.z;
            }
        };
        run_parts(sp.parts, part);
    }

    /// Spring potential energy sum k_s (L - r)^2 / 2, J.
    double potential(const T* px, const T* py, const T* pz) const {
        double e = 0.0;
        for (const Spring& s : springs_) {
            const Vec3<double> dx{double(px[s.a]) - px[s.b], double(py[s.a]) - py[s.b],
                                  double(pz[s.a]) - pz[s.b]};
            const double stretch = length(dx) - double(s.rest);
            e += 0.5 * double(s.stiffness) * stretch * stretch;
        }
        return e;
    }

private:
    /// Whether Of is a ForceTerm (or one of its own types), whose runs have a loop of their own.
    template <typename Of>
    static constexpr bool kHasRuns = requires {
        Of::kVectorRuns;
    };

    /// scatter over the springs [first, last): the parts in runs by ForceTerm::run, the rest
    /// spring by spring (scatter_each).
    template <bool kSameSign, typename Of>
    __attribute__((always_inline)) void scatter_range(const Of& of, std::size_t first,
                                                      std::size_t last, T* __restrict fx,
                                                      T* __restrict fy, T* __restrict fz) const {
        const Of term = of;
        if constexpr (kHasRuns<Of> && !kSameSign) {
            auto r = std::upper_bound(runs_.begin(), runs_.end(), first,
                                      [](std::size_t s, const Run& run) { return s < run.last; });
            for (; r != runs_.end() && r->first < last; ++r) {
                const std::size_t begin = std::max<std::size_t>(r->first, first);
                const std::size_t end = std::min<std::size_t>(r->last, last);
                scatter_each<kSameSign>(term, first, begin, fx, fy, fz);
                term.run_forces(*r, begin, end, fx, fy, fz);
                first = end;
            }
        }
        scatter_each<kSameSign>(term, first, last, fx, fy, fz);
    }

    /// scatter over the springs [first, last), spring by spring.
    template <bool kSameSign, typename Of>
    __attribute__((always_inline)) void scatter_each(const Of& term, std::size_t first,
                                                     std::size_t last, T* __restrict fx,
                                                     T* __restrict fy, T* __restrict fz) const {
        const Spring* const springs = data();
        if (first == last)
            return;
        std::uint32_t held = springs[first].a;
        Vec3<T> sum{fx[held], fy[held], fz[held]};
        for (std::size_t s = first; s < last; ++s) {
            const std::uint32_t i = springs[s].a;
            const std::uint32_t j = springs[s].b;
            if (i != held) {
                fx[held] = sum.x, fy[held] = sum.y, fz[held] = sum.z;
                held = i;
                sum = {fx[i], fy[i], fz[i]};
            }
            Vec3<T> f;
            if (!term(s, f))
                continue;
            sum = sum + f;
            if constexpr (kSameSign) {
                fx[j] += f.x;
                fy[j] += f.y;
                fz[j] += f.z;
            } else {
                fx[j] -= f.x;
                fy[j] -= f.y;
                fz[j] -= f.z;
            }
        }
        fx[held] = sum.x, fy[held] = sum.y, fz[held] = sum.z;
    }

    std::vector<Spring> springs_;
    std::vector<T> damping_;  // N s/m, one a spring
    bool damped_ = false;     // some k_d != 0
    Split split_;
    std::vector<Run> runs_;
    std::vector<T> run_stiffness_, run_rest_;  // of the springs in runs, run after run
};

/// One spring's block of the implicit Euler system A = M - h D - h^2 K at the step start
/// (world_implicit.cpp): S = iso I + along d d^T, added to A's blocks (a, a) and (b, b) and
/// subtracted from (a, b) and (b, a). From -h^2 K_s and -h D_s, with alpha = k_s max(0, 1 - r/L):
/// iso = h^2 alpha, along = h^2 (k_s - alpha) + h k_d.
template <typename T>
struct SpringBlock {
    Vec3<T> d;  // unit direction dx / L (0 for a spring of zero length, whose block is 0)
    T iso = 0;
    T along = 0;
    Vec3<T> times(const Vec3<T>& u) const { return iso * u + (along * dot(d, u)) * d; }
    /// The entry (r, c) of S, r and c in {0, 1, 2}.
    T entry(int r, int c) const {
        const T dd[3] = {d.x, d.y, d.z};
        return (r == c ? iso : T(0)) + along * dd[r] * dd[c];
    }
};

}  // namespace gust::detail
