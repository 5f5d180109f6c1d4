// The fused kernels' special paths against the general ones: the constant-acceleration kernel
// against each scheme's recurrence with a = g, the uniform-mass kernels against the
// per-particle-mass ones, a lone plane tested in the update loop against the general walls, the
// in-kernel finiteness check, and the step split between threads against one thread (bit for
// bit, whatever the count).
#include <cmath>
#include <limits>

#include "tests/physics/physics_test_support.h"

namespace gust::test {
namespace {

/// n particles from one burst of a box emitter, moving every way, over a floor and a wall.
WorldDesc crowd(std::size_t n, Integrator integrator) {
    WorldDesc d;
    d.settings.dt = 1.0 / 240.0;
    d.settings.integrator = integrator;
    d.settings.max_particles = std::uint32_t(n);
    EmitterDesc e;
    e.shape = EmitterShape::Box;
    e.position = {0.0, 0.6, 0.0};
    e.half_extents = {1.0, 0.55, 1.0};
    e.spread = 3.14159;
    e.speed = {0.0, 8.0};
    e.mass = {0.002, 0.002};
    e.charge = {-0.01, 0.01};
    e.bursts = {Burst{0.0, std::uint32_t(n)}};
    d.emitters = {e};
    d.planes = {PlaneDesc{{0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 0.5, 0.4},
                PlaneDesc{{0.9, 0.0, 0.0}, {-1.0, 0.0, 0.0}, 0.7, 0.1}};
    return d;
}

TornadoDesc tornado() {
    TornadoDesc t;
    t.vortex.magnitude = 6.0;
    t.vortex.tightness = 1.3;
    t.vortex.core_radius = 0.3;
    t.vortex.coupling = 2.0;
    t.lift = 5.0;
    t.inflow = 1.0;
    return t;
}

/// Force sets that select different kernels: constant, drag, magnetic, fields, all of them.
std::vector<std::pair<const char*, std::vector<ForceDesc>>> force_sets() {
    return {
        {"gravity", {GravityDesc{}}},
        {"gravity+drag", {GravityDesc{}, DragDesc{0.0004}}},
        {"gravity+drag+magnetic", {GravityDesc{}, DragDesc{0.0004}, MagneticDesc{{0.0, 0.3, 2.0}}}},
        {"tornado", {GravityDesc{}, tornado()}},
        {"everything",
         {GravityDesc{}, DragDesc{0.0004}, MagneticDesc{{0.5, 0.0, 1.0}}, tornado(),
          AttractorDesc{{0.0, 1.0, 0.0}, 0.5, 0.2}}},
    };
}

template <typename T>
bool same_particles(const World<T>& a, const World<T>& b, std::size_t n) {
    const ParticleStore<T>& p = a.particles();
    const ParticleStore<T>& q = b.particles();
    for (std::size_t i = 0; i < n; ++i) {
        if (p.x[i] != q.x[i] || p.y[i] != q.y[i] || p.z[i] != q.z[i] || p.vx[i] != q.vx[i] ||
            p.vy[i] != q.vy[i] || p.vz[i] != q.vz[i]) {
            return false;
        }
    }
    return true;
}

}  // namespace

TEMPLATE_TEST_CASE("constant acceleration follows each scheme's recurrence with a = g, bit for bit",
                   "[recurrence][kernel]", float, double) {
    const FpTrapGuard traps;
    using V = Vec3<TestType>;
    for (Integrator integ : {Integrator::SymplecticEuler, Integrator::Verlet, Integrator::Boris}) {
        INFO(name_of(integ));
        WorldDesc d;
        d.settings.dt = 1.0 / 60.0;
        d.settings.integrator = integ;
        const Vec3d g{0.3, -kG, 0.1};
        d.forces.push_back(GravityDesc{g});
        // Masses whose m g / m rounds away from g: the kernel must not go through the mass.
        d.particles.push_back({{0.0, 10.0, 0.0}, {1.0, 2.0, -3.0}, 0.3, 0.0, false});
        d.particles.push_back({{1.0, -4.0, 2.0}, {-0.7, 0.2, 0.9}, 7.1, 0.0, false});
        World<TestType> world = World<TestType>::create(d).value();
        REQUIRE(world.plan().constant_acceleration);
        const TestType h = TestType(d.settings.dt), hh = h / TestType(2);
        const V ga(g);
        std::vector<V> x, v;
        for (const ParticleDesc& p : d.particles)
            x.push_back(V(p.position)), v.push_back(V(p.velocity));
        for (int k = 0; k < 400; ++k) {
            REQUIRE(world.step() == StepStatus::Ok);
            for (std::size_t i = 0; i < x.size(); ++i) {
                if (integ == Integrator::SymplecticEuler) {
                    v[i] = v[i] + h * ga;
                    x[i] = x[i] + h * v[i];
                } else if (integ == Integrator::Verlet) {
                    const V half = v[i] + hh * ga;
                    x[i] = x[i] + h * half;
                    v[i] = half + hh * ga;
                } else {
                    const V x_half = x[i] + hh * v[i];
                    v[i] = (v[i] + hh * ga) + hh * ga;
                    x[i] = x_half + hh * v[i];
                }
                const ParticleStore<TestType>& s = world.particles();
                REQUIRE((V{s.x[i], s.y[i], s.z[i]} == x[i]));
                REQUIRE((V{s.vx[i], s.vy[i], s.vz[i]} == v[i]));
            }
        }
    }
}

TEMPLATE_TEST_CASE("the uniform-mass kernels give the bits of the per-particle-mass kernels",
                   "[kernel]", float, double) {
    const FpTrapGuard traps;
    // The same particles, with and without a far-away pinned one, which makes the plan read the
    // mass arrays (a pinned particle has inverse mass 0); nothing couples it to the others.
    for (Integrator integ : {Integrator::SymplecticEuler, Integrator::Verlet, Integrator::Boris}) {
        for (const auto& [name, forces] : force_sets()) {
            if (std::string(name) == "gravity")
                continue;  // the constant-acceleration kernel (a = g), tested above
            INFO(name_of(integ) << ", " << name);
            WorldDesc uniform = crowd(2000, integ);
            uniform.forces = forces;
            WorldDesc general = uniform;
            general.particles.push_back({{50.0, 50.0, 50.0}, {}, 1.0, 0.0, true});
            general.settings.max_particles += 1;
            World<TestType> a = World<TestType>::create(uniform).value();
            World<TestType> b = World<TestType>::create(general).value();
            REQUIRE(a.plan().uniform_mass);
            REQUIRE_FALSE(b.plan().uniform_mass);
            REQUIRE(b.plan().pinned);
            for (int k = 0; k < 240; ++k) {
                REQUIRE(a.step() != StepStatus::NonFinite);
                REQUIRE(b.step() != StepStatus::NonFinite);
            }
            // b's explicit pinned particle is slot 0; the emitted ones follow in both.
            const ParticleStore<TestType>& p = a.particles();
            const ParticleStore<TestType>& q = b.particles();
            REQUIRE(p.size() + 1 == q.size());
            bool same = true;
            for (std::size_t i = 0; i < p.size(); ++i) {
                same &= p.x[i] == q.x[i + 1] && p.y[i] == q.y[i + 1] && p.z[i] == q.z[i + 1] &&
                        p.vx[i] == q.vx[i + 1] && p.vy[i] == q.vy[i + 1] && p.vz[i] == q.vz[i + 1];
            }
            CHECK(same);
        }
    }
}

TEMPLATE_TEST_CASE("a lone plane tested in the update loop gives the bits of the general walls",
                   "[kernel][walls]", float, double) {
    const FpTrapGuard traps;
    // A floor alone is tested in the kernels' update loop (Walls::sole_plane); with a second
    // plane far below it, which no particle comes near, the general wall stage runs. The same
    // particles must reach collide_near: the same states and the same impacts, with uniform
    // masses and with a pinned particle resting on the floor.
    for (Integrator integ : {Integrator::SymplecticEuler, Integrator::Verlet, Integrator::Boris}) {
        for (const auto& [name, forces] : force_sets()) {
            for (bool pinned : {false, true}) {
                INFO(name_of(integ) << ", " << name << (pinned ? ", pinned" : ""));
                WorldDesc lone = crowd(2000, integ);
                lone.forces = forces;
                lone.planes.resize(1);  // the floor
                lone.settings.events.impact = true;
                if (pinned) {
                    lone.particles.push_back({{0.3, 0.0, 0.2}, {}, 1.0, 0.0, true});
                    lone.settings.max_particles += 1;
                }
                WorldDesc general = lone;
                general.planes.push_back(PlaneDesc{{0.0, -100.0, 0.0}, {0.0, 1.0, 0.0}, 0.5, 0.0});
                World<TestType> a = World<TestType>::create(lone).value();
                World<TestType> b = World<TestType>::create(general).value();
                std::size_t impacts = 0;
                for (int k = 0; k < 240; ++k) {
                    REQUIRE(a.step() != StepStatus::NonFinite);
                    REQUIRE(b.step() != StepStatus::NonFinite);
                    REQUIRE(a.events().size() == b.events().size());
                    for (std::size_t e = 0; e < a.events().size(); ++e)
                        REQUIRE(same_event(a.events()[e], b.events()[e]));
                    impacts += a.events().size();
                }
                CHECK(same_particles(a, b, a.particles().size()));
                CHECK(impacts > 100);
            }
        }
    }
}

TEMPLATE_TEST_CASE("a step split between threads gives the bits of one thread", "[kernel][threads]",
                   float, double) {
    const FpTrapGuard traps;
    // 20 000 particles: above the size at which World starts splitting a step. Only the fused
    // kernels and implicit Euler split their passes (docs/physics.md, "Threads"); explicit
    // Euler, midpoint and RK4 run on the calling thread whatever the setting, so a comparison
    // of theirs could not fail and is not made. Implicit Euler needs springs: the cloth below.
    for (Integrator integ : {Integrator::SymplecticEuler, Integrator::Verlet, Integrator::Boris}) {
        for (const auto& [name, forces] : force_sets()) {
            INFO(name_of(integ) << ", " << name);
            WorldDesc d = crowd(20000, integ);
            d.forces = forces;
            for (unsigned threads : {2u, 3u, 8u}) {
                INFO(threads << " threads");
                WorldDesc dt = d;
                dt.settings.threads = threads;
                World<TestType> many = World<TestType>::create(dt).value();
                World<TestType> reference = World<TestType>::create(d).value();
                for (int k = 0; k < 20; ++k) {
                    REQUIRE(reference.step() != StepStatus::NonFinite);
                    REQUIRE(many.step() != StepStatus::NonFinite);
                }
                CHECK(many.state_hash() == reference.state_hash());
            }
        }
    }
}

TEMPLATE_TEST_CASE("a cloth split between threads gives the bits of one thread",
                   "[kernel][threads]", float, double) {
    const FpTrapGuard traps;
    // 150 x 150 particles and their structural springs, two corners pinned, over a floor.
    // Each particle is moved off the lattice by up to 1 mm (a tenth of the rest length), so
    // that every spring pulls from the first step: the slots where the threads' runs meet see
    // forces (on a flat cloth they would see none for hundreds of steps).
    constexpr std::size_t kSide = 150;
    WorldDesc d;
    d.settings.dt = 1.0 / 240.0;
    const auto jitter = [](std::size_t k) { return 1e-6 * double(k * 7919 % 2001) - 1e-3; };
    for (std::size_t j = 0; j < kSide; ++j) {
        for (std::size_t i = 0; i < kSide; ++i) {
            const bool pinned = j == 0 && (i == 0 || i == kSide - 1);
            const auto at = std::uint32_t(j * kSide + i);
            const Vec3d where{0.01 * double(i) + jitter(3 * at), 0.05 + jitter(3 * at + 1),
                              0.01 * double(j) + jitter(3 * at + 2)};
            d.particles.push_back({where, {}, 0.01, 0.0, pinned});
            if (i + 1 < kSide)
                d.springs.push_back({at, at + 1, 50.0, 0.02, 0.01});
            if (j + 1 < kSide)
                d.springs.push_back({at, std::uint32_t(at + kSide), 50.0, 0.02, 0.01});
        }
    }
    d.forces = {GravityDesc{}, DragDesc{0.002}};
    d.planes = {PlaneDesc{{0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 0.3, 0.5}};
    for (Integrator integ : {Integrator::SymplecticEuler, Integrator::Verlet, Integrator::Boris,
                             Integrator::ImplicitEuler}) {
        INFO(name_of(integ));
        d.settings.integrator = integ;
        for (const unsigned threads : {2u, 3u}) {
            INFO(threads << " threads");
            d.settings.threads = 1;
            World<TestType> one = World<TestType>::create(d).value();
            d.settings.threads = threads;
            World<TestType> split = World<TestType>::create(d).value();
            for (int k = 0; k < 40; ++k) {
                REQUIRE(one.step() != StepStatus::NonFinite);
                REQUIRE(split.step() != StepStatus::NonFinite);
            }
            CHECK(one.state_hash() == split.state_hash());
            CHECK(same_particles(one, split, one.size()));
        }
    }
}

TEMPLATE_TEST_CASE("springs in runs give the bits of the same springs summed one by one",
                   "[kernel][springs][threads]", float, double) {
    const FpTrapGuard traps;
    // 10 000 pairs (2k, 2k + 1) on springs, every third with its ends swapped, then 2 000
    // springs (k, k + 5 000): runs (SpringSet::Run), whose forces each instruction set's
    // kernels sum in vectors. The reference world has the same springs with an inert one
    // (k_s = k_d = 0) after each, which breaks every run and adds +-0 to sums that are never
    // -0: the same bits, every spring through the scatter's loop. 20 000 particles: on 2
    // threads the fused kernels and implicit Euler split the sum.
    constexpr std::uint32_t kPairs = 10000;
    WorldDesc d;
    d.settings.dt = 1.0 / 240.0;
    const auto jitter = [](std::uint32_t k) { return 1e-5 * double(k * 7919 % 2001) - 1e-2; };
    for (std::uint32_t k = 0; k < kPairs; ++k) {
        const Vec3d centre{0.3 * double(k % 100), 1.0 + 0.3 * double(k / 100), 0.0};
        const Vec3d half{0.2 + jitter(3 * k), jitter(3 * k + 1), jitter(3 * k + 2)};
        d.particles.push_back({centre + half, {0.0, 0.5, 0.0}, 1.0, 0.1, false});
        d.particles.push_back({centre - half, {0.0, -0.5, 0.1}, 3.0, -0.1, false});
        const std::uint32_t a = 2 * k, b = 2 * k + 1;
        const double rest = 0.3 + 0.01 * double(k % 7);
        if (k % 3 == 1)
            d.springs.push_back({b, a, 40.0, 0.2, rest});
        else
            d.springs.push_back({a, b, 40.0, 0.2, rest});
    }
    for (std::uint32_t k = 0; k < 2000; ++k)
        d.springs.push_back({k, k + 5000, 10.0, 0.1, -1.0});
    WorldDesc inert = d;
    inert.springs.clear();
    for (const SpringDesc& s : d.springs) {
        inert.springs.push_back(s);
        inert.springs.push_back({0, 2 * kPairs - 1, 0.0, 0.0, 1.0});
    }
    for (const auto& [name, forces] :
         {std::pair{"gravity+drag", std::vector<ForceDesc>{GravityDesc{}, DragDesc{0.01}}},
          std::pair{"gravity+drag+magnetic+tornado",
                    std::vector<ForceDesc>{GravityDesc{}, DragDesc{0.01},
                                           MagneticDesc{{0.0, 0.3, 2.0}}, tornado()}}}) {
        for (Integrator integ : all_integrators()) {
            INFO(name_of(integ) << ", " << name);
            d.forces = inert.forces = forces;
            d.settings.integrator = inert.settings.integrator = integ;
            World<TestType> reference = World<TestType>::create(inert).value();
            World<TestType> runs = World<TestType>::create(d).value();
            d.settings.threads = 2;
            World<TestType> split = World<TestType>::create(d).value();
            d.settings.threads = 1;
            for (int k = 0; k < 30; ++k) {
                REQUIRE(reference.step() != StepStatus::NonFinite);
                REQUIRE(runs.step() != StepStatus::NonFinite);
                REQUIRE(split.step() != StepStatus::NonFinite);
            }
            CHECK(same_particles(runs, reference, runs.size()));
            CHECK(same_particles(split, reference, runs.size()));
        }
    }
}

TEST_CASE("the kernels without springs find a non-finite state as they write it",
          "[diagnostics][kernel]") {
    // No FP traps: the state overflows on purpose. One particle among 20 000 (so that the step
    // is split between threads) at x = 3.4e38 m flies at 3e38 m/s; its first step overflows
    // its position (the float maximum is 3.403e38).
    for (const auto& [name, forces] : force_sets()) {
        for (Integrator integ : {Integrator::SymplecticEuler, Integrator::Verlet, Integrator::Boris,
                                 Integrator::Euler, Integrator::Midpoint, Integrator::Rk4}) {
            for (unsigned threads : {1u, 2u}) {
                INFO(name << ", " << name_of(integ) << ", " << threads << " threads");
                WorldDesc d = crowd(20000, integ);
                d.forces = forces;
                d.settings.threads = threads;
                d.settings.max_particles += 1;
                d.particles.push_back({{3.4e38, 0.5, 0.0}, {3e38, 0.0, 0.0}, 0.002, 0.0, false});
                World<float> world = World<float>::create(d).value();
                REQUIRE(world.step() == StepStatus::NonFinite);
                CHECK(world.failure().step == 1);
                CHECK(world.failure().particle_id == 0);
                CHECK(world.failure().quantity == "position.x");

                d.settings.check_finite = false;
                World<float> unchecked = World<float>::create(d).value();
                CHECK(unchecked.step() == StepStatus::Ok);
                CHECK_FALSE(std::isfinite(unchecked.particles().x[0]));
            }
        }
    }
}

TEST_CASE("the kernels with springs find a non-finite state as they write it",
          "[diagnostics][kernel]") {
    // As above, with a spring: particle 0 at x = 3.4e38 m flies at 3e38 m/s on a spring to
    // particle 1. Each scheme's passes must see the overflow: a kernel that reported the step
    // finite would have World::step skip its own Validate pass, and the step would pass. Verlet
    // finishes the positions in its first pass and the velocities in its last: at 3.395e38 m/s
    // under an acceleration of 3e38 m/s^2 the half-kicked velocity and the position stay finite,
    // and the velocity overflows in the second half-kick. Euler, midpoint and RK4 check the
    // state their last stage writes, with walls on as well (their stage after the step; the
    // wall here does not make the state non-finite, so their check again after a wall is not
    // what this tests).
    struct Case {
        Integrator integrator;
        const char* quantity;
        Vec3d x, v;
        double acceleration;
        bool walls = false;
    };
    const Vec3d far{3.4e38, 0.5, 0.0}, fast{3e38, 0.0, 0.0};
    for (const Case& c :
         {Case{Integrator::SymplecticEuler, "position.x", far, fast, 0.0},
          Case{Integrator::Verlet, "position.x", far, fast, 0.0},
          Case{Integrator::Boris, "position.x", far, fast, 0.0},
          Case{Integrator::Verlet, "velocity.x", {0.5, 0.5, 0.0}, {3.395e38, 0.0, 0.0}, 3e38},
          Case{Integrator::Euler, "position.x", far, fast, 0.0},
          Case{Integrator::Midpoint, "position.x", far, fast, 0.0},
          Case{Integrator::Rk4, "position.x", far, fast, 0.0},
          Case{Integrator::Euler, "position.x", far, fast, 0.0, true},
          Case{Integrator::Rk4, "position.x", far, fast, 0.0, true}}) {
        for (unsigned threads : {1u, 2u}) {
            INFO(name_of(c.integrator) << ", " << c.quantity << ", " << threads << " threads"
                                       << (c.walls ? ", walls" : ""));
            WorldDesc d = crowd(20000, c.integrator);
            d.forces = {GravityDesc{}};
            if (c.acceleration != 0.0)
                d.forces.push_back(GravityDesc{{c.acceleration, 0.0, 0.0}});
            if (!c.walls)
                d.planes.clear();
            d.settings.threads = threads;
            d.settings.max_particles += 2;
            d.particles.push_back({c.x, c.v, 0.002, 0.0, false});
            d.particles.push_back({{0.5, 0.6, 0.0}, {}, 0.002, 0.0, false});
            d.springs.push_back({0, 1, 50.0, 0.0, 0.1});
            World<float> world = World<float>::create(d).value();
            REQUIRE(world.step() == StepStatus::NonFinite);
            CHECK(world.failure().step == 1);
            CHECK(world.failure().particle_id == 0);
            CHECK(world.failure().quantity == c.quantity);
        }
    }
}

}  // namespace gust::test
