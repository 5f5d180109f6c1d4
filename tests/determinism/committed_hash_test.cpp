// The committed state hash of every demo (the scene files and the code-driven fireworks) after
// 10000 steps, in float and double, and the same hash from a snapshot taken at step 5000 and
// restored into a fresh world; and the committed hashes after 480 steps (what another compiler
// at -O0 can afford to check).
#include <catch2/catch.hpp>

#include <algorithm>
#include <vector>

#include "tests/determinism/demo_worlds.h"

namespace {

using namespace gust;
using namespace gust::test;

/// One run serves both checks: the uninterrupted world passes step 5000 (the snapshot) on its
/// way to 10000, and a fresh world restored from the snapshot must arrive at the same hash. The
/// fireworks' game keeps no state that steps the world (its script is a function of the step
/// count), so a fresh game drives the restored world on.
template <typename T>
void check_scene(const std::string& name) {
    DemoRun<T> run(name);
    step_to(run, kSnapshotStep);
    const std::vector<std::uint8_t> snapshot = run.world.save_state();
    const std::uint64_t hash_at_snapshot = run.world.state_hash();
    step_to(run, kCommittedSteps);
    const std::uint64_t uninterrupted = run.world.state_hash();
    check_committed_hash(name, precision_name<T>(), kCommittedSteps, uninterrupted);

    DemoRun<T> restored(name);
    REQUIRE(restored.world.load_state(snapshot));
    CHECK(restored.world.steps() == kSnapshotStep);
    CHECK(hex64(restored.world.state_hash()) == hex64(hash_at_snapshot));
    step_to(restored, kCommittedSteps);
    INFO("restored from the snapshot at step " << kSnapshotStep);
    CHECK(hex64(restored.world.state_hash()) == hex64(uninterrupted));
}

}  // namespace

TEST_CASE("every demo, the code-driven fireworks too, has committed hashes", "[determinism]") {
    const std::vector<std::string> names = demo_names();
    CHECK(names.size() == 7);
    CHECK(std::find(names.begin(), names.end(), "fireworks") != names.end());
    const HashTable table = parse_hash_table(read_approved(kStateHashFile));
    for (const std::string& name : names) {
        INFO(name);
        for (const char* precision : {"float", "double"}) {
            for (const std::uint64_t steps : {kShortSteps, kCommittedSteps}) {
                INFO(hash_key(precision, steps));
                const auto scene = table.find(name);
                CHECK((scene != table.end() && scene->second.count(hash_key(precision, steps))));
            }
        }
    }
}

// The 10 000-step runs are one test case a demo, named after it: CTest runs them in parallel,
// and scripts/test-determinism-clang picks the box's by name.
TEMPLATE_TEST_CASE(
    "aurora reaches its committed state hash at step 10000 and again from a snapshot",
    "[determinism]", float, double) {
    check_scene<TestType>("aurora");
}

TEMPLATE_TEST_CASE("box reaches its committed state hash at step 10000 and again from a snapshot",
                   "[determinism]", float, double) {
    check_scene<TestType>("box");
}

TEMPLATE_TEST_CASE("cloth reaches its committed state hash at step 10000 and again from a snapshot",
                   "[determinism]", float, double) {
    check_scene<TestType>("cloth");
}

TEMPLATE_TEST_CASE(
    "fireworks reaches its committed state hash at step 10000 and again from a snapshot",
    "[determinism]", float, double) {
    check_scene<TestType>("fireworks");
}

TEMPLATE_TEST_CASE(
    "fountain reaches its committed state hash at step 10000 and again from a snapshot",
    "[determinism]", float, double) {
    check_scene<TestType>("fountain");
}

TEMPLATE_TEST_CASE("smoke reaches its committed state hash at step 10000 and again from a snapshot",
                   "[determinism]", float, double) {
    check_scene<TestType>("smoke");
}

TEMPLATE_TEST_CASE(
    "tornado reaches its committed state hash at step 10000 and again from a snapshot",
    "[determinism]", float, double) {
    check_scene<TestType>("tornado");
}

TEMPLATE_TEST_CASE("every demo reaches its committed state hash at step 480", "[determinism]",
                   float, double) {
    for (const std::string& name : demo_names()) {
        DYNAMIC_SECTION(name) {
            DemoRun<TestType> run(name);
            step_to(run, kShortSteps);
            check_committed_hash(name, precision_name<TestType>(), kShortSteps,
                                 run.world.state_hash());
        }
    }
}

// load_state checks precision, capacity and emitter count; the fountain and the box differ in
// capacity. (A scene that matches in all three is not told apart: docs/determinism.md.)
TEST_CASE("a snapshot of one scene is refused by a world of another", "[determinism]") {
    const World<double> fountain = World<double>::create(load_demo("fountain").world).value();
    World<double> box = World<double>::create(load_demo("box").world).value();
    const std::uint64_t before = box.state_hash();
    CHECK_FALSE(box.load_state(fountain.save_state()));
    CHECK(box.state_hash() == before);
    World<float> fountain_float = World<float>::create(load_demo("fountain").world).value();
    CHECK_FALSE(fountain_float.load_state(fountain.save_state()));
}

TEST_CASE("a truncated snapshot is refused and leaves the world as it was", "[determinism]") {
    const scene::SceneDesc sc = load_demo("fountain");
    World<double> world = World<double>::create(sc.world).value();
    step_to(world, 240);
    std::vector<std::uint8_t> snapshot = world.save_state();
    step_to(world, 250);
    const std::uint64_t before = world.state_hash();
    snapshot.pop_back();
    CHECK_FALSE(world.load_state(snapshot));
    CHECK(world.state_hash() == before);
}
