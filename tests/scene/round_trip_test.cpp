// Every key of the format reaches its field, and format_scene writes what load_scene reads.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "gust/scene_loader.h"
#include "gust/scene_writer.h"
#include "tests/scene/scene_compare.h"

using namespace gust;
using namespace gust::scene;
using gust::scene::testing::check_same;

namespace {

constexpr const char* kEveryKey = GUST_SCENE_TEST_DIR "/good/every_key.toml";

/// What tests/scene/good/every_key.toml says, written out by hand.
SceneDesc every_key_expected() {
    SceneDesc s;
    WorldSettings& w = s.world.settings;
    w.dt = 0.002;
    w.integrator = Integrator::Rk4;
    w.seed = 42;
    w.max_particles = 5000;
    s.duration = 3.5;
    w.contact_distance = 2e-6;
    w.contact_speed = 0.002;
    w.cg_max_iterations = 250;
    w.cg_tolerance = 1e-10;

    s.world.particles.push_back(
        ParticleDesc{{0.5, 1.5, -2.5}, {1.0, -2.0, 3.0}, 2.5, -0.75, false, 0.08});
    s.world.particles.push_back(ParticleDesc{{1.5, 1.5, -2.5}, {0.0, 0.0, 0.0}, 4.0, 0.0, true});
    s.world.springs.push_back(SpringDesc{0, 1, 120.0, 0.25, 0.9});

    s.world.forces.push_back(GravityDesc{{0.0, -3.71, 0.0}});
    s.world.forces.push_back(DragDesc{0.05});
    s.world.forces.push_back(MagneticDesc{{0.1, 0.2, 0.3}});
    s.world.forces.push_back(VortexDesc{{1.0, 0.0, 1.0}, {0.0, 0.0, 2.0}, 3.0, 1.5, 0.2, 4.0});
    s.world.forces.push_back(TornadoDesc{
        VortexDesc{{-1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 5.0, 0.5, 0.3, 2.0}, 6.0, 1.25, 0.75});
    s.world.forces.push_back(AttractorDesc{{0.0, 4.0, 0.0}, -2.0, 0.5});
    s.world.forces.push_back(TurbulenceDesc{1.5, 0.75, 3.0, 0.25, 3});
    s.world.planes.push_back(PlaneDesc{{0.0, -1.0, 0.0}, {0.0, 2.0, 0.0}, 0.8, 0.3});
    s.world.collisions = CollisionsDesc{0.04, 0.25, 0.4};
    s.world.colliders.push_back(SphereDesc{{0.0, 1.0, -0.5}, 0.75, true, 0.9, 0.15});
    s.world.colliders.push_back(
        BoxDesc{{2.0, 0.5, 0.0}, {0.5, 0.25, 1.5}, {10.0, 45.0, -30.0}, false, 0.4, 0.6});
    s.world.colliders.push_back(
        CapsuleDesc{{-1.0, 0.0, 0.0}, {-1.0, 2.0, 1.0}, 0.2, true, 0.1, 0.05});
    s.world.colliders.push_back(HeightfieldDesc{
        {-4.0, -1.5, -3.0}, {8.0, 6.0}, {{0.0, 0.5, 1.0}, {0.25, -0.5, 0.75}}, 0.3, 0.7});

    EmitterDesc box;
    box.shape = EmitterShape::Box;
    box.position = {0.0, 2.0, 0.0};
    box.direction = {1.0, 1.0, 0.0};
    box.half_extents = {0.1, 0.2, 0.3};
    box.spread = std::numbers::pi / 2.0;
    box.rate = 120.5;
    box.bursts = {Burst{0.5, 10}, Burst{1.5, 20}};
    box.start = 0.25;
    box.stop = 2.75;
    box.speed = {1.5, 2.5};
    box.lifetime = {0.5, 1.0};
    box.mass = {0.01, 0.02};
    box.charge = {0.5, 0.5};
    box.path = {PathKey{0.0, {0.0, 2.0, 0.0}}, PathKey{1.5, {1.0, 2.5, -1.0}}};
    s.world.emitters.push_back(box);
    EmitterDesc shell;
    shell.shape = EmitterShape::SphereSurface;
    shell.radius = 0.4;
    shell.rate = 10.0;
    shell.lifetime = {2.0, 2.0};
    shell.speed = {3.0, 3.0};
    s.world.emitters.push_back(shell);
    EmitterDesc sparks;
    sparks.trigger = EmitterTrigger::Death;
    sparks.parent = EmitterId{0};
    sparks.count = 12;
    sparks.inherit_velocity = 0.5;
    sparks.lifetime = {0.5, kInfinity};
    s.world.emitters.push_back(sparks);
    EmitterDesc splash;
    splash.trigger = EmitterTrigger::Impact;
    splash.count = 3;
    splash.inherit_velocity = -0.25;
    splash.lifetime = {0.75, 0.75};
    s.world.emitters.push_back(splash);

    s.camera =
        CameraDesc{{1.0, 3.0, 9.0}, {0.0, 0.5, 0.0}, {0.0, 0.0, 1.0}, 60.0, 12.0, 0.1, 250.0};

    RenderDesc& r = s.look;
    r.background = {0.1, 0.2, 0.3, 1.0};
    r.blend = BlendMode::Alpha;
    r.size_start = 0.08;
    r.size_end = 0.02;
    r.color_by = ColorBy::Speed;
    r.gradient = {ColorStop{0.0, {0.0, 0.0, 1.0, 1.0}}, ColorStop{2.5, {1.0, 0.5, 0.0, 0.5}}};
    r.plane_color = {0.4, 0.5, 0.6, 0.7};
    r.plane_size = 6.0;
    r.grid_spacing = 0.25;
    r.spring_color = {0.9, 0.1, 0.1, 1.0};
    r.emitters = {EmitterLook{}, EmitterLook{{0.5, 0.25, 1.0, 0.75}, 2.5}};
    return s;
}

SceneDesc load_ok(const std::string& path) {
    auto result = load_scene(path);
    for (const auto& e : result.errors)
        UNSCOPED_INFO(e.to_string());
    REQUIRE(result);
    return std::move(*result.scene);
}

SceneDesc parse_ok(const std::string& text) {
    auto result = parse_scene(text, "written.toml");
    for (const auto& e : result.errors)
        UNSCOPED_INFO(e.to_string());
    INFO(text);
    REQUIRE(result);
    return std::move(*result.scene);
}

}  // namespace

TEST_CASE("every key of the scene format is read into its field", "[scene][round_trip]") {
    const SceneDesc loaded = load_ok(kEveryKey);
    for (const auto& w : loaded.warnings)
        UNSCOPED_INFO(w.to_string());
    CHECK(loaded.warnings.empty());
    check_same(every_key_expected(), loaded);
}

TEST_CASE("a written scene reads back to the same values, and writing is a fixed point",
          "[scene][round_trip]") {
    const SceneDesc first = load_ok(kEveryKey);
    const std::string text = format_scene(first);
    const SceneDesc second = parse_ok(text);
    check_same(first, second);
    CHECK(format_scene(second) == text);
}

TEST_CASE("the defaults of an empty scene survive a round trip", "[scene][round_trip]") {
    const SceneDesc empty = parse_ok("");
    check_same(SceneDesc{}, empty);
    check_same(empty, parse_ok(format_scene(empty)));
}

TEST_CASE("every collider kind's every field is written and read back", "[scene][round_trip]") {
    // Not the defaults (every_key.toml's are not either), and awkward numbers.
    SceneDesc s;
    s.world.colliders.push_back(SphereDesc{{1.0 / 3.0, -0.0, 1e-300}, 2.0 / 3.0, true, 0.0, 1e22});
    s.world.colliders.push_back(
        BoxDesc{{0.1 + 0.2, 5.0, -7.0}, {1e-3, 2.0, 3.5}, {-180.0, 90.0, 359.5}, true, 1.0, 0.0});
    s.world.colliders.push_back(
        CapsuleDesc{{1.0, 2.0, 3.0}, {1.0, 2.0, 3.0}, 0.125, true, 0.5, 2.5});
    s.world.colliders.push_back(
        HeightfieldDesc{{0.5, -2.0, 0.25},
                        {10.0, 0.1},
                        {{0.0, 1.0 / 7.0, 2.0, -3.0}, {4.0, 5.0, 6.0, 7.0}, {-0.0, 1e-5, 1e5, 0.0}},
                        0.25,
                        0.125});
    s.world.colliders.push_back(SphereDesc{{0.0, 0.0, 0.0}, 4.0});
    const std::string text = format_scene(s);
    const SceneDesc back = parse_ok(text);
    check_same(s, back);
    CHECK(format_scene(back) == text);
}

TEST_CASE("awkward numbers are written with round-trip precision", "[scene][round_trip]") {
    SceneDesc s;
    s.world.settings.dt = 0.1 + 0.2;  // 0.30000000000000004
    s.world.settings.seed = 9223372036854775807ull;
    s.world.particles.push_back(
        ParticleDesc{{1e-300, -1.7976931348623157e308, 4.9406564584124654e-324},
                     {1.0 / 3.0, -2.0 / 3.0, 1e22},
                     6.02214076e23,
                     -1.602176634e-19,
                     false});
    s.world.particles.push_back(ParticleDesc{{2.0, 0.0, 0.0}, {}, 1.0, 0.0, false});
    s.world.springs.push_back(SpringDesc{1, 0, 1.0 / 7.0, 0.0, -1.0});  // initial distance
    s.world.forces.push_back(MagneticDesc{{0.0, 0.0, std::nextafter(1.0, 2.0)}});
    EmitterDesc e;
    e.spread = 0.1;  // radians: 5.729... degrees in the file
    e.rate = 3.0;
    e.lifetime = {1.0, 1.0};
    s.world.emitters.push_back(e);
    const std::string text = format_scene(s);
    const SceneDesc back = parse_ok(text);
    check_same(s, back);
    CHECK(back.world.springs[0].rest_length == -1.0);
}
