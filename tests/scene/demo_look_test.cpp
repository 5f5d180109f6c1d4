// What a demo must look like, measured on its particles: the tornado demo is a funnel, narrow at
// the ground and at least twice as wide aloft, and it turns.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>
#include <vector>

#include "gust/scene_loader.h"
#include "gust/world.h"

using namespace gust;

namespace {

/// The radius about the y axis that 80% of the given particles are within.
double radius80(std::vector<double> radii) {
    REQUIRE(radii.size() >= 100);
    std::sort(radii.begin(), radii.end());
    return radii[radii.size() * 8 / 10];
}

}  // namespace

TEST_CASE("the tornado demo is a funnel: at least twice as wide aloft as at the ground, turning",
          "[scene][demo]") {
    const auto result = scene::load_scene(GUST_SOURCE_DIR "/assets/scenes/tornado.toml");
    REQUIRE(result);
    World<double> world = World<double>::create(result.scene->world).value();
    const double dt = result.scene->world.settings.dt;
    const auto steps = std::uint64_t(std::llround(result.scene->duration / dt));
    for (std::uint64_t k = 0; k < steps; ++k)
        REQUIRE(world.step() == StepStatus::Ok);
    // ParticleStore::emitter is the emitter's index + 1: the dust is emitter 0, the debris 1.
    constexpr std::uint32_t kDust = 1, kDebris = 2;
    const ParticleStore<double>& s = world.particles();
    REQUIRE(s.has_emitter());
    // The dust column between the 2nd and 98th percentiles of height, in thirds.
    std::vector<double> heights;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s.emitter[i] == kDust)
            heights.push_back(s.y[i]);
    }
    REQUIRE(heights.size() >= 1000);
    std::sort(heights.begin(), heights.end());
    const double low = heights[heights.size() / 50], high = heights[heights.size() * 49 / 50];
    const double third = (high - low) / 3.0;
    std::vector<double> bottom, top;
    double spin = 0.0;  // the dust's mean angular velocity about the axis, rad/s
    // The debris: how many are aloft, and how far out they are near the ground and aloft.
    std::vector<double> debris_low, debris_high;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const double r = std::hypot(s.x[i], s.z[i]);
        if (s.emitter[i] == kDebris) {
            if (s.y[i] < 1.0)
                debris_low.push_back(r);
            else if (s.y[i] >= 4.0)
                debris_high.push_back(r);
            continue;
        }
        if (s.y[i] < low + third)
            bottom.push_back(r);
        else if (s.y[i] >= low + 2.0 * third)
            top.push_back(r);
        if (r > 0.1)
            spin += (s.z[i] * s.vx[i] - s.x[i] * s.vz[i]) / (r * r) / double(heights.size());
    }
    const double narrow = radius80(bottom), wide = radius80(top);
    std::cout << "tornado demo at " << result.scene->duration << " s: " << heights.size()
              << " dust particles from " << low << " to " << high << " m; 80% radius " << narrow
              << " m in the bottom third, " << wide << " m in the top third (x " << wide / narrow
              << "); turning at " << spin << " rad/s\n";
    CHECK(wide >= 2.0 * narrow);
    CHECK(std::abs(spin) > 0.5);
    CHECK(high - low > 6.0);  // a column, not a puddle
    // Debris swept in along the ground, carried up and out: some of it aloft, and aloft
    // farther from the axis than near the ground.
    std::cout << "debris: " << debris_low.size() << " below 1 m (80% radius "
              << radius80(debris_low) << " m), " << debris_high.size() << " above 4 m (80% radius "
              << radius80(debris_high) << " m)\n";
    CHECK(debris_high.size() >= 100);
    CHECK(radius80(debris_high) > radius80(debris_low));
}
