// Internal to gust: what the run-time mutators (world.cpp: add_plane, set_force, ...;
// world_colliders.cpp: add_collider, ...) do with the errors of the one item they are given,
// and the one check that no description holds, a moving plane's or collider's velocity.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "gust/world.h"

namespace gust::detail {

/// Throws std::invalid_argument for a run-time description that breaks a rule.
inline void throw_if(const std::vector<DescError>& errors) {
    if (!errors.empty())
        throw std::invalid_argument(format_errors(errors));
}

/// A plane's or a collider's velocity: finite (the one run-time value that no description holds).
inline void check_velocity(const Vec3d& v, const std::string& path, std::vector<DescError>& out) {
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
        out.push_back({path, "'velocity' must be finite"});
}

}  // namespace gust::detail
