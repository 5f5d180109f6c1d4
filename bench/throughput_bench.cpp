#include "bench/throughput_bench.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "bench/csv_writer.h"
#include "bench/handwritten_kernels.h"
#include "bench/stopwatch.h"
#include "engine/core/fp_env.h"
#include "engine/core/thread_pool.h"
#include "engine/physics/force_kinds.h"
#include "engine/physics/kernel_isa.h"
#include "gust/world.h"

namespace gust::bench {
namespace {

constexpr double kDt = 1.0 / 240.0;  // s
constexpr int kTimedSteps = 4;       // steps a repeat times
const Vec3d kGravity{0.0, -9.81, 0.0};

// Fountain constants (assets/scenes/fountain.toml).
constexpr double kFountainDrag = 0.0004;  // kg/s
constexpr double kFountainMass = 0.001;   // kg
constexpr double kFountainRestitution = 0.25;
constexpr double kFountainFriction = 0.4;
// Tornado constants (assets/scenes/tornado.toml).
constexpr double kTornadoRestitution = 0.1;
constexpr double kTornadoFriction = 0.6;
// Cloth constants.
constexpr double kClothSpacing = 0.01;    // m
constexpr double kClothMass = 0.01;       // kg
constexpr double kClothStiffness = 50.0;  // N/m: w_max dt = sqrt(8 k / m) dt = 0.83
constexpr double kClothDrag = 0.002;      // kg/s

// Collisions constants: balls of 5 cm on a cubic lattice 2% wider than a diameter, each
// within the speculative margin of its six neighbours (a resting stack), jittered, in an
// open-topped box of the lattice's size.
constexpr double kBallRadius = 0.05;  // m
constexpr double kBallSpacing = 2.04 * kBallRadius;
constexpr double kBallMass = 0.01;  // kg
constexpr double kBallRestitution = 0.3;
constexpr double kBallFriction = 0.5;
constexpr std::size_t kMostBalls = 1000000;  // the largest n the collisions scene runs

TornadoDesc tornado_desc() {
    TornadoDesc t;
    t.vortex.center = {0.0, 0.0, 0.0};
    t.vortex.axis = {0.0, 1.0, 0.0};
    t.vortex.magnitude = 9.0;
    t.vortex.tightness = 1.3;
    t.vortex.core_radius = 0.35;
    t.vortex.coupling = 3.0;
    t.lift = 14.0;
    t.lift_radius = 1.2;
    t.inflow = 2.5;
    return t;
}

/// n particles from one burst of a box emitter at t = 0, velocities in every direction.
WorldDesc burst(std::size_t n, Vec3d center, Vec3d half, Range speed, double mass) {
    WorldDesc d;
    d.settings.dt = kDt;
    d.settings.max_particles = std::uint32_t(n);
    EmitterDesc e;
    e.shape = EmitterShape::Box;
    e.position = center;
    e.half_extents = half;
    e.spread = std::numbers::pi;
    e.speed = speed;
    e.mass = {mass, mass};
    e.bursts = {Burst{0.0, std::uint32_t(n)}};
    d.emitters = {e};
    return d;
}

WorldDesc gravity_scene(std::size_t n, bool zero_forces) {
    WorldDesc d = burst(n, {0.0, 50.0, 0.0}, {10.0, 10.0, 10.0}, {0.0, 5.0}, 1.0);
    d.forces = {GravityDesc{kGravity}};
    if (zero_forces) {
        VortexDesc vortex;
        vortex.magnitude = 0.0;
        TornadoDesc tornado;
        tornado.vortex.magnitude = 0.0;
        tornado.lift = 0.0;
        tornado.inflow = 0.0;
        AttractorDesc attractor;
        attractor.strength = 0.0;
        d.forces.push_back(DragDesc{0.0});
        d.forces.push_back(MagneticDesc{{0.0, 0.0, 0.0}});
        d.forces.push_back(vortex);
        d.forces.push_back(tornado);
        d.forces.push_back(attractor);
        d.forces.push_back(TurbulenceDesc{0.0, 1.0, 1.0, 0.0, 1});
    }
    return d;
}

WorldDesc fountain_scene(std::size_t n) {
    WorldDesc d = burst(n, {0.0, 1.5, 0.0}, {2.0, 1.4, 2.0}, {0.0, 6.0}, kFountainMass);
    d.forces = {GravityDesc{kGravity}, DragDesc{kFountainDrag}};
    d.planes = {
        PlaneDesc{{0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, kFountainRestitution, kFountainFriction}};
    return d;
}

WorldDesc tornado_scene(std::size_t n) {
    WorldDesc d = burst(n, {0.0, 3.0, 0.0}, {5.0, 2.9, 5.0}, {0.0, 2.0}, 0.002);
    d.forces = {GravityDesc{kGravity}, tornado_desc()};
    d.planes = {PlaneDesc{{0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, kTornadoRestitution, kTornadoFriction}};
    return d;
}

// Turbulence constants: eddies of 1.5 m in three octaves, changing at 0.5/s.
TurbulenceDesc turbulence_desc() {
    return TurbulenceDesc{2.0, 1.5, 3.0, 0.5, 3};
}

/// The tornado's dust in turbulence instead of the tornado.
WorldDesc turbulence_scene(std::size_t n) {
    WorldDesc d = tornado_scene(n);
    d.forces = {GravityDesc{kGravity}, turbulence_desc()};
    return d;
}

/// The turbulence as World compiles it (force 1 of turbulence_scene), for the hand-written loop.
detail::Turbulence<float> compiled_turbulence(const WorldDesc& d) {
    detail::ForceSet<float> fs;
    detail::ForceKind<TurbulenceDesc>::compile<float>(turbulence_desc(), {d.settings.seed, 1}, fs);
    fs.set_time(0.5 * kDt);
    return fs.turbulence.front();
}

std::size_t cloth_side(std::size_t n) {
    return std::max<std::size_t>(2, std::size_t(std::llround(std::sqrt(double(n)))));
}

WorldDesc cloth_scene(std::size_t n) {
    const std::size_t side = cloth_side(n);
    WorldDesc d;
    d.settings.dt = kDt;
    d.particles.reserve(side * side);
    d.springs.reserve(2 * side * side);
    for (std::size_t j = 0; j < side; ++j) {
        for (std::size_t i = 0; i < side; ++i) {
            ParticleDesc p;
            p.position = {kClothSpacing * double(i), 2.0, kClothSpacing * double(j)};
            p.mass = kClothMass;
            p.pinned = j == 0 && (i == 0 || i == side - 1);
            d.particles.push_back(p);
        }
    }
    for (std::size_t j = 0; j < side; ++j) {
        for (std::size_t i = 0; i < side; ++i) {
            const auto at = std::uint32_t(j * side + i);
            if (i + 1 < side)
                d.springs.push_back({at, at + 1, kClothStiffness, 0.0, kClothSpacing});
            if (j + 1 < side)
                d.springs.push_back(
                    {at, std::uint32_t(at + side), kClothStiffness, 0.0, kClothSpacing});
        }
    }
    d.forces = {GravityDesc{kGravity}, DragDesc{kClothDrag}};
    return d;
}

std::size_t ball_side(std::size_t n) {
    return std::max<std::size_t>(2, std::size_t(std::llround(std::cbrt(double(n)))));
}

/// A number in [-1, 1) from an index (splitmix64's finaliser).
double jitter(std::uint64_t i) {
    i += 0x9e3779b97f4a7c15ull;
    i = (i ^ (i >> 30)) * 0xbf58476d1ce4e5b9ull;
    i = (i ^ (i >> 27)) * 0x94d049bb133111ebull;
    i ^= i >> 31;
    return double(i >> 11) * 0x1p-52 - 1.0;
}

WorldDesc collisions_scene(std::size_t n) {
    const std::size_t side = ball_side(n);
    const double wide = kBallSpacing * double(side);
    WorldDesc d;
    d.settings.dt = kDt;
    d.particles.reserve(side * side * side);
    for (std::size_t k = 0; k < side; ++k) {
        for (std::size_t j = 0; j < side; ++j) {
            for (std::size_t i = 0; i < side; ++i) {
                const std::uint64_t at = 6 * d.particles.size();
                const auto place = [&](std::size_t c, std::uint64_t q) {
                    return kBallSpacing * (double(c) + 0.5) + 0.01 * kBallRadius * jitter(at + q);
                };
                ParticleDesc p;
                p.position = {place(i, 0), place(j, 1), place(k, 2)};
                p.velocity = {0.1 * jitter(at + 3), 0.1 * jitter(at + 4), 0.1 * jitter(at + 5)};
                p.mass = kBallMass;
                d.particles.push_back(p);
            }
        }
    }
    const auto wall = [](Vec3d point, Vec3d normal) {
        return PlaneDesc{point, normal, kBallRestitution, kBallFriction};
    };
    d.planes = {wall({0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}), wall({0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}),
                wall({wide, 0.0, 0.0}, {-1.0, 0.0, 0.0}), wall({0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}),
                wall({0.0, 0.0, wide}, {0.0, 0.0, -1.0})};
    d.forces = {GravityDesc{kGravity}};
    CollisionsDesc c;
    c.radius = kBallRadius;
    c.restitution = kBallRestitution;
    c.friction = kBallFriction;
    d.collisions = c;
    return d;
}

SoaState copy_state(const ParticleStore<float>& p) {
    SoaState s;
    const std::size_t n = p.size();
    s.x.assign(p.x.begin(), p.x.begin() + std::ptrdiff_t(n));
    s.y.assign(p.y.begin(), p.y.begin() + std::ptrdiff_t(n));
    s.z.assign(p.z.begin(), p.z.begin() + std::ptrdiff_t(n));
    s.vx.assign(p.vx.begin(), p.vx.begin() + std::ptrdiff_t(n));
    s.vy.assign(p.vy.begin(), p.vy.begin() + std::ptrdiff_t(n));
    s.vz.assign(p.vz.begin(), p.vz.begin() + std::ptrdiff_t(n));
    return s;
}

/// Something timed: `reset` (untimed) brings it back to its start state, `step` is one step.
struct Kernel {
    std::string name;
    std::function<bool()> reset;
    std::function<bool()> step;  // false: a failure (printed), the measurement stops
};

/// seconds[kernel][repeat]: every repeat runs each kernel for `steps` steps, back to back.
bool interleave(std::vector<Kernel>& kernels, int repeats, int steps,
                std::vector<std::vector<double>>& seconds) {
    DenormalFlushGuard flush;  // the same floating-point mode for gust and the references
    seconds.assign(kernels.size(), {});
    for (int r = 0; r < repeats; ++r) {
        for (std::size_t k = 0; k < kernels.size(); ++k) {
            if (!kernels[k].reset())
                return false;
            Stopwatch clock;
            for (int s = 0; s < steps; ++s) {
                if (!kernels[k].step())
                    return false;
            }
            seconds[k].push_back(clock.seconds());
        }
    }
    return true;
}

/// The median of a[i] / b[i].
double median_ratio(const std::vector<double>& a, const std::vector<double>& b) {
    std::vector<double> r;
    for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
        r.push_back(a[i] / b[i]);
    return median(r);
}

std::string fmt(const char* f, double v) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, f, v);
    return buffer;
}

struct Row {
    std::string scene;
    std::string measurement;  // the --scenes name whose references it is compared with
    std::size_t n = 0;
    unsigned threads = 1;
    double ns = 0.0;
    double min_ns = 0.0;  // the fastest repeat: the cost with the least interference
    double ratio_hand = 0.0;
    double ratio_probe = 0.0;
};

struct Reference {
    std::string scene;
    std::size_t n = 0;
    unsigned threads = 1;
    double hand_ns = 0.0;
    double probe_ns = 0.0;
    double hand_min_ns = 0.0;
    double probe_min_ns = 0.0;
};

double least(const std::vector<double>& v) {
    return *std::min_element(v.begin(), v.end());
}

/// A gust world with its snapshot after the warm-up.
struct Subject {
    std::string scene;
    std::unique_ptr<World<float>> world;
    std::vector<std::uint8_t> snapshot;
};

bool warm_up(Subject& s) {
    for (int i = 0; i < 2; ++i) {
        if (s.world->step() == StepStatus::NonFinite) {
            std::fprintf(stderr, "gust bench throughput: %s became non-finite in warm-up\n",
                         s.scene.c_str());
            return false;
        }
    }
    s.snapshot = s.world->save_state();
    return true;
}

Kernel gust_kernel(Subject& s) {
    return {
        s.scene,
        [&s] {
            if (s.world->load_state(s.snapshot))
                return true;
            std::fprintf(stderr, "gust bench throughput: %s: load_state failed\n", s.scene.c_str());
            return false;
        },
        [&s] {
            if (s.world->step() != StepStatus::NonFinite)
                return true;
            std::fprintf(stderr, "gust bench throughput: %s became non-finite\n", s.scene.c_str());
            return false;
        }};
}

}  // namespace

std::vector<std::string> throughput_scenes() {
    return {"gravity_only", "fountain", "tornado", "turbulence", "cloth", "collisions"};
}

int run_throughput(const BenchOptions& o) {
    std::string error;
    if (!make_directories(o.out_dir, error)) {
        std::fprintf(stderr, "gust bench: error: %s\n", error.c_str());
        return kBenchIoFailure;
    }
    const std::filesystem::path dir(o.out_dir);
    std::vector<std::size_t> sizes = o.sizes;
    if (sizes.empty()) {
        sizes = o.quick ? std::vector<std::size_t>{1000, 10000}
                        : std::vector<std::size_t>{10000, 100000, 1000000, 10000000};
    }
    // Every repeat times the same steps (3 to 3 + kTimedSteps after the burst) at every n, so
    // that the work per particle does not change with n. Small worlds get more repeats: at
    // least `least_repeats`, more until the gust samples add up to `least_seconds`.
    const int steps = o.quick ? 2 : kTimedSteps;
    const int least_repeats = o.repeats > 0 ? o.repeats : (o.quick ? 1 : 7);
    const double least_seconds = o.quick || o.repeats > 0 ? 0.0 : 0.05;
    const float h = float(kDt);
    const Vec3<float> g(kGravity);
    Stopwatch total;

    std::vector<Row> rows;
    std::vector<Reference> references;
    std::vector<std::array<double, 5>> zero_forces;  // n, threads, ns without, ns with, ratio

    const std::vector<std::string> scenes = o.scenes.empty() ? throughput_scenes() : o.scenes;
    const std::vector<unsigned> thread_counts =
        o.threads.empty() ? std::vector<unsigned>{1, 2} : o.threads;
    for (const std::string& name : scenes) {
        for (std::size_t n : sizes) {
            if (name == "collisions" && n > kMostBalls) {
                if (o.verbose)
                    std::printf("gust bench throughput: collisions runs up to n = %zu, not %zu\n",
                                kMostBalls, n);
                continue;
            }
            for (unsigned threads : thread_counts) {
                // The gust worlds of this measurement.
                auto world = [threads](WorldDesc d) {
                    d.settings.threads = threads;
                    return std::make_unique<World<float>>(World<float>::create(d).value());
                };
                std::vector<Subject> subjects;
                if (name == "gravity_only") {
                    subjects.push_back({"gravity_only", world(gravity_scene(n, false)), {}});
                    subjects.push_back({"gravity_zero_forces", world(gravity_scene(n, true)), {}});
                    WorldDesc unchecked = gravity_scene(n, false);
                    unchecked.settings.check_finite = false;
                    subjects.push_back({"gravity_unchecked", world(unchecked), {}});
                } else if (name == "fountain") {
                    subjects.push_back({name, world(fountain_scene(n)), {}});
                    // What recording every event costs (off, the row above, they cost nothing).
                    WorldDesc recorded = fountain_scene(n);
                    recorded.settings.events = {.birth = true, .death = true, .impact = true};
                    subjects.push_back({"fountain_events", world(recorded), {}});
                } else if (name == "tornado") {
                    subjects.push_back({name, world(tornado_scene(n)), {}});
                } else if (name == "turbulence") {
                    subjects.push_back({name, world(turbulence_scene(n)), {}});
                } else if (name == "cloth") {
                    subjects.push_back({name, world(cloth_scene(n)), {}});
                } else {
                    subjects.push_back({name, world(collisions_scene(n)), {}});
                }
                for (Subject& s : subjects) {
                    if (!warm_up(s))
                        return kBenchIoFailure;
                }
                // The references split their particles between as many threads.
                std::unique_ptr<ThreadPool> pool;
                if (threads > 1)
                    pool = std::make_unique<ThreadPool>(threads);
                const std::size_t count = subjects.front().world->size();
                if (o.verbose) {
                    std::printf(
                        "gust bench throughput: %-12s n = %-9zu threads %u  isa %s  "
                        "integrator %s\n",
                        name.c_str(), count, threads,
                        std::string(isa_name(detail::kernel_isa())).c_str(),
                        std::string(integrator_name(subjects.front().world->plan().integrator))
                            .c_str());
                    std::fflush(stdout);
                }

                // The hand-written loop for the same physics, from the same state, in the
                // instruction set of gust's kernels.
                const Handwritten& hw = bench::handwritten();
                const SoaState start = copy_state(subjects.front().world->particles());
                SoaState hand = start;
                AlignedVector<float> ax(count), ay(count), az(count);
                AlignedVector<float> ax0, ay0, az0;
                TornadoField field;
                detail::Turbulence<float> noise;
                ClothGrid cloth;
                BallBox balls;
                if (name == "tornado") {
                    const TornadoDesc t = tornado_desc();
                    field = {float(t.vortex.magnitude),
                             float(t.vortex.tightness / 2.0),
                             float(t.vortex.core_radius * t.vortex.core_radius),
                             float(t.vortex.core_radius),
                             float(t.vortex.coupling),
                             float(t.lift),
                             float(1.0 / (t.lift_radius * t.lift_radius)),
                             float(t.inflow)};
                    hw.tornado_acceleration(start, ax, ay, az, g, field);
                } else if (name == "turbulence") {
                    noise = compiled_turbulence(turbulence_scene(n));
                    hw.turbulence_acceleration(start, ax, ay, az, g, noise);
                } else if (name == "cloth") {
                    cloth.side = cloth_side(n);
                    cloth.stiffness = float(kClothStiffness);
                    cloth.rest = float(kClothSpacing);
                    cloth.inv_mass = float(1.0 / kClothMass);
                    cloth.drag_rate = float(kClothDrag / kClothMass);
                    cloth.fx.assign(count, 0.0f), cloth.fy.assign(count, 0.0f);
                    cloth.fz.assign(count, 0.0f);
                    hw.cloth_acceleration(start, ax, ay, az, cloth, g);
                } else if (name == "collisions") {
                    const float wide = float(kBallSpacing * double(ball_side(n)));
                    balls.low = {0.0f, 0.0f, 0.0f};
                    balls.high = {wide, wide, wide};
                    balls.radius = float(kBallRadius);
                    balls.restitution = float(kBallRestitution);
                    balls.friction = float(kBallFriction);
                    balls.iterations = subjects.front().world->plan().contact_iterations;
                }
                ax0 = ax, ay0 = ay, az0 = az;
                Kernel handwritten{"handwritten",
                                   [&] {
                                       std::copy(start.x.begin(), start.x.end(), hand.x.begin());
                                       std::copy(start.y.begin(), start.y.end(), hand.y.begin());
                                       std::copy(start.z.begin(), start.z.end(), hand.z.begin());
                                       std::copy(start.vx.begin(), start.vx.end(), hand.vx.begin());
                                       std::copy(start.vy.begin(), start.vy.end(), hand.vy.begin());
                                       std::copy(start.vz.begin(), start.vz.end(), hand.vz.begin());
                                       std::copy(ax0.begin(), ax0.end(), ax.begin());
                                       std::copy(ay0.begin(), ay0.end(), ay.begin());
                                       std::copy(az0.begin(), az0.end(), az.begin());
                                       return true;
                                   },
                                   [&] {
                                       if (name == "gravity_only")
                                           hw.gravity_step(hand, h, g, pool.get());
                                       else if (name == "fountain")
                                           hw.fountain_step(hand, h, g,
                                                            float(kFountainDrag / kFountainMass),
                                                            float(kFountainRestitution),
                                                            float(kFountainFriction), pool.get());
                                       else if (name == "tornado")
                                           hw.tornado_step(hand, ax, ay, az, h, g, field,
                                                           float(kTornadoRestitution),
                                                           float(kTornadoFriction), pool.get());
                                       else if (name == "turbulence")
                                           hw.turbulence_step(hand, ax, ay, az, h, g, noise,
                                                              float(kTornadoRestitution),
                                                              float(kTornadoFriction), pool.get());
                                       else if (name == "cloth")
                                           hw.cloth_step(hand, ax, ay, az, cloth, h, g, pool.get());
                                       else
                                           hw.collisions_step(hand, balls, h, g, pool.get());
                                       return true;
                                   }};
                SoaState probe;
                probe.resize(count);
                for (std::size_t i = 0; i < count; ++i)
                    probe.x[i] = float(i % 1024), probe.vx[i] = 1.0f;
                Kernel probe_kernel{"probe", [] { return true; },
                                    [&] {
                                        hw.probe_pass(probe, h, 1.0f, pool.get());
                                        return true;
                                    }};

                std::vector<Kernel> kernels;
                for (Subject& s : subjects)
                    kernels.push_back(gust_kernel(s));
                kernels.push_back(handwritten);
                kernels.push_back(probe_kernel);

                // The least of three single-step times, so that one preempted step does not cut
                // the repeats short.
                std::vector<std::vector<double>> once;
                std::vector<Kernel> first = {kernels.front()};
                if (!interleave(first, 3, 1, once))
                    return kBenchIoFailure;
                const double one = *std::min_element(once[0].begin(), once[0].end());
                const int repeats = std::clamp(int(std::ceil(least_seconds / (steps * one))),
                                               least_repeats, std::max(least_repeats, 101));
                std::vector<std::vector<double>> seconds;
                if (!interleave(kernels, repeats, steps, seconds))
                    return kBenchIoFailure;
                const double per = 1e9 / (double(steps) * double(count));
                const std::size_t hand_k = subjects.size(), probe_k = subjects.size() + 1;
                for (std::size_t k = 0; k < subjects.size(); ++k) {
                    rows.push_back({subjects[k].scene, name, count, threads,
                                    median(seconds[k]) * per, least(seconds[k]) * per,
                                    median_ratio(seconds[k], seconds[hand_k]),
                                    median_ratio(seconds[k], seconds[probe_k])});
                }
                references.push_back({name, count, threads, median(seconds[hand_k]) * per,
                                      median(seconds[probe_k]) * per, least(seconds[hand_k]) * per,
                                      least(seconds[probe_k]) * per});
                if (name == "gravity_only") {
                    zero_forces.push_back({double(count), double(threads), median(seconds[0]) * per,
                                           median(seconds[1]) * per,
                                           median_ratio(seconds[1], seconds[0])});
                }
                if (o.verbose) {
                    for (std::size_t k = 0; k < subjects.size(); ++k) {
                        const Row& r = rows[rows.size() - subjects.size() + k];
                        std::printf(
                            "  %-20s %8.3f ns/particle-step  x%.3f hand-written  x%.3f probe  "
                            "(%d steps x %d repeats, %.1f s)\n",
                            r.scene.c_str(), r.ns, r.ratio_hand, r.ratio_probe, steps, repeats,
                            total.seconds());
                    }
                    std::printf("  %-20s %8.3f ns   probe %.3f ns (%.1f GB/s)\n", "hand-written",
                                references.back().hand_ns, references.back().probe_ns,
                                48.0 / references.back().probe_ns);
                    std::fflush(stdout);
                }
            }
        }
    }

    // Every kernel of the run, gust's and the references, is of this instruction set.
    const std::string isa(isa_name(detail::kernel_isa()));
    CsvWriter csv((dir / "throughput.csv").string(),
                  {"scene", "n", "threads", "isa", "ns_per_particle_step", "ratio_vs_handwritten",
                   "ratio_vs_probe"});
    CsvWriter ref((dir / "throughput_reference.csv").string(),
                  {"scene", "n", "threads", "isa", "handwritten_ns_per_particle_step",
                   "probe_ns_per_particle_step", "probe_gb_per_s"});
    CsvWriter zero((dir / "zero_forces.csv").string(),
                   {"n", "threads", "ns_without", "ns_with", "ratio"});
    for (CsvWriter* w : {&csv, &ref, &zero}) {
        if (!w->ok()) {
            std::fprintf(stderr, "gust bench: error: %s\n", w->error().c_str());
            return kBenchIoFailure;
        }
    }
    for (const Row& r : rows)
        csv.row({r.scene, r.n, std::size_t(r.threads), isa, r.ns, r.ratio_hand, r.ratio_probe});
    for (const Reference& r : references)
        ref.row(
            {r.scene, r.n, std::size_t(r.threads), isa, r.hand_ns, r.probe_ns, 48.0 / r.probe_ns});
    for (const auto& z : zero_forces)
        zero.row({std::size_t(z[0]), std::size_t(z[1]), z[2], z[3], z[4]});

    std::ostringstream md;
    md << "# gust bench throughput: summary\n\nWorld<float>, dt = 1/240 s; each repeat times "
          "steps 3 to "
       << 2 + steps << " after the burst; the median of at least " << least_repeats
       << " interleaved repeats. threads: World<float> and both references split the particles "
          "between this many threads. isa: the instruction set of gust's kernels and of both "
          "references (GUST_ISA). min: the fastest repeat (the least interference from "
          "other processes).\n\n"
          "| scene | n | threads | isa | ns/particle-step | min | x hand-written | x probe | "
          "hand-written ns (min) | probe ns (min) | probe GB/s |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const Row& r : rows) {
        const auto it = std::find_if(references.begin(), references.end(), [&](const auto& x) {
            return x.scene == r.measurement && x.n == r.n && x.threads == r.threads;
        });
        md << "| " << r.scene << " | " << r.n << " | " << r.threads << " | " << isa << " | "
           << fmt("%.3f", r.ns) << " | " << fmt("%.3f", r.min_ns) << " | "
           << fmt("%.3f", r.ratio_hand) << " | " << fmt("%.3f", r.ratio_probe) << " | "
           << fmt("%.3f", it->hand_ns) << " (" << fmt("%.3f", it->hand_min_ns) << ") | "
           << fmt("%.3f", it->probe_ns) << " (" << fmt("%.3f", it->probe_min_ns) << ") | "
           << fmt("%.1f", 48.0 / it->probe_ns) << " |\n";
    }
    md << "\n## Zero-strength forces\n\n| n | threads | gravity_only ns | with six zero forces "
          "ns | ratio |\n|---|---|---|---|---|\n";
    for (const auto& z : zero_forces) {
        md << "| " << std::size_t(z[0]) << " | " << std::size_t(z[1]) << " | " << fmt("%.3f", z[2])
           << " | " << fmt("%.3f", z[3]) << " | " << fmt("%.3f", z[4]) << " |\n";
    }
    md << "\n## Targets (1 thread)\n\n";
    auto verdict = [](double v, double limit) {
        return v <= limit ? std::string("met")
                          : "missed by " + fmt("%.1f", 100.0 * (v / limit - 1.0)) + "%";
    };
    auto target = [&](const char* what, const std::string& scene, std::size_t n, double limit,
                      bool vs_probe) {
        for (const Row& r : rows) {
            if (r.scene == scene && r.n == n && r.threads == 1) {
                const double v = vs_probe ? r.ratio_probe : r.ratio_hand;
                md << "- " << what << ": " << fmt("%.3f", v) << " (target <= " << fmt("%.2f", limit)
                   << "): " << verdict(v, limit) << "\n";
                return;
            }
        }
        md << "- " << what << ": not measured (n = " << n << ", 1 thread, not in the run)\n";
    };
    target("gravity_only against the hand-written loop at n = 1M", "gravity_only", 1000000, 1.10,
           false);
    target("the same with check_finite = false (no Validate stage, as the hand-written loop)",
           "gravity_unchecked", 1000000, 1.10, false);
    for (const auto& z : zero_forces) {
        if (std::size_t(z[0]) == 1000000 && z[1] == 1.0) {
            md << "- six zero-strength forces against none at n = 1M: " << fmt("%.3f", z[4])
               << " (target <= 1.03): " << verdict(z[4], 1.03) << "\n";
        }
    }
    target("fountain against the probe at n = 10M", "fountain", 10000000, 1.15, true);
    target("collisions against the hand-written grid at n = 1M", "collisions", 1000000, 1.5, false);
    {
        const auto ns = [&](unsigned threads) {
            for (const Row& r : rows) {
                if (r.scene == "collisions" && r.n == kMostBalls && r.threads == threads)
                    return r.ns;
            }
            return 0.0;
        };
        if (ns(1) > 0.0 && ns(2) > 0.0) {
            const double speedup = ns(1) / ns(2);
            md << "- collisions on 2 threads against 1 at n = 1M: " << fmt("%.2f", speedup)
               << "x faster (target >= 1.60): "
               << (speedup >= 1.6 ? std::string("met")
                                  : "missed by " + fmt("%.1f", 100.0 * (1.6 / speedup - 1.0)) + "%")
               << "\n";
        } else {
            md << "- collisions on 2 threads against 1: not measured (n = 1M, 1 and 2 threads, "
                  "not in the run)\n";
        }
    }

    for (CsvWriter* w : {&csv, &ref, &zero}) {
        if (!w->commit()) {
            std::fprintf(stderr, "gust bench: error: %s\n", w->error().c_str());
            return kBenchIoFailure;
        }
    }
    {
        const std::filesystem::path path = dir / "throughput_summary.md";
        std::ofstream s(path);
        s << md.str();
        s.close();
        if (!s) {
            std::fprintf(stderr, "gust bench: error: cannot write '%s'\n", path.c_str());
            return kBenchIoFailure;
        }
    }
    if (o.verbose)
        std::printf("\n%s\ngust bench throughput: wrote %s (%.1f s)\n", md.str().c_str(),
                    o.out_dir.c_str(), total.seconds());
    return kBenchOk;
}

}  // namespace gust::bench
