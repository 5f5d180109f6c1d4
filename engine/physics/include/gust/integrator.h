// The integration schemes a scene can ask for, by the names of the command-line contract.
#pragma once

#include <optional>
#include <span>
#include <string_view>

namespace gust {

enum class Integrator {
    Auto,             // the step plan picks (see StepPlan::choose_integrator)
    Euler,            // explicit Euler, order 1, generic solver interface
    SymplecticEuler,  // semi-implicit Euler (kick then drift), order 1, fused kernel
    Midpoint,         // explicit midpoint, order 2, generic solver interface
    Rk4,              // classical Runge-Kutta, order 4, generic solver interface
    Verlet,           // velocity Verlet, order 2, fused kernel
    Boris,            // Boris push (exact gyration), order 2, fused kernel
    ImplicitEuler,    // Baraff-Witkin linearised backward Euler, order 1, CG solve
};

/// The scene/CLI name: "euler", "symplectic_euler", ..., "auto".
std::string_view integrator_name(Integrator integrator);

/// The inverse of integrator_name; nullopt for an unknown name.
std::optional<Integrator> parse_integrator(std::string_view name);

/// Every valid name, in the order above, for "valid ones are" messages.
std::span<const std::string_view> integrator_names();

/// Theoretical global order of accuracy of a scheme (Auto has none: 0).
int integrator_order(Integrator integrator);

/// How far one step of h moves a particle that starts at rest under a constant acceleration a,
/// in units of a h^2: 1/2 for Verlet, Boris, midpoint and RK4 (exact), 1 for symplectic and
/// implicit Euler (the kick comes before the drift), 0 for explicit Euler (after it). The
/// particle contacts move a supported particle by this share of their sustained impulse, as
/// the scheme would have moved it under the contact's force (docs/physics.md, "Particle
/// collisions"). Auto has none: 0.
double constant_force_drift(Integrator integrator);

}  // namespace gust
