// Colliders: the root finder under the swept tests, impact times, points and normals against
// the closed form for every shape, bounces that return on time, containment at 1000 m/s in
// every hollow shape under every integrator, friction stop distances, resting without
// sinking, moving colliders and the events that name them.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>

#include "engine/physics/colliders/box.h"
#include "engine/physics/colliders/polynomial.h"
#include "tests/physics/physics_test_support.h"

namespace gust::test {
namespace {

WorldDesc dropped(const Vec3d& x, const Vec3d& v = {}, double dt = 1.0 / 240.0) {
    WorldDesc d;
    d.settings.dt = dt;
    d.settings.integrator = Integrator::Verlet;
    d.settings.events.impact = true;
    d.particles.push_back(particle_at(x, v));
    d.forces.push_back(GravityDesc{{0.0, -kG, 0.0}});
    return d;
}

/// The first impact event of a world, stepping at most `steps` steps.
template <typename T>
std::optional<Event> first_impact(World<T>& world, int steps) {
    for (int k = 0; k < steps; ++k) {
        REQUIRE(world.step() == StepStatus::Ok);
        for (const Event& e : world.events())
            if (e.kind == EventKind::Impact)
                return e;
    }
    return std::nullopt;
}

void require_near(const Vec3d& got, const Vec3d& want, double tol) {
    INFO("got (" << got.x << ", " << got.y << ", " << got.z << "), want (" << want.x << ", "
                 << want.y << ", " << want.z << ")");
    REQUIRE(length(got - want) < tol);
}

/// Drops a ball from rest at `from` under gravity onto a collider whose surface it meets at
/// height `contact_y` with normal `normal`; checks the time, point and normal of the impact.
void check_drop(const ColliderDesc& collider, const Vec3d& from, double contact_y,
                const Vec3d& normal, const std::string& name) {
    WorldDesc d = dropped(from);
    d.colliders.push_back(collider);
    World<double> world = World<double>::create(d).value();
    const std::optional<Event> e = first_impact(world, 2000);
    REQUIRE(e.has_value());
    const double t_star = std::sqrt(2.0 * (from.y - contact_y) / kG);
    std::cout << name << " drop from (" << from.x << ", " << from.y << ", " << from.z
              << "): impact time error " << std::abs(e->time - t_star) << " s\n";
    INFO(name << ": impact at " << e->time << " s, closed form " << t_star << " s");
    CHECK(std::abs(e->time - t_star) < 1e-9);
    require_near(e->position, {from.x, contact_y, from.z}, 1e-9);
    require_near(e->normal, normal, 1e-9);
    CHECK(to_string(e->collider) == name);
}

}  // namespace

TEST_CASE("the root finder finds every sign change of a quartic, in order, to the last bits",
          "[colliders][roots]") {
    // (s - 0.1)(s - 0.2)(s - 0.7)(s - 0.9): falls at 0.1 and 0.7, rises at 0.2 and 0.9.
    detail::Poly<double, 1> f1{{-0.1, 1.0}}, f2{{-0.2, 1.0}}, f3{{-0.7, 1.0}}, f4{{-0.9, 1.0}};
    const detail::Poly<double, 4> p = (f1 * f2) * (f3 * f4);
    std::vector<std::pair<double, bool>> roots;
    detail::for_each_root(p, 0.0, 1.0, [&](double s, bool falling) {
        roots.emplace_back(s, falling);
        return false;
    });
    REQUIRE(roots.size() == 4);
    const double want[] = {0.1, 0.2, 0.7, 0.9};
    for (int k = 0; k < 4; ++k) {
        CHECK(std::abs(roots[k].first - want[k]) < 4e-16);
        CHECK(roots[k].second == (k % 2 == 0));
    }
    CHECK(std::abs(detail::first_fall(p, 0.0, 1.0, [](double s) { return s > 0.5; }) - 0.7) <
          4e-16);
    // A double root (a grazing path) is a touch, not a crossing; one just below it crosses.
    const detail::Poly<double, 2> touch{{0.25, -1.0, 1.0}};  // (s - 0.5)^2
    CHECK(detail::first_fall(touch, 0.0, 1.0, [](double) { return true; }) < 0.0);
    const detail::Poly<double, 2> graze{{0.25 - 1e-12, -1.0, 1.0}};
    const double s = detail::first_fall(graze, 0.0, 1.0, [](double) { return true; });
    CHECK(std::abs(s - (0.5 - 1e-6)) < 1e-10);  // conditioning: eps / (2 sqrt(1e-12))
}

TEST_CASE("a ball dropped onto each shape hits at the closed-form time, point and normal",
          "[colliders][closed-form]") {
    const FpTrapGuard traps;
    // A sphere of radius 1 about the origin, from 2 m up, on its axis and off it.
    check_drop(SphereDesc{{0, 0, 0}, 1.0}, {0, 2, 0}, 1.0, {0, 1, 0}, "sphere:0");
    const double y = std::sqrt(0.75);
    check_drop(SphereDesc{{0, 0, 0}, 1.0}, {0.5, 2, 0}, y, {0.5, y, 0}, "sphere:0");
    // A box tilted 30 degrees about z: its top face n.x = 0.5 with n = (-sin 30, cos 30, 0).
    const double c30 = std::cos(std::numbers::pi / 6), s30 = std::sin(std::numbers::pi / 6);
    BoxDesc tilted;
    tilted.half_extents = {1.0, 0.5, 1.0};
    tilted.rotation = {0.0, 0.0, 30.0};
    check_drop(tilted, {0, 3, 0}, 0.5 / c30, {-s30, c30, 0}, "box:0");
    // A capsule along x of radius 0.5: on its cylinder, and on the cap about b = (1, 0, 0).
    const CapsuleDesc capsule{{-1, 0, 0}, {1, 0, 0}, 0.5};
    check_drop(capsule, {0.3, 2, 0}, 0.5, {0, 1, 0}, "capsule:0");
    check_drop(capsule, {1.3, 2, 0}, 0.4, {0.6, 0.8, 0}, "capsule:0");
    // A height field sloping up along x at 0.5 (bilinear, so exactly planar): h = 0.5 x.
    HeightfieldDesc slope;
    slope.size = {4.0, 1.0};
    slope.heights = {{0.0, 0.5, 1.0, 1.5, 2.0}, {0.0, 0.5, 1.0, 1.5, 2.0}};
    check_drop(slope, {1.3, 3, 0.5}, 0.65, normalized(Vec3d{-0.5, 1, 0}), "heightfield:0");
}

TEST_CASE("an elastic bounce off a sphere returns to its height on time", "[colliders][bounce]") {
    const FpTrapGuard traps;
    WorldDesc d = dropped({0, 2, 0});
    d.colliders.push_back(SphereDesc{{0, 0, 0}, 1.0, false, 1.0, 0.0});
    World<double> world = World<double>::create(d).value();
    const double t_star = std::sqrt(2.0 / kG);
    // Back at the top (v = 0) at 2 t*: step to just past it and fly back along the parabola.
    const auto steps = std::uint64_t(std::ceil(2.0 * t_star / d.settings.dt));
    run_ok(world, steps);
    const Vec3d x = position_of(world, 0), v = velocity_of(world, 0);
    const double apex_time = world.time() + v.y / kG;  // v.y = -g (t - t_apex)
    const double apex = x.y + v.y * v.y / (2.0 * kG);
    CHECK(std::abs(apex_time - 2.0 * t_star) < 1e-9);
    CHECK(std::abs(apex - 2.0) < 1e-9);
    CHECK(std::abs(x.x) < 1e-12);
}

namespace {

/// `count` particles inside a hollow shape at random points of a ball of radius `r0` about
/// the origin, with random directions at speeds up to 1000 m/s.
WorldDesc swarm(const ColliderDesc& container, Integrator integrator, std::size_t count,
                double r0) {
    WorldDesc d;
    d.settings.dt = 1.0 / 60.0;
    d.settings.integrator = integrator;
    d.forces.push_back(GravityDesc{{0.0, -kG, 0.0}});
    d.colliders.push_back(container);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    auto in_ball = [&](double radius) {
        for (;;) {
            const Vec3d p{unit(rng), unit(rng), unit(rng)};
            if (length_squared(p) <= 1.0 && length_squared(p) > 1e-6)
                return p * radius;
        }
    };
    for (std::size_t k = 0; k < count; ++k) {
        const Vec3d dir = normalized(in_ball(1.0));
        d.particles.push_back(particle_at(in_ball(r0), dir * (1000.0 * std::abs(unit(rng)))));
    }
    return d;
}

/// The signed distance inside a hollow shape (> 0 inside).
double inside_distance(const ColliderDesc& shape, const Vec3d& x) {
    if (const auto* s = std::get_if<SphereDesc>(&shape))
        return s->radius - length(x - s->center);
    if (const auto* c = std::get_if<CapsuleDesc>(&shape)) {
        const Vec3d ab = c->b - c->a;
        const double t = std::clamp(dot(x - c->a, ab) / dot(ab, ab), 0.0, 1.0);
        return c->radius - length(x - (c->a + t * ab));
    }
    const auto& b = std::get<BoxDesc>(shape);
    const auto axes = detail::box_axes(b.rotation);
    double margin = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
        const double p = dot(x - b.center, axes[i]);
        margin = std::min(margin, detail::coord(b.half_extents, i) - std::abs(p));
    }
    return margin;
}

/// The deepest a particle got outside a hollow shape, m (negative: never outside).
template <typename T>
double check_containment(const ColliderDesc& shape, Integrator integrator, std::size_t count,
                         int steps, const std::string& name) {
    const WorldDesc d = swarm(shape, integrator, count, 0.5);
    World<T> world = World<T>::create(d).value();
    // Rounding of a position about 1 m from the origin, and the contact band.
    const double slack = 64.0 * std::numeric_limits<T>::epsilon() + 2e-6;
    double worst = std::numeric_limits<double>::infinity();
    for (int k = 0; k < steps; ++k) {
        REQUIRE(world.step() == StepStatus::Ok);
        for (std::size_t i = 0; i < world.particles().size(); ++i)
            worst = std::min(worst, inside_distance(shape, position_of(world, i)));
    }
    INFO(name << " under " << name_of(integrator) << " in " << sizeof(T) * 8
              << "-bit: deepest outside " << -worst << " m");
    CHECK(worst > -slack);
    CHECK(world.particles().size() == count);
    return -worst;
}

}  // namespace

TEST_CASE("nothing leaves a hollow sphere, box or capsule at 1000 m/s, in double and float",
          "[colliders][containment]") {
    const FpTrapGuard traps;
    SphereDesc sphere{{0, 0, 0}, 1.0, true, 1.0, 0.0};
    BoxDesc box;
    box.half_extents = {1.0, 0.8, 0.7};
    box.rotation = {20.0, 35.0, -50.0};
    box.inside = true;
    box.restitution = 1.0;
    CapsuleDesc capsule{{-0.4, -0.3, 0.1}, {0.5, 0.4, -0.2}, 0.75, true, 1.0, 0.0};
    const std::vector<std::pair<ColliderDesc, std::string>> shapes = {
        {sphere, "sphere"}, {box, "box"}, {capsule, "capsule"}};
    for (const auto& [shape, name] : shapes) {
        // 10 000 particles under Verlet; 500 under every integrator.
        double deepest_double =
            check_containment<double>(shape, Integrator::Verlet, 10000, 20, name);
        double deepest_float = check_containment<float>(shape, Integrator::Verlet, 10000, 20, name);
        for (Integrator integrator : all_integrators()) {
            deepest_double = std::max(deepest_double,
                                      check_containment<double>(shape, integrator, 500, 20, name));
            deepest_float =
                std::max(deepest_float, check_containment<float>(shape, integrator, 500, 20, name));
        }
        std::cout << "hollow " << name << " at up to 1000 m/s, every integrator: deepest outside "
                  << deepest_double << " m in double, " << deepest_float << " m in float\n";
    }
}

TEST_CASE("colliders give the same bits on one thread and on two", "[colliders][threads]") {
    const FpTrapGuard traps;
    // Above the size at which the step splits its particles between threads.
    CapsuleDesc capsule{{-0.4, -0.3, 0.1}, {0.5, 0.4, -0.2}, 0.75, true, 0.9, 0.2};
    WorldDesc d = swarm(capsule, Integrator::Verlet, 40000, 0.5);
    d.colliders.push_back(SphereDesc{{0.1, 0.0, 0.0}, 0.2, false, 0.7, 0.1});
    d.settings.events.impact = true;
    std::uint64_t hashes[2] = {};
    std::size_t impacts[2] = {};
    for (unsigned threads : {1u, 2u}) {
        d.settings.threads = threads;
        World<double> world = World<double>::create(d).value();
        for (int k = 0; k < 10; ++k) {
            REQUIRE(world.step() == StepStatus::Ok);
            impacts[threads - 1] += world.events().size();
        }
        hashes[threads - 1] = world.state_hash();
    }
    CHECK(hashes[0] == hashes[1]);
    CHECK(impacts[0] == impacts[1]);
    CHECK(impacts[0] > 40000);
}

TEST_CASE("friction stops a particle on a tilted box face at the closed-form distance",
          "[colliders][friction]") {
    const FpTrapGuard traps;
    // The top face of a box turned 20 degrees about z has the normal n = (-sin, cos, 0) and
    // runs downhill along -(cos, sin, 0); sent downhill at 2 m/s, a particle on it slows at
    // g (mu cos - sin) and stops after v0^2 / (2 g (mu cos - sin)).
    const double theta = 20.0 * std::numbers::pi / 180.0, mu = 0.6, v0 = 2.0;
    BoxDesc box;
    box.half_extents = {5.0, 0.5, 5.0};
    box.rotation = {0.0, 0.0, 20.0};
    box.friction = mu;
    box.restitution = 0.0;
    const Vec3d n{-std::sin(theta), std::cos(theta), 0.0};
    const Vec3d down{-std::cos(theta), -std::sin(theta), 0.0};
    const Vec3d start = 0.5 * n;  // on the face, above the centre
    WorldDesc d = dropped(start, v0 * down);
    d.colliders.push_back(box);
    World<double> world = World<double>::create(d).value();
    run_ok(world, 480);
    const double stop = v0 * v0 / (2.0 * kG * (mu * std::cos(theta) - std::sin(theta)));
    const Vec3d x = position_of(world, 0);
    INFO("slid " << dot(x - start, down) << " m, closed form " << stop << " m");
    CHECK(std::abs(dot(x - start, down) - stop) < 1e-9);
    CHECK(std::abs(dot(x, n) - 0.5) < 1e-12);
    CHECK(length(velocity_of(world, 0)) == 0.0);
}

TEST_CASE("a particle rests at the bottom of a hollow sphere without sinking or jitter",
          "[colliders][contact]") {
    const FpTrapGuard traps;
    WorldDesc d = dropped({0, -1, 0});
    d.colliders.push_back(SphereDesc{{0, 0, 0}, 1.0, true, 0.3, 0.5});
    World<double> world = World<double>::create(d).value();
    double worst = 0.0;
    for (int k = 0; k < 2400; ++k) {
        REQUIRE(world.step() == StepStatus::Ok);
        worst = std::max(worst, length(position_of(world, 0) - Vec3d{0, -1, 0}));
    }
    INFO("largest distance from the bottom over 10 s: " << worst << " m");
    CHECK(worst < 1e-12);
    CHECK(length(velocity_of(world, 0)) < 1e-12);
}

TEST_CASE("a frictionless bead in a hollow sphere swings without losing or gaining energy",
          "[colliders][contact]") {
    const FpTrapGuard traps;
    // Released at 30 degrees from the bottom of a sphere of radius 1: a spherical pendulum
    // whose energy m g y + m v^2 / 2 the sliding contact keeps.
    const double a = std::numbers::pi / 6;
    WorldDesc d = dropped({std::sin(a), -std::cos(a), 0});
    d.colliders.push_back(SphereDesc{{0, 0, 0}, 1.0, true, 0.0, 0.0});
    World<double> world = World<double>::create(d).value();
    const double e0 = -kG * std::cos(a);
    double worst = 0.0, lowest = 0.0;
    for (int k = 0; k < 2400; ++k) {
        REQUIRE(world.step() == StepStatus::Ok);
        const Vec3d x = position_of(world, 0), v = velocity_of(world, 0);
        worst = std::max(worst, std::abs(kG * x.y + dot(v, v) / 2.0 - e0));
        lowest = std::min(lowest, x.y);
        CHECK(std::abs(length(x) - 1.0) < 1e-9);
    }
    std::cout << "bead in a hollow sphere: largest energy error over 10 s " << worst
              << " J/kg of a swing of " << kG * (1.0 - std::cos(a)) << " J/kg\n";
    CHECK(worst < 1e-2 * kG * (1.0 - std::cos(a)));
    CHECK(lowest < -0.999);  // it swung through the bottom
}

TEST_CASE(
    "a moving sphere bats a resting particle away at twice its speed, and the event "
    "names it",
    "[colliders][moving]") {
    const FpTrapGuard traps;
    WorldDesc d;
    d.settings.dt = 1.0 / 240.0;
    d.settings.events.impact = true;
    d.particles.push_back(particle_at({2, 0, 0}));
    d.colliders.push_back(SphereDesc{{0, 5, 0}, 0.5});  // sphere:0, out of the way
    World<double> world = World<double>::create(d).value();
    const SphereId bat = world.add_sphere(SphereDesc{{0, 0, 0}, 1.0, false, 1.0, 0.0}, {3, 0, 0});
    CHECK(bat.value == 1);
    // The sphere's surface reaches x = 2 at t = 1/3 s.
    std::optional<Event> e = first_impact(world, 240);
    REQUIRE(e.has_value());
    CHECK(to_string(e->collider) == "sphere:1");
    CHECK(std::abs(e->time - 1.0 / 3.0) < 1e-9);
    require_near(e->velocity_after, {6, 0, 0}, 1e-9);
    require_near(velocity_of(world, 0), {6, 0, 0}, 1e-9);
}

TEST_CASE("a scene without colliders describes none, and one with colliders says so",
          "[colliders][plan]") {
    WorldDesc d = dropped({0, 1, 0});
    CHECK_FALSE(make_step_plan(d).colliders);
    d.colliders.push_back(SphereDesc{});
    CHECK(make_step_plan(d).colliders);
    CHECK(make_step_plan(d).describe().find("colliders:             yes") != std::string::npos);
}

}  // namespace gust::test
