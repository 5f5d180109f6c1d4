// The fireworks show: `gust run --demo fireworks`, a small game written against <gust/physics.h>
// only. A rack of four mortar tubes slides along the ground (World::set_emitter_transform);
// rockets leave it at scripted steps (World::emit); a rocket's death at the end of its fuse
// bursts into sparks of its tube's colour (a Death sub-emitter per tube); the sparks fall under
// gravity and light drag and bounce on the ground (restitution, friction), the gold ones
// crackling where they land (an Impact sub-emitter). The game reads each step's events: a spark
// that lands makes a flash where it hit, and the landings and bursts are counted.
//
// Everything is a function of the step count: the script is a table of steps in a 10 s cycle
// and the rack's pose a function of simulated time, so the show replays bit for bit, a snapshot
// of its world resumes it, and no wall clock is read.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "gust/physics.h"
#include "gust/scene_desc.h"

namespace gust::game {

/// The demo's name on the command line.
inline constexpr const char* kFireworksDemo = "fireworks";

/// The show's scene, built in code: its world (with death and impact events on), camera and
/// look. `duration` is 20 s (two cycles of the script).
scene::SceneDesc fireworks_scene();

/// What each emitter of fireworks_scene() is: the index of EmitterDesc in WorldDesc::emitters,
/// which is also the EmitterId and ParticleStore::emitter - 1.
struct FireworksEmitters {
    static constexpr std::uint32_t kTubes = 4;
    static constexpr std::uint32_t kFirstTube = 0;    // 0..3: the rack's tubes (rockets)
    static constexpr std::uint32_t kFirstSparks = 4;  // 4..7: tube k's burst is emitter 4 + k
    static constexpr std::uint32_t kCrackle = 8;      // embers where a gold spark lands
    static constexpr std::uint32_t kCount = 9;
    /// Each tube's colour (gold, red, cyan, violet), which its sparks and flashes take.
    static constexpr scene::Rgba kTubeColour[kTubes] = {
        {1.00, 0.72, 0.25, 1.0},
        {1.00, 0.22, 0.18, 1.0},
        {0.25, 0.85, 1.00, 1.0},
        {0.78, 0.40, 1.00, 1.0},
    };
    static constexpr scene::Rgba kRocketColour{1.0, 0.85, 0.6, 1.0};
    static bool is_rocket(std::uint32_t emitter) { return emitter < kFirstSparks; }
    static bool is_spark(std::uint32_t emitter) {
        return emitter >= kFirstSparks && emitter < kFirstSparks + kTubes;
    }
};

/// What the game has counted since it started.
struct FireworksStats {
    std::uint64_t rockets = 0;   // rockets fired (World::emit calls)
    std::uint64_t bursts = 0;    // rocket deaths, each a burst of sparks
    std::uint64_t landings = 0;  // impact events of sparks (every bounce counts)
    std::uint64_t flashes = 0;   // flashes made (landings fast enough to show)
};

/// The game's reaction to a spark landing: drawn as a glow on the ground for kFlashSeconds.
struct Flash {
    Vec3d position;             // m, the contact point
    double time = 0.0;          // s, the time of impact
    std::uint32_t emitter = 0;  // the spark's emitter (its colour)
    double speed = 0.0;         // m/s, the spark's speed into the ground
};

template <typename T>
class FireworksGame {
public:
    static constexpr double kFlashSeconds = 0.3;        // s, how long a flash shows
    static constexpr double kFlashMinSpeed = 1.0;       // m/s, slower landings make no flash
    static constexpr std::uint64_t kCycleSteps = 2400;  // the script repeats every 10 s

    /// One fixed step of the show on a world built from fireworks_scene().world: the script
    /// (move the rack, fire the rockets due in this step), World::step(), then the reaction to
    /// the step's events. Everything before World::step() depends only on world.steps().
    [[nodiscard]] StepStatus step(World<T>& world);

    const FireworksStats& stats() const { return stats_; }
    /// The flashes of the last kFlashSeconds, oldest first.
    std::span<const Flash> flashes() const { return flashes_; }

    /// The rack's centre at simulated time t (s): it slides along x on the ground.
    static Vec3d rack_position(double t);

private:
    void react(const World<T>& world);

    FireworksStats stats_;
    std::vector<Flash> flashes_;
};

extern template class FireworksGame<float>;
extern template class FireworksGame<double>;

}  // namespace gust::game
