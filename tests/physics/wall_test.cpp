// Walls: swept impacts (times and heights of bounces, no tunnelling at any speed), resting
// contact, Coulomb friction with a static stop, slopes and corners.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <limits>
#include <numbers>
#include <vector>

#include "engine/core/hash.h"
#include "tests/physics/physics_test_support.h"

namespace gust::test {
namespace {

PlaneDesc floor_plane(double restitution, double friction) {
    return {{0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, restitution, friction};
}

WorldDesc ball(Vec3d x, Vec3d v, double dt, Integrator integ = Integrator::Auto) {
    WorldDesc d;
    d.settings.dt = dt;
    d.settings.integrator = integ;
    d.particles.push_back({x, v, 1.0, 0.0, false});
    d.forces.push_back(GravityDesc{{0.0, -kG, 0.0}});
    return d;
}

}  // namespace

TEST_CASE("bounce times and heights match the closed form to 1e-9 at dt = 1/30 and 1e-3",
          "[walls][bounce]") {
    const FpTrapGuard traps;
    const double height = 1.0, e = 0.7;
    for (double dt : {1.0 / 30.0, 1e-3}) {
        WorldDesc d = ball({0.0, height, 0.0}, {}, dt);
        d.planes.push_back(floor_plane(e, 0.0));
        World<double> world = World<double>::create(d).value();
        REQUIRE(world.plan().integrator == Integrator::Verlet);

        // Impact k (from 0) at t_k; the ball leaves it at u_k = e^(k+1) v_0 and rises to
        // e^(2(k+1)) H.
        const double v_first = std::sqrt(2.0 * kG * height);
        std::vector<double> impact_times, apex_heights;
        double t = std::sqrt(2.0 * height / kG), u = v_first;
        for (int k = 0; k < 40; ++k) {
            impact_times.push_back(t);
            u *= e;
            apex_heights.push_back(u * u / (2.0 * kG));
            t += 2.0 * u / kG;
        }
        // Only bounces whose flights last more than two steps are one to a step.
        std::size_t resolvable = 0;
        while (resolvable + 1 < impact_times.size() &&
               impact_times[resolvable + 1] - impact_times[resolvable] > 2.0 * dt)
            ++resolvable;
        resolvable = std::min<std::size_t>(resolvable, 12);
        REQUIRE(resolvable >= 7);

        std::size_t seen = 0;
        double worst_time = 0.0, worst_height = 0.0;
        double vy = 0.0;
        while (seen < resolvable) {
            REQUIRE(world.step() == StepStatus::Ok);
            const Vec3d x = position_of(world, 0), v = velocity_of(world, 0);
            REQUIRE(x.y >= 0.0);
            const bool bounced = std::abs(v.y - (vy - kG * dt)) > 1e-6;
            vy = v.y;
            if (!bounced)
                continue;
            // Back along the post-bounce parabola to the floor: x.y = v.y s + g s^2 / 2.
            const double s = 2.0 * x.y / (v.y + std::sqrt(v.y * v.y + 2.0 * kG * x.y));
            const double impact = world.time() - s;
            const double apex = x.y + v.y * v.y / (2.0 * kG);
            worst_time = std::max(worst_time, std::abs(impact - impact_times[seen]));
            worst_height = std::max(worst_height, std::abs(apex - apex_heights[seen]));
            ++seen;
        }
        std::cout << "bounces at dt = " << dt << ": " << seen
                  << " impacts, largest impact time error " << worst_time
                  << " s, largest bounce height error " << worst_height << " m\n";
        CHECK(worst_time <= 1e-9);
        CHECK(worst_height <= 1e-9);
        // The bounces shrink geometrically and the ball ends at rest on the floor.
        for (int k = 0; k < int(4.0 / dt); ++k)
            REQUIRE(world.step() == StepStatus::Ok);
        CHECK(std::abs(position_of(world, 0).y) <= 1e-9);
        CHECK(velocity_of(world, 0) == Vec3d{});
    }
}

TEST_CASE("friction stops a sliding particle at v0^2 / (2 mu g), and it stays there",
          "[walls][friction]") {
    const FpTrapGuard traps;
    const double v0 = 3.0, mu = 0.4;
    const double exact = v0 * v0 / (2.0 * mu * kG);
    for (Integrator integ : all_integrators()) {
        for (double dt : {1.0 / 60.0, 1e-3}) {
            WorldDesc d = ball({0.0, 0.0, 0.0}, {v0, 0.0, 0.0}, dt, integ);
            d.planes.push_back(floor_plane(0.5, mu));
            World<double> world = World<double>::create(d).value();
            const int steps = int(std::ceil(v0 / (mu * kG) / dt)) + 5;
            run_ok(world, steps);
            const Vec3d stopped = position_of(world, 0);
            const double error = std::abs(stopped.x - exact);
            INFO(name_of(integ) << " dt " << dt << ": stopped at " << stopped.x << ", exact "
                                << exact << ", error " << error);
            if (integ == Integrator::Verlet && dt == 1e-3)
                std::cout << "friction stop distance: exact " << exact << " m, error " << error
                          << " m\n";
            CHECK(error <= 1e-12);
            CHECK(velocity_of(world, 0) == Vec3d{});
            CHECK(std::abs(stopped.y) <= 1e-12);
            // Static stop: no creep, no jitter.
            for (int k = 0; k < 1000; ++k) {
                REQUIRE(world.step() == StepStatus::Ok);
                REQUIRE(position_of(world, 0) == stopped);
                REQUIRE(velocity_of(world, 0) == Vec3d{});
            }
        }
    }
}

TEST_CASE("static friction holds a particle on a slope when tan(angle) < mu, else it slides",
          "[walls][friction]") {
    const FpTrapGuard traps;
    const double angle = 20.0 * std::numbers::pi / 180.0;
    const Vec3d normal{-std::sin(angle), std::cos(angle), 0.0};
    const Vec3d downhill{-std::cos(angle), -std::sin(angle), 0.0};
    const Vec3d start = 2.0 * Vec3d{std::cos(angle), std::sin(angle), 0.0};
    for (double mu : {0.5, 0.37, 0.3, 0.0}) {
        const double dt = 1.0 / 120.0;
        WorldDesc d = ball(start, {}, dt);
        d.planes.push_back({{0, 0, 0}, normal, 0.3, mu});
        World<double> world = World<double>::create(d).value();
        INFO("mu " << mu << ", tan(angle) " << std::tan(angle));
        const int steps = 240;
        run_ok(world, steps);
        const Vec3d x = position_of(world, 0);
        if (std::tan(angle) < mu) {
            CHECK(distance(x, start) <= 1e-12);
            CHECK(velocity_of(world, 0) == Vec3d{});
        } else {
            const double accel = kG * (std::sin(angle) - mu * std::cos(angle));
            const double t = steps * dt;
            const double travelled = dot(x - start, downhill);
            CHECK(travelled == Approx(0.5 * accel * t * t).epsilon(1e-9));
            CHECK(std::abs(dot(x, normal)) <= 1e-12);
            CHECK(dot(velocity_of(world, 0), downhill) == Approx(accel * t).epsilon(1e-9));
        }
    }
}

TEMPLATE_TEST_CASE("far from the origin a slope and a corner still hold a resting particle",
                   "[walls][contact]", float, double) {
    const FpTrapGuard traps;
    const double angle = 20.0 * std::numbers::pi / 180.0;
    for (const Vec3d origin : {Vec3d{100.0, 50.0, -30.0}, Vec3d{1000.0, 500.0, 700.0}}) {
        // A tilted wall through `origin`, static friction enough to hold.
        const Vec3d normal{-std::sin(angle), std::cos(angle), 0.0};
        const Vec3d start = origin + 2.0 * Vec3d{std::cos(angle), std::sin(angle), 0.0};
        WorldDesc d = ball(start, {}, 1.0 / 120.0);
        d.planes.push_back({origin, normal, 0.3, 0.5});
        World<TestType> world = World<TestType>::create(d).value();
        const Vec3d placed = position_of(world, 0);  // start rounded to T
        run_ok(world, 2000);
        // Float resolution at 1 km is 6e-5 m: the particle may settle by a few ulps, no more.
        const double ulps = 8.0 * std::numeric_limits<TestType>::epsilon() * length(start);
        INFO("origin " << origin.x << ": moved " << distance(position_of(world, 0), placed));
        CHECK(distance(position_of(world, 0), placed) <= std::max(1e-12, ulps));
        CHECK(velocity_of(world, 0) == Vec3d{});
        // A floor and a wall meeting at `origin`, the particle pushed into both.
        WorldDesc c;
        c.settings.dt = 1.0 / 120.0;
        c.particles.push_back({origin + Vec3d{0.5, 0.0, 0.0}, {}, 1.0, 0.0, false});
        c.forces.push_back(GravityDesc{{-2.0, -kG, 0.0}});
        c.planes.push_back({origin, {0, 1, 0}, 0.5, 0.2});
        c.planes.push_back({origin, {1, 0, 0}, 0.5, 0.2});
        World<TestType> corner = World<TestType>::create(c).value();
        run_ok(corner, 2000);
        const Vec3d rest = position_of(corner, 0);
        CHECK(std::abs(rest.x - origin.x) <= std::max(1e-9, ulps));
        CHECK(std::abs(rest.y - origin.y) <= std::max(1e-9, ulps));
        run_ok(corner, 2000);
        CHECK(position_of(corner, 0) == rest);
    }
}

TEMPLATE_TEST_CASE("a particle resting on a floor stays within 1e-9 m of it for 1e5 steps",
                   "[walls][contact]", float, double) {
    const FpTrapGuard traps;
    for (double drop : {0.0, 0.05}) {
        WorldDesc d = ball({0.3, drop, -0.2}, {}, 1.0 / 240.0);
        d.planes.push_back(floor_plane(0.5, 0.2));
        World<TestType> world = World<TestType>::create(d).value();
        run_ok(world, 2000);  // the dropped one settles
        const Vec3d rest = position_of(world, 0);
        double worst = 0.0;
        for (int k = 0; k < 100000; ++k) {
            if (world.step() != StepStatus::Ok)
                FAIL("step " << k);
            worst = std::max(worst, std::abs(double(world.particles().y[0])));
        }
        INFO("drop " << drop << ": largest |y| " << worst);
        CHECK(worst <= 1e-9);
        CHECK(distance(position_of(world, 0), rest) <= 1e-9);
    }
}

TEST_CASE("resting contact holds under every integrator", "[walls][contact]") {
    const FpTrapGuard traps;
    for (Integrator integ : all_integrators()) {
        WorldDesc d = ball({0.0, 0.0, 0.0}, {}, 1.0 / 60.0, integ);
        d.planes.push_back(floor_plane(0.5, 0.0));
        World<double> world = World<double>::create(d).value();
        double worst = 0.0;
        for (int k = 0; k < 10000; ++k) {
            REQUIRE(world.step() == StepStatus::Ok);
            worst = std::max(worst, std::abs(position_of(world, 0).y));
        }
        INFO(name_of(integ) << ": largest |y| " << worst);
        CHECK(worst <= 1e-9);
    }
}

TEST_CASE("a particle at 1000 m/s bounces off a wall at its time of impact", "[walls][swept]") {
    const FpTrapGuard traps;
    const double dt = 1.0 / 60.0;
    for (Integrator integ : all_integrators()) {
        WorldDesc d;
        d.settings.dt = dt;
        d.settings.integrator = integ;
        d.particles.push_back({{0.5, 0.0, 0.0}, {-1000.0, 0.0, 0.0}, 1.0, 0.0, false});
        d.planes.push_back({{0, 0, 0}, {1, 0, 0}, 1.0, 0.0});
        World<double> world = World<double>::create(d).value();
        REQUIRE(world.step() == StepStatus::Ok);
        // Impact after 0.5 ms; the rest of the step flown back at 1000 m/s.
        INFO(name_of(integ));
        CHECK(position_of(world, 0).x == Approx((dt - 0.5e-3) * 1000.0).epsilon(1e-12));
        CHECK(velocity_of(world, 0).x == Approx(1000.0).epsilon(1e-12));
    }
}

TEST_CASE("nothing escapes a closed box at 1000 m/s, whatever the integrator", "[walls][swept]") {
    const FpTrapGuard traps;
    constexpr int kParticles = 200;
    for (Integrator integ : all_integrators()) {
        for (double restitution : {1.0, 0.6}) {
            WorldDesc d;
            d.settings.dt = 1.0 / 60.0;
            d.settings.integrator = integ;
            const bool elastic = restitution == 1.0;
            if (!elastic)
                d.forces.push_back(GravityDesc{{0.0, -kG, 0.0}});
            for (int i = 0; i < kParticles; ++i) {
                auto u = [&](int k) { return 2.0 * unit_double(counter_hash(5, 0, i, k)) - 1.0; };
                const Vec3d dir = normalized(Vec3d{u(0), u(1), u(2)});
                d.particles.push_back(
                    {{0.9 * u(3), 0.9 * u(4), 0.9 * u(5)}, 1000.0 * dir, 1.0, 0.0, false});
            }
            for (int axis = 0; axis < 3; ++axis) {
                for (double side : {-1.0, 1.0}) {
                    Vec3d n;
                    (axis == 0 ? n.x : axis == 1 ? n.y : n.z) = -side;
                    // The wall at coordinate `side`, its normal pointing into the box.
                    d.planes.push_back({-n, n, restitution, elastic ? 0.0 : 0.1});
                }
            }
            World<double> world = World<double>::create(d).value();
            INFO(name_of(integ) << ", restitution " << restitution);
            double worst_out = 0.0, worst_speed = 0.0;
            for (int k = 0; k < 300; ++k) {
                REQUIRE(world.step() == StepStatus::Ok);
                const ParticleStore<double>& s = world.particles();
                for (std::size_t i = 0; i < s.size(); ++i) {
                    const double out =
                        std::max({std::abs(s.x[i]), std::abs(s.y[i]), std::abs(s.z[i])}) - 1.0;
                    worst_out = std::max(worst_out, out);
                    if (elastic)
                        worst_speed = std::max(
                            worst_speed, std::abs(length(velocity_of(world, i)) - 1000.0) / 1000.0);
                }
            }
            CHECK(worst_out <= 1e-12);
            // Elastic walls and no force: every bounce keeps the speed.
            if (elastic)
                CHECK(worst_speed <= 1e-9);
        }
    }
}

TEST_CASE("a corner holds a particle pushed into both walls, with friction from both",
          "[walls][corner]") {
    const FpTrapGuard traps;
    const Vec3d g{-2.0, -kG, 0.0};
    auto corner = [&](Vec3d x, Vec3d v, double mu, double restitution) {
        WorldDesc d;
        d.settings.dt = 1.0 / 120.0;
        d.particles.push_back({x, v, 1.0, 0.0, false});
        d.forces.push_back(GravityDesc{g});
        d.planes.push_back({{0, 0, 0}, {0, 1, 0}, restitution, mu});  // floor
        d.planes.push_back({{0, 0, 0}, {1, 0, 0}, restitution, mu});  // wall
        return d;
    };
    SECTION("at rest in the corner it stays") {
        World<double> world = World<double>::create(corner({0, 0, 0.3}, {}, 0.0, 0.5)).value();
        for (int k = 0; k < 10000; ++k) {
            REQUIRE(world.step() == StepStatus::Ok);
            REQUIRE(distance(position_of(world, 0), Vec3d{0, 0, 0.3}) <= 1e-12);
        }
    }
    SECTION("sliding into the wall it bounces, settles and stays in the corner") {
        World<double> world = World<double>::create(corner({1.0, 0, 0}, {}, 0.0, 0.5)).value();
        for (int k = 0; k < 2000; ++k) {
            REQUIRE(world.step() == StepStatus::Ok);
            const Vec3d x = position_of(world, 0);
            REQUIRE(x.x >= -1e-12);
            REQUIRE(x.y >= -1e-12);
        }
        for (int k = 0; k < 10000; ++k) {
            REQUIRE(world.step() == StepStatus::Ok);
            const Vec3d x = position_of(world, 0);
            REQUIRE(std::abs(x.x) <= 1e-9);
            REQUIRE(std::abs(x.y) <= 1e-9);
        }
    }
    SECTION("sliding along the edge it stops at v^2 / (2 mu (N_floor + N_wall))") {
        const double v0 = 2.0, mu = 0.3;
        World<double> world = World<double>::create(corner({0, 0, 0}, {0, 0, v0}, mu, 0.5)).value();
        run_ok(world, 200);
        const double exact = v0 * v0 / (2.0 * mu * (kG + 2.0));
        CHECK(position_of(world, 0).z == Approx(exact).epsilon(1e-12));
        CHECK(std::abs(position_of(world, 0).x) <= 1e-12);
        CHECK(std::abs(position_of(world, 0).y) <= 1e-12);
    }
}

namespace {

/// Particles on and about a plane through `point` with normal `up`: resting, sliding at speeds
/// that stop within a step, within the run or not at all, a hair above or below it within the
/// contact distance, drifting off it slowly, falling onto it from heights; every seventh pinned
/// when `pinned`, masses of their own unless `uniform`.
WorldDesc floor_scene(Vec3d point, Vec3d up, bool uniform, bool pinned) {
    WorldDesc d;
    d.settings.dt = 1.0 / 240.0;
    const Vec3d n = normalized(up);
    const Vec3d t1 = normalized(cross(n, Vec3d{0.3, 0.1, 1.0}));
    const Vec3d t2 = cross(n, t1);
    for (int k = 0; k < 300; ++k) {
        const double u = double(k % 17) - 8.0, w = double(k / 17) - 9.0;
        const double angle = 0.7 * k;
        const double speed = (k % 5) * 0.004 * (k % 11);  // 0 .. 0.16 m/s
        Vec3d v = speed * (std::cos(angle) * t1 + std::sin(angle) * t2);
        double height = 0.0;
        switch (k % 6) {
            case 1:
                height = 3e-7 * double(k % 3 + 1);
                break;  // within the contact distance
            case 2:
                height = -2e-7 * double(k % 3 + 1);
                break;  // within it, behind the plane
            case 3:
                v = v + 4e-4 * double(k % 3 - 1) * n;
                break;  // slowly towards or off it
            case 4:
                height = 0.05 + 0.01 * double(k % 7);
                break;  // falls onto it
            default:
                break;
        }
        ParticleDesc p = particle_at(point + 0.1 * u * t1 + 0.1 * w * t2 + height * n, v,
                                     uniform ? 1.0 : 0.5 + 0.01 * double(k % 13));
        p.pinned = pinned && k % 7 == 3;
        d.particles.push_back(p);
        // From the 150th on, each followed by 7 far above the plane (never near it), so that
        // the later blocks hold few particles at the plane: rest_on_plane_slots then works on
        // copies of them, where the first blocks, all at the plane, go through it whole.
        for (int j = 0; k >= 150 && j < 7; ++j) {
            d.particles.push_back(
                particle_at(point + 0.1 * u * t1 + 0.1 * w * t2 + (100.0 + double(j)) * n, v,
                            uniform ? 1.0 : 0.7 + 0.05 * double(j)));
        }
    }
    d.forces.push_back(GravityDesc{{0.0, -kG, 0.0}});
    d.forces.push_back(DragDesc{0.02});
    return d;
}

template <typename T>
std::vector<T> state_bits(const World<T>& world) {
    std::vector<T> y(6 * world.size());
    world.get_state(y);
    return y;
}

}  // namespace

TEST_CASE("a lone plane's resting and sliding contacts are collide()'s, bit for bit",
          "[walls][contact]") {
    // rest_on_plane (world_fused.h) takes the particles a lone plane holds in a vectorised loop
    // of their own, over the whole block or, where the block has few at the plane, over copies
    // of those (rest_on_plane_slots); with a second plane, far off and never touched, the walls
    // are not one plane, and every particle goes through collide(): the two worlds must agree
    // bitwise.
    const FpTrapGuard traps;
    const PlaneDesc floor_desc{{0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 0.3, 0.5};
    const PlaneDesc tilted{{0.5, -0.2, 0.3}, {0.08, 1.0, -0.05}, 0.2, 0.12};
    const PlaneDesc far_off{{0.0, 1e4, 0.0}, {0.0, -1.0, 0.0}, 0.5, 0.0};
    const auto run = [&]<typename T>(const PlaneDesc& plane, Integrator integrator, bool uniform,
                                     bool fields) {
        WorldDesc d = floor_scene(plane.point, plane.normal, uniform, !uniform);
        d.settings.integrator = integrator;
        if (fields) {
            TornadoDesc tornado;
            tornado.vortex.magnitude = 2.0;
            tornado.vortex.core_radius = 0.4;
            tornado.inflow = 1.5;
            tornado.lift = 0.5;
            d.forces.push_back(tornado);
        }
        World<T> lone = World<T>::create(d).value();
        World<T> two = World<T>::create(d).value();
        const PlaneId a = lone.add_plane(plane);
        const PlaneId b = two.add_plane(plane);
        two.add_plane(far_off);
        std::size_t differ = 0;
        for (int step = 0; step < 600; ++step) {
            if (step == 300) {  // the plane rises along its normal: the particles ride on it
                const Vec3d lift = 0.2 * normalized(plane.normal);
                lone.set_plane(a, plane, lift);
                two.set_plane(b, plane, lift);
            }
            REQUIRE(lone.step() == StepStatus::Ok);
            REQUIRE(two.step() == StepStatus::Ok);
            const std::vector<T> y1 = state_bits(lone), y2 = state_bits(two);
            REQUIRE(y1.size() == y2.size());
            differ += std::memcmp(y1.data(), y2.data(), y1.size() * sizeof(T)) != 0;
        }
        CHECK(differ == 0);
    };
    for (const Integrator integrator :
         {Integrator::Verlet, Integrator::SymplecticEuler, Integrator::Boris}) {
        for (const bool uniform : {true, false}) {
            for (const bool fields : {false, true}) {
                for (const PlaneDesc* plane : {&floor_desc, &tilted}) {
                    INFO(name_of(integrator) << (uniform ? ", one mass" : ", masses and pins")
                                             << (fields ? ", tornado" : "")
                                             << (plane == &tilted ? ", tilted" : ", floor"));
                    run.template operator()<float>(*plane, integrator, uniform, fields);
                    run.template operator()<double>(*plane, integrator, uniform, fields);
                }
            }
        }
    }
}

}  // namespace gust::test
