// Emitters: exact counts, bursts, windows, deterministic counter-based sampling, shapes,
// lifetimes and swap-removal, capacity.
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "engine/physics/emitter.h"
#include "tests/physics/physics_test_support.h"

namespace gust::test {
namespace {

/// A world with one emitter and nothing else (no forces: particles fly straight).
WorldDesc emitter_world(const EmitterDesc& e, double dt, std::uint32_t capacity = 0) {
    WorldDesc d;
    d.settings.dt = dt;
    d.settings.seed = 42;
    d.settings.max_particles = capacity;
    d.emitters.push_back(e);
    return d;
}

}  // namespace

TEST_CASE("a continuous emitter releases exactly floor(rate * t) particles after every step",
          "[emitter]") {
    const FpTrapGuard traps;
    // (rate numerator / denominator, steps per second): rate * k / fps checked in integers.
    struct Case {
        std::uint64_t rate_num, rate_den, fps;
    };
    for (const Case c : {Case{100, 1, 240}, Case{75, 2, 60}, Case{1, 3, 30}, Case{997, 10, 144},
                         Case{5000, 1, 60}}) {
        EmitterDesc e;
        e.rate = double(c.rate_num) / double(c.rate_den);
        World<double> world =
            World<double>::create(emitter_world(e, 1.0 / double(c.fps), 100000)).value();
        INFO("rate " << e.rate << " at " << c.fps << " steps/s");
        for (std::uint64_t k = 1; k <= 20000 && world.size() < 90000; ++k) {
            REQUIRE(world.step() == StepStatus::Ok);
            const std::uint64_t expected = c.rate_num * k / (c.rate_den * c.fps);
            if (world.size() != expected)
                FAIL("after step " << k << ": " << world.size() << " particles, expected "
                                   << expected);
        }
    }
}

TEST_CASE("bursts fire once in the step containing their time, emission windows are kept",
          "[emitter]") {
    const FpTrapGuard traps;
    EmitterDesc e;
    e.rate = 10.0;
    e.start = 0.5;
    e.stop = 1.5;
    e.bursts = {{0.0, 7}, {0.25, 3}, {1.0, 11}, {2.0, 5}};
    const double dt = 0.01;
    World<double> world = World<double>::create(emitter_world(e, dt, 1000)).value();
    for (int k = 1; k <= 300; ++k) {
        REQUIRE(world.step() == StepStatus::Ok);
        // Step k covers [ (k-1) dt, k dt ): bursts with time < k dt have fired.
        const double t = k * dt;
        std::uint64_t expected = 0;
        for (const Burst& b : e.bursts)
            expected += b.time < t ? b.count : 0;  // the world's rule, the same double t
        const double active = std::clamp(t - e.start, 0.0, e.stop - e.start);
        expected += std::uint64_t(std::floor(e.rate * active + 1e-9));
        if (world.size() != expected)
            FAIL("after step " << k << ": " << world.size() << ", expected " << expected);
    }
    CHECK(world.size() == 7 + 3 + 11 + 5 + 10);
}

TEST_CASE("emitted_by counts with the fraction carried and never goes backwards", "[emitter]") {
    const FpTrapGuard traps;
    EmitterDesc e;
    e.rate = 33.3;  // not a binary fraction: 33.3 * 100000 / 60 rounds to 55499.999...
    std::uint64_t previous = 0;
    for (std::uint64_t k = 0; k <= 100000; ++k) {
        const std::uint64_t n = emitted_by(e, double(k) / 60.0);
        REQUIRE(n >= previous);
        REQUIRE(n == 333 * k / 600);  // floor(33.3 k / 60) in exact arithmetic
        previous = n;
    }
    EmitterDesc inverted;  // stop before start: nothing, not undefined behaviour
    inverted.rate = 10;
    inverted.start = 2.0;
    inverted.stop = 1.0;
    CHECK(emitted_by(inverted, 5.0) == 0);
}

TEST_CASE("sample_emission is a pure function of (seed, emitter, index)", "[emitter]") {
    const FpTrapGuard traps;
    EmitterDesc e;
    e.shape = EmitterShape::Sphere;
    e.radius = 0.5;
    e.spread = 0.7;
    e.speed = {1.0, 3.0};
    e.lifetime = {1.0, 2.0};
    e.mass = {0.5, 1.5};
    e.charge = {-1.0, 1.0};
    auto same = [](const Emission& a, const Emission& b) {
        return a.position == b.position && a.velocity == b.velocity && a.lifetime == b.lifetime &&
               a.mass == b.mass && a.charge == b.charge;
    };
    std::vector<Emission> forward;
    for (std::uint64_t i = 0; i < 1000; ++i)
        forward.push_back(sample_emission(e, 7, 3, i));
    for (std::uint64_t i = 1000; i-- > 0;)
        REQUIRE(same(sample_emission(e, 7, 3, i), forward[i]));
    // Different seed, emitter or index: different particles.
    CHECK(!same(sample_emission(e, 8, 3, 5), forward[5]));
    CHECK(!same(sample_emission(e, 7, 4, 5), forward[5]));
    CHECK(!same(forward[6], forward[5]));
}

TEST_CASE("the k-th emitted particle is the same whatever the step size", "[emitter]") {
    const FpTrapGuard traps;
    EmitterDesc e;
    e.shape = EmitterShape::Box;
    e.half_extents = {1.0, 0.5, 0.25};
    e.spread = 1.0;
    e.speed = {0.0, 0.0};  // no motion and no forces: positions are the spawn positions
    e.rate = 120.0;
    e.mass = {0.5, 2.0};
    std::map<std::uint32_t, Vec3d> at60, at240;
    World<double> coarse = World<double>::create(emitter_world(e, 1.0 / 60.0, 1000)).value();
    World<double> fine = World<double>::create(emitter_world(e, 1.0 / 240.0, 1000)).value();
    run_ok(coarse, 60);
    run_ok(fine, 240);
    REQUIRE(coarse.size() == 120);
    REQUIRE(fine.size() == 120);
    const EmitterDesc& built = e;  // direction already unit
    for (std::size_t i = 0; i < 120; ++i) {
        const std::uint32_t id = coarse.particles().id[i];
        const std::size_t j = slot_of(fine, id);
        REQUIRE(position_of(coarse, i) == position_of(fine, j));
        REQUIRE(coarse.particles().mass[i] == fine.particles().mass[j]);
        const Emission em = sample_emission(built, 42, 0, id);
        REQUIRE(position_of(coarse, i) == em.position);
        REQUIRE(coarse.particles().mass[i] == em.mass);
    }
}

TEST_CASE("emitter shapes put particles inside their volumes, velocities inside the cone",
          "[emitter]") {
    const FpTrapGuard traps;
    const Vec3d c{1.0, -2.0, 0.5};
    const Vec3d dir = normalized(Vec3d{0.3, 1.0, -0.4});
    for (EmitterShape shape :
         {EmitterShape::Point, EmitterShape::Sphere, EmitterShape::SphereSurface,
          EmitterShape::Disc, EmitterShape::Cone, EmitterShape::Box}) {
        EmitterDesc e;
        e.shape = shape;
        e.position = c;
        e.direction = dir;
        e.radius = 0.8;
        e.half_extents = {0.3, 0.6, 0.9};
        e.spread = 0.4;
        e.speed = {2.0, 5.0};
        INFO("shape " << int(shape));
        int inner = 0;  // inside half the radius (half the extents for the box)
        constexpr int kN = 20000;
        for (std::uint64_t i = 0; i < kN; ++i) {
            const Emission em = sample_emission(e, 1, 0, i);
            const Vec3d r = em.position - c;
            const double speed = length(em.velocity);
            REQUIRE(speed >= 2.0 * (1 - 1e-15));
            REQUIRE(speed <= 5.0 * (1 + 1e-15));
            const double cos_angle = dot(em.velocity, dir) / speed;
            REQUIRE(cos_angle >= std::cos(e.spread) - 1e-12);
            switch (shape) {
                case EmitterShape::Point:
                case EmitterShape::Cone:
                    REQUIRE(r == Vec3d{});
                    break;
                case EmitterShape::Sphere:
                    REQUIRE(length(r) <= e.radius * (1 + 1e-14));
                    inner += length(r) < e.radius / 2;
                    break;
                case EmitterShape::SphereSurface:
                    REQUIRE(std::abs(length(r) - e.radius) <= 1e-14);
                    inner += r.x > 0.0;
                    break;
                case EmitterShape::Disc:
                    REQUIRE(length(r) <= e.radius * (1 + 1e-14));
                    REQUIRE(std::abs(dot(r, dir)) <= 1e-14);
                    inner += length(r) < e.radius / 2;
                    break;
                case EmitterShape::Box:
                    REQUIRE(std::abs(r.x) <= e.half_extents.x);
                    REQUIRE(std::abs(r.y) <= e.half_extents.y);
                    REQUIRE(std::abs(r.z) <= e.half_extents.z);
                    inner += std::abs(r.x) < e.half_extents.x / 2 &&
                             std::abs(r.y) < e.half_extents.y / 2 &&
                             std::abs(r.z) < e.half_extents.z / 2;
                    break;
            }
        }
        // Uniformity: the share inside the inner half is the volume ratio (5 sigma).
        double expected = 0.0;
        if (shape == EmitterShape::Sphere || shape == EmitterShape::Box)
            expected = 1.0 / 8.0;
        if (shape == EmitterShape::Disc)
            expected = 1.0 / 4.0;
        if (shape == EmitterShape::SphereSurface)
            expected = 1.0 / 2.0;
        if (expected > 0.0) {
            const double share = double(inner) / kN;
            const double sigma = std::sqrt(expected * (1 - expected) / kN);
            CHECK(std::abs(share - expected) <= 5 * sigma);
        }
    }
}

TEST_CASE("speed, lifetime, mass and charge are drawn inside their ranges", "[emitter]") {
    const FpTrapGuard traps;
    EmitterDesc e;
    e.speed = {1.0, 2.0};
    e.lifetime = {0.5, 0.75};
    e.mass = {0.1, 0.2};
    e.charge = {-3.0, -1.0};
    for (std::uint64_t i = 0; i < 5000; ++i) {
        const Emission em = sample_emission(e, 9, 2, i);
        REQUIRE(em.lifetime >= 0.5);
        REQUIRE(em.lifetime <= 0.75);
        REQUIRE(em.mass >= 0.1);
        REQUIRE(em.mass <= 0.2);
        REQUIRE(em.charge >= -3.0);
        REQUIRE(em.charge <= -1.0);
    }
    // An endless lifetime (the default) is infinite, with no invalid arithmetic on the way.
    const Emission endless = sample_emission(EmitterDesc{}, 1, 0, 0);
    CHECK(std::isinf(endless.lifetime));
}

TEMPLATE_TEST_CASE("particles die at the end of their life, swap-removed with ids kept",
                   "[emitter][lifetime]", float, double) {
    const FpTrapGuard traps;
    EmitterDesc e;
    e.rate = 50.0;
    e.lifetime = {0.1, 0.6};
    e.speed = {1.0, 1.0};
    const double dt = 0.01;
    World<TestType> world = World<TestType>::create(emitter_world(e, dt)).value();
    REQUIRE(world.plan().needs_age);
    // Particle j is due when the rate clock reaches (j + 1) / rate: born inside a step, it is
    // that much younger than the step's end (emitter.h, rate_release_clock).
    auto born_at = [&](std::uint32_t id) { return rate_release_clock(e, id); };
    std::set<std::uint32_t> seen, alive, dead;
    for (std::uint64_t k = 1; k <= 400; ++k) {
        if (world.step() != StepStatus::Ok)
            FAIL("step " << k << " was not Ok");
        std::set<std::uint32_t> now;
        const ParticleStore<TestType>& s = world.particles();
        const double t = double(k) * dt;
        for (std::size_t i = 0; i < s.size(); ++i) {
            now.insert(s.id[i]);
            seen.insert(s.id[i]);
            // The age is the time since birth, the particle's own lifetime from its index.
            const Emission em = sample_emission(e, 42, 0, s.id[i]);
            REQUIRE(s.lifetime[i] == TestType(em.lifetime));
            REQUIRE(born_at(s.id[i]) <= t);
            REQUIRE(born_at(s.id[i]) > t - double(k) * dt);
            REQUIRE(double(s.age[i]) == Approx(t - born_at(s.id[i])).margin(1e-6));
        }
        REQUIRE(now.size() == s.size());  // ids unique
        for (std::uint32_t id : alive) {
            if (now.count(id) == 0) {
                // It died in step k: its life ended in the step, (t - dt, t] after its birth.
                const double lived = t - born_at(id);
                const double life = double(TestType(sample_emission(e, 42, 0, id).lifetime));
                INFO("id " << id << " died in step " << k);
                REQUIRE(lived >= life * (1 - 1e-6) - 1e-6);
                REQUIRE(lived - dt < life * (1 + 1e-6));
                dead.insert(id);
            }
        }
        for (std::uint32_t id : now)
            REQUIRE(dead.count(id) == 0);  // ids are never reused
        alive = now;
    }
    CHECK(dead.size() > 100);
    // Ids are handed out in spawn order.
    CHECK(seen.size() == 200);
    CHECK(*seen.rbegin() == 199);
}

TEST_CASE("the default capacity holds a steady emitter with finite lifetimes", "[emitter]") {
    const FpTrapGuard traps;
    for (double dt : {1.0 / 30.0, 1.0 / 240.0, 0.1}) {
        EmitterDesc e;
        e.rate = 100.0;
        e.lifetime = {1.0, 1.0};
        World<double> world = World<double>::create(emitter_world(e, dt)).value();
        INFO("dt " << dt << ", capacity " << world.plan().capacity);
        for (int k = 0; k < int(5.0 / dt); ++k)
            REQUIRE(world.step() == StepStatus::Ok);
        CHECK(world.dropped_spawns() == 0);
    }
}

TEST_CASE("a full capacity is reported and counted, not a crash", "[emitter]") {
    const FpTrapGuard traps;
    EmitterDesc e;
    e.rate = 600.0;  // 10 a step at 60 Hz
    e.lifetime = {0.5, 0.5};
    World<double> world = World<double>::create(emitter_world(e, 1.0 / 60.0, 25)).value();
    REQUIRE(world.plan().capacity == 25);
    REQUIRE(world.step() == StepStatus::Ok);               // 10
    REQUIRE(world.step() == StepStatus::Ok);               // 20
    REQUIRE(world.step() == StepStatus::CapacityReached);  // 25, 5 dropped
    CHECK(world.size() == 25);
    CHECK(world.dropped_spawns() == 5);
    REQUIRE(world.step() == StepStatus::CapacityReached);
    CHECK(world.dropped_spawns() == 15);
    // Particles keep dying and the emitter keeps trying: every due spawn is either a particle
    // (ids are consecutive) or counted as dropped.
    for (int k = 0; k < 196; ++k) {
        const StepStatus status = world.step();
        REQUIRE((status == StepStatus::Ok || status == StepStatus::CapacityReached));
        REQUIRE(world.size() <= 25);
    }
    const ParticleStore<double>& s = world.particles();
    const std::uint32_t newest = *std::max_element(s.id.begin(), s.id.begin() + s.size());
    CHECK(newest + 1 + world.dropped_spawns() == 200 * 10);
    CHECK(world.dropped_spawns() > 0);
}

TEST_CASE("a full world's step costs the capacity, not the rate", "[emitter][bounded]") {
    // Dropped spawns are counted at once, not one by one: at 1e15 a second a step used to run
    // forever. A hang here fails on the test's time limit. The highest rate a description may
    // give, for 100 simulated seconds of a 100-particle world whose particles keep dying:
    const FpTrapGuard traps;
    EmitterDesc e;
    e.rate = kMaxEmitterRate;
    e.lifetime = {0.5, 0.5};
    World<double> world = World<double>::create(emitter_world(e, 1.0 / 60.0, 100)).value();
    for (int k = 0; k < 6000; ++k)
        REQUIRE(world.step() == StepStatus::CapacityReached);
    CHECK(world.size() == 100);
    // Every due spawn is a particle (ids are consecutive) or counted as dropped.
    const ParticleStore<double>& s = world.particles();
    const std::uint32_t newest = *std::max_element(s.id.begin(), s.id.begin() + s.size());
    CHECK(std::uint64_t(newest) + 1 + world.dropped_spawns() == emitted_by(e, world.time()));
    CHECK(world.dropped_spawns() > std::uint64_t(99'000'000'000));
    // A higher rate is refused: its count could not stay exact.
    e.rate = 1e15;
    const auto refused = World<double>::create(emitter_world(e, 1.0 / 60.0, 100));
    REQUIRE_FALSE(refused.ok());
    CHECK(refused.errors().front().path == "emitters[0].rate");
}

TEST_CASE("a sub-emitter of 2^32 - 1 a death fills the world and stops there",
          "[emitter][bounded]") {
    const FpTrapGuard traps;
    EmitterDesc parent;
    parent.rate = 600.0;
    parent.lifetime = {0.02, 0.02};
    WorldDesc d = emitter_world(parent, 1.0 / 60.0, 5000);
    EmitterDesc child;
    child.trigger = EmitterTrigger::Death;
    child.parent = EmitterId{0};
    child.count = 0xffffffffu;
    child.lifetime = {1.0, 1.0};
    d.emitters.push_back(child);
    World<double> world = World<double>::create(d).value();
    for (int k = 0; k < 30; ++k)
        REQUIRE(world.step() != StepStatus::NonFinite);
    CHECK(world.size() == 5000);
    CHECK(world.dropped_spawns() > std::uint64_t(1) << 32);
}

}  // namespace gust::test
