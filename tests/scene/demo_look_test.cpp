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
    // The column between the 2nd and 98th percentiles of height, in thirds.
    const ParticleStore<double>& s = world.particles();
    std::vector<double> heights(s.y.begin(), s.y.begin() + s.size());
    std::sort(heights.begin(), heights.end());
    const double low = heights[heights.size() / 50], high = heights[heights.size() * 49 / 50];
    const double third = (high - low) / 3.0;
    std::vector<double> bottom, top;
    double spin = 0.0;  // the mean angular velocity about the axis, rad/s
    for (std::size_t i = 0; i < s.size(); ++i) {
        const double r = std::hypot(s.x[i], s.z[i]);
        if (s.y[i] < low + third)
            bottom.push_back(r);
        else if (s.y[i] >= low + 2.0 * third)
            top.push_back(r);
        if (r > 0.1)
            spin += (s.z[i] * s.vx[i] - s.x[i] * s.vz[i]) / (r * r) / double(s.size());
    }
    const double narrow = radius80(bottom), wide = radius80(top);
    std::cout << "tornado demo at " << result.scene->duration << " s: " << s.size()
              << " particles from " << low << " to " << high << " m; 80% radius " << narrow
              << " m in the bottom third, " << wide << " m in the top third (x " << wide / narrow
              << "); turning at " << spin << " rad/s\n";
    CHECK(wide >= 2.0 * narrow);
    CHECK(std::abs(spin) > 0.5);
    CHECK(high - low > 6.0);  // a column, not a puddle
}
