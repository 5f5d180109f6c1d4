// The fireworks game (game/fireworks.h) in process: its script, its reaction to the world's
// events, and its replay; and `gust run --demo fireworks` as a real process.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "game/demo_scenes.h"
#include "game/fireworks.h"
#include "tests/support/process.h"

namespace fs = std::filesystem;

namespace {

using namespace gust;
using game::FireworksEmitters;
using game::FireworksGame;

/// What the world's events say, counted by the test, beside what the game counted.
struct Tally {
    std::uint64_t spark_impacts = 0;
    std::uint64_t rocket_deaths = 0;
    std::uint64_t flashes_seen = 0;  // the most flashes alive after a step
    std::set<double> rocket_birth_x;
};

template <typename T>
Tally play(World<T>& world, FireworksGame<T>& game, std::uint64_t steps) {
    Tally tally;
    std::set<std::uint32_t> rockets_seen;
    while (world.steps() < steps) {
        REQUIRE(game.step(world) == StepStatus::Ok);
        for (const Event& e : world.events()) {
            REQUIRE(e.source);
            if (e.kind == EventKind::Impact && FireworksEmitters::is_spark(e.source->value))
                ++tally.spark_impacts;
            if (e.kind == EventKind::Death && FireworksEmitters::is_rocket(e.source->value))
                ++tally.rocket_deaths;
        }
        tally.flashes_seen = std::max<std::uint64_t>(tally.flashes_seen, game.flashes().size());
        const ParticleStore<T>& p = world.particles();
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (FireworksEmitters::is_rocket(p.emitter[i] - 1) &&
                rockets_seen.insert(p.id[i]).second)
                tally.rocket_birth_x.insert(double(p.x[i]));
        }
    }
    return tally;
}

}  // namespace

TEST_CASE("the fireworks count every spark landing the world reports, and flash for them",
          "[fireworks]") {
    World<double> world = World<double>::create(game::fireworks_scene().world).value();
    FireworksGame<double> show;
    const Tally tally = play(world, show, 6 * 240);  // 6 s
    const game::FireworksStats& stats = show.stats();
    INFO("rockets " << stats.rockets << ", bursts " << stats.bursts << ", landings "
                    << stats.landings << ", flashes " << stats.flashes);
    CHECK(stats.landings > 100);
    CHECK(stats.landings == tally.spark_impacts);
    CHECK(stats.bursts == tally.rocket_deaths);
    CHECK(stats.flashes > 0);
    CHECK(stats.flashes <= stats.landings);
    CHECK(tally.flashes_seen > 0);
    // Rockets fired at 0, 0.15, ..., 5.6 s: 12 by 6 s, and every one fired before 4.55 s has
    // burst (fuses are at most 1.45 s).
    CHECK(stats.rockets == 12);
    CHECK(stats.bursts >= 10);
    CHECK(stats.bursts <= stats.rockets);
    // The rack slides: no two rockets left from the same place.
    CHECK(tally.rocket_birth_x.size() == stats.rockets);
    const auto [lo, hi] =
        std::minmax_element(tally.rocket_birth_x.begin(), tally.rocket_birth_x.end());
    CHECK(*hi - *lo > 5.0);
}

TEST_CASE("a fireworks flash fades after its time and sits where a spark hit the ground",
          "[fireworks]") {
    World<double> world = World<double>::create(game::fireworks_scene().world).value();
    FireworksGame<double> show;
    bool seen = false;
    while (world.steps() < 6 * 240) {
        REQUIRE(show.step(world) == StepStatus::Ok);
        for (const game::Flash& f : show.flashes()) {
            seen = true;
            CHECK(std::abs(f.position.y) < 1e-6);
            CHECK(f.speed >= FireworksGame<double>::kFlashMinSpeed);
            CHECK(world.time() - f.time <= FireworksGame<double>::kFlashSeconds);
            CHECK(FireworksEmitters::is_spark(f.emitter));
        }
    }
    CHECK(seen);
}

TEST_CASE("the fireworks replay: two shows, and float and double, agree on their script",
          "[fireworks]") {
    World<double> a = World<double>::create(game::fireworks_scene().world).value();
    World<double> b = World<double>::create(game::fireworks_scene().world).value();
    World<float> f = World<float>::create(game::fireworks_scene().world).value();
    FireworksGame<double> show_a, show_b;
    FireworksGame<float> show_f;
    play(a, show_a, 3 * 240);
    play(b, show_b, 3 * 240);
    play(f, show_f, 3 * 240);
    CHECK(a.state_hash() == b.state_hash());
    CHECK(show_a.stats().landings == show_b.stats().landings);
    CHECK(show_f.stats().rockets == show_a.stats().rockets);
    CHECK(show_f.stats().bursts == show_a.stats().bursts);
}

TEST_CASE("fireworks is one of the demos", "[fireworks]") {
    const std::vector<std::string_view> names = game::demo_names();
    CHECK(std::find(names.begin(), names.end(), "fireworks") != names.end());
    CHECK_THAT(game::demo_scene_names(), Catch::Contains("fireworks"));
    CHECK(game::is_code_demo("fireworks"));
    CHECK_FALSE(game::is_code_demo("fountain"));
    scene::LoadOptions options;
    options.seed = 11;
    options.threads = 2;
    const auto scene = game::load_demo_scene("fireworks", options);
    REQUIRE(scene);
    REQUIRE(*scene);
    CHECK(scene->scene->world.settings.seed == 11);
    CHECK(scene->scene->world.settings.threads == 2);
    CHECK_FALSE(game::load_demo_scene("nosuch"));
}

TEST_CASE("gust run --demo fireworks writes its frames and its counts in --stats",
          "[fireworks][run]") {
    const fs::path out = fs::temp_directory_path() / "gust_run_test_fireworks";
    const fs::path stats = fs::temp_directory_path() / "gust_run_test_fireworks.json";
    fs::remove_all(out);
    fs::remove(stats);
    // 4 s at 5 frames/s: the opening salvo has burst and landed.
    const auto r = gust::test::run_process({GUST_EXE, "run", "--demo", "fireworks", "--frames",
                                            "21", "--fps", "5", "--size", "96x64", "--out",
                                            out.string(), "--stats", stats.string(), "--quiet"});
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK(fs::exists(out / "frame_000020.png"));
    const std::string text = gust::test::read_text(stats.string());
    INFO(text);
    const nlohmann::json json = nlohmann::json::parse(text);
    REQUIRE(json.contains("fireworks"));
    // The same counts as the game in process after 960 steps.
    World<double> world = World<double>::create(game::fireworks_scene().world).value();
    FireworksGame<double> show;
    while (world.steps() < 960)
        REQUIRE(show.step(world) == StepStatus::Ok);
    const game::FireworksStats& s = show.stats();
    CHECK(s.landings > 0);
    CHECK(json["fireworks"].at("rockets") == s.rockets);
    CHECK(json["fireworks"].at("bursts") == s.bursts);
    CHECK(json["fireworks"].at("landings") == s.landings);
    CHECK(json["fireworks"].at("flashes") == s.flashes);
    char hash[32];
    std::snprintf(hash, sizeof hash, "0x%016llx", (unsigned long long)world.state_hash());
    CHECK(json.at("state_hash") == hash);
}

TEST_CASE("an unknown demo's error lists fireworks among the demos", "[fireworks][run]") {
    const auto r = gust::test::run_process({GUST_EXE, "run", "--demo", "nosuch", "--frames", "1"});
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Catch::Contains("the demos are: aurora, box, cloth, fireworks, fountain, "
                                         "smoke, tornado"));
    const auto help = gust::test::run_process({GUST_EXE, "run", "--help"});
    CHECK_THAT(help.output, Catch::Contains("fireworks"));
}
