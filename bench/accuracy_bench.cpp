#include "bench/accuracy_bench.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bench/accuracy_problem.h"
#include "bench/csv_writer.h"
#include "bench/gnuplot.h"
#include "bench/method_run.h"
#include "bench/odeint_methods.h"
#include "bench/stopwatch.h"
#include "bench/work_precision.h"

namespace gust::bench {
namespace {

constexpr Integrator kGustIntegrators[] = {
    Integrator::Euler,  Integrator::SymplecticEuler, Integrator::Midpoint,     Integrator::Rk4,
    Integrator::Verlet, Integrator::Boris,           Integrator::ImplicitEuler};

constexpr Precision kPrecisions[] = {Precision::Double, Precision::Float};

/// Errors at or below this are rounding, not the scheme: left out of the order fits (double).
constexpr double kOrderFloor = 1e-10;
/// The order fit uses the finest runs above the floor, at most this many.
constexpr std::size_t kOrderPoints = 4;

/// The target errors of the summary.
constexpr double kTargets[] = {1e-3, 1e-6, 1e-9};

/// dt = 1/30 s halved down to 1/3840 s (down to 1/240 s in quick mode).
std::vector<double> step_sizes(bool quick) {
    std::vector<double> out;
    const int halvings = quick ? 3 : 7;
    for (int k = 0; k <= halvings; ++k)
        out.push_back(1.0 / (30.0 * double(1 << k)));
    return out;
}

/// Tolerances of the adaptive odeint stepper (float cannot go as low as double).
std::vector<double> tolerances(Precision precision, bool quick) {
    if (quick)
        return {1e-3, 1e-5};
    if (precision == Precision::Float)
        return {1e-2, 1e-3, 1e-4, 1e-5};
    return {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12};
}

/// The nominal order of a method named as in the CSV; 0 where it has none (adaptive).
int nominal_order(const std::string& method) {
    static const std::map<std::string, int> kOdeint = {{"odeint:euler", 1},
                                                       {"odeint:runge_kutta4", 4},
                                                       {"odeint:runge_kutta_dopri5", 5},
                                                       {"odeint:velocity_verlet", 2},
                                                       {"odeint:symplectic_euler", 1},
                                                       {"odeint:symplectic_rkn_sb3a_mclachlan", 4}};
    if (const auto it = kOdeint.find(method); it != kOdeint.end())
        return it->second;
    if (const auto integ = parse_integrator(method))
        return integrator_order(*integ);
    return 0;
}

/// Each gust integrator's odeint counterpart: the same scheme (none for the others).
const std::vector<std::pair<std::string, std::string>>& counterparts() {
    static const std::vector<std::pair<std::string, std::string>> kPairs = {
        {"euler", "odeint:euler"},
        {"symplectic_euler", "odeint:symplectic_euler"},
        {"rk4", "odeint:runge_kutta4"},
        {"verlet", "odeint:velocity_verlet"}};
    return kPairs;
}

std::string format(const char* fmt, double value) {
    if (std::isnan(value))
        return "-";
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, fmt, value);
    return buffer;
}

const WorkCurve* find_curve(const std::vector<WorkCurve>& curves, const std::string& problem,
                            const std::string& method, const std::string& precision) {
    for (const WorkCurve& c : curves) {
        if (c.problem == problem && c.method == method && c.precision == precision)
            return &c;
    }
    return nullptr;
}

std::string summary(const std::vector<WorkCurve>& curves,
                    const std::vector<std::unique_ptr<AccuracyProblem>>& problems, int repeats,
                    std::size_t batch) {
    std::ostringstream out;
    out << "# gust bench accuracy: summary\n\n"
        << "Every problem is a batch of " << batch
        << " particles (the spring problems: as many as pairs allow) with different initial "
           "conditions. Times are wall seconds per simulated second, the median of "
        << repeats << " timed run(s) after a warm-up.\n\nError measures:\n\n";
    for (const auto& p : problems)
        out << "- " << p->name() << ": " << p->error_meaning() << "\n";

    // The methods that appear, in CSV order.
    std::vector<std::string> methods;
    for (const WorkCurve& c : curves) {
        if (std::find(methods.begin(), methods.end(), c.method) == methods.end())
            methods.push_back(c.method);
    }

    out << "\n## Observed order (double)\n\nThe least-squares slope of log(error) against "
           "log(dt) over the finest "
        << kOrderPoints << " runs with error above " << format("%.0e", kOrderFloor)
        << " (below it rounding sets the error; `-`: fewer than two such runs, exact or "
           "not applicable). Nominal order in brackets.\n\n| problem |";
    std::vector<std::string> ordered;
    for (const std::string& m : methods) {
        if (nominal_order(m) > 0)
            ordered.push_back(m);
    }
    for (const std::string& m : ordered)
        out << " " << m << " (" << nominal_order(m) << ") |";
    out << "\n|---|";
    for (std::size_t i = 0; i < ordered.size(); ++i)
        out << "---|";
    out << "\n";
    for (const auto& p : problems) {
        out << "| " << p->name() << " |";
        for (const std::string& m : ordered) {
            const WorkCurve* c = find_curve(curves, std::string(p->name()), m, "double");
            out << " " << (c ? format("%.2f", observed_order(*c, kOrderFloor, kOrderPoints)) : "")
                << " |";
        }
        out << "\n";
    }

    out << "\n## Fastest method at a target error (double)\n\nThe method with the least time "
           "per simulated second whose error reaches the target (log-log interpolation "
           "between runs; `<=` where its coarsest run is already below the target).\n\n"
           "| problem |";
    for (double t : kTargets)
        out << " error " << format("%.0e", t) << " |";
    out << "\n|---|---|---|---|\n";
    for (const auto& p : problems) {
        out << "| " << p->name() << " |";
        for (double target : kTargets) {
            std::string best_method;
            double best = std::numeric_limits<double>::infinity();
            bool best_bound = false;
            for (const WorkCurve& c : curves) {
                if (c.problem != p->name() || c.precision != "double")
                    continue;
                bool bound = false;
                const double s = seconds_at_error(c, target, &bound);
                if (std::isfinite(s) && s < best) {
                    best = s, best_method = c.method, best_bound = bound;
                }
            }
            if (best_method.empty())
                out << " none reaches it |";
            else
                out << " " << best_method << " " << (best_bound ? "<= " : "")
                    << format("%.3g", best) << " s |";
        }
        out << "\n";
    }

    out << "\n## gust against its odeint counterpart at equal error (double)\n\nTime of the gust "
           "integrator divided by the time of the odeint stepper of the same scheme, at the "
           "same error (the issue's target: at most 0.5). `-`: one of the two does not reach "
           "the error, or the pair does not apply (walls, or velocity-dependent forces for "
           "the symplectic steppers). midpoint, boris and implicit_euler have no counterpart "
           "among the odeint steppers measured.\n\n| problem | gust / odeint |";
    for (double t : kTargets)
        out << " at " << format("%.0e", t) << " |";
    out << " at equal dt (median) |\n|---|---|---|---|---|---|\n";
    for (const auto& p : problems) {
        for (const auto& [gust, odeint] : counterparts()) {
            const WorkCurve* a = find_curve(curves, std::string(p->name()), gust, "double");
            const WorkCurve* b = find_curve(curves, std::string(p->name()), odeint, "double");
            if (a == nullptr || b == nullptr)
                continue;
            out << "| " << p->name() << " | " << gust << " / " << odeint << " |";
            for (double target : kTargets) {
                const double ta = seconds_at_error(*a, target);
                const double tb = seconds_at_error(*b, target);
                out << " " << format("%.2f", ta / tb) << " |";
            }
            std::vector<double> ratios;
            for (std::size_t i = 0; i < a->points.size() && i < b->points.size(); ++i) {
                if (a->points[i].dt == b->points[i].dt)
                    ratios.push_back(a->points[i].seconds / b->points[i].seconds);
            }
            out << " " << (ratios.empty() ? "-" : format("%.2f", median(ratios))) << " |\n";
        }
    }

    out << "\n## Smallest error reached in float\n\n| problem |";
    std::vector<std::string> float_methods;
    for (const std::string& m : methods) {
        if (m.rfind("odeint:", 0) != 0)
            float_methods.push_back(m);
    }
    for (const std::string& m : float_methods)
        out << " " << m << " |";
    out << "\n|---|";
    for (std::size_t i = 0; i < float_methods.size(); ++i)
        out << "---|";
    out << "\n";
    for (const auto& p : problems) {
        out << "| " << p->name() << " |";
        for (const std::string& m : float_methods) {
            const WorkCurve* c = find_curve(curves, std::string(p->name()), m, "float");
            out << " " << (c ? format("%.1e", best_error(*c)) : "") << " |";
        }
        out << "\n";
    }
    return out.str();
}

/// Writes the gnuplot data and script of one problem in one precision and runs gnuplot.
/// Returns an empty string on success, else why not.
std::string plot(const std::filesystem::path& dir, const std::vector<WorkCurve>& curves,
                 const AccuracyProblem& problem, const std::string& precision) {
    namespace fs = std::filesystem;
    const std::string stem = "work_precision_" + std::string(problem.name()) +
                             (precision == "double" ? "" : "_" + precision);
    const fs::path plots = dir / "plots";
    std::string error;
    if (!make_directories(plots.string(), error))
        return error;
    const fs::path data = plots / (stem + ".dat");
    const fs::path script = plots / (stem + ".gp");
    std::ofstream d(data);
    std::vector<std::pair<std::string, bool>> blocks;  // method, is odeint
    for (const WorkCurve& c : curves) {
        if (c.problem != problem.name() || c.precision != precision)
            continue;
        std::ostringstream block;
        int points = 0;
        for (const WorkPoint& p : c.points) {
            if (std::isfinite(p.error) && p.error > 0.0 && p.seconds > 0.0) {
                block << format("%.9g", p.dt) << " " << format("%.9g", p.error) << " "
                      << format("%.9g", p.seconds) << "\n";
                ++points;
            }
        }
        if (points == 0)
            continue;
        d << "# " << c.method << "\n" << block.str() << "\n\n";
        blocks.emplace_back(c.method, c.method.rfind("odeint:", 0) == 0);
    }
    d.close();
    if (!d)
        return "cannot write " + data.string();
    std::ofstream s(script);
    s << "set terminal pngcairo size 1000,700 noenhanced font 'DejaVu Sans,10'\n"
      << "set output " << gnuplot_quote(fs::absolute(dir / (stem + ".png")).string()) << "\n"
      << "set logscale xy\nset format x '%.0e'\nset format y '%.0e'\nset grid\n"
      << "set key outside right top\n"
      << "set title "
      << gnuplot_quote(std::string(problem.name()) + " (" + precision + ", batch of " +
                       std::to_string(problem.desc().particles.size()) + ")")
      << "\n"
      << "set xlabel 'wall time per simulated second, s'\n"
      << "set ylabel " << gnuplot_quote("error: " + std::string(problem.error_meaning())) << "\n"
      << "plot ";
    const std::string quoted = gnuplot_quote(fs::absolute(data).string());
    for (std::size_t i = 0; i < blocks.size(); ++i) {
        s << (i == 0 ? "" : ", \\\n     ") << quoted << " index " << i
          << " using 3:2 with linespoints lw 2 pt " << (blocks[i].second ? 6 : 7) << " dt "
          << (blocks[i].second ? 2 : 1) << " title " << gnuplot_quote(blocks[i].first);
    }
    s << "\n";
    s.close();
    if (!s)
        return "cannot write " + script.string();
    if (blocks.empty())
        return {};
    return run_gnuplot(script.string());
}

}  // namespace

int run_accuracy(const BenchOptions& o) {
    std::string error;
    if (!make_directories(o.out_dir, error)) {
        std::fprintf(stderr, "gust bench: error: %s\n", error.c_str());
        return kBenchIoFailure;
    }
    const std::filesystem::path dir(o.out_dir);
    CsvWriter csv((dir / "work_precision.csv").string(),
                  {"problem", "method", "precision", "dt", "error", "seconds_per_sim_second"});
    if (!csv.ok()) {
        std::fprintf(stderr, "gust bench: error: %s\n", csv.error().c_str());
        return kBenchIoFailure;
    }
    const int repeats = o.repeats > 0 ? o.repeats : (o.quick ? 1 : 7);
    const std::size_t batch = o.batch > 0 ? o.batch : kDefaultBatch;
    auto problems = make_accuracy_problems(batch);
    if (!o.problems.empty()) {
        std::erase_if(problems, [&](const auto& p) {
            return std::find(o.problems.begin(), o.problems.end(), p->name()) == o.problems.end();
        });
    }
    const std::vector<double> dts = step_sizes(o.quick);
    if (o.verbose && !odeint_available()) {
        std::printf("gust bench accuracy: built without Boost.Odeint: no odeint:* rows\n");
    }
    Stopwatch total;
    std::vector<WorkCurve> curves;

    // The median of `repeats` timed runs after one warm-up, in seconds per simulated second.
    auto timed = [&](auto&& run_once, double duration) {
        if (repeats > 1)
            run_once();
        std::vector<double> samples;
        for (int r = 0; r < repeats; ++r)
            samples.push_back(run_once().seconds);
        return median(samples) / duration;
    };

    for (const auto& problem : problems) {
        const WorldDesc desc = problem->desc();
        const double duration = problem->duration();
        const std::string name(problem->name());
        for (Precision precision : kPrecisions) {
            const std::string pname(precision_name(precision));
            for (Integrator integ : kGustIntegrators) {
                WorkCurve curve{name, std::string(integrator_name(integ)), pname, {}};
                for (double dt : dts) {
                    const MethodRun measured =
                        run_gust(*problem, desc, integ, precision, dt, RunMode::Error);
                    const double seconds = timed(
                        [&] {
                            return run_gust(*problem, desc, integ, precision, dt, RunMode::Timing);
                        },
                        duration);
                    curve.points.push_back({dt, measured.error, seconds});
                    csv.row({name, curve.method, pname, dt, measured.error, seconds});
                }
                curves.push_back(std::move(curve));
            }
            for (const std::string& method : odeint_methods(*problem)) {
                WorkCurve curve{name, "odeint:" + method, pname, {}};
                const bool adaptive = odeint_is_adaptive(method);
                for (double parameter : adaptive ? tolerances(precision, o.quick) : dts) {
                    const MethodRun measured =
                        run_odeint(*problem, method, precision, parameter, RunMode::Error);
                    const double seconds = timed(
                        [&] {
                            return run_odeint(*problem, method, precision, parameter,
                                              RunMode::Timing);
                        },
                        duration);
                    const double dt =
                        adaptive ? duration / double(std::max<std::uint64_t>(1, measured.steps))
                                 : parameter;
                    curve.points.push_back({dt, measured.error, seconds});
                    csv.row({name, curve.method, pname, dt, measured.error, seconds});
                }
                curves.push_back(std::move(curve));
            }
        }
        if (o.verbose) {
            std::printf("gust bench accuracy: %-16s done (%.1f s)\n", name.c_str(),
                        total.seconds());
            std::fflush(stdout);
        }
    }
    if (!csv.commit()) {
        std::fprintf(stderr, "gust bench: error: %s\n", csv.error().c_str());
        return kBenchIoFailure;
    }

    const std::string text = summary(curves, problems, repeats, batch);
    {
        const std::filesystem::path path = dir / "accuracy_summary.md";
        std::ofstream s(path);
        s << text;
        s.close();
        if (!s) {
            std::fprintf(stderr, "gust bench: error: cannot write '%s'\n", path.c_str());
            return kBenchIoFailure;
        }
    }
    if (o.verbose)
        std::printf("\n%s\n", text.c_str());

    if (o.plots) {
        if (find_gnuplot().empty()) {
            std::printf(
                "gust bench accuracy: gnuplot not found on PATH: plots skipped, CSV written "
                "(Debian: apt-get install gnuplot-nox)\n");
        } else {
            for (const auto& problem : problems) {
                for (Precision precision : kPrecisions) {
                    const std::string why =
                        plot(dir, curves, *problem, std::string(precision_name(precision)));
                    if (!why.empty())
                        std::fprintf(stderr, "gust bench accuracy: plot failed: %s\n", why.c_str());
                }
            }
        }
    }
    if (o.verbose)
        std::printf("gust bench accuracy: wrote %s (%.1f s)\n", csv.path().c_str(),
                    total.seconds());
    return kBenchOk;
}

}  // namespace gust::bench
