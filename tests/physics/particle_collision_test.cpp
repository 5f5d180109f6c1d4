// Particles that collide with each other ([collisions]): the head-on pair against the closed
// form (an elastic pair of equal masses swaps velocities exactly, at the exact time of contact
// inside the step), unequal masses, momentum of a colliding cluster, walls met at the radius,
// a poured pile that comes to rest without overlapping or sinking, and the same bits on one
// thread and two.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

#include "tests/physics/allocation_counter.h"
#include "tests/physics/physics_test_support.h"

namespace gust::test {
namespace {

/// Two balls of radius 0.5 on the x axis, 4 m apart, closing at 4 m/s: they touch at
/// t = 0.75 s, inside the step (0.7, 0.8] at dt = 0.1.
WorldDesc head_on(double m1, double m2, double restitution, const Vec3d& gravity = {}) {
    WorldDesc d;
    d.settings.dt = 0.1;
    d.particles.push_back(particle_at({-2.0, 0.0, 0.0}, {2.0, 0.0, 0.0}, m1));
    d.particles.push_back(particle_at({2.0, 0.0, 0.0}, {-2.0, 0.0, 0.0}, m2));
    if (gravity != Vec3d{})
        d.forces.push_back(GravityDesc{gravity});
    d.collisions = collisions(0.5, restitution, 0.3);
    return d;
}

TEMPLATE_TEST_CASE(
    "an elastic head-on pair of equal masses swaps velocities exactly, at the "
    "time of contact",
    "[collisions]", float, double) {
    using T = TestType;
    for (const Integrator integrator : all_integrators()) {
        INFO(name_of(integrator));
        WorldDesc d = head_on(1.0, 1.0, 1.0);
        d.settings.integrator = integrator;
        World<T> world = World<T>::create(d).value();
        run_ok(world, 7);
        CHECK(velocity_of(world, 0).x == 2.0);  // not yet in contact at t = 0.7
        run_ok(world, 1);
        CHECK(velocity_of(world, 0) == Vec3d{-2.0, 0.0, 0.0});
        CHECK(velocity_of(world, 1) == Vec3d{2.0, 0.0, 0.0});
        // Met at x = -0.5 and 0.5 at t = 0.75, then 0.05 s apart at 2 m/s.
        const double tol = std::is_same_v<T, float> ? 1e-6 : 1e-14;
        CHECK(std::abs(position_of(world, 0).x + 0.6) < tol);
        CHECK(std::abs(position_of(world, 1).x - 0.6) < tol);
        run_ok(world, 10);
        CHECK(std::abs(position_of(world, 0).x + 2.6) < 10 * tol);
    }
}

TEST_CASE("the head-on pair under gravity meets at the same time: relative motion is straight",
          "[collisions]") {
    World<double> world = World<double>::create(head_on(1.0, 1.0, 1.0, {0.0, -9.81, 0.0})).value();
    run_ok(world, 8);
    CHECK(velocity_of(world, 0).x == -2.0);
    CHECK(velocity_of(world, 1).x == 2.0);
    const double y = -0.5 * 9.81 * 0.8 * 0.8;  // both fell alike
    CHECK(std::abs(position_of(world, 0).x + 0.6) < 1e-14);
    CHECK(std::abs(position_of(world, 0).y - y) < 1e-12);
}

TEST_CASE("unequal masses part with the velocities of the closed form, momentum kept",
          "[collisions]") {
    const double m1 = 1.0, m2 = 3.0, e = 0.6;
    World<double> world = World<double>::create(head_on(m1, m2, e)).value();
    run_ok(world, 8);
    // u1 = 2, u2 = -2: v = centre-of-mass velocity -/+ e m_other (u1 - u2) / (m1 + m2).
    const double vcm = (m1 * 2.0 + m2 * -2.0) / (m1 + m2);
    const double v1 = vcm - e * m2 * 4.0 / (m1 + m2);
    const double v2 = vcm + e * m1 * 4.0 / (m1 + m2);
    CHECK(std::abs(velocity_of(world, 0).x - v1) < 1e-14);
    CHECK(std::abs(velocity_of(world, 1).x - v2) < 1e-14);
    // From the contact at t = 0.75 (x = -0.5, 0.5) on for 0.05 s.
    CHECK(std::abs(position_of(world, 0).x - (-0.5 + 0.05 * v1)) < 1e-14);
    CHECK(std::abs(position_of(world, 1).x - (0.5 + 0.05 * v2)) < 1e-14);
}

TEST_CASE("a colliding cluster keeps its momentum to rounding", "[collisions]") {
    WorldDesc d;
    d.settings.dt = 1.0 / 240.0;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    // 512 balls of radius 0.05 on a jittered lattice 0.12 apart, heading for the centre.
    for (int i = 0; i < 8; ++i) {
        for (int j = 0; j < 8; ++j) {
            for (int k = 0; k < 8; ++k) {
                const Vec3d x{0.12 * (i - 3.5) + 0.005 * u(rng), 0.12 * (j - 3.5) + 0.005 * u(rng),
                              0.12 * (k - 3.5) + 0.005 * u(rng)};
                const Vec3d v = -2.0 * x + Vec3d{u(rng), u(rng), u(rng)};
                d.particles.push_back(particle_at(x, v, 1.0 + 0.5 * ((i + j + k) % 3)));
            }
        }
    }
    d.collisions = collisions(0.05, 0.5, 0.3);
    World<double> world = World<double>::create(d).value();
    const auto momentum = [&] {
        const ParticleStore<double>& s = world.particles();
        Vec3d p;
        for (std::size_t i = 0; i < s.size(); ++i)
            p += s.mass[i] * Vec3d{s.vx[i], s.vy[i], s.vz[i]};
        return p;
    };
    const Vec3d p0 = momentum();
    double scale = 0.0;  // the sum of |m v|, what rounding is relative to
    for (std::size_t i = 0; i < world.particles().size(); ++i)
        scale += world.particles().mass[i] * length(velocity_of(world, i));
    double worst = 0.0;
    for (int k = 0; k < 480; ++k) {
        run_ok(world, 1);
        worst = std::max(worst, length(momentum() - p0));
    }
    std::cout << "colliding cluster: momentum drift " << worst << " kg m/s over 480 steps (sum |p| "
              << scale << ")\n";
    CHECK(worst < 1e-12 * scale);
}

TEST_CASE("with collisions a ball meets the floor at its radius", "[collisions]") {
    WorldDesc d;
    d.particles.push_back(particle_at({0.0, 1.0, 0.0}));
    d.forces.push_back(GravityDesc{{0.0, -kG, 0.0}});
    d.planes.push_back({{0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 0.0, 0.0});
    d.collisions = collisions(0.1, 0.0, 0.0);
    d.settings.events.impact = true;
    World<double> world = World<double>::create(d).value();
    std::optional<Event> impact;
    for (int k = 0; k < 480 && !impact; ++k) {
        run_ok(world, 1);
        for (const Event& e : world.events())
            impact = e;
    }
    REQUIRE(impact.has_value());
    CHECK(std::abs(impact->time - std::sqrt(2.0 * 0.9 / kG)) < 1e-9);
    CHECK(std::abs(impact->position.y - 0.1) < 1e-12);
    run_ok(world, 240);
    CHECK(std::abs(position_of(world, 0).y - 0.1) < 1e-12);
}

/// n balls of radius r poured for `pour` seconds into a box `side` wide, from a spout above it.
WorldDesc pour(std::uint32_t n, double r, double side, double pour) {
    WorldDesc d;
    d.settings.dt = 1.0 / 240.0;
    d.settings.seed = 3;
    d.forces.push_back(GravityDesc{{0.0, -kG, 0.0}});
    const double h = side / 2.0;
    d.planes.push_back({{0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 0.3, 0.5});
    d.planes.push_back({{-h, 0.0, 0.0}, {1.0, 0.0, 0.0}, 0.3, 0.5});
    d.planes.push_back({{h, 0.0, 0.0}, {-1.0, 0.0, 0.0}, 0.3, 0.5});
    d.planes.push_back({{0.0, 0.0, -h}, {0.0, 0.0, 1.0}, 0.3, 0.5});
    d.planes.push_back({{0.0, 0.0, h}, {0.0, 0.0, -1.0}, 0.3, 0.5});
    EmitterDesc e;
    e.shape = EmitterShape::Box;
    e.position = {0.0, 1.5, 0.0};
    e.half_extents = {0.84 * h, 0.05, 0.84 * h};
    e.direction = {0.0, -1.0, 0.0};
    e.speed = {0.5, 1.0};
    e.rate = double(n) / pour;
    e.stop = pour;
    d.emitters.push_back(e);
    d.collisions = collisions(r, 0.3, 0.5);
    return d;
}

TEST_CASE("1000 balls poured into a box come to rest, without overlapping or sinking",
          "[collisions]") {
    const double r = 0.05, pour_time = 2.0;
    const Integrator scheme = GENERATE(Integrator::Verlet, Integrator::SymplecticEuler,
                                       Integrator::Euler, Integrator::Midpoint, Integrator::Rk4,
                                       Integrator::Boris, Integrator::ImplicitEuler);
    INFO(integrator_name(scheme));
    WorldDesc desc = pour(1000, r, 1.0, pour_time);
    desc.settings.integrator = scheme;
    World<double> world = World<double>::create(desc).value();
    const auto steps = [](double s) { return std::uint64_t(std::llround(s * 240.0)); };
    run_ok(world, steps(pour_time + 3.0));
    // Measured every 0.25 s for a second, from 3 s after the pour: every ball at rest (the
    // issue's criterion: below 0.05 m/s), the heap standing (docs/physics.md, "Particle
    // collisions", the convergence criterion).
    double top = 0.0;
    for (int sample = 0; sample < 5; ++sample) {
        if (sample > 0)
            run_ok(world, steps(0.25));
        const ParticleStore<double>& s = world.particles();
        REQUIRE(s.size() == 1000);
        double fastest = 0.0, lowest = 1e9, deepest = 0.0, highest = 0.0, mean = 0.0;
        std::size_t moving = 0;
        for (std::size_t i = 0; i < s.size(); ++i) {
            const double speed = length(velocity_of(world, i));
            fastest = std::max(fastest, speed);
            mean += speed / double(s.size());
            moving += speed >= 0.05;
            lowest = std::min(lowest, s.y[i]);
            highest = std::max(highest, s.y[i]);
            for (std::size_t j = i + 1; j < s.size(); ++j)
                deepest = std::max(
                    deepest, 2.0 * r - distance(position_of(world, i), position_of(world, j)));
        }
        std::cout << integrator_name(scheme) << ": poured pile of 1000 (r = " << r << " m), "
                  << 3.0 + 0.25 * sample << " s after the pour: mean speed " << mean << " m/s, "
                  << moving << " at 0.05 m/s or more (fastest " << fastest
                  << " m/s), deepest overlap " << deepest / (2.0 * r) * 100.0
                  << "% of a diameter, lowest centre " << lowest << " m, top " << highest << " m\n";
        CHECK(mean < 0.001);
        CHECK(moving == 0);
        // It stands: the heap's top sinks less than a millimetre in a quarter second.
        if (sample > 0)
            CHECK(highest > top - 0.001);
        top = highest;
        CHECK(deepest < 0.02 * 2.0 * r);
        CHECK(lowest > r - 1e-9);
        CHECK(highest > 5.0 * r);  // a pile, several balls deep, not a carpet
    }
}

TEST_CASE("particle collisions give the same bits on one thread and two", "[collisions]") {
    // 17 000 balls: enough that the contact stage splits between two threads (8192 a part).
    WorldDesc d = pour(17000, 0.02, 1.0, 0.25);
    d.emitters[0].rate = 17000.0 / 0.05;
    d.emitters[0].stop = 0.05;
    std::uint64_t hash[2] = {};
    std::size_t pairs = 0;
    for (const unsigned threads : {1u, 2u}) {
        d.settings.threads = threads;
        World<double> world = World<double>::create(d).value();
        run_ok(world, 60);  // from step 12 they are all in, and in the first layers of a pile
        hash[threads - 1] = world.state_hash();
        pairs = world.particles().size();
    }
    REQUIRE(pairs == 17000);
    CHECK(hash[0] == hash[1]);
}

TEST_CASE("a snapshot taken after deaths among touching balls loads and replays the same bits",
          "[collisions][snapshot]") {
    // The contacts a step remembers are those before its deaths, so a snapshot may carry more
    // rows than particles (fuzz_snapshot found a save_state that load_state refused).
    WorldDesc d = pour(300, 0.05, 0.6, 0.2);
    d.emitters[0].lifetime = {0.3, 0.5};
    World<double> world = World<double>::create(d).value();
    int steps_with_deaths = 0;
    for (int k = 0; k < 240; ++k) {
        const std::size_t before = world.size();
        run_ok(world, 1);
        if (world.size() < before)
            ++steps_with_deaths;
        const std::vector<std::uint8_t> snapshot = world.save_state();
        World<double> again = World<double>::create(d).value();
        REQUIRE(again.load_state(snapshot));
        if (k % 40 == 39) {  // and goes on as the world it was taken from
            run_ok(world, 5);
            run_ok(again, 5);
            REQUIRE(again.state_hash() == world.state_hash());
        }
    }
    CHECK(steps_with_deaths > 10);
}

TEST_CASE("a snapshot whose remembered impulses are not finite loads", "[collisions][snapshot]") {
    // A valid mass whose inverse overflows (1e-310 kg) makes the touching pair's impulses NaN:
    // save_state wrote them and load_state refused them (fuzz_snapshot found it).
    WorldDesc d = head_on(1e-310, 1e-310, 0.5);
    d.particles[0].position.x = -0.45;
    d.particles[1].position.x = 0.45;
    World<double> world = World<double>::create(d).value();
    (void)world.step();
    World<double> again = World<double>::create(d).value();
    CHECK(again.load_state(world.save_state()));
}

TEST_CASE("a settled pile steps without allocating", "[collisions][allocation]") {
    // The grid, the pairs and the rows of warm-start impulses are sized once warm.
    World<double> world = World<double>::create(pour(500, 0.05, 0.8, 0.5)).value();
    run_ok(world, 480);
    const std::uint64_t before = allocation_count();
    run_ok(world, 240);
    CHECK(allocation_count() == before);
}

TEST_CASE("a radius as large as the scene keeps the pair search bounded", "[collisions]") {
    // Every particle in one cell, each within reach of all others: the search stops at its
    // bounds (64 pairs, 4096 candidates a particle) instead of n^2 / 2 = 200 million pairs (10 GB).
    WorldDesc d;
    for (int i = 0; i < 20000; ++i)
        d.particles.push_back(particle_at({1e-4 * (i % 17), 1e-4 * (i % 13), 1e-4 * (i % 11)}));
    d.collisions = collisions(10.0, 0.5, 0.3);
    World<double> world = World<double>::create(d).value();
    run_ok(world, 2);
    CHECK(world.size() == 20000);
}

TEST_CASE("particles strewn as far as a double reaches keep the grid's arithmetic in range",
          "[collisions]") {
    // Cells clamp at 4e18 an axis, so a sparse grid's box spans up to 4e18 x 4e18 cells, whose
    // product overflowed a 64-bit integer (UBSan; fuzz_snapshot found it). The pair at the
    // origin is still found (a push far out is lost to rounding, so only it is checked).
    WorldDesc d;
    d.settings.dt = 0.1;
    for (const double far : {-1e300, -1e30, 0.0, 1e30, 1e300}) {
        d.particles.push_back(particle_at({far, -far, far}));
        d.particles.push_back(particle_at({far, -far, far}));
    }
    d.collisions = collisions(0.5, 0.5, 0.3);
    World<double> world = World<double>::create(d).value();
    run_ok(world, 3);
    CHECK(world.size() == 10);
    // The pair at the origin, born inside each other, is being pushed apart.
    CHECK(position_of(world, 4).y != position_of(world, 5).y);
}

TEST_CASE("validate() locates bad collision settings", "[collisions]") {
    WorldDesc d;
    d.collisions = collisions(-0.1, 1.5, -1.0);
    std::vector<std::string> paths;
    for (const DescError& e : validate(d))
        paths.push_back(e.path);
    CHECK(std::count(paths.begin(), paths.end(), "collisions.radius") == 1);
    CHECK(std::count(paths.begin(), paths.end(), "collisions.restitution") == 1);
    CHECK(std::count(paths.begin(), paths.end(), "collisions.friction") == 1);

    d.collisions = collisions(0.5, 0.5, 0.3);
    SphereDesc container;
    container.radius = 0.4;
    container.inside = true;
    d.colliders.push_back(container);
    const std::vector<DescError> errors = validate(d);
    REQUIRE(errors.size() == 1);
    CHECK(errors[0].path == "colliders[0].radius");
}

}  // namespace
}  // namespace gust::test
