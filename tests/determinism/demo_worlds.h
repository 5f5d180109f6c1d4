// The demos of `gust run --demo` as worlds to step: the scenes of assets/scenes/ (the text the
// demos render) and the code-driven fireworks, stepped through its game as `gust run` steps
// it; and the committed state hashes of tests/determinism/state_hashes.toml.
#pragma once

#include <catch2/catch.hpp>

#include <toml++/toml.h>
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "game/fireworks.h"
#include "gust/scene_loader.h"
#include "gust/world.h"
#include "tests/determinism/approved_file.h"

namespace gust::test {

/// Steps of the committed hashes, and the step the snapshot tests save at.
inline constexpr std::uint64_t kCommittedSteps = 10000;
inline constexpr std::uint64_t kSnapshotStep = 5000;
/// A short run with committed hashes too (the state of the golden frames, 2 s at dt = 1/240 s),
/// cheap enough for the -O0 build of another compiler to check every scene.
inline constexpr std::uint64_t kShortSteps = 480;

inline const std::string kStateHashFile = GUST_DETERMINISM_DIR "/state_hashes.toml";

template <typename T>
constexpr const char* precision_name() {
    return sizeof(T) == sizeof(float) ? "float" : "double";
}

inline std::string demo_path(const std::string& name) {
    return GUST_SOURCE_DIR "/assets/scenes/" + name + ".toml";
}

/// Every demo of `gust run --demo`, in name order: the scene files of assets/scenes/ (which
/// game/CMakeLists.txt embeds) and the code-driven fireworks. Found here, not through gust_game
/// (game::demo_names(), which the golden tests use), so that these tests build without the game
/// (GUST_BUILD_GAME=OFF, scripts/test-determinism-clang): game/fireworks.cpp is compiled in.
inline std::vector<std::string> demo_names() {
    std::vector<std::string> names = {game::kFireworksDemo};
    for (const auto& e : std::filesystem::directory_iterator(GUST_SOURCE_DIR "/assets/scenes")) {
        if (e.path().extension() == ".toml")
            names.push_back(e.path().stem().string());
    }
    std::sort(names.begin(), names.end());
    return names;
}

/// The demo `name` as `gust run --demo` builds it; the test stops if it does not load.
inline scene::SceneDesc load_demo(const std::string& name) {
    if (name == game::kFireworksDemo)
        return game::fireworks_scene();
    scene::LoadResult loaded = scene::load_scene(demo_path(name));
    std::string errors;
    for (const scene::Diagnostic& d : loaded.errors)
        errors += d.to_string() + "\n";
    INFO(errors);
    REQUIRE(loaded);
    return std::move(*loaded.scene);
}

/// A demo's world and, for the code-driven one, the game that drives it: step() is the step
/// `gust run` takes.
template <typename T>
struct DemoRun {
    World<T> world;
    std::optional<game::FireworksGame<T>> game;

    explicit DemoRun(const std::string& name)
        : world(World<T>::create(load_demo(name).world).value()) {
        if (name == game::kFireworksDemo)
            game.emplace();
    }
    StepStatus step() { return game ? game->step(world) : world.step(); }
};

/// Steps `world` until it has taken `steps` steps; the test stops if the state turns non-finite.
template <typename T>
void step_to(World<T>& world, std::uint64_t steps) {
    while (world.steps() < steps) {
        if (world.step() == StepStatus::NonFinite) {
            const Failure& f = world.failure();
            INFO("non-finite " << f.quantity << " of particle " << f.particle_id << " at step "
                               << f.step);
            REQUIRE(false);
        }
    }
}

/// The same for a demo, through its game when it has one.
template <typename T>
void step_to(DemoRun<T>& demo, std::uint64_t steps) {
    while (demo.world.steps() < steps) {
        if (demo.step() == StepStatus::NonFinite) {
            const Failure& f = demo.world.failure();
            INFO("non-finite " << f.quantity << " of particle " << f.particle_id << " at step "
                               << f.step);
            REQUIRE(false);
        }
    }
}

/// The key of a committed hash in a scene's table: "double_10000", "float_480", ...
inline std::string hash_key(const std::string& precision, std::uint64_t steps) {
    return precision + "_" + std::to_string(steps);
}

/// scene -> key (hash_key) -> hash, as state_hashes.toml holds them.
using HashTable = std::map<std::string, std::map<std::string, std::string>>;

inline HashTable parse_hash_table(const std::string& text) {
    HashTable table;
    const toml::table root = toml::parse(text, kStateHashFile);
    for (const auto& [scene, value] : root) {
        const toml::table* precisions = value.as_table();
        if (precisions == nullptr)
            continue;
        for (const auto& [precision, hash] : *precisions) {
            if (const auto* s = hash.as_string())
                table[std::string(scene.str())][std::string(precision.str())] = s->get();
        }
    }
    return table;
}

inline std::string format_hash_table(const HashTable& table) {
    std::string text =
        "# World::state_hash() of each demo scene (assets/scenes/), keyed PRECISION_STEPS:\n"
        "# FNV-1a over the step count, emitter counters, ids, positions, velocities and ages\n"
        "# in storage order (docs/determinism.md). Read by tests/determinism; rewritten by\n"
        "# UPDATE_GOLDENS=1 (tests/README.md). A change here is a change of the simulation:\n"
        "# say why in the commit.\n";
    for (const auto& [scene, precisions] : table) {
        text += "\n[" + scene + "]\n";
        for (const auto& [key, hash] : precisions)
            text += key + " = \"" + hash + "\"\n";
    }
    return text;
}

/// Checks `observed` against the committed hash of (scene, precision, steps) and prints both
/// when they differ; with UPDATE_GOLDENS=1 records it instead.
inline void check_committed_hash(const std::string& scene, const std::string& precision,
                                 std::uint64_t steps, std::uint64_t observed) {
    const std::string key = hash_key(precision, steps);
    if (update_goldens()) {
        rewrite_approved(kStateHashFile, [&](const std::string& old) {
            HashTable table = parse_hash_table(old);
            table[scene][key] = hex64(observed);
            return format_hash_table(table);
        });
        WARN("UPDATE_GOLDENS=1: recorded " << scene << " " << key << " = " << hex64(observed)
                                           << " in " << kStateHashFile);
        return;
    }
    const HashTable table = parse_hash_table(read_approved(kStateHashFile));
    std::string committed = "(none)";
    if (auto s = table.find(scene); s != table.end()) {
        if (auto p = s->second.find(key); p != s->second.end())
            committed = p->second;
    }
    INFO(scene << " " << precision << " after " << steps << " steps: observed state hash "
               << hex64(observed) << ", committed " << committed << " in " << kStateHashFile
               << "\nIf the simulation was changed on purpose, re-bless with UPDATE_GOLDENS=1 "
                  "(tests/README.md).");
    CHECK(hex64(observed) == committed);
}

}  // namespace gust::test
