// The scene fuzz_snapshot loads its inputs into, and make_snapshot_corpus takes its seeds from:
// small, with something in every part of a snapshot (explicit and emitted particles, springs,
// forces, planes, colliders, colliding particles, one of a radius of its own, a continuous
// emitter with bursts and a path, a death sub-emitter).
#pragma once

#include <cstdlib>
#include <string_view>

#include "gust/scene_loader.h"
#include "gust/world.h"

namespace gust::fuzz {

inline constexpr std::string_view kSnapshotScene = R"(
[simulation]
dt = 0.01
seed = 3
max_particles = 64

[[particles]]
position = [0.0, 1.0, 0.0]
pinned = true

[[particles]]
position = [0.5, 1.0, 0.0]
velocity = [0.0, 0.5, 0.0]
charge = 0.5

[[particles]]
position = [1.0, 1.0, 0.0]
radius = 0.08

[[springs]]
a = 0
b = 1
stiffness = 50.0
damping = 0.2

[[springs]]
a = 1
b = 2
stiffness = 50.0
damping = 0.2

[[forces]]
type = "gravity"
acceleration = [0.0, -9.81, 0.0]

[[forces]]
type = "drag"
coefficient = 0.05

[[planes]]
point = [0.0, 0.0, 0.0]
normal = [0.0, 1.0, 0.0]
restitution = 0.5
friction = 0.2

[[planes]]
point = [2.0, 0.0, 0.0]
normal = [-1.0, 0.0, 0.0]
restitution = 0.9

[[colliders]]
type = "sphere"
center = [0.6, 0.4, 0.0]
radius = 0.2
restitution = 0.7

[[colliders]]
type = "box"
center = [0.0, 1.0, 0.0]
half_extents = [3.0, 3.0, 3.0]
rotation = [0.0, 10.0, 0.0]
inside = true

[collisions]
radius = 0.05

[[emitters]]
shape = "cone"
position = [0.0, 0.5, 0.0]
direction = [0.2, 1.0, 0.0]
spread = 20.0
rate = 200.0
bursts = [{ time = 0.05, count = 5 }]
speed = [1.0, 2.0]
lifetime = [0.1, 0.4]
path = [[0.0, 0.0, 0.5, 0.0], [1.0, 1.0, 0.5, 0.0]]

[[emitters]]
trigger = "death"
parent = 0
count = 2
speed = 0.5
lifetime = 0.1
)";

/// The scene's description (the loader's own test: it must load).
inline const WorldDesc& snapshot_scene() {
    static const WorldDesc desc = [] {
        scene::LoadResult loaded = scene::parse_scene(kSnapshotScene, "snapshot_scene.toml");
        if (!loaded)
            std::abort();
        return loaded.scene->world;
    }();
    return desc;
}

}  // namespace gust::fuzz
