// `gust run` at 24, 30, 60 and 144 frames per second, offline and paced to the wall clock, ends
// in the state `gust simulate` reaches with no rendering at all: the hash of --stats equals the
// one of --hash after as many steps.
#include <catch2/catch.hpp>

#include <cstdint>

#include "tests/determinism/cli_support.h"
#include "tests/determinism/demo_worlds.h"

namespace {

using namespace gust::test;

/// 2 s of simulated time: 480 steps at dt = 1/240 s, reached at every frame rate tested (a frame
/// period of 1/24, 1/30, 1/60 or 1/144 s divides 2 s). Short because 144 frames/s means 289
/// rendered frames; the committed 10000-step hashes are the in-process tests'.
constexpr int kSeconds = 2;

std::uint64_t simulated_hash(const std::string& scene, std::uint64_t steps,
                             const std::string& precision) {
    return printed_hash(run_ok({kGust, "simulate", demo_path(scene), "--steps",
                                std::to_string(steps), "--precision", precision, "--hash"}));
}

void check_render_rates(const std::string& scene, const std::string& precision) {
    const std::uint64_t steps = kSeconds * 240;
    const std::string expected = hex64(simulated_hash(scene, steps, precision));
    for (const int fps : {24, 30, 60, 144}) {
        const auto dir = scratch_dir(scene + "_" + precision + "_" + std::to_string(fps));
        const std::string stats = (dir / "stats.json").string();
        run_ok({kGust, "run", "--demo", scene, "--fps", std::to_string(fps), "--frames",
                std::to_string(kSeconds * fps + 1), "--size", "48x32", "--precision", precision,
                "--out", (dir / "frames").string(), "--stats", stats, "--quiet"});
        const std::string json = read_text(stats);
        INFO(scene << " " << precision << " rendered at " << fps << " frames/s");
        REQUIRE(json_value(json, "steps") == std::to_string(steps));
        CHECK(json_value(json, "state_hash") == expected);
    }
}

}  // namespace

TEST_CASE("aurora has one state hash rendered at 24/30/60/144 frames/s or not at all",
          "[determinism]") {
    check_render_rates("aurora", "double");
}

TEST_CASE("box has one state hash rendered at 24/30/60/144 frames/s or not at all",
          "[determinism]") {
    check_render_rates("box", "double");
}

TEST_CASE("cloth has one state hash rendered at 24/30/60/144 frames/s or not at all",
          "[determinism]") {
    check_render_rates("cloth", "double");
}

TEST_CASE("fountain has one state hash rendered at 24/30/60/144 frames/s or not at all",
          "[determinism]") {
    check_render_rates("fountain", "double");
    check_render_rates("fountain", "float");
}

TEST_CASE("tornado has one state hash rendered at 24/30/60/144 frames/s or not at all",
          "[determinism]") {
    check_render_rates("tornado", "double");
}

TEST_CASE("a realtime render ends in the state an offline run of as many steps reaches",
          "[determinism]") {
    const auto dir = scratch_dir("realtime");
    const std::string stats = (dir / "stats.json").string();
    run_ok({kGust, "run", "--demo", "fountain", "--realtime", "--fps", "30", "--frames", "31",
            "--size", "48x32", "--out", (dir / "frames").string(), "--stats", stats, "--quiet"});
    const std::string json = read_text(stats);
    const std::uint64_t steps = std::stoull(json_value(json, "steps"));
    INFO("paced to the wall clock: " << steps << " steps, substeps "
                                     << json_value(json, "substeps_min") << "-"
                                     << json_value(json, "substeps_max"));
    REQUIRE(steps > 0);
    CHECK(json_value(json, "state_hash") == hex64(simulated_hash("fountain", steps, "double")));
}
