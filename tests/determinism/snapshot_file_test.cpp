// Snapshot and restore through a file: `gust simulate --steps 5000 --save-state F` and then
// `gust simulate --load-state F --steps 5000 --hash` print the committed hash of 10000 steps.
#include <catch2/catch.hpp>

#include <fstream>

#include "tests/determinism/cli_support.h"
#include "tests/determinism/demo_worlds.h"

namespace {

using namespace gust::test;

std::uint64_t resumed_hash(const std::string& scene, const std::string& precision) {
    const auto dir = scratch_dir("snapshot_" + scene + "_" + precision);
    const std::string file = (dir / "state.bin").string();
    const std::string half = std::to_string(kSnapshotStep);
    run_ok({kGust, "simulate", demo_path(scene), "--steps", half, "--precision", precision,
            "--save-state", file});
    REQUIRE(std::filesystem::file_size(file) > 0);
    return printed_hash(run_ok({kGust, "simulate", demo_path(scene), "--steps",
                                std::to_string(kCommittedSteps - kSnapshotStep), "--precision",
                                precision, "--load-state", file, "--hash"}));
}

}  // namespace

// Two scenes: the fountain (emitters, ages and deaths: the most state) and the box (resting
// contact). The other scenes are snapshotted in process (committed_hash_test.cpp); the file is
// the same bytes.
TEST_CASE("the fountain saved by gust simulate at step 5000 resumes to the committed hash",
          "[determinism]") {
    const std::uint64_t hash = resumed_hash("fountain", "double");
    if (!update_goldens())
        check_committed_hash("fountain", "double", kCommittedSteps, hash);
}

TEST_CASE("the box saved by gust simulate at step 5000 resumes to the committed hash",
          "[determinism]") {
    const std::uint64_t hash = resumed_hash("box", "float");
    if (!update_goldens())
        check_committed_hash("box", "float", kCommittedSteps, hash);
}

TEST_CASE("gust simulate --load-state refuses another scene's snapshot with exit 2",
          "[determinism]") {
    const auto dir = scratch_dir("snapshot_other_scene");
    const std::string file = (dir / "state.bin").string();
    run_ok({kGust, "simulate", demo_path("box"), "--steps", "10", "--save-state", file});
    const auto r = run_process({kGust, "simulate", demo_path("fountain"), "--steps", "10",
                                "--load-state", file, "--hash"});
    INFO(r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find("is not a snapshot of this scene") != std::string::npos);
    const auto p = run_process({kGust, "simulate", demo_path("box"), "--steps", "10", "--precision",
                                "float", "--load-state", file});
    INFO(p.output);
    CHECK(p.exit_code == 2);
}

TEST_CASE("gust simulate --load-state of a missing file exits 1 and writes nothing",
          "[determinism]") {
    const auto dir = scratch_dir("snapshot_missing");
    const auto r =
        run_process({kGust, "simulate", demo_path("box"), "--steps", "10", "--load-state",
                     (dir / "nope.bin").string(), "--save-state", (dir / "out.bin").string()});
    INFO(r.output);
    CHECK(r.exit_code == 1);
    CHECK_FALSE(std::filesystem::exists(dir / "out.bin"));
}
