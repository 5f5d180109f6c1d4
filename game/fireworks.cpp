#include "game/fireworks.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gust::game {
namespace {

using E = FireworksEmitters;

constexpr double kDt = 1.0 / 240.0;  // s

/// A rocket leaves tube `tube` at simulated time `time` (s) of every 10 s cycle.
struct Launch {
    double time;
    std::uint32_t tube;
};

// Tubes: 0 gold willow, 1 red peony, 2 cyan chrysanthemum, 3 violet ring. A salvo of three opens
// the cycle (the golden frame at 2 s shows it bursting), then singles and pairs, and a finale.
constexpr std::array kScript = {
    Launch{0.00, 0}, Launch{0.15, 2}, Launch{0.30, 1}, Launch{1.00, 3}, Launch{1.80, 0},
    Launch{2.20, 1}, Launch{2.60, 2}, Launch{3.40, 3}, Launch{3.50, 0}, Launch{4.40, 2},
    Launch{4.80, 1}, Launch{5.60, 3}, Launch{6.00, 0}, Launch{6.20, 2}, Launch{6.40, 1},
    Launch{7.40, 3}, Launch{8.00, 0}, Launch{8.30, 1}, Launch{8.60, 2}, Launch{8.90, 3},
};

/// The step of the cycle at whose start a launch fires: whole steps, so no float compares.
constexpr std::uint64_t launch_step(const Launch& l) {
    return std::uint64_t(l.time * 240.0 + 0.5);
}

constexpr double kRackAmplitude = 7.0;  // m, the rack slides between x = -7 and x = 7
constexpr double kRackPeriod = 12.0;    // s
constexpr double kRackHeight = 0.05;    // m, the tubes' mouths above the ground
constexpr std::array<double, E::kTubes> kTubeOffset = {-0.45, -0.15, 0.15, 0.45};  // m along x
constexpr std::array<double, E::kTubes> kTubeLean = {-0.26, -0.08, 0.10, 0.27};    // x per y
constexpr std::array<double, E::kTubes> kTubeDepth = {0.05, -0.06, 0.07, -0.04};   // z per y

Vec3d tube_position(std::uint32_t tube, const Vec3d& rack) {
    return rack + Vec3d{kTubeOffset[tube], 0.0, 0.0};
}

/// Each tube leans outwards, and all lean back towards the middle as the rack nears an end.
Vec3d tube_direction(std::uint32_t tube, const Vec3d& rack) {
    return normalized(Vec3d{kTubeLean[tube] - 0.025 * rack.x, 1.0, kTubeDepth[tube]});
}

EmitterDesc tube_emitter(std::uint32_t tube) {
    const Vec3d rack = FireworksGame<double>::rack_position(0.0);
    EmitterDesc e;
    e.shape = EmitterShape::Point;
    e.position = tube_position(tube, rack);
    e.direction = tube_direction(tube, rack);
    e.spread = 0.04;            // rad
    e.rate = 0.0;               // rockets only from World::emit
    e.speed = {15.0, 17.5};     // m/s: bursts at 11-14 m
    e.lifetime = {1.25, 1.45};  // s, the fuse
    e.mass = {0.25, 0.25};      // kg: drag hardly slows a rocket
    return e;
}

struct SparkKind {
    std::uint32_t count;
    Range speed;     // m/s
    Range lifetime;  // s
};

// gold willow: slow and long-lived, falls to the ground and crackles; red peony: a fast, even
// shell; cyan chrysanthemum: every speed, a filled ball; violet ring: a thin shell.
constexpr std::array<SparkKind, E::kTubes> kSparks = {
    SparkKind{220, {3.5, 6.0}, {2.6, 3.8}},
    SparkKind{170, {6.5, 7.5}, {1.8, 2.6}},
    SparkKind{200, {1.5, 8.0}, {2.0, 3.0}},
    SparkKind{150, {5.8, 6.2}, {2.2, 3.2}},
};

EmitterDesc spark_emitter(std::uint32_t tube) {
    EmitterDesc e;
    e.trigger = EmitterTrigger::Death;
    e.parent = EmitterId{E::kFirstTube + tube};
    e.count = kSparks[tube].count;
    e.shape = EmitterShape::SphereSurface;
    e.radius = 0.05;              // m
    e.spread = std::numbers::pi;  // every direction
    e.speed = kSparks[tube].speed;
    e.lifetime = kSparks[tube].lifetime;
    e.mass = {0.02, 0.02};     // kg: drag 0.015 kg/s slows a spark by 0.75/s
    e.inherit_velocity = 0.4;  // the shell drifts with the rocket
    return e;
}

EmitterDesc crackle_emitter() {
    EmitterDesc e;
    e.trigger = EmitterTrigger::Impact;
    e.parent = EmitterId{E::kFirstSparks};  // gold sparks only
    e.count = 3;
    e.shape = EmitterShape::Point;
    e.spread = 1.1;  // rad about +Y
    e.speed = {0.8, 2.2};
    e.lifetime = {0.15, 0.4};
    e.mass = {0.01, 0.01};
    e.inherit_velocity = 0.2;  // after the bounce
    return e;
}

}  // namespace

scene::SceneDesc fireworks_scene() {
    scene::SceneDesc sc;
    WorldDesc& w = sc.world;
    w.settings.dt = kDt;
    w.settings.seed = 7;
    w.settings.max_particles = 12000;  // bursts overlap: a few thousand sparks and embers at most
    w.settings.events = {.birth = false, .death = true, .impact = true};
    w.forces.push_back(GravityDesc{{0.0, -9.81, 0.0}});
    w.forces.push_back(DragDesc{0.015});
    w.planes.push_back(PlaneDesc{
        .point = {0.0, 0.0, 0.0}, .normal = {0.0, 1.0, 0.0}, .restitution = 0.35, .friction = 0.5});
    for (std::uint32_t k = 0; k < E::kTubes; ++k)
        w.emitters.push_back(tube_emitter(k));
    for (std::uint32_t k = 0; k < E::kTubes; ++k)
        w.emitters.push_back(spark_emitter(k));
    w.emitters.push_back(crackle_emitter());

    sc.camera.position = {0.0, 2.2, 27.0};
    sc.camera.target = {0.0, 8.0, 0.0};
    sc.camera.fov = 45.0;
    sc.camera.far = 200.0;

    scene::RenderDesc& look = sc.look;
    look.background = {0.006, 0.008, 0.025, 1.0};
    look.blend = scene::BlendMode::Additive;
    look.size_start = 0.34;
    look.size_end = 0.12;
    look.color_by = scene::ColorBy::Age;
    // Brightness over life; the colour and size come from the emitter.
    look.gradient = {
        {0.0, {1.0, 1.0, 1.0, 1.0}}, {0.55, {1.0, 1.0, 1.0, 0.85}}, {1.0, {1.0, 1.0, 1.0, 0.0}}};
    look.plane_color = {0.07, 0.07, 0.09, 1.0};
    look.plane_size = 40.0;
    look.grid_spacing = 2.0;
    // By emitter: rockets warm white and a little larger, each tube's sparks in its colour, the
    // crackle's embers pale gold and small.
    look.emitters.resize(E::kCount);
    for (std::uint32_t k = 0; k < E::kTubes; ++k) {
        look.emitters[E::kFirstTube + k] = {E::kRocketColour, 1.3};
        look.emitters[E::kFirstSparks + k] = {E::kTubeColour[k], 1.0};
    }
    look.emitters[E::kCrackle] = {{1.0, 0.9, 0.6, 1.0}, 0.45};
    sc.duration = 20.0;
    return sc;
}

template <typename T>
Vec3d FireworksGame<T>::rack_position(double t) {
    const double phase = 2.0 * std::numbers::pi * t / kRackPeriod;
    return {kRackAmplitude * std::sin(phase), kRackHeight, 0.0};
}

template <typename T>
StepStatus FireworksGame<T>::step(World<T>& world) {
    const std::uint64_t s = world.steps();
    // The rack is where it should be at the end of this step; rockets due in it start there
    // at the step's start (emit) and the tubes' motion is interpolated across the step.
    const Vec3d rack = rack_position(double(s + 1) * world.settings().dt);
    for (std::uint32_t k = 0; k < E::kTubes; ++k) {
        world.set_emitter_transform(EmitterId{E::kFirstTube + k}, tube_position(k, rack),
                                    tube_direction(k, rack));
    }
    const std::uint64_t in_cycle = s % kCycleSteps;
    for (const Launch& l : kScript) {
        if (launch_step(l) == in_cycle) {
            world.emit(EmitterId{E::kFirstTube + l.tube}, 1);
            ++stats_.rockets;
        }
    }
    const StepStatus status = world.step();
    if (status != StepStatus::NonFinite)
        react(world);
    return status;
}

template <typename T>
void FireworksGame<T>::react(const World<T>& world) {
    const double now = world.time();
    std::erase_if(flashes_, [now](const Flash& f) { return now - f.time > kFlashSeconds; });
    for (const Event& e : world.events()) {
        if (!e.source)
            continue;
        const std::uint32_t emitter = e.source->value;
        if (e.kind == EventKind::Death && E::is_rocket(emitter)) {
            ++stats_.bursts;
        } else if (e.kind == EventKind::Impact && E::is_spark(emitter)) {
            ++stats_.landings;
            const double speed = -dot(e.velocity, e.normal);
            if (speed >= kFlashMinSpeed) {
                flashes_.push_back({e.position, e.time, emitter, speed});
                ++stats_.flashes;
            }
        }
    }
}

template class FireworksGame<float>;
template class FireworksGame<double>;

}  // namespace gust::game
