// The one physics check the loader makes: is the spring network too stiff for the explicit
// integrator at the scene's dt?
#pragma once

#include <optional>

#include "gust/diagnostic.h"
#include "gust/scene_desc.h"

namespace gust::scene {

/// A warning located at the stiffest spring's `stiffness` key when
///   spring_frequency_bound(world) * dt > stability_limit(integrator, zeta),
/// with spring_frequency_bound the Gershgorin bound on the largest angular frequency of the
/// spring network and zeta the damping ratio of the stiffest spring on its own,
///   zeta = k_d / (2 sqrt(k_s mu)),  mu = 1 / (1/m_a + 1/m_b) (a pinned end counts as infinite
/// mass), the stiffest spring being the one with the largest k_s / mu.
/// For `auto` the integrator checked is the one the step plan resolves it to: auto switches to
/// implicit Euler by itself when a spring is too stiff for Verlet, so it is warned about only
/// when something else decides its choice (a magnetic field makes it Boris). No warning for
/// `implicit_euler` (A-stable), nor when there are no springs.
std::optional<Diagnostic> check_spring_stiffness(const SceneDesc& scene);

}  // namespace gust::scene
