// Helpers shared by the physics tests: scene builders, closed-form solutions, run loops.
#pragma once

#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "engine/core/fp_env.h"
#include "gust/world.h"

namespace gust::test {

inline constexpr double kG = 9.81;  // m/s^2

/// Every integrator a scene can name, Auto excepted.
inline const std::vector<Integrator>& all_integrators() {
    static const std::vector<Integrator> kAll = {
        Integrator::Euler,  Integrator::SymplecticEuler, Integrator::Midpoint,     Integrator::Rk4,
        Integrator::Verlet, Integrator::Boris,           Integrator::ImplicitEuler};
    return kAll;
}

inline std::string name_of(Integrator integrator) {
    return std::string(integrator_name(integrator));
}

/// Whether two events are the same, field for field, their times bit for bit.
inline bool same_event(const Event& a, const Event& b) {
    return a.kind == b.kind && a.particle == b.particle && a.step == b.step &&
           std::memcmp(&a.time, &b.time, sizeof a.time) == 0 && a.position == b.position &&
           a.velocity == b.velocity && a.normal == b.normal && a.collider == b.collider &&
           a.velocity_after == b.velocity_after && a.source == b.source;
}

/// [collisions] with these settings.
inline CollisionsDesc collisions(double radius, double restitution, double friction) {
    CollisionsDesc c;
    c.radius = radius;
    c.restitution = restitution;
    c.friction = friction;
    return c;
}

/// A free particle at x with velocity v.
inline ParticleDesc particle_at(const Vec3d& x, const Vec3d& v = {}, double mass = 1.0) {
    ParticleDesc p;
    p.position = x;
    p.velocity = v;
    p.mass = mass;
    return p;
}

/// Runs n steps and requires every one to be Ok.
template <typename T>
void run_ok(World<T>& world, std::uint64_t n) {
    for (std::uint64_t k = 0; k < n; ++k) {
        const StepStatus status = world.step();
        if (status != StepStatus::Ok) {
            FAIL("step " << world.steps() << " returned status " << int(status) << " ("
                         << world.failure().quantity << ")");
        }
    }
}

template <typename T>
Vec3d position_of(const World<T>& world, std::size_t slot) {
    const ParticleStore<T>& s = world.particles();
    return {double(s.x[slot]), double(s.y[slot]), double(s.z[slot])};
}

template <typename T>
Vec3d velocity_of(const World<T>& world, std::size_t slot) {
    const ParticleStore<T>& s = world.particles();
    return {double(s.vx[slot]), double(s.vy[slot]), double(s.vz[slot])};
}

/// The storage slot of the particle with this id.
template <typename T>
std::size_t slot_of(const World<T>& world, std::uint32_t id) {
    const auto slot = world.find(ParticleId{id});
    if (!slot)
        FAIL("no particle with id " << id);
    return *slot;
}

/// A one-dimensional damped oscillator along x: particle 0 pinned at the origin, particle 1 at
/// (rest + offset, 0, 0), joined by a spring. Every test that needs "a spring to an anchor".
struct Oscillator {
    double mass = 1.0;       // kg
    double stiffness = 1.0;  // N/m
    double damping = 0.0;    // spring k_d, N s/m
    double drag = 0.0;       // k, kg/s
    double rest = 1.0;       // m
    double offset = 0.1;     // m, initial stretch
    double velocity = 0.0;   // m/s, initial
    double gravity_x = 0.0;  // m/s^2, along the spring (keeps the motion one-dimensional)
    double dt = 0.01;        // s
    Integrator integrator = Integrator::Verlet;

    WorldDesc desc() const {
        WorldDesc d;
        d.settings.dt = dt;
        d.settings.integrator = integrator;
        d.particles.push_back({{0.0, 0.0, 0.0}, {}, 1.0, 0.0, true});
        d.particles.push_back({{rest + offset, 0.0, 0.0}, {velocity, 0.0, 0.0}, mass, 0.0, false});
        d.springs.push_back({1, 0, stiffness, damping, rest});
        if (drag != 0.0)
            d.forces.push_back(DragDesc{drag});
        if (gravity_x != 0.0)
            d.forces.push_back(GravityDesc{{gravity_x, 0.0, 0.0}});
        return d;
    }
    double omega() const { return std::sqrt(stiffness / mass); }
};

/// x'' = -(k/m)(x - x_eq) - (c/m) x', the closed form of the damped oscillator in the
/// displacement u = x - x_eq (underdamped, overdamped or critical).
struct DampedOscillatorSolution {
    double omega0;  // rad/s, sqrt(k/m)
    double gamma;   // 1/s, c / (2 m)
    double u0, v0;  // initial displacement and velocity

    // u(t) and u'(t).
    std::pair<double, double> at(double t) const {
        const double w2 = omega0 * omega0 - gamma * gamma;
        const double e = std::exp(-gamma * t);
        if (w2 > 0.0) {
            const double wd = std::sqrt(w2);
            const double a = u0;
            const double b = (v0 + gamma * u0) / wd;
            const double c = std::cos(wd * t), s = std::sin(wd * t);
            const double u = e * (a * c + b * s);
            const double du = e * ((b * wd - gamma * a) * c - (a * wd + gamma * b) * s);
            return {u, du};
        }
        if (w2 < 0.0) {
            const double r = std::sqrt(-w2);
            const double l1 = -gamma + r, l2 = -gamma - r;
            const double c2 = (v0 - l1 * u0) / (l2 - l1);
            const double c1 = u0 - c2;
            return {c1 * std::exp(l1 * t) + c2 * std::exp(l2 * t),
                    c1 * l1 * std::exp(l1 * t) + c2 * l2 * std::exp(l2 * t)};
        }
        const double b = v0 + gamma * u0;
        return {e * (u0 + b * t), e * (b - gamma * (u0 + b * t))};
    }
};

/// A charge in a uniform field B along z with linear drag and gravity along z:
///   v' = -(k/m) v + (q/m) v x B + g z.
/// In the plane, w = vx + i vy obeys w' = -(gamma + i Omega) w, Omega = q B / m.
struct GyrationSolution {
    double gamma;  // 1/s, k / m
    double omega;  // rad/s, q B / m
    double gz;     // m/s^2
    Vec3d x0, v0;

    std::pair<Vec3d, Vec3d> at(double t) const {
        using C = std::complex<double>;
        const C lambda(gamma, omega);
        const C w0(v0.x, v0.y);
        const C decay = std::exp(-lambda * t);
        const C w = w0 * decay;
        const C z = C(x0.x, x0.y) + w0 * (1.0 - decay) / lambda;
        double zpos, zvel;
        if (gamma == 0.0) {
            zvel = v0.z + gz * t;
            zpos = x0.z + v0.z * t + 0.5 * gz * t * t;
        } else {
            const double vinf = gz / gamma;
            const double ez = std::exp(-gamma * t);
            zvel = vinf + (v0.z - vinf) * ez;
            zpos = x0.z + vinf * t + (v0.z - vinf) * (1.0 - ez) / gamma;
        }
        return {{z.real(), z.imag(), zpos}, {w.real(), w.imag(), zvel}};
    }
};

/// One charged particle (id 0) in B = (0, 0, field) with drag and gravity along z.
inline WorldDesc gyration_desc(const GyrationSolution& g, double mass, double charge, double dt,
                               Integrator integrator) {
    WorldDesc d;
    d.settings.dt = dt;
    d.settings.integrator = integrator;
    d.particles.push_back({g.x0, g.v0, mass, charge, false});
    d.forces.push_back(MagneticDesc{{0.0, 0.0, g.omega * mass / charge}});
    if (g.gamma != 0.0)
        d.forces.push_back(DragDesc{g.gamma * mass});
    if (g.gz != 0.0)
        d.forces.push_back(GravityDesc{{0.0, 0.0, g.gz}});
    return d;
}

inline double distance(const Vec3d& a, const Vec3d& b) {
    return length(a - b);
}

}  // namespace gust::test
