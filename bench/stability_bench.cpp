#include "bench/stability_bench.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "bench/csv_writer.h"
#include "bench/stopwatch.h"
#include "engine/core/hash.h"
#include "gust/scene_loader.h"
#include "gust/step_plan.h"
#include "gust/world.h"

namespace gust::bench {
namespace {

constexpr Integrator kIntegrators[] = {
    Integrator::Euler,  Integrator::SymplecticEuler, Integrator::Midpoint,     Integrator::Rk4,
    Integrator::Verlet, Integrator::Boris,           Integrator::ImplicitEuler};
constexpr double kZetas[] = {0.0, 0.1, 0.5, 1.0};

constexpr double kRest = 1.0;         // m, rest length of the test spring
constexpr double kStretch = 1e-6;     // m, initial stretch of the bisection runs
constexpr double kLinearRange = 1e5;  // amplitudes beyond 1e5 x kStretch (0.1 m) count as
                                      // unstable: far above the transient growth of a stable
                                      // but non-normal step (critical damping), far below r
constexpr double kCap = 1e4;          // largest w*dt tried; stable there reads as infinite
constexpr double kGrowth = 1e-4;      // late amplitude above early by this much: unstable
constexpr double kBisection = 1e-5;   // relative width at which the bisection stops

std::string fmt(const char* f, double v) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, f, v);
    return buffer;
}

/// A particle of 1 kg hanging from a pinned anchor on a spring of k_s = 1 N/m (w = 1 rad/s),
/// k_d = 2 zeta, stretched by `stretch` along x; dt = w*dt.
WorldDesc oscillator(Integrator integrator, double zeta, double h_omega, double stretch) {
    WorldDesc d;
    d.settings.dt = h_omega;
    d.settings.integrator = integrator;
    ParticleDesc anchor;
    anchor.pinned = true;
    ParticleDesc bob;
    bob.position = {kRest + stretch, 0.0, 0.0};
    bob.mass = 1.0;
    d.particles = {anchor, bob};
    d.springs = {SpringDesc{0, 1, 1.0, 2.0 * zeta, kRest}};
    return d;
}

/// Whether a run at w*dt = h stays stable (see stability_bench.h for the criterion). The run
/// is `base` steps, or more where that is needed to cover kPeriods oscillation periods (each
/// quarter must see the peaks of a neutral oscillation), up to `cap` steps.
bool stable(Integrator integrator, double zeta, double h, std::uint64_t base, std::uint64_t cap) {
    constexpr double kPeriods = 50.0;
    const std::uint64_t steps = std::clamp<std::uint64_t>(
        std::uint64_t(std::ceil(kPeriods * 2.0 * std::numbers::pi / h)), base, cap);
    World<double> world = World<double>::create(oscillator(integrator, zeta, h, kStretch)).value();
    const ParticleStore<double>& p = world.particles();
    const std::uint64_t quarter = std::max<std::uint64_t>(1, steps / 4);
    double early = 0.0, late = 0.0;
    for (std::uint64_t n = 1; n <= steps; ++n) {
        if (world.step() == StepStatus::NonFinite)
            return false;
        const double d = p.x[1] - kRest;
        const double v = p.vx[1];
        const double amplitude = std::sqrt(d * d + v * v);
        if (!(amplitude < kLinearRange * kStretch))
            return false;
        if (n <= quarter)
            early = std::max(early, amplitude);
        else if (n > steps - quarter)
            late = std::max(late, amplitude);
    }
    return late <= early * (1.0 + kGrowth);
}

/// The largest stable w*dt: walk up from 1e-3 by factors of 1.5, then bisect the boundary.
double measured_limit(Integrator integrator, double zeta, std::uint64_t base, std::uint64_t cap) {
    double lo = 0.0, hi = 1e-3;
    if (stable(integrator, zeta, hi, base, cap)) {
        while (true) {
            lo = hi;
            hi *= 1.5;
            if (hi > kCap)
                return kInfinity;
            if (!stable(integrator, zeta, hi, base, cap))
                break;
        }
    }
    while (hi - lo > kBisection * hi) {
        const double mid = 0.5 * (lo + hi);
        (stable(integrator, zeta, mid, base, cap) ? lo : hi) = mid;
    }
    return lo;
}

/// The closed forms of the issue where it gives one; else the amplification-matrix limit.
double theory(Integrator integrator, double zeta) {
    switch (integrator) {
        case Integrator::SymplecticEuler:
            return 2.0 * (std::sqrt(1.0 + zeta * zeta) - zeta);
        case Integrator::Euler:
            return 2.0 * zeta;
        case Integrator::Verlet:
            if (zeta == 0.0)
                return 2.0;
            break;
        case Integrator::Rk4:
            if (zeta == 0.0)
                return 2.0 * std::numbers::sqrt2;
            break;
        case Integrator::ImplicitEuler:
            return kInfinity;
        default:
            break;
    }
    return stability_limit(integrator, zeta);
}

// --- The loader's warning -----------------------------------------------------------------

std::string oscillator_scene(Integrator integrator, double zeta, double h) {
    std::ostringstream s;
    s << "[simulation]\ndt = " << fmt("%.17g", h) << "\nintegrator = \""
      << integrator_name(integrator) << "\"\n\n"
      << "[[particles]]\nposition = [0.0, 0.0, 0.0]\npinned = true\n\n"
      << "[[particles]]\nposition = [" << fmt("%.17g", kRest + 0.01)
      << ", 0.0, 0.0]\nmass = 1.0\n\n"
      << "[[springs]]\na = 0\nb = 1\nstiffness = 1.0\ndamping = " << fmt("%.17g", 2.0 * zeta)
      << "\nrest_length = " << fmt("%.17g", kRest) << "\n";
    return s.str();
}

/// 1 when the loader warns about the spring at w*dt = h, 0 when not, -1 when it rejects the
/// generated scene (printed: a bug in this benchmark or the loader).
int warns(Integrator integrator, double zeta, double h) {
    const scene::LoadResult r =
        scene::parse_scene(oscillator_scene(integrator, zeta, h), "stability_oscillator.toml");
    if (!r) {
        for (const scene::Diagnostic& d : r.errors)
            std::fprintf(stderr, "%s\n", d.to_string().c_str());
        return -1;
    }
    return r.scene->warnings.empty() ? 0 : 1;
}

/// The smallest w*dt at which the loader warns (0: at any; inf: never up to kCap); NaN when
/// the loader rejected the scene.
double warning_threshold(Integrator integrator, double zeta) {
    double lo = 0.0, hi = 1e-6;
    int w = warns(integrator, zeta, hi);
    if (w < 0)
        return std::nan("");
    if (w == 1)
        return 0.0;
    while (true) {
        lo = hi;
        hi *= 1.5;
        if (hi > kCap)
            return kInfinity;
        w = warns(integrator, zeta, hi);
        if (w < 0)
            return std::nan("");
        if (w == 1)
            break;
    }
    while (hi - lo > kBisection * hi) {
        const double mid = 0.5 * (lo + hi);
        w = warns(integrator, zeta, mid);
        if (w < 0)
            return std::nan("");
        (w == 1 ? hi : lo) = mid;
    }
    return hi;
}

// --- Stress tests -----------------------------------------------------------------------------

struct Check {
    std::string check;
    std::string integrator;
    std::string precision;
    double measured = 0.0;
    double limit = 0.0;
    bool passed = false;
};

template <typename T>
constexpr const char* precision_of() {
    return sizeof(T) == sizeof(float) ? "float" : "double";
}

/// A vertical chain of n particles hanging from a pinned top, masses alternating 1 kg and
/// 1e-6 kg, springs of 1e4 N/m (w*dt ~ 1.7e3 on the light ones at dt = 1/60 s).
WorldDesc stiff_chain() {
    WorldDesc d;
    d.settings.dt = 1.0 / 60.0;
    d.settings.integrator = Integrator::ImplicitEuler;
    constexpr int kCount = 24;
    for (int i = 0; i < kCount; ++i) {
        ParticleDesc p;
        p.position = {0.0, 2.0 - 0.1 * i, 0.0};
        p.mass = i % 2 == 0 ? 1.0 : 1e-6;
        p.pinned = i == 0;
        d.particles.push_back(p);
        if (i > 0)
            d.springs.push_back({std::uint32_t(i - 1), std::uint32_t(i), 1e4, 0.0, 0.1});
    }
    d.forces = {GravityDesc{{0.0, -9.81, 0.0}}};
    return d;
}

/// A 16 x 16 cloth with structural and shear springs, masses log-uniform in [1e-3, 1e3] kg
/// (ratio 1:1e6), two corners pinned, in gravity.
WorldDesc stiff_cloth() {
    WorldDesc d;
    d.settings.dt = 1.0 / 60.0;
    d.settings.integrator = Integrator::ImplicitEuler;
    constexpr int kSide = 16;
    constexpr double kSpacing = 0.1;
    for (int j = 0; j < kSide; ++j) {
        for (int i = 0; i < kSide; ++i) {
            ParticleDesc p;
            p.position = {kSpacing * i, 1.0, kSpacing * j};
            const std::uint64_t index = std::uint64_t(j * kSide + i);
            p.mass = std::pow(10.0, -3.0 + 6.0 * unit_double(counter_hash(5, 0, index, 0)));
            if (index == 0)
                p.mass = 1e-3;  // the extremes are present, whatever the draws
            if (index == 1)
                p.mass = 1e3;
            p.pinned = j == 0 && (i == 0 || i == kSide - 1);
            d.particles.push_back(p);
        }
    }
    auto at = [](int i, int j) { return std::uint32_t(j * kSide + i); };
    for (int j = 0; j < kSide; ++j) {
        for (int i = 0; i < kSide; ++i) {
            if (i + 1 < kSide)
                d.springs.push_back({at(i, j), at(i + 1, j), 1e3, 0.5, -1.0});
            if (j + 1 < kSide)
                d.springs.push_back({at(i, j), at(i, j + 1), 1e3, 0.5, -1.0});
            if (i + 1 < kSide && j + 1 < kSide) {
                d.springs.push_back({at(i, j), at(i + 1, j + 1), 1e3, 0.5, -1.0});
                d.springs.push_back({at(i + 1, j), at(i, j + 1), 1e3, 0.5, -1.0});
            }
        }
    }
    d.forces = {GravityDesc{{0.0, -9.81, 0.0}}};
    return d;
}

/// Finite throughout, and the total energy never rises by more than 1e-9 of its scale.
template <typename T>
void check_implicit(const std::string& name, const WorldDesc& desc, std::uint64_t steps,
                    std::vector<Check>& out) {
    World<T> world = World<T>::create(desc).value();
    double previous = world.energy().total();
    double scale = std::abs(world.energy().kinetic) + std::abs(world.energy().potential);
    double worst_rise = 0.0;
    std::uint64_t completed = 0;
    for (; completed < steps; ++completed) {
        if (world.step() == StepStatus::NonFinite)
            break;
        const Energy e = world.energy();
        worst_rise = std::max(worst_rise, e.total() - previous);
        scale = std::max(scale, std::abs(e.kinetic) + std::abs(e.potential));
        previous = e.total();
    }
    const char* p = precision_of<T>();
    out.push_back({name + "_finite_steps", "implicit_euler", p, double(completed), double(steps),
                   completed == steps});
    const double rise = worst_rise / scale;
    out.push_back({name + "_max_energy_rise", "implicit_euler", p, rise, 1e-9, rise <= 1e-9});
}

/// 10 000 particles (1000 in quick mode) at up to 1000 m/s in the box |x|, |y|, |z| <= 1:
/// the count that ever ends a step outside a wall by more than the contact distance.
template <typename T>
void check_box(Integrator integrator, std::uint32_t count, std::uint64_t steps,
               std::vector<Check>& out) {
    WorldDesc d;
    d.settings.dt = 1.0 / 240.0;
    d.settings.integrator = integrator;
    d.settings.max_particles = count;
    d.forces = {GravityDesc{{0.0, -9.81, 0.0}}};
    for (int axis = 0; axis < 3; ++axis) {
        for (double side : {-1.0, 1.0}) {
            Vec3d n;
            (axis == 0 ? n.x : axis == 1 ? n.y : n.z) = -side;  // pointing inwards
            d.planes.push_back(PlaneDesc{-1.0 * n, n, 0.9, 0.2});
        }
    }
    EmitterDesc e;
    e.shape = EmitterShape::Box;
    e.half_extents = {0.9, 0.9, 0.9};
    e.spread = std::numbers::pi;
    e.speed = {0.0, 1000.0};
    e.bursts = {Burst{0.0, count}};
    d.emitters = {e};
    World<T> world = World<T>::create(d).value();
    const T tolerance = T(d.settings.contact_distance) + T(8) * std::numeric_limits<T>::epsilon();
    std::vector<bool> escaped(count, false);
    bool finite = true;
    for (std::uint64_t n = 0; n < steps && finite; ++n) {
        finite = world.step() != StepStatus::NonFinite;
        const ParticleStore<T>& p = world.particles();
        for (std::size_t i = 0; i < p.size(); ++i) {
            const T worst = std::max({std::abs(p.x[i]), std::abs(p.y[i]), std::abs(p.z[i])});
            if (worst > T(1) + tolerance)
                escaped[p.id[i]] = true;
        }
    }
    const double lost = double(std::count(escaped.begin(), escaped.end(), true));
    out.push_back({"box_1000_m_per_s_escaped", std::string(integrator_name(integrator)),
                   precision_of<T>(), lost, 0.0, finite && lost == 0.0});
}

/// An undamped spring past the integrator's limit (1.5 times it, or w*dt = 0.5 where every
/// step is unstable): the step that goes non-finite must say so, and no step may return Ok
/// with a non-finite state. (Barely past the limit the spring swings through its anchor,
/// where the force law is not linear, and the growth can stop short of overflow.)
template <typename T>
void check_past_limit(Integrator integrator, std::vector<Check>& out) {
    const double limit = theory(integrator, 0.0);
    World<T> world =
        World<T>::create(oscillator(integrator, 0.0, limit > 0.0 ? 1.5 * limit : 0.5, 0.01))
            .value();
    constexpr std::uint64_t kMaxSteps = 1000000;
    bool reported = false, silent_nan = false;
    for (std::uint64_t n = 0; n < kMaxSteps && !reported && !silent_nan; ++n) {
        if (world.step() == StepStatus::NonFinite) {
            const Failure& f = world.failure();
            reported = !f.quantity.empty() && f.particle_id == 1 && f.step == world.steps();
            break;
        }
        const ParticleStore<T>& p = world.particles();
        for (std::size_t i = 0; i < p.size(); ++i) {
            silent_nan |=
                !(std::isfinite(p.x[i]) && std::isfinite(p.y[i]) && std::isfinite(p.z[i]) &&
                  std::isfinite(p.vx[i]) && std::isfinite(p.vy[i]) && std::isfinite(p.vz[i]));
        }
    }
    out.push_back({"past_limit_reported_at_step", std::string(integrator_name(integrator)),
                   precision_of<T>(), double(world.steps()), double(kMaxSteps),
                   reported && !silent_nan});
}

bool write_text(const std::filesystem::path& path, const std::string& text) {
    std::ofstream s(path);
    s << text;
    s.close();
    if (!s)
        std::fprintf(stderr, "gust bench: error: cannot write '%s'\n", path.c_str());
    return bool(s);
}

}  // namespace

int run_stability(const BenchOptions& o) {
    std::string error;
    if (!make_directories(o.out_dir, error)) {
        std::fprintf(stderr, "gust bench: error: %s\n", error.c_str());
        return kBenchIoFailure;
    }
    const std::filesystem::path dir(o.out_dir);
    Stopwatch total;
    auto progress = [&](const char* what) {
        if (o.verbose) {
            std::printf("gust bench stability: %-24s done (%.1f s)\n", what, total.seconds());
            std::fflush(stdout);
        }
    };
    std::ostringstream md;
    md << "# gust bench stability: summary\n\n";

    // 1. Stability limits.
    const std::uint64_t steps = o.quick ? 4000 : 20000;
    const std::uint64_t step_cap = o.quick ? 200000 : 2000000;
    CsvWriter limits((dir / "stability.csv").string(),
                     {"integrator", "zeta", "measured", "theory"});
    CsvWriter warning(
        (dir / "stiffness_warning.csv").string(),
        {"integrator", "zeta", "warning_threshold", "measured", "relative_difference"});
    if (!limits.ok() || !warning.ok()) {
        std::fprintf(stderr, "gust bench: error: %s\n",
                     (limits.ok() ? warning : limits).error().c_str());
        return kBenchIoFailure;
    }
    md << "## Largest stable w*dt (spring, damping ratio zeta; runs of " << steps << " to "
       << step_cap
       << " steps)\n\n| integrator | zeta | measured | theory | measured/theory - 1 | "
          "stability_limit() | within 2% |\n|---|---|---|---|---|---|---|\n";
    std::vector<std::pair<Integrator, double>> cases;
    for (Integrator integ : kIntegrators) {
        for (double zeta : kZetas) {
            if (o.quick && zeta != 0.0 && zeta != 0.5)
                continue;
            cases.emplace_back(integ, zeta);
        }
    }
    std::vector<double> measured_limits;
    for (const auto& [integ, zeta] : cases) {
        const double measured = measured_limit(integ, zeta, steps, step_cap);
        const double expected = theory(integ, zeta);
        const double library = stability_limit(integ, zeta);
        measured_limits.push_back(measured);
        limits.row({integrator_name(integ), zeta, measured, expected});
        std::string relative = "-", within;
        if (std::isinf(expected)) {
            within = std::isinf(measured) ? "yes" : "no";
        } else if (expected == 0.0) {
            // Unstable at every w*dt: the run detects growth only above its resolution, so
            // the measured value is that resolution, not a limit.
            within = "n/a (theory 0)";
            relative = "detection floor";
        } else {
            const double r = measured / expected - 1.0;
            relative = fmt("%+.2e", r);
            within = std::abs(r) <= 0.02 ? "yes" : "no";
        }
        md << "| " << integrator_name(integ) << " | " << zeta << " | " << fmt("%.6g", measured)
           << " | " << fmt("%.6g", expected) << " | " << relative << " | " << fmt("%.6g", library)
           << " | " << within << " |\n";
    }
    progress("stability limits");

    // 2. The loader's warning against the measured limits.
    md << "\n## The loader's stiffness warning against the measured limits\n\n"
          "| integrator | zeta | warns from w*dt | measured limit | warning/measured - 1 |\n"
          "|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < cases.size(); ++k) {
        const auto [integ, zeta] = cases[k];
        const double threshold = warning_threshold(integ, zeta);
        const double measured = measured_limits[k];
        double relative = std::nan("");
        if (std::isfinite(threshold) && std::isfinite(measured) && measured > 0.0)
            relative = threshold / measured - 1.0;
        else if (threshold == measured)
            relative = 0.0;
        warning.row({integrator_name(integ), zeta, threshold, measured, relative});
        std::string compared = std::isnan(relative) ? std::string("-") : fmt("%+.2e", relative);
        if (threshold == 0.0 && theory(integ, zeta) == 0.0)
            compared = "warns at any w*dt: unstable at any (theory 0)";
        md << "| " << integrator_name(integ) << " | " << zeta << " | " << fmt("%.6g", threshold)
           << " | " << fmt("%.6g", measured) << " | " << compared << " |\n";
    }
    progress("stiffness warning");

    // 3. Verlet's energy over 1e6 steps.
    CsvWriter energy((dir / "energy.csv").string(),
                     {"integrator", "h_omega", "steps", "max_rel_energy_error", "theory",
                      "early_window_max", "late_window_max"});
    if (!energy.ok()) {
        std::fprintf(stderr, "gust bench: error: %s\n", energy.error().c_str());
        return kBenchIoFailure;
    }
    const std::uint64_t energy_steps = o.quick ? 10000 : 1000000;
    md << "\n## Velocity Verlet's energy over " << energy_steps
       << " steps\n\n| h w | max abs(dE/E) | (h w)^2/4 | ratio | first tenth | last tenth |\n"
          "|---|---|---|---|---|---|\n";
    for (double hw : {0.05, 0.1, 0.3, 0.7, 1.3}) {
        World<double> world =
            World<double>::create(oscillator(Integrator::Verlet, 0.0, hw, 0.01)).value();
        const double e0 = world.energy().total();
        const std::uint64_t window = energy_steps / 10;
        double worst = 0.0, early = 0.0, late = 0.0;
        for (std::uint64_t n = 1; n <= energy_steps; ++n) {
            if (world.step() == StepStatus::NonFinite) {
                worst = early = late = kInfinity;
                break;
            }
            const double rel = std::abs(world.energy().total() - e0) / e0;
            worst = std::max(worst, rel);
            if (n <= window)
                early = std::max(early, rel);
            if (n > energy_steps - window)
                late = std::max(late, rel);
        }
        const double expected = hw * hw / 4.0;
        energy.row({"verlet", hw, std::uint64_t(energy_steps), worst, expected, early, late});
        md << "| " << hw << " | " << fmt("%.6e", worst) << " | " << fmt("%.6e", expected) << " | "
           << fmt("%.4f", worst / expected) << " | " << fmt("%.6e", early) << " | "
           << fmt("%.6e", late) << " |\n";
    }
    progress("verlet energy");

    // 4. Stress checks.
    std::vector<Check> checks;
    const std::uint64_t implicit_steps = o.quick ? 60 : 600;
    check_implicit<double>("stiff_chain", stiff_chain(), implicit_steps, checks);
    check_implicit<float>("stiff_chain", stiff_chain(), implicit_steps, checks);
    check_implicit<double>("stiff_cloth", stiff_cloth(), implicit_steps, checks);
    check_implicit<float>("stiff_cloth", stiff_cloth(), implicit_steps, checks);
    progress("stiff chain and cloth");
    const std::uint32_t box_count = o.quick ? 1000 : 10000;
    const std::uint64_t box_steps = o.quick ? 24 : 240;
    for (Integrator integ : kIntegrators) {
        check_box<double>(integ, box_count, box_steps, checks);
        check_box<float>(integ, box_count, box_steps, checks);
    }
    progress("box at 1000 m/s");
    for (Integrator integ : kIntegrators) {
        if (integ == Integrator::ImplicitEuler)
            continue;
        check_past_limit<double>(integ, checks);
        check_past_limit<float>(integ, checks);
    }
    progress("past the limit");

    CsvWriter check_csv((dir / "checks.csv").string(),
                        {"check", "integrator", "precision", "measured", "limit", "passed"});
    if (!check_csv.ok()) {
        std::fprintf(stderr, "gust bench: error: %s\n", check_csv.error().c_str());
        return kBenchIoFailure;
    }
    md << "\n## Stress checks\n\n| check | integrator | precision | measured | limit | passed "
          "|\n|---|---|---|---|---|---|\n";
    for (const Check& c : checks) {
        check_csv.row(
            {c.check, c.integrator, c.precision, c.measured, c.limit, c.passed ? "yes" : "no"});
        md << "| " << c.check << " | " << c.integrator << " | " << c.precision << " | "
           << fmt("%.6g", c.measured) << " | " << fmt("%.6g", c.limit) << " | "
           << (c.passed ? "yes" : "**no**") << " |\n";
    }

    for (CsvWriter* w : {&limits, &warning, &energy, &check_csv}) {
        if (!w->commit()) {
            std::fprintf(stderr, "gust bench: error: %s\n", w->error().c_str());
            return kBenchIoFailure;
        }
    }
    if (!write_text(dir / "stability_summary.md", md.str()))
        return kBenchIoFailure;
    if (o.verbose)
        std::printf("\n%s\ngust bench stability: wrote %s (%.1f s)\n", md.str().c_str(),
                    o.out_dir.c_str(), total.seconds());
    return kBenchOk;
}

}  // namespace gust::bench
