// libFuzzer target: bytes as scene text -> the scene loader (parse_scene, no file written) ->
// World<double>::create -> ten steps. What it checks besides the sanitizers and libFuzzer's
// time and memory limits:
//   - every error the loader reports has a place in the file (no command-line options here);
//   - a scene the loader accepts builds a World (the loader promises that validate() passed);
//   - the depth bound parse_toml checks before toml++ parses (engine/scene/toml.h) is at least
//     the depth of the tree toml++ builds, whenever toml++ accepts the text.
// A valid scene may ask for up to 2^27 particles (kMaxCapacity), and its emitters may fill what
// it asks for: bounded work, but minutes in this build (ASan, -O1), which libFuzzer would report
// as a timeout. The work of a step is also in proportion to the walls: a fast particle in a
// hollow collider bounces up to 64 times a step, and each bounce tests every plane and collider
// (40 boxes in a hollow sphere and 512 particles at 1000 m/s took 4.5 s for ten steps here). The
// world is therefore built with at most kFuzzWork / (1 + walls) particles, and no more than
// kFuzzCapacity (or the scene's explicit ones, if more): every path still runs, on fewer
// particles, and libFuzzer's one-second limit catches what is unbounded, not what is merely
// heavy.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "engine/scene/toml.h"
#include "gust/scene_loader.h"
#include "gust/step_plan.h"
#include "gust/world.h"

namespace {

constexpr std::size_t kFuzzCapacity = 512;
constexpr std::size_t kFuzzWork = 1024;  // particles times walls (planes and colliders, plus one)

/// Depth as toml_nesting counts it: the root's values at 1, an array's elements one deeper.
std::size_t depth_of(const toml::node& node, std::size_t depth) {
    std::size_t deepest = depth;
    if (const toml::table* table = node.as_table()) {
        for (auto&& [key, value] : *table)
            deepest = std::max(deepest, depth_of(value, depth + 1));
    } else if (const toml::array* array = node.as_array()) {
        for (const toml::node& element : *array)
            deepest = std::max(deepest, depth_of(element, depth + 1));
    }
    return deepest;
}

void check_depth_bound(std::string_view text) {
    toml::table root;
    try {
        root = gust::scene::parse_toml(text, "fuzz.toml");
    } catch (const toml::parse_error&) {
        return;
    }
    if (depth_of(root, 0) > gust::scene::toml_nesting(text).depth)
        __builtin_trap();  // toml_nesting under-estimated: the depth check can be bypassed
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    check_depth_bound(text);

    const gust::scene::LoadResult loaded = gust::scene::parse_scene(text, "fuzz.toml");
    if (!loaded) {
        for (const gust::scene::Diagnostic& e : loaded.errors) {
            if (!e.location.known())
                __builtin_trap();  // an error about the file that does not say where
        }
        return 0;
    }
    gust::WorldDesc desc = loaded.scene->world;
    const std::size_t walls = 1 + desc.planes.size() + desc.colliders.size();
    const std::size_t most = std::max<std::size_t>(std::min(kFuzzCapacity, kFuzzWork / walls),
                                                   std::max<std::size_t>(desc.particles.size(), 8));
    if (gust::make_step_plan(desc).capacity > most)
        desc.settings.max_particles = std::uint32_t(most);
    auto made = gust::World<double>::create(desc);
    if (!made.ok())
        __builtin_trap();  // the loader accepted a description validate() rejects
    gust::World<double> world = std::move(made).value();
    for (int i = 0; i < 10; ++i)
        (void)world.step();
    return 0;
}
