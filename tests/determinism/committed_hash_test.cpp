// The committed state hash of every demo scene after 10000 steps, in float and double, and the
// same hash from a snapshot taken at step 5000 and restored into a fresh world; and the
// committed hashes after 480 steps (what another compiler at -O0 can afford to check).
#include <catch2/catch.hpp>

#include <vector>

#include "tests/determinism/demo_worlds.h"

namespace {

using namespace gust;
using namespace gust::test;

/// One run serves both checks: the uninterrupted world passes step 5000 (the snapshot) on its
/// way to 10000, and a fresh world restored from the snapshot must arrive at the same hash.
template <typename T>
void check_scene(const std::string& name) {
    const scene::SceneDesc sc = load_demo(name);
    World<T> world = World<T>::create(sc.world).value();
    step_to(world, kSnapshotStep);
    const std::vector<std::uint8_t> snapshot = world.save_state();
    const std::uint64_t hash_at_snapshot = world.state_hash();
    step_to(world, kCommittedSteps);
    const std::uint64_t uninterrupted = world.state_hash();
    check_committed_hash(name, precision_name<T>(), kCommittedSteps, uninterrupted);

    World<T> restored = World<T>::create(sc.world).value();
    REQUIRE(restored.load_state(snapshot));
    CHECK(restored.steps() == kSnapshotStep);
    CHECK(hex64(restored.state_hash()) == hex64(hash_at_snapshot));
    step_to(restored, kCommittedSteps);
    INFO("restored from the snapshot at step " << kSnapshotStep);
    CHECK(hex64(restored.state_hash()) == hex64(uninterrupted));
}

}  // namespace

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
    "fountain reaches its committed state hash at step 10000 and again from a snapshot",
    "[determinism]", float, double) {
    check_scene<TestType>("fountain");
}

TEMPLATE_TEST_CASE(
    "tornado reaches its committed state hash at step 10000 and again from a snapshot",
    "[determinism]", float, double) {
    check_scene<TestType>("tornado");
}

TEMPLATE_TEST_CASE("every demo reaches its committed state hash at step 480", "[determinism]",
                   float, double) {
    for (const std::string name : {"aurora", "box", "cloth", "fountain", "tornado"}) {
        SECTION(name) {
            World<TestType> world = World<TestType>::create(load_demo(name).world).value();
            step_to(world, kShortSteps);
            check_committed_hash(name, precision_name<TestType>(), kShortSteps, world.state_hash());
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
