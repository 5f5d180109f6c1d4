// Loading scene files: TOML text -> SceneDesc, or the located errors that say why not.
//
//   auto result = gust::scene::load_scene("assets/scenes/fountain.toml");
//   if (!result) {
//       for (const auto& e : result.errors) std::fprintf(stderr, "%s\n", e.to_string().c_str());
//       return 2;
//   }
//   auto world = gust::World<double>::create(result.scene->world).value();
//
// The loader checks the file (syntax, types, unknown and missing keys, array shapes) and the
// camera and look; the physics values are checked by gust::validate, whose errors it reports
// at the file:line:col of each error's field path. A loaded scene's world therefore always
// passes World::create. The keys are documented in docs/scene-format.md.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gust/diagnostic.h"
#include "gust/integrator.h"
#include "gust/scene_desc.h"

namespace gust::scene {

/// A file that a scene names, held in memory. The bytes are not copied: they must outlive the
/// SceneDesc that the load returns and its copies (RenderDesc::texture_bytes points into them);
/// the demos' are static.
struct SceneFile {
    std::string_view path;  // as the scene names it: "smoke_flipbook.png"
    std::span<const std::uint8_t> bytes;
};

/// Values that replace the file's (command-line overrides). They are applied before the checks
/// that depend on them, so the stiff-spring warning is about the settings that will be used.
/// They are checked with the file's values (gust::validate); an error about one has no place
/// in the file (Location::known() is false).
struct LoadOptions {
    std::optional<double> dt;              // s, replaces [simulation] dt
    std::optional<Integrator> integrator;  // replaces [simulation] integrator
    std::optional<std::uint64_t> seed;     // replaces [simulation] seed
    std::optional<unsigned> threads;       // WorldSettings::threads (not a scene key)
    /// When set, the only files the scene may name: each path is looked up here as written,
    /// and the disk is not read. A scene parsed from text has no directory of its own; the
    /// demos carry their textures this way (game::load_demo_scene).
    std::optional<std::span<const SceneFile>> files;
};

struct LoadResult {
    std::optional<SceneDesc> scene;  // set when there are no errors
    std::vector<Diagnostic> errors;  // in file order; empty when scene is set

    explicit operator bool() const { return scene.has_value(); }
};

/// Reads and parses the file at `path`. A file that cannot be read is one error at 1:1.
LoadResult load_scene(const std::string& path, const LoadOptions& options = {});

/// Parses scene text; `path` is only used in the diagnostics and in SceneSource::path.
LoadResult parse_scene(std::string_view text, const std::string& path,
                       const LoadOptions& options = {});

}  // namespace gust::scene
