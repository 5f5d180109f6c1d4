// ParticleView, the glue from a World to what is drawn: flipbook frames over a particle's life.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>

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
texture = "../../assets/looks/smoke_flipbook.png"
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
