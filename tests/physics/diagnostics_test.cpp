// Diagnostics and state: energy, the non-finite check, snapshots and the state hash, the
// denormal flush.
#include <cmath>
#include <cstring>
#include <limits>

#include "tests/physics/physics_test_support.h"

namespace gust::test {
namespace {

/// A scene with a bit of everything, for snapshot and determinism checks.
WorldDesc busy_scene(Integrator integ) {
    WorldDesc d;
    d.settings.dt = 1.0 / 240.0;
    d.settings.integrator = integ;
    d.settings.seed = 1234;
    d.particles.push_back({{0, 3, 0}, {}, 1.0, 0.0, true});
    d.particles.push_back({{0.4, 2.6, 0}, {0.3, 0, 0.1}, 0.8, 0.0, false});
    d.particles.push_back({{0.9, 2.3, 0.2}, {0, 0, -0.2}, 1.2, 0.0, false});
    d.springs.push_back({0, 1, 60.0, 0.3, -1.0});
    d.springs.push_back({1, 2, 45.0, 0.1, -1.0});
    d.forces.push_back(GravityDesc{});
    d.forces.push_back(DragDesc{0.02});
    d.forces.push_back(VortexDesc{{0, 0, 0}, {0, 1, 0}, 0.8, 1.0, 0.1, 0.5});
    d.planes.push_back({{0, 0, 0}, {0, 1, 0}, 0.6, 0.3});
    d.planes.push_back({{2, 0, 0}, {-1, 0, 0}, 0.6, 0.3});
    d.planes.push_back({{-2, 0, 0}, {1, 0, 0}, 0.6, 0.3});
    EmitterDesc e;
    e.shape = EmitterShape::Cone;
    e.position = {0, 0.5, 0};
    e.spread = 0.6;
    e.speed = {2.0, 4.0};
    e.rate = 150.0;
    e.lifetime = {1.0, 3.0};
    e.bursts = {{2.0, 50}};
    d.emitters.push_back(e);
    return d;
}

}  // namespace

TEST_CASE("energy reports kinetic, gravitational and spring energy", "[diagnostics]") {
    const FpTrapGuard traps;
    Oscillator o;
    o.mass = 2.0;
    o.stiffness = 8.0;
    o.offset = 0.25;
    o.velocity = 1.5;
    WorldDesc d = o.desc();
    d.forces.push_back(GravityDesc{{0, -kG, 0}});
    d.particles[1].position.y = 3.0;
    World<double> world = World<double>::create(d).value();
    const Energy e = world.energy();
    CHECK(e.kinetic == Approx(0.5 * 2.0 * 1.5 * 1.5));
    const double stretched = std::sqrt(1.25 * 1.25 + 9.0) - 1.0;
    CHECK(e.potential == Approx(2.0 * kG * 3.0 + 0.5 * 8.0 * stretched * stretched));
    CHECK(e.total() == Approx(e.kinetic + e.potential));
}

TEST_CASE("a blow-up stops with NonFinite, naming the step, the particle id and the quantity",
          "[diagnostics]") {
    // No FP traps here: the point is to let the state overflow and see it reported.
    Oscillator o;
    o.integrator = Integrator::SymplecticEuler;
    o.stiffness = 100.0;
    o.dt = 0.5;  // w h = 5: far beyond the limit of 2
    WorldDesc d = o.desc();
    d.particles.insert(d.particles.begin(), {{5, 5, 5}, {}, 1.0, 0.0, false});  // a bystander
    d.springs[0] = {2, 1, 100.0, 0.0, 1.0};
    World<double> world = World<double>::create(d).value();
    StepStatus status = StepStatus::Ok;
    std::uint64_t last_ok = 0;
    Vec3d last_x;
    while (status == StepStatus::Ok && world.steps() < 10000) {
        last_x = position_of(world, 2);
        last_ok = world.steps();
        status = world.step();
    }
    REQUIRE(status == StepStatus::NonFinite);
    const Failure& f = world.failure();
    CHECK(f.step == last_ok + 1);
    CHECK(f.step == world.steps());
    CHECK(f.particle_id == 2);
    CHECK(is_finite(last_x));
    // The quantity is the particle's first non-finite one in (x, y, z, vx, vy, vz) order.
    const Vec3d x = position_of(world, 2), v = velocity_of(world, 2);
    const double values[6] = {x.x, x.y, x.z, v.x, v.y, v.z};
    const char* names[6] = {"position.x", "position.y", "position.z",
                            "velocity.x", "velocity.y", "velocity.z"};
    int first = 0;
    while (first < 6 && std::isfinite(values[first]))
        ++first;
    REQUIRE(first < 6);
    CHECK(f.quantity == names[first]);
    CHECK(is_finite(position_of(world, 0)));  // the bystander is fine
    // The world stays where it stopped.
    const std::uint64_t hash = world.state_hash();
    CHECK(world.step() == StepStatus::NonFinite);
    CHECK(world.state_hash() == hash);
    CHECK(world.steps() == f.step);
}

TEST_CASE("a non-finite velocity is reported as such", "[diagnostics]") {
    WorldDesc d;
    d.settings.dt = 10.0;
    d.particles.push_back({{0, 0, 0}, {0, 0, 1e300}, 1.0, 0.0, false});
    d.particles.push_back({{0, 0, 0}, {0, 0, 0}, 1.0, 0.0, false});
    // v1 = v0 + h a overflows; x1 = x0 + h v0 = 1e301 does not.
    d.forces.push_back(GravityDesc{{0.0, 0.0, 1e308}});
    d.settings.integrator = Integrator::Euler;
    World<double> world = World<double>::create(d).value();
    StepStatus status = StepStatus::Ok;
    while (status == StepStatus::Ok && world.steps() < 10)
        status = world.step();
    REQUIRE(status == StepStatus::NonFinite);
    CHECK(world.failure().particle_id == 0);
    CHECK(world.failure().quantity == "velocity.z");
    CHECK(world.failure().step == 1);
}

TEMPLATE_TEST_CASE("a snapshot at step 5000 resumes to the same hash at 10000 as the whole run",
                   "[diagnostics][snapshot]", float, double) {
    const FpTrapGuard traps;
    for (Integrator integ : {Integrator::Auto, Integrator::Verlet, Integrator::Boris,
                             Integrator::Rk4, Integrator::ImplicitEuler}) {
        INFO(name_of(integ));
        const WorldDesc d = busy_scene(integ);
        World<TestType> whole = World<TestType>::create(d).value();
        World<TestType> first = World<TestType>::create(d).value();
        for (int k = 0; k < 5000; ++k) {
            const StepStatus s1 = whole.step(), s2 = first.step();
            REQUIRE(s1 != StepStatus::NonFinite);
            REQUIRE(s1 == s2);
        }
        REQUIRE(whole.state_hash() == first.state_hash());
        const std::vector<std::uint8_t> snapshot = first.save_state();
        World<TestType> resumed = World<TestType>::create(d).value();
        REQUIRE(resumed.load_state(snapshot));
        CHECK(resumed.state_hash() == whole.state_hash());
        CHECK(resumed.steps() == 5000);
        for (int k = 0; k < 5000; ++k) {
            const StepStatus s1 = whole.step(), s2 = resumed.step();
            REQUIRE(s1 != StepStatus::NonFinite);
            REQUIRE(s1 == s2);
        }
        CHECK(whole.size() > 100);
        CHECK(resumed.state_hash() == whole.state_hash());
        CHECK(resumed.save_state() == whole.save_state());
    }
}

TEST_CASE("load_state refuses bytes from another scene, scalar type or a truncated file",
          "[diagnostics][snapshot]") {
    const FpTrapGuard traps;
    World<double> a = World<double>::create(busy_scene(Integrator::Auto)).value();
    run_ok(a, 100);
    std::vector<std::uint8_t> bytes = a.save_state();
    World<double> b = World<double>::create(busy_scene(Integrator::Auto)).value();
    const std::uint64_t fresh = b.state_hash();
    std::vector<std::uint8_t> cut(bytes.begin(), bytes.end() - 3);
    CHECK_FALSE(b.load_state(cut));
    CHECK(b.state_hash() == fresh);  // untouched
    World<float> f = World<float>::create(busy_scene(Integrator::Auto)).value();
    CHECK_FALSE(f.load_state(bytes));
    WorldDesc other = busy_scene(Integrator::Auto);
    other.emitters.push_back(EmitterDesc{});
    other.settings.max_particles = 2000;
    World<double> c = World<double>::create(other).value();
    CHECK_FALSE(c.load_state(bytes));
    CHECK(b.load_state(bytes));
    CHECK(b.state_hash() == a.state_hash());
}

TEST_CASE("the same scene and seed give the same hash, another seed another", "[diagnostics]") {
    const FpTrapGuard traps;
    WorldDesc d = busy_scene(Integrator::Auto);
    World<double> a = World<double>::create(d).value();
    World<double> b = World<double>::create(d).value();
    run_ok(a, 600);
    run_ok(b, 600);
    CHECK(a.state_hash() == b.state_hash());
    d.settings.seed = 99;
    World<double> c = World<double>::create(d).value();
    run_ok(c, 600);
    CHECK(c.state_hash() != a.state_hash());
}

TEST_CASE("denormals are flushed to zero inside the step and only there", "[diagnostics]") {
    const FpTrapGuard traps;
    const double tiny = std::numeric_limits<double>::denorm_min() * 1e6;  // a denormal
    REQUIRE(std::fpclassify(tiny) == FP_SUBNORMAL);
    WorldDesc d;
    d.settings.dt = 0.1;
    d.particles.push_back({{0, 0, 0}, {tiny, 0, 0}, 1.0, 0.0, false});
    d.forces.push_back(DragDesc{0.5});
    World<double> world = World<double>::create(d).value();
    REQUIRE(world.step() == StepStatus::Ok);
    // With denormals as zero the velocity reads as 0 and every product with it is 0.
    CHECK(velocity_of(world, 0).x == 0.0);
    CHECK(position_of(world, 0).x == 0.0);
    // Outside the step the mode is restored.
    volatile double half = 0.5;
    CHECK(tiny * half != 0.0);
}

}  // namespace gust::test
