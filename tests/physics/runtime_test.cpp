// The world that game code drives: spawn, kill and find across swap-removal, bursts, moving
// and keyframed emitters, emitter activity, forces and planes changed at run time, run-time
// checks, snapshots after changes, and a steady state that allocates nothing.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <numbers>
#include <set>
#include <stdexcept>
#include <vector>

#include "engine/physics/emitter.h"
#include "tests/physics/allocation_counter.h"
#include "tests/physics/physics_test_support.h"

using namespace gust;
using namespace gust::test;

namespace {

/// A crowd big enough for the kernels to split it between threads, with lifetimes (so deaths
/// swap-remove) and a floor.
WorldDesc crowd(unsigned threads) {
    WorldDesc d;
    d.settings.dt = 1.0 / 120.0;
    d.settings.threads = threads;
    d.settings.max_particles = 40000;
    d.forces.push_back(GravityDesc{{0.0, -kG, 0.0}});
    d.planes.push_back(PlaneDesc{{0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 0.5, 0.2});
    for (int i = 0; i < 8; ++i)
        d.particles.push_back(particle_at({double(i), 1.0, 0.0}));
    EmitterDesc e;
    e.shape = EmitterShape::Box;
    e.position = {0.0, 2.0, 0.0};
    e.half_extents = {3.0, 1.0, 3.0};
    e.spread = std::numbers::pi;
    e.speed = {0.0, 4.0};
    e.lifetime = {0.2, 1.5};
    e.bursts = {Burst{0.0, 30000}};
    e.rate = 2000.0;
    d.emitters.push_back(e);
    return d;
}

/// find(id) is the slot holding id for every live particle (one assertion: this runs over
/// tens of thousands of particles a step, also under the sanitizers).
template <typename T>
void require_ids_found(const World<T>& world) {
    const ParticleStore<T>& s = world.particles();
    std::size_t lost = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const auto slot = world.find(ParticleId{s.id[i]});
        lost += !slot || *slot != i;
    }
    REQUIRE(lost == 0);
}

WorldDesc still_emitter(double rate, double dt, std::uint32_t max_particles = 100000) {
    WorldDesc d;
    d.settings.dt = dt;
    EmitterDesc e;
    e.rate = rate;
    e.speed = {0.0, 0.0};
    d.emitters.push_back(e);
    d.settings.max_particles = max_particles;
    return d;
}

}  // namespace

TEMPLATE_TEST_CASE("find follows every particle across spawns, kills and swap-removal",
                   "[runtime][ids]", float, double) {
    const FpTrapGuard traps;
    std::uint64_t hashes[2] = {};
    for (unsigned threads : {1u, 2u}) {
        INFO(threads << " threads");
        World<TestType> world = World<TestType>::create(crowd(threads)).value();
        std::set<std::uint32_t> killed, spawned;
        std::uint32_t highest = 0;
        for (int k = 0; k < 120; ++k) {
            const ParticleStore<TestType>& s = world.particles();
            // Kill every 97th live particle, spawn a few, and check the bookkeeping at once.
            for (std::size_t i = k % 97; i < s.size(); i += 97) {
                const ParticleId id{s.id[i]};
                if (killed.insert(id.value).second)
                    REQUIRE(world.kill(id));
            }
            std::size_t again = 0;
            for (std::uint32_t id : killed)
                again += world.kill(ParticleId{id});  // dead, or already killed: false
            REQUIRE(again == 0);
            for (int j = 0; j < 3; ++j) {
                const ParticleId id = world.spawn(particle_at({0.1 * j, 3.0, 0.5}));
                REQUIRE(id.valid());
                REQUIRE(spawned.insert(id.value).second);
                const auto slot = world.find(id);
                REQUIRE(slot);  // alive at once
                REQUIRE(*slot == world.size() - 1);
            }
            REQUIRE(world.step() == StepStatus::Ok);
            require_ids_found(world);
            std::size_t found = 0;
            for (std::uint32_t id : killed)
                found += world.find(ParticleId{id}).has_value();
            REQUIRE(found == 0);
            for (std::size_t i = 0; i < world.size(); ++i)
                highest = std::max(highest, world.particles().id[i]);
        }
        CHECK(highest > 30000);
        CHECK_FALSE(world.find(ParticleId{}));
        hashes[threads - 1] = world.state_hash();
    }
    CHECK(hashes[0] == hashes[1]);
}

TEST_CASE("a killed particle is removed at the next step's start, with a death event",
          "[runtime][ids]") {
    WorldDesc d;
    d.settings.dt = 0.01;
    d.settings.events.death = true;
    d.forces.push_back(GravityDesc{{0.0, -kG, 0.0}});
    for (int i = 0; i < 4; ++i)
        d.particles.push_back(particle_at({double(i), 10.0, 0.0}));
    World<double> world = World<double>::create(d).value();
    run_ok(world, 10);
    const Vec3d before = position_of(world, 1);
    const Vec3d v_before = velocity_of(world, 1);
    REQUIRE(world.kill(ParticleId{1}));
    REQUIRE(world.find(ParticleId{1}));  // still there until the step
    REQUIRE(world.step() == StepStatus::Ok);
    CHECK_FALSE(world.find(ParticleId{1}));
    CHECK(world.size() == 3);
    require_ids_found(world);
    REQUIRE(world.events().size() == 1);
    const Event& e = world.events()[0];
    CHECK(e.kind == EventKind::Death);
    CHECK(e.particle == ParticleId{1});
    CHECK(e.step == 11);
    CHECK(e.time == Approx(0.1).epsilon(1e-15));
    CHECK(e.position == before);  // where it was: the step did not move it
    CHECK(e.velocity == v_before);
    CHECK_FALSE(e.source);
}

TEST_CASE("emit fires exactly its count at the next step's start", "[runtime][emitter]") {
    WorldDesc d;
    d.settings.dt = 1.0 / 60.0;
    d.settings.events.birth = true;
    d.settings.max_particles = 1000;
    EmitterDesc e;
    e.speed = {1.0, 2.0};
    e.spread = 0.3;
    d.emitters.push_back(e);
    World<double> world = World<double>::create(d).value();
    run_ok(world, 5);
    CHECK(world.size() == 0);
    world.emit(EmitterId{0}, 250);
    REQUIRE(world.step() == StepStatus::Ok);
    CHECK(world.size() == 250);
    REQUIRE(world.events().size() == 250);
    for (const Event& b : world.events()) {
        CHECK(b.kind == EventKind::Birth);
        CHECK(b.time == double(world.steps() - 1) * d.settings.dt);
        CHECK(b.source == EmitterId{0});
    }
    REQUIRE(world.step() == StepStatus::Ok);
    CHECK(world.size() == 250);  // once
    // A burst beyond the capacity is dropped at once and counted, whatever its size.
    world.emit(EmitterId{0}, 4000000000u);
    CHECK(world.step() == StepStatus::CapacityReached);
    CHECK(world.size() == 1000);
    CHECK(world.dropped_spawns() == 4000000000u - 750);
    CHECK_THROWS_AS(world.emit(EmitterId{7}, 1), std::out_of_range);
}

TEST_CASE("an inactive emitter spawns nothing and releases no backlog", "[runtime][emitter]") {
    World<double> world = World<double>::create(still_emitter(100.0, 0.01)).value();
    run_ok(world, 100);
    CHECK(world.size() == 100);
    world.set_emitter_active(EmitterId{0}, false);
    run_ok(world, 100);
    CHECK(world.size() == 100);
    world.set_emitter_active(EmitterId{0}, true);
    REQUIRE(world.step() == StepStatus::Ok);
    CHECK(world.size() == 101);  // one step's worth, not a second's
    run_ok(world, 99);
    CHECK(world.size() == 200);
}

TEST_CASE("a moving emitter leaves an even stream", "[runtime][emitter]") {
    // Particles at rest from an emitter sliding along x at u: particle k is born at t_k = k / R
    // where the emitter is then, so the stream is spaced u / R whatever the step.
    const double rate = 1000.0, u = 3.0, dt = 1.0 / 60.0;
    World<double> world = World<double>::create(still_emitter(rate, dt)).value();
    for (int k = 1; k <= 60; ++k) {
        world.set_emitter_transform(EmitterId{0}, {u * double(k) * dt, 0.0, 0.0}, {0.0, 1.0, 0.0});
        REQUIRE(world.step() == StepStatus::Ok);
    }
    const ParticleStore<double>& s = world.particles();
    REQUIRE(s.size() == 1000);
    std::vector<double> x(s.x.begin(), s.x.begin() + 1000);
    std::sort(x.begin(), x.end());
    double worst = 0.0;
    for (std::size_t i = 1; i < x.size(); ++i)
        worst = std::max(worst, std::abs((x[i] - x[i - 1]) - u / rate));
    INFO("largest deviation from the spacing u / R: " << worst);
    CHECK(worst < 1e-9);

    // The same for a still emitter shooting particles at speed c: spaced c / R along the jet.
    WorldDesc jet = still_emitter(rate, dt);
    jet.emitters[0].speed = {5.0, 5.0};
    jet.emitters[0].direction = {1.0, 0.0, 0.0};
    World<double> stream = World<double>::create(jet).value();
    run_ok(stream, 30);
    const ParticleStore<double>& js = stream.particles();
    std::vector<double> jx(js.x.begin(), js.x.begin() + std::ptrdiff_t(js.size()));
    std::sort(jx.begin(), jx.end());
    worst = 0.0;
    for (std::size_t i = 1; i < jx.size(); ++i)
        worst = std::max(worst, std::abs((jx[i] - jx[i - 1]) - 5.0 / rate));
    CHECK(jx.size() == 500);
    CHECK(worst < 1e-9);
}

TEST_CASE("a keyframed path puts each particle where the path is at its birth",
          "[runtime][emitter]") {
    WorldDesc d = still_emitter(200.0, 1.0 / 50.0);
    d.settings.events.birth = true;
    d.emitters[0].path = {PathKey{0.0, {0.0, 0.0, 0.0}}, PathKey{1.0, {2.0, 0.0, 0.0}},
                          PathKey{2.0, {2.0, 2.0, 0.0}}};
    World<double> world = World<double>::create(d).value();
    std::size_t births = 0;
    for (int k = 0; k < 150; ++k) {
        REQUIRE(world.step() == StepStatus::Ok);
        for (const Event& b : world.events()) {
            const Vec3d want = path_position(d.emitters[0].path, b.time);
            REQUIRE(distance(b.position, want) < 1e-12);
            const auto slot = world.find(b.particle);
            REQUIRE(slot);
            REQUIRE(distance(position_of(world, *slot), want) < 1e-12);  // at rest since
            ++births;
        }
    }
    CHECK(births == 600);
    // Clamped after the last key.
    CHECK(distance(path_position(d.emitters[0].path, 7.0), {2.0, 2.0, 0.0}) == 0.0);
}

TEST_CASE("forces added, changed and removed at run time act from the next step",
          "[runtime][forces]") {
    WorldDesc d;
    d.settings.dt = 0.01;
    d.particles.push_back(particle_at({0.0, 100.0, 0.0}));
    World<double> world = World<double>::create(d).value();
    run_ok(world, 10);
    CHECK(velocity_of(world, 0) == Vec3d{});
    CHECK_FALSE(world.plan().gravity);
    const ForceId g = world.add_force(GravityDesc{{0.0, -10.0, 0.0}});
    CHECK(g == ForceId{0});
    CHECK(world.plan().gravity);
    run_ok(world, 100);
    CHECK(velocity_of(world, 0).y == Approx(-10.0).epsilon(1e-12));
    world.set_force(g, GravityDesc{{0.0, -20.0, 0.0}});
    run_ok(world, 100);
    CHECK(velocity_of(world, 0).y == Approx(-30.0).epsilon(1e-12));
    const ForceId drag = world.add_force(DragDesc{0.5});
    CHECK(drag == ForceId{1});
    CHECK(world.plan().drag);
    world.remove_force(g);
    world.remove_force(drag);
    CHECK_FALSE(world.plan().gravity);
    const Vec3d v = velocity_of(world, 0);
    run_ok(world, 50);
    CHECK(velocity_of(world, 0) == v);  // no force: it coasts
    CHECK_THROWS_AS(world.remove_force(g), std::out_of_range);
    CHECK(world.add_force(DragDesc{0.1}) == ForceId{2});  // ids are never reused
}

TEST_CASE("a broken run-time description throws naming the field and changes nothing",
          "[runtime][validate]") {
    WorldDesc d;
    d.planes.push_back(PlaneDesc{});
    d.emitters.push_back(EmitterDesc{});
    World<double> world = World<double>::create(d).value();
    const std::uint64_t hash = world.state_hash();
    auto message_of = [](auto&& call) {
        try {
            call();
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string("no exception");
    };
    CHECK_THAT(message_of([&] {
                   world.add_plane(PlaneDesc{{0, 0, 0}, {0, 0, 0}});
               }),
               Catch::Contains("planes[1].normal"));
    CHECK_THAT(message_of([&] {
                   world.set_plane(PlaneId{0}, PlaneDesc{}, {0.0, NAN, 0.0});
               }),
               Catch::Contains("planes[0].velocity"));
    CHECK_THAT(message_of([&] { world.spawn(particle_at({}, {}, -1.0)); }),
               Catch::Contains("particle.mass"));
    CHECK_THAT(message_of([&] { world.add_force(DragDesc{-1.0}); }),
               Catch::Contains("forces[0].coefficient"));
    CHECK_THAT(message_of([&] {
                   world.set_emitter_transform(EmitterId{0}, {0, 0, 0}, {0, 0, 0});
               }),
               Catch::Contains("emitters[0].direction"));
    CHECK(world.state_hash() == hash);
    CHECK(world.size() == 0);
    CHECK(world.plan().planes);
    CHECK_FALSE(world.plan().drag);
    CHECK_THROWS_AS(world.remove_plane(PlaneId{5}), std::out_of_range);
}

TEST_CASE("a moving plane bounces a particle off its relative velocity", "[runtime][planes]") {
    // A particle at rest at y = 1, a floor rising at u from y = 0 with restitution 1: they
    // meet at t = 1 / u, and the particle leaves at 2 u (the elastic bounce off a moving wall).
    const double u = 2.0;
    WorldDesc d;
    d.settings.dt = 1.0 / 64.0;
    d.settings.events.impact = true;
    d.particles.push_back(particle_at({0.0, 1.0, 0.0}));
    World<double> world = World<double>::create(d).value();
    const PlaneId floor = world.add_plane(PlaneDesc{{0, 0, 0}, {0, 1, 0}, 1.0, 0.0}, {0.0, u, 0.0});
    CHECK(floor == PlaneId{0});
    std::vector<Event> impacts;
    for (int k = 0; k < 64; ++k) {
        REQUIRE(world.step() == StepStatus::Ok);
        impacts.insert(impacts.end(), world.events().begin(), world.events().end());
    }
    REQUIRE(impacts.size() == 1);
    CHECK(impacts[0].time == Approx(1.0 / u).margin(1e-12));
    CHECK(impacts[0].position.y == Approx(1.0).margin(1e-12));
    CHECK(impacts[0].velocity_after.y == Approx(2.0 * u).margin(1e-12));
    CHECK(to_string(impacts[0].collider) == "plane:0");
    // At t = 1 the floor is at 2, the particle at 1 + 2 u (1 - 1/u) = 3.
    CHECK(position_of(world, 0).y == Approx(3.0).margin(1e-12));
    CHECK(velocity_of(world, 0).y == Approx(2.0 * u).margin(1e-12));
    // Stopped and removed, the plane no longer acts.
    world.set_plane(floor, PlaneDesc{{0, 5, 0}, {0, -1, 0}, 1.0, 0.0});
    run_ok(world, 64);
    CHECK(velocity_of(world, 0).y == Approx(-2.0 * u).margin(1e-12));
    world.remove_plane(floor);
    CHECK_FALSE(world.plan().planes);
}

TEMPLATE_TEST_CASE("a snapshot after run-time changes continues bit-identically",
                   "[runtime][snapshot]", float, double) {
    const FpTrapGuard traps;
    WorldDesc d = crowd(1);
    d.settings.events = {.birth = true, .death = true, .impact = true};
    d.emitters[0].bursts = {Burst{0.0, 500}};
    EmitterDesc sparks;
    sparks.trigger = EmitterTrigger::Impact;
    sparks.parent = EmitterId{0};
    sparks.count = 2;
    sparks.spread = std::numbers::pi;
    sparks.speed = {0.5, 1.0};
    sparks.lifetime = {0.1, 0.3};
    sparks.inherit_velocity = 0.5;
    d.emitters.push_back(sparks);
    World<TestType> a = World<TestType>::create(d).value();
    run_ok(a, 60);
    a.add_force(DragDesc{0.05});
    a.add_plane(PlaneDesc{{0.0, 0.5, 0.0}, {1.0, 1.0, 0.0}, 0.3, 0.1}, {-0.2, 0.0, 0.0});
    a.set_emitter_transform(EmitterId{0}, {1.0, 3.0, 0.0}, {0.0, 1.0, 1.0});
    a.set_emitter_active(EmitterId{1}, false);
    a.emit(EmitterId{0}, 77);
    a.kill(ParticleId{3});
    a.spawn(particle_at({0.0, 4.0, 0.0}, {1.0, 0.0, 0.0}, 2.0));
    const std::vector<std::uint8_t> snapshot = a.save_state();

    World<TestType> b = World<TestType>::create(d).value();
    REQUIRE(b.load_state(snapshot));
    CHECK(b.state_hash() == a.state_hash());
    for (int k = 0; k < 240; ++k) {
        if (k == 100) {
            a.set_emitter_active(EmitterId{1}, true);
            b.set_emitter_active(EmitterId{1}, true);
        }
        REQUIRE(a.step() == b.step());
        REQUIRE(a.state_hash() == b.state_hash());
        REQUIRE(a.events().size() == b.events().size());
        for (std::size_t i = 0; i < a.events().size(); ++i) {
            REQUIRE(a.events()[i].particle == b.events()[i].particle);
            REQUIRE(a.events()[i].time == b.events()[i].time);
        }
    }
    // A world created from another description refuses it and stays as it was.
    WorldDesc other = d;
    other.settings.seed = 2;
    World<TestType> c = World<TestType>::create(other).value();
    const std::uint64_t before = c.state_hash();
    CHECK_FALSE(c.load_state(snapshot));
    CHECK(c.state_hash() == before);
}

TEST_CASE("the steady state allocates nothing, with every event recorded", "[runtime][alloc]") {
    WorldDesc d = crowd(1);
    d.settings.events = {.birth = true, .death = true, .impact = true};
    d.emitters[0].bursts.clear();
    World<float> world = World<float>::create(d).value();
    run_ok(world, 400);
    const std::uint64_t before = allocation_count();
    std::size_t events = 0;
    for (int k = 0; k < 200; ++k) {
        REQUIRE(world.step() == StepStatus::Ok);
        events += world.events().size();
    }
    CHECK(allocation_count() == before);
    CHECK(events > 1000);
}

TEST_CASE("a force added to a Verlet world that caches a_n acts from the next kick",
          "[runtime][forces]") {
    // Verlet with an attractor keeps a_n in f between steps; a force change must not leave the
    // old forces' a_n there. One step: v1 = v0 + h/2 (a(x0) + a(x1)) with the new force alone.
    WorldDesc d;
    d.settings.dt = 0.01;
    d.settings.integrator = Integrator::Verlet;
    d.forces.push_back(GravityDesc{{0.0, -1.0, 0.0}});
    EmitterDesc e;  // an emitted particle: its a_n was cached at its birth
    e.speed = {0.0, 0.0};
    e.bursts = {Burst{0.0, 1}};
    d.emitters.push_back(e);
    World<double> world = World<double>::create(d).value();
    run_ok(world, 3);
    REQUIRE(world.size() == 1);
    world.set_force(ForceId{0}, GravityDesc{{0.0, 0.0, 0.0}});
    const AttractorDesc pull{{1.0, 0.0, 0.0}, 2.0, 0.1};
    world.add_force(pull);
    const Vec3d x0 = position_of(world, 0), v0 = velocity_of(world, 0);
    auto accel = [&](const Vec3d& x) {
        const Vec3d r = pull.center - x;
        const double s = dot(r, r) + pull.softening * pull.softening;
        return (pull.strength / (s * std::sqrt(s))) * r;
    };
    run_ok(world, 1);
    const double h = d.settings.dt;
    const Vec3d x1 = x0 + h * (v0 + (h / 2.0) * accel(x0));
    CHECK(distance(position_of(world, 0), x1) < 1e-15);
    CHECK(distance(velocity_of(world, 0), v0 + (h / 2.0) * (accel(x0) + accel(x1))) < 1e-15);
}

TEST_CASE("springs follow their particles when deaths move them", "[runtime][ids]") {
    // Particles 1 and 2 on a spring, and sparks that all die together. Particle 0 is killed
    // after the sparks are born, so a spark takes its slot; when the sparks die, particle 2
    // moves into that slot, and its spring must follow. 1 and 2 move exactly as the pair alone.
    auto pair = [](bool crowded) {
        WorldDesc d;
        d.settings.dt = 0.01;
        d.forces.push_back(GravityDesc{{0.0, -kG, 0.0}});
        if (crowded)
            d.particles.push_back(particle_at({-1.0, 2.0, 0.0}));
        d.particles.push_back(particle_at({0.0, 2.0, 0.0}));
        d.particles.push_back(particle_at({0.5, 2.0, 0.0}, {0.0, 1.0, 0.0}));
        const std::uint32_t a = crowded ? 1 : 0;
        if (crowded)
            d.springs.push_back(SpringDesc{0, 1, 0.0, 0.0, 1.0});  // no force: as if absent
        d.springs.push_back(SpringDesc{a, a + 1, 80.0, 0.2, 0.4});
        if (crowded) {
            EmitterDesc sparks;
            sparks.lifetime = {0.05, 0.05};
            sparks.bursts = {Burst{0.0, 40}};
            sparks.spread = std::numbers::pi;
            d.emitters.push_back(sparks);
        }
        return d;
    };
    World<double> crowded = World<double>::create(pair(true)).value();
    World<double> alone = World<double>::create(pair(false)).value();
    for (int k = 0; k < 50; ++k) {
        if (k == 1)
            REQUIRE(crowded.kill(ParticleId{0}));
        REQUIRE(crowded.step() == StepStatus::Ok);
        REQUIRE(alone.step() == StepStatus::Ok);
        for (std::uint32_t j = 0; j < 2; ++j) {
            const std::size_t c = slot_of(crowded, j + 1), a = slot_of(alone, j);
            REQUIRE(position_of(crowded, c) == position_of(alone, a));
            REQUIRE(velocity_of(crowded, c) == velocity_of(alone, a));
        }
    }
    CHECK(crowded.size() == 2);
}

TEST_CASE("a snapshot loads into a world that grew arrays since", "[runtime][snapshot]") {
    WorldDesc d;
    d.settings.dt = 0.01;
    d.forces.push_back(GravityDesc{{0.0, -kG, 0.0}});
    d.particles.push_back(particle_at({0.0, 5.0, 0.0}));
    World<double> world = World<double>::create(d).value();
    run_ok(world, 10);
    const std::vector<std::uint8_t> snapshot = world.save_state();
    const std::uint64_t hash = world.state_hash();
    EmitterDesc e;
    e.rate = 100.0;
    e.charge = {1.0, 1.0};
    e.lifetime = {0.1, 0.2};
    world.add_emitter(e);  // age, lifetime, emitter and charge arrays appear
    run_ok(world, 30);
    REQUIRE(world.particles().has_age());
    REQUIRE(world.load_state(snapshot));
    CHECK(world.state_hash() == hash);
    CHECK(world.events().empty());
    World<double> fresh = World<double>::create(d).value();
    REQUIRE(fresh.load_state(snapshot));
    run_ok(world, 100);
    run_ok(fresh, 100);
    CHECK(world.size() == 1);
    CHECK(position_of(world, 0) == position_of(fresh, 0));
}

TEST_CASE("without max_particles an emit burst finds room", "[runtime][emitter]") {
    World<double> world = World<double>::create(still_emitter(0.0, 0.01, 0)).value();
    CHECK(world.particles().capacity() < 5000);
    world.emit(EmitterId{0}, 5000);
    REQUIRE(world.step() == StepStatus::Ok);
    CHECK(world.size() == 5000);
    CHECK(world.dropped_spawns() == 0);
}

TEST_CASE("a snapshot whose particles break the step's invariants is refused, the world kept",
          "[runtime][snapshot]") {
    // Found by tests/fuzz's fuzz_snapshot: duplicate ids, ages past the lifetime and births after
    // the snapshot's time loaded, and the next step broke (the id map, find, kill; the next age
    // negative; GUST_VALIDATE aborted).
    EmitterDesc e;
    e.rate = 200.0;
    e.lifetime = {0.5, 0.5};
    WorldDesc d;
    d.settings.dt = 0.01;
    d.particles.push_back(particle_at({0.0, 5.0, 0.0}));
    d.emitters.push_back(e);
    World<double> world = World<double>::create(d).value();
    run_ok(world, 20);
    const std::vector<std::uint8_t> good = world.save_state();
    const std::uint64_t hash = world.state_hash();
    const ParticleStore<double>& s = world.particles();
    REQUIRE((s.has_age() && s.has_emitter() && !s.has_charge()));
    const std::size_t n = s.size();
    REQUIRE(n > 2);
    // The arrays end the snapshot: x..mass (11 of double), id, age, lifetime, born, emitter.
    const std::size_t arrays = good.size() - n * (11 * 8 + 4 + 3 * 8 + 4);
    const std::size_t ids = arrays + 11 * n * 8;
    const std::size_t ages = ids + n * 4;
    const std::size_t births = ages + 2 * n * 8;
    auto put = [](std::vector<std::uint8_t>& bytes, std::size_t at, auto value) {
        std::memcpy(bytes.data() + at, &value, sizeof value);
    };
    struct Case {
        const char* what;
        std::function<void(std::vector<std::uint8_t>&)> corrupt;
    };
    const std::vector<Case> cases = {
        {"two particles with one id", [&](auto& b) { put(b, ids + 4, s.id[0]); }},
        {"an id never handed out", [&](auto& b) { put(b, ids, std::uint32_t(1u << 30)); }},
        // (slot 0 is the explicit particle, which lives forever; the last one was emitted)
        {"an age past the lifetime", [&](auto& b) { put(b, ages + (n - 1) * 8, 0.75); }},
        {"a negative age", [&](auto& b) { put(b, ages, -0.01); }},
        {"an emitter that does not exist", [&](auto& b) { put(b, ages + 3 * n * 8, 7u); }},
        // 20 steps of 0.01 s: born after 0.2 s is in the future; the step would make age < 0
        {"a birth after the snapshot's time", [&](auto& b) { put(b, births, 0.2 + 0.03); }},
        {"a birth that is not a number", [&](auto& b) { put(b, births, std::nan("")); }},
    };
    for (const Case& c : cases) {
        INFO(c.what);
        std::vector<std::uint8_t> bad = good;
        c.corrupt(bad);
        CHECK_FALSE(world.load_state(bad));
        CHECK(world.state_hash() == hash);
    }
    REQUIRE(world.load_state(good));  // the bytes were right where the test put them
    run_ok(world, 10);
}

// --- Colliders at run time (the collisions themselves are tested where they are computed) -----

namespace {

HeightfieldDesc small_terrain(double bump = 0.25) {
    return HeightfieldDesc{{-1.0, 0.0, -1.0}, {2.0, 2.0}, {{0.0, bump}, {bump, 0.0}}};
}

/// Colliders 0 sphere 0, 1 box 0, 2 sphere 1, 3 heightfield 0, with a particle far above them.
WorldDesc with_colliders() {
    WorldDesc d;
    d.settings.dt = 0.01;
    d.particles.push_back(particle_at({0.0, 50.0, 0.0}));
    d.colliders = {SphereDesc{{0.0, 1.0, 0.0}, 0.5}, BoxDesc{}, SphereDesc{{3.0, 1.0, 0.0}, 0.25},
                   small_terrain()};
    return d;
}

/// What a call throws as std::invalid_argument, or "no exception".
template <typename Call>
std::string invalid_argument_of(Call&& call) {
    try {
        call();
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "no exception";
}

template <typename Call>
std::string out_of_range_of(Call&& call) {
    try {
        call();
    } catch (const std::out_of_range& e) {
        return e.what();
    }
    return "no exception";
}

}  // namespace

TEST_CASE("collider ids count from 0 within each kind, whatever other kinds lie between",
          "[runtime][colliders]") {
    World<double> world = World<double>::create(with_colliders()).value();
    // The description's: spheres 0 and 1, box 0, heightfield 0, no capsule.
    CHECK(world.add_sphere(SphereDesc{}) == SphereId{2});
    CHECK(world.add_capsule(CapsuleDesc{}) == CapsuleId{0});
    CHECK(world.add_box(BoxDesc{}) == BoxId{1});
    CHECK(world.add_capsule(CapsuleDesc{}, {1.0, 0.0, 0.0}) == CapsuleId{1});
    CHECK(world.add_heightfield(small_terrain(0.5)) == HeightfieldId{1});
    CHECK(world.add_collider(SphereDesc{}) == SphereId{3});
    // [sphere 0, box 0, sphere 1, heightfield 0, sphere 2, capsule 0, box 1, capsule 1,
    //  heightfield 1, sphere 3]: removing sphere 1 keeps every other id, and reuses none.
    world.remove_sphere(SphereId{1});
    CHECK(out_of_range_of([&] { world.remove_sphere(SphereId{1}); }) == "no sphere with id 1");
    CHECK(out_of_range_of([&] { world.set_sphere(SphereId{1}, SphereDesc{}); }) ==
          "no sphere with id 1");
    CHECK(world.add_sphere(SphereDesc{}) == SphereId{4});
    // Sphere 2 is now colliders[3]: its errors say so.
    world.set_sphere(SphereId{2}, SphereDesc{{0.0, 3.0, 0.0}, 2.0}, {0.0, -1.0, 0.0});
    CHECK_THAT(invalid_argument_of([&] {
                   world.set_sphere(SphereId{2}, SphereDesc{{}, 0.0});
               }),
               Catch::StartsWith("colliders[3].radius: 'radius' must be > 0, got 0"));
    CHECK_THAT(invalid_argument_of([&] {
                   world.set_capsule(CapsuleId{1}, CapsuleDesc{{}, {}, -1.0});
               }),
               Catch::StartsWith("colliders[6].radius"));
    // An id of one kind says nothing of another's.
    CHECK(out_of_range_of([&] { world.remove_box(BoxId{2}); }) == "no box with id 2");
    CHECK(out_of_range_of([&] { world.remove_capsule(CapsuleId{3}); }) == "no capsule with id 3");
    CHECK(out_of_range_of([&] { world.remove_heightfield(HeightfieldId{2}); }) ==
          "no heightfield with id 2");
    world.remove_box(BoxId{1});
    world.remove_heightfield(HeightfieldId{0});
    world.remove_capsule(CapsuleId{0});
    world.remove_collider(SphereId{0});
    CHECK(out_of_range_of([&] { world.remove_collider(SphereId{0}); }) == "no sphere with id 0");
    CHECK(world.add_box(BoxDesc{}) == BoxId{2});
}

TEST_CASE("a broken run-time collider throws naming the field, and changes nothing",
          "[runtime][colliders][validate]") {
    World<double> world = World<double>::create(with_colliders()).value();
    const std::vector<std::uint8_t> before = world.save_state();
    CHECK_THAT(invalid_argument_of([&] {
                   world.add_sphere(SphereDesc{{}, -1.0});
               }),
               Catch::StartsWith("colliders[4].radius: 'radius' must be > 0, got -1"));
    CHECK_THAT(invalid_argument_of([&] {
                   world.add_box(BoxDesc{}, {0.0, NAN, 0.0});
               }),
               Catch::StartsWith("colliders[4].velocity: 'velocity' must be finite"));
    CHECK_THAT(
        invalid_argument_of([&] {
            world.add_capsule(CapsuleDesc{{0.0, 0.0, INFINITY}, {}, 0.5, false, 2.0});
        }),
        Catch::StartsWith("colliders[4].a[2]") && Catch::Contains("colliders[4].restitution"));
    CHECK_THAT(invalid_argument_of([&] {
                   world.set_heightfield(HeightfieldId{0},
                                         HeightfieldDesc{{}, {1.0, 1.0}, {{0.0, 0.0}, {0.0}}});
               }),
               Catch::StartsWith("colliders[3].heights[1]: 'heights' row 1 has 1 sample, row 0 has "
                                 "2"));
    CHECK_THAT(invalid_argument_of([&] {
                   world.set_box(BoxId{0}, BoxDesc{{}, {1.0, 0.0, 1.0}});
               }),
               Catch::StartsWith("colliders[1].half_extents[1]"));
    CHECK(world.save_state() == before);
    // A refused add took no id.
    CHECK(world.add_sphere(SphereDesc{}) == SphereId{2});
    CHECK(world.add_box(BoxDesc{}) == BoxId{1});
}

TEMPLATE_TEST_CASE("a snapshot carries the colliders as run-time changes left them",
                   "[runtime][colliders][snapshot]", float, double) {
    const WorldDesc d = with_colliders();
    World<TestType> a = World<TestType>::create(d).value();
    run_ok(a, 3);
    CHECK(a.add_sphere(SphereDesc{{0.0, -4.0, 0.0}, 1.0}) == SphereId{2});
    CHECK(a.add_capsule(CapsuleDesc{{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, 0.1}, {0.5, 0.0, 0.0}) ==
          CapsuleId{0});
    a.remove_sphere(SphereId{0});
    a.set_heightfield(HeightfieldId{0}, small_terrain(-0.5), {0.0, 0.1, 0.0});
    run_ok(a, 2);
    const std::vector<std::uint8_t> snapshot = a.save_state();

    World<TestType> b = World<TestType>::create(d).value();
    REQUIRE(b.load_state(snapshot));
    CHECK(b.save_state() == snapshot);  // every collider, motion and counter came back
    CHECK(b.state_hash() == a.state_hash());
    // The ids go on from the snapshot's, not from the description's.
    CHECK(b.add_sphere(SphereDesc{}) == SphereId{3});
    CHECK(b.add_capsule(CapsuleDesc{}) == CapsuleId{1});
    CHECK(b.add_heightfield(small_terrain()) == HeightfieldId{1});
    CHECK(out_of_range_of([&] { b.remove_sphere(SphereId{0}); }) == "no sphere with id 0");
    b.remove_capsule(CapsuleId{0});  // added before the snapshot
    b.remove_sphere(SphereId{2});

    // A world whose description lacks a collider, or has one that differs in a field, was not
    // created from the same description: it refuses the snapshot and stays as it was.
    WorldDesc fewer = d;
    fewer.colliders.pop_back();
    World<TestType> c = World<TestType>::create(fewer).value();
    const std::vector<std::uint8_t> kept = c.save_state();
    CHECK_FALSE(c.load_state(snapshot));
    CHECK(c.save_state() == kept);
    WorldDesc other = d;
    std::get<SphereDesc>(other.colliders[2]).radius = 0.3;
    CHECK_FALSE(World<TestType>::create(other).value().load_state(snapshot));
    WorldDesc none = d;
    none.colliders.clear();
    CHECK_FALSE(World<TestType>::create(none).value().load_state(snapshot));
}

TEST_CASE("a snapshot with a broken collider or collider state is refused, the world kept",
          "[runtime][colliders][snapshot]") {
    WorldDesc d;
    d.settings.dt = 0.01;
    d.particles.push_back(particle_at({0.0, 5.0, 0.0}));
    World<double> world = World<double>::create(d).value();
    REQUIRE(world.add_sphere(SphereDesc{{0.0, 1.0, 0.0}, 0.8125}, {0.0, 0.4375, 0.0}) ==
            SphereId{0});
    const std::vector<std::uint8_t> good = world.save_state();
    const std::uint64_t hash = world.state_hash();
    // Where a double is in the bytes (each value below is written once).
    auto offset_of = [&](double value) {
        std::size_t found = good.size();
        for (std::size_t at = 0; at + sizeof value <= good.size(); ++at) {
            if (std::memcmp(good.data() + at, &value, sizeof value) == 0) {
                REQUIRE(found == good.size());
                found = at;
            }
        }
        REQUIRE(found < good.size());
        return found;
    };
    const std::size_t radius = offset_of(0.8125);
    // The sphere's Motion is {id u32, velocity 3 x f64, since u64}, then next_collider_id, one
    // u32 a kind (sphere first).
    const std::size_t vy = offset_of(0.4375);
    const std::size_t id = vy - 8 - 4;
    const std::size_t next_sphere = vy + 8 + 8 + 8;
    auto put = [](std::vector<std::uint8_t>& bytes, std::size_t at, auto value) {
        std::memcpy(bytes.data() + at, &value, sizeof value);
    };
    struct Case {
        const char* what;
        std::function<void(std::vector<std::uint8_t>&)> corrupt;
    };
    const std::vector<Case> cases = {
        {"a negative radius", [&](auto& b) { put(b, radius, -1.0); }},
        {"a radius that is not a number", [&](auto& b) { put(b, radius, std::nan("")); }},
        {"a velocity that is not finite",
         [&](auto& b) { put(b, vy, std::numeric_limits<double>::infinity()); }},
        {"an id not yet handed out", [&](auto& b) { put(b, id, std::uint32_t(1)); }},
        {"a next id the collider already has", [&](auto& b) { put(b, next_sphere, 0u); }},
        {"more collider states than colliders",
         [&](auto& b) {
             // collider_state's length, then its one Motion of 36 bytes: make it two.
             put(b, id - 8, std::uint64_t(2));
             const std::vector<std::uint8_t> motion(b.begin() + std::ptrdiff_t(id),
                                                    b.begin() + std::ptrdiff_t(id + 36));
             b.insert(b.begin() + std::ptrdiff_t(id + 36), motion.begin(), motion.end());
         }},
    };
    for (const Case& c : cases) {
        INFO(c.what);
        std::vector<std::uint8_t> bad = good;
        c.corrupt(bad);
        CHECK_FALSE(world.load_state(bad));
        CHECK(world.state_hash() == hash);
        CHECK(world.save_state() == good);
    }
    // The offsets were the right ones: a later next id loads, and the next sphere gets it.
    std::vector<std::uint8_t> later = good;
    put(later, next_sphere, 7u);
    REQUIRE(world.load_state(later));
    CHECK(world.add_sphere(SphereDesc{}) == SphereId{7});
    world.remove_sphere(SphereId{0});
}
