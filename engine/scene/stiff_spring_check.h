// The one physics check the loader makes: is the spring network too stiff for the explicit
// integrator at the scene's dt?
#pragma once

#include <optional>

#include "engine/scene/diagnostic.h"
#include "engine/scene/scene_desc.h"

namespace gust::scene {

/// A warning located at the stiffest spring's `stiffness` key when
///   spring_frequency_bound(world) * dt > stability_limit(integrator, zeta),
/// with spring_frequency_bound the Gershgorin bound on the largest angular frequency of the
/// spring network and zeta the damping ratio of the stiffest spring on its own,
///   zeta = k_d / (2 sqrt(k_s mu)),  mu = 1 / (1/m_a + 1/m_b) (a pinned end counts as infinite
/// mass), the stiffest spring being the one with the largest k_s / mu.
/// No warning for `auto` (it switches to implicit Euler when a spring is too stiff for dt) or
/// `implicit_euler` (A-stable), nor when there are no springs.
std::optional<Diagnostic> check_spring_stiffness(const SceneDesc& scene);

}  // namespace gust::scene
