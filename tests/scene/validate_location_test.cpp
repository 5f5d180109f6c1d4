// The loader's errors about values are gust::validate's, located: the same message, at the
// place in the file where the error's field path was written.
#include <algorithm>
#include <catch2/catch.hpp>
#include <limits>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "gust/scene_loader.h"
#include "gust/world.h"
#include "tests/scene/scene_compare.h"

using namespace gust;
using namespace gust::scene;

namespace {

// The same scene twice, line for line: once keeping every rule, once breaking twelve of them.
constexpr const char* kGood = R"([simulation]
dt = 0.01

[[particles]]
position = [0.0, 1.0, 0.0]
velocity = [0.0, 0.0, 0.0]
mass = 1.0

[[particles]]
position = [1.0, 1.0, 0.0]

[[springs]]
a = 0
b = 1
stiffness = 10.0

[[forces]]
type = "tornado"
magnitude = 1.0
core_radius = 0.1

[[planes]]
normal = [0.0, 1.0, 0.0]

[[emitters]]
rate = 10.0
lifetime = [1.0, 2.0]
bursts = [{ time = 0.5, count = 1 }, { time = 1.0, count = 2 }]
path = [[0.0, 0.0, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0], [2.0, 2.0, 0.0, 0.0]]

[[emitters]]
trigger = "death"
parent = 0
rate = 0.0
count = 1
)";

constexpr const char* kBad = R"([simulation]
dt = 0.0

[[particles]]
position = [0.0, 1.0, 0.0]
velocity = [0.0, nan, 0.0]
mass = -1.0

[[particles]]
position = [1.0, 1.0, 0.0]

[[springs]]
a = 0
b = 2
stiffness = 10.0

[[forces]]
type = "tornado"
magnitude = 1.0
core_radius = 0.0

[[planes]]
normal = [0.0, 0.0, 0.0]

[[emitters]]
rate = 10.0
lifetime = [2.0, 1.0]
bursts = [{ time = 0.5, count = 1 }, { time = -1.0, count = 2 }]
path = [[0.0, 0.0, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0], [0.5, 2.0, 0.0, 0.0]]

[[emitters]]
trigger = "death"
parent = 3
rate = 5.0
count = 0
)";

/// kGood's description broken as kBad breaks it.
WorldDesc broken_in_code() {
    auto good = parse_scene(kGood, "good.toml");
    for (const auto& e : good.errors)
        UNSCOPED_INFO(e.to_string());
    REQUIRE(good);
    WorldDesc d = good.scene->world;
    d.settings.dt = 0.0;
    d.particles[0].velocity.y = std::numeric_limits<double>::quiet_NaN();
    d.particles[0].mass = -1.0;
    d.springs[0].b = 2;
    std::get<TornadoDesc>(d.forces[0]).vortex.core_radius = 0.0;
    d.planes[0].normal = {};
    d.emitters[0].lifetime = {2.0, 1.0};
    d.emitters[0].bursts[1].time = -1.0;
    d.emitters[0].path[2].time = 0.5;
    d.emitters[1].parent = EmitterId{3};
    d.emitters[1].rate = 5.0;
    d.emitters[1].count = 0;
    return d;
}

}  // namespace

TEST_CASE("a value error of a scene is validate's message at the place its path was written",
          "[scene][validate]") {
    const std::vector<DescError> expected = validate(broken_in_code());
    // Where kBad writes each path: the value, an element of a vector, a burst or a path key.
    const std::map<std::string, Location> where = {
        {"settings.dt", {2, 6}},
        {"particles[0].velocity[1]", {6, 18}},
        {"particles[0].mass", {7, 8}},
        {"springs[0].b", {14, 5}},
        {"forces[0].core_radius", {20, 15}},
        {"planes[0].normal", {23, 10}},
        {"emitters[0].lifetime", {27, 12}},
        {"emitters[0].bursts[1].time", {28, 38}},
        {"emitters[0].path[2]", {29, 53}},
        {"emitters[1].parent", {33, 10}},
        {"emitters[1].rate", {34, 8}},
        {"emitters[1].count", {35, 9}},
    };
    REQUIRE(expected.size() == where.size());

    const LoadResult result = parse_scene(kBad, "bad.toml");
    REQUIRE_FALSE(result);
    for (const auto& e : result.errors)
        UNSCOPED_INFO(e.to_string());
    REQUIRE(result.errors.size() == expected.size());
    for (const DescError& e : expected) {
        INFO(e.path << ": " << e.message);
        REQUIRE(where.count(e.path) == 1);
        const Location at = where.at(e.path);
        const auto found = std::find_if(
            result.errors.begin(), result.errors.end(),
            [&](const Diagnostic& d) { return d.message == e.message && d.location == at; });
        CHECK(found != result.errors.end());
    }
    // In file order, not field order: the burst (a field before lifetime) is on a later line.
    for (std::size_t i = 1; i < result.errors.size(); ++i)
        CHECK(result.errors[i - 1].location <= result.errors[i].location);
    CHECK(result.errors[3].to_string() ==
          "bad.toml:14:5: error: 'b' = 2 is out of range: there are 2 particles (indices 0 to 1)");
}

TEST_CASE("a value the file gave wrong is reported once, not again through its default",
          "[scene][validate]") {
    // 'a' is not an integer, so the spring keeps a = 0; "b must differ from a" would be about
    // a value the file never gave.
    const LoadResult wrong_index = parse_scene(R"([[particles]]
position = [0.0, 0.0, 0.0]
[[particles]]
position = [1.0, 0.0, 0.0]
[[springs]]
a = "one"
b = 0
stiffness = 1.0
)",
                                               "index.toml");
    REQUIRE(wrong_index.errors.size() == 1);
    CHECK(wrong_index.errors[0].to_string() ==
          "index.toml:6:5: error: 'a' must be an integer, got a string");

    // Both particles miss their position (and keep the default origin): the spring's ends do
    // not coincide in the file.
    const LoadResult missing = parse_scene(R"([[particles]]
mass = 1.0
[[particles]]
mass = 2.0
[[springs]]
a = 0
b = 1
stiffness = 1.0
)",
                                           "missing.toml");
    REQUIRE(missing.errors.size() == 2);
    CHECK(missing.errors[0].message == "missing required key 'position' in [[particles]]");
    CHECK(missing.errors[1].message == "missing required key 'position' in [[particles]]");
}

TEST_CASE("a value replaced on the command line is reported without a place in the file",
          "[scene][validate]") {
    LoadOptions options;
    options.dt = 0.0;
    const LoadResult result = parse_scene("[simulation]\ndt = 0.01\n", "cli.toml", options);
    REQUIRE(result.errors.size() == 1);
    CHECK_FALSE(result.errors[0].location.known());
    CHECK(result.errors[0].message == "'dt' must be > 0, got 0");
}

TEST_CASE("the documented infinities of the physics are accepted from a file",
          "[scene][validate]") {
    const LoadResult result = parse_scene(R"([[emitters]]
rate = 10.0
stop = inf
lifetime = [1.0, inf]
)",
                                          "inf.toml");
    for (const auto& e : result.errors)
        UNSCOPED_INFO(e.to_string());
    REQUIRE(result);
    CHECK(result.scene->world.emitters[0].stop == kInfinity);
    CHECK(result.scene->world.emitters[0].lifetime.max == kInfinity);
    CHECK(result.scene->world.emitters[0].lifetime.min == 1.0);
}

TEST_CASE("a collider's value errors are validate's, at the value, component, row or height",
          "[scene][validate][colliders]") {
    constexpr const char* kColliders = R"([[colliders]]
type = "sphere"
radius = 0.0
[[colliders]]
type = "box"
half_extents = [1.0, -2.0, 1.0]
restitution = 1.5
[[colliders]]
type = "capsule"
a = [0.0, 0.0, nan]
b = [0.0, 1.0, 0.0]
radius = 0.5
[[colliders]]
type = "heightfield"
size = [0.0, 1.0]
heights = [[0.0, 0.0, 0.0],
           [0.0, inf, 0.0],
           [0.0, 0.0]]
friction = -1.0
)";
    // The same colliders, filled in code.
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    constexpr double kInf = std::numeric_limits<double>::infinity();
    WorldDesc d;
    d.colliders = {SphereDesc{{}, 0.0}, BoxDesc{{}, {1.0, -2.0, 1.0}, {}, false, 1.5},
                   CapsuleDesc{{0.0, 0.0, kNaN}, {0.0, 1.0, 0.0}, 0.5},
                   HeightfieldDesc{
                       {}, {0.0, 1.0}, {{0.0, 0.0, 0.0}, {0.0, kInf, 0.0}, {0.0, 0.0}}, 0.5, -1.0}};
    const std::vector<DescError> expected = validate(d);
    const std::map<std::string, Location> where = {
        {"colliders[0].radius", {3, 10}},
        {"colliders[1].half_extents[1]", {6, 22}},
        {"colliders[1].restitution", {7, 15}},
        {"colliders[2].a[2]", {10, 16}},
        {"colliders[3].size[0]", {15, 9}},
        {"colliders[3].heights[2]", {18, 12}},     // the ragged row
        {"colliders[3].heights[1][1]", {17, 18}},  // the height
        {"colliders[3].friction", {19, 12}},
    };
    REQUIRE(expected.size() == where.size());
    const LoadResult result = parse_scene(kColliders, "colliders.toml");
    REQUIRE_FALSE(result);
    for (const auto& e : result.errors)
        UNSCOPED_INFO(e.to_string());
    REQUIRE(result.errors.size() == expected.size());
    for (const DescError& e : expected) {
        INFO(e.path << ": " << e.message);
        REQUIRE(where.count(e.path) == 1);
        const Location at = where.at(e.path);
        const auto found = std::find_if(
            result.errors.begin(), result.errors.end(),
            [&](const Diagnostic& x) { return x.message == e.message && x.location == at; });
        CHECK(found != result.errors.end());
    }
}

TEST_CASE("a collider value the file gave wrong or left out is one error, not two",
          "[scene][validate][colliders]") {
    // The heights that stand in for a wrong or missing grid (none) break validate's rules:
    // that is not reported again.
    for (const auto& [text, message] : {
             std::pair{"heights = \"flat\"\n",
                       "'heights' must be an array of arrays of numbers, got a string"},
             std::pair{"heights = [[0.0, 1.0], [0.0, \"x\"]]\n",
                       "'heights[1][1]' must be a number, got a string"},
             std::pair{"",
                       "missing required key 'heights' in [[colliders]] of type "
                       "'heightfield'"},
             std::pair{"heihgts = [[0.0, 1.0], [0.0, 1.0]]\n",
                       "unknown key 'heihgts' in [[colliders]] of type 'heightfield'; did you "
                       "mean 'heights'?"},
         }) {
        const std::string scene =
            std::string("[[colliders]]\ntype = \"heightfield\"\nsize = [1.0, 1.0]\n") + text;
        INFO(scene);
        const LoadResult result = parse_scene(scene, "grid.toml");
        for (const auto& e : result.errors)
            UNSCOPED_INFO(e.to_string());
        REQUIRE(result.errors.size() == 1);
        CHECK(result.errors[0].message == message);
    }
}
