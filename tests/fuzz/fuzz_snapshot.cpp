// libFuzzer target: arbitrary bytes -> World::load_state on a fresh world of a fixed scene
// (snapshot_scene.h), then a step. A snapshot the world accepts must also come back out: its
// save_state loads into another fresh world.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "tests/fuzz/snapshot_scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const gust::WorldDesc& desc = gust::fuzz::snapshot_scene();
    gust::World<double> world = gust::World<double>::create(desc).value();
    if (!world.load_state(std::span<const std::uint8_t>(data, size)))
        return 0;
    (void)world.step();

    const std::vector<std::uint8_t> saved = world.save_state();
    gust::World<double> again = gust::World<double>::create(desc).value();
    if (!again.load_state(saved))
        __builtin_trap();  // save_state wrote what load_state refuses
    return 0;
}
