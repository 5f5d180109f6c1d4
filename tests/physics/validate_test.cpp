// validate(WorldDesc) and World::create: every rule, broken alone, yields exactly its field's
// path; a description that keeps them all creates a world; several errors come back together,
// in field order.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "engine/physics/validate_rules.h"
#include "gust/world.h"

using namespace gust;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// A description with one of everything, keeping every rule: the base each case breaks once.
/// Forces: 0 gravity, 1 drag, 2 magnetic, 3 vortex, 4 tornado, 5 attractor. Emitters: 0 a
/// continuous box with bursts and a path, 1 a death sub-emitter of 0, 2 an impact sub-emitter
/// of any particle. Colliders: 0 a sphere, 1 a box, 2 a capsule, 3 a 3 x 4 heightfield.
WorldDesc every_item() {
    WorldDesc d;
    d.settings.max_particles = 1000;
    d.particles = {ParticleDesc{{0.0, 1.0, 0.0}, {}, 1.0, 0.5, true},
                   ParticleDesc{{1.0, 1.0, 0.0}, {0.0, 1.0, 0.0}, 2.0, 0.0, false},
                   ParticleDesc{{2.0, 1.0, 0.0}, {}, 0.5, -0.5, false}};
    d.springs = {SpringDesc{0, 1, 50.0, 0.1, -1.0}, SpringDesc{1, 2, 20.0, 0.0, 1.5}};
    d.forces = {GravityDesc{}, DragDesc{0.1}, MagneticDesc{{0.0, 0.0, 0.5}},
                VortexDesc{},  TornadoDesc{}, AttractorDesc{{0.0, 3.0, 0.0}, 2.0, 0.2}};
    d.planes = {PlaneDesc{}, PlaneDesc{{5.0, 0.0, 0.0}, {-1.0, 0.0, 0.0}, 1.0, 0.3}};
    d.colliders = {
        SphereDesc{{0.0, 2.0, 0.0}, 0.5, false, 1.0, 0.0},  // restitution's bound is allowed
        BoxDesc{{1.0, 0.0, 0.0}, {0.5, 0.25, 1.0}, {0.0, 45.0, -30.0}, true, 0.0, 0.4},
        CapsuleDesc{{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, 0.2, false, 0.5, 0.1},  // a == b: a ball
        HeightfieldDesc{{-2.0, -1.0, -2.0},
                        {4.0, 3.0},
                        {{0.0, 0.1, 0.2, 0.3}, {0.0, -0.5, 0.2, 0.0}, {1.0, 1.0, 1.0, 1.0}},
                        0.2,
                        0.6}};

    EmitterDesc box;
    box.shape = EmitterShape::Box;
    box.spread = std::numbers::pi;  // the bound itself is allowed
    box.rate = 100.0;
    box.bursts = {Burst{0.0, 5}, Burst{1.0, 10}};
    box.start = 0.5;
    box.stop = 2.0;
    box.speed = {1.0, 2.0};
    box.lifetime = {0.5, kInf};  // an infinite max: some never die
    box.mass = {0.1, 0.2};
    box.charge = {-1.0, 1.0};
    box.count = 0;  // a continuous emitter ignores count and parent
    box.parent = EmitterId{99};
    box.path = {PathKey{0.0, {0.0, 0.0, 0.0}}, PathKey{1.0, {1.0, 0.0, 0.0}},
                PathKey{2.0, {1.0, 1.0, 0.0}}};
    EmitterDesc sparks;
    sparks.trigger = EmitterTrigger::Death;
    sparks.parent = EmitterId{0};
    sparks.count = 20;
    sparks.inherit_velocity = 0.5;
    sparks.lifetime = {1.0, 1.0};
    EmitterDesc splash;
    splash.trigger = EmitterTrigger::Impact;
    splash.count = 3;
    splash.inherit_velocity = -1.0;
    d.emitters = {box, sparks, splash};
    return d;
}

std::string paths_of(const std::vector<DescError>& errors) {
    std::string text;
    for (const DescError& e : errors)
        text += e.path + ": " + e.message + "\n";
    return text;
}

struct Case {
    const char* rule;
    std::function<void(WorldDesc&)> breaks;
    const char* path;
};

// One entry per rule; a rule with several ways to break it has one entry per way.
const std::vector<Case>& cases() {
    static const std::vector<Case> kCases = {
        // settings
        {"dt > 0", [](WorldDesc& d) { d.settings.dt = 0.0; }, "settings.dt"},
        {"dt finite", [](WorldDesc& d) { d.settings.dt = kInf; }, "settings.dt"},
        {"dt not NaN", [](WorldDesc& d) { d.settings.dt = kNaN; }, "settings.dt"},
        {"integrator is an enumerator",
         [](WorldDesc& d) { d.settings.integrator = static_cast<Integrator>(42); },
         "settings.integrator"},
        {"max_particles >= explicit particles", [](WorldDesc& d) { d.settings.max_particles = 2; },
         "settings.max_particles"},
        {"max_particles <= kMaxCapacity",
         [](WorldDesc& d) { d.settings.max_particles = std::uint32_t(kMaxCapacity + 1); },
         "settings.max_particles"},
        {"contact_distance > 0", [](WorldDesc& d) { d.settings.contact_distance = 0.0; },
         "settings.contact_distance"},
        {"contact_speed > 0", [](WorldDesc& d) { d.settings.contact_speed = -1e-3; },
         "settings.contact_speed"},
        {"cg_max_iterations >= 1", [](WorldDesc& d) { d.settings.cg_max_iterations = 0; },
         "settings.cg_max_iterations"},
        {"cg_max_iterations <= 10^6", [](WorldDesc& d) { d.settings.cg_max_iterations = 1000001; },
         "settings.cg_max_iterations"},
        {"cg_tolerance > 0", [](WorldDesc& d) { d.settings.cg_tolerance = 0.0; },
         "settings.cg_tolerance"},
        // particles
        {"position finite", [](WorldDesc& d) { d.particles[1].position.y = kNaN; },
         "particles[1].position[1]"},
        {"velocity finite", [](WorldDesc& d) { d.particles[0].velocity.z = -kInf; },
         "particles[0].velocity[2]"},
        {"mass > 0", [](WorldDesc& d) { d.particles[2].mass = 0.0; }, "particles[2].mass"},
        {"mass of a pinned particle > 0", [](WorldDesc& d) { d.particles[0].mass = -1.0; },
         "particles[0].mass"},
        {"mass finite", [](WorldDesc& d) { d.particles[1].mass = kInf; }, "particles[1].mass"},
        {"charge finite", [](WorldDesc& d) { d.particles[2].charge = kNaN; },
         "particles[2].charge"},
        // springs
        {"a in range", [](WorldDesc& d) { d.springs[0].a = 3; }, "springs[0].a"},
        {"b in range", [](WorldDesc& d) { d.springs[1].b = 7; }, "springs[1].b"},
        {"a != b", [](WorldDesc& d) { d.springs[1].a = 2; }, "springs[1].b"},
        {"ends not coincident",
         [](WorldDesc& d) {
             d.springs[1] = SpringDesc{0, 2, 20.0, 0.0, 1.0};
             d.particles[2].position = d.particles[0].position;
         },
         "springs[1]"},
        {"stiffness >= 0", [](WorldDesc& d) { d.springs[0].stiffness = -1.0; },
         "springs[0].stiffness"},
        {"damping >= 0", [](WorldDesc& d) { d.springs[1].damping = -0.5; }, "springs[1].damping"},
        {"damping finite", [](WorldDesc& d) { d.springs[0].damping = kNaN; }, "springs[0].damping"},
        {"rest_length finite", [](WorldDesc& d) { d.springs[1].rest_length = kInf; },
         "springs[1].rest_length"},
        // forces
        {"gravity finite",
         [](WorldDesc& d) { std::get<GravityDesc>(d.forces[0]).acceleration.x = kNaN; },
         "forces[0].acceleration[0]"},
        {"drag >= 0", [](WorldDesc& d) { std::get<DragDesc>(d.forces[1]).coefficient = -0.1; },
         "forces[1].coefficient"},
        {"magnetic finite",
         [](WorldDesc& d) { std::get<MagneticDesc>(d.forces[2]).field.z = kInf; },
         "forces[2].field[2]"},
        {"vortex center finite",
         [](WorldDesc& d) { std::get<VortexDesc>(d.forces[3]).center.y = kNaN; },
         "forces[3].center[1]"},
        {"vortex axis non-zero", [](WorldDesc& d) { std::get<VortexDesc>(d.forces[3]).axis = {}; },
         "forces[3].axis"},
        {"vortex axis normalisable (underflow)",
         [](WorldDesc& d) {
             std::get<VortexDesc>(d.forces[3]).axis = {1e-200, 0.0, 0.0};
         },
         "forces[3].axis"},
        {"vortex axis normalisable (overflow)",
         [](WorldDesc& d) {
             std::get<VortexDesc>(d.forces[3]).axis = {1e300, 1e300, 0.0};
         },
         "forces[3].axis"},
        {"vortex magnitude finite",
         [](WorldDesc& d) { std::get<VortexDesc>(d.forces[3]).magnitude = kNaN; },
         "forces[3].magnitude"},
        {"vortex tightness >= 0",
         [](WorldDesc& d) { std::get<VortexDesc>(d.forces[3]).tightness = -1.0; },
         "forces[3].tightness"},
        {"vortex core_radius > 0",
         [](WorldDesc& d) { std::get<VortexDesc>(d.forces[3]).core_radius = 0.0; },
         "forces[3].core_radius"},
        {"vortex coupling >= 0",
         [](WorldDesc& d) { std::get<VortexDesc>(d.forces[3]).coupling = -1.0; },
         "forces[3].coupling"},
        {"tornado axis non-zero (named flat)",
         [](WorldDesc& d) { std::get<TornadoDesc>(d.forces[4]).vortex.axis = {}; },
         "forces[4].axis"},
        {"tornado core_radius > 0 (named flat)",
         [](WorldDesc& d) { std::get<TornadoDesc>(d.forces[4]).vortex.core_radius = -0.1; },
         "forces[4].core_radius"},
        {"tornado lift finite",
         [](WorldDesc& d) { std::get<TornadoDesc>(d.forces[4]).lift = kNaN; }, "forces[4].lift"},
        {"tornado lift_radius > 0",
         [](WorldDesc& d) { std::get<TornadoDesc>(d.forces[4]).lift_radius = 0.0; },
         "forces[4].lift_radius"},
        {"tornado inflow finite",
         [](WorldDesc& d) { std::get<TornadoDesc>(d.forces[4]).inflow = kInf; },
         "forces[4].inflow"},
        {"attractor center finite",
         [](WorldDesc& d) { std::get<AttractorDesc>(d.forces[5]).center.x = kInf; },
         "forces[5].center[0]"},
        {"attractor strength finite",
         [](WorldDesc& d) { std::get<AttractorDesc>(d.forces[5]).strength = kNaN; },
         "forces[5].strength"},
        {"attractor softening > 0",
         [](WorldDesc& d) { std::get<AttractorDesc>(d.forces[5]).softening = 0.0; },
         "forces[5].softening"},
        // planes
        {"plane point finite", [](WorldDesc& d) { d.planes[0].point.z = kNaN; },
         "planes[0].point[2]"},
        {"plane normal non-zero", [](WorldDesc& d) { d.planes[1].normal = {}; },
         "planes[1].normal"},
        {"plane normal normalisable",
         [](WorldDesc& d) {
             d.planes[0].normal = {0.0, 1e-170, 0.0};
         },
         "planes[0].normal"},
        {"restitution <= 1", [](WorldDesc& d) { d.planes[0].restitution = 1.5; },
         "planes[0].restitution"},
        {"restitution >= 0", [](WorldDesc& d) { d.planes[1].restitution = -0.1; },
         "planes[1].restitution"},
        {"friction >= 0", [](WorldDesc& d) { d.planes[1].friction = -0.3; }, "planes[1].friction"},
        {"friction finite", [](WorldDesc& d) { d.planes[0].friction = kInf; },
         "planes[0].friction"},
        // colliders: each FieldRule on each value type
        {"sphere radius > 0",
         [](WorldDesc& d) { std::get<SphereDesc>(d.colliders[0]).radius = -1.0; },
         "colliders[0].radius"},
        {"sphere radius not NaN",
         [](WorldDesc& d) { std::get<SphereDesc>(d.colliders[0]).radius = kNaN; },
         "colliders[0].radius"},
        {"sphere center finite",
         [](WorldDesc& d) { std::get<SphereDesc>(d.colliders[0]).center.y = kInf; },
         "colliders[0].center[1]"},
        {"sphere restitution <= 1",
         [](WorldDesc& d) { std::get<SphereDesc>(d.colliders[0]).restitution = 1.5; },
         "colliders[0].restitution"},
        {"box half_extents > 0 (zero)",
         [](WorldDesc& d) { std::get<BoxDesc>(d.colliders[1]).half_extents.y = 0.0; },
         "colliders[1].half_extents[1]"},
        {"box half_extents > 0 (negative)",
         [](WorldDesc& d) { std::get<BoxDesc>(d.colliders[1]).half_extents.z = -1.0; },
         "colliders[1].half_extents[2]"},
        {"box rotation finite",
         [](WorldDesc& d) { std::get<BoxDesc>(d.colliders[1]).rotation.x = kNaN; },
         "colliders[1].rotation[0]"},
        {"box restitution >= 0",
         [](WorldDesc& d) { std::get<BoxDesc>(d.colliders[1]).restitution = -0.1; },
         "colliders[1].restitution"},
        {"box friction >= 0",
         [](WorldDesc& d) { std::get<BoxDesc>(d.colliders[1]).friction = -0.5; },
         "colliders[1].friction"},
        {"capsule end finite",
         [](WorldDesc& d) { std::get<CapsuleDesc>(d.colliders[2]).b.z = -kInf; },
         "colliders[2].b[2]"},
        {"capsule radius > 0",
         [](WorldDesc& d) { std::get<CapsuleDesc>(d.colliders[2]).radius = 0.0; },
         "colliders[2].radius"},
        {"capsule friction finite",
         [](WorldDesc& d) { std::get<CapsuleDesc>(d.colliders[2]).friction = kInf; },
         "colliders[2].friction"},
        {"heightfield origin finite",
         [](WorldDesc& d) { std::get<HeightfieldDesc>(d.colliders[3]).origin.x = kNaN; },
         "colliders[3].origin[0]"},
        {"heightfield size > 0",
         [](WorldDesc& d) { std::get<HeightfieldDesc>(d.colliders[3]).size[1] = 0.0; },
         "colliders[3].size[1]"},
        {"heightfield size finite",
         [](WorldDesc& d) { std::get<HeightfieldDesc>(d.colliders[3]).size[0] = kInf; },
         "colliders[3].size[0]"},
        {"heightfield has at least 2 rows",
         [](WorldDesc& d) {
             std::get<HeightfieldDesc>(d.colliders[3]).heights = {{0.0, 1.0, 2.0}};
         },
         "colliders[3].heights"},
        {"heightfield has rows",
         [](WorldDesc& d) { std::get<HeightfieldDesc>(d.colliders[3]).heights.clear(); },
         "colliders[3].heights"},
        {"heightfield has at least 2 columns",
         [](WorldDesc& d) {
             std::get<HeightfieldDesc>(d.colliders[3]).heights = {{0.0}, {1.0}};
         },
         "colliders[3].heights[0]"},
        {"heightfield rows of equal length",
         [](WorldDesc& d) {
             std::get<HeightfieldDesc>(d.colliders[3]).heights[2] = {1.0, 1.0};
         },
         "colliders[3].heights[2]"},
        {"heightfield rows of equal length (longer)",
         [](WorldDesc& d) { std::get<HeightfieldDesc>(d.colliders[3]).heights[1].push_back(0.0); },
         "colliders[3].heights[1]"},
        {"heightfield heights finite",
         [](WorldDesc& d) { std::get<HeightfieldDesc>(d.colliders[3]).heights[1][2] = kNaN; },
         "colliders[3].heights[1][2]"},
        {"heightfield at most kMaxHeightfieldSide rows",
         [](WorldDesc& d) {
             std::get<HeightfieldDesc>(d.colliders[3])
                 .heights.assign(detail::kMaxHeightfieldSide + 1, {0.0, 0.0});
         },
         "colliders[3].heights"},
        {"heightfield at most kMaxHeightfieldSide columns",
         [](WorldDesc& d) {
             std::get<HeightfieldDesc>(d.colliders[3])
                 .heights.assign(2, std::vector<double>(detail::kMaxHeightfieldSide + 1, 0.0));
         },
         "colliders[3].heights[0]"},
        {"heightfield restitution <= 1",
         [](WorldDesc& d) { std::get<HeightfieldDesc>(d.colliders[3]).restitution = 2.0; },
         "colliders[3].restitution"},
        // emitters
        {"shape is an enumerator",
         [](WorldDesc& d) { d.emitters[0].shape = static_cast<EmitterShape>(9); },
         "emitters[0].shape"},
        {"emitter position finite", [](WorldDesc& d) { d.emitters[0].position.x = kNaN; },
         "emitters[0].position[0]"},
        {"direction non-zero", [](WorldDesc& d) { d.emitters[1].direction = {}; },
         "emitters[1].direction"},
        {"radius >= 0", [](WorldDesc& d) { d.emitters[0].radius = -1.0; }, "emitters[0].radius"},
        {"half_extents >= 0", [](WorldDesc& d) { d.emitters[0].half_extents.y = -0.5; },
         "emitters[0].half_extents[1]"},
        {"spread >= 0", [](WorldDesc& d) { d.emitters[0].spread = -0.1; }, "emitters[0].spread"},
        {"spread <= pi",
         [](WorldDesc& d) { d.emitters[0].spread = std::nextafter(std::numbers::pi, 4.0); },
         "emitters[0].spread"},
        {"spread not NaN", [](WorldDesc& d) { d.emitters[2].spread = kNaN; }, "emitters[2].spread"},
        {"rate >= 0", [](WorldDesc& d) { d.emitters[0].rate = -1.0; }, "emitters[0].rate"},
        {"rate finite", [](WorldDesc& d) { d.emitters[0].rate = kInf; }, "emitters[0].rate"},
        {"rate <= kMaxEmitterRate", [](WorldDesc& d) { d.emitters[0].rate = 1e15; },
         "emitters[0].rate"},
        {"burst time >= 0", [](WorldDesc& d) { d.emitters[0].bursts[1].time = -1.0; },
         "emitters[0].bursts[1].time"},
        {"burst time finite", [](WorldDesc& d) { d.emitters[0].bursts[0].time = kNaN; },
         "emitters[0].bursts[0].time"},
        {"start >= 0", [](WorldDesc& d) { d.emitters[0].start = -1.0; }, "emitters[0].start"},
        {"start finite", [](WorldDesc& d) { d.emitters[0].start = kInf; }, "emitters[0].start"},
        {"stop >= start", [](WorldDesc& d) { d.emitters[0].stop = 0.25; }, "emitters[0].stop"},
        {"stop not NaN", [](WorldDesc& d) { d.emitters[0].stop = kNaN; }, "emitters[0].stop"},
        {"speed >= 0",
         [](WorldDesc& d) {
             d.emitters[0].speed = {-1.0, 2.0};
         },
         "emitters[0].speed[0]"},
        {"speed min <= max",
         [](WorldDesc& d) {
             d.emitters[0].speed = {3.0, 2.0};
         },
         "emitters[0].speed"},
        {"speed finite",
         [](WorldDesc& d) {
             d.emitters[0].speed = {1.0, kInf};
         },
         "emitters[0].speed[1]"},
        {"lifetime > 0 (one number)",
         [](WorldDesc& d) {
             d.emitters[1].lifetime = {0.0, 0.0};
         },
         "emitters[1].lifetime"},
        {"lifetime not NaN",
         [](WorldDesc& d) {
             d.emitters[0].lifetime = {kNaN, 1.0};
         },
         "emitters[0].lifetime[0]"},
        {"lifetime min <= max",
         [](WorldDesc& d) {
             d.emitters[0].lifetime = {kInf, 1.0};
         },
         "emitters[0].lifetime"},
        {"emitter mass > 0",
         [](WorldDesc& d) {
             d.emitters[0].mass = {0.0, 1.0};
         },
         "emitters[0].mass[0]"},
        {"emitter mass finite",
         [](WorldDesc& d) {
             d.emitters[2].mass = {kInf, kInf};
         },
         "emitters[2].mass"},
        {"emitter charge finite",
         [](WorldDesc& d) {
             d.emitters[0].charge = {-1.0, kNaN};
         },
         "emitters[0].charge[1]"},
        {"trigger is an enumerator",
         [](WorldDesc& d) { d.emitters[0].trigger = static_cast<EmitterTrigger>(5); },
         "emitters[0].trigger"},
        {"a sub-emitter has rate 0", [](WorldDesc& d) { d.emitters[1].rate = 10.0; },
         "emitters[1].rate"},
        {"a sub-emitter has no bursts",
         [](WorldDesc& d) {
             d.emitters[2].bursts = {Burst{1.0, 2}};
         },
         "emitters[2].bursts"},
        {"a sub-emitter's count >= 1", [](WorldDesc& d) { d.emitters[2].count = 0; },
         "emitters[2].count"},
        {"a sub-emitter's parent in range",
         [](WorldDesc& d) { d.emitters[1].parent = EmitterId{3}; }, "emitters[1].parent"},
        {"inherit_velocity finite", [](WorldDesc& d) { d.emitters[1].inherit_velocity = kNaN; },
         "emitters[1].inherit_velocity"},
        {"inherit_velocity finite on a continuous emitter too",
         [](WorldDesc& d) { d.emitters[0].inherit_velocity = kInf; },
         "emitters[0].inherit_velocity"},
        {"path keys finite", [](WorldDesc& d) { d.emitters[0].path[1].position.y = kNaN; },
         "emitters[0].path[1]"},
        {"path times finite", [](WorldDesc& d) { d.emitters[0].path[2].time = kInf; },
         "emitters[0].path[2]"},
        {"path times strictly increasing (equal)",
         [](WorldDesc& d) { d.emitters[0].path[2].time = 1.0; }, "emitters[0].path[2]"},
        {"path times strictly increasing (decreasing)",
         [](WorldDesc& d) { d.emitters[0].path[1].time = -1.0; }, "emitters[0].path[1]"},
    };
    return kCases;
}

}  // namespace

TEST_CASE("a description that keeps every rule has no errors and creates a world", "[validate]") {
    const WorldDesc d = every_item();
    const std::vector<DescError> errors = validate(d);
    INFO(paths_of(errors));
    CHECK(errors.empty());
    CHECK(World<double>::create(d).ok());
    CHECK(World<float>::create(d).ok());
    CHECK(validate(WorldDesc{}).empty());
}

TEST_CASE("each rule broken alone is reported at its field's path, and create fails with it",
          "[validate]") {
    for (const Case& c : cases()) {
        DYNAMIC_SECTION(c.rule) {
            WorldDesc d = every_item();
            c.breaks(d);
            const std::vector<DescError> errors = validate(d);
            INFO(paths_of(errors));
            REQUIRE(errors.size() == 1);
            CHECK(errors[0].path == c.path);
            CHECK_FALSE(errors[0].message.empty());

            auto made = World<double>::create(d);
            REQUIRE_FALSE(made.ok());
            REQUIRE(made.errors().size() == 1);
            CHECK(made.errors()[0].path == c.path);
            CHECK(made.errors()[0].message == errors[0].message);
            CHECK_THROWS_AS(std::move(made).value(), std::invalid_argument);
        }
    }
}

TEST_CASE("several broken rules come back together, in field order", "[validate]") {
    WorldDesc d = every_item();
    // Broken in an order other than the fields'.
    d.emitters[1].count = 0;
    d.planes[0].restitution = 2.0;
    d.settings.dt = -1.0;
    std::get<VortexDesc>(d.forces[3]).axis = {};
    d.particles[2].mass = -1.0;
    d.springs[0].a = 9;
    d.particles[2].velocity.x = kNaN;
    d.emitters[0].spread = 4.0;
    const std::vector<DescError> errors = validate(d);
    std::vector<std::string> paths;
    for (const DescError& e : errors)
        paths.push_back(e.path);
    CHECK(paths == std::vector<std::string>{"settings.dt", "particles[2].velocity[0]",
                                            "particles[2].mass", "springs[0].a", "forces[3].axis",
                                            "planes[0].restitution", "emitters[0].spread",
                                            "emitters[1].count"});
    auto made = World<float>::create(d);
    REQUIRE_FALSE(made.ok());
    CHECK(made.errors().size() == errors.size());
}

TEST_CASE("the messages name the field as a scene file does", "[validate]") {
    WorldDesc d = every_item();
    d.planes[0].restitution = 1.5;
    d.planes[1].normal = {};
    d.springs[1].b = 3;
    d.emitters[0].stop = 0.25;
    d.emitters[0].spread = 200.0 * std::numbers::pi / 180.0;
    d.emitters[0].path[2].time = 0.5;
    const std::vector<DescError> errors = validate(d);
    REQUIRE(errors.size() == 6);
    CHECK(errors[0].path == "springs[1].b");
    CHECK(errors[0].message == "'b' = 3 is out of range: there are 3 particles (indices 0 to 2)");
    CHECK(errors[1].message == "'restitution' must be in [0, 1], got 1.5");
    CHECK(errors[2].message == "'normal' must not be the zero vector");
    CHECK(errors[3].message ==
          "'spread' must be in [0, pi] rad (0 to 180 degrees), got 3.490658503988659 rad (200 "
          "degrees)");
    CHECK(errors[4].message == "'stop' = 0.25 must be >= 'start' = 0.5");
    CHECK(errors[5].message ==
          "'path[2]' has time 0.5, not after the time 1 of 'path[1]': keyframe times must "
          "increase strictly");
    CHECK(format_errors({errors[1]}) ==
          "planes[0].restitution: 'restitution' must be in [0, 1], "
          "got 1.5\n");
}

TEST_CASE("the collider messages name the field and its rule as a scene file does",
          "[validate][colliders]") {
    WorldDesc d = every_item();
    std::get<SphereDesc>(d.colliders[0]).radius = -1.0;
    std::get<BoxDesc>(d.colliders[1]).half_extents = {0.5, 0.0, 0.5};
    std::get<CapsuleDesc>(d.colliders[2]).restitution = 1.5;
    auto& field = std::get<HeightfieldDesc>(d.colliders[3]);
    field.size = {4.0, -3.0};
    field.heights = {{0.0, 0.0, 0.0, 0.0},
                     {0.0, kNaN, 0.0, 0.0},
                     {0.0, 0.0},
                     {1.0, 1.0, kInf, 1.0},
                     {1.0, 1.0, 1.0}};
    d.colliders.push_back(HeightfieldDesc{{}, {1.0, 1.0}, {{0.0, 1.0, 2.0}}});
    d.colliders.push_back(HeightfieldDesc{{}, {1.0, 1.0}, {{0.0}, {1.0}}});
    d.colliders.push_back(HeightfieldDesc{
        {}, {1.0, 1.0}, std::vector<std::vector<double>>(5000, std::vector<double>(2, kNaN))});
    d.colliders.push_back(HeightfieldDesc{
        {}, {1.0, 1.0}, std::vector<std::vector<double>>(2, std::vector<double>(4097, 0.0))});
    const std::vector<DescError> errors = validate(d);
    INFO(paths_of(errors));
    REQUIRE(errors.size() == 10);
    CHECK(paths_of(errors) ==
          "colliders[0].radius: 'radius' must be > 0, got -1\n"
          "colliders[1].half_extents[1]: 'half_extents[1]' must be > 0, got 0\n"
          "colliders[2].restitution: 'restitution' must be in [0, 1], got 1.5\n"
          "colliders[3].size[1]: 'size[1]' must be > 0, got -3\n"
          "colliders[3].heights[2]: 'heights' row 2 has 2 samples, row 0 has 4: every row must "
          "have the same length\n"
          "colliders[3].heights[1][1]: 'heights[1][1]' must be finite, got nan (and 1 more "
          "element of 'heights')\n"
          "colliders[4].heights: 'heights' needs at least 2 rows, got 1\n"
          "colliders[5].heights[0]: 'heights' needs at least 2 columns, got 1\n"
          "colliders[6].heights: 'heights' must have at most 4096 rows, got 5000: a heightfield "
          "has at most 4096 x 4096 samples\n"
          "colliders[7].heights[0]: 'heights' must have at most 4096 columns, got 4097: a "
          "heightfield has at most 4096 x 4096 samples\n");
}

TEST_CASE("a heightfield of the largest side passes, one sample more does not",
          "[validate][colliders]") {
    const std::size_t side = detail::kMaxHeightfieldSide;
    CHECK(side == 4096);
    for (const auto& [rows, columns, ok] :
         {std::tuple{side, std::size_t(2), true}, std::tuple{std::size_t(2), side, true},
          std::tuple{side + 1, std::size_t(2), false},
          std::tuple{std::size_t(2), side + 1, false}}) {
        INFO(rows << " x " << columns);
        WorldDesc d;
        d.colliders.push_back(HeightfieldDesc{
            {}, {1.0, 1.0}, std::vector<std::vector<double>>(rows, std::vector<double>(columns))});
        CHECK(validate(d).empty() == ok);
    }
    // A grid of NaNs is one error, however large.
    WorldDesc nans;
    nans.colliders.push_back(HeightfieldDesc{
        {}, {1.0, 1.0}, std::vector<std::vector<double>>(300, std::vector<double>(300, kNaN))});
    const std::vector<DescError> errors = validate(nans);
    REQUIRE(errors.size() == 1);
    CHECK(errors[0].path == "colliders[0].heights[0][0]");
    CHECK(errors[0].message ==
          "'heights[0][0]' must be finite, got nan (and 89999 more elements of 'heights')");
}

namespace {

/// A value that breaks `rule` on a field of type V, and the path suffix of the error it gives
/// (an element index for vectors and grids); nullopt for a rule the type has nothing to break.
template <typename V>
std::optional<std::pair<V, std::string>> breaking(FieldRule rule) {
    if constexpr (std::is_same_v<V, double>) {
        switch (rule) {
            case FieldRule::Positive:
                return std::pair{0.0, std::string()};
            case FieldRule::NonNegative:
                return std::pair{-1e-300, std::string()};
            case FieldRule::UnitInterval:
                return std::pair{std::nextafter(1.0, 2.0), std::string()};
            default:
                return std::pair{kNaN, std::string()};
        }
    } else if constexpr (std::is_same_v<V, Vec3d>) {
        if (rule == FieldRule::Direction)
            return std::pair{Vec3d{}, std::string()};
        return rule == FieldRule::AllPositive
                   ? std::pair{Vec3d{1.0, 1.0, 0.0}, std::string("[2]")}
                   : std::pair{Vec3d{0.0, kInf, 0.0}, std::string("[1]")};
    } else if constexpr (std::is_same_v<V, std::array<double, 2>>) {
        return rule == FieldRule::AllPositive
                   ? std::pair{std::array<double, 2>{-1.0, 1.0}, std::string("[0]")}
                   : std::pair{std::array<double, 2>{1.0, kNaN}, std::string("[1]")};
    } else if constexpr (std::is_same_v<V, std::uint32_t>) {
        if (rule == FieldRule::Octaves)
            return std::pair{kMaxOctaves + 1, std::string()};
        return std::nullopt;
    } else if constexpr (std::is_same_v<V, std::vector<std::vector<double>>>) {
        return rule == FieldRule::Grid
                   ? std::pair{V{{1.0, 2.0}}, std::string()}
                   : std::pair{V{{1.0, 2.0}, {3.0, kNaN}}, std::string("[1][1]")};
    } else {
        return std::nullopt;  // bool: every value keeps every rule
    }
}

/// Desc{} with every grid field a flat 2 x 2 grid: valid, for every kind of colliders.h.
template <typename Desc>
Desc valid_collider() {
    Desc desc;
    for_each_field(desc, [](const auto&, auto& value) {
        if constexpr (std::is_same_v<std::decay_t<decltype(value)>,
                                     std::vector<std::vector<double>>>)
            value = {{0.0, 0.0}, {0.0, 0.0}};
    });
    return desc;
}

}  // namespace

TEST_CASE("every rule of every collider schema, broken alone, is reported at its field's path",
          "[validate][colliders]") {
    // Walks the schemas, so a kind added to colliders.h is covered without a line here.
    std::size_t broken = 0;
    for_each_collider_kind([&]<typename Desc>() {
        WorldDesc base;
        base.colliders.push_back(valid_collider<Desc>());
        INFO(ColliderSchema<Desc>::type);
        REQUIRE(validate(base).empty());
        std::size_t field = 0;
        for_each_field(std::get<Desc>(base.colliders[0]), [&](const auto& spec, const auto&) {
            using V = std::decay_t<decltype(std::declval<Desc&>().*(spec.member))>;
            const auto bad = breaking<V>(spec.rule);
            const std::size_t index = field++;
            if (!bad)
                return;
            WorldDesc d = base;
            std::get<Desc>(d.colliders[0]).*(spec.member) = bad->first;
            const std::vector<DescError> errors = validate(d);
            INFO(spec.key << " (field " << index << "): " << paths_of(errors));
            REQUIRE(errors.size() == 1);
            CHECK(errors[0].path == "colliders[0]." + std::string(spec.key) + bad->second);
            ++broken;
        });
    });
    CHECK(broken >= 19);  // today: every field but the three booleans, which no value breaks
}

TEST_CASE("every rule of every force schema, broken alone, is reported at its field's path",
          "[validate][forces]") {
    // Walks the schemas (gust/world_desc.h), a tornado's nested vortex fields included, so a
    // kind added there is covered without a line here.
    std::size_t broken = 0;
    for_each_force_kind([&]<typename Desc>() {
        WorldDesc base;
        base.forces.push_back(Desc{});
        INFO(ForceSchema<Desc>::type);
        REQUIRE(validate(base).empty());
        for_each_field(std::get<Desc>(base.forces[0]), [&](const auto& spec, const auto&) {
            using V = typename std::decay_t<decltype(spec)>::value_type;
            const auto bad = breaking<V>(spec.rule);
            REQUIRE(bad);
            WorldDesc d = base;
            spec.get(std::get<Desc>(d.forces[0])) = bad->first;
            const std::vector<DescError> errors = validate(d);
            INFO(spec.key << ": " << paths_of(errors));
            REQUIRE(errors.size() == 1);
            CHECK(errors[0].path == "forces[0]." + std::string(spec.key) + bad->second);
            ++broken;
        });
    });
    CHECK(broken == 27);  // every field of the seven kinds: 1 + 1 + 1 + 6 + 10 + 3 + 5
}

TEST_CASE("a tornado's fields reach its vortex under the vortex's keys", "[validate][forces]") {
    TornadoDesc t;
    std::vector<std::string> keys;
    for_each_field(t, [&](const auto& spec, auto& value) {
        keys.emplace_back(spec.key);
        if constexpr (std::is_same_v<std::decay_t<decltype(value)>, double>)
            value = double(keys.size());
    });
    CHECK(keys == std::vector<std::string>{"center", "axis", "magnitude", "tightness",
                                           "core_radius", "coupling", "lift", "lift_radius",
                                           "inflow", "spread"});
    CHECK(t.vortex.magnitude == 3.0);
    CHECK(t.vortex.coupling == 6.0);
    CHECK(t.lift == 7.0);
    CHECK(t.inflow == 9.0);
    CHECK(t.spread == 10.0);
}

TEST_CASE("the documented infinities pass: an endless emitter, an endless lifetime", "[validate]") {
    WorldDesc d;
    EmitterDesc e;
    e.rate = 10.0;
    e.stop = kInf;
    e.lifetime = {kInf, kInf};
    d.settings.max_particles = 100;
    d.emitters.push_back(e);
    CHECK(validate(d).empty());
    d.emitters[0].lifetime = {2.0, kInf};
    CHECK(validate(d).empty());
    d.emitters[0].start = kInf;  // but not an infinite start
    REQUIRE(validate(d).size() == 1);
    CHECK(validate(d)[0].path == "emitters[0].start");
}

TEST_CASE("a coincident spring is an error even with a rest length", "[validate]") {
    WorldDesc d;
    d.particles = {ParticleDesc{{0.5, 0.0, 0.0}, {}}, ParticleDesc{{0.5, 0.0, 0.0}, {}}};
    d.springs = {SpringDesc{0, 1, 10.0, 0.0, 1.0}};
    const std::vector<DescError> errors = validate(d);
    REQUIRE(errors.size() == 1);
    CHECK(errors[0].path == "springs[0]");
    CHECK(errors[0].message ==
          "the ends of this spring (particles 0 and 1) start at the same "
          "position: its direction is undefined");
}

TEST_CASE("the per-item checks report under the path they are given", "[validate]") {
    // What the run-time mutators use: the same rules for one item, named by its id's path.
    std::vector<DescError> out;
    PlaneDesc plane;
    plane.normal = {};
    detail::check_plane(plane, "planes[7]", out);
    EmitterDesc sub;
    sub.trigger = EmitterTrigger::Impact;
    sub.parent = EmitterId{4};
    detail::check_emitter(sub, 4, "emitters[4]", out);
    detail::check_force(DragDesc{-1.0}, "forces[2]", out);
    detail::check_particle(ParticleDesc{{}, {}, 0.0}, false, "particle", out);
    WorldSettings s;
    s.dt = 0.0;
    detail::check_settings(s, 0, out);
    detail::check_collider(CapsuleDesc{{}, {}, -0.5}, "colliders[9]", out);
    REQUIRE(out.size() == 6);
    CHECK(out[0].path == "planes[7].normal");
    CHECK(out[1].path == "emitters[4].parent");
    CHECK(out[1].message == "'parent' = 4 is out of range: there are 4 emitters (indices 0 to 3)");
    CHECK(out[2].path == "forces[2].coefficient");
    CHECK(out[3].path == "particle.mass");
    CHECK(out[4].path == "settings.dt");
    CHECK(out[5].path == "colliders[9].radius");
    CHECK(out[5].message == "'radius' must be > 0, got -0.5");
}
