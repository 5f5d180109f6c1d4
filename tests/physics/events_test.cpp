// Events and sub-emitters: impact times against the closed form of a bouncing ball, resting
// contact that is no impact, the same events on any thread count, and the particles that death
// and impact sub-emitters spawn, where and how fast.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "tests/physics/physics_test_support.h"

using namespace gust;
using namespace gust::test;

namespace {

/// A ball dropped from h onto a floor of restitution e, under g.
WorldDesc dropped_ball(double h, double e, double dt) {
    WorldDesc d;
    d.settings.dt = dt;
    d.settings.events.impact = true;
    d.forces.push_back(GravityDesc{{0.0, -kG, 0.0}});
    d.planes.push_back(PlaneDesc{{0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, e, 0.0});
    d.particles.push_back(particle_at({0.0, h, 0.0}));
    return d;
}

template <typename T>
std::vector<Event> run_collect(World<T>& world, int steps) {
    std::vector<Event> all;
    for (int k = 0; k < steps; ++k) {
        REQUIRE(world.step() == StepStatus::Ok);
        all.insert(all.end(), world.events().begin(), world.events().end());
    }
    return all;
}

}  // namespace

TEMPLATE_TEST_CASE("a dropped ball's impacts come at the closed-form times", "[events][impact]",
                   float, double) {
    // Impact n at t_n: t_1 = sqrt(2 h / g), then t_{n+1} = t_n + 2 e^n v_1 / g, with the speed
    // v_1 = g t_1 before the first impact and e^n v_1 after the n-th.
    const double h = 1.0, e = 0.5, dt = 1.0 / 240.0;
    const bool is_float = sizeof(TestType) == 4;
    World<TestType> world = World<TestType>::create(dropped_ball(h, e, dt)).value();
    const std::vector<Event> impacts = run_collect(world, 480);
    const double v1 = std::sqrt(2.0 * h * kG);
    double t = std::sqrt(2.0 * h / kG);
    double speed = v1;
    const std::size_t compared = std::min<std::size_t>(impacts.size(), 8);
    REQUIRE(compared == 8);
    double worst_time = 0.0;
    for (std::size_t n = 0; n < compared; ++n) {
        const Event& i = impacts[n];
        INFO("impact " << n + 1);
        CHECK(i.kind == EventKind::Impact);
        CHECK(i.particle == ParticleId{0});
        CHECK(i.step == std::uint64_t(std::ceil(i.time / dt - 1e-9)));
        worst_time = std::max(worst_time, std::abs(i.time - t));
        CHECK(i.time == Approx(t).margin(is_float ? 1e-5 : 1e-9));
        CHECK(i.position.y == Approx(0.0).margin(is_float ? 1e-6 : 1e-12));
        CHECK(i.velocity.y == Approx(-speed).epsilon(is_float ? 1e-4 : 1e-9));
        CHECK(i.velocity_after.y == Approx(e * speed).epsilon(is_float ? 1e-4 : 1e-9));
        CHECK(i.normal == Vec3d{0.0, 1.0, 0.0});
        CHECK(to_string(i.collider) == "plane:0");
        speed *= e;
        t += 2.0 * speed / kG;
    }
    WARN((is_float ? "float" : "double")
         << ": " << compared << " impacts, largest time error " << worst_time << " s");
    // The bounces die out into resting contact, which is no impact.
    run_collect(world, 2400);
    CHECK(run_collect(world, 1000).empty());
    CHECK(position_of(world, 0).y == Approx(0.0).margin(1e-6));
}

TEST_CASE("no event is recorded unless selected", "[events]") {
    WorldDesc d = dropped_ball(1.0, 0.5, 1.0 / 240.0);
    d.settings.events = {};
    World<double> world = World<double>::create(d).value();
    CHECK(run_collect(world, 480).empty());
}

TEST_CASE("events are the same, in the same order, on 1 and 2 threads", "[events][threads]") {
    std::vector<Event> runs[2];
    for (unsigned threads : {1u, 2u}) {
        WorldDesc d;
        d.settings.dt = 1.0 / 120.0;
        d.settings.threads = threads;
        d.settings.events = {.birth = true, .death = true, .impact = true};
        d.forces.push_back(GravityDesc{{0.0, -kG, 0.0}});
        d.planes.push_back(PlaneDesc{{0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 0.6, 0.3});
        d.planes.push_back(PlaneDesc{{2.0, 0.0, 0.0}, {-1.0, 0.2, 0.0}, 0.8, 0.0});
        EmitterDesc e;
        e.shape = EmitterShape::Box;
        e.position = {0.0, 1.5, 0.0};
        e.half_extents = {1.5, 1.0, 1.5};
        e.spread = std::numbers::pi;
        e.speed = {0.0, 3.0};
        e.lifetime = {0.5, 2.0};
        e.bursts = {Burst{0.0, 40000}};
        d.emitters.push_back(e);
        EmitterDesc sparks;
        sparks.trigger = EmitterTrigger::Impact;
        sparks.parent = EmitterId{0};
        sparks.count = 1;
        sparks.spread = std::numbers::pi;
        sparks.speed = {0.2, 0.5};
        sparks.lifetime = {0.05, 0.1};
        d.emitters.push_back(sparks);
        d.settings.max_particles = 60000;
        World<double> world = World<double>::create(d).value();
        runs[threads - 1] = run_collect(world, 150);
    }
    REQUIRE(runs[0].size() == runs[1].size());
    std::size_t impacts = 0;
    for (std::size_t i = 0; i < runs[0].size(); ++i) {
        REQUIRE(same_event(runs[0][i], runs[1][i]));
        impacts += runs[0][i].kind == EventKind::Impact;
    }
    CHECK(impacts > 10000);
}

TEST_CASE("a death sub-emitter spawns its count at each death, with the parent's velocity",
          "[events][subemitter]") {
    WorldDesc d;
    d.settings.dt = 0.01;
    d.settings.events = {.birth = true, .death = true};
    EmitterDesc rocket;
    rocket.rate = 10.0;
    rocket.speed = {5.0, 5.0};
    rocket.lifetime = {0.5, 0.5};
    d.emitters.push_back(rocket);
    EmitterDesc burst;
    burst.trigger = EmitterTrigger::Death;
    burst.parent = EmitterId{0};
    burst.count = 7;
    burst.spread = std::numbers::pi;
    burst.speed = {1.0, 1.0};
    burst.lifetime = {0.2, 0.2};
    burst.inherit_velocity = 0.5;
    d.emitters.push_back(burst);
    World<double> world = World<double>::create(d).value();
    std::size_t deaths = 0, children = 0;
    for (int k = 0; k < 300; ++k) {
        REQUIRE(world.step() == StepStatus::Ok);
        const auto events = world.events();
        for (std::size_t i = 0; i < events.size(); ++i) {
            const Event& e = events[i];
            if (e.kind != EventKind::Death || e.source != EmitterId{0})
                continue;
            ++deaths;
            // Its children are born at once, where it died, at its velocity / 2 plus 1 m/s.
            std::size_t mine = 0;
            for (const Event& b : events) {
                if (b.kind != EventKind::Birth || b.source != EmitterId{1} || b.time != e.time ||
                    !(b.position == e.position)) {
                    continue;
                }
                ++mine;
                CHECK(length(b.velocity - 0.5 * e.velocity) == Approx(1.0).epsilon(1e-12));
            }
            CHECK(mine == 7);
            children += mine;
        }
        // Children of children: none (their parent is emitter 0 only).
        for (const Event& e : events) {
            if (e.kind == EventKind::Death && e.source == EmitterId{1})
                CHECK(e.time > 0.0);
        }
    }
    CHECK(deaths > 20);
    CHECK(children == 7 * deaths);
}

TEST_CASE("an impact sub-emitter spawns at the contact point and flies the rest of the step",
          "[events][subemitter]") {
    const double dt = 1.0 / 30.0;
    WorldDesc d = dropped_ball(1.0, 0.5, dt);
    d.settings.events.birth = true;
    EmitterDesc splash;
    splash.trigger = EmitterTrigger::Impact;
    splash.count = 3;
    splash.speed = {0.0, 0.0};
    splash.inherit_velocity = 1.0;
    splash.lifetime = {10.0, 10.0};
    d.emitters.push_back(splash);
    d.settings.max_particles = 100;
    World<double> world = World<double>::create(d).value();
    bool seen = false;
    for (int k = 0; k < 60 && !seen; ++k) {
        REQUIRE(world.step() == StepStatus::Ok);
        const auto events = world.events();
        const auto impact = std::find_if(events.begin(), events.end(), [](const Event& e) {
            return e.kind == EventKind::Impact && e.particle == ParticleId{0};
        });
        if (impact == events.end())
            continue;
        seen = true;
        std::size_t births = 0;
        for (const Event& b : events) {
            if (b.kind != EventKind::Birth)
                continue;
            ++births;
            CHECK(b.time == impact->time);
            CHECK(b.position == impact->position);
            CHECK(b.velocity == impact->velocity_after);
            // Born at t*, it is at the end of the step on the bounce's exact parabola.
            const double r = world.time() - b.time;
            const Vec3d want = b.position + r * b.velocity + (r * r / 2.0) * Vec3d{0.0, -kG, 0.0};
            const auto slot = world.find(b.particle);
            REQUIRE(slot);
            CHECK(distance(position_of(world, *slot), want) < 1e-12);
            CHECK(distance(position_of(world, *slot), position_of(world, 0)) < 1e-12);
        }
        CHECK(births == 3);
    }
    CHECK(seen);
}

TEST_CASE("an impact at the very end of a float step is no later than the step, nor its splash",
          "[events][subemitter]") {
    // In float the step is h = float(1/60) = 0.016666668, above dt = 1/60. A particle 3 m above
    // the floor at 180 m/s down meets it at 3/180 = h into the step, in float, and ends it 2e-7 m
    // inside: the impact's time t0 + h would fall after the step's end t1 = dt, and a splash
    // born then would start with a negative age. Both are at t1, the end of the step, at most.
    const double dt = 1.0 / 60.0;
    REQUIRE(double(float(dt)) > dt);
    WorldDesc d;
    d.settings.dt = dt;
    d.settings.events.impact = true;
    d.settings.events.birth = true;
    d.planes.push_back(PlaneDesc{{0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 1.0, 0.0});
    ParticleDesc p = particle_at({0.0, 3.0, 0.0});
    p.velocity = {0.0, -180.0, 0.0};
    d.particles.push_back(p);
    EmitterDesc splash;
    splash.trigger = EmitterTrigger::Impact;
    splash.count = 2;
    splash.speed = {0.0, 0.0};
    splash.lifetime = {1.0, 1.0};
    d.emitters.push_back(splash);
    d.settings.max_particles = 16;
    World<float> world = World<float>::create(d).value();
    REQUIRE(world.step() == StepStatus::Ok);
    std::size_t impacts = 0, births = 0;
    for (const Event& e : world.events()) {
        CHECK(e.time <= world.time());
        impacts += e.kind == EventKind::Impact;
        births += e.kind == EventKind::Birth;
    }
    CHECK(impacts == 1);
    CHECK(births == 2);
    // A snapshot of this state loads (load_state refuses births after its time).
    World<float> other = World<float>::create(d).value();
    CHECK(other.load_state(world.save_state()));
    REQUIRE(world.step() == StepStatus::Ok);
    for (std::size_t i = 1; i < world.particles().size(); ++i)
        CHECK(world.particles().age[i] >= 0.0f);
}
