// The kernels of explicit Euler, explicit midpoint and classical RK4 on the state y = (x, v),
// y' = (v, f/m):
//   euler     y1 = y0 + h f(t, y0)                                    order 1
//   midpoint  y1 = y0 + h f(t + h/2, y0 + (h/2) f(t, y0))             order 2
//   rk4       k1 = f(t, y0), k2 = f(t + h/2, y0 + h/2 k1),
//             k3 = f(t + h/2, y0 + h/2 k2), k4 = f(t + h, y0 + h k3),
//             y1 = y0 + h/6 (k1 + 2 k2 + 2 k3 + k4)                   order 4
// Walls are applied after the step from y0 (collide_range, world_impl.h).
//
// The result is the one of the Witkin-Baraff solver loop over World's interface (get_state,
// then per stage set_state and derivative into a 6n-vector k, y_s = y0 + c h k element by
// element, the weighted sum (((k1 + 2 k2) + 2 k3) + k4) last), bit for bit: every stage
// evaluates the same force function (total_force in force_set.h) on the same stage state with
// the same spring force, and every element sees the same operations in the same order. What
// the loop spends on copying y in and out of the store, it does not:
// - without springs every particle is independent, so each particle's stages run in registers
//   in a single pass over the particles;
// - with springs a stage needs every particle's stage position first, so there is one pass a
//   stage: the springs accumulate into f from the stage state, then one loop computes each
//   particle's f and k and writes its next stage state (in im.yt, in place) and, for RK4, the
//   running sum k1 + 2 k2 + 2 k3 (in im.k1). The last stage writes y1 into the store.
// Either way f is left holding the force of the last stage, as derivative() leaves it.
//
// Each scheme's kernels (16 force combinations x springs x walls, in two precisions) are
// instantiated in a translation unit of their own, world_generic_{euler,midpoint,rk4}.cpp: in
// one unit they were the build's longest compile; split, they build in parallel.
// world_generic.cpp dispatches to them.
#pragma once

#include <algorithm>
#include <span>

#include "engine/physics/world_impl.h"

namespace gust::detail::generic {

template <typename T>
using Impl = typename World<T>::Impl;

/// Particles a block of the wall stage (step_independent), as in the fused kernels.
constexpr std::size_t kBlock = 128;

/// Six arrays of n: positions x, y, z and velocities vx, vy, vz (the blocks of a 6n-vector, or
/// the store's arrays).
template <typename T>
struct StateArrays {
    T* a[6];

    Vec3<T> pos(std::size_t i) const { return {a[0][i], a[1][i], a[2][i]}; }
    Vec3<T> vel(std::size_t i) const { return {a[3][i], a[4][i], a[5][i]}; }
    void set(std::size_t i, const Vec3<T>& x, const Vec3<T>& v) const {
        a[0][i] = x.x, a[1][i] = x.y, a[2][i] = x.z;
        a[3][i] = v.x, a[4][i] = v.y, a[5][i] = v.z;
    }
};

template <typename T>
StateArrays<T> store_arrays(ParticleStore<T>& s) {
    return {{s.x.data(), s.y.data(), s.z.data(), s.vx.data(), s.vy.data(), s.vz.data()}};
}

template <typename T>
StateRef<T> state_ref(const StateArrays<T>& s) {
    return {s.a[0], s.a[1], s.a[2], s.a[3], s.a[4], s.a[5]};
}

/// The blocks of a 6n-vector of scratch.
template <typename T>
StateArrays<T> blocks(std::vector<T>& y, std::size_t n) {
    T* p = y.data();
    return {{p, p + n, p + 2 * n, p + 3 * n, p + 4 * n, p + 5 * n}};
}

/// The per-particle data every stage reads.
template <typename T>
struct Particle {
    T m;      // mass
    T inv_m;  // inverse mass (0: pinned)
    T q;      // charge (0 without a magnetic field)
};

/// dv/dt = f / m of one particle at (x, v), with the spring force f_spring already summed;
/// the force goes to f. As derivative(): f = total_force(...), then f * inv_mass per component.
template <bool G, bool D, bool M, bool F, typename T>
inline Vec3<T> acceleration(const ForceSet<T>& fs, const Particle<T>& p, const Vec3<T>& x,
                            const Vec3<T>& v, const Vec3<T>& f_spring, Vec3<T>& f) {
    f = total_force<G, D, M, F>(fs, x, v, p.m, p.q, f_spring);
    return {f.x * p.inv_m, f.y * p.inv_m, f.z * p.inv_m};
}

/// No springs: one pass, each particle's stages in registers. The spring force is +0, as
/// derivative() clears f to +0 and no spring adds to it (0 + -0 = +0 matters). With walls the
/// particles go in blocks of kBlock: the block's step-start state is kept in a stack buffer
/// and the walls are applied to the block after its (vectorised) step, so the force loop
/// stays branch-free and the walls cost no extra pass over memory.
template <Integrator I, bool G, bool D, bool M, bool F, bool Walls, typename T>
void step_independent(Impl<T>& im, ParticleStore<T>& s, T h) {
    const std::size_t n = s.count;
    const ForceSet<T>& fs = im.forces;
    const StateArrays<T> y = store_arrays(s);
    T* fx = s.fx.data();
    T* fy = s.fy.data();
    T* fz = s.fz.data();
    const T* mass = s.mass.data();
    const T* inv_mass = s.inv_mass.data();
    const T* charge = M ? s.charge.data() : nullptr;
    const Vec3<T> none{};
    const T half = h / T(2);
    const T sixth = h / T(6);
    const std::size_t block = Walls ? kBlock : n;
    for (std::size_t b = 0; b < n; b += block) {
        const std::size_t e = std::min(n, b + block);
        [[maybe_unused]] T start[Walls ? 6 : 1][Walls ? kBlock : 1];  // x0, v0 of the block
        GUST_IVDEP
        for (std::size_t i = b; i < e; ++i) {
            const Particle<T> p{mass[i], inv_mass[i], M ? charge[i] : T(0)};
            const Vec3<T> x0 = y.pos(i), v0 = y.vel(i);
            Vec3<T> f, x1, v1;
            if constexpr (I == Integrator::Euler) {
                const Vec3<T> a0 = acceleration<G, D, M, F>(fs, p, x0, v0, none, f);
                x1 = x0 + h * v0;
                v1 = v0 + h * a0;
            } else if constexpr (I == Integrator::Midpoint) {
                const Vec3<T> a0 = acceleration<G, D, M, F>(fs, p, x0, v0, none, f);
                const Vec3<T> xm = x0 + half * v0, vm = v0 + half * a0;
                const Vec3<T> am = acceleration<G, D, M, F>(fs, p, xm, vm, none, f);
                x1 = x0 + h * vm;
                v1 = v0 + h * am;
            } else {
                // k_s = (v_s, a_s): the position part of each k is the stage velocity.
                const Vec3<T> a1 = acceleration<G, D, M, F>(fs, p, x0, v0, none, f);
                const Vec3<T> x2 = x0 + half * v0, v2 = v0 + half * a1;
                const Vec3<T> a2 = acceleration<G, D, M, F>(fs, p, x2, v2, none, f);
                const Vec3<T> x3 = x0 + half * v2, v3 = v0 + half * a2;
                const Vec3<T> a3 = acceleration<G, D, M, F>(fs, p, x3, v3, none, f);
                const Vec3<T> x4 = x0 + h * v3, v4 = v0 + h * a3;
                const Vec3<T> a4 = acceleration<G, D, M, F>(fs, p, x4, v4, none, f);
                x1 = x0 + sixth * (v0 + T(2) * v2 + T(2) * v3 + v4);
                v1 = v0 + sixth * (a1 + T(2) * a2 + T(2) * a3 + a4);
            }
            if constexpr (Walls) {
                const std::size_t j = i - b;
                start[0][j] = x0.x, start[1][j] = x0.y, start[2][j] = x0.z;
                start[3][j] = v0.x, start[4][j] = v0.y, start[5][j] = v0.z;
            }
            y.set(i, x1, v1);
            fx[i] = f.x, fy[i] = f.y, fz[i] = f.z;
        }
        if constexpr (Walls) {
            collide_range<T>(
                im.planes, im.tolerances, h, state_ref(y), b, e,
                StartState<T>{start[0], start[1], start[2], start[3], start[4], start[5]},
                [&](std::size_t i) { return inv_mass[i] == T(0); }, [](std::size_t) {},
                im.impact_logs);
        }
    }
}

/// One stage with springs at the stage state st: the springs add into f (+0 everywhere), then
/// for each particle completes f with total_force and calls fn(i, x_s, v_s, a_s) with the
/// stage state and dv/dt; fn may overwrite particle i of st. The first stage clears f first
/// (it holds the last step's forces); the last one leaves each particle's force in f. The
/// others store +0 there instead: the clearing the next stage needs, without a pass of its own.
template <bool First, bool Last, bool G, bool D, bool M, bool F, typename T, typename Fn>
void spring_stage(Impl<T>& im, ParticleStore<T>& s, const StateArrays<T>& st, Fn&& fn) {
    const std::size_t n = s.count;
    const ForceSet<T>& fs = im.forces;
    T* fx = s.fx.data();
    T* fy = s.fy.data();
    T* fz = s.fz.data();
    const T* mass = s.mass.data();
    const T* inv_mass = s.inv_mass.data();
    const T* charge = M ? s.charge.data() : nullptr;
    if constexpr (First) {
        std::fill_n(fx, n, T(0));
        std::fill_n(fy, n, T(0));
        std::fill_n(fz, n, T(0));
    }
    im.springs.accumulate(st.a[0], st.a[1], st.a[2], st.a[3], st.a[4], st.a[5], fx, fy, fz);
    GUST_IVDEP
    for (std::size_t i = 0; i < n; ++i) {
        const Particle<T> p{mass[i], inv_mass[i], M ? charge[i] : T(0)};
        const Vec3<T> x = st.pos(i), v = st.vel(i);
        Vec3<T> f;
        const Vec3<T> a = acceleration<G, D, M, F>(fs, p, x, v, Vec3<T>{fx[i], fy[i], fz[i]}, f);
        if constexpr (Last)
            fx[i] = f.x, fy[i] = f.y, fz[i] = f.z;
        else
            fx[i] = fy[i] = fz[i] = T(0);
        fn(i, x, v, a);
    }
}

/// With springs: one spring_stage a stage. y0 stays in the store until the last stage writes
/// y1 over it; the stage states go to im.yt, RK4's running sum of the k to im.k1.
template <Integrator I, bool G, bool D, bool M, bool F, bool Walls, typename T>
void step_coupled(Impl<T>& im, ParticleStore<T>& s, T h) {
    const std::size_t n = s.count;
    const StateArrays<T> y = store_arrays(s);
    const StateArrays<T> yt = blocks(im.yt, n);
    const T* inv_mass = s.inv_mass.data();
    const T half = h / T(2);
    // The last stage: y1 = y0 + c k element by element, into the store; with walls into im.yt
    // (particle i's stage state is read by then), and the walls take it from y0 to the store.
    auto finish = [&](std::size_t i, const Vec3<T>& x1, const Vec3<T>& v1) {
        if constexpr (Walls)
            yt.set(i, x1, v1);
        else
            y.set(i, x1, v1);
    };
    if constexpr (I == Integrator::Euler) {
        spring_stage<true, true, G, D, M, F>(
            im, s, y, [&](std::size_t i, const Vec3<T>& x0, const Vec3<T>& v0, const Vec3<T>& a0) {
                finish(i, x0 + h * v0, v0 + h * a0);
            });
    } else if constexpr (I == Integrator::Midpoint) {
        spring_stage<true, false, G, D, M, F>(
            im, s, y, [&](std::size_t i, const Vec3<T>& x0, const Vec3<T>& v0, const Vec3<T>& a0) {
                yt.set(i, x0 + half * v0, v0 + half * a0);
            });
        spring_stage<false, true, G, D, M, F>(
            im, s, yt, [&](std::size_t i, const Vec3<T>&, const Vec3<T>& vm, const Vec3<T>& am) {
                finish(i, y.pos(i) + h * vm, y.vel(i) + h * am);
            });
    } else {
        // sum holds k1, then k1 + 2 k2, then k1 + 2 k2 + 2 k3: the order of the weighted sum.
        const StateArrays<T> sum = blocks(im.k1, n);
        const T sixth = h / T(6);
        spring_stage<true, false, G, D, M, F>(
            im, s, y, [&](std::size_t i, const Vec3<T>& x0, const Vec3<T>& v0, const Vec3<T>& a1) {
                sum.set(i, v0, a1);
                yt.set(i, x0 + half * v0, v0 + half * a1);
            });
        spring_stage<false, false, G, D, M, F>(
            im, s, yt, [&](std::size_t i, const Vec3<T>&, const Vec3<T>& v2, const Vec3<T>& a2) {
                sum.set(i, sum.pos(i) + T(2) * v2, sum.vel(i) + T(2) * a2);
                yt.set(i, y.pos(i) + half * v2, y.vel(i) + half * a2);
            });
        spring_stage<false, false, G, D, M, F>(
            im, s, yt, [&](std::size_t i, const Vec3<T>&, const Vec3<T>& v3, const Vec3<T>& a3) {
                sum.set(i, sum.pos(i) + T(2) * v3, sum.vel(i) + T(2) * a3);
                yt.set(i, y.pos(i) + h * v3, y.vel(i) + h * a3);
            });
        spring_stage<false, true, G, D, M, F>(
            im, s, yt, [&](std::size_t i, const Vec3<T>&, const Vec3<T>& v4, const Vec3<T>& a4) {
                finish(i, y.pos(i) + sixth * (sum.pos(i) + v4),
                       y.vel(i) + sixth * (sum.vel(i) + a4));
            });
    }
    if constexpr (Walls) {
        // y1 is in im.yt, y0 still in the store: the walls take it from y0, then y1 goes in.
        collide_range<T>(
            im.planes, im.tolerances, h, state_ref(yt), 0, n,
            StartState<T>{y.a[0], y.a[1], y.a[2], y.a[3], y.a[4], y.a[5]},
            [&](std::size_t i) { return inv_mass[i] == T(0); }, [](std::size_t) {}, im.impact_logs);
        for (int k = 0; k < 6; ++k)
            std::copy_n(yt.a[k], n, y.a[k]);
    }
}

/// One step of scheme I: the kernel for the scene's terms, springs and walls.
template <Integrator I, typename T>
void step_scheme(Impl<T>& im, ParticleStore<T>& s, T h) {
    const bool walls = !im.planes.empty();
    const bool springs = im.springs.size() != 0;
    dispatch_terms(im.terms, [&]<bool G, bool D, bool M, bool F>() {
        if (springs) {
            if (walls)
                step_coupled<I, G, D, M, F, true>(im, s, h);
            else
                step_coupled<I, G, D, M, F, false>(im, s, h);
        } else {
            if (walls)
                step_independent<I, G, D, M, F, true>(im, s, h);
            else
                step_independent<I, G, D, M, F, false>(im, s, h);
        }
    });
}

#define GUST_GENERIC_SCHEME(I, T) void step_scheme<I, T>(Impl<T>&, ParticleStore<T>&, T)
extern template GUST_GENERIC_SCHEME(Integrator::Euler, float);
extern template GUST_GENERIC_SCHEME(Integrator::Euler, double);
extern template GUST_GENERIC_SCHEME(Integrator::Midpoint, float);
extern template GUST_GENERIC_SCHEME(Integrator::Midpoint, double);
extern template GUST_GENERIC_SCHEME(Integrator::Rk4, float);
extern template GUST_GENERIC_SCHEME(Integrator::Rk4, double);

}  // namespace gust::detail::generic
