#include "engine/scene/stiff_spring_check.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "engine/scene/toml_reader.h"
#include "gust/step_plan.h"

namespace gust::scene {
namespace {

/// Four significant digits: enough for a derived quantity in a message.
std::string brief(double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.4g", value);
    return buffer;
}

}  // namespace

std::optional<Diagnostic> check_spring_stiffness(const SceneDesc& scene) {
    const WorldDesc& world = scene.world;
    // For auto, the scheme it resolves to: it picks implicit Euler itself for a spring too stiff
    // for Verlet, but a magnetic field makes it pick Boris whatever the springs.
    const bool automatic = world.settings.integrator == Integrator::Auto;
    const Integrator integrator =
        automatic ? make_step_plan(world).integrator : world.settings.integrator;
    if (integrator == Integrator::ImplicitEuler || integrator == Integrator::Auto)
        return std::nullopt;
    // The stiffest spring: the largest k_s / mu = k_s (1/m_a + 1/m_b), its own frequency squared.
    auto inverse_mass = [&](std::uint32_t i) {
        const ParticleDesc& p = world.particles[i];
        return p.pinned ? 0.0 : 1.0 / p.mass;
    };
    std::size_t stiffest = world.springs.size();
    double largest = 0.0;
    for (std::size_t i = 0; i < world.springs.size(); ++i) {
        const SpringDesc& s = world.springs[i];
        const double w2 = s.stiffness * (inverse_mass(s.a) + inverse_mass(s.b));
        if (w2 > largest) {
            largest = w2;
            stiffest = i;
        }
    }
    if (stiffest == world.springs.size())
        return std::nullopt;

    const SpringDesc& s = world.springs[stiffest];
    const double inverse_mu = inverse_mass(s.a) + inverse_mass(s.b);
    const double zeta = 0.5 * s.damping * std::sqrt(inverse_mu / s.stiffness);
    const double omega = spring_frequency_bound(world);
    const double dt = world.settings.dt;
    const double limit = stability_limit(integrator, zeta);
    if (!(omega * dt > limit))
        return std::nullopt;

    const std::string name(integrator_name(integrator));
    const std::string chosen = automatic ? " (chosen by 'auto')" : "";
    std::string message = "spring " + std::to_string(stiffest) + " (stiffness " +
                          format_number(s.stiffness) + " N/m) is too stiff for integrator '" +
                          name + "'" + chosen + " at dt = " + format_number(dt) +
                          " s: w*dt = " + brief(omega * dt) + " (w <= " + brief(omega) +
                          " rad/s, Gershgorin bound) exceeds its stability limit " + brief(limit) +
                          " at damping ratio " + brief(zeta);
    if (limit > 0.0) {
        message += "; use dt <= " + brief(limit / omega) + " s, or";
    } else {
        message += " ('" + name + "' is unstable on an undamped spring at any dt); use";
    }
    message +=
        automatic ? " integrator 'implicit_euler'" : " integrator 'implicit_euler' or 'auto'";
    // A scene built in code has no source table; its warning has no location.
    const Location where = stiffest < scene.source.springs.size()
                               ? scene.source.springs[stiffest].key("stiffness")
                               : Location{};
    return Diagnostic{Severity::Warning, scene.source.path, where, std::move(message)};
}

}  // namespace gust::scene
