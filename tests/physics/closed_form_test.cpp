// Closed-form solutions: a projectile with linear drag, a damped two-body spring with unequal
// masses, a charged particle's helix in a uniform magnetic field. (Bounces and friction are in
// wall_test.cpp.) The tolerances follow from each scheme's order: C h^p, with the constant
// measured once and a margin of about 3.
#include <cmath>
#include <iostream>
#include <numbers>

#include "tests/physics/physics_test_support.h"

namespace gust::test {

TEMPLATE_TEST_CASE("a projectile with gravity and linear drag follows the closed form",
                   "[closed_form]", float, double) {
    const FpTrapGuard traps;
    const double m = 0.5, k = 0.2, dt = 1e-3, duration = 2.0;
    const Vec3d x0{0.0, 1.0, 0.0}, v0{5.0, 8.0, 1.0}, g{0.0, -kG, 0.0};
    // v(t) = v_inf + (v0 - v_inf) e^(-k t / m), v_inf = m g / k;
    // x(t) = x0 + v_inf t + (v0 - v_inf) (m / k) (1 - e^(-k t / m)).
    auto exact = [&](double t) {
        const Vec3d vinf = (m / k) * g;
        const double e = std::exp(-k * t / m);
        return std::pair{x0 + t * vinf + ((m / k) * (1.0 - e)) * (v0 - vinf),
                         vinf + e * (v0 - vinf)};
    };
    const bool is_float = sizeof(TestType) == 4;
    struct Case {
        Integrator integ;
        double tolerance;  // m on positions, m/s on velocities: C h^p, C measured with margin 3
    };
    for (const Case c :
         {Case{Integrator::Auto, 5.0 * dt * dt}, Case{Integrator::Verlet, 5.0 * dt * dt},
          Case{Integrator::Boris, 5.0 * dt * dt}, Case{Integrator::Midpoint, 5.0 * dt * dt},
          Case{Integrator::Rk4, 1e-12}, Case{Integrator::Euler, 50.0 * dt},
          Case{Integrator::SymplecticEuler, 50.0 * dt},
          Case{Integrator::ImplicitEuler, 50.0 * dt}}) {
        WorldDesc d;
        d.settings.dt = dt;
        d.settings.integrator = c.integ;
        d.particles.push_back({x0, v0, m, 0.0, false});
        d.forces.push_back(GravityDesc{g});
        d.forces.push_back(DragDesc{k});
        World<TestType> world = World<TestType>::create(d).value();
        if (c.integ == Integrator::Auto)
            REQUIRE(world.plan().integrator == Integrator::Verlet);
        double worst = 0.0;
        for (int step = 1; step <= int(duration / dt); ++step) {
            REQUIRE(world.step() == StepStatus::Ok);
            const auto [x, v] = exact(step * dt);
            worst = std::max(
                {worst, distance(position_of(world, 0), x), distance(velocity_of(world, 0), v)});
        }
        INFO(name_of(c.integ) << ": largest error " << worst << ", allowed " << c.tolerance);
        if (!is_float)
            std::cout << "drag projectile, " << name_of(c.integ) << " at dt = " << dt
                      << ": largest error " << worst << "\n";
        // Float: rounding of 2000 steps of numbers near 10 (ulp 1e-6) bounds what is reachable.
        CHECK(worst <= (is_float ? std::max(c.tolerance, 2e-4) : c.tolerance));
    }
}

TEST_CASE("a damped spring between unequal masses oscillates about its moving centre of mass",
          "[closed_form]") {
    const FpTrapGuard traps;
    const double m1 = 1.0, m2 = 3.0, k = 20.0, kd = 0.4, rest = 1.0;
    const double mu = m1 * m2 / (m1 + m2);
    const Vec3d x1{0, 0, 0}, x2{1.3, 0, 0}, v1{0.2, 0.3, 0}, v2{-0.5, 0.3, 0};
    const Vec3d com = (m1 * x1 + m2 * x2) * (1.0 / (m1 + m2));
    const Vec3d vcom = (m1 * v1 + m2 * v2) * (1.0 / (m1 + m2));
    // The separation r = |x2 - x1| obeys mu r'' = -k (r - rest) - k_d r'.
    const DampedOscillatorSolution rel{std::sqrt(k / mu), kd / (2.0 * mu), 1.3 - rest, v2.x - v1.x};
    for (Integrator integ : all_integrators()) {
        const int order = integrator_order(integ);
        const double dt = order == 4 ? 1e-3 : order == 2 ? 1e-3 : 1e-4;
        WorldDesc d;
        d.settings.dt = dt;
        d.settings.integrator = integ;
        d.particles.push_back({x1, v1, m1, 0.0, false});
        d.particles.push_back({x2, v2, m2, 0.0, false});
        d.springs.push_back({0, 1, k, kd, rest});
        World<double> world = World<double>::create(d).value();
        double worst = 0.0;
        const int steps = int(std::lround(3.0 / dt));
        for (int step = 1; step <= steps; ++step) {
            REQUIRE(world.step() == StepStatus::Ok);
            const double t = step * dt;
            const auto [u, du] = rel.at(t);
            const Vec3d c = com + t * vcom;
            const Vec3d e1 = c - Vec3d{(m2 / (m1 + m2)) * (rest + u), 0, 0};
            const Vec3d e2 = c + Vec3d{(m1 / (m1 + m2)) * (rest + u), 0, 0};
            const Vec3d ev1 = vcom - Vec3d{(m2 / (m1 + m2)) * du, 0, 0};
            worst = std::max({worst, distance(position_of(world, 0), e1),
                              distance(position_of(world, 1), e2),
                              distance(velocity_of(world, 0), ev1)});
        }
        // C h^p with C about 1 for these amplitudes (w = 5.2 rad/s over 3 s).
        const double tolerance = 3.0 * std::pow(dt * 5.2, order) * 5.2 * 3.0;
        INFO(name_of(integ) << " at dt " << dt << ": largest error " << worst << ", allowed "
                            << tolerance);
        CHECK(worst <= tolerance);
        if (integ == Integrator::Rk4)
            CHECK(worst <= 1e-9);
    }
}

TEST_CASE("a charge gyrates on the closed-form helix under boris and verlet",
          "[closed_form][boris]") {
    const FpTrapGuard traps;
    const double m = 0.02, q = 0.01, bz = 4.0;  // Omega = q B / m = 2 rad/s
    const double omega = q * bz / m;
    const Vec3d v0{0.6, 0.8, 0.25};
    const GyrationSolution sol{0.0, omega, 0.0, {0.5, 0.0, -1.0}, v0};
    const double r_larmor = std::hypot(v0.x, v0.y) / omega;
    const double periods = 5.0, wh = 0.05;
    const double dt = wh / omega;
    const int steps = int(std::lround(periods * 2.0 * std::numbers::pi / wh));
    for (Integrator integ : {Integrator::Boris, Integrator::Verlet}) {
        World<double> world = World<double>::create(gyration_desc(sol, m, q, dt, integ)).value();
        double worst = 0.0, worst_axial = 0.0, worst_speed = 0.0;
        for (int step = 1; step <= steps; ++step) {
            REQUIRE(world.step() == StepStatus::Ok);
            const auto [x, v] = sol.at(step * dt);
            const Vec3d wx = position_of(world, 0), wv = velocity_of(world, 0);
            worst = std::max(worst, distance(wx, x));
            worst_axial = std::max(worst_axial, std::abs(wx.z - x.z));
            worst_speed = std::max(worst_speed, std::abs(length(wv) - length(v0)) / length(v0));
        }
        // Boris's rotation is exact (tan correction): its orbit is a polygon through x0
        // inscribed in a circle of radius r (w h / 2) / tan(w h / 2) = r (1 - (w h)^2 / 12),
        // whose far side is 2 r (w h)^2 / 12 from the exact circle. Verlet's Cayley rotation
        // turns by 2 atan(w h / 2): a phase lag of (w h)^3 / 12 a step.
        const double bound = integ == Integrator::Boris
                                 ? 1.2 * r_larmor * wh * wh / 6.0
                                 : 1.5 * r_larmor * (wh * wh * wh / 12.0 * steps + wh * wh / 4);
        std::cout << name_of(integ) << " helix, w h = " << wh << ", " << periods
                  << " gyrations: largest position error " << worst << " m (bound " << bound
                  << "), axial " << worst_axial << " m, |v| drift " << worst_speed << "\n";
        INFO(name_of(integ));
        CHECK(worst <= bound);
        CHECK(worst_axial <= 1e-12);  // uniform motion along B is integrated exactly
        CHECK(worst_speed <= 1e-13);
    }
}

}  // namespace gust::test
