// Scenes that load: the values they give, the defaults they leave, the warnings they raise,
// and the locations remembered for each table and key.
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <filesystem>
#include <numbers>
#include <string>
#include <variant>

#include "gust/scene_loader.h"
#include "tests/scene/scene_compare.h"
#include "tests/support/skip.h"

using namespace gust;
using namespace gust::scene;

namespace {

SceneDesc parse_ok(const std::string& text, const LoadOptions& options = {}) {
    auto result = parse_scene(text, "scene.toml", options);
    for (const auto& e : result.errors)
        UNSCOPED_INFO(e.to_string());
    REQUIRE(result);
    return std::move(*result.scene);
}

std::vector<std::string> warnings_of(const SceneDesc& s) {
    std::vector<std::string> out;
    for (const auto& w : s.warnings)
        out.push_back(w.to_string());
    return out;
}

// The scene of DESIGN.md, "The scene format", as written there.
constexpr const char* kDesignScene = R"([simulation]
dt = 0.004166667            # fixed physics step in s, > 0
integrator = "auto"
seed = 1

[[particles]]               # explicit particles; index = order in the file, from 0
position = [0.0, 1.0, 0.0]
velocity = [0.0, 0.0, 0.0]  # default zero
mass = 1.0                  # > 0, default 1
charge = 0.0                # coulomb, default 0
pinned = false              # fixed in space

[[particles]]
position = [0.0, 2.0, 0.0]

[[springs]]                 # damped spring, the course notes' force law
a = 0                       # indices into [[particles]]
b = 1
stiffness = 100.0           # k_s, N/m
damping = 0.5               # k_d, N s/m
rest_length = 1.0           # m, default: the initial distance

[[forces]]
type = "gravity"            # f = m a
acceleration = [0.0, -9.81, 0.0]
[[forces]]
type = "drag"               # f = -k v
coefficient = 0.1
[[forces]]
type = "magnetic"           # f = q v x B
field = [0.0, 0.0, 1.0]     # tesla
[[forces]]
type = "vortex"             # rotation about an axis, angular speed magnitude / R^tightness
center = [0.0, 0.0, 0.0]
axis = [0.0, 1.0, 0.0]
magnitude = 1.0
tightness = 1.0

[[planes]]                  # a wall: point-plane collision and contact
point = [0.0, 0.0, 0.0]
normal = [0.0, 1.0, 0.0]
restitution = 0.5           # k_r in [0, 1]
friction = 0.0              # k_f >= 0
)";

}  // namespace

TEST_CASE("the scene of DESIGN.md loads into the values it states", "[scene]") {
    const SceneDesc s = parse_ok(kDesignScene);
    CHECK(s.warnings.empty());
    const WorldDesc& w = s.world;
    CHECK(w.settings.dt == 0.004166667);
    CHECK(w.settings.integrator == Integrator::Auto);
    CHECK(w.settings.seed == 1);
    REQUIRE(w.particles.size() == 2);
    CHECK(w.particles[0].position == Vec3d{0.0, 1.0, 0.0});
    CHECK(w.particles[0].mass == 1.0);
    CHECK_FALSE(w.particles[0].pinned);
    REQUIRE(w.springs.size() == 1);
    CHECK(w.springs[0].a == 0);
    CHECK(w.springs[0].b == 1);
    CHECK(w.springs[0].stiffness == 100.0);
    CHECK(w.springs[0].damping == 0.5);
    CHECK(w.springs[0].rest_length == 1.0);
    REQUIRE(w.forces.size() == 4);
    CHECK(std::get<GravityDesc>(w.forces[0]).acceleration == Vec3d{0.0, -9.81, 0.0});
    CHECK(std::get<DragDesc>(w.forces[1]).coefficient == 0.1);
    CHECK(std::get<MagneticDesc>(w.forces[2]).field == Vec3d{0.0, 0.0, 1.0});
    const auto& v = std::get<VortexDesc>(w.forces[3]);
    CHECK(v.axis == Vec3d{0.0, 1.0, 0.0});
    CHECK(v.magnitude == 1.0);
    CHECK(v.tightness == 1.0);
    CHECK(v.core_radius == VortexDesc{}.core_radius);
    REQUIRE(w.planes.size() == 1);
    CHECK(w.planes[0].normal == Vec3d{0.0, 1.0, 0.0});
    CHECK(w.planes[0].restitution == 0.5);
    CHECK(w.planes[0].friction == 0.0);
}

TEST_CASE("left-out keys take the documented defaults", "[scene]") {
    const SceneDesc s = parse_ok(R"([[particles]]
position = [1, 2, 3]
[[particles]]
position = [1, 2, 4]
[[springs]]
a = 0
b = 1
stiffness = 5
[[forces]]
type = "gravity"
[[forces]]
type = "tornado"
magnitude = 2
[[planes]]
normal = [0, 1, 0]
[[emitters]]
rate = 5
lifetime = 1
)");
    const WorldDesc& w = s.world;
    CHECK(w.settings.dt == WorldSettings{}.dt);
    CHECK(w.settings.integrator == Integrator::Auto);
    CHECK(w.settings.max_particles == 0);
    CHECK(s.duration == 10.0);
    CHECK(w.particles[0].position == Vec3d{1.0, 2.0, 3.0});  // integers read as numbers
    CHECK(w.particles[0].velocity == Vec3d{});
    CHECK(w.particles[0].mass == 1.0);
    CHECK(w.particles[0].charge == 0.0);
    CHECK(w.springs[0].damping == 0.0);
    CHECK(w.springs[0].rest_length < 0.0);  // the initial distance, measured by World
    CHECK(std::get<GravityDesc>(w.forces[0]).acceleration == Vec3d{0.0, -9.81, 0.0});
    const auto& t = std::get<TornadoDesc>(w.forces[1]);
    CHECK(t.vortex.magnitude == 2.0);
    CHECK(t.lift == TornadoDesc{}.lift);
    CHECK(t.lift_radius == TornadoDesc{}.lift_radius);
    CHECK(t.inflow == 0.0);
    CHECK(w.planes[0].point == Vec3d{});
    CHECK(w.planes[0].restitution == 0.5);
    const EmitterDesc& e = w.emitters[0];
    CHECK(e.shape == EmitterShape::Point);
    CHECK(e.direction == Vec3d{0.0, 1.0, 0.0});
    CHECK(e.spread == 0.0);
    CHECK(e.start == 0.0);
    CHECK(e.stop == kInfinity);
    CHECK(e.speed.min == 1.0);
    CHECK(e.lifetime.min == 1.0);
    CHECK(e.lifetime.max == 1.0);
    CHECK(s.camera.fov == 45.0);
    CHECK(s.look.blend == BlendMode::Additive);
    REQUIRE(s.look.gradient.size() == 1);
}

TEST_CASE("emitter angles are degrees in the file and radians in the description", "[scene]") {
    const SceneDesc s = parse_ok(R"([[emitters]]
shape = "cone"
spread = 30.0
rate = 100.0
stop = 1.0
speed = [2.0, 4.0]
mass = 0.5
bursts = [{ time = 0.0, count = 7 }]
)");
    const EmitterDesc& e = s.world.emitters[0];
    CHECK(e.shape == EmitterShape::Cone);
    CHECK(e.spread == Approx(std::numbers::pi / 6.0).epsilon(1e-15));
    CHECK(e.speed.min == 2.0);
    CHECK(e.speed.max == 4.0);
    CHECK(e.mass.min == 0.5);
    CHECK(e.mass.max == 0.5);
    CHECK(e.lifetime.max == kInfinity);
    REQUIRE(e.bursts.size() == 1);
    CHECK(e.bursts[0].count == 7);
}

TEST_CASE("inline tables and [[emitters.bursts]] tables read like the others", "[scene]") {
    const SceneDesc s =
        parse_ok(R"(particles = [{ position = [0, 0, 0] }, { position = [0, 1, 0], mass = 3 }]
[[emitters]]
lifetime = 1.0
[[emitters.bursts]]
time = 0.5
count = 3
[[emitters.bursts]]
time = 1.5
count = 4
)");
    REQUIRE(s.world.particles.size() == 2);
    CHECK(s.world.particles[1].mass == 3.0);
    REQUIRE(s.world.emitters[0].bursts.size() == 2);
    CHECK(s.world.emitters[0].bursts[1].time == 1.5);
    CHECK(s.world.emitters[0].bursts[1].count == 4);
    CHECK(s.source.particles[1].value("mass") == Location{1, 71});
}

TEST_CASE("every table and key remembers its line and column", "[scene]") {
    const SceneDesc s = parse_ok(R"([simulation]
dt = 0.01

[[particles]]
position = [0, 0, 0]
[[particles]]
  position = [1, 0, 0]
  mass = 2.0

[[springs]]
a = 0
b = 1
stiffness = 10.0
)");
    const SceneSource& src = s.source;
    CHECK(src.path == "scene.toml");
    CHECK(src.simulation.table == Location{1, 1});
    CHECK(src.simulation.key("dt") == Location{2, 1});
    CHECK(src.simulation.value("dt") == Location{2, 6});
    REQUIRE(src.particles.size() == 2);
    CHECK(src.particles[1].table == Location{6, 1});
    CHECK(src.particles[1].key("mass") == Location{8, 3});
    CHECK(src.particles[1].value("mass") == Location{8, 10});
    CHECK(src.particles[1].has("position"));
    CHECK_FALSE(src.particles[1].has("velocity"));
    CHECK(src.particles[1].key("velocity") == Location{6, 1});  // absent: the table
    REQUIRE(src.springs.size() == 1);
    CHECK(src.springs[0].key("stiffness") == Location{13, 1});
}

TEST_CASE("a collider of each kind loads its keys, the defaults of the rest, and their places",
          "[scene][colliders]") {
    const SceneDesc s = parse_ok(R"([[particles]]
position = [0, 5, 0]
[[colliders]]
type = "sphere"
radius = 2
[[colliders]]
type = "box"
half_extents = [1, 2, 3]
rotation = [0, 90, 0]
[[colliders]]
type = "capsule"
a = [0, 0, 0]
b = [0, 1, 0]
radius = 0.25
inside = true
[[colliders]]
type = "heightfield"
size = [4, 2]
heights = [[0, 1, 2],
           [3, 4, 5]]
friction = 0.5
)");
    CHECK(s.warnings.empty());
    const WorldDesc& w = s.world;
    REQUIRE(w.colliders.size() == 4);
    const auto& sphere = std::get<SphereDesc>(w.colliders[0]);
    CHECK(sphere.center == Vec3d{});
    CHECK(sphere.radius == 2.0);
    CHECK_FALSE(sphere.inside);
    CHECK(sphere.restitution == 0.5);
    CHECK(sphere.friction == 0.0);
    const auto& box = std::get<BoxDesc>(w.colliders[1]);
    CHECK(box.center == Vec3d{});
    CHECK(box.half_extents == Vec3d{1.0, 2.0, 3.0});
    CHECK(box.rotation == Vec3d{0.0, 90.0, 0.0});  // degrees, as in the file
    CHECK_FALSE(box.inside);
    CHECK(box.restitution == 0.5);
    CHECK(box.friction == 0.0);
    const auto& capsule = std::get<CapsuleDesc>(w.colliders[2]);
    CHECK(capsule.a == Vec3d{});
    CHECK(capsule.b == Vec3d{0.0, 1.0, 0.0});
    CHECK(capsule.radius == 0.25);
    CHECK(capsule.inside);
    CHECK(capsule.restitution == 0.5);
    const auto& field = std::get<HeightfieldDesc>(w.colliders[3]);
    CHECK(field.origin == Vec3d{});
    CHECK(field.size == std::array<double, 2>{4.0, 2.0});
    CHECK(field.heights == std::vector<std::vector<double>>{{0.0, 1.0, 2.0}, {3.0, 4.0, 5.0}});
    CHECK(field.restitution == 0.5);
    CHECK(field.friction == 0.5);

    const SceneSource& src = s.source;
    REQUIRE(src.colliders.size() == 4);
    CHECK(src.colliders[0].table == Location{3, 1});
    CHECK(src.colliders[0].value("radius") == Location{5, 10});
    CHECK(src.colliders[1].element("half_extents", 2) == Location{8, 23});
    CHECK(src.colliders[3].element("heights", 1) == Location{20, 12});
    CHECK(src.colliders[3].element("heights", 1, 2) == Location{20, 19});
    CHECK(src.colliders[3].element("heights", 0, 1) == Location{19, 16});
    // Past the end: the row, then the value.
    CHECK(src.colliders[3].element("heights", 1, 3) == Location{20, 12});
    CHECK(src.colliders[3].element("heights", 2, 0) == Location{19, 11});
}

TEST_CASE("command-line overrides replace the file's settings", "[scene]") {
    const std::string text = "[simulation]\ndt = 0.01\nintegrator = \"rk4\"\nseed = 3\n";
    LoadOptions options;
    options.dt = 0.5;
    options.integrator = Integrator::Boris;
    options.seed = 99;
    const SceneDesc s = parse_ok(text, options);
    CHECK(s.world.settings.dt == 0.5);
    CHECK(s.world.settings.integrator == Integrator::Boris);
    CHECK(s.world.settings.seed == 99);
    const SceneDesc plain = parse_ok(text);
    CHECK(plain.world.settings.dt == 0.01);
    CHECK(plain.world.settings.integrator == Integrator::Rk4);
}

TEST_CASE("keys that do nothing raise located warnings", "[scene][warning]") {
    const SceneDesc s = parse_ok(R"([[particles]]
position = [0, 0, 0]
velocity = [1, 0, 0]
pinned = true
charge = 2.0
[[emitters]]
shape = "box"
radius = 0.5
lifetime = 1.0
[[emitters]]
shape = "disc"
half_extents = [1, 1, 1]
rate = 2.0
lifetime = 1.0
)");
    const auto w = warnings_of(s);
    for (const auto& text : w)
        UNSCOPED_INFO(text);
    REQUIRE(w.size() == 5);
    CHECK(w[0] ==
          "scene.toml:3:12: warning: 'velocity' has no effect on a pinned particle (it "
          "never moves)");
    CHECK(w[1] ==
          "scene.toml:5:1: warning: 'charge' has no effect: the scene has no magnetic "
          "force");
    CHECK(w[2] ==
          "scene.toml:6:1: warning: this emitter emits nothing: give it a 'rate' > 0 or "
          "'bursts'");
    CHECK(w[3] ==
          "scene.toml:8:1: warning: 'radius' has no effect on a 'box' emitter (it is for "
          "'sphere', 'sphere_surface' and 'disc')");
    CHECK_THAT(w[4], Catch::StartsWith("scene.toml:12:1: warning: 'half_extents' has no effect"));
}

TEST_CASE("an emitter that never stops and never ends its particles is warned about",
          "[scene][warning]") {
    const SceneDesc s = parse_ok("[[emitters]]\nrate = 10.0\n");
    const auto w = warnings_of(s);
    REQUIRE(w.size() == 1);
    CHECK_THAT(w[0], Catch::StartsWith("scene.toml:2:1: warning: this emitter never stops"));
    CHECK(warnings_of(parse_ok("[simulation]\nmax_particles = 100\n[[emitters]]\nrate = 10.0\n"))
              .empty());
    CHECK(warnings_of(parse_ok("[[emitters]]\nrate = 10.0\nstop = 2.0\n")).empty());
}

TEST_CASE("an empty scene loads, with a warning", "[scene][warning]") {
    const SceneDesc s = parse_ok("# nothing here\n");
    const auto w = warnings_of(s);
    REQUIRE(w.size() == 1);
    CHECK(w[0] == "scene.toml:1:1: warning: the scene has no [[particles]] and no [[emitters]]");
}

namespace {

/// Loads every .toml scene under dir (GUST_SOURCE_DIR-relative): no errors, no warnings.
void check_scenes_load(const std::string& dir_name) {
    const std::filesystem::path dir = GUST_SOURCE_DIR "/" + dir_name;
    std::vector<std::filesystem::path> files;
    if (std::filesystem::exists(dir)) {
        for (const auto& entry : std::filesystem::directory_iterator(dir)) {
            if (entry.path().extension() == ".toml")
                files.push_back(entry.path());
        }
    }
    std::sort(files.begin(), files.end());
    if (files.empty())
        GUST_SKIP("no scenes under " << dir.string());
    for (const auto& file : files) {
        DYNAMIC_SECTION(file.filename().string()) {
            const auto result = load_scene(file.string());
            for (const auto& e : result.errors)
                UNSCOPED_INFO(e.to_string());
            REQUIRE(result);
            for (const auto& w : result.scene->warnings)
                UNSCOPED_INFO(w.to_string());
            CHECK(result.scene->warnings.empty());
        }
    }
}

}  // namespace

TEST_CASE("every demo scene in assets/scenes loads without errors or warnings", "[scene][demo]") {
    check_scenes_load("assets/scenes");
}

TEST_CASE("every benchmark scene in bench/scenes loads without errors or warnings", "[scene]") {
    check_scenes_load("bench/scenes");
}
