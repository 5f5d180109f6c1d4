// Implicit Euler after Baraff and Witkin, "Large Steps in Cloth Simulation" (SIGGRAPH 1998),
// section 3: one Newton step of backward Euler,
//   (M - h D - h^2 K) dv = h (f0 + h K v0),   v1 = v0 + dv,   x1 = x0 + h v1,
// with D = df/dv and K = df/dx. Both are applied matrix-free: per particle the linear damping
// -c I, per spring the damping block -k_d d d^T and the elastic block
//   K_s = -k_s [ max(0, 1 - r/L) (I - d d^T) + d d^T ]   (d = dx/L),
// whose transverse term is clamped at zero under compression so that A = M - hD - h^2K stays
// symmetric positive definite (Choi and Ko, "Stable but responsive cloth", SIGGRAPH 2002).
// A is solved by conjugate gradients with a Jacobi preconditioner; pinned particles are
// filtered out of the system (their dv is zero). The magnetic force (skew-symmetric in v) and
// the fields' position dependence are explicit, in f0. First order; A-stable, so any w h is
// stable, and the step dissipates energy on springs and drag.
#include <cmath>
#include <limits>

#include "engine/physics/world_impl.h"

namespace gust::detail {
namespace {

template <typename T>
struct Vec3Array {
    T* x;
    T* y;
    T* z;
    Vec3<T> get(std::size_t i) const { return {x[i], y[i], z[i]}; }
    void set(std::size_t i, const Vec3<T>& v) const { x[i] = v.x, y[i] = v.y, z[i] = v.z; }
    void add(std::size_t i, const Vec3<T>& v) const { x[i] += v.x, y[i] += v.y, z[i] += v.z; }
};

template <typename T>
Vec3Array<T> slice(AlignedVector<T>& a, std::size_t n) {
    return {a.data(), a.data() + n, a.data() + 2 * n};
}

template <typename T>
T dot3(std::size_t n, const AlignedVector<T>& a, const AlignedVector<T>& b) {
    double s = 0.0;  // accumulated in double: CG's inner products decide its convergence
    for (std::size_t i = 0; i < 3 * n; ++i)
        s += double(a[i]) * double(b[i]);
    return T(s);
}

}  // namespace

template <typename T>
void integrate_implicit(typename World<T>::Impl& im, ParticleStore<T>& s,
                        const WorldSettings& settings, double) {
    const std::size_t n = s.count;
    const T h = T(settings.dt);
    const ForceSet<T>& fs = im.forces;
    const SpringSet<T>& springs = im.springs;

    if (im.walls.any()) {
        copy_state<T>(state_of(s), 0, n, start_view<T>(im), 0);
    }

    // f0 = f(x0, v0), into the force accumulators.
    std::fill_n(s.fx.data(), n, T(0));
    std::fill_n(s.fy.data(), n, T(0));
    std::fill_n(s.fz.data(), n, T(0));
    springs.accumulate(s.x.data(), s.y.data(), s.z.data(), s.vx.data(), s.vy.data(), s.vz.data(),
                       s.fx.data(), s.fy.data(), s.fz.data());
    AlignedVector<T>& damping = im.cg_damping;
    dispatch_terms(im.terms, [&]<bool G, bool D, bool M, bool F>() {
        for (std::size_t i = 0; i < n; ++i) {
            const Vec3<T> x{s.x[i], s.y[i], s.z[i]};
            const Vec3<T> v{s.vx[i], s.vy[i], s.vz[i]};
            const T q = M ? s.charge[i] : T(0);
            const Vec3<T> f =
                total_force<G, D, M, F>(fs, x, v, s.mass[i], q, Vec3<T>{s.fx[i], s.fy[i], s.fz[i]});
            s.fx[i] = f.x, s.fy[i] = f.y, s.fz[i] = f.z;
            damping[i] = linear_damping<D, F>(fs, s.mass[i]);
        }
    });

    // Spring Jacobians at x0 (the scratch holds them for the whole solve).
    std::vector<SpringJacobian<T>>& jac = im.jacobians;
    for (std::size_t k = 0; k < springs.size(); ++k) {
        const std::uint32_t i = springs.a[k], j = springs.b[k];
        const Vec3<T> dx{s.x[i] - s.x[j], s.y[i] - s.y[j], s.z[i] - s.z[j]};
        const T len = length(dx);
        if (len == T(0)) {
            jac[k] = {};
            continue;
        }
        jac[k].d = dx * (T(1) / len);
        jac[k].alpha = springs.stiffness[k] * std::max(T(0), T(1) - springs.rest[k] / len);
    }

    const Vec3Array<T> x_out = slice(im.cg_x, n), b = slice(im.cg_b, n), p = slice(im.cg_p, n),
                       q = slice(im.cg_q, n);
    const T hh = h * h;

    // y = K u (elastic) and y = D_s u (spring damping), accumulated with weights: y += wk K u +
    // wd D_s u, over the springs.
    auto spring_product = [&](const Vec3Array<T>& u, const Vec3Array<T>& y, T wk, T wd) {
        for (std::size_t k = 0; k < springs.size(); ++k) {
            const std::uint32_t i = springs.a[k], j = springs.b[k];
            const Vec3<T>& d = jac[k].d;
            const Vec3<T> du = u.get(i) - u.get(j);
            const T along = dot(d, du);
            const Vec3<T> k_du =
                -(jac[k].alpha * (du - along * d) + (springs.stiffness[k] * along) * d);
            const Vec3<T> d_du = (-springs.damping[k] * along) * d;
            const Vec3<T> out = wk * k_du + wd * d_du;
            y.add(i, out);
            y.add(j, -out);
        }
    };
    auto free = [&](std::size_t i) { return s.inv_mass[i] != T(0); };

    // Right-hand side b = h (f0 + h K v0), filtered.
    const Vec3Array<T> v0{s.vx.data(), s.vy.data(), s.vz.data()};
    for (std::size_t i = 0; i < n; ++i)
        b.set(i, Vec3<T>{s.fx[i], s.fy[i], s.fz[i]});
    spring_product(v0, b, h, T(0));
    for (std::size_t i = 0; i < n; ++i)
        b.set(i, free(i) ? h * b.get(i) : Vec3<T>{});

    // A u = M u + h c u - h D_s u - h^2 K u, filtered.
    auto apply = [&](const Vec3Array<T>& u, const Vec3Array<T>& y) {
        for (std::size_t i = 0; i < n; ++i)
            y.set(i, (s.mass[i] + h * damping[i]) * u.get(i));
        spring_product(u, y, -hh, -h);
        for (std::size_t i = 0; i < n; ++i) {
            if (!free(i))
                y.set(i, Vec3<T>{});
        }
    };

    // Jacobi preconditioner: the diagonal of A (inverse kept in diag).
    AlignedVector<T>& diag = im.cg_diag;
    {
        for (std::size_t i = 0; i < n; ++i) {
            const T base = s.mass[i] + h * damping[i];
            diag[i] = diag[n + i] = diag[2 * n + i] = base;
        }
        for (std::size_t k = 0; k < springs.size(); ++k) {
            const Vec3<T>& d = jac[k].d;
            const T ks = springs.stiffness[k], kd = springs.damping[k], al = jac[k].alpha;
            const Vec3<T> dd{d.x * d.x, d.y * d.y, d.z * d.z};
            const Vec3<T> add{hh * (al * (1 - dd.x) + ks * dd.x) + h * kd * dd.x,
                              hh * (al * (1 - dd.y) + ks * dd.y) + h * kd * dd.y,
                              hh * (al * (1 - dd.z) + ks * dd.z) + h * kd * dd.z};
            for (std::uint32_t idx : {springs.a[k], springs.b[k]}) {
                diag[idx] += add.x;
                diag[n + idx] += add.y;
                diag[2 * n + idx] += add.z;
            }
        }
        for (std::size_t i = 0; i < 3 * n; ++i)
            diag[i] = diag[i] > T(0) ? T(1) / diag[i] : T(0);
    }

    // Preconditioned conjugate gradients from dv = 0.
    std::fill_n(im.cg_x.data(), 3 * n, T(0));
    std::copy_n(im.cg_b.data(), 3 * n, im.cg_r.data());
    for (std::size_t i = 0; i < 3 * n; ++i)
        im.cg_z[i] = diag[i] * im.cg_r[i];
    std::copy_n(im.cg_z.data(), 3 * n, im.cg_p.data());
    T rz = dot3(n, im.cg_r, im.cg_z);
    const T tol = std::max(T(settings.cg_tolerance), T(8) * std::numeric_limits<T>::epsilon());
    const T target = tol * tol * dot3(n, im.cg_b, im.cg_b);
    for (int it = 0; it < settings.cg_max_iterations; ++it) {
        // Converged; or r . M^-1 r underflowed (denormals are flushed), which also means
        // converged, and would make beta 0 / 0.
        if (dot3(n, im.cg_r, im.cg_r) <= target || !(rz > T(0)))
            break;
        apply(p, q);
        const T pq = dot3(n, im.cg_p, im.cg_q);
        if (!(pq > T(0)))
            break;
        const T alpha = rz / pq;
        for (std::size_t i = 0; i < 3 * n; ++i) {
            im.cg_x[i] += alpha * im.cg_p[i];
            im.cg_r[i] -= alpha * im.cg_q[i];
            im.cg_z[i] = diag[i] * im.cg_r[i];
        }
        const T rz_new = dot3(n, im.cg_r, im.cg_z);
        const T beta = rz_new / rz;
        rz = rz_new;
        for (std::size_t i = 0; i < 3 * n; ++i)
            im.cg_p[i] = im.cg_z[i] + beta * im.cg_p[i];
    }

    for (std::size_t i = 0; i < n; ++i) {
        const Vec3<T> v1 = v0.get(i) + x_out.get(i);
        s.vx[i] = v1.x, s.vy[i] = v1.y, s.vz[i] = v1.z;
        s.x[i] += h * v1.x;
        s.y[i] += h * v1.y;
        s.z[i] += h * v1.z;
    }

    if (im.walls.any()) {
        collide_range<T>(
            im.walls, h, state_of(s), 0, n, start_view<T>(im),
            [&](std::size_t i) { return !free(i); }, [](std::size_t) {}, im.impact_logs);
    }
    im.accel_valid = 0;
}

template void integrate_implicit<float>(World<float>::Impl&, ParticleStore<float>&,
                                        const WorldSettings&, double);
template void integrate_implicit<double>(World<double>::Impl&, ParticleStore<double>&,
                                         const WorldSettings&, double);

}  // namespace gust::detail
