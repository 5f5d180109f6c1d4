// The force laws, read back through the solver interface's derivative (f/m), and one implicit
// Euler step checked against a dense solve of Baraff and Witkin's linear system.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "engine/physics/force_set.h"
#include "engine/physics/spring_set.h"
#include "tests/physics/physics_test_support.h"

namespace gust::test {
namespace {

/// f/m of particle `slot` at the world's state, through derivative().
template <typename T>
Vec3d acceleration(World<T>& world, std::size_t slot) {
    std::vector<T> dydt(world.dimension());
    world.derivative(dydt);
    const std::size_t n = world.size();
    return {double(dydt[3 * n + slot]), double(dydt[4 * n + slot]), double(dydt[5 * n + slot])};
}

WorldDesc single(Vec3d x, Vec3d v, double mass, double charge) {
    WorldDesc d;
    d.settings.dt = 0.01;
    d.particles.push_back({x, v, mass, charge, false});
    return d;
}

bool near(const Vec3d& a, const Vec3d& b, double tol) {
    return distance(a, b) <= tol * std::max(1.0, length(b));
}

}  // namespace

TEST_CASE("gravity, drag, magnetic and attractor forces follow their laws", "[forces]") {
    const FpTrapGuard traps;
    const Vec3d x{0.3, -1.2, 2.0}, v{1.5, -0.5, 0.25};
    const double m = 0.7, q = -0.4;
    WorldDesc d = single(x, v, m, q);
    d.forces.push_back(GravityDesc{{0.1, -kG, 0.2}});
    d.forces.push_back(GravityDesc{{0.0, 1.0, 0.0}});  // gravities add
    d.forces.push_back(DragDesc{0.3});
    d.forces.push_back(MagneticDesc{{0.2, -0.1, 1.5}});
    const AttractorDesc attractor{{1.0, 1.0, -1.0}, 2.5, 0.3};
    d.forces.push_back(attractor);
    World<double> world = World<double>::create(d).value();
    const Vec3d to = attractor.center - x;
    const double s = dot(to, to) + attractor.softening * attractor.softening;
    const Vec3d f = m * Vec3d{0.1, 1.0 - kG, 0.2} - 0.3 * v + q * cross(v, Vec3d{0.2, -0.1, 1.5}) +
                    (m * attractor.strength / (s * std::sqrt(s))) * to;
    CHECK(near(acceleration(world, 0), (1.0 / m) * f, 1e-14));
}

TEST_CASE("a vortex relaxes particles towards a swirl of angular speed magnitude / R^tightness",
          "[forces]") {
    const FpTrapGuard traps;
    const VortexDesc vortex{{1.0, 0.0, -0.5}, {0.0, 2.0, 0.0}, 1.8, 1.5, 0.05, 0.8};
    const Vec3d axis{0, 1, 0};
    auto air = [&](const Vec3d& x) {
        const Vec3d dd = x - vortex.center;
        const Vec3d r = dd - dot(dd, axis) * axis;
        const double w =
            vortex.magnitude /
            std::pow(dot(r, r) + vortex.core_radius * vortex.core_radius, vortex.tightness / 2.0);
        return w * cross(axis, r);
    };
    for (const Vec3d x : {Vec3d{2.0, 3.0, -0.5}, Vec3d{1.0, 0.5, 0.7}, Vec3d{-3.0, 0.0, 2.0}}) {
        const Vec3d v{0.2, 0.1, -0.3};
        WorldDesc d = single(x, v, 2.0, 0.0);
        d.forces.push_back(vortex);
        World<double> world = World<double>::create(d).value();
        // A relaxation towards the air velocity: f / m = coupling (u(x) - v).
        CHECK(near(acceleration(world, 0), vortex.coupling * (air(x) - v), 1e-14));
    }
    // Far outside the core the angular speed is the seed lecture's magnitude / R^tightness.
    const Vec3d far{101.0, 0.0, -0.5};
    CHECK(length(air(far)) / 100.0 ==
          Approx(vortex.magnitude / std::pow(100.0, vortex.tightness)).epsilon(1e-6));
    // On the axis, R = 0: the softened law is finite, and the air is still.
    WorldDesc d = single(vortex.center + Vec3d{0, 4, 0}, {}, 1.0, 0.0);
    d.forces.push_back(vortex);
    World<double> world = World<double>::create(d).value();
    const Vec3d a = acceleration(world, 0);
    CHECK(is_finite(a));
    CHECK(length(a) == 0.0);
    // Just off the axis the swirl is bounded by magnitude R / core^tightness.
    const Vec3d off = vortex.center + Vec3d{1e-9, 0, 0};
    const double radius = off.x - vortex.center.x;  // 1e-9 as rounded
    WorldDesc d2 = single(off, {}, 1.0, 0.0);
    d2.forces.push_back(vortex);
    World<double> w2 = World<double>::create(d2).value();
    CHECK(length(acceleration(w2, 0)) <= vortex.coupling * vortex.magnitude * radius /
                                             std::pow(vortex.core_radius, 1.5) * (1 + 1e-12));
}

TEST_CASE("a tornado adds lift along its axis and inflow towards it", "[forces]") {
    const FpTrapGuard traps;
    TornadoDesc t;
    t.vortex = {{0, 0, 0}, {0, 1, 0}, 1.0, 1.0, 0.1, 1.2};
    t.lift = 3.0;
    t.lift_radius = 2.0;
    t.inflow = 0.5;
    const Vec3d x{1.5, 2.0, -2.0}, v{0.3, 0.0, 0.1};
    WorldDesc d = single(x, v, 1.0, 0.0);
    d.forces.push_back(t);
    World<double> world = World<double>::create(d).value();
    const Vec3d r{1.5, 0.0, -2.0};
    const double radius = length(r);  // 2.5
    const double w = 1.0 / std::sqrt(radius * radius + 0.01);
    const Vec3d u =
        w * cross(Vec3d{0, 1, 0}, r) +
        (t.lift / (1.0 + (radius / t.lift_radius) * (radius / t.lift_radius))) * Vec3d{0, 1, 0} -
        (t.inflow / radius) * r;
    CHECK(near(acceleration(world, 0), 1.2 * (u - v), 1e-14));
    // On the axis: finite, pure lift.
    WorldDesc d2 = single({0, 5, 0}, {}, 1.0, 0.0);
    d2.forces.push_back(t);
    World<double> w2 = World<double>::create(d2).value();
    CHECK(near(acceleration(w2, 0), Vec3d{0, 1.2 * t.lift, 0}, 1e-15));
}

TEST_CASE("a funnel widens its core with height, and its air keeps R / core(h) as it rises",
          "[forces]") {
    const FpTrapGuard traps;
    TornadoDesc t;
    t.vortex = {{0, 0, 0}, {0, 1, 0}, 1.0, 1.0, 0.5, 1.2};
    t.lift = 3.0;
    t.lift_radius = 2.0;
    t.inflow = 0.5;
    t.spread = 0.25;
    // The law, at a height of 4 m: core c = 0.5 + 0.25 * 4 = 1.5, three times the base's.
    const Vec3d x{1.5, 4.0, -2.0}, v{0.3, 0.0, 0.1};
    WorldDesc d = single(x, v, 1.0, 0.0);
    d.forces.push_back(t);
    World<double> world = World<double>::create(d).value();
    const Vec3d r{1.5, 0.0, -2.0};
    const double radius = length(r), core = 1.5, widen = 3.0;
    const double w = 1.0 / std::sqrt(radius * radius + core * core);
    const double up =
        t.lift / (1.0 + (radius / (widen * t.lift_radius)) * (radius / (widen * t.lift_radius)));
    const Vec3d u = w * cross(Vec3d{0, 1, 0}, r) + up * Vec3d{0, 1, 0} +
                    (up * t.spread / core) * r - (t.inflow / (widen * radius)) * r;
    CHECK(near(acceleration(world, 0), 1.2 * (u - v), 1e-14));
    // A tracer that follows the air closely (coupling 200/s; no swirl and no inflow: the
    // updraft and its outflow alone) rises from R = 0.5 at the base to 8 m up with its
    // R / core(h) kept, to 2%: the column opens as a funnel. Without the outflow R would stay
    // 0.5.
    t.inflow = 0.0;
    t.vortex.magnitude = 0.0;
    t.vortex.coupling = 200.0;
    WorldDesc tracer = single({0.5, 0.0, 0.0}, {}, 1.0, 0.0);
    tracer.settings.dt = 1e-3;
    tracer.forces.push_back(t);
    World<double> air = World<double>::create(tracer).value();
    for (int k = 0; k < 20000 && air.particles().y[0] < 8.0; ++k)
        run_ok(air, 1);
    REQUIRE(air.particles().y[0] >= 8.0);
    const Vec3d p = position_of(air, 0);
    const double kept = std::hypot(p.x, p.z) / (0.5 + 0.25 * p.y);
    INFO("R = " << std::hypot(p.x, p.z) << " m at h = " << p.y << " m");
    CHECK(std::abs(kept - 1.0) < 0.02);
}

TEST_CASE("a field about any axis is the upright field turned, vortex and funnel alike",
          "[forces]") {
    const FpTrapGuard traps;
    // R maps +y to +z, exactly: (x, y, z) -> (x, -z, y). A field about +z takes the general
    // frame, one about +y the upright one (force_set.h); the two worlds are one turned.
    const auto turn = [](const Vec3d& a) { return Vec3d{a.x, -a.z, a.y}; };
    for (const double spread : {0.0, 0.25}) {
        TornadoDesc t;
        t.vortex = {{0.5, 0.2, -0.3}, {0, 1, 0}, 1.7, 1.3, 0.4, 1.2};
        t.lift = 3.0;
        t.lift_radius = 2.0;
        t.inflow = 0.5;
        t.spread = spread;
        TornadoDesc turned = t;
        turned.vortex.center = turn(t.vortex.center);
        turned.vortex.axis = turn(t.vortex.axis);
        for (const Vec3d x :
             {Vec3d{1.5, 4.0, -2.0}, Vec3d{-0.7, -1.0, 0.1}, Vec3d{0.5, 3.0, -0.3}}) {
            const Vec3d v{0.3, -0.2, 0.1};
            WorldDesc upright = single(x, v, 1.0, 0.0),
                      general = single(turn(x), turn(v), 1.0, 0.0);
            upright.forces.push_back(t);
            general.forces.push_back(turned);
            World<double> a = World<double>::create(upright).value();
            World<double> b = World<double>::create(general).value();
            INFO("spread " << spread << ", x = (" << x.x << ", " << x.y << ", " << x.z << ")");
            CHECK(near(acceleration(b, 0), turn(acceleration(a, 0)), 1e-14));
        }
    }
}

TEMPLATE_TEST_CASE("an upright field's frame gives the general frame's air, but for signs of zeros",
                   "[forces]", float, double) {
    using T = TestType;
    const FpTrapGuard traps;
    std::mt19937_64 rng(13);
    std::uniform_real_distribution<double> coord(-6.0, 6.0), unit(0.0, 1.0);
    for (int k = 0; k < 2000; ++k) {
        detail::Field<T> f;
        f.center = {T(coord(rng)), T(coord(rng)), T(coord(rng))};
        f.axis = {0, 1, 0};
        f.magnitude = T(10 * unit(rng));
        f.half_tightness = T(unit(rng));
        f.core = T(0.05 + unit(rng));
        f.core2 = f.core * f.core;
        f.lift = T(5 * unit(rng));
        f.inv_lift_radius2 = T(1 / (0.1 + unit(rng)));
        f.inflow = T(3 * unit(rng));
        f.spread = k % 2 == 0 ? T(0) : T(unit(rng));
        const Vec3<T> x{T(coord(rng)), T(coord(rng)), T(coord(rng))};
        // x = centre: r = 0, h = 0; on the axis: r = 0.
        const Vec3<T> at = k % 50 == 0   ? f.center
                           : k % 50 == 1 ? Vec3<T>{f.center.x, x.y, f.center.z}
                                         : x;
        const auto compare = [&]<bool Funnel>() {
            const Vec3<T> up = detail::field_velocity_as<Funnel, true>(f, at);
            const Vec3<T> any = detail::field_velocity_as<Funnel, false>(f, at);
            // == : the same values, a zero of either sign equal to the other.
            CHECK((up.x == any.x && up.y == any.y && up.z == any.z));
        };
        if (f.spread != T(0))
            compare.template operator()<true>();
        else
            compare.template operator()<false>();
    }
}

TEST_CASE("the damped spring follows the course notes' force law", "[forces]") {
    const FpTrapGuard traps;
    WorldDesc d;
    d.settings.dt = 0.01;
    const Vec3d xa{0.2, 0.1, -0.3}, xb{1.1, 0.9, 0.4}, va{0.5, -0.2, 0.1}, vb{-0.1, 0.3, 0.2};
    d.particles.push_back({xa, va, 0.5, 0.0, false});
    d.particles.push_back({xb, vb, 2.0, 0.0, false});
    d.springs.push_back({0, 1, 35.0, 1.5, 0.8});
    World<double> world = World<double>::create(d).value();
    // f_a = -[k_s (|dx| - r) + k_d (dv . dx) / |dx|] dx / |dx|, f_b = -f_a.
    const Vec3d dx = xa - xb, dv = va - vb;
    const double len = length(dx);
    const Vec3d fa = -(35.0 * (len - 0.8) + 1.5 * dot(dv, dx) / len) * (1.0 / len) * dx;
    std::vector<double> dydt(world.dimension());
    world.derivative(dydt);
    CHECK(near({dydt[6], dydt[8], dydt[10]}, (1.0 / 0.5) * fa, 1e-14));
    CHECK(near({dydt[7], dydt[9], dydt[11]}, (-1.0 / 2.0) * fa, 1e-14));
}

TEMPLATE_TEST_CASE("a set of undamped springs skips the damping term with the same bits",
                   "[forces]", float, double) {
    using T = TestType;
    const FpTrapGuard traps;
    // Ten particles, springs between them: the force of each, without the damping term and
    // without reading the velocities, against the full law with k_d = 0. Two more particles
    // carry a damped spring, in a second set, so that its sum takes the damped term.
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> coord(-2.0, 2.0), positive(0.1, 50.0);
    std::vector<T> p[3], v[3];
    for (int c = 0; c < 3; ++c) {
        for (int k = 0; k < 12; ++k) {
            p[c].push_back(T(coord(rng)));
            v[c].push_back(T(coord(rng)));
        }
    }
    detail::SpringSet<T> set, with_damped;
    for (std::uint32_t i = 0; i < 10; ++i) {
        for (std::uint32_t j = i + 1; j < 10; j += 3) {
            const T k = T(positive(rng)), rest = T(positive(rng) / 25.0);
            set.add(i, j, k, T(0), rest);
            with_damped.add(i, j, k, T(0), rest);
        }
    }
    with_damped.add(10, 11, T(1), T(0.5), T(1));
    REQUIRE(!set.damped());
    REQUIRE(with_damped.damped());
    for (std::size_t s = 0; s < set.size(); ++s) {
        Vec3<T> full, undamped;
        REQUIRE(set.template force<true>(s, p[0].data(), p[1].data(), p[2].data(), v[0].data(),
                                         v[1].data(), v[2].data(), full));
        REQUIRE(set.template force<false>(s, p[0].data(), p[1].data(), p[2].data(), nullptr,
                                          nullptr, nullptr, undamped));
        CHECK(std::memcmp(&full, &undamped, sizeof full) == 0);
    }
    // The sum over the set takes the undamped term where no spring is damped: the same sums
    // (==) on the ten particles as with the damped term, and the velocities are not read.
    std::vector<T> f0(12), f1(12), f2(12), g0(12), g1(12), g2(12);
    with_damped.accumulate(p[0].data(), p[1].data(), p[2].data(), v[0].data(), v[1].data(),
                           v[2].data(), f0.data(), f1.data(), f2.data());
    set.accumulate(p[0].data(), p[1].data(), p[2].data(), nullptr, nullptr, nullptr, g0.data(),
                   g1.data(), g2.data());
    for (auto* f : {&f0, &f1, &f2, &g0, &g1, &g2})
        f->resize(10);
    CHECK((f0 == g0 && f1 == g1 && f2 == g2));
}

TEMPLATE_TEST_CASE("the springs of a run sum to the bits of the scatter, spring by spring",
                   "[forces][springs]", float, double) {
    using T = TestType;
    const FpTrapGuard traps;
    // Runs of pairs (2k, 2k + 1) and of springs (k, k + 60), some ends swapped, some of zero
    // length, of lengths about the vector widths, between springs no run takes: a chain, a
    // run too short, springs at random. The sums with the runs found against those without
    // (every spring through the scatter's loop), damped and undamped, whole and split.
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> coord(-2.0, 2.0), positive(0.1, 50.0);
    constexpr std::uint32_t kSlots = 400;
    std::vector<T> p[3], v[3];
    for (int c = 0; c < 3; ++c) {
        for (std::uint32_t k = 0; k < kSlots; ++k) {
            p[c].push_back(T(coord(rng)));
            v[c].push_back(T(coord(rng)));
        }
    }
    // Springs of zero length: in a run of pairs, and in a run at stride 1.
    for (const auto& [a, b] : {std::pair{20u, 21u}, std::pair{130u, 131u}, std::pair{200u, 260u}}) {
        for (int c = 0; c < 3; ++c)
            p[c][b] = p[c][a];
    }
    struct S {
        std::uint32_t a, b;
    };
    std::vector<S> ends;
    std::vector<std::size_t> expected;  // the runs' lengths
    const auto pairs = [&](std::uint32_t first, std::uint32_t count) {
        for (std::uint32_t k = 0; k < count; ++k) {
            const std::uint32_t a = first + 2 * k;
            ends.push_back(k % 3 == 1 ? S{a + 1, a} : S{a, a + 1});
        }
        expected.push_back(count);
    };
    const auto shifted = [&](std::uint32_t first, std::uint32_t count) {
        for (std::uint32_t k = 0; k < count; ++k)
            ends.push_back(k % 4 == 3 ? S{first + k + 60, first + k}
                                      : S{first + k, first + k + 60});
        expected.push_back(count);
    };
    const auto apart = [&] { ends.push_back({3, 90}); };  // continues no run
    pairs(0, 17);
    apart();
    pairs(40, 8);
    apart();
    pairs(60, 3);  // too short
    expected.pop_back();
    for (std::uint32_t k = 300; k < 310; ++k)  // a chain
        ends.push_back({k, k + 1});
    pairs(100, 37);
    apart();
    shifted(200, 60);
    apart();
    shifted(320, 16);
    for (int k = 0; k < 12; ++k)
        ends.push_back({std::uint32_t(rng() % kSlots), std::uint32_t(rng() % (kSlots - 1))});
    pairs(180, 4);
    for (const bool damped : {false, true}) {
        INFO((damped ? "damped" : "undamped"));
        detail::SpringSet<T> runs, each;
        for (const S& e : ends) {
            const std::uint32_t b = e.b == e.a ? e.b + 1 : e.b;
            const T k = T(positive(rng)), rest = T(positive(rng) / 25.0);
            const T kd = damped ? T(positive(rng) / 10.0) : T(0);
            runs.add(e.a, b, k, kd, rest);
            each.add(e.a, b, k, kd, rest);
        }
        runs.index_runs();
        std::vector<std::size_t> found;
        for (const auto& r : runs.runs())
            found.push_back(r.last - r.first);
        CHECK(found == expected);
        // Undamped, the velocities are not read: null.
        const T* vel[3] = {damped ? v[0].data() : nullptr, damped ? v[1].data() : nullptr,
                           damped ? v[2].data() : nullptr};
        const auto sum = [&](const detail::SpringSet<T>& set, bool split) {
            std::vector<T> f[3];
            for (auto& c : f)
                c.assign(kSlots, T(0));
            if (split) {
                detail::SpringSet<T> parted = set;
                parted.index_split(3);
                parted.sum_split(p[0].data(), p[1].data(), p[2].data(), vel[0], vel[1], vel[2],
                                 f[0].data(), f[1].data(), f[2].data(), kSlots,
                                 [](unsigned parts, auto&& fn) {
                                     for (unsigned k = 0; k < parts; ++k)
                                         fn(k);
                                 });
            } else {
                set.accumulate(p[0].data(), p[1].data(), p[2].data(), vel[0], vel[1], vel[2],
                               f[0].data(), f[1].data(), f[2].data());
            }
            std::vector<T> all;
            for (auto& c : f)
                all.insert(all.end(), c.begin(), c.end());
            return all;
        };
        const std::vector<T> reference = sum(each, false);
        for (const bool split : {false, true}) {
            INFO((split ? "split in 3" : "whole"));
            const std::vector<T> got = sum(runs, split);
            CHECK(std::memcmp(got.data(), reference.data(), got.size() * sizeof(T)) == 0);
        }
        // The sums are not all zero: a comparison of zeros could not fail.
        CHECK(std::any_of(reference.begin(), reference.end(), [](T x) { return x != T(0); }));
    }
}

namespace {

/// Solves a x = b by Gaussian elimination with partial pivoting.
std::vector<double> dense_solve(std::vector<std::vector<double>> a, std::vector<double> b) {
    const std::size_t n = b.size();
    for (std::size_t c = 0; c < n; ++c) {
        std::size_t p = c;
        for (std::size_t r = c + 1; r < n; ++r)
            if (std::abs(a[r][c]) > std::abs(a[p][c]))
                p = r;
        std::swap(a[c], a[p]);
        std::swap(b[c], b[p]);
        for (std::size_t r = c + 1; r < n; ++r) {
            const double f = a[r][c] / a[c][c];
            for (std::size_t k = c; k < n; ++k)
                a[r][k] -= f * a[c][k];
            b[r] -= f * b[c];
        }
    }
    std::vector<double> x(n);
    for (std::size_t r = n; r-- > 0;) {
        double s = b[r];
        for (std::size_t k = r + 1; k < n; ++k)
            s -= a[r][k] * x[k];
        x[r] = s / a[r][r];
    }
    return x;
}

}  // namespace

TEST_CASE(
    "one implicit euler step solves (M - h D - h^2 K) dv = h (f0 + h K v0) with pinned "
    "particles held",
    "[forces][implicit]") {
    const FpTrapGuard traps;
    // A small 3D network: particle 0 pinned, springs stretched and compressed, damped, with
    // gravity and drag.
    WorldDesc d;
    d.settings.dt = 0.05;
    d.settings.integrator = Integrator::ImplicitEuler;
    d.particles.push_back({{0, 2, 0}, {}, 1.0, 0.0, true});
    d.particles.push_back({{0.9, 1.6, 0.2}, {0.3, -0.1, 0.0}, 0.6, 0.0, false});
    d.particles.push_back({{0.1, 0.8, -0.4}, {-0.2, 0.0, 0.4}, 1.4, 0.0, false});
    d.particles.push_back({{1.0, 0.7, 0.6}, {0.0, 0.2, -0.1}, 0.9, 0.0, false});
    struct S {
        std::uint32_t a, b;
        double k, kd, r;
    };
    const std::vector<S> springs = {{0, 1, 400, 2.0, 0.8},
                                    {0, 2, 300, 0.0, 1.5},
                                    {1, 2, 500, 1.0, 1.2},
                                    {1, 3, 250, 0.5, 0.6},
                                    {2, 3, 350, 0.0, 1.3}};
    for (const S& s : springs)
        d.springs.push_back({s.a, s.b, s.k, s.kd, s.r});
    const double c = 0.2;
    d.forces.push_back(GravityDesc{{0, -kG, 0}});
    d.forces.push_back(DragDesc{c});
    d.settings.cg_tolerance = 1e-14;
    World<double> world = World<double>::create(d).value();

    // Assemble the 9x9 system of the free particles 1..3 (pinned rows and columns dropped):
    // K = df/dx and D = df/dv as dense matrices, then A = M - h D - h^2 K, b = h (f0 + h K v0).
    const double h = d.settings.dt;
    const std::size_t dim = 9;
    using Matrix = std::vector<std::vector<double>>;
    Matrix kmat(dim, std::vector<double>(dim, 0.0)), dmat = kmat, a = kmat;
    std::vector<double> f0(dim, 0.0), v0(dim, 0.0), mass(dim, 0.0);
    auto free_index = [](std::uint32_t p) { return int(p) - 1; };  // -1: pinned
    for (std::uint32_t p = 1; p <= 3; ++p) {
        const ParticleDesc& pd = d.particles[p];
        const int i = free_index(p);
        const double vv[3] = {pd.velocity.x, pd.velocity.y, pd.velocity.z};
        for (int r = 0; r < 3; ++r) {
            mass[3 * i + r] = pd.mass;
            v0[3 * i + r] = vv[r];
            dmat[3 * i + r][3 * i + r] -= c;
            f0[3 * i + r] += -c * vv[r] + (r == 1 ? -kG * pd.mass : 0.0);
        }
    }
    for (const S& s : springs) {
        const ParticleDesc &pa = d.particles[s.a], &pb = d.particles[s.b];
        const Vec3d dx = pa.position - pb.position, dv = pa.velocity - pb.velocity;
        const double len = length(dx);
        const Vec3d u = (1.0 / len) * dx;
        const Vec3d fa = -(s.k * (len - s.r) + s.kd * dot(dv, u)) * u;
        // K_s = -(alpha (I - u u^T) + k u u^T), alpha = k max(0, 1 - r / L); D_s = -k_d u u^T.
        const double alpha = s.k * std::max(0.0, 1.0 - s.r / len);
        const double uv[3] = {u.x, u.y, u.z};
        const double fav[3] = {fa.x, fa.y, fa.z};
        const int ia = free_index(s.a), ib = free_index(s.b);
        for (int r = 0; r < 3; ++r) {
            if (ia >= 0)
                f0[3 * ia + r] += fav[r];
            if (ib >= 0)
                f0[3 * ib + r] -= fav[r];
        }
        for (int r = 0; r < 3; ++r) {
            for (int q = 0; q < 3; ++q) {
                const double uu = uv[r] * uv[q];
                const double ks = -(alpha * ((r == q ? 1.0 : 0.0) - uu) + s.k * uu);
                const double ds = -s.kd * uu;
                for (const auto& [i, j] : {std::pair{ia, ib}, std::pair{ib, ia}}) {
                    if (i < 0)
                        continue;
                    kmat[3 * i + r][3 * i + q] += ks;
                    dmat[3 * i + r][3 * i + q] += ds;
                    if (j >= 0) {
                        kmat[3 * i + r][3 * j + q] -= ks;
                        dmat[3 * i + r][3 * j + q] -= ds;
                    }
                }
            }
        }
    }
    std::vector<double> b(dim);
    for (std::size_t r = 0; r < dim; ++r) {
        double kv = 0.0;
        for (std::size_t q = 0; q < dim; ++q) {
            a[r][q] = (r == q ? mass[r] : 0.0) - h * dmat[r][q] - h * h * kmat[r][q];
            kv += kmat[r][q] * v0[q];
        }
        b[r] = h * (f0[r] + h * kv);
    }
    const std::vector<double> dv = dense_solve(a, b);

    REQUIRE(world.step() == StepStatus::Ok);
    CHECK(position_of(world, 0) == Vec3d{0, 2, 0});
    CHECK(velocity_of(world, 0) == Vec3d{});
    double worst = 0.0;
    for (std::uint32_t p = 1; p <= 3; ++p) {
        const int i = free_index(p);
        const Vec3d v1 = d.particles[p].velocity + Vec3d{dv[3 * i], dv[3 * i + 1], dv[3 * i + 2]};
        const Vec3d x1 = d.particles[p].position + h * v1;
        worst = std::max(
            {worst, distance(velocity_of(world, p), v1), distance(position_of(world, p), x1)});
    }
    INFO("largest difference from the dense solve: " << worst);
    CHECK(worst <= 1e-12);
}

TEST_CASE("implicit euler hangs a stiff chain from a pinned particle at its static equilibrium",
          "[forces][implicit]") {
    const FpTrapGuard traps;
    // Vertical chain: spring i carries the weight of everything below it.
    const std::vector<double> masses = {0.0, 0.5, 1.0, 0.25, 2.0};
    const double k = 1e5, rest = 0.1;
    WorldDesc d;
    d.settings.dt = 1.0 / 60.0;  // w h ~ 10 for the lightest particle: far past Verlet's limit
    d.forces.push_back(GravityDesc{{0, -kG, 0}});
    for (std::size_t i = 0; i < masses.size(); ++i)
        d.particles.push_back(
            {{0, -rest * double(i), 0}, {}, i == 0 ? 1.0 : masses[i], 0.0, i == 0});
    for (std::uint32_t i = 0; i + 1 < masses.size(); ++i)
        d.springs.push_back({i, i + 1, k, 5.0, rest});
    World<double> world = World<double>::create(d).value();
    REQUIRE(world.plan().integrator == Integrator::ImplicitEuler);
    run_ok(world, 3000);
    double y = 0.0;
    for (std::size_t i = 1; i < masses.size(); ++i) {
        double below = 0.0;
        for (std::size_t j = i; j < masses.size(); ++j)
            below += masses[j];
        y -= rest + below * kG / k;
        INFO("particle " << i);
        CHECK(position_of(world, i).y == Approx(y).epsilon(1e-12));
        CHECK(std::abs(position_of(world, i).x) <= 1e-15);
    }
    CHECK(position_of(world, 0) == Vec3d{});
}

}  // namespace gust::test
