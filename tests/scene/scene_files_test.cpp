// LoadOptions::files: the files a scene parsed from text names, held in memory (the demos'
// textures). Found there by the path as written and never on the disk; checked as a file is.
#include <array>
#include <catch2/catch.hpp>
#include <cstdint>
#include <span>
#include <string>

#include "gust/scene_loader.h"

using namespace gust;

namespace {

/// The eight bytes of the PNG signature and a few more: enough for the loader, which checks the
/// signature only (decoding is the renderer's).
constexpr std::array<std::uint8_t, 12> kPngHead = {0x89, 'P',  'N', 'G', '\r', '\n',
                                                   0x1a, '\n', 0,   0,   0,    13};
constexpr std::array<std::uint8_t, 12> kNotPng = {'G', 'I', 'F', '8', '9', 'a', 0, 0, 0, 0, 0, 0};

// Texture on line 3, its value at column 11. The name is one the disk has beside no scene: the
// loader must not look for it there.
constexpr const char* kScene = R"([render]
blend = "alpha"
texture = "puff.png"
flipbook = [2, 2]
)";

std::string errors_of(const scene::LoadResult& r) {
    std::string out;
    for (const scene::Diagnostic& d : r.errors)
        out += d.to_string() + "\n";
    return out;
}

/// kScene loaded with `files` as LoadOptions::files.
scene::LoadResult load_with(std::span<const scene::SceneFile> files) {
    scene::LoadOptions options;
    options.files = files;
    return scene::parse_scene(kScene, "demo:inline", options);
}

}  // namespace

TEST_CASE("a scene's texture is taken from LoadOptions::files, by the name it is given",
          "[scene][texture]") {
    const scene::SceneFile files[] = {{"other.png", kNotPng}, {"puff.png", kPngHead}};
    const scene::LoadResult r = load_with(files);
    INFO(errors_of(r));
    REQUIRE(r);
    const scene::RenderDesc& look = r.scene->look;
    CHECK(look.texture == "puff.png");  // as written: the scene has no directory
    CHECK(look.texture_bytes.data() == kPngHead.data());
    CHECK(look.texture_bytes.size() == kPngHead.size());
    CHECK(look.flipbook_columns == 2);
}

TEST_CASE("a texture that LoadOptions::files lacks is an error at its value, naming the files",
          "[scene][texture][bad]") {
    const scene::SceneFile files[] = {{"smoke.png", kPngHead}, {"spark.png", kPngHead}};
    const scene::LoadResult r = load_with(files);
    REQUIRE_FALSE(r);
    REQUIRE(r.errors.size() == 1);
    CHECK(r.errors[0].to_string() ==
          "demo:inline:3:11: error: no texture 'puff.png' among this scene's files (smoke.png, "
          "spark.png)");
}

TEST_CASE("a texture in LoadOptions::files that is no PNG is the error a file's would be",
          "[scene][texture][bad]") {
    const scene::SceneFile files[] = {{"puff.png", kNotPng}};
    const scene::LoadResult r = load_with(files);
    REQUIRE_FALSE(r);
    REQUIRE(r.errors.size() == 1);
    CHECK(r.errors[0].location.line == 3);
    CHECK(r.errors[0].location.column == 11);
    CHECK_THAT(r.errors[0].message, Catch::Contains("texture 'puff.png' is not a PNG file"));
}

TEST_CASE("a texture file shorter than the PNG signature is no PNG", "[scene][texture][bad]") {
    const std::array<std::uint8_t, 4> head = {0x89, 'P', 'N', 'G'};
    const scene::SceneFile files[] = {{"puff.png", head}};
    const scene::LoadResult r = load_with(files);
    REQUIRE_FALSE(r);
    CHECK_THAT(r.errors.at(0).message, Catch::Contains("is not a PNG file"));
}

TEST_CASE("without LoadOptions::files a texture is read from the disk and carries no bytes",
          "[scene][texture]") {
    const scene::LoadResult r =
        scene::parse_scene("[render]\ntexture = \"../../assets/scenes/smoke_flipbook.png\"\n",
                           GUST_SOURCE_DIR "/tests/scene/inline.toml");
    INFO(errors_of(r));
    REQUIRE(r);
    CHECK(r.scene->look.texture_bytes.empty());
    CHECK(r.scene->look.texture == GUST_SOURCE_DIR
          "/tests/scene/../../assets/scenes/smoke_flipbook.png");
}

TEST_CASE("a load given no files names none, and reads none from the disk",
          "[scene][texture][bad]") {
    // The texture exists on the disk, relative to the scene's path: it must not be read.
    scene::LoadOptions options;
    options.files = std::span<const scene::SceneFile>{};
    const scene::LoadResult r =
        scene::parse_scene("[render]\ntexture = \"../../assets/scenes/smoke_flipbook.png\"\n",
                           GUST_SOURCE_DIR "/tests/scene/inline.toml", options);
    REQUIRE_FALSE(r);
    REQUIRE(r.errors.size() == 1);
    CHECK_THAT(r.errors[0].message,
               Catch::Contains("no texture '../../assets/scenes/smoke_flipbook.png' among this "
                               "scene's files (none)"));
}
