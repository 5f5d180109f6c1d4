// The demos of `gust run --demo NAME`: the scenes of assets/scenes/ and the textures they name,
// built into the binary (so they work from any directory, and tests and benchmarks read the
// same text the demos render),
// and the code-driven ones (game/fireworks.h), whose world game code drives between steps.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gust/scene_loader.h"

namespace gust::game {

struct EmbeddedScene {
    std::string_view name;  // the file name without .toml
    std::string_view text;  // the TOML source
};

std::span<const EmbeddedScene> demo_scenes();

/// nullptr when there is no demo of that name.
const EmbeddedScene* find_demo_scene(std::string_view name);

/// Every demo, embedded scenes and code-driven ones, in name order: what `--demo` accepts, and
/// what the golden and determinism tests enumerate.
std::vector<std::string_view> demo_names();

/// "aurora, box, cloth, fireworks, fountain, smoke, tornado": demo_names() for messages.
std::string demo_scene_names();

/// True for a demo that game code drives between steps (it is stepped through its game, e.g.
/// FireworksGame::step, not World::step alone).
bool is_code_demo(std::string_view name);

/// The demo's scene: the embedded TOML parsed with `options` and the embedded textures
/// (LoadOptions::files, in place of any that `options` has; errors located at
/// "demo:NAME:line:col"), or the code-driven demo's
/// scene with options.seed, threads and integrator applied (not dt: its script counts steps of
/// 1/240 s). nullopt when no demo has that name.
std::optional<scene::LoadResult> load_demo_scene(std::string_view name,
                                                 const scene::LoadOptions& options = {});

}  // namespace gust::game
