// Particles of radii of their own ([[particles]] radius with [collisions]): two balls meet at
// the sum of their radii at the exact time of contact, each ball meets the walls at its own
// radius (a plane, a sphere), a mixed pile rests without overlapping, a radius spawned at run
// time gets walls of its own, snapshots carry the radii, and bad radii are located.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <random>

#include "tests/physics/physics_test_support.h"

namespace gust::test {
namespace {

ParticleDesc ball(const Vec3d& x, double radius, const Vec3d& v = {}, double mass = 1.0) {
    ParticleDesc p = particle_at(x, v, mass);
    p.radius = radius;
    return p;
}

TEMPLATE_TEST_CASE("balls of two radii meet at the sum of their radii, at the time of contact",
                   "[collisions][radius]", float, double) {
    using T = TestType;
    // Radii 0.1 and 0.3 (the [collisions] radius 0.5 is nobody's), 4 m apart, closing at
    // 4 m/s: they touch 0.4 apart at t = 0.9 s, inside the step (0.8, 0.9 + 0.1].
    for (const Integrator integrator : all_integrators()) {
        INFO(name_of(integrator));
        WorldDesc d;
        d.settings.dt = 0.1;
        d.settings.integrator = integrator;
        d.particles.push_back(ball({-2.0, 0.0, 0.0}, 0.1, {2.0, 0.0, 0.0}));
        d.particles.push_back(ball({2.0, 0.0, 0.0}, 0.3, {-2.0, 0.0, 0.0}));
        d.collisions = collisions(0.5, 1.0, 0.3);
        World<T> world = World<T>::create(d).value();
        run_ok(world, 8);
        CHECK(velocity_of(world, 0).x == 2.0);  // apart at t = 0.8 (0.8 m between centres)
        run_ok(world, 2);
        CHECK(velocity_of(world, 0) == Vec3d{-2.0, 0.0, 0.0});
        CHECK(velocity_of(world, 1) == Vec3d{2.0, 0.0, 0.0});
        // Met at x = -0.2 and 0.2 at t = 0.9, then 0.1 s apart at 2 m/s.
        const double tol = std::is_same_v<T, float> ? 1e-6 : 1e-14;
        CHECK(std::abs(position_of(world, 0).x + 0.4) < tol);
        CHECK(std::abs(position_of(world, 1).x - 0.4) < tol);
    }
}

TEST_CASE("each ball meets a plane and a sphere at its own radius, at the exact time",
          "[collisions][radius]") {
    // Over a floor at y = 0, balls of radius 0.05 (the [collisions] one), 0.2 and 0.35 dropped
    // from y = 2; beside them, balls dropped onto a solid sphere of radius 0.5 centred at
    // (3, 0.5, 0). Each hits when its centre is its radius from the surface.
    WorldDesc d;
    d.forces.push_back(GravityDesc{{0.0, -kG, 0.0}});
    d.planes.push_back({{0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 0.0, 0.0});
    const double radii[] = {0.05, 0.2, 0.35};
    for (int k = 0; k < 3; ++k) {
        d.particles.push_back(ball({-1.0 + k, 2.0, 0.0}, k == 0 ? 0.0 : radii[k]));
        d.particles.push_back(ball({3.0, 2.0, 4.0 * k}, radii[k]));
        SphereDesc sphere;  // under the second ball
        sphere.center = {3.0, 0.5, 4.0 * k};
        sphere.radius = 0.5;
        sphere.restitution = 0.0;
        d.colliders.push_back(sphere);
    }
    d.collisions = collisions(0.05, 0.0, 0.0);
    d.settings.events.impact = true;
    World<double> world = World<double>::create(d).value();
    std::vector<Event> impacts;
    for (int k = 0; k < 240; ++k) {
        run_ok(world, 1);
        for (const Event& e : world.events())
            if (e.kind == EventKind::Impact)
                impacts.push_back(e);
    }
    for (int k = 0; k < 3; ++k) {
        INFO("radius " << radii[k]);
        const double floor_time = std::sqrt(2.0 * (2.0 - radii[k]) / kG);
        const double sphere_time = std::sqrt(2.0 * (2.0 - (1.0 + radii[k])) / kG);
        const auto hit = [&](std::uint32_t id) {
            return std::find_if(impacts.begin(), impacts.end(),
                                [&](const Event& e) { return e.particle.value == id; });
        };
        const auto on_floor = hit(std::uint32_t(2 * k));
        const auto on_sphere = hit(std::uint32_t(2 * k + 1));
        REQUIRE(on_floor != impacts.end());
        REQUIRE(on_sphere != impacts.end());
        CHECK(std::abs(on_floor->time - floor_time) < 1e-9);
        CHECK(std::abs(on_floor->position.y - radii[k]) < 1e-12);
        CHECK(std::abs(on_sphere->time - sphere_time) < 1e-9);
        CHECK(std::abs(on_sphere->position.y - (1.0 + radii[k])) < 1e-12);
        // And rests there.
        const std::size_t slot = *world.find(ParticleId{std::uint32_t(2 * k)});
        CHECK(std::abs(position_of(world, slot).y - radii[k]) < 1e-12);
    }
}

/// `n` balls of radii 0.03 and 0.06 (one in three large, 8 times heavier) at random places,
/// none touching, in a column above a 0.8 m box, falling in.
WorldDesc mixed_pile(int n, std::uint64_t seed) {
    WorldDesc d;
    d.settings.dt = 1.0 / 240.0;
    d.forces.push_back(GravityDesc{{0.0, -kG, 0.0}});
    const double h = 0.4;
    d.planes.push_back({{0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 0.3, 0.5});
    d.planes.push_back({{-h, 0.0, 0.0}, {1.0, 0.0, 0.0}, 0.3, 0.5});
    d.planes.push_back({{h, 0.0, 0.0}, {-1.0, 0.0, 0.0}, 0.3, 0.5});
    d.planes.push_back({{0.0, 0.0, -h}, {0.0, 0.0, 1.0}, 0.3, 0.5});
    d.planes.push_back({{0.0, 0.0, h}, {0.0, 0.0, -1.0}, 0.3, 0.5});
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> across(-0.3, 0.3), up(0.1, 2.5);
    while (d.particles.size() < std::size_t(n)) {
        const double r = d.particles.size() % 3 == 0 ? 0.06 : 0.03;
        const Vec3d x{across(rng), up(rng), across(rng)};
        const bool free = std::none_of(
            d.particles.begin(), d.particles.end(),
            [&](const ParticleDesc& p) { return distance(p.position, x) < p.radius + r + 0.01; });
        if (free)
            d.particles.push_back(ball(x, r, {}, r == 0.06 ? 8.0 : 1.0));
    }
    d.collisions = collisions(0.03, 0.3, 0.5);
    return d;
}

TEST_CASE("a pile of two sizes settles without overlapping or sinking", "[collisions][radius]") {
    World<double> world = World<double>::create(mixed_pile(360, 5)).value();
    run_ok(world, 240 * 4);
    // Sampled every 0.5 s for 2 s: every ball at rest (below 0.05 m/s).
    for (int sample = 0; sample < 5; ++sample) {
        if (sample > 0)
            run_ok(world, 120);
        const ParticleStore<double>& s = world.particles();
        REQUIRE(s.has_radius());
        double deepest = 0.0, lowest = 1e9, fastest = 0.0, mean = 0.0;
        for (std::size_t i = 0; i < s.size(); ++i) {
            const double speed = length(velocity_of(world, i));
            fastest = std::max(fastest, speed);
            mean += speed / double(s.size());
            lowest = std::min(lowest, s.y[i] - s.radius[i]);
            for (std::size_t j = i + 1; j < s.size(); ++j) {
                const double reach = s.radius[i] + s.radius[j];
                deepest = std::max(
                    deepest,
                    (reach - distance(position_of(world, i), position_of(world, j))) / reach);
            }
        }
        std::cout << "pile of 360 balls of radii 0.03 and 0.06, " << 4.0 + 0.5 * sample
                  << " s: mean speed " << mean << " m/s (fastest " << fastest
                  << "), deepest overlap " << 100.0 * deepest
                  << "% of the contact distance, lowest bottom " << lowest << " m\n";
        CHECK(mean < 0.001);
        CHECK(fastest < 0.05);
        CHECK(deepest < 0.02);
        CHECK(lowest > -1e-9);
    }
}

TEST_CASE("a radius spawned at run time gets walls of its own, and snapshots carry the radii",
          "[collisions][radius][snapshot]") {
    // Small balls resting in the corners of the pile's box, one of a radius of its own.
    WorldDesc d = mixed_pile(0, 9);
    for (int k = 0; k < 4; ++k) {
        const double r = k == 0 ? 0.06 : 0.03;
        d.particles.push_back(ball({k % 2 ? 0.3 : -0.3, r, k / 2 ? 0.3 : -0.3}, r));
    }
    World<double> world = World<double>::create(d).value();
    run_ok(world, 60);
    // A ball of a radius nobody has, dropped in the middle: it lands on the floor at its
    // radius, and rests.
    const ParticleId big = world.spawn(ball({0.0, 1.0, 0.0}, 0.15));
    REQUIRE(world.plan().radii.size() == 2);
    const std::vector<std::uint8_t> snapshot = world.save_state();
    run_ok(world, 480);
    const std::size_t slot = *world.find(big);
    CHECK(std::abs(position_of(world, slot).y - 0.15) < 1e-9);
    CHECK(length(velocity_of(world, slot)) < 1e-9);
    World<double> again = World<double>::create(d).value();
    REQUIRE(again.load_state(snapshot));
    run_ok(again, 480);
    CHECK(again.state_hash() == world.state_hash());
    // A snapshot whose radius array holds a radius the world has no walls for is refused (the
    // array is the last in the snapshot: the last particle's radius is its last bytes).
    World<double> fresh = World<double>::create(d).value();
    std::vector<std::uint8_t> changed = snapshot;
    double last = 0.0;
    std::memcpy(&last, changed.data() + changed.size() - sizeof last, sizeof last);
    REQUIRE(last == 0.15);  // the spawned ball, the last to join
    const double wrong = 0.07;
    std::memcpy(changed.data() + changed.size() - sizeof wrong, &wrong, sizeof wrong);
    CHECK_FALSE(fresh.load_state(changed));
    CHECK(fresh.load_state(snapshot));
}

TEST_CASE("bad particle radii are located", "[collisions][radius]") {
    WorldDesc d;
    d.particles.push_back(ball({0.0, 0.0, 0.0}, 0.2));
    std::vector<DescError> errors = validate(d);
    REQUIRE(errors.size() == 1);  // a radius needs [collisions]
    CHECK(errors[0].path == "particles[0].radius");
    CHECK(errors[0].message.find("[collisions]") != std::string::npos);

    d.collisions = collisions(0.05, 0.5, 0.3);
    d.particles[0].radius = -1.0;
    errors = validate(d);
    REQUIRE(errors.size() == 1);
    CHECK(errors[0].path == "particles[0].radius");

    // A container too small for the largest ball, though large enough for the common radius.
    d.particles[0].radius = 0.5;
    SphereDesc container;
    container.radius = 0.4;
    container.inside = true;
    d.colliders.push_back(container);
    errors = validate(d);
    REQUIRE(errors.size() == 1);
    CHECK(errors[0].path == "colliders[0].radius");
    CHECK(errors[0].message.find("particles[0]") != std::string::npos);

    // At most kMaxRadii radii of their own.
    d.colliders.clear();
    d.particles.clear();
    for (std::size_t i = 0; i < kMaxRadii + 2; ++i)
        d.particles.push_back(ball({double(i), 0.0, 0.0}, 0.01 * double(i + 1)));
    errors = validate(d);
    REQUIRE(errors.size() == 1);
    CHECK(errors[0].path == "particles[" + std::to_string(kMaxRadii + 1) + "].radius");

    // And at run time: spawning a radius that no hollow collider holds is refused.
    d.particles.clear();
    container.radius = 1.0;
    d.colliders.push_back(container);
    World<double> world = World<double>::create(d).value();
    CHECK_THROWS_AS(world.spawn(ball({0.0, 0.0, 0.0}, 1.5)), std::invalid_argument);
    CHECK(world.spawn(ball({0.0, 0.0, 0.0}, 0.5)).valid());
}

}  // namespace
}  // namespace gust::test
