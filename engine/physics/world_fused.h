// The fused kernels: symplectic Euler, velocity Verlet and Boris. They update the SoA arrays
// in place, particle by particle, and never build 6n-vectors.
//
// Without springs every particle's update reads only its own state, so a kernel is one pass
// over the particles in blocks of kBlock (for_each_block): the block's update loop, which also
// checks the values it writes for non-finite ones, then the block's walls from its step-start
// state kept in a small stack buffer, while the block is in L1: walls and validation cost no
// extra pass over memory.
// The pass is split between the pool's threads by particle ranges; since no particle reads
// another's state, the bits do not depend on the split. Three variants keep the memory
// traffic to what the scene needs:
//   * constant acceleration (only gravity, nothing pinned): a = g, no force, mass or cache
//     array is read; x and v are all that moves (6 arrays read and written, like the probe);
//   * uniform mass (StepPlan::uniform_mass): the mass and inverse mass are constants;
//   * Verlet recomputes a_n = a(x_n, v_n) at the start of the step, bit for bit the value it
//     would have cached, unless fields make the force costly (then f caches it).
// With springs the spring forces need every particle's position first, so the kernels run in
// passes; the per-particle passes are split between threads, the spring sum is not.
//
// Notation: h the step, a = f/m, f = f_pos(x) + f_spring(x, v) + f_lin(v) (force_set.h),
// c the velocity-linear damping, W = (q/m) B.
//
// Each scheme's kernels are instantiated in a translation unit of their own,
// world_fused_{symplectic_euler,verlet,boris}.cpp: in one unit they were the build's longest
// compile; split, they build in parallel. world_fused.cpp dispatches to them.
#pragma once

#include <array>
#include <atomic>
#include <cmath>
#include <cstring>

#include "engine/physics/world_impl.h"

namespace gust::detail::fused {

constexpr std::size_t kBlock = 128;
/// Worlds with fewer particles step on the calling thread: a pool job costs 2-14 us (measured,
/// docs/physics.md), the work of about this many particles in the cheapest kernel.
constexpr std::size_t kParallelMin = 16384;

/// The particle arrays of a kernel. Uniform: every particle has mass m0, and the mass arrays
/// are not read.
template <typename T, bool Uniform>
struct Arrays {
    T* __restrict x;
    T* __restrict y;
    T* __restrict z;
    T* __restrict vx;
    T* __restrict vy;
    T* __restrict vz;
    T* __restrict fx;
    T* __restrict fy;
    T* __restrict fz;
    const T* __restrict inv_mass;
    const T* __restrict mass;
    const T* __restrict charge;  // null without a magnetic field
    T m0, inv_m0;

    Vec3<T> pos(std::size_t i) const { return {x[i], y[i], z[i]}; }
    Vec3<T> vel(std::size_t i) const { return {vx[i], vy[i], vz[i]}; }
    Vec3<T> force(std::size_t i) const { return {fx[i], fy[i], fz[i]}; }
    T m(std::size_t i) const { return Uniform ? m0 : mass[i]; }
    T inv_m(std::size_t i) const { return Uniform ? inv_m0 : inv_mass[i]; }
    bool pinned(std::size_t i) const { return !Uniform && inv_mass[i] == T(0); }
    void set_pos(std::size_t i, const Vec3<T>& p) const { x[i] = p.x, y[i] = p.y, z[i] = p.z; }
    void set_vel(std::size_t i, const Vec3<T>& v) const { vx[i] = v.x, vy[i] = v.y, vz[i] = v.z; }
    void set_force(std::size_t i, const Vec3<T>& f) const { fx[i] = f.x, fy[i] = f.y, fz[i] = f.z; }
};

template <typename T, bool Uniform>
Arrays<T, Uniform> arrays_of(const typename World<T>::Impl& im, ParticleStore<T>& s) {
    return {s.x.data(),        s.y.data(),    s.z.data(),
            s.vx.data(),       s.vy.data(),   s.vz.data(),
            s.fx.data(),       s.fy.data(),   s.fz.data(),
            s.inv_mass.data(), s.mass.data(), s.has_charge() ? s.charge.data() : nullptr,
            im.mass0,          im.inv_mass0};
}

/// Spring forces of the current positions and the given velocities, into (sx, sy, sz).
template <typename T>
void spring_forces(typename World<T>::Impl& im, const ParticleStore<T>& s, const T* vx, const T* vy,
                   const T* vz) {
    const std::size_t n = s.count;
    std::fill_n(im.sx.data(), n, T(0));
    std::fill_n(im.sy.data(), n, T(0));
    std::fill_n(im.sz.data(), n, T(0));
    im.springs.accumulate(s.x.data(), s.y.data(), s.z.data(), vx, vy, vz, im.sx.data(),
                          im.sy.data(), im.sz.data());
}

template <typename T>
Vec3<T> spring_at(const typename World<T>::Impl& im, std::size_t i) {
    return {im.sx[i], im.sy[i], im.sz[i]};
}

/// The wall stage (collide_range, world_impl.h) for the particles [begin, end), from their
/// step-start state s0 (indexed from begin); pinned particles never move.
/// Its impacts go to the log of range `part` when the step records them.
template <typename T, bool U, typename OnChange>
void walls(const typename World<T>::Impl& im, const Arrays<T, U>& a, T h, std::size_t begin,
           std::size_t end, const StartState<T>& s0, OnChange&& on_change, unsigned part) {
    collide_range<T>(
        im.planes, im.tolerances, h, StateRef<T>{a.x, a.y, a.z, a.vx, a.vy, a.vz}, begin, end, s0,
        [&](std::size_t i) { return a.pinned(i); }, on_change,
        im.impact_logs != nullptr ? &im.impact_logs[part] : nullptr);
}

/// A block-local copy of the step-start state.
template <typename T>
struct BlockStart {
    std::array<T, kBlock> x, y, z, vx, vy, vz;
    template <bool U>
    void save(const Arrays<T, U>& a, std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            const std::size_t k = i - begin;
            x[k] = a.x[i], y[k] = a.y[i], z[k] = a.z[i];
            vx[k] = a.vx[i], vy[k] = a.vy[i], vz[k] = a.vz[i];
        }
    }
    StartState<T> view() const {
        return {x.data(), y.data(), z.data(), vx.data(), vy.data(), vz.data()};
    }
};

/// special_bits (world_impl.h) of a particle's state.
template <typename T>
inline auto special(const Vec3<T>& x, const Vec3<T>& v) {
    return special_bits(x.x) | special_bits(x.y) | special_bits(x.z) | special_bits(v.x) |
           special_bits(v.y) | special_bits(v.z);
}

/// A particle's state at the end of its update. Scalars, not two Vec3: GCC does not split a
/// struct of structs into registers, and would not vectorise the loop.
template <typename T>
struct Moved {
    T x, y, z, vx, vy, vz;
    Moved(const Vec3<T>& p, const Vec3<T>& v) : x(p.x), y(p.y), z(p.z), vx(v.x), vy(v.y), vz(v.z) {}
};

template <typename T>
ThreadPool* pool_for(const typename World<T>::Impl& im, std::size_t n) {
    return n >= kParallelMin ? im.pool.get() : nullptr;
}

/// The one pass of a kernel without springs, block by block, the blocks split between the
/// pool's threads: x, v = update(i) for every particle (stored here and checked for finiteness
/// while in registers), then the walls (on_wall(i) after a wall changed particle i, which is
/// checked again). Returns true when every particle is finite, or when the world does not
/// check (WorldSettings::check_finite false: the loop then has no check at all).
///
/// update and on_wall should capture by value (Arrays, ForceView, scalars): they are copied
/// into locals here, so the compiler keeps their constants in registers instead of reloading
/// them after every store to a particle array that might, for all it knows, overwrite them.
template <typename T, bool U, typename Update, typename OnWall>
bool for_each_block(const typename World<T>::Impl& im, const Arrays<T, U>& arrays, std::size_t n,
                    T h, const Update& update, const OnWall& on_wall) {
    const bool walls_on = !im.planes.empty();
    std::atomic<bool> finite{true};
    auto pass = [&]<bool Check>() {
        parallel_ranges(
            pool_for<T>(im, n), n, kBlock, [&](std::size_t first, std::size_t last, unsigned part) {
                const Arrays<T, U> a = arrays;
                const Update up = update;
                decltype(special_bits(T(0))) bad = 0, bad_after_wall = 0;
                const auto wall = [&](std::size_t i) {
                    on_wall(i);
                    if constexpr (Check)
                        bad_after_wall |= special(a.pos(i), a.vel(i));
                };
                BlockStart<T> start;
                for (std::size_t begin = first; begin < last; begin += kBlock) {
                    const std::size_t end = std::min(last, begin + kBlock);
                    if (walls_on)
                        start.save(a, begin, end);
                    // The arrays never alias: lets GCC vectorise despite the struct of pointers.
                    GUST_IVDEP
                    for (std::size_t i = begin; i < end; ++i) {
                        const Moved<T> m = up(i);
                        a.x[i] = m.x, a.y[i] = m.y, a.z[i] = m.z;
                        a.vx[i] = m.vx, a.vy[i] = m.vy, a.vz[i] = m.vz;
                        if constexpr (Check) {
                            bad |= special_bits(m.x) | special_bits(m.y) | special_bits(m.z) |
                                   special_bits(m.vx) | special_bits(m.vy) | special_bits(m.vz);
                        }
                    }
                    if (walls_on)
                        walls<T>(im, a, h, begin, end, start.view(), wall, part);
                }
                if (!none_special(bad | bad_after_wall))
                    finite.store(false, std::memory_order_relaxed);
            });
    };
    if (im.check_finite)
        pass.template operator()<true>();
    else
        pass.template operator()<false>();
    return finite.load(std::memory_order_relaxed);
}

/// fn(begin, end) over [0, n), split between the pool's threads (the multi-pass kernels).
template <typename T, typename Fn>
void for_ranges(const typename World<T>::Impl& im, std::size_t n, Fn&& fn) {
    parallel_ranges(pool_for<T>(im, n), n, kBlock, fn);
}

constexpr auto kNoRefresh = [](std::size_t) {};

// --- Symplectic Euler -------------------------------------------------------------------------
// v1 = v0 + h a(x0, v0);  x1 = x0 + h v1.  First order; symplectic for conservative forces;
// stable on an undamped oscillator for w h < 2 (docs/physics.md).
template <typename T, bool G, bool D, bool M, bool F, bool U>
bool symplectic_euler(typename World<T>::Impl& im, ParticleStore<T>& s, T h) {
    const Arrays<T, U> a = arrays_of<T, U>(im, s);
    const ForceView<T> fs = im.forces.view();
    return for_each_block<T>(
        im, a, s.count, h,
        [=](std::size_t i) {
            const Vec3<T> x = a.pos(i);
            const Vec3<T> v = a.vel(i);
            const T q = M ? a.charge[i] : T(0);
            const Vec3<T> f = total_force<G, D, M, F>(fs, x, v, a.m(i), q, Vec3<T>{});
            const Vec3<T> v1 = v + h * (f * a.inv_m(i));
            return Moved<T>(x + h * v1, v1);
        },
        kNoRefresh);
}

template <typename T, bool G, bool D, bool M, bool F>
void symplectic_euler_springs(typename World<T>::Impl& im, ParticleStore<T>& s, T h);

// --- Velocity Verlet --------------------------------------------------------------------------
// v* = v0 + (h/2) a0;  x1 = x0 + h v*;  v1 = v* + (h/2) a(x1, v1).
// The second half-kick is solved implicitly: exactly for the per-particle linear part (drag,
// field coupling, magnetic: a 3x3 solve), and for spring damping by two fixed-point passes
// (v1 to O(h^3) per step). Second order with velocity-dependent forces; symplectic and
// time-reversible for conservative ones; stable on an undamped oscillator for w h < 2. With
// constant forces it is the exact solution (Verlet, Phys. Rev. 159, 98 (1967); Swope et al.,
// J. Chem. Phys. 76, 637 (1982)).
//
// a0 is a(x0, v0) as the last step left it: add_linear(f_pos(x0), c, v0) / m. The kernels with
// springs or fields keep it in f between steps (refresh_acceleration fills in new particles);
// the others recompute it from (x0, v0) with the same operations, the same bits without the
// three extra arrays to stream.
template <typename T, bool G, bool D, bool M, bool F>
void refresh_acceleration(typename World<T>::Impl& im, ParticleStore<T>& s) {
    const Arrays<T, false> a = arrays_of<T, false>(im, s);
    const std::size_t n = s.count;
    if (im.accel_valid >= n)
        return;
    const bool springs = im.springs.size() > 0;
    if (springs)
        spring_forces<T>(im, s, a.vx, a.vy, a.vz);
    for (std::size_t i = im.accel_valid; i < n; ++i) {
        const T q = M ? a.charge[i] : T(0);
        const Vec3<T> fsp = springs ? spring_at<T>(im, i) : Vec3<T>{};
        const Vec3<T> f = total_force<G, D, M, F>(im.forces, a.pos(i), a.vel(i), a.mass[i], q, fsp);
        a.set_force(i, f * a.inv_mass[i]);
    }
    im.accel_valid = n;
}

template <typename T, bool G, bool D, bool M, bool F, bool U>
bool verlet(typename World<T>::Impl& im, ParticleStore<T>& s, T h) {
    constexpr bool kCached = F;  // fields cost a pow a particle: keep a_n in f
    if constexpr (kCached)
        refresh_acceleration<T, G, D, M, F>(im, s);
    const Arrays<T, U> a = arrays_of<T, U>(im, s);
    const ForceView<T> fs = im.forces.view();
    const T half_h = h / T(2);
    return for_each_block<T>(
        im, a, s.count, h,
        [=](std::size_t i) {
            const T inv_m = a.inv_m(i);
            const T m = a.m(i);
            const T q = M ? a.charge[i] : T(0);
            const T c = linear_damping<D, F>(fs, m);
            Vec3<T> a0;
            if constexpr (kCached)
                a0 = a.force(i);
            else
                a0 = add_linear<D, M, F>(position_force<G, F>(fs, a.pos(i), m), c, a.vel(i), q,
                                         fs.magnetic) *
                     inv_m;
            const Vec3<T> v_half = a.vel(i) + half_h * a0;
            const Vec3<T> x1 = a.pos(i) + h * v_half;
            const Vec3<T> fp = position_force<G, F>(fs, x1, m);
            const Vec3<T> v1 = implicit_half_kick<D, M, F>(half_h, inv_m, c, q, fs.magnetic,
                                                           v_half + (half_h * inv_m) * fp);
            if constexpr (kCached)
                a.set_force(i, add_linear<D, M, F>(fp, c, v1, q, fs.magnetic) * inv_m);
            return Moved<T>(x1, v1);
        },
        [=](std::size_t i) {
            // The acceleration at the state the wall left, for the next step's cache.
            if constexpr (kCached) {
                const T q = M ? a.charge[i] : T(0);
                const Vec3<T> f =
                    total_force<G, D, M, F>(fs, a.pos(i), a.vel(i), a.m(i), q, Vec3<T>{});
                a.set_force(i, f * a.inv_m(i));
            }
        });
}

// --- Boris ------------------------------------------------------------------------------------
// Drift, kick, drift, with the magnetic rotation inside the kick (Boris 1970; Birdsall and
// Langdon, "Plasma Physics via Computer Simulation", 4-3 and 4-4):
//   x* = x0 + (h/2) v0
//   v- = v0 + (h/2) (f_e(x*, v0) / m)              f_e: every force but the magnetic one
//   v+ = v- rotated about B by the angle |W| h     t = W/|W| tan(|W| h / 2), s = 2t/(1+|t|^2),
//                                                  v' = v- + v- x t,  v+ = v- + v' x s
//   v1 = v+ + (h/2) (f_e(x*, v1) / m)              implicit in the linear part, as in Verlet
//   x1 = x* + (h/2) v1
// The rotation is exact, so |v| is kept in a pure magnetic field for any w h, and the
// gyration phase is exact with the tan correction. Second order; with no magnetic field it is
// position Verlet.
//
// In floating point the rounded s makes the map a rotation times a fixed factor 1 + O(eps),
// the same every step (t and s do not change), so |v| drifted linearly: 5.6e-12 relative
// after 2e4 steps and 2.8e-10 after 1e6 at w h = 3.1. The rotated vector is therefore scaled
// back to its length before the rotation, by the first-order factor 1 + (|v|^2 - |v'|^2) /
// (2 |v'|^2) added as a small correction (its error is O(eps^2)). Left is a rounding walk:
// below 4e-14 after 2e4 steps and 2e-12 after 1e6, at every w h tried (0.01 to 1000).
// Rejected: v' sqrt(|v|^2 / |v'|^2), whose quotient rounds on the grid around 1, twice as
// fine below 1 as above, a bias of its own (1e-12 after 2e4 steps at every w h); and
// Rodrigues' formula with cos and sin, whose rounded cos^2 + sin^2 != 1 is a fixed factor
// again.
template <typename T>
inline Vec3<T> rotate_magnetic(const Vec3<T>& v, T inv_m, T q, const Vec3<T>& field, T h) {
    const Vec3<T> w = (inv_m * q) * field;
    const T wn = length(w);
    if (wn == T(0))
        return v;
    const Vec3<T> t = (std::tan(wn * h / T(2)) / wn) * w;
    const Vec3<T> s = (T(2) / (T(1) + dot(t, t))) * t;
    const Vec3<T> vp = v + cross(v, t);
    const Vec3<T> rotated = v + cross(vp, s);
    const T before = dot(v, v);
    const T after = dot(rotated, rotated);
    if (!(after > T(0)))
        return rotated;
    return rotated + (T(0.5) * (before - after) / after) * rotated;
}

/// Boris's two kicks around the rotation; D and F give the linear damping.
template <typename T, bool D, bool M, bool F, bool U>
struct BorisKicks {
    Arrays<T, U> a;
    ForceView<T> fs;
    T h, half_h;

    /// v+ from v0: the first half-kick without the magnetic term, then the rotation.
    Vec3<T> first(std::size_t i, const Vec3<T>& fp, T c) const {
        const T q = M ? a.charge[i] : T(0);
        const Vec3<T> v = a.vel(i);
        const Vec3<T> v_minus =
            v + (half_h * a.inv_m(i)) * add_linear<D, false, F>(fp, c, v, q, fs.magnetic);
        if constexpr (M)
            return rotate_magnetic(v_minus, a.inv_m(i), q, fs.magnetic, h);
        return v_minus;
    }
    /// v1 from v+: the second half-kick, implicit in the damping.
    Vec3<T> second(std::size_t i, const Vec3<T>& v_plus, const Vec3<T>& fp, T c) const {
        return implicit_half_kick<D, false, F>(half_h, a.inv_m(i), c, T(0), fs.magnetic,
                                               v_plus + (half_h * a.inv_m(i)) * fp);
    }
};

template <typename T, bool G, bool D, bool M, bool F, bool U>
bool boris(typename World<T>::Impl& im, ParticleStore<T>& s, T h) {
    const Arrays<T, U> a = arrays_of<T, U>(im, s);
    const ForceView<T> fs = im.forces.view();
    const T half_h = h / T(2);
    const BorisKicks<T, D, M, F, U> kick{a, fs, h, half_h};
    return for_each_block<T>(
        im, a, s.count, h,
        [=](std::size_t i) {
            const T m = a.m(i);
            const Vec3<T> x_half = a.pos(i) + half_h * a.vel(i);
            const Vec3<T> fp = position_force<G, F>(fs, x_half, m);
            const T c = linear_damping<D, F>(fs, m);
            const Vec3<T> v_plus = kick.first(i, fp, c);
            const Vec3<T> v1 = kick.second(i, v_plus, fp, c);
            return Moved<T>(x_half + half_h * v1, v1);
        },
        kNoRefresh);
}

// --- Constant acceleration --------------------------------------------------------------------
// Only gravity (or nothing) acts and nothing is pinned: a = g for every particle, whatever its
// mass, so the three schemes read and write x and v only. Each is its own recurrence with
// a = g (not (m g) / m, which rounds):
//   symplectic Euler  v1 = v0 + h g;  x1 = x0 + h v1
//   Verlet            v* = v0 + (h/2) g;  x1 = x0 + h v*;  v1 = v* + (h/2) g
//   Boris             x* = x0 + (h/2) v0;  v1 = (v0 + (h/2) g) + (h/2) g;  x1 = x* + (h/2) v1
// Verlet and Boris are exact for constant acceleration (to rounding).
template <typename T>
bool constant_acceleration(typename World<T>::Impl& im, ParticleStore<T>& s, Integrator integrator,
                           T h) {
    const Arrays<T, true> a = arrays_of<T, true>(im, s);
    const Vec3<T> g = im.forces.gravity;
    const Vec3<T> hg = h * g;
    const T half_h = h / T(2);
    const Vec3<T> half_hg = half_h * g;
    switch (integrator) {
        case Integrator::SymplecticEuler:
            return for_each_block<T>(
                im, a, s.count, h,
                [=](std::size_t i) {
                    const Vec3<T> v1 = a.vel(i) + hg;
                    return Moved<T>(a.pos(i) + h * v1, v1);
                },
                kNoRefresh);
        case Integrator::Verlet:
            return for_each_block<T>(
                im, a, s.count, h,
                [=](std::size_t i) {
                    const Vec3<T> v_half = a.vel(i) + half_hg;
                    return Moved<T>(a.pos(i) + h * v_half, v_half + half_hg);
                },
                kNoRefresh);
        default:  // Boris
            return for_each_block<T>(
                im, a, s.count, h,
                [=](std::size_t i) {
                    const Vec3<T> x_half = a.pos(i) + half_h * a.vel(i);
                    const Vec3<T> v1 = (a.vel(i) + half_hg) + half_hg;
                    return Moved<T>(x_half + half_h * v1, v1);
                },
                kNoRefresh);
    }
}

// --- With springs -----------------------------------------------------------------------------
// The same schemes in passes: every pass but the spring sum is split between threads.

template <typename T>
void save_start(typename World<T>::Impl& im, const Arrays<T, false>& a, std::size_t n) {
    for_ranges<T>(im, n, [&](std::size_t b, std::size_t e) {
        std::copy(a.x + b, a.x + e, im.px0.data() + b);
        std::copy(a.y + b, a.y + e, im.py0.data() + b);
        std::copy(a.z + b, a.z + e, im.pz0.data() + b);
        std::copy(a.vx + b, a.vx + e, im.pvx0.data() + b);
        std::copy(a.vy + b, a.vy + e, im.pvy0.data() + b);
        std::copy(a.vz + b, a.vz + e, im.pvz0.data() + b);
    });
}

/// Walls of the multi-pass kernels, from the whole step-start state saved by save_start.
template <typename T, typename OnChange>
void walls_after_passes(typename World<T>::Impl& im, const Arrays<T, false>& a, std::size_t n, T h,
                        OnChange&& on_change) {
    for_ranges<T>(im, n, [&](std::size_t b, std::size_t e, unsigned part) {
        const StartState<T> s0{im.px0.data() + b,  im.py0.data() + b,  im.pz0.data() + b,
                               im.pvx0.data() + b, im.pvy0.data() + b, im.pvz0.data() + b};
        walls<T>(im, a, h, b, e, s0, on_change, part);
    });
}

template <typename T, bool G, bool D, bool M, bool F>
void symplectic_euler_springs(typename World<T>::Impl& im, ParticleStore<T>& s, T h) {
    const Arrays<T, false> a = arrays_of<T, false>(im, s);
    const std::size_t n = s.count;
    const ForceView<T> fs = im.forces.view();
    spring_forces<T>(im, s, a.vx, a.vy, a.vz);
    if (!im.planes.empty())
        save_start(im, a, n);
    for_ranges<T>(im, n, [&](std::size_t b, std::size_t e) {
        GUST_IVDEP
        for (std::size_t i = b; i < e; ++i) {
            const Vec3<T> x = a.pos(i);
            const Vec3<T> v = a.vel(i);
            const T q = M ? a.charge[i] : T(0);
            const Vec3<T> f = total_force<G, D, M, F>(fs, x, v, a.mass[i], q, spring_at<T>(im, i));
            const Vec3<T> v1 = v + h * (f * a.inv_mass[i]);
            a.set_vel(i, v1);
            a.set_pos(i, x + h * v1);
        }
    });
    if (!im.planes.empty())
        walls_after_passes(im, a, n, h, kNoRefresh);
}

// Verlet: kick and drift everyone, then the spring forces at x1, then the second half-kick
// (twice with damped springs: the damping is evaluated at v*, then at v1').
template <typename T, bool G, bool D, bool M, bool F>
void verlet_springs(typename World<T>::Impl& im, ParticleStore<T>& s, T h) {
    refresh_acceleration<T, G, D, M, F>(im, s);
    const Arrays<T, false> a = arrays_of<T, false>(im, s);
    const std::size_t n = s.count;
    const ForceView<T> fs = im.forces.view();
    const T half_h = h / T(2);
    if (!im.planes.empty())
        save_start(im, a, n);
    for_ranges<T>(im, n, [&](std::size_t b, std::size_t e) {
        GUST_IVDEP
        for (std::size_t i = b; i < e; ++i) {
            const Vec3<T> v_half = a.vel(i) + half_h * a.force(i);
            a.set_vel(i, v_half);
            a.set_pos(i, a.pos(i) + h * v_half);
        }
    });
    auto second_half = [&](std::size_t i) {
        const T inv_m = a.inv_mass[i];
        const T m = a.mass[i];
        const T q = M ? a.charge[i] : T(0);
        const Vec3<T> fp = spring_at<T>(im, i) + position_force<G, F>(fs, a.pos(i), m);
        const T c = linear_damping<D, F>(fs, m);
        const Vec3<T> v1 = implicit_half_kick<D, M, F>(half_h, inv_m, c, q, fs.magnetic,
                                                       a.vel(i) + (half_h * inv_m) * fp);
        return std::pair{v1, add_linear<D, M, F>(fp, c, v1, q, fs.magnetic) * inv_m};
    };
    spring_forces<T>(im, s, a.vx, a.vy, a.vz);
    if (im.springs.damped) {
        for_ranges<T>(im, n, [&](std::size_t b, std::size_t e) {
            for (std::size_t i = b; i < e; ++i) {
                const Vec3<T> v1 = second_half(i).first;
                im.hx[i] = v1.x, im.hy[i] = v1.y, im.hz[i] = v1.z;
            }
        });
        spring_forces<T>(im, s, im.hx.data(), im.hy.data(), im.hz.data());
    }
    for_ranges<T>(im, n, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            const auto [v1, acc] = second_half(i);
            a.set_vel(i, v1);
            a.set_force(i, acc);
        }
    });
    if (!im.planes.empty()) {
        walls_after_passes(im, a, n, h, [&](std::size_t i) {
            const T q = M ? a.charge[i] : T(0);
            const Vec3<T> f =
                total_force<G, D, M, F>(fs, a.pos(i), a.vel(i), a.mass[i], q, spring_at<T>(im, i));
            a.set_force(i, f * a.inv_mass[i]);
        });
    }
}

// Boris: half drift, spring forces at x*, the kick (the damping of the second half is
// evaluated at an explicit predictor of v1, which keeps the step second order).
template <typename T, bool G, bool D, bool M, bool F>
void boris_springs(typename World<T>::Impl& im, ParticleStore<T>& s, T h) {
    const Arrays<T, false> a = arrays_of<T, false>(im, s);
    const std::size_t n = s.count;
    const ForceView<T> fs = im.forces.view();
    const T half_h = h / T(2);
    const BorisKicks<T, D, M, F, false> kick{a, fs, h, half_h};
    if (!im.planes.empty())
        save_start(im, a, n);
    for_ranges<T>(im, n, [&](std::size_t b, std::size_t e) {
        GUST_IVDEP
        for (std::size_t i = b; i < e; ++i)
            a.set_pos(i, a.pos(i) + half_h * a.vel(i));
    });
    spring_forces<T>(im, s, a.vx, a.vy, a.vz);
    for_ranges<T>(im, n, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            const T m = a.mass[i];
            const Vec3<T> fp = spring_at<T>(im, i) + position_force<G, F>(fs, a.pos(i), m);
            const T c = linear_damping<D, F>(fs, m);
            const Vec3<T> v_plus = kick.first(i, fp, c);
            a.set_vel(i, v_plus);
            if (im.springs.damped) {
                const Vec3<T> pred =
                    v_plus + (half_h * a.inv_mass[i]) *
                                 add_linear<D, false, F>(fp, c, v_plus, T(0), fs.magnetic);
                im.hx[i] = pred.x, im.hy[i] = pred.y, im.hz[i] = pred.z;
            }
        }
    });
    if (im.springs.damped)
        spring_forces<T>(im, s, im.hx.data(), im.hy.data(), im.hz.data());
    for_ranges<T>(im, n, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            const T m = a.mass[i];
            const Vec3<T> fp = spring_at<T>(im, i) + position_force<G, F>(fs, a.pos(i), m);
            const T c = linear_damping<D, F>(fs, m);
            const Vec3<T> v1 = kick.second(i, a.vel(i), fp, c);
            a.set_vel(i, v1);
            a.set_pos(i, a.pos(i) + half_h * v1);
        }
    });
    if (!im.planes.empty())
        walls_after_passes(im, a, n, h, kNoRefresh);
}

/// One step of scheme I (symplectic Euler, Verlet or Boris): the kernel for the scene's terms,
/// springs, mass and walls. Returns what integrate_fused returns.
template <Integrator I, typename T>
bool fused_scheme(typename World<T>::Impl& im, ParticleStore<T>& store, T dt) {
    if (im.springs.size() > 0) {
        dispatch_terms(im.terms, [&]<bool G, bool D, bool M, bool F>() {
            if constexpr (I == Integrator::SymplecticEuler)
                symplectic_euler_springs<T, G, D, M, F>(im, store, dt);
            else if constexpr (I == Integrator::Verlet)
                verlet_springs<T, G, D, M, F>(im, store, dt);
            else
                boris_springs<T, G, D, M, F>(im, store, dt);
        });
        return false;  // World::step validates
    }
    if (im.constant_kernel)
        return constant_acceleration<T>(im, store, I, dt);
    auto run = [&]<bool U>() {
        return dispatch_terms(im.terms, [&]<bool G, bool D, bool M, bool F>() {
            if constexpr (I == Integrator::SymplecticEuler)
                return symplectic_euler<T, G, D, M, F, U>(im, store, dt);
            else if constexpr (I == Integrator::Verlet)
                return verlet<T, G, D, M, F, U>(im, store, dt);
            else
                return boris<T, G, D, M, F, U>(im, store, dt);
        });
    };
    return im.uniform_mass ? run.template operator()<true>() : run.template operator()<false>();
}

#define GUST_FUSED_SCHEME(I, T) \
    bool fused_scheme<I, T>(World<T>::Impl&, ParticleStore<T>&, T)
extern template GUST_FUSED_SCHEME(Integrator::SymplecticEuler, float);
extern template GUST_FUSED_SCHEME(Integrator::SymplecticEuler, double);
extern template GUST_FUSED_SCHEME(Integrator::Verlet, float);
extern template GUST_FUSED_SCHEME(Integrator::Verlet, double);
extern template GUST_FUSED_SCHEME(Integrator::Boris, float);
extern template GUST_FUSED_SCHEME(Integrator::Boris, double);

}  // namespace gust::detail::fused
