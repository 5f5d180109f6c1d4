// The generic integrators (world_generic.cpp) compute, without copying the state through the
// store, exactly what the textbook solver loop over World's public interface computes:
// get_state, then per stage set_state, derivative and y0 + c h k (Witkin and Baraff, section 5).
// This test runs that loop on one world and step() on another, and compares every step bitwise.
#include <vector>

#include "tests/physics/physics_test_support.h"

namespace gust::test {
namespace {

/// y = y0 + s k, element by element (the solver loop's axpy).
template <typename T>
void axpy(std::vector<T>& y, const std::vector<T>& y0, T s, const std::vector<T>& k) {
    for (std::size_t i = 0; i < y.size(); ++i)
        y[i] = y0[i] + s * k[i];
}

/// One step of the scheme over the solver interface.
template <typename T>
void solver_loop_step(World<T>& w, Integrator integrator, T h) {
    const std::size_t dim = w.dimension();
    std::vector<T> y0(dim), yt(dim), k1(dim), k2(dim), k3(dim), k4(dim);
    w.get_state(y0);
    w.derivative(k1);
    if (integrator == Integrator::Euler) {
        axpy(yt, y0, h, k1);
    } else if (integrator == Integrator::Midpoint) {
        axpy(yt, y0, h / T(2), k1);
        w.set_state(yt);
        w.derivative(k2);
        axpy(yt, y0, h, k2);
    } else {
        axpy(yt, y0, h / T(2), k1);
        w.set_state(yt);
        w.derivative(k2);
        axpy(yt, y0, h / T(2), k2);
        w.set_state(yt);
        w.derivative(k3);
        axpy(yt, y0, h, k3);
        w.set_state(yt);
        w.derivative(k4);
        const T sixth = h / T(6);
        for (std::size_t i = 0; i < dim; ++i)
            yt[i] = y0[i] + sixth * (k1[i] + T(2) * k2[i] + T(2) * k3[i] + k4[i]);
    }
    w.set_state(yt);
}

/// `count` particles on damped springs (two pinned), charged, under every per-particle force; no
/// walls (the solver loop has none) and no emitters. With `fields_only`, the forces are fields
/// alone (a tilted vortex, a tornado, turbulence): no gravity, drag or magnetic field.
WorldDesc everything(bool springs, int count, bool fields_only) {
    WorldDesc d;
    d.settings.dt = 1.0 / 120.0;
    for (int i = 0; i < count; ++i) {
        const double t = 0.37 * i;
        d.particles.push_back({{std::cos(t), 1.0 + 0.05 * (i % 40), std::sin(t)},
                               {0.3 * std::sin(2 * t), 0.1, -0.2 * std::cos(t)},
                               0.5 + 0.05 * (i % 40),
                               (i % 3 - 1) * 0.4,
                               springs && (i == 0 || i == count - 1)});
        if (springs && i > 0)
            d.springs.push_back({std::uint32_t(i - 1), std::uint32_t(i), 30.0, 0.2, -1.0});
    }
    TornadoDesc tornado;
    tornado.vortex.magnitude = 2.0;
    tornado.vortex.tightness = 1.3;
    tornado.vortex.core_radius = 0.3;
    tornado.vortex.coupling = 1.5;
    tornado.lift = 1.0;
    tornado.inflow = 0.5;
    d.forces = {GravityDesc{}, DragDesc{0.05}, MagneticDesc{{0.2, 0.0, 1.5}}, tornado,
                AttractorDesc{{0.0, 1.0, 0.0}, 0.8, 0.2}};
    if (fields_only) {
        const VortexDesc tilted{{0.2, 0.0, -0.1}, {0.3, 1.0, 0.2}, 1.2, 1.0, 0.2, 0.8};
        d.forces = {tilted, tornado, TurbulenceDesc{0.5, 1.0, 0.8, 0.0, 2}};
    }
    return d;
}

}  // namespace

TEMPLATE_TEST_CASE("euler, midpoint and rk4 are bitwise the solver loop over the interface",
                   "[recurrence][solver]", float, double) {
    const FpTrapGuard traps;
    // 40 particles: less than a block of the kernels with fields (128); 300: two and a part.
    for (const auto& [count, fields_only] : {std::pair{40, false}, {300, false}, {300, true}}) {
        for (const bool springs : {false, true}) {
            for (Integrator integ : {Integrator::Euler, Integrator::Midpoint, Integrator::Rk4}) {
                INFO(name_of(integ) << (springs ? ", springs" : ", no springs") << ", " << count
                                    << (fields_only ? " particles, fields only" : " particles"));
                WorldDesc d = everything(springs, count, fields_only);
                d.settings.integrator = integ;
                World<TestType> stepped = World<TestType>::create(d).value();
                World<TestType> looped = World<TestType>::create(d).value();
                const TestType h = TestType(d.settings.dt);
                for (int k = 0; k < 300; ++k) {
                    REQUIRE(stepped.step() == StepStatus::Ok);
                    solver_loop_step(looped, integ, h);
                    const ParticleStore<TestType>& a = stepped.particles();
                    const ParticleStore<TestType>& b = looped.particles();
                    bool same = true;
                    for (std::size_t i = 0; i < a.size(); ++i) {
                        same &= a.x[i] == b.x[i] && a.y[i] == b.y[i] && a.z[i] == b.z[i] &&
                                a.vx[i] == b.vx[i] && a.vy[i] == b.vy[i] && a.vz[i] == b.vz[i];
                    }
                    INFO("step " << k + 1);
                    REQUIRE(same);
                }
            }
        }
    }
}

}  // namespace gust::test
