// Observed order of accuracy of every integrator against closed-form solutions, with and
// without velocity-dependent forces. Run `gust_physics_tests "[order]" -s` to print the table
// that docs/physics.md quotes.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <sstream>

#include "tests/physics/physics_test_support.h"

namespace gust::test {
namespace {

/// A problem with a closed form: builds a world for a step h, and gives the exact state of
/// particle `slot` at time t.
struct Problem {
    std::string name;
    double duration;  // s
    double omega;     // rad/s: velocity errors are scaled by 1/omega
    std::size_t slot;
    std::function<WorldDesc(double h, Integrator)> build;
    std::function<std::pair<Vec3d, Vec3d>(double t)> exact;
};

Problem undamped_spring() {
    Oscillator o;
    o.mass = 1.0;
    o.stiffness = 4.0;
    o.offset = 0.2;
    o.velocity = 0.5;
    const DampedOscillatorSolution sol{o.omega(), 0.0, o.offset, o.velocity};
    return {"spring",
            3.0,
            o.omega(),
            1,
            [o](double h, Integrator integ) {
                Oscillator c = o;
                c.dt = h;
                c.integrator = integ;
                return c.desc();
            },
            [o, sol](double t) {
                const auto [u, du] = sol.at(t);
                return std::pair{Vec3d{o.rest + u, 0, 0}, Vec3d{du, 0, 0}};
            }};
}

/// Spring damping k_d, linear drag and gravity along the spring.
Problem damped_spring_drag() {
    Oscillator o;
    o.mass = 1.5;
    o.stiffness = 6.0;
    o.damping = 0.3;
    o.drag = 0.15;
    o.gravity_x = 1.0;
    o.offset = 0.2;
    o.velocity = 0.5;
    const double x_eq = o.rest + o.mass * o.gravity_x / o.stiffness;
    const double u0 = o.rest + o.offset - x_eq;
    const DampedOscillatorSolution sol{o.omega(), (o.damping + o.drag) / (2.0 * o.mass), u0,
                                       o.velocity};
    return {"damped spring+drag",
            3.0,
            o.omega(),
            1,
            [o](double h, Integrator integ) {
                Oscillator c = o;
                c.dt = h;
                c.integrator = integ;
                return c.desc();
            },
            [x_eq, sol](double t) {
                const auto [u, du] = sol.at(t);
                return std::pair{Vec3d{x_eq + u, 0, 0}, Vec3d{du, 0, 0}};
            }};
}

/// A charge in a magnetic field with drag and gravity: a decaying helix.
Problem magnetic_drag() {
    const double mass = 0.5, charge = 2.0;
    const GyrationSolution sol{0.3, 2.5, -kG, {0.1, -0.2, 0.3}, {1.0, 0.5, 2.0}};
    return {"magnetic+drag",
            3.0,
            sol.omega,
            0,
            [=](double h, Integrator integ) { return gyration_desc(sol, mass, charge, h, integ); },
            [sol](double t) { return sol.at(t); }};
}

/// max over the common sample times (the coarsest grid) of |dx| + |dv| / omega.
double trajectory_error(const Problem& p, Integrator integ, double h, double h_sample) {
    World<double> world = World<double>::create(p.build(h, integ)).value();
    const auto steps = std::uint64_t(std::llround(p.duration / h));
    const auto every = std::uint64_t(std::llround(h_sample / h));
    double worst = 0.0;
    for (std::uint64_t k = 1; k <= steps; ++k) {
        if (world.step() != StepStatus::Ok)
            FAIL(name_of(integ) << " on " << p.name << " failed at step " << k);
        if (k % every != 0)
            continue;
        const auto [x, v] = p.exact(double(k) * h);
        const double e = distance(position_of(world, p.slot), x) +
                         distance(velocity_of(world, p.slot), v) / p.omega;
        worst = std::max(worst, e);
    }
    return worst;
}

/// The step sizes at which each order is measured: small enough to be asymptotic, large
/// enough that rounding stays far below the truncation error.
std::vector<double> steps_for(int order) {
    switch (order) {
        case 1:
            return {0.01, 0.005, 0.0025};
        case 2:
            return {0.04, 0.02, 0.01};
        default:
            return {0.1, 0.05, 0.025};
    }
}

struct Observed {
    double coarse;  // log2(e(h0) / e(h1))
    double fine;    // log2(e(h1) / e(h2))
    double error;   // e(h2)
};

Observed observe(const Problem& p, Integrator integ) {
    const std::vector<double> hs = steps_for(integrator_order(integ));
    std::vector<double> e;
    for (double h : hs)
        e.push_back(trajectory_error(p, integ, h, hs.front()));
    return {std::log2(e[0] / e[1]), std::log2(e[1] / e[2]), e[2]};
}

}  // namespace

TEST_CASE("every integrator reaches its theoretical order, also with velocity-dependent forces",
          "[order]") {
    const FpTrapGuard traps;
    const std::vector<Problem> problems = {undamped_spring(), damped_spring_drag(),
                                           magnetic_drag()};
    std::ostringstream table;
    table << "observed order log2(e(h)/e(h/2)) for (h0, h0/2) and (h0/2, h0/4); error at h0/4\n";
    table << "h0 = 0.01 s (order 1), 0.04 s (order 2), 0.1 s (order 4); 3 s simulated; error = "
             "max over the h0 grid of |x - x_exact| + |v - v_exact| / w\n";
    table << "integrator        theory";
    for (const Problem& p : problems) {
        char head[64];
        std::snprintf(head, sizeof head, " | %-23s", p.name.c_str());
        table << head;
    }
    table << "\n";
    for (Integrator integ : all_integrators()) {
        const int order = integrator_order(integ);
        char row[64];
        std::snprintf(row, sizeof row, "%-17s %6d", name_of(integ).c_str(), order);
        table << row;
        for (const Problem& p : problems) {
            const Observed o = observe(p, integ);
            char cell[64];
            std::snprintf(cell, sizeof cell, " | %5.3f %5.3f  (%8.2e)", o.coarse, o.fine, o.error);
            table << cell;
            INFO(name_of(integ) << " on " << p.name << ": observed " << o.coarse << ", " << o.fine
                                << "; expected " << order);
            CHECK(std::abs(o.fine - order) <= 0.15);
            CHECK(std::abs(o.coarse - order) <= 0.15);
        }
        table << "\n";
    }
    std::cout << table.str() << std::flush;
}

}  // namespace gust::test
