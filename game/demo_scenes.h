// The demo scenes of assets/scenes/, built into the binary: `gust run --demo NAME` works from
// any directory, and tests and benchmarks read the same text the demos render.
#pragma once

#include <span>
#include <string>
#include <string_view>

namespace gust::game {

struct EmbeddedScene {
    std::string_view name;  // the file name without .toml
    std::string_view text;  // the TOML source
};

std::span<const EmbeddedScene> demo_scenes();

/// nullptr when there is no demo of that name.
const EmbeddedScene* find_demo_scene(std::string_view name);

/// "aurora, box, cloth, fountain, tornado": for messages.
std::string demo_scene_names();

}  // namespace gust::game
