// The step plan: what auto picks, what is skipped, what is allocated; and the step's promise
// to allocate nothing once warm.
#include <array>
#include <cmath>

#include "engine/physics/emitter.h"
#include "gust/step_plan.h"
#include "tests/physics/allocation_counter.h"
#include "tests/physics/physics_test_support.h"

namespace gust::test {
namespace {

WorldDesc one_particle() {
    WorldDesc d;
    d.settings.dt = 1.0 / 60.0;
    d.particles.push_back({{0, 1, 0}, {1, 0, 0}, 1.0, 0.0, false});
    return d;
}

}  // namespace

TEST_CASE(
    "auto picks verlet for constant forces, boris for magnetic fields, implicit euler for "
    "springs too stiff for the step",
    "[plan]") {
    const FpTrapGuard traps;
    {
        WorldDesc d = one_particle();
        d.forces.push_back(GravityDesc{});
        const StepPlan plan = make_step_plan(d);
        CHECK(plan.integrator == Integrator::Verlet);
        CHECK(plan.constant_acceleration);
        CHECK_FALSE(plan.velocity_dependent);
    }
    {
        WorldDesc d = one_particle();
        d.particles[0].charge = 1.0;
        d.forces.push_back(GravityDesc{});
        d.forces.push_back(DragDesc{0.1});
        d.forces.push_back(MagneticDesc{});
        const StepPlan plan = make_step_plan(d);
        CHECK(plan.integrator == Integrator::Boris);
        CHECK(plan.needs_charge);
        CHECK(plan.velocity_dependent);
    }
    {
        // Charged emitter particles count as charge too.
        WorldDesc d = one_particle();
        EmitterDesc e;
        e.charge = {0.5, 1.0};
        d.emitters.push_back(e);
        d.forces.push_back(MagneticDesc{});
        CHECK(make_step_plan(d).integrator == Integrator::Boris);
    }
    for (double wh : {0.5, 0.99, 1.01, 5.0}) {
        Oscillator o;
        o.integrator = Integrator::Auto;
        o.stiffness = 400.0;  // w = 20 rad/s
        o.dt = wh / 20.0;
        const StepPlan plan = make_step_plan(o.desc());
        INFO("w h = " << wh << ": " << plan.reason);
        CHECK(plan.spring_omega_bound == Approx(20.0));
        CHECK(plan.integrator == (wh > 1.0 ? Integrator::ImplicitEuler : Integrator::Verlet));
    }
    {
        WorldDesc d = one_particle();
        d.settings.integrator = Integrator::Rk4;
        d.particles[0].charge = 1.0;
        d.forces.push_back(MagneticDesc{});
        CHECK(make_step_plan(d).integrator == Integrator::Rk4);  // a request is obeyed
    }
}

TEST_CASE("zero-strength forces enable nothing and allocate nothing", "[plan]") {
    const FpTrapGuard traps;
    WorldDesc d = one_particle();
    d.forces.push_back(GravityDesc{{0, 0, 0}});
    d.forces.push_back(DragDesc{0.0});
    d.forces.push_back(MagneticDesc{{0, 0, 0}});
    d.forces.push_back(VortexDesc{{0, 0, 0}, {0, 1, 0}, 0.0});
    VortexDesc uncoupled;
    uncoupled.coupling = 0.0;
    d.forces.push_back(uncoupled);
    TornadoDesc still;
    still.vortex.magnitude = 0.0;
    still.lift = 0.0;
    still.inflow = 0.0;
    d.forces.push_back(still);
    d.forces.push_back(AttractorDesc{{0, 0, 0}, 0.0, 0.1});
    d.forces.push_back(MagneticDesc{{0, 0, 1}});  // a field, but no charge anywhere
    const StepPlan plan = make_step_plan(d);
    CHECK_FALSE(plan.gravity);
    CHECK_FALSE(plan.drag);
    CHECK_FALSE(plan.magnetic);
    CHECK_FALSE(plan.fields);
    CHECK_FALSE(plan.attractors);
    CHECK_FALSE(plan.needs_charge);
    CHECK_FALSE(plan.needs_age);
    CHECK(plan.constant_acceleration);
    CHECK(plan.integrator == Integrator::Verlet);
    World<double> world = World<double>::create(d).value();
    CHECK_FALSE(world.particles().has_charge());
    CHECK_FALSE(world.particles().has_age());
    CHECK_FALSE(world.particles().has_emitter());
    // And it moves in a straight line, exactly.
    double x = 0.0;
    for (int k = 0; k < 60; ++k) {
        REQUIRE(world.step() == StepStatus::Ok);
        x = x + d.settings.dt * 1.0;
    }
    CHECK(position_of(world, 0) == Vec3d{x, 1, 0});
}

TEST_CASE("charge and age arrays exist exactly when something reads them", "[plan]") {
    const FpTrapGuard traps;
    WorldDesc d = one_particle();
    d.particles[0].charge = 1.0;
    d.forces.push_back(MagneticDesc{});
    EmitterDesc e;
    e.lifetime = {1.0, 2.0};
    d.emitters.push_back(e);
    World<float> world = World<float>::create(d).value();
    CHECK(world.particles().has_charge());
    CHECK(world.particles().has_age());
    CHECK(world.particles().has_emitter());
    CHECK(world.particles().charge.size() == world.particles().capacity());

    WorldDesc endless = one_particle();
    endless.emitters.push_back(EmitterDesc{});
    endless.settings.max_particles = 16;
    World<float> w2 = World<float>::create(endless).value();
    CHECK_FALSE(w2.particles().has_age());
    CHECK_FALSE(w2.particles().has_charge());
}

TEST_CASE("each force declares what it reads", "[plan]") {
    const FpTrapGuard traps;
    auto reads = [](const ForceDesc& f) {
        const ForceReads r = force_reads(f);
        return std::array<bool, 4>{r.position, r.velocity, r.time, r.charge};
    };
    using A = std::array<bool, 4>;
    CHECK(reads(GravityDesc{}) == A{false, false, false, false});
    CHECK(reads(DragDesc{}) == A{false, true, false, false});
    CHECK(reads(MagneticDesc{}) == A{false, true, false, true});
    CHECK(reads(VortexDesc{}) == A{true, true, false, false});
    CHECK(reads(TornadoDesc{}) == A{true, true, false, false});
    CHECK(reads(AttractorDesc{}) == A{true, false, false, false});
    // The plan follows: an attractor alone is position-dependent only.
    WorldDesc d = one_particle();
    d.forces.push_back(AttractorDesc{});
    CHECK_FALSE(make_step_plan(d).velocity_dependent);
    d.forces.push_back(VortexDesc{});
    CHECK(make_step_plan(d).velocity_dependent);
}

TEST_CASE("a lifetime range without an end allocates no age", "[plan]") {
    const FpTrapGuard traps;
    WorldDesc d = one_particle();
    EmitterDesc e;
    e.lifetime = {1.0, kInfinity};
    d.emitters.push_back(e);
    d.settings.max_particles = 8;
    CHECK_FALSE(make_step_plan(d).needs_age);
    CHECK(std::isinf(sample_emission(e, 1, 0, 0).lifetime));
}

TEST_CASE("the plan describes itself", "[plan]") {
    const FpTrapGuard traps;
    WorldDesc d = one_particle();
    d.forces.push_back(GravityDesc{});
    const std::string text = make_step_plan(d).describe();
    CHECK(text.find("integrator: verlet") != std::string::npos);
    CHECK(text.find("gravity:               yes") != std::string::npos);
}

TEMPLATE_TEST_CASE("step() allocates nothing once warm, for every integrator", "[plan][allocation]",
                   float, double) {
    const FpTrapGuard traps;
    for (Integrator integ : all_integrators()) {
        // Everything that has a scratch buffer: springs (damped), walls and colliders, emitters
        // with lifetimes and charge, every per-particle force.
        WorldDesc d;
        d.settings.dt = 1.0 / 120.0;
        d.settings.integrator = integ;
        d.particles.push_back({{0, 2, 0}, {}, 1.0, 0.0, true});
        d.particles.push_back({{0.5, 1.5, 0}, {0.1, 0, 0}, 1.0, 0.2, false});
        d.particles.push_back({{1.0, 1.2, 0.1}, {0, 0.2, 0}, 0.5, -0.1, false});
        d.springs.push_back({0, 1, 50.0, 0.5, -1.0});
        d.springs.push_back({1, 2, 40.0, 0.0, -1.0});
        d.forces.push_back(GravityDesc{});
        d.forces.push_back(DragDesc{0.05});
        d.forces.push_back(MagneticDesc{{0, 0, 0.5}});
        d.forces.push_back(VortexDesc{});
        d.forces.push_back(AttractorDesc{{0, 3, 0}, 0.5, 0.2});
        d.planes.push_back({{0, 0, 0}, {0, 1, 0}, 0.5, 0.3});
        d.planes.push_back({{-2, 0, 0}, {1, 0, 0}, 0.5, 0.3});
        // A collider of every kind where the particles go (the height field's sweep keeps a
        // buffer; none may allocate once warm).
        d.colliders.push_back(SphereDesc{{0.5, 0.6, 0}, 0.2});
        BoxDesc box;
        box.center = {-0.6, 0.4, 0};
        box.half_extents = {0.2, 0.2, 0.3};
        box.rotation = {0, 0, 25};
        d.colliders.push_back(box);
        box.center = {0, 2, 0};
        box.half_extents = {4, 4, 4};
        box.inside = true;
        d.colliders.push_back(box);
        d.colliders.push_back(CapsuleDesc{{0.3, 1.8, -0.5}, {0.3, 1.8, 0.5}, 0.15});
        HeightfieldDesc ground;
        ground.origin = {-2, 0.05, -2};
        ground.size = {4, 4};
        ground.heights = {{0, 0.1, 0.2, 0.1}, {0.1, 0.3, 0, 0.1}, {0.2, 0, 0.1, 0}};
        d.colliders.push_back(ground);
        EmitterDesc e;
        e.position = {0, 1, 0};
        e.rate = 200.0;
        e.spread = 0.5;
        e.speed = {1, 3};
        e.lifetime = {0.2, 0.5};
        e.charge = {-0.1, 0.1};
        e.bursts = {{0.1, 20}};
        d.emitters.push_back(e);
        World<TestType> world = World<TestType>::create(d).value();
        INFO(name_of(integ));
        // Warm: 1 s, in which particles have met every wall and collider (the height field's
        // sweep sizes its buffer at its first use).
        run_ok(world, 120);
        const ParticleStore<TestType>& s = world.particles();
        const void* x = s.x.data();
        const void* vz = s.vz.data();
        const void* age = s.age.data();
        const std::size_t capacity = s.capacity();
        const std::uint64_t before = allocation_count();
        run_ok(world, 300);
        CHECK(allocation_count() == before);
        CHECK(s.x.data() == x);
        CHECK(s.vz.data() == vz);
        CHECK(s.age.data() == age);
        CHECK(s.capacity() == capacity);
        CHECK(world.size() > 20);
    }
}

}  // namespace gust::test
