// The turbulence force (curl noise), through World: its law f = m coupling (u - v), its air
// divergence-free (measured by central differences that shrink as h^2), its RMS speed the
// amplitude, seeded and reproducible, tracers kept evenly spread, a tracer's path converging at
// the integrator's order in a frozen field and at second order in a changing one; the noise
// equal bit for bit to the scalar reference it was vectorised from.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <random>
#include <vector>

#include "engine/physics/curl_noise.h"
#include "tests/physics/curl_noise_reference.h"
#include "tests/physics/physics_test_support.h"

namespace gust::test {
namespace {

constexpr double kCoupling = 2.0;

/// The air velocity at each point, read through derivative() of particles at rest:
/// f / m = coupling u(x).
std::vector<Vec3d> air_at(const std::vector<Vec3d>& points, const TurbulenceDesc& turbulence,
                          std::uint64_t seed = 1, double time = 0.0) {
    WorldDesc d;
    d.settings.seed = seed;
    for (const Vec3d& x : points)
        d.particles.push_back(particle_at(x));
    d.forces.push_back(turbulence);
    World<double> world = World<double>::create(d).value();
    world.set_stage_time(time);
    std::vector<double> dydt(world.dimension());
    world.derivative(dydt);
    const std::size_t n = points.size();
    std::vector<Vec3d> u(n);
    for (std::size_t i = 0; i < n; ++i)
        u[i] = Vec3d{dydt[3 * n + i], dydt[4 * n + i], dydt[5 * n + i]} * (1.0 / kCoupling);
    return u;
}

TurbulenceDesc turbulence(std::uint32_t octaves = 1, double frequency = 0.0) {
    return TurbulenceDesc{1.5, 0.8, kCoupling, frequency, octaves};
}

/// Points spread over a few eddies, deterministic.
std::vector<Vec3d> sample_points(std::size_t n) {
    std::vector<Vec3d> points;
    for (std::size_t i = 0; i < n; ++i) {
        const double k = double(i);
        points.push_back({std::fmod(k * 0.7548776662, 1.0) * 6.0 - 3.0,
                          std::fmod(k * 0.5698402910, 1.0) * 6.0 - 3.0,
                          std::fmod(k * 0.4301597090, 1.0) * 6.0 - 3.0});
    }
    return points;
}

/// max |div u| / RMS |u| at the points, by central differences of step h.
double worst_divergence(const std::vector<Vec3d>& points, const TurbulenceDesc& t, double h) {
    std::vector<Vec3d> probes;
    for (const Vec3d& x : points) {
        for (const Vec3d e : {Vec3d{1, 0, 0}, Vec3d{0, 1, 0}, Vec3d{0, 0, 1}}) {
            probes.push_back(x + h * e);
            probes.push_back(x - h * e);
        }
    }
    const std::vector<Vec3d> u = air_at(probes, t);
    double worst = 0.0, sum2 = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
        const Vec3d* p = &u[6 * i];
        const double div = ((p[0].x - p[1].x) + (p[2].y - p[3].y) + (p[4].z - p[5].z)) / (2 * h);
        worst = std::max(worst, std::abs(div));
        sum2 += dot(p[0], p[0]);
    }
    return worst / std::sqrt(sum2 / double(points.size()));
}

/// A point of the bit-for-bit comparison and the turbulence it is evaluated in.
struct NoiseSample {
    Vec3d x;
    detail::Turbulence<double> t;
};

/// Points that exercise every path of the noise, deterministic: spread over a few eddies, far
/// out (1e6 m, where a float's lattice coordinate is a whole number), on the lattice planes and
/// half-way between them (floor's edge cases, -0 included), and beyond the cell clamp (2^30);
/// 0 to 8 octaves, with and without drift, negative drift included.
std::vector<NoiseSample> noise_samples(std::size_t n) {
    std::mt19937_64 random(12);
    const auto uniform = [&](double lo, double hi) {
        return lo + (hi - lo) * (double(random() >> 11) * 0x1p-53);
    };
    const auto whole = [&](int lo, int hi) { return double(lo + int(random() % (hi - lo + 1))); };
    constexpr double kDrift[] = {0.0, 0.37, -2.75, 3.0, 1234.5};
    std::vector<NoiseSample> samples;
    for (std::size_t i = 0; i < n; ++i) {
        detail::Turbulence<double> t;
        t.speed = uniform(0.1, 3.0);
        t.inv_scale = uniform(0.2, 4.0);
        t.drift = kDrift[random() % 5];
        t.seed = std::uint32_t(random());
        t.octaves = std::uint32_t(i % 9);  // 0 is evaluated as 1
        Vec3d x;
        switch (i % 5) {
            case 0:
                x = {uniform(-8, 8), uniform(-8, 8), uniform(-8, 8)};
                break;
            case 1:
                x = {uniform(-1e6, 1e6), uniform(-1e6, 1e6), uniform(-1e6, 1e6)};
                break;
            case 2:  // on the lattice planes at every octave
                t.inv_scale = 1.0;
                x = {whole(-64, 64), whole(-64, 64), whole(-64, 64)};
                break;
            case 3: {  // each coordinate whole, half-way, signed zero or not
                t.inv_scale = 1.0;
                double c[3];
                for (double& v : c) {
                    const std::uint64_t kind = random() % 4;
                    v = kind == 0   ? whole(-9, 9)
                        : kind == 1 ? whole(-9, 9) + 0.5
                        : kind == 2 ? (random() % 2 ? -0.0 : 0.0)
                                    : uniform(-9, 9);
                }
                x = {c[0], c[1], c[2]};
                break;
            }
            default:  // beyond the clamp, and tiny
                x = {uniform(-1e10, 1e10), uniform(-1e-30, 1e-30), uniform(-3e9, 3e9)};
                break;
        }
        samples.push_back({x, t});
    }
    return samples;
}

template <typename T>
detail::Turbulence<T> in_precision(const detail::Turbulence<double>& t) {
    return {T(t.speed), T(t.inv_scale), T(t.coupling), T(t.frequency),
            T(t.drift), t.seed,         t.octaves};
}

/// How many samples' air differs in any bit from the scalar reference's, the first printed.
template <typename T, typename Noise>
std::size_t noise_mismatches(const std::vector<NoiseSample>& samples, const Noise& noise) {
    std::size_t mismatches = 0;
    for (const NoiseSample& s : samples) {
        const detail::Turbulence<T> t = in_precision<T>(s.t);
        const Vec3<T> x(s.x);
        const Vec3<T> expected = reference::turbulence_velocity(t, x);
        const Vec3<T> got = noise(t, x);
        if (std::memcmp(&expected, &got, sizeof(Vec3<T>)) == 0)
            continue;
        if (mismatches++ == 0) {
            UNSCOPED_INFO(std::hexfloat << "first mismatch at x = (" << x.x << ", " << x.y << ", "
                                        << x.z << "), inv_scale " << t.inv_scale << ", drift "
                                        << t.drift << ", " << t.octaves << " octaves: expected ("
                                        << expected.x << ", " << expected.y << ", " << expected.z
                                        << "), got (" << got.x << ", " << got.y << ", " << got.z
                                        << ")");
        }
    }
    return mismatches;
}

}  // namespace

TEST_CASE("turbulence relaxes particles towards its air: f = m coupling (u - v)",
          "[forces][turbulence]") {
    const FpTrapGuard traps;
    const Vec3d x{0.3, -1.2, 2.0}, v{1.5, -0.5, 0.25};
    const Vec3d u = air_at({x}, turbulence(3))[0];
    CHECK(length(u) > 0.05);
    WorldDesc d;
    d.particles.push_back(particle_at(x, v, 0.7));
    d.forces.push_back(turbulence(3));
    World<double> world = World<double>::create(d).value();
    std::vector<double> dydt(world.dimension());
    world.derivative(dydt);
    const Vec3d a{dydt[3], dydt[4], dydt[5]};
    const Vec3d expected = kCoupling * (u - v);
    CHECK(distance(a, expected) <= 1e-14 * length(expected));
}

TEST_CASE("turbulence's air is divergence-free: the measured divergence shrinks as h^2",
          "[forces][turbulence]") {
    const std::vector<Vec3d> points = sample_points(2000);
    for (const std::uint32_t octaves : {1u, 4u}) {
        INFO("octaves " << octaves);
        const double coarse = worst_divergence(points, turbulence(octaves), 1e-3);
        const double fine = worst_divergence(points, turbulence(octaves), 5e-4);
        INFO("max |div u| / rms |u|: " << coarse << " at h = 1e-3, " << fine << " at h = 5e-4");
        // The differences' truncation error, h^2 u''' / 6, and nothing else: a quarter for half
        // the step. A compressible field would keep a divergence of order |u| / scale.
        CHECK(coarse < (octaves == 1 ? 1e-3 : 1e-2));  // the finest octave's h is 8 times larger
        CHECK(fine / coarse == Approx(0.25).margin(0.03));
    }
}

TEST_CASE("turbulence's RMS speed over space is its amplitude whatever its octaves",
          "[forces][turbulence]") {
    const std::vector<Vec3d> points = sample_points(20000);
    for (const std::uint32_t octaves : {1u, 3u, 8u}) {
        const std::vector<Vec3d> u = air_at(points, turbulence(octaves));
        double sum2 = 0.0;
        for (const Vec3d& w : u)
            sum2 += dot(w, w);
        INFO("octaves " << octaves);
        CHECK(std::sqrt(sum2 / double(u.size())) == Approx(1.5).epsilon(0.05));
    }
}

TEST_CASE("turbulence is seeded: the same seed gives the same bits and another seed other air",
          "[forces][turbulence]") {
    const std::vector<Vec3d> points = sample_points(200);
    const std::vector<Vec3d> a = air_at(points, turbulence(2), 7);
    CHECK(air_at(points, turbulence(2), 7) == a);
    const std::vector<Vec3d> b = air_at(points, turbulence(2), 8);
    double moved = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i)
        moved += distance(a[i], b[i]);
    CHECK(moved / double(points.size()) > 0.5);  // of an RMS speed of 1.5: unrelated air

    // Two turbulences in one scene are keyed on their ids: they do not add up to one of twice
    // the amplitude.
    WorldDesc d;
    d.particles.push_back(particle_at({0.4, 0.1, -0.3}));
    d.forces = {turbulence(), turbulence()};
    World<double> world = World<double>::create(d).value();
    std::vector<double> dydt(world.dimension());
    world.derivative(dydt);
    const Vec3d both{dydt[3], dydt[4], dydt[5]};
    const Vec3d one = kCoupling * air_at({{0.4, 0.1, -0.3}}, turbulence())[0];
    CHECK(distance(both, 2.0 * one) > 1e-3);
}

TEST_CASE("turbulence with a frequency changes in time and with none it is frozen",
          "[forces][turbulence]") {
    const std::vector<Vec3d> points = sample_points(200);
    CHECK(air_at(points, turbulence(1, 0.0), 1, 0.0) == air_at(points, turbulence(1, 0.0), 1, 5.0));
    const std::vector<Vec3d> now = air_at(points, turbulence(1, 0.5), 1, 0.0);
    const std::vector<Vec3d> soon = air_at(points, turbulence(1, 0.5), 1, 0.02);
    const std::vector<Vec3d> later = air_at(points, turbulence(1, 0.5), 1, 4.0);
    double small = 0.0, large = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
        small += distance(now[i], soon[i]);
        large += distance(now[i], later[i]);
    }
    CHECK(small > 0.0);
    CHECK(small < 0.1 * large);  // smooth in time
}

TEST_CASE("tracers carried by turbulence stay evenly spread", "[forces][turbulence]") {
    // Tracers that follow the air closely (coupling 40/s against eddies turning in about a
    // second) on a lattice in an 8 m cube; after 2 s, about 1.5 m of travel, the cells of its
    // inner 4 m cube hold as many as they did. A divergence would gather them where it is
    // negative (a sign broken in the curl does it: the spread grows several times).
    WorldDesc d;
    d.settings.dt = 1.0 / 60.0;
    d.settings.integrator = Integrator::Rk4;
    const int side = 32;
    for (int i = 0; i < side; ++i)
        for (int j = 0; j < side; ++j)
            for (int k = 0; k < side; ++k)
                d.particles.push_back(particle_at(Vec3d{i + 0.5, j + 0.5, k + 0.5} * 0.25));
    d.forces.push_back(TurbulenceDesc{0.75, 1.0, 40.0, 0.0, 2});
    World<double> world = World<double>::create(d).value();
    run_ok(world, 120);
    std::vector<int> counts(64, 0);
    std::size_t travelled = 0;
    for (std::size_t i = 0; i < world.size(); ++i) {
        const Vec3d x = position_of(world, i);
        travelled += distance(x, Vec3d(d.particles[i].position)) > 0.5;
        if (x.x < 2.0 || x.x >= 6.0 || x.y < 2.0 || x.y >= 6.0 || x.z < 2.0 || x.z >= 6.0)
            continue;
        ++counts[int(x.x - 2.0) + 4 * int(x.y - 2.0) + 16 * int(x.z - 2.0)];
    }
    CHECK(travelled > world.size() / 2);  // they were stirred
    double sum = 0.0, sum2 = 0.0;
    for (const int c : counts)
        sum += c, sum2 += double(c) * c;
    const double mean = sum / 64.0;
    const double spread = std::sqrt(sum2 / 64.0 - mean * mean) / mean;
    INFO("cells of the inner cube: mean " << mean << " tracers, relative spread " << spread);
    CHECK(mean == Approx(64.0).epsilon(0.05));
    CHECK(spread < 0.15);
}

TEST_CASE("a tracer's path in turbulence converges at the integrator's order",
          "[forces][turbulence]") {
    // One particle, 1 s, at dt, dt/2 and dt/4 against dt/64: the error ratio of halving dt is
    // 2^order. Frozen air: each scheme's own order. Air that changes in time is sampled once a
    // step, when the scheme evaluates its forces: Verlet (at the step's end, cached for the next
    // step's start) keeps its order, RK4 drops to second.
    struct Case {
        Integrator integrator;
        double frequency;
        double order;
    };
    for (const Case c : {Case{Integrator::Rk4, 0.0, 4.0}, Case{Integrator::Verlet, 0.0, 2.0},
                         Case{Integrator::Rk4, 0.7, 2.0}, Case{Integrator::Verlet, 0.7, 2.0},
                         Case{Integrator::Midpoint, 0.7, 2.0}, Case{Integrator::Boris, 0.7, 2.0},
                         Case{Integrator::SymplecticEuler, 0.7, 1.0}}) {
        INFO(name_of(c.integrator) << " at frequency " << c.frequency);
        auto end_of = [&](double dt) {
            WorldDesc d;
            d.settings.dt = dt;
            d.settings.integrator = c.integrator;
            d.particles.push_back(particle_at({0.2, 0.3, -0.1}, {0.5, 0.0, 0.0}));
            d.forces.push_back(TurbulenceDesc{1.0, 1.0, 3.0, c.frequency, 2});
            World<double> world = World<double>::create(d).value();
            run_ok(world, std::uint64_t(std::llround(1.0 / dt)));
            return position_of(world, 0);
        };
        const Vec3d reference = end_of(1.0 / 1280.0);
        const double e1 = distance(end_of(1.0 / 20.0), reference);
        const double e2 = distance(end_of(1.0 / 40.0), reference);
        const double e3 = distance(end_of(1.0 / 80.0), reference);
        INFO("errors " << e1 << ", " << e2 << ", " << e3);
        CHECK(std::log2(e1 / e2) == Approx(c.order).margin(0.35));
        CHECK(std::log2(e2 / e3) == Approx(c.order).margin(0.35));
    }
}

TEST_CASE("the vectorised noise equals the scalar reference bit for bit", "[turbulence]") {
    // In each instruction set it is compiled for that this CPU has, and as the force calls it.
    const std::vector<NoiseSample> samples = noise_samples(200000);
    for (const Isa isa : kIsas) {
        const std::string_view name = isa_name(isa);
        if (!isa_available(isa)) {
            WARN(name << " not compared: not in this build or not on this CPU");
            continue;
        }
        INFO(name);
        const auto noise = [isa](const auto& t, const auto& x) {
            return detail::turbulence_velocity(t, x, isa);
        };
        CHECK(noise_mismatches<float>(samples, noise) == 0);
        CHECK(noise_mismatches<double>(samples, noise) == 0);
    }
    const auto dispatched = [](const auto& t, const auto& x) {
        return detail::turbulence_velocity(t, x);
    };
    CHECK(noise_mismatches<float>(samples, dispatched) == 0);
    CHECK(noise_mismatches<double>(samples, dispatched) == 0);
}

}  // namespace gust::test
