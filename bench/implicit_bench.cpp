#include "bench/implicit_bench.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "bench/csv_writer.h"
#include "bench/stopwatch.h"
#include "engine/core/thread_pool.h"
#include "engine/physics/implicit_solver.h"
#include "gust/world.h"

#ifndef GUST_BENCH_EIGEN
#define GUST_BENCH_EIGEN 0
#endif
#if GUST_BENCH_EIGEN
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#endif

namespace gust::bench {
namespace {

using detail::Components;
using detail::ImplicitScratch;
using detail::ImplicitSystem;

// The cloth demo's numbers (scripts/make_cloth_scene.py), on a grid of any side.
constexpr double kSpacing = 2.4 / 19.0;                              // m
constexpr double kMass = 0.01;                                       // kg
constexpr double kStructural = 800.0, kShear = 400.0, kBend = 80.0;  // N/m
constexpr double kSpringDamping = 0.05;                              // N s/m
constexpr double kDrag = 0.002;                                      // kg/s
constexpr double kDt = 1.0 / 240.0;
constexpr int kWarmUpSteps = 60;
constexpr int kMaxIterations = 500;  // WorldSettings' default cap
/// The largest cloth --sizes may ask for (Eigen's triplets take 600 bytes a particle).
constexpr std::size_t kMostParticles = 1000000;

WorldDesc cloth(std::size_t side, double dt, double tolerance) {
    WorldDesc d;
    d.settings.dt = dt;
    d.settings.integrator = Integrator::ImplicitEuler;
    d.settings.cg_tolerance = tolerance;
    d.settings.threads = 1;
    d.forces = {GravityDesc{{0.0, -9.81, 0.0}}, DragDesc{kDrag}};
    const auto at = [&](std::size_t i, std::size_t j) { return std::uint32_t(j * side + i); };
    for (std::size_t j = 0; j < side; ++j) {
        for (std::size_t i = 0; i < side; ++i) {
            ParticleDesc p;
            p.position = {kSpacing * (double(i) - 0.5 * double(side - 1)), 1.6,
                          kSpacing * (double(j) - 0.5 * double(side - 1))};
            p.mass = kMass;
            p.pinned = j == 0 && (i == 0 || i == side - 1);
            d.particles.push_back(p);
        }
    }
    const auto spring = [&](std::uint32_t a, std::uint32_t b, double k) {
        const double rest = length(d.particles[a].position - d.particles[b].position);
        d.springs.push_back({a, b, k, kSpringDamping, rest});
    };
    for (std::size_t j = 0; j < side; ++j) {
        for (std::size_t i = 0; i < side; ++i) {
            if (i + 1 < side)
                spring(at(i, j), at(i + 1, j), kStructural);
            if (j + 1 < side)
                spring(at(i, j), at(i, j + 1), kStructural);
            if (i + 1 < side && j + 1 < side) {
                spring(at(i, j), at(i + 1, j + 1), kShear);
                spring(at(i + 1, j), at(i, j + 1), kShear);
            }
            if (i + 2 < side)
                spring(at(i, j), at(i + 2, j), kBend);
            if (j + 2 < side)
                spring(at(i, j), at(i, j + 2), kBend);
        }
    }
    return d;
}

/// Steps the world; a cloth that fails its step is a bug of the solver, reported as such.
void step(World<double>& w) {
    if (w.step() != StepStatus::Ok)
        throw std::runtime_error("the cloth's step " + std::to_string(w.steps()) + " failed");
}

/// The system of the world's next step, built as World builds it, with the springs of the
/// description (explicit particles keep their slots) split for `threads`.
struct Subject {
    std::size_t n = 0;
    detail::SpringSet<double> springs;
    std::vector<double> damping;
    std::vector<double> f0x, f0y, f0z;
    ImplicitScratch<double> scratch;
};

void compile(const WorldDesc& d, Subject& s, unsigned threads) {
    s.n = d.particles.size();
    for (const SpringDesc& sp : d.springs) {
        // (the rest length is given: cloth() sets every one)
        s.springs.add(sp.a, sp.b, sp.stiffness, sp.damping, sp.rest_length);
    }
    s.springs.index_split(threads);
    s.damping.assign(s.n, kDrag);
    s.f0x.resize(s.n), s.f0y.resize(s.n), s.f0z.resize(s.n);
    s.scratch.reserve(s.n, s.springs.size());
}

ImplicitSystem<double> system_of(const World<double>& w, Subject& s, ThreadPool* pool) {
    const ParticleStore<double>& p = w.particles();
    return {s.n, kDt, p.mass.data(), p.inv_mass.data(), s.damping.data(), &s.springs, pool};
}

/// f0 = m a at the world's state, from its derivative (World has f0 at hand when it steps:
/// this is not timed).
void set_forces(World<double>& w, Subject& s) {
    const std::size_t n = s.n;
    std::vector<double> dydt(6 * n);
    w.derivative(dydt);
    const ParticleStore<double>& p = w.particles();
    for (std::size_t i = 0; i < n; ++i) {
        s.f0x[i] = p.mass[i] * dydt[3 * n + i];
        s.f0y[i] = p.mass[i] * dydt[4 * n + i];
        s.f0z[i] = p.mass[i] * dydt[5 * n + i];
    }
}

/// The system at the world's state, as World builds it.
void build(const World<double>& w, Subject& s, const ImplicitSystem<double>& sys) {
    const ParticleStore<double>& p = w.particles();
    detail::build_implicit(sys, Components<double>{p.x.data(), p.y.data(), p.z.data()},
                           Components<double>{p.vx.data(), p.vy.data(), p.vz.data()},
                           Components<double>{s.f0x.data(), s.f0y.data(), s.f0z.data()}, s.scratch);
}

/// ||b - A dv|| / ||b|| of a solution, with the system's own product.
double residual(const ImplicitSystem<double>& sys, ImplicitScratch<double>& sc,
                const std::vector<double>& dv) {
    std::vector<double> y(3 * sys.n);
    detail::apply_implicit(sys, sc, dv.data(), y.data());
    double rr = 0.0, bb = 0.0;
    for (std::size_t k = 0; k < 3 * sys.n; ++k) {
        rr += (sc.b[k] - y[k]) * (sc.b[k] - y[k]);
        bb += sc.b[k] * sc.b[k];
    }
    return bb > 0.0 ? std::sqrt(rr / bb) : 0.0;
}

struct Samples {
    std::vector<double> ms, iterations;
    double worst_residual = 0.0;
    void add(double seconds, double its, double res) {
        ms.push_back(1e3 * seconds);
        iterations.push_back(its);
        worst_residual = std::max(worst_residual, res);
    }
};

struct SizeResult {
    std::size_t n = 0;
    std::vector<std::pair<std::string, Samples>> rows;
    Samples& row(const std::string& name) {
        for (auto& [k, v] : rows) {
            if (k == name)
                return v;
        }
        rows.emplace_back(name, Samples{});
        return rows.back().second;
    }
};

SizeResult measure_size(std::size_t side, int repeats, double tolerance) {
    const WorldDesc d = cloth(side, kDt, tolerance);
    World<double> world = World<double>::create(d).value();
    for (int k = 0; k < kWarmUpSteps; ++k)
        step(world);
    Subject one, two;
    compile(d, one, 1);
    compile(d, two, 2);
    ThreadPool pool(2);
    SizeResult out;
    out.n = one.n;
    std::vector<double> guess(3 * one.n, 0.0);  // the last repeat's solution (0 at first)
    std::vector<double> next_guess;
    // The first repeat warms the caches and the guess; it is not kept.
    for (int r = -1; r < repeats; ++r) {
        const bool kept = r >= 0;
        // gust, one thread, from the last solution; then two threads; then from 0.
        for (const auto& [name, subject, threads] :
             {std::tuple{"gust", &one, 1u}, std::tuple{"gust_2_threads", &two, 2u},
              std::tuple{"gust_cold", &one, 1u}}) {
            Subject& s = *subject;
            const ImplicitSystem<double> sys = system_of(world, s, threads > 1 ? &pool : nullptr);
            set_forces(world, s);
            std::copy(guess.begin(), guess.end(), s.scratch.dv.begin());
            if (std::string(name) == "gust_cold")
                std::fill_n(s.scratch.dv.begin(), 3 * s.n, 0.0);
            Stopwatch watch;
            build(world, s, sys);
            const detail::CgResult cg =
                detail::solve_implicit(sys, s.scratch, tolerance, kMaxIterations);
            const double seconds = watch.seconds();
            const std::vector<double> dv(s.scratch.dv.begin(), s.scratch.dv.begin() + 3 * s.n);
            if (kept)
                out.row(name).add(seconds, cg.iterations, residual(sys, s.scratch, dv));
            if (std::string(name) == "gust")
                next_guess = dv;  // (World's next first guess: this step's solution)
        }
#if GUST_BENCH_EIGEN
        {
            using Matrix = Eigen::SparseMatrix<double>;
            const ImplicitSystem<double> sys = system_of(world, one, nullptr);
            set_forces(world, one);
            build(world, one, sys);
            const std::size_t dim = 3 * one.n;
            const Eigen::Map<const Eigen::VectorXd> b(one.scratch.b.data(), Eigen::Index(dim));
            const Eigen::Map<const Eigen::VectorXd> x0(guess.data(), Eigen::Index(dim));
            Stopwatch watch;
            std::vector<Eigen::Triplet<double>> triplets;
            triplets.reserve(3 * one.n + 36 * one.springs.size());
            detail::for_each_entry(
                sys, one.scratch, [&](std::size_t row, std::size_t col, double v) {
                    triplets.emplace_back(Eigen::Index(row), Eigen::Index(col), v);
                });
            Matrix a{Eigen::Index(dim), Eigen::Index(dim)};
            a.setFromTriplets(triplets.begin(), triplets.end());
            const double assembly = watch.seconds();
            watch.restart();
            Eigen::ConjugateGradient<Matrix, Eigen::Lower | Eigen::Upper> cg;
            cg.setTolerance(tolerance);
            cg.setMaxIterations(kMaxIterations);
            cg.compute(a);
            const Eigen::VectorXd x = cg.solveWithGuess(b, x0);
            const double solve = watch.seconds();
            const std::vector<double> dv(x.data(), x.data() + dim);
            const double res = residual(sys, one.scratch, dv);
            if (kept) {
                out.row("eigen_cg").add(solve, double(cg.iterations()), res);
                out.row("eigen_cg_assembled").add(assembly + solve, double(cg.iterations()), res);
            }
        }
#endif
        // The next repeat: the world's next step, from this one's solution, as in World.
        guess = next_guess;
        step(world);
    }
    return out;
}

/// The largest distance between the positions of two worlds of the same particles.
double largest_distance(const World<double>& a, const World<double>& b) {
    const ParticleStore<double>& p = a.particles();
    const ParticleStore<double>& q = b.particles();
    double worst = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec3d d{p.x[i] - q.x[i], p.y[i] - q.y[i], p.z[i] - q.z[i]};
        worst = std::max(worst, length(d));
    }
    return worst;
}

/// The two tables (implicit_bench.h); throws when a cloth's step fails.
void measure(const BenchOptions& o, CsvWriter& solves, CsvWriter& tolerances) {
    const double tolerance = WorldSettings{}.cg_tolerance;
    const int repeats = o.repeats > 0 ? o.repeats : (o.quick ? 1 : 7);
    // Cloths of side x side: about 400, 10 000 and 100 000 particles (400 and 2 500 quick).
    std::vector<std::size_t> sides =
        o.quick ? std::vector<std::size_t>{20, 50} : std::vector<std::size_t>{20, 100, 316};
    if (!o.sizes.empty()) {
        sides.clear();
        for (std::size_t n : o.sizes)
            sides.push_back(
                std::max<std::size_t>(3, std::size_t(std::llround(std::sqrt(double(n))))));
    }
    if (o.verbose)
        std::printf(
            "gust bench implicit: tolerance %g\n\n| n | solver | iterations | residual | "
            "ms/step |\n|---|---|---|---|---|\n",
            tolerance);
    for (std::size_t side : sides) {
        // Fewer repeats for the large cloth: a repeat costs about a second there.
        const int r = side * side > 50000 ? std::min(repeats, 3) : repeats;
        const SizeResult result = measure_size(side, r, tolerance);
        for (const auto& [name, s] : result.rows) {
            const double its = median(s.iterations), ms = median(s.ms);
            solves.row({result.n, name, its, s.worst_residual, ms});
            if (o.verbose)
                std::printf("| %zu | %s | %g | %.2e | %.4g |\n", result.n, name.c_str(), its,
                            s.worst_residual, ms);
        }
        if (o.verbose)
            std::fflush(stdout);
    }

    // The tolerance against the truncation error, on the 400-particle cloth for 1 s.
    const std::size_t side = 20;
    const int steps = o.quick ? 24 : 240;
    const int fine = 16;
    auto run = [&](double dt, int n_steps, double tol, double* ms) {
        World<double> w = World<double>::create(cloth(side, dt, tol)).value();
        Stopwatch watch;
        for (int k = 0; k < n_steps; ++k)
            step(w);
        if (ms != nullptr)
            *ms = 1e3 * watch.seconds() / n_steps;
        return w;
    };
    const World<double> reference = run(kDt / fine, fine * steps, 1e-12, nullptr);
    const World<double> exact_solve = run(kDt, steps, 1e-12, nullptr);
    if (o.verbose)
        std::printf(
            "\n| tolerance | ms/step | position error (m) | error from the solve (m) |\n"
            "|---|---|---|---|\n");
    for (double tol : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-8, 1e-10, 1e-12}) {
        double ms = 0.0;
        const World<double> w = run(kDt, steps, tol, &ms);
        const double error = largest_distance(w, reference);
        const double from_solve = largest_distance(w, exact_solve);
        tolerances.row({tol, ms, error, from_solve});
        if (o.verbose)
            std::printf("| %g | %.4g | %.3e | %.3e |\n", tol, ms, error, from_solve);
    }
}

}  // namespace

bool eigen_available() {
    return GUST_BENCH_EIGEN != 0;
}

int run_implicit(const BenchOptions& o) {
    for (std::size_t n : o.sizes) {
        if (n > kMostParticles) {
            std::fprintf(stderr,
                         "gust bench: error: --sizes: implicit cloths have at most %zu particles, "
                         "got %zu\n",
                         kMostParticles, n);
            return kBenchBadUsage;
        }
    }
    std::string error;
    if (!make_directories(o.out_dir, error)) {
        std::fprintf(stderr, "gust bench: error: %s\n", error.c_str());
        return kBenchIoFailure;
    }
    const std::filesystem::path dir(o.out_dir);
    CsvWriter solves((dir / "implicit.csv").string(),
                     {"n", "solver", "iterations", "residual", "ms_per_step"});
    CsvWriter tolerances((dir / "implicit_tolerance.csv").string(),
                         {"tolerance", "ms_per_step", "position_error_m", "error_from_solve_m"});
    if (!solves.ok() || !tolerances.ok()) {
        std::fprintf(stderr, "gust bench: error: %s\n",
                     (solves.ok() ? tolerances : solves).error().c_str());
        return kBenchIoFailure;
    }
#if !GUST_BENCH_EIGEN
    if (o.verbose)
        std::printf(
            "gust bench implicit: Eigen not found at configure time: eigen_* rows left out\n");
#endif
    Stopwatch total;
    try {
        measure(o, solves, tolerances);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "gust bench: error: implicit: %s\n", e.what());
        return kBenchIoFailure;
    }
    if (!solves.commit() || !tolerances.commit()) {
        std::fprintf(stderr, "gust bench: error: cannot write the CSV files in '%s'\n",
                     o.out_dir.c_str());
        return kBenchIoFailure;
    }
    if (o.verbose)
        std::printf("\ngust bench implicit: done (%.1f s)\n", total.seconds());
    return kBenchOk;
}

}  // namespace gust::bench
