// The fused kernels: symplectic Euler, velocity Verlet and Boris. They update the SoA arrays
// in place, particle by particle, and never build 6n-vectors. Without springs each is a single
// pass over the particles in blocks of kBlock; the block's step-start state stays in a small
// stack buffer for the wall stage, so walls cost no extra pass over memory. With springs the
// spring forces need every particle's position first, so the kernels run in passes.
//
// Notation: h the step, a = f/m, f = f_pos(x) + f_spring(x, v) + f_lin(v) (force_set.h),
// c the velocity-linear damping, W = (q/m) B.
#include <array>
#include <cmath>

#include "engine/physics/world_impl.h"

namespace gust::detail {
namespace {

constexpr std::size_t kBlock = 128;

// GCC does not honour __restrict on the members of Arrays<T>, so it assumes the arrays may
// alias and keeps the kernels scalar; the pragma asserts that iterations are independent
// (each writes only its own particle). Element-wise, so the results are the same bits.
#if defined(__GNUC__) && !defined(__clang__)
#define GUST_IVDEP _Pragma("GCC ivdep")
#elif defined(__clang__)
#define GUST_IVDEP _Pragma("clang loop vectorize(assume_safety)")
#else
#define GUST_IVDEP
#endif

template <typename T>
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

    Vec3<T> pos(std::size_t i) const { return {x[i], y[i], z[i]}; }
    Vec3<T> vel(std::size_t i) const { return {vx[i], vy[i], vz[i]}; }
    Vec3<T> force(std::size_t i) const { return {fx[i], fy[i], fz[i]}; }
    void set_pos(std::size_t i, const Vec3<T>& p) const { x[i] = p.x, y[i] = p.y, z[i] = p.z; }
    void set_vel(std::size_t i, const Vec3<T>& v) const { vx[i] = v.x, vy[i] = v.y, vz[i] = v.z; }
    void set_force(std::size_t i, const Vec3<T>& f) const { fx[i] = f.x, fy[i] = f.y, fz[i] = f.z; }
};

template <typename T>
Arrays<T> arrays_of(ParticleStore<T>& s) {
    return {s.x.data(),        s.y.data(),    s.z.data(),
            s.vx.data(),       s.vy.data(),   s.vz.data(),
            s.fx.data(),       s.fy.data(),   s.fz.data(),
            s.inv_mass.data(), s.mass.data(), s.has_charge() ? s.charge.data() : nullptr};
}

/// The step-start state of a range of particles, for the wall stage.
template <typename T>
struct StartState {
    const T* x;
    const T* y;
    const T* z;
    const T* vx;
    const T* vy;
    const T* vz;
};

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

/// f_lin(v) added to the position (and spring) part, in total_force's order of operations.
template <bool D, bool M, bool F, typename T>
inline Vec3<T> add_linear(Vec3<T> f, T c, const Vec3<T>& v, T q, const Vec3<T>& field) {
    if constexpr (D || F)
        f -= c * v;
    if constexpr (M)
        f += q * cross(v, field);
    return f;
}

/// The implicit half-kick v1 = r + (h/2) (c' v1 + v1 x W) with c' = -c/m: exact 3x3 solve.
template <bool D, bool M, bool F, typename T>
inline Vec3<T> implicit_half_kick(T half_h, T inv_m, T c, T q, const Vec3<T>& field,
                                  const Vec3<T>& r) {
    if constexpr (M) {
        return solve_damped_rotation(T(1) + half_h * inv_m * c, (half_h * inv_m * q) * field, r);
    } else if constexpr (D || F) {
        return r * (T(1) / (T(1) + half_h * inv_m * c));
    } else {
        return r;
    }
}

/// Walls for the particles [begin, end) against their step-start state (indexed from begin).
/// Returns the indices changed through `changed` (a callback), so a kernel can refresh caches.
template <typename T, typename OnChange>
void walls(typename World<T>::Impl& im, const Arrays<T>& a, T h, std::size_t begin, std::size_t end,
           const StartState<T>& s0, OnChange&& on_change) {
    const std::span<const Plane<T>> planes(im.planes);
    for (std::size_t i = begin; i < end; ++i) {
        if (a.inv_mass[i] == T(0))
            continue;
        const std::size_t k = i - begin;
        // Cheap rejection: far from every wall at both ends of the step.
        bool near = false;
        const Vec3<T> x1 = a.pos(i);
        const Vec3<T> x0{s0.x[k], s0.y[k], s0.z[k]};
        for (const Plane<T>& p : planes) {
            const T eps = contact_distance(p, x1, im.tolerances.distance);
            near |= signed_distance(p, x1) < eps || signed_distance(p, x0) < eps;
        }
        if (!near)
            continue;
        Vec3<T> x = x1;
        Vec3<T> v = a.vel(i);
        if (collide(planes, im.tolerances, h, x0, Vec3<T>{s0.vx[k], s0.vy[k], s0.vz[k]}, x, v)) {
            a.set_pos(i, x);
            a.set_vel(i, v);
            on_change(i);
        }
    }
}

/// A block-local copy of the step-start state.
template <typename T>
struct BlockStart {
    std::array<T, kBlock> x, y, z, vx, vy, vz;
    void save(const Arrays<T>& a, std::size_t begin, std::size_t end) {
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

template <typename T>
void save_start(typename World<T>::Impl& im, const Arrays<T>& a, std::size_t n) {
    std::copy_n(a.x, n, im.px0.data());
    std::copy_n(a.y, n, im.py0.data());
    std::copy_n(a.z, n, im.pz0.data());
    std::copy_n(a.vx, n, im.pvx0.data());
    std::copy_n(a.vy, n, im.pvy0.data());
    std::copy_n(a.vz, n, im.pvz0.data());
}

template <typename T>
StartState<T> saved_start(const typename World<T>::Impl& im) {
    return {im.px0.data(),  im.py0.data(),  im.pz0.data(),
            im.pvx0.data(), im.pvy0.data(), im.pvz0.data()};
}

// --- Symplectic Euler -------------------------------------------------------------------------
// v1 = v0 + h a(x0, v0);  x1 = x0 + h v1.  First order; symplectic for conservative forces;
// stable on an undamped oscillator for w h < 2 (docs/physics.md).
template <typename T, bool G, bool D, bool M, bool F>
void symplectic_euler(typename World<T>::Impl& im, ParticleStore<T>& s, T h) {
    const Arrays<T> a = arrays_of(s);
    const std::size_t n = s.count;
    const bool springs = im.springs.size() > 0;
    if (springs)
        spring_forces<T>(im, s, a.vx, a.vy, a.vz);
    const ForceSet<T>& fs = im.forces;
    BlockStart<T> start;
    for (std::size_t begin = 0; begin < n; begin += kBlock) {
        const std::size_t end = std::min(n, begin + kBlock);
        if (!im.planes.empty())
            start.save(a, begin, end);
        GUST_IVDEP  // the arrays never alias: lets GCC vectorise despite the struct of pointers
            for (std::size_t i = begin; i < end; ++i) {
            const Vec3<T> x = a.pos(i);
            const Vec3<T> v = a.vel(i);
            const T q = M ? a.charge[i] : T(0);
            const Vec3<T> fsp = springs ? spring_at<T>(im, i) : Vec3<T>{};
            const Vec3<T> f = total_force<G, D, M, F>(fs, x, v, a.mass[i], q, fsp);
            const Vec3<T> v1 = v + h * (f * a.inv_mass[i]);
            a.set_vel(i, v1);
            a.set_pos(i, x + h * v1);
        }
        if (!im.planes.empty())
            walls(im, a, h, begin, end, start.view(), [](std::size_t) {});
    }
}

// --- Velocity Verlet --------------------------------------------------------------------------
// v* = v0 + (h/2) a0;  x1 = x0 + h v*;  v1 = v* + (h/2) a(x1, v1);  a0 cached from the last step.
// The second half-kick is solved implicitly: exactly for the per-particle linear part (drag,
// field coupling, magnetic: a 3x3 solve), and for spring damping by two fixed-point passes
// (v1 to O(h^3) per step). Second order with velocity-dependent forces; symplectic and
// time-reversible for conservative ones; stable on an undamped oscillator for w h < 2. With
// constant forces it is the exact solution (Verlet, Phys. Rev. 159, 98 (1967); Swope et al.,
// J. Chem. Phys. 76, 637 (1982)).
template <typename T, bool G, bool D, bool M, bool F>
void refresh_acceleration(typename World<T>::Impl& im, ParticleStore<T>& s) {
    const Arrays<T> a = arrays_of(s);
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

template <typename T, bool G, bool D, bool M, bool F>
void verlet(typename World<T>::Impl& im, ParticleStore<T>& s, T h) {
    refresh_acceleration<T, G, D, M, F>(im, s);
    const Arrays<T> a = arrays_of(s);
    const std::size_t n = s.count;
    const ForceSet<T>& fs = im.forces;
    const T half_h = h / T(2);
    const bool walls_on = !im.planes.empty();

    // Acceleration at the corrected state of a particle a wall moved.
    auto recompute = [&](std::size_t i, const Vec3<T>& f_spring) {
        const T q = M ? a.charge[i] : T(0);
        const Vec3<T> f = total_force<G, D, M, F>(fs, a.pos(i), a.vel(i), a.mass[i], q, f_spring);
        a.set_force(i, f * a.inv_mass[i]);
    };

    if (im.springs.size() == 0) {
        BlockStart<T> start;
        for (std::size_t begin = 0; begin < n; begin += kBlock) {
            const std::size_t end = std::min(n, begin + kBlock);
            if (walls_on)
                start.save(a, begin, end);
            GUST_IVDEP  // the arrays never alias: lets GCC vectorise despite the struct of pointers
                for (std::size_t i = begin; i < end; ++i) {
                const T inv_m = a.inv_mass[i];
                const T m = a.mass[i];
                const T q = M ? a.charge[i] : T(0);
                const Vec3<T> v_half = a.vel(i) + half_h * a.force(i);
                const Vec3<T> x1 = a.pos(i) + h * v_half;
                const Vec3<T> fp = position_force<G, F>(fs, x1, m);
                const T c = linear_damping<D, F>(fs, m);
                const Vec3<T> v1 = implicit_half_kick<D, M, F>(half_h, inv_m, c, q, fs.magnetic,
                                                               v_half + (half_h * inv_m) * fp);
                a.set_pos(i, x1);
                a.set_vel(i, v1);
                a.set_force(i, add_linear<D, M, F>(fp, c, v1, q, fs.magnetic) * inv_m);
            }
            if (walls_on) {
                walls(im, a, h, begin, end, start.view(),
                      [&](std::size_t i) { recompute(i, Vec3<T>{}); });
            }
        }
        return;
    }

    // With springs: kick and drift everyone, then the spring forces at x1, then the second
    // half-kick (twice with damped springs: the damping is evaluated at v*, then at v1').
    if (walls_on)
        save_start(im, a, n);
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3<T> v_half = a.vel(i) + half_h * a.force(i);
        a.set_vel(i, v_half);
        a.set_pos(i, a.pos(i) + h * v_half);
    }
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
        for (std::size_t i = 0; i < n; ++i) {
            const Vec3<T> v1 = second_half(i).first;
            im.hx[i] = v1.x, im.hy[i] = v1.y, im.hz[i] = v1.z;
        }
        spring_forces<T>(im, s, im.hx.data(), im.hy.data(), im.hz.data());
    }
    for (std::size_t i = 0; i < n; ++i) {
        const auto [v1, acc] = second_half(i);
        a.set_vel(i, v1);
        a.set_force(i, acc);
    }
    if (walls_on) {
        walls(im, a, h, 0, n, saved_start<T>(im),
              [&](std::size_t i) { recompute(i, spring_at<T>(im, i)); });
    }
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

template <typename T, bool G, bool D, bool M, bool F>
void boris(typename World<T>::Impl& im, ParticleStore<T>& s, T h) {
    const Arrays<T> a = arrays_of(s);
    const std::size_t n = s.count;
    const ForceSet<T>& fs = im.forces;
    const T half_h = h / T(2);
    const bool walls_on = !im.planes.empty();
    // The kick without the magnetic term; D and F give the linear damping.
    auto first_kick = [&](std::size_t i, const Vec3<T>& fp, T c) {
        const T q = M ? a.charge[i] : T(0);
        const Vec3<T> v = a.vel(i);
        const Vec3<T> v_minus =
            v + (half_h * a.inv_mass[i]) * add_linear<D, false, F>(fp, c, v, q, fs.magnetic);
        if constexpr (M)
            return rotate_magnetic(v_minus, a.inv_mass[i], q, fs.magnetic, h);
        return v_minus;
    };
    auto second_kick = [&](std::size_t i, const Vec3<T>& v_plus, const Vec3<T>& fp, T c) {
        return implicit_half_kick<D, false, F>(half_h, a.inv_mass[i], c, T(0), fs.magnetic,
                                               v_plus + (half_h * a.inv_mass[i]) * fp);
    };

    if (im.springs.size() == 0) {
        BlockStart<T> start;
        for (std::size_t begin = 0; begin < n; begin += kBlock) {
            const std::size_t end = std::min(n, begin + kBlock);
            if (walls_on)
                start.save(a, begin, end);
            GUST_IVDEP  // the arrays never alias: lets GCC vectorise despite the struct of pointers
                for (std::size_t i = begin; i < end; ++i) {
                const T m = a.mass[i];
                const Vec3<T> x_half = a.pos(i) + half_h * a.vel(i);
                const Vec3<T> fp = position_force<G, F>(fs, x_half, m);
                const T c = linear_damping<D, F>(fs, m);
                a.set_pos(i, x_half);
                const Vec3<T> v_plus = first_kick(i, fp, c);
                const Vec3<T> v1 = second_kick(i, v_plus, fp, c);
                a.set_vel(i, v1);
                a.set_pos(i, x_half + half_h * v1);
            }
            if (walls_on)
                walls(im, a, h, begin, end, start.view(), [](std::size_t) {});
        }
        return;
    }

    // With springs: half drift, spring forces at x*, the kick (the damping of the second half
    // is evaluated at an explicit predictor of v1, which keeps the step second order).
    if (walls_on)
        save_start(im, a, n);
    for (std::size_t i = 0; i < n; ++i)
        a.set_pos(i, a.pos(i) + half_h * a.vel(i));
    spring_forces<T>(im, s, a.vx, a.vy, a.vz);
    for (std::size_t i = 0; i < n; ++i) {
        const T m = a.mass[i];
        const Vec3<T> fp = spring_at<T>(im, i) + position_force<G, F>(fs, a.pos(i), m);
        const T c = linear_damping<D, F>(fs, m);
        const Vec3<T> v_plus = first_kick(i, fp, c);
        a.set_vel(i, v_plus);
        if (im.springs.damped) {
            const Vec3<T> pred =
                v_plus + (half_h * a.inv_mass[i]) *
                             add_linear<D, false, F>(fp, c, v_plus, T(0), fs.magnetic);
            im.hx[i] = pred.x, im.hy[i] = pred.y, im.hz[i] = pred.z;
        }
    }
    if (im.springs.damped)
        spring_forces<T>(im, s, im.hx.data(), im.hy.data(), im.hz.data());
    for (std::size_t i = 0; i < n; ++i) {
        const T m = a.mass[i];
        const Vec3<T> fp = spring_at<T>(im, i) + position_force<G, F>(fs, a.pos(i), m);
        const T c = linear_damping<D, F>(fs, m);
        const Vec3<T> v1 = second_kick(i, a.vel(i), fp, c);
        a.set_vel(i, v1);
        a.set_pos(i, a.pos(i) + half_h * v1);
    }
    if (walls_on)
        walls(im, a, h, 0, n, saved_start<T>(im), [](std::size_t) {});
}

}  // namespace

template <typename T>
void integrate_fused(World<T>&, typename World<T>::Impl& im, ParticleStore<T>& store,
                     Integrator integrator, double) {
    const T dt = T(im.dt);
    dispatch_terms(im.terms, [&]<bool G, bool D, bool M, bool F>() {
        switch (integrator) {
            case Integrator::SymplecticEuler:
                symplectic_euler<T, G, D, M, F>(im, store, dt);
                break;
            case Integrator::Verlet:
                verlet<T, G, D, M, F>(im, store, dt);
                break;
            case Integrator::Boris:
                boris<T, G, D, M, F>(im, store, dt);
                break;
            default:
                break;
        }
    });
}

template void integrate_fused<float>(World<float>&, World<float>::Impl&, ParticleStore<float>&,
                                     Integrator, double);
template void integrate_fused<double>(World<double>&, World<double>::Impl&, ParticleStore<double>&,
                                      Integrator, double);

}  // namespace gust::detail
