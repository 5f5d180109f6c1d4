#include "gust/step_plan.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "engine/physics/force_kinds.h"
#include "gust/isa.h"

namespace gust {
namespace {

/// Gauss-Seidel sweeps of the particles' resting contacts in a step (StepPlan).
constexpr int kContactIterations = 8;

bool is_zero(const Vec3d& v) {
    return v.x == 0.0 && v.y == 0.0 && v.z == 0.0;
}

/// How many particles an emitter can keep alive at once, at most, at step dt. A particle of
/// lifetime L is removed at the end of the step in which its age k dt reaches L, so it is
/// alive at ceil(L / dt) - 1 step ends (one more when k dt rounds below an exact L): the
/// particles alive after a step were spawned in the last L / dt + 1 steps, at most
/// rate (L + dt) + 1 of them, plus every burst. One more dt of slack covers the rounding of
/// the counts.
double emitter_population_bound(const EmitterDesc& e, double dt) {
    double bursts = 0.0;
    for (const Burst& b : e.bursts)
        bursts += b.count;
    if (e.rate == 0.0)
        return bursts;
    const double window = std::max(0.0, e.stop - e.start) + dt;
    const double life = e.lifetime.max + 2.0 * dt;
    const double span = std::min(window, life);
    return std::floor(e.rate * span) + 1.0 + bursts;
}

/// The same for a sub-emitter, from its parents' bounds (`population`, for the continuous
/// emitters). At each death of a parent it spawns `count` at once, who live their own
/// lifetime: at most `count` times the parents that die within a child's life, which is the
/// parent's bound with the child's lifetime. Impacts have no such rate (a particle may hit a
/// wall every step), so an impact sub-emitter is given `count` children per parent alive: each
/// parent one impact within a child's life. More are dropped and counted ([simulation]
/// max_particles raises the capacity).
double sub_emitter_population_bound(const WorldDesc& desc, std::size_t k,
                                    const std::vector<double>& population, double explicit_count) {
    const EmitterDesc& e = desc.emitters[k];
    double bound = e.parent ? 0.0 : double(e.count) * explicit_count;
    for (std::size_t p = 0; p < desc.emitters.size(); ++p) {
        const EmitterDesc& parent = desc.emitters[p];
        if (e.parent && e.parent->value != p)
            continue;
        if (parent.trigger != EmitterTrigger::Continuous) {
            // A sub-emitter's particles as parents (a second stage): each dies or hits once
            // within a child's life at most, if its bound is known yet (earlier emitters).
            if (p < k)
                bound += double(e.count) * population[p];
            continue;
        }
        if (e.trigger == EmitterTrigger::Impact) {
            bound += double(e.count) * population[p];
        } else {
            EmitterDesc deaths = parent;  // the parents that die within a child's life
            deaths.lifetime = e.lifetime;
            bound += double(e.count) * emitter_population_bound(deaths, desc.settings.dt);
        }
    }
    return bound;
}

// The scheme's largest stable w*h on x'' + 2 z w x' + w^2 x = 0, found from the amplification
// matrix of one step on the test system (x, v)' = A (x, v), A = [[0, 1], [-w^2, -2 z w]]:
// the step is stable while its spectral radius is <= 1. Bisection on that radius; the closed
// forms quoted in docs/physics.md (symplectic Euler 2(sqrt(1+z^2)-z), Verlet 2, RK4 2 sqrt 2,
// explicit Euler 2z) are what it returns.
struct Mat2 {
    double a, b, c, d;
};
Mat2 mul(const Mat2& p, const Mat2& q) {
    return {p.a * q.a + p.b * q.c, p.a * q.b + p.b * q.d, p.c * q.a + p.d * q.c,
            p.c * q.b + p.d * q.d};
}
Mat2 add(const Mat2& p, const Mat2& q, double s) {
    return {p.a + s * q.a, p.b + s * q.b, p.c + s * q.c, p.d + s * q.d};
}
double spectral_radius(const Mat2& m) {
    const double tr = m.a + m.d;
    const double det = m.a * m.d - m.b * m.c;
    const double disc = tr * tr / 4.0 - det;
    if (disc >= 0.0) {
        const double r = std::sqrt(disc);
        return std::max(std::abs(tr / 2.0 + r), std::abs(tr / 2.0 - r));
    }
    return std::sqrt(det);  // complex pair: |lambda|^2 = det
}

/// One step of the scheme on the oscillator with w = 1 and step h, as a matrix.
Mat2 step_matrix(Integrator integrator, double zeta, double h) {
    const Mat2 id{1, 0, 0, 1};
    const Mat2 a{0, 1, -1, -2 * zeta};
    switch (integrator) {
        case Integrator::Euler:
            return add(id, a, h);
        case Integrator::Midpoint:
            return add(id, mul(a, add(id, a, h / 2)), h);
        case Integrator::Rk4: {
            const Mat2 a2 = mul(a, a);
            const Mat2 a3 = mul(a2, a);
            const Mat2 a4 = mul(a3, a);
            Mat2 m = add(id, a, h);
            m = add(m, a2, h * h / 2);
            m = add(m, a3, h * h * h / 6);
            return add(m, a4, h * h * h * h / 24);
        }
        case Integrator::SymplecticEuler: {
            // v1 = v0 + h (-x0 - 2 z v0); x1 = x0 + h v1
            const Mat2 kick{1, 0, -h, 1 - 2 * zeta * h};
            const Mat2 drift{1, h, 0, 1};
            return mul(drift, kick);
        }
        case Integrator::Verlet:
        case Integrator::Boris:
            break;  // three state variables: see fused_step_matrix
        case Integrator::ImplicitEuler:
        case Integrator::Auto:
            break;
    }
    return id;
}

// Verlet and Boris as the fused kernels run them on a damped spring (world_fused.h), with the
// spring damping evaluated by fixed-point passes rather than solved. Verlet carries its
// acceleration from step to step, so its state is (x, v, a); Boris needs only (x, v). With
// w = 1 and c = 2 zeta:
//   verlet: v* = v + h/2 a, x1 = x + h v*, v' = v* + h/2 (-x1 - c v*), v1 = v* + h/2 (-x1 - c v'),
//           a1 = -x1 - c v'                       (the damping at the first pass's v')
//   boris:  x* = x + h/2 v, v- = v + h/2 (-x* - c v), p = v- + h/2 (-x* - c v),
//           v1 = v- + h/2 (-x* - c p), x1 = x* + h/2 v1
// The fixed-point passes converge only while zeta w h < 1, so for zeta > 0 the limit falls
// below Verlet's 2 (to 1 at zeta = 1). Damping by drag is solved exactly and keeps the limit
// at 2 for every zeta; the limit returned is the smaller, spring-damping one, which is what
// the loader's stiffness warning needs.
using Mat3 = std::array<std::array<double, 3>, 3>;

Mat3 mul3(const Mat3& p, const Mat3& q) {
    Mat3 r{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k)
                r[i][j] += p[i][k] * q[k][j];
    return r;
}

/// Spectral radius by repeated squaring: rho = lim |A^(2^k)|^(1/2^k); 60 squarings bound the
/// error of a Jordan block's polynomial growth by log(2^60) / 2^60.
double spectral_radius3(Mat3 m) {
    double log_scale = 0.0;  // log of the factor divided out of A^(2^k), over 2^k
    double weight = 1.0;
    for (int k = 0; k < 60; ++k) {
        double big = 0.0;
        for (const auto& row : m)
            for (double v : row)
                big = std::max(big, std::abs(v));
        if (big == 0.0)
            return 0.0;
        for (auto& row : m)
            for (double& v : row)
                v /= big;
        log_scale += weight * std::log(big);
        m = mul3(m, m);
        weight /= 2.0;
    }
    double big = 0.0;
    for (const auto& row : m)
        for (double v : row)
            big = std::max(big, std::abs(v));
    return std::exp(log_scale + weight * std::log(std::max(big, 1e-300)));
}

Mat3 fused_step_matrix(Integrator integrator, double zeta, double h) {
    const double c = 2.0 * zeta;
    auto step = [&](double x, double v, double a) -> std::array<double, 3> {
        if (integrator == Integrator::Verlet) {
            const double vs = v + h / 2 * a;
            const double x1 = x + h * vs;
            const double v_pass = vs + h / 2 * (-x1 - c * vs);
            const double v1 = vs + h / 2 * (-x1 - c * v_pass);
            return {x1, v1, -x1 - c * v_pass};
        }
        const double xs = x + h / 2 * v;
        const double v_minus = v + h / 2 * (-xs - c * v);
        const double predicted = v_minus + h / 2 * (-xs - c * v);  // the first kick's force
        const double v1 = v_minus + h / 2 * (-xs - c * predicted);
        return {xs + h / 2 * v1, v1, 0.0};
    };
    Mat3 m{};
    for (int j = 0; j < 3; ++j) {
        const auto col = step(j == 0, j == 1, j == 2);
        for (int i = 0; i < 3; ++i)
            m[i][j] = col[i];
    }
    return m;
}

}  // namespace

double stability_limit(Integrator integrator, double zeta) {
    if (integrator == Integrator::ImplicitEuler || integrator == Integrator::Auto) {
        return kInfinity;
    }
    // Explicit Euler (|1 + i h|^2 = 1 + h^2) and the midpoint rule (|R|^2 = 1 + h^4/4) are
    // unstable for every h when undamped; the bisection below would return the h at which the
    // growth first exceeds its tolerance instead of 0.
    if ((integrator == Integrator::Euler || integrator == Integrator::Midpoint) && zeta == 0.0)
        return 0.0;
    const double tol = 1e-12;
    const bool fused = integrator == Integrator::Verlet || integrator == Integrator::Boris;
    auto stable = [&](double h) {
        const double rho = fused ? spectral_radius3(fused_step_matrix(integrator, zeta, h))
                                 : spectral_radius(step_matrix(integrator, zeta, h));
        return rho <= 1.0 + tol;
    };
    // Walk up from a small step to the first unstable one, then bisect the boundary.
    double lo = 1e-6;
    double hi = lo;
    while (stable(hi) && hi < 1e6) {
        lo = hi;
        hi *= 1.25;
    }
    if (hi >= 1e6)
        return kInfinity;
    for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
        const double mid = 0.5 * (lo + hi);
        (stable(mid) ? lo : hi) = mid;
    }
    return lo;
}

ForceReads force_reads(const ForceDesc& force) {
    return detail::for_force_kind(force, [](auto kind, const auto&) { return kind.reads; });
}

double spring_frequency_bound(const WorldDesc& desc) {
    const std::size_t n = desc.particles.size();
    std::vector<double> row(n, 0.0);
    auto inv_mass = [&](std::uint32_t i) {
        const ParticleDesc& p = desc.particles[i];
        return p.pinned ? 0.0 : 1.0 / p.mass;
    };
    for (const SpringDesc& s : desc.springs) {
        if (s.a >= n || s.b >= n)
            continue;
        const double ia = inv_mass(s.a);
        const double ib = inv_mass(s.b);
        const double cross = std::sqrt(ia * ib);
        row[s.a] += s.stiffness * (ia + cross);
        row[s.b] += s.stiffness * (ib + cross);
    }
    double worst = 0.0;
    for (double r : row)
        worst = std::max(worst, r);
    return std::sqrt(worst);
}

std::vector<double> own_radii(const WorldDesc& desc, const SpawnedTraits& spawned) {
    std::vector<double> radii = spawned.radii;
    for (const ParticleDesc& p : desc.particles)
        radii.push_back(p.radius);
    const double common = desc.collisions ? desc.collisions->radius : 0.0;
    std::erase_if(radii, [&](double r) { return !(r > 0.0) || r == common; });
    std::sort(radii.begin(), radii.end());
    radii.erase(std::unique(radii.begin(), radii.end()), radii.end());
    return radii;
}

StepPlan make_step_plan(const WorldDesc& desc, const SpawnedTraits& spawned) {
    StepPlan plan;
    plan.requested = desc.settings.integrator;

    detail::ForceTotals totals;
    for (const ForceDesc& force : desc.forces)
        detail::for_force_kind(force, [&](auto kind, const auto& f) { kind.add(f, totals); });
    plan.fields = totals.fields;
    plan.attractors = totals.attractors;
    const Vec3d gravity = totals.gravity;
    const double drag = totals.drag;
    const Vec3d field = totals.magnetic;
    bool any_charge = spawned.charge;
    for (const ParticleDesc& p : desc.particles)
        any_charge |= p.charge != 0.0;
    for (const EmitterDesc& e : desc.emitters)
        any_charge |= e.charge.min != 0.0 || e.charge.max != 0.0;

    plan.gravity = !is_zero(gravity);
    plan.drag = drag != 0.0;
    plan.magnetic = !is_zero(field) && any_charge;
    plan.gravity_acceleration = gravity;
    plan.drag_coefficient = drag;
    plan.magnetic_field = plan.magnetic ? field : Vec3d{};
    plan.springs = !desc.springs.empty();
    plan.planes = !desc.planes.empty();
    plan.colliders = !desc.colliders.empty();
    plan.collisions = desc.collisions.has_value();
    if (plan.collisions) {
        // Eight sweeps keep a pile ten balls deep within 2% of a diameter of touching
        // (docs/physics.md, "Particle collisions"), and a step's speed gained from the
        // uniform forces, twice over, is what a resting contact presses with.
        plan.contact_iterations = kContactIterations;
        plan.rest_speed =
            std::max(desc.settings.contact_speed, 2.0 * length(gravity) * desc.settings.dt);
        plan.radii = own_radii(desc, spawned);
    }
    plan.emitters = !desc.emitters.empty();
    // A lifetime range whose max is infinite never ends (sample_emission gives infinity).
    for (const EmitterDesc& e : desc.emitters)
        plan.needs_age |= std::isfinite(e.lifetime.max);

    // What the forces that act read decides the arrays and the kind of step.
    auto acts = [&](const ForceDesc& force) {
        return detail::for_force_kind(force,
                                      [&](auto kind, const auto&) { return kind.acts(plan); });
    };
    bool spring_damping = false;
    for (const SpringDesc& s : desc.springs)
        spring_damping |= s.damping != 0.0;
    plan.velocity_dependent = spring_damping;
    for (const ForceDesc& force : desc.forces) {
        if (!acts(force))
            continue;
        const ForceReads reads = force_reads(force);
        plan.velocity_dependent |= reads.velocity;
        plan.needs_charge |= reads.charge;
    }
    plan.constant_acceleration =
        !plan.drag && !plan.magnetic && !plan.fields && !plan.attractors && !plan.springs;

    // One mass for every particle that can exist: the explicit ones and each emitter's range.
    std::optional<double> mass;
    bool uniform = true;
    auto see = [&](double m) {
        if (!mass)
            mass = m;
        uniform &= m == *mass;
    };
    for (const ParticleDesc& p : desc.particles) {
        plan.pinned |= p.pinned;
        see(p.mass);
    }
    for (const EmitterDesc& e : desc.emitters) {
        uniform &= e.mass.min == e.mass.max;
        see(e.mass.min);
    }
    plan.pinned |= spawned.pinned;
    if (spawned.mass)
        see(*spawned.mass);
    uniform &= !spawned.mixed_mass;
    plan.uniform_mass = uniform && mass && !plan.pinned;
    plan.mass = plan.uniform_mass ? *mass : 0.0;
    plan.spring_omega_bound = spring_frequency_bound(desc);

    double capacity = double(desc.particles.size());
    std::vector<double> population(desc.emitters.size(), 0.0);
    for (std::size_t k = 0; k < desc.emitters.size(); ++k) {
        if (desc.emitters[k].trigger == EmitterTrigger::Continuous)
            population[k] = emitter_population_bound(desc.emitters[k], desc.settings.dt);
    }
    for (std::size_t k = 0; k < desc.emitters.size(); ++k) {
        if (desc.emitters[k].trigger != EmitterTrigger::Continuous) {
            population[k] =
                sub_emitter_population_bound(desc, k, population, double(desc.particles.size()));
        }
        capacity += population[k];
    }
    if (desc.settings.max_particles != 0) {
        plan.capacity = desc.settings.max_particles;
    } else {
        plan.capacity = std::size_t(std::min(std::ceil(capacity), double(kDefaultCapacity)));
    }
    plan.capacity = std::max(plan.capacity, desc.particles.size());

    // Auto: chosen once, by these rules in this order.
    const double h = desc.settings.dt;
    if (plan.requested != Integrator::Auto) {
        plan.integrator = plan.requested;
        plan.reason = "requested";
    } else if (plan.constant_acceleration) {
        plan.integrator = Integrator::Verlet;
        plan.reason = "only constant forces: the Verlet update is the exact solution";
    } else if (plan.magnetic) {
        plan.integrator = Integrator::Boris;
        plan.reason = "magnetic field: Boris rotates velocities exactly, |v| is kept";
    } else if (plan.springs &&
               plan.spring_omega_bound * h > 0.5 * stability_limit(Integrator::Verlet, 0.0)) {
        plan.integrator = Integrator::ImplicitEuler;
        plan.reason = "a spring is too stiff for Verlet at this dt (w_max dt > 1)";
    } else {
        plan.integrator = Integrator::Verlet;
        plan.reason = "second order, symplectic for conservative forces";
    }
    return plan;
}

std::string StepPlan::describe() const {
    std::string out;
    char line[256];
    std::snprintf(line, sizeof line, "integrator: %s (%s)\n",
                  std::string(integrator_name(integrator)).c_str(), reason.c_str());
    out += line;
    std::string isa;
    try {
        isa = isa_name(active_isa());
    } catch (const std::runtime_error& e) {
        isa = std::string("none (") + e.what() + ")";
    }
    out += "instruction set:       " + isa + "\n";
    auto flag = [&](const char* name, bool on) {
        std::snprintf(line, sizeof line, "%-22s %s\n", name, on ? "yes" : "no");
        out += line;
    };
    flag("gravity:", gravity);
    flag("drag:", drag);
    flag("magnetic:", magnetic);
    flag("fields/turbulence:", fields);
    flag("attractors:", attractors);
    flag("springs:", springs);
    flag("planes:", planes);
    flag("colliders:", colliders);
    flag("particle collisions:", collisions);
    flag("emitters:", emitters);
    flag("charge array:", needs_charge);
    flag("age arrays:", needs_age);
    flag("exact constant accel:", constant_acceleration);
    flag("pinned particles:", pinned);
    if (uniform_mass) {
        std::snprintf(line, sizeof line, "uniform mass:          %.17g kg\n", mass);
        out += line;
    } else {
        flag("uniform mass:", false);
    }
    std::snprintf(line, sizeof line, "capacity:              %zu particles\n", capacity);
    out += line;
    if (collisions) {
        std::snprintf(line, sizeof line, "contact iterations:    %d, rest below %.6g m/s\n",
                      contact_iterations, rest_speed);
        out += line;
        std::snprintf(line, sizeof line, "radii of their own:    %zu\n", radii.size());
        out += line;
    }
    if (springs) {
        std::snprintf(line, sizeof line, "spring w_max bound:    %.6g rad/s\n", spring_omega_bound);
        out += line;
    }
    return out;
}

}  // namespace gust
