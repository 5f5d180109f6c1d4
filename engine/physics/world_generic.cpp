// Explicit Euler, explicit midpoint and classical RK4 over the Witkin-Baraff solver interface:
// they see only dimension / get_state / set_state / derivative, as in the course notes
// (section 5, "Solver interface"). State y = (x, v) in six SoA blocks, y' = (v, f/m).
//   euler     y1 = y0 + h f(t, y0)                                    order 1
//   midpoint  y1 = y0 + h f(t + h/2, y0 + (h/2) f(t, y0))             order 2
//   rk4       k1 = f(t, y0), k2 = f(t + h/2, y0 + h/2 k1),
//             k3 = f(t + h/2, y0 + h/2 k2), k4 = f(t + h, y0 + h k3),
//             y1 = y0 + h/6 (k1 + 2 k2 + 2 k3 + k4)                   order 4
// Walls are applied after the step (plane_collision.h) from y0.
#include "engine/physics/world_impl.h"

namespace gust::detail {
namespace {

template <typename T>
void axpy(std::span<T> out, std::span<const T> y, T s, std::span<const T> k) {
    for (std::size_t i = 0; i < out.size(); ++i)
        out[i] = y[i] + s * k[i];
}

}  // namespace

template <typename T>
void collide_after_step(typename World<T>::Impl& im, ParticleStore<T>& s, T h,
                        const std::vector<T>& y0) {
    const std::size_t n = s.count;
    const std::span<const Plane<T>> planes(im.planes);
    for (std::size_t i = 0; i < n; ++i) {
        if (s.inv_mass[i] == T(0))
            continue;
        const Vec3<T> x0{y0[i], y0[n + i], y0[2 * n + i]};
        const Vec3<T> v0{y0[3 * n + i], y0[4 * n + i], y0[5 * n + i]};
        Vec3<T> x{s.x[i], s.y[i], s.z[i]};
        Vec3<T> v{s.vx[i], s.vy[i], s.vz[i]};
        if (collide(planes, im.tolerances, h, x0, v0, x, v)) {
            s.x[i] = x.x, s.y[i] = x.y, s.z[i] = x.z;
            s.vx[i] = v.x, s.vy[i] = v.y, s.vz[i] = v.z;
        }
    }
}

template <typename T>
void integrate_generic(World<T>& world, typename World<T>::Impl& im, ParticleStore<T>& store,
                       Integrator integrator, double t) {
    const std::size_t dim = world.dimension();
    const T h = T(im.dt);
    const std::span<T> y0(im.y0.data(), dim);
    const std::span<T> yt(im.yt.data(), dim);
    const std::span<T> k1(im.k1.data(), dim);
    world.get_state(y0);
    world.set_stage_time(t);
    world.derivative(k1);
    switch (integrator) {
        case Integrator::Euler:
            axpy<T>(yt, y0, h, k1);
            break;
        case Integrator::Midpoint:
            axpy<T>(yt, y0, h / T(2), k1);
            world.set_state(yt);
            world.set_stage_time(t + 0.5 * im.dt);
            world.derivative(k1);
            axpy<T>(yt, y0, h, k1);
            break;
        case Integrator::Rk4: {
            const std::span<T> k2(im.k2.data(), dim), k3(im.k3.data(), dim), k4(im.k4.data(), dim);
            axpy<T>(yt, y0, h / T(2), k1);
            world.set_state(yt);
            world.set_stage_time(t + 0.5 * im.dt);
            world.derivative(k2);
            axpy<T>(yt, y0, h / T(2), k2);
            world.set_state(yt);
            world.derivative(k3);
            axpy<T>(yt, y0, h, k3);
            world.set_state(yt);
            world.set_stage_time(t + im.dt);
            world.derivative(k4);
            const T sixth = h / T(6);
            for (std::size_t i = 0; i < dim; ++i) {
                yt[i] = y0[i] + sixth * (k1[i] + T(2) * k2[i] + T(2) * k3[i] + k4[i]);
            }
            break;
        }
        default:
            break;
    }
    world.set_state(yt);
    if (!im.planes.empty())
        collide_after_step<T>(im, store, h, im.y0);
}

template void integrate_generic<float>(World<float>&, World<float>::Impl&, ParticleStore<float>&,
                                       Integrator, double);
template void integrate_generic<double>(World<double>&, World<double>::Impl&,
                                        ParticleStore<double>&, Integrator, double);
template void collide_after_step<float>(World<float>::Impl&, ParticleStore<float>&, float,
                                        const std::vector<float>&);
template void collide_after_step<double>(World<double>::Impl&, ParticleStore<double>&, double,
                                         const std::vector<double>&);

}  // namespace gust::detail
