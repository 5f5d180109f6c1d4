// Every file in tests/scene/bad/ is a malformed scene whose first line says where the loader
// must report the first error and what the message must contain:
//   # expect: LINE:COL: MESSAGE
// The `gust simulate` tests (tests/game_simulate) run the same files through the executable.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "gust/scene_loader.h"

namespace {

struct Expectation {
    std::string path;
    std::uint32_t line = 0;
    std::uint32_t column = 0;
    std::string message;
};

Expectation read_expectation(const std::filesystem::path& file) {
    std::ifstream in(file);
    std::string first;
    std::getline(in, first);
    Expectation e;
    e.path = file.string();
    constexpr std::string_view kTag = "# expect: ";
    REQUIRE(first.rfind(kTag, 0) == 0);
    const std::string rest = first.substr(kTag.size());
    const std::size_t colon1 = rest.find(':');
    const std::size_t colon2 = rest.find(':', colon1 + 1);
    REQUIRE(colon2 != std::string::npos);
    e.line = static_cast<std::uint32_t>(std::stoul(rest.substr(0, colon1)));
    e.column = static_cast<std::uint32_t>(std::stoul(rest.substr(colon1 + 1, colon2 - colon1 - 1)));
    e.message = rest.substr(colon2 + 2);
    return e;
}

std::vector<std::filesystem::path> bad_files() {
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(GUST_SCENE_TEST_DIR "/bad")) {
        if (entry.path().extension() == ".toml")
            files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    return files;
}

}  // namespace

TEST_CASE("every malformed scene is rejected at the stated line and column", "[scene][bad]") {
    const auto files = bad_files();
    REQUIRE(files.size() >= 20);
    for (const auto& file : files) {
        DYNAMIC_SECTION(file.filename().string()) {
            const Expectation e = read_expectation(file);
            const auto result = gust::scene::load_scene(e.path);
            REQUIRE_FALSE(result);
            REQUIRE_FALSE(result.errors.empty());
            const gust::scene::Diagnostic& first = result.errors.front();
            const std::string text = first.to_string();
            INFO(text);
            CHECK(first.severity == gust::scene::Severity::Error);
            CHECK(first.location.line == e.line);
            CHECK(first.location.column == e.column);
            const std::string prefix = e.path + ":" + std::to_string(e.line) + ":" +
                                       std::to_string(e.column) + ": error: ";
            CHECK(text.rfind(prefix, 0) == 0);
            CHECK_THAT(first.message, Catch::Contains(e.message));
        }
    }
}

TEST_CASE("a malformed scene reports each of its errors, in file order", "[scene][bad]") {
    const auto result = gust::scene::parse_scene(R"([[particles]]
position = [0.0, 1.0]
mass = -1.0

[[planes]]
normal = [0.0, 0.0, 0.0]
restitution = 2.0
)",
                                                 "several.toml");
    REQUIRE_FALSE(result);
    REQUIRE(result.errors.size() == 4);
    CHECK(result.errors[0].to_string() ==
          "several.toml:2:12: error: 'position' must be an array of 3 numbers [x, y, z], got 2 "
          "elements");
    CHECK(result.errors[1].to_string() == "several.toml:3:8: error: 'mass' must be > 0, got -1");
    CHECK(result.errors[2].to_string() ==
          "several.toml:6:10: error: 'normal' must not be the zero vector");
    CHECK(result.errors[3].to_string() ==
          "several.toml:7:15: error: 'restitution' must be in [0, 1], got 2");
}

TEST_CASE("a misspelt required key is one error, at the misspelling", "[scene][bad]") {
    // Not "missing required key 'stiffness'" at the table header first: the unknown key that
    // is a close match of the missing one is the whole story.
    const auto result = gust::scene::parse_scene(R"([[particles]]
position = [0.0, 0.0, 0.0]
[[particles]]
position = [1.0, 0.0, 0.0]
[[springs]]
a = 0
b = 1
stifness = 10.0
)",
                                                 "spring.toml");
    REQUIRE_FALSE(result);
    REQUIRE(result.errors.size() == 1);
    CHECK(result.errors[0].to_string() ==
          "spring.toml:8:1: error: unknown key 'stifness' in [[springs]]; did you mean "
          "'stiffness'?");
    // A missing key with no near miss is still reported where its table starts.
    const auto missing = gust::scene::parse_scene(
        "[[particles]]\nposition = [0.0, 0.0, 0.0]\n[[particles]]\nposition = [1.0, 0.0, 0.0]\n"
        "[[springs]]\na = 0\nb = 1\ncolour = 1.0\n",
        "spring.toml");
    REQUIRE_FALSE(missing);
    REQUIRE(missing.errors.size() == 2);
    CHECK(missing.errors[0].to_string() ==
          "spring.toml:5:1: error: missing required key 'stiffness' in [[springs]]");
    CHECK_THAT(missing.errors[1].to_string(),
               Catch::StartsWith("spring.toml:8:1: error: unknown key 'colour' in [[springs]]"));
}

TEST_CASE("a missing scene file is one located error", "[scene][bad]") {
    const auto result = gust::scene::load_scene("/nonexistent/scene.toml");
    REQUIRE_FALSE(result);
    REQUIRE(result.errors.size() == 1);
    CHECK(result.errors[0].to_string() ==
          "/nonexistent/scene.toml:1:1: error: cannot read the scene file: No such file or "
          "directory");
}

TEST_CASE("a directory is not a scene file", "[scene][bad]") {
    const auto result = gust::scene::load_scene(GUST_SCENE_TEST_DIR);
    REQUIRE_FALSE(result);
    REQUIRE(result.errors.size() == 1);
    CHECK_THAT(result.errors[0].message, Catch::StartsWith("cannot read the scene file: "));
}

TEST_CASE("a heightfield larger than the physics accepts is one error, before it is copied",
          "[scene][bad][colliders]") {
    const std::string head = "[[colliders]]\ntype = \"heightfield\"\nsize = [1, 1]\nheights = [";
    std::string rows;
    for (int i = 0; i < 4096; ++i)
        rows += "[0, 0], ";
    // Past the cap the loader reads nothing: not even the string in the last row.
    const auto tall = gust::scene::parse_scene(head + rows + "[\"x\", 0]]\n", "tall.toml");
    REQUIRE(tall.errors.size() == 1);
    CHECK(tall.errors[0].to_string() ==
          "tall.toml:4:11: error: 'heights' must have at most 4096 rows, got 4097: a "
          "heightfield has at most 4096 x 4096 samples");
    std::string wide = "[0";
    for (int i = 0; i < 4096; ++i)
        wide += ", 0";
    const auto broad = gust::scene::parse_scene(head + "[0, 0], " + wide + "]]\n", "wide.toml");
    REQUIRE(broad.errors.size() == 1);
    CHECK(broad.errors[0].to_string() ==
          "wide.toml:4:20: error: 'heights[1]' must have at most 4096 numbers, got 4097: a "
          "heightfield has at most 4096 x 4096 samples");
    // At the cap itself, the loader copies it and validate() accepts it.
    const auto at_cap = gust::scene::parse_scene(head + rows + "]\n", "cap.toml");
    for (const auto& e : at_cap.errors)
        UNSCOPED_INFO(e.to_string());
    CHECK(at_cap);
}
