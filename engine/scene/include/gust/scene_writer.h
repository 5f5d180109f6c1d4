// SceneDesc -> TOML text that load_scene reads back to the same values (every number printed
// with the shortest text that round-trips). Every key is written, defaults included, so the
// output also shows what a terse scene file means in full.
#pragma once

#include <string>

#include "gust/scene_desc.h"

namespace gust::scene {

/// Exact for every value except `spread`, which the file holds in degrees: radians -> degrees
/// -> radians may differ in the last bit. Seeds above 2^63 - 1 do not fit a TOML integer.
std::string format_scene(const SceneDesc& scene);

}  // namespace gust::scene
