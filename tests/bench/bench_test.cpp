// Smoke tests of the benchmarks: the closed forms, the CSV columns of each benchmark and the
// invariants of its numbers (orders, stability limits). No timing is asserted.
#include <unistd.h>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "bench/accuracy_bench.h"
#include "bench/accuracy_problem.h"
#include "bench/csv_writer.h"
#include "bench/handwritten_kernels.h"
#include "bench/implicit_bench.h"
#include "bench/method_run.h"
#include "bench/odeint_methods.h"
#include "bench/stability_bench.h"
#include "bench/throughput_bench.h"
#include "bench/work_precision.h"
#include "tests/support/skip.h"

namespace gust::bench {
namespace {

/// A fresh directory under the system's temporary directory.
std::string scratch(const std::string& name) {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("gust_bench_test_" + std::to_string(::getpid()) + "_" + name);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir.string();
}

BenchOptions quick(const std::string& dir) {
    BenchOptions o;
    o.out_dir = dir;
    o.quick = true;
    o.repeats = 1;
    o.plots = false;
    o.verbose = false;
    return o;
}

/// The rows of a CSV file as maps from column name to text; checks the header first.
std::vector<std::map<std::string, std::string>> load(const std::string& path,
                                                     const std::vector<std::string>& columns) {
    const auto rows = read_csv(path);
    REQUIRE(!rows.empty());
    REQUIRE(rows.front() == columns);
    std::vector<std::map<std::string, std::string>> out;
    for (std::size_t r = 1; r < rows.size(); ++r) {
        REQUIRE(rows[r].size() == columns.size());
        std::map<std::string, std::string> row;
        for (std::size_t c = 0; c < columns.size(); ++c)
            row[columns[c]] = rows[r][c];
        out.push_back(std::move(row));
    }
    return out;
}

double number(const std::string& text) {
    return std::stod(text);  // also reads "inf" and "nan"
}

const AccuracyProblem& problem(const std::vector<std::unique_ptr<AccuracyProblem>>& all,
                               std::string_view name) {
    for (const auto& p : all) {
        if (p->name() == name)
            return *p;
    }
    FAIL("no problem " << name);
    return *all.front();
}

/// The errors of gust's rk4 and of odeint's runge_kutta4 on `p` at dt = 1/60 s.
struct Rk4Errors {
    double gust, odeint;
};
Rk4Errors rk4_errors(const AccuracyProblem& p) {
    const double dt = 1.0 / 60.0;
    return {run_gust(p, p.desc(), Integrator::Rk4, Precision::Double, dt, RunMode::Error).error,
            run_odeint(p, "runge_kutta4", Precision::Double, dt, RunMode::Error).error};
}

}  // namespace

TEST_CASE("observed_order recovers the exponent of a power law", "[bench]") {
    WorkCurve curve{"p", "m", "double", {}};
    for (double dt : {0.1, 0.05, 0.025, 0.0125})
        curve.points.push_back({dt, 3.0 * std::pow(dt, 4.0), 1.0 / dt});
    curve.points.push_back({0.00625, 1e-13, 160.0});  // below the floor: left out
    CHECK(observed_order(curve, 1e-10) == Approx(4.0).epsilon(1e-12));
    CHECK(std::isnan(observed_order(WorkCurve{}, 1e-10)));
}

TEST_CASE("seconds_at_error interpolates log-log between the runs that bracket the target",
          "[bench]") {
    WorkCurve curve{"p", "m", "double", {{0.1, 1e-2, 1.0}, {0.05, 1e-4, 100.0}}};
    CHECK(seconds_at_error(curve, 1e-3) == Approx(10.0).epsilon(1e-12));
    bool bound = false;
    CHECK(seconds_at_error(curve, 1.0, &bound) == 1.0);
    CHECK(bound);
    CHECK(std::isnan(seconds_at_error(curve, 1e-6)));
}

TEST_CASE("every closed form agrees with a fine-step run of a high-order integrator", "[bench]") {
    const auto problems = make_accuracy_problems();
    REQUIRE(problems.size() == 9);
    struct Expect {
        const char* name;
        Integrator integrator;
        double fine_tolerance;  // error at dt = 1/1920 s
    };
    const Expect table[] = {
        {"drag_projectile", Integrator::Rk4, 1e-10}, {"damped_spring", Integrator::Rk4, 1e-10},
        {"undamped_spring", Integrator::Rk4, 1e-10}, {"magnetic_helix", Integrator::Rk4, 1e-10},
        {"bounce", Integrator::Verlet, 1e-9},        {"slide", Integrator::Verlet, 1e-9},
        {"swirl", Integrator::Rk4, 1e-10},           {"sphere_drop", Integrator::Verlet, 1e-9},
        {"capsule_drop", Integrator::Verlet, 1e-9}};
    for (const Expect& e : table) {
        INFO(e.name);
        const AccuracyProblem& p = problem(problems, e.name);
        const WorldDesc desc = p.desc();
        CHECK(desc.particles.size() == kDefaultBatch);
        const MethodRun fine =
            run_gust(p, desc, e.integrator, Precision::Double, 1.0 / 1920.0, RunMode::Error);
        CHECK(fine.error < e.fine_tolerance);
        // The measure is sensitive: explicit Euler at a coarse step is far off (the slide's
        // stop is exact for every integrator, its error stays small).
        const MethodRun coarse =
            run_gust(p, desc, Integrator::Euler, Precision::Double, 1.0 / 30.0, RunMode::Error);
        if (std::string_view(e.name) != "slide")
            CHECK(coarse.error > 1e-3);
    }
}

TEST_CASE("odeint's runge_kutta4 and gust's rk4 reach the same error on the same problem",
          "[bench]") {
    if (!odeint_available())
        GUST_SKIP("built without Boost.Odeint (libboost-dev)");
    const auto problems = make_accuracy_problems();
    for (const char* name : {"drag_projectile", "damped_spring", "magnetic_helix", "swirl"}) {
        INFO(name);
        const Rk4Errors e = rk4_errors(problem(problems, name));
        CHECK(e.odeint == Approx(e.gust).epsilon(1e-4));
    }
}

TEST_CASE("a batch of any size: every problem holds it, the spring problems in whole pairs",
          "[bench]") {
    const auto problems = make_accuracy_problems(9);
    REQUIRE(problems.size() == 9);
    for (const auto& p : problems) {
        INFO(p->name());
        const WorldDesc desc = p->desc();
        CHECK(desc.particles.size() == (desc.springs.empty() ? 9u : 8u));
    }
    // Every particle's closed form and acceleration, not the default batch's 64: gust and
    // odeint agree on problems with and without springs.
    if (!odeint_available())
        GUST_SKIP("built without Boost.Odeint (libboost-dev)");
    for (const char* name : {"drag_projectile", "damped_spring", "swirl"}) {
        INFO(name);
        const Rk4Errors e = rk4_errors(problem(problems, name));
        CHECK(e.gust < 1e-5);  // each particle on its closed form
        CHECK(e.odeint == Approx(e.gust).epsilon(1e-4));
    }
}

TEST_CASE("an accuracy run of the problems named writes their rows only", "[bench]") {
    const std::string dir = scratch("accuracy_problems");
    BenchOptions o = quick(dir);
    o.problems = {"swirl", "bounce"};
    o.batch = 5;
    REQUIRE(run_accuracy(o) == kBenchOk);
    std::set<std::string> problems;
    for (const auto& r : load(dir + "/work_precision.csv", {"problem", "method", "precision", "dt",
                                                            "error", "seconds_per_sim_second"}))
        problems.insert(r.at("problem"));
    CHECK(problems == std::set<std::string>{"bounce", "swirl"});
}

TEST_CASE("the accuracy smoke run writes the documented columns and RK4 is fourth order",
          "[bench]") {
    const std::string dir = scratch("accuracy");
    REQUIRE(run_accuracy(quick(dir)) == kBenchOk);
    const auto rows = load(dir + "/work_precision.csv", {"problem", "method", "precision", "dt",
                                                         "error", "seconds_per_sim_second"});
    std::set<std::string> problems, methods;
    std::map<std::string, WorkCurve> curves;  // by problem/method/precision
    for (const auto& r : rows) {
        problems.insert(r.at("problem"));
        methods.insert(r.at("method"));
        const double error = number(r.at("error"));
        const double seconds = number(r.at("seconds_per_sim_second"));
        CHECK(error >= 0.0);
        CHECK(seconds > 0.0);
        CHECK((r.at("precision") == "double" || r.at("precision") == "float"));
        curves[r.at("problem") + "/" + r.at("method") + "/" + r.at("precision")].points.push_back(
            {number(r.at("dt")), error, seconds});
    }
    CHECK(problems == std::set<std::string>{"drag_projectile", "damped_spring", "undamped_spring",
                                            "magnetic_helix", "bounce", "slide", "swirl",
                                            "sphere_drop", "capsule_drop"});
    for (const char* m :
         {"euler", "symplectic_euler", "midpoint", "rk4", "verlet", "boris", "implicit_euler"}) {
        CHECK(methods.count(m) == 1);
    }
    if (odeint_available()) {
        for (const char* m : {"odeint:euler", "odeint:runge_kutta4", "odeint:runge_kutta_dopri5",
                              "odeint:controlled_runge_kutta_dopri5", "odeint:symplectic_euler",
                              "odeint:velocity_verlet", "odeint:symplectic_rkn_sb3a_mclachlan"}) {
            CHECK(methods.count(m) == 1);
        }
    }
    const double floor = 1e-10;
    CHECK(observed_order(curves.at("drag_projectile/rk4/double"), floor) > 3.7);
    CHECK(observed_order(curves.at("drag_projectile/verlet/double"), floor) ==
          Approx(2.0).margin(0.15));
    CHECK(observed_order(curves.at("drag_projectile/euler/double"), floor) ==
          Approx(1.0).margin(0.15));
    CHECK(observed_order(curves.at("magnetic_helix/boris/double"), floor) ==
          Approx(2.0).margin(0.15));
    CHECK(observed_order(curves.at("swirl/midpoint/double"), floor) == Approx(2.0).margin(0.15));
    CHECK(std::filesystem::exists(dir + "/accuracy_summary.md"));
}

TEST_CASE("the stability smoke run finds the limits within 2% of theory and passes its checks",
          "[bench]") {
    const std::string dir = scratch("stability");
    REQUIRE(run_stability(quick(dir)) == kBenchOk);
    const auto rows = load(dir + "/stability.csv", {"integrator", "zeta", "measured", "theory"});
    std::set<std::string> integrators;
    for (const auto& r : rows) {
        integrators.insert(r.at("integrator"));
        const double measured = number(r.at("measured"));
        const double theory = number(r.at("theory"));
        INFO(r.at("integrator") << " zeta " << r.at("zeta") << ": " << measured << " against "
                                << theory);
        if (std::isinf(theory))
            CHECK(std::isinf(measured));
        else if (theory > 0.0)
            CHECK(measured == Approx(theory).epsilon(0.02));
        else
            CHECK(measured < 0.05);  // unstable at any w*dt: only the detection floor
    }
    CHECK(integrators.size() == 7);
    const auto warnings =
        load(dir + "/stiffness_warning.csv",
             {"integrator", "zeta", "warning_threshold", "measured", "relative_difference"});
    for (const auto& r : warnings) {
        const double relative = number(r.at("relative_difference"));
        INFO(r.at("integrator") << " zeta " << r.at("zeta"));
        if (std::isfinite(relative) && number(r.at("measured")) > 0.05)
            CHECK(std::abs(relative) < 0.02);
    }
    const auto energy =
        load(dir + "/energy.csv", {"integrator", "h_omega", "steps", "max_rel_energy_error",
                                   "theory", "early_window_max", "late_window_max"});
    for (const auto& r : energy) {
        CHECK(number(r.at("max_rel_energy_error")) <= 1.05 * number(r.at("theory")));
        CHECK(number(r.at("late_window_max")) <= 1.01 * number(r.at("early_window_max")));
    }
    const auto checks = load(dir + "/checks.csv",
                             {"check", "integrator", "precision", "measured", "limit", "passed"});
    CHECK(checks.size() > 20);
    for (const auto& r : checks) {
        INFO(r.at("check") << " " << r.at("integrator") << " " << r.at("precision"));
        CHECK(r.at("passed") == "yes");
    }
}

TEST_CASE("the throughput smoke run writes a row per scene and size", "[bench]") {
    const std::string dir = scratch("throughput");
    BenchOptions o = quick(dir);
    o.sizes = {1000, 3000};
    REQUIRE(run_throughput(o) == kBenchOk);
    const auto rows =
        load(dir + "/throughput.csv", {"scene", "n", "threads", "isa", "ns_per_particle_step",
                                       "ratio_vs_handwritten", "ratio_vs_probe"});
    std::set<std::string> scenes;
    std::set<std::tuple<std::string, std::string, std::string>> measured;  // scene, n, threads
    for (const auto& r : rows) {
        scenes.insert(r.at("scene"));
        measured.insert({r.at("scene"), r.at("n"), r.at("threads")});
        CHECK((r.at("threads") == "1" || r.at("threads") == "2"));
        CHECK(r.at("isa") == isa_name(active_isa()));
        CHECK(number(r.at("n")) >= 900);
        for (const char* c : {"ns_per_particle_step", "ratio_vs_handwritten", "ratio_vs_probe"}) {
            const double v = number(r.at(c));
            CHECK(std::isfinite(v));
            CHECK(v > 0.0);
        }
    }
    // Nine worlds, two sizes, one and two threads: every combination once.
    CHECK(rows.size() == 36);
    CHECK(measured.size() == 36);
    CHECK(scenes == std::set<std::string>{"gravity_only", "gravity_zero_forces",
                                          "gravity_unchecked", "fountain", "fountain_events",
                                          "tornado", "turbulence", "cloth", "collisions"});
    load(dir + "/zero_forces.csv", {"n", "threads", "ns_without", "ns_with", "ratio"});
    load(dir + "/throughput_reference.csv",
         {"scene", "n", "threads", "isa", "handwritten_ns_per_particle_step",
          "probe_ns_per_particle_step", "probe_gb_per_s"});
}

TEST_CASE("the implicit smoke run solves each cloth to the tolerance with every solver",
          "[bench][implicit]") {
    const std::string dir = scratch("implicit");
    REQUIRE(run_implicit(quick(dir)) == kBenchOk);
    const double tolerance = WorldSettings{}.cg_tolerance;
    const auto rows =
        load(dir + "/implicit.csv", {"n", "solver", "iterations", "residual", "ms_per_step"});
    std::set<std::string> solvers{"gust", "gust_2_threads", "gust_cold"};
    if (eigen_available())
        solvers.insert({"eigen_cg", "eigen_cg_assembled"});
    std::map<std::pair<std::string, std::string>, std::map<std::string, std::string>> at;
    std::set<std::string> sizes;
    for (const auto& r : rows) {
        INFO(r.at("n") << " " << r.at("solver"));
        CHECK(solvers.count(r.at("solver")) == 1);
        sizes.insert(r.at("n"));
        at[{r.at("n"), r.at("solver")}] = r;
        // Recomputed from the solution: at the tolerance (CG's own residual is a recurrence).
        CHECK(number(r.at("residual")) <= 1.05 * tolerance);
        CHECK(number(r.at("iterations")) >= 1);
        CHECK(number(r.at("ms_per_step")) > 0.0);
    }
    CHECK(sizes == std::set<std::string>{"400", "2500"});
    CHECK(rows.size() == 2 * solvers.size());
    for (const std::string& n : sizes) {
        INFO(n);
        // The same bits on two threads: the same iterations. The warm start saves some.
        CHECK(at[{n, "gust_2_threads"}].at("iterations") == at[{n, "gust"}].at("iterations"));
        CHECK(number(at[{n, "gust"}].at("iterations")) <
              number(at[{n, "gust_cold"}].at("iterations")));
    }

    const auto tolerances =
        load(dir + "/implicit_tolerance.csv",
             {"tolerance", "ms_per_step", "position_error_m", "error_from_solve_m"});
    REQUIRE(tolerances.size() == 8);
    for (const auto& r : tolerances) {
        INFO("tolerance " << r.at("tolerance"));
        const double error = number(r.at("position_error_m"));
        const double from_solve = number(r.at("error_from_solve_m"));
        CHECK(error > 0.0);
        if (number(r.at("tolerance")) == 1e-12)
            CHECK(from_solve == 0.0);  // the same run
        // At the default tolerance the solve adds a hundredth of the step's error or less.
        if (number(r.at("tolerance")) == tolerance)
            CHECK(from_solve <= 0.01 * error);
    }
}

TEST_CASE("the hand-written grid finds every pair within reach and keeps the balls apart",
          "[bench]") {
    // 1000 balls at random in a 1 m box, on one thread and on two: the grid's pairs are those a
    // search of all n^2 / 2 finds, and after a second of gravity no ball is outside the box or
    // deeper than 15% of a diameter in another (a reference, not warm-started: its crushed
    // pile overlaps by 10%).
    for (const unsigned threads : {1u, 2u}) {
        std::unique_ptr<ThreadPool> pool;
        if (threads > 1)
            pool = std::make_unique<ThreadPool>(threads);
        SoaState s;
        s.resize(1000);
        std::mt19937 random(7);
        std::uniform_real_distribution<float> at(0.1f, 0.9f);
        for (std::size_t i = 0; i < s.size(); ++i)
            s.x[i] = at(random), s.y[i] = at(random), s.z[i] = at(random);
        BallBox box;
        box.low = {0.0f, 0.0f, 0.0f};
        box.high = {1.0f, 1.0f, 1.0f};
        box.radius = 0.03f;
        box.restitution = 0.3f;
        box.friction = 0.5f;
        const float h = 1.0f / 240.0f;
        const Vec3<float> g{0.0f, -9.81f, 0.0f};
        const SoaState before = s;
        handwritten().collisions_step(s, box, h, g, pool.get());
        std::size_t found = 0;
        for (const auto& slab : box.slabs)
            found += slab.size();
        // The pairs are of the positions after the step's gravity and walls: redo those.
        SoaState moved = before;
        BallBox lone = box;
        lone.iterations = 0;
        lone.inv_cell = 0.0f;
        handwritten().collisions_step(moved, lone, h, g, nullptr);
        const float reach = 2.0f * 0.03f * 1.05f;
        std::size_t brute = 0;
        for (std::size_t i = 0; i < moved.size(); ++i) {
            for (std::size_t j = i + 1; j < moved.size(); ++j) {
                const float dx = moved.x[j] - moved.x[i], dy = moved.y[j] - moved.y[i];
                const float dz = moved.z[j] - moved.z[i];
                brute += dx * dx + dy * dy + dz * dz < reach * reach ? 1 : 0;
            }
        }
        CHECK(brute > 100);
        CHECK(found == brute);

        for (int step = 1; step < 240; ++step)
            handwritten().collisions_step(s, box, h, g, pool.get());
        float deepest = 0.0f;
        for (std::size_t i = 0; i < s.size(); ++i) {
            CHECK(s.y[i] >= 0.03f - 1e-6f);
            CHECK((s.x[i] >= 0.03f - 1e-6f && s.x[i] <= 0.97f + 1e-6f));
            for (std::size_t j = i + 1; j < s.size(); ++j) {
                const float dx = s.x[j] - s.x[i], dy = s.y[j] - s.y[i], dz = s.z[j] - s.z[i];
                deepest = std::max(deepest, 0.06f - std::sqrt(dx * dx + dy * dy + dz * dz));
            }
        }
        CHECK(deepest < 0.15f * 0.06f);  // without its sweeps: 0.06, the balls pass through
    }
}

}  // namespace gust::bench
