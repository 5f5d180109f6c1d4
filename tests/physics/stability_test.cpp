// Long-run and stability behaviour: Verlet's bounded energy error, Boris's exact rotation,
// the stability limits of the explicit schemes, implicit Euler at huge steps, and the generic
// solver interface against the fused kernel.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <iostream>

#include "gust/step_plan.h"
#include "tests/physics/physics_test_support.h"

namespace gust::test {
namespace {

double oscillator_energy(const World<double>& w) {
    return w.energy().total();
}

/// The amplitude of the oscillator's stretch, |x - rest|.
double stretch(const Oscillator& o, const World<double>& w) {
    return std::abs(position_of(w, 1).x - o.rest);
}

}  // namespace

TEST_CASE("verlet's energy error stays within (h w)^2 / 4 over a million steps and does not drift",
          "[stability][verlet]") {
    const FpTrapGuard traps;
    Oscillator o;
    o.stiffness = 4.0;  // w = 2 rad/s
    o.mass = 1.0;
    o.dt = 0.05;  // h w = 0.1
    o.offset = 0.25;
    o.integrator = Integrator::Verlet;
    World<double> world = World<double>::create(o.desc()).value();
    const double e0 = oscillator_energy(world);
    const double hw = o.dt * o.omega();
    const double bound = hw * hw / 4.0;
    constexpr int kSteps = 1'000'000;
    constexpr int kWindow = 100'000;
    double early_max = 0.0, late_max = 0.0, early_sum = 0.0, late_sum = 0.0;
    for (int k = 1; k <= kSteps; ++k) {
        if (world.step() != StepStatus::Ok)
            FAIL("step " << k);
        const double rel = (oscillator_energy(world) - e0) / e0;
        if (k <= kWindow) {
            early_max = std::max(early_max, std::abs(rel));
            early_sum += rel;
        } else if (k > kSteps - kWindow) {
            late_max = std::max(late_max, std::abs(rel));
            late_sum += rel;
        }
    }
    const double early_mean = early_sum / kWindow, late_mean = late_sum / kWindow;
    std::cout << std::setprecision(8) << "verlet energy, h w = " << hw
              << ": bound (h w)^2/4 = " << bound << ", max relative error first 1e5 steps "
              << early_max << ", last 1e5 steps " << late_max << " (" << late_max / bound
              << " x the bound); mean " << early_mean << " -> " << late_mean << "\n"
              << std::setprecision(6);
    CHECK(early_max <= 1.05 * bound);
    CHECK(late_max <= 1.05 * bound);
    // No drift: the error oscillates with the same envelope and mean at the end as at the start.
    CHECK(std::abs(late_max - early_max) <= 1e-6 * bound);
    CHECK(std::abs(late_mean - early_mean) <= 1e-4 * bound);
}

TEST_CASE("boris keeps |v| to 1e-12 in a pure magnetic field for any w h and gyrates exactly",
          "[stability][boris]") {
    const FpTrapGuard traps;
    const double mass = 2.0, charge = 0.5;
    for (double wh : {0.01, 0.3, 1.0, 2.5, 3.1, 10.0, 100.0, 1000.0}) {
        const double h = 0.01;
        const double omega = wh / h;
        const GyrationSolution sol{0.0, omega, 0.0, {1.0, 2.0, 3.0}, {3.0, -4.0, 0.7}};
        WorldDesc d = gyration_desc(sol, mass, charge, h, Integrator::Auto);
        World<double> world = World<double>::create(d).value();
        REQUIRE(world.plan().integrator == Integrator::Boris);
        const double speed0 = length(sol.v0);
        double drift = 0.0, phase = 0.0;
        constexpr int kSteps = 200'000;
        for (int k = 1; k <= kSteps; ++k) {
            if (world.step() != StepStatus::Ok)
                FAIL("step " << k);
            const Vec3d v = velocity_of(world, 0);
            drift = std::max(drift, std::abs(length(v) - speed0) / speed0);
            if (k % 10000 == 0)
                phase = std::max(phase, distance(v, sol.at(k * h).second) / speed0);
        }
        std::cout << "boris w h = " << wh << ": max | |v| - |v0| | / |v0| = " << drift
                  << ", max |v - v_exact| / |v0| = " << phase << " over " << kSteps << " steps\n";
        INFO("w h = " << wh);
        CHECK(drift <= 1e-12);
        // The velocity rotation is exact (tan correction): the phase error is rounding only,
        // growing with the accumulated angle w h k.
        CHECK(phase <= 4e-16 * wh * kSteps + 1e-11);
    }
}

TEST_CASE("explicit treatment of v x B grows |v| every step", "[stability][boris]") {
    const FpTrapGuard traps;
    const GyrationSolution sol{0.0, 10.0, 0.0, {0, 0, 0}, {1.0, 0.0, 0.0}};
    for (Integrator integ : {Integrator::Euler, Integrator::SymplecticEuler}) {
        World<double> world =
            World<double>::create(gyration_desc(sol, 1.0, 1.0, 0.01, integ)).value();
        double previous = 1.0;
        for (int k = 0; k < 100; ++k) {
            REQUIRE(world.step() == StepStatus::Ok);
            const double speed = length(velocity_of(world, 0));
            REQUIRE(speed > previous);
            previous = speed;
        }
    }
}

TEST_CASE("symplectic euler diverges just above w h = 2 and stays bounded just below",
          "[stability]") {
    const FpTrapGuard traps;
    auto amplitude_after = [](double wh, int steps) {
        Oscillator o;
        o.stiffness = 1.0;
        o.mass = 1.0;
        o.dt = wh;  // w = 1
        o.offset = 1e-6;
        o.rest = 1.0;
        o.integrator = Integrator::SymplecticEuler;
        World<double> world = World<double>::create(o.desc()).value();
        double worst = 0.0;
        for (int k = 0; k < steps; ++k) {
            REQUIRE(world.step() == StepStatus::Ok);
            worst = std::max(worst, stretch(o, world));
            if (worst > 0.1)  // far outside the linear regime: it has diverged
                break;
        }
        return worst / o.offset;
    };
    // Below the limit the map is a rotation in a sheared frame: the stretch stays within
    // 1 / sqrt(1 - (w h / 2)^2) of its start (about 10 at w h = 1.99).
    const double below = amplitude_after(1.99, 20000);
    const double above = amplitude_after(2.01, 20000);
    std::cout << "symplectic euler amplitude growth: w h = 1.99 -> " << below << ", w h = 2.01 -> "
              << above << "\n";
    CHECK(below <= 1.0 / std::sqrt(1.0 - 0.995 * 0.995) * 1.01);
    CHECK(above > 1e4);
}

TEST_CASE("implicit euler is stable at w h = 100 and its energy never rises", "[stability]") {
    const FpTrapGuard traps;
    for (double damping : {0.0, 0.5}) {
        Oscillator o;
        o.mass = 0.1;
        o.stiffness = 1e4;  // w = 316 rad/s
        o.damping = damping;
        o.dt = 100.0 / o.omega();
        o.offset = 0.3;
        o.velocity = 2.0;
        o.integrator = Integrator::ImplicitEuler;
        World<double> world = World<double>::create(o.desc()).value();
        double previous = world.energy().total();
        const double e0 = previous;
        for (int k = 0; k < 2000; ++k) {
            REQUIRE(world.step() == StepStatus::Ok);
            const double e = world.energy().total();
            INFO("step " << k + 1 << " energy " << e << " previous " << previous);
            REQUIRE(e <= previous * (1.0 + 1e-14) + 1e-300);
            previous = e;
        }
        CHECK(previous < 1e-6 * e0);
        CHECK(stretch(o, world) < 1e-6);
    }
}

TEST_CASE("the generic solver interface and the fused kernel agree to the bit on symplectic euler",
          "[stability][generic]") {
    const FpTrapGuard traps;
    // Everything at once: springs (damped), gravity, drag, magnetic, a vortex, a tornado, an
    // attractor; no walls (the generic integrators apply walls differently by design).
    WorldDesc d;
    d.settings.dt = 1.0 / 120.0;
    d.settings.integrator = Integrator::SymplecticEuler;
    d.particles.push_back({{0, 0, 0}, {}, 1.0, 0.0, true});
    d.particles.push_back({{1, 0.2, 0}, {0.1, 0.3, -0.2}, 0.7, 0.5, false});
    d.particles.push_back({{1.5, 1.1, 0.3}, {-0.4, 0.0, 0.2}, 1.3, -0.2, false});
    d.particles.push_back({{0.2, 1.9, -0.6}, {0.0, 0.5, 0.1}, 0.4, 1.0, false});
    d.springs.push_back({0, 1, 30.0, 0.4, -1.0});
    d.springs.push_back({1, 2, 20.0, 0.2, 0.8});
    d.springs.push_back({2, 3, 25.0, 0.0, -1.0});
    d.forces.push_back(GravityDesc{{0.0, -kG, 0.0}});
    d.forces.push_back(DragDesc{0.05});
    d.forces.push_back(MagneticDesc{{0.1, 0.3, 1.2}});
    d.forces.push_back(VortexDesc{{0, 0, 0}, {0, 1, 0}, 1.5, 1.0, 0.05, 0.7});
    d.forces.push_back(TornadoDesc{{{0.5, 0, 0}, {0.1, 1, 0}, 0.8, 1.5, 0.1, 0.3}, 1.0, 1.0, 0.4});
    d.forces.push_back(AttractorDesc{{0, 2, 0}, 3.0, 0.2});
    World<double> fused = World<double>::create(d).value();
    World<double> generic = World<double>::create(d).value();
    REQUIRE(fused.plan().integrator == Integrator::SymplecticEuler);
    const std::size_t dim = generic.dimension();
    std::vector<double> y(dim), dydt(dim);
    const std::size_t n = generic.size();
    const double h = d.settings.dt;
    for (int k = 0; k < 500; ++k) {
        REQUIRE(fused.step() == StepStatus::Ok);
        // Symplectic Euler over the solver interface: v1 = v0 + h a(x0, v0); x1 = x0 + h v1.
        generic.get_state(y);
        generic.derivative(dydt);
        for (std::size_t i = 0; i < 3 * n; ++i) {
            y[3 * n + i] = y[3 * n + i] + h * dydt[3 * n + i];
            y[i] = y[i] + h * y[3 * n + i];
        }
        generic.set_state(y);
        std::vector<double> yf(dim);
        fused.get_state(yf);
        REQUIRE(std::memcmp(yf.data(), y.data(), dim * sizeof(double)) == 0);
    }
}

TEST_CASE("stability_limit matches the closed forms of each scheme's amplification factor",
          "[stability][plan]") {
    const FpTrapGuard traps;
    for (double z : {0.0, 0.01, 0.1, 0.5, 0.9}) {
        INFO("zeta = " << z);
        CHECK(std::abs(stability_limit(Integrator::SymplecticEuler, z) -
                       2.0 * (std::sqrt(1.0 + z * z) - z)) <= 1e-6);
        if (z > 0.0)
            CHECK(std::abs(stability_limit(Integrator::Euler, z) - 2.0 * z) <= 1e-6);
    }
    CHECK(std::abs(stability_limit(Integrator::Verlet, 0.0) - 2.0) <= 1e-6);
    CHECK(std::abs(stability_limit(Integrator::Boris, 0.0) - 2.0) <= 1e-6);
    CHECK(std::abs(stability_limit(Integrator::Rk4, 0.0) - 2.0 * std::sqrt(2.0)) <= 1e-6);
    CHECK(stability_limit(Integrator::Euler, 0.0) == 0.0);
    CHECK(stability_limit(Integrator::Midpoint, 0.0) == 0.0);
    CHECK(std::isinf(stability_limit(Integrator::ImplicitEuler, 0.0)));
}

TEST_CASE("the stability limit is where the world's own step turns unstable", "[stability][plan]") {
    const FpTrapGuard traps;
    // Verlet on an undamped oscillator: bounded at 0.999 of the limit, divergent at 1.001.
    for (Integrator integ : {Integrator::Verlet, Integrator::Rk4, Integrator::SymplecticEuler}) {
        const double limit = stability_limit(integ, 0.0);
        for (double f : {0.995, 1.005}) {
            Oscillator o;
            o.offset = 1e-6;
            o.dt = f * limit;
            o.integrator = integ;
            World<double> world = World<double>::create(o.desc()).value();
            double worst = 0.0;
            for (int k = 0; k < 20000 && worst < 0.1; ++k) {
                REQUIRE(world.step() == StepStatus::Ok);
                worst = std::max(worst, stretch(o, world));
            }
            INFO(name_of(integ) << " at " << f << " x its limit: growth " << worst / o.offset);
            if (f < 1.0)
                CHECK(worst / o.offset < 100.0);
            else
                CHECK(worst / o.offset > 1e4);
        }
    }
}

namespace {

/// Largest eigenvalue of a symmetric matrix (cyclic Jacobi rotations).
double largest_eigenvalue(std::vector<std::vector<double>> a) {
    const std::size_t n = a.size();
    for (int sweep = 0; sweep < 100; ++sweep) {
        double off = 0.0;
        for (std::size_t p = 0; p < n; ++p)
            for (std::size_t q = p + 1; q < n; ++q)
                off += a[p][q] * a[p][q];
        if (off < 1e-30)
            break;
        for (std::size_t p = 0; p < n; ++p) {
            for (std::size_t q = p + 1; q < n; ++q) {
                if (a[p][q] == 0.0)
                    continue;
                const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                const double t =
                    std::copysign(1.0, theta) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
                const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
                for (std::size_t k = 0; k < n; ++k) {
                    const double akp = a[k][p], akq = a[k][q];
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for (std::size_t k = 0; k < n; ++k) {
                    const double apk = a[p][k], aqk = a[q][k];
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
            }
        }
    }
    double best = a[0][0];
    for (std::size_t i = 1; i < n; ++i)
        best = std::max(best, a[i][i]);
    return best;
}

}  // namespace

TEST_CASE("spring_frequency_bound is an upper bound of a chain's largest frequency",
          "[stability][plan]") {
    const FpTrapGuard traps;
    // A straight chain along x, pinned at one end, unequal masses and stiffnesses. At rest the
    // stiffness matrix is k d d^T per spring, so the longitudinal modes carry every frequency.
    const std::vector<double> masses = {1.0, 0.3, 2.0, 0.7, 0.05};
    const std::vector<double> ks = {50.0, 10.0, 200.0, 35.0};
    WorldDesc d;
    for (std::size_t i = 0; i < masses.size(); ++i)
        d.particles.push_back({{double(i), 0, 0}, {}, masses[i], 0.0, i == 0});
    for (std::size_t s = 0; s < ks.size(); ++s)
        d.springs.push_back({std::uint32_t(s), std::uint32_t(s + 1), ks[s], 0.0, -1.0});
    // M^-1/2 K M^-1/2 over the free particles 1..4.
    const std::size_t n = masses.size() - 1;
    std::vector<std::vector<double>> a(n, std::vector<double>(n, 0.0));
    for (std::size_t s = 0; s < ks.size(); ++s) {
        const std::size_t i = s, j = s + 1;  // particle indices; free index = index - 1
        if (i >= 1)
            a[i - 1][i - 1] += ks[s] / masses[i];
        a[j - 1][j - 1] += ks[s] / masses[j];
        if (i >= 1) {
            const double off = -ks[s] / std::sqrt(masses[i] * masses[j]);
            a[i - 1][j - 1] += off;
            a[j - 1][i - 1] += off;
        }
    }
    const double exact = std::sqrt(largest_eigenvalue(a));
    const double bound = spring_frequency_bound(d);
    std::cout << "spring chain: largest frequency " << exact << " rad/s, Gershgorin bound " << bound
              << " rad/s\n";
    CHECK(bound >= exact);
    CHECK(bound <= 2.0 * exact);
    // A single spring to an anchor is tight: sqrt(k/m).
    Oscillator o;
    o.stiffness = 9.0;
    o.mass = 4.0;
    CHECK(spring_frequency_bound(o.desc()) == Approx(1.5).epsilon(1e-15));
}

}  // namespace gust::test
