// ParticleView, the glue from a World to what is drawn: flipbook frames over a particle's life;
// and the textures the demos carry.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "engine/render/png_io.h"
#include "game/demo_scenes.h"
#include "game/particle_view.h"
#include "gust/scene_loader.h"

using namespace gust;

TEST_CASE("a flipbook frame is floor(age / lifetime * frames), and frame 0 for the immortal",
          "[view][texture]") {
    // An explicit particle that never dies, and an emitter whose particles live 1 s.
    const auto loaded = scene::parse_scene(R"([simulation]
dt = 0.01
[[particles]]
position = [0.0, 1.0, 0.0]
[[emitters]]
position = [0.0, 0.0, 0.0]
rate = 50.0
speed = 1.0
lifetime = 1.0
[render]
texture = "../../assets/scenes/smoke_flipbook.png"
flipbook = [4, 3]
)",
                                           GUST_SOURCE_DIR "/tests/game_run/inline.toml");
    std::string errors;
    for (const auto& e : loaded.errors)
        errors += e.to_string() + "\n";
    INFO(errors);
    REQUIRE(loaded);
    World<double> world = World<double>::create(loaded.scene->world).value();
    for (int i = 0; i < 95; ++i)
        world.step();
    game::ParticleView<double> view(loaded.scene->look);
    game::ParticleDraw draw;
    view.build(world, 1.0, draw);
    const ParticleStore<double>& s = world.particles();
    REQUIRE(s.size() > 40);
    REQUIRE(draw.frames.size() == s.size());
    std::uint32_t highest = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        INFO("slot " << i << ", id " << s.id[i]);
        if (!std::isfinite(s.lifetime[i])) {
            CHECK(draw.frames[i] == 0);
            continue;
        }
        const double life = s.age[i] / s.lifetime[i];
        CHECK(draw.frames[i] == std::uint32_t(std::floor(life * 12.0)));
        highest = std::max(highest, draw.frames[i]);
    }
    CHECK(highest == 11);  // the oldest, 0.94 s of 1 s, show the last frame
}

TEST_CASE("a trail follows one particle by id through deaths and swap-removals", "[view][trail]") {
    // Particles fly straight out at 1-3 m/s (no forces) and die after 0.2-0.6 s, so slots are
    // swap-removed every frame. A path kept by slot would jump between particles, metres apart;
    // kept by id, no segment of a trail is longer than a frame's flight, 3 m/s / 30 frames/s.
    const auto loaded = scene::parse_scene(R"([simulation]
dt = 0.004166666666666667
seed = 4
[[emitters]]
shape = "sphere"
position = [0.0, 0.0, 0.0]
radius = 0.01
rate = 600.0
speed = [1.0, 3.0]
lifetime = [0.2, 0.6]
[render]
trail = 0.2
)",
                                           "inline.toml");
    std::string errors;
    for (const auto& e : loaded.errors)
        errors += e.to_string() + "\n";
    INFO(errors);
    REQUIRE(loaded);
    World<double> world = World<double>::create(loaded.scene->world).value();
    game::ParticleView<double> view(loaded.scene->look);
    game::ParticleDraw draw;
    constexpr double kFps = 30.0;
    constexpr int kStepsPerFrame = 8;  // 240 steps/s
    std::size_t strips = 0, longest_strip = 0;
    double longest = 0.0;
    for (int frame = 0; frame < 45; ++frame) {
        for (int k = 0; k < kStepsPerFrame; ++k) {
            if (k == kStepsPerFrame - 1)
                view.remember(world);
            world.step();
        }
        view.build(world, 1.0, draw);
        view.record_trails(world, draw, (frame + 1) / kFps, kFps);
        view.build_trails(draw);
        std::size_t first = 0;
        for (const std::uint32_t count : draw.trail_counts) {
            for (std::size_t v = first + 1; v < first + count; ++v) {
                const float* a = &draw.trail_positions[3 * (v - 1)];
                const float* b = &draw.trail_positions[3 * v];
                longest = std::max(longest, std::hypot(double(b[0] - a[0]), double(b[1] - a[1]),
                                                       double(b[2] - a[2])));
            }
            longest_strip = std::max<std::size_t>(longest_strip, count);
            first += count;
        }
        strips += draw.trail_counts.size();
        CHECK(first == draw.trail_colors.size());
    }
    CHECK(strips > 5000);
    CHECK(longest_strip == 8);  // 0.2 s at 30 frames/s: 7 samples and the one cut at 0.2 s
    CHECK(longest <= 3.0 / kFps * 1.001);
}

TEST_CASE("the smoke demo carries its texture: the bytes of assets/scenes/smoke_flipbook.png",
          "[view][texture][demo]") {
    const auto loaded = game::load_demo_scene("smoke");
    REQUIRE(loaded);
    std::string errors;
    for (const auto& e : loaded->errors)
        errors += e.to_string() + "\n";
    INFO(errors);
    REQUIRE(loaded->scene);
    const scene::RenderDesc& look = loaded->scene->look;
    CHECK(look.texture == "smoke_flipbook.png");
    std::ifstream file(GUST_SOURCE_DIR "/assets/scenes/smoke_flipbook.png", std::ios::binary);
    const std::vector<char> on_disk{std::istreambuf_iterator<char>(file),
                                    std::istreambuf_iterator<char>()};
    REQUIRE(on_disk.size() > 8);
    REQUIRE(look.texture_bytes.size() == on_disk.size());
    CHECK(std::equal(look.texture_bytes.begin(), look.texture_bytes.end(), on_disk.begin(),
                     [](std::uint8_t a, char b) { return a == std::uint8_t(b); }));
    const auto image = render::decode_png(look.texture_bytes, look.texture);
    REQUIRE(image);
    CHECK(image.value().width == 256);
    CHECK(image.value().height == 256);
}
