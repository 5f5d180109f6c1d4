// Negative controls: changes the golden comparison must catch. Each must FAIL tier B; a control
// that passes means the tolerance has become too loose to see a real regression.
//   - the next frame (0.2 s later) against the golden frame;
//   - a colour shift of 10/255, of the whole frame and of only what is drawn over the background;
//   - 1% of the particles left out of the frame (tier B catches it for three of the five demos;
//     see the last test for the two it cannot).
#include <catch2/catch.hpp>

#include <algorithm>
#include <map>

#include "gust/scene_loader.h"
#include "game/particle_view.h"
#include "tests/golden/golden_support.h"
#include "tests/golden/scene_painter.h"

namespace {

using namespace gust;
using namespace gust::test;

/// Fails the test, leaving the images behind, when `actual` passes the comparison with
/// `expected`.
void require_rejected(const std::string& name, const render::Image& actual,
                      const render::Image& expected) {
    const auto compared = render::compare_images(actual, expected);
    INFO(compared.error());
    REQUIRE(compared);
    const render::CompareResult& r = compared.value();
    std::string where;
    if (r.passed())
        where = write_failure_artifacts(name, actual, expected, "");
    INFO(name << ": " << render::summary(r) << "\n"
              << "the comparison should reject this and did not. " << where);
    CHECK_FALSE(r.passed());
}

render::Image golden(const std::string& scene) {
    INFO("no golden frame for " << scene << ": UPDATE_GOLDENS=1 renders it (tests/README.md)");
    return load_png(golden_png(scene));
}

void check_next_frame(const std::string& scene) {
    const fs::path dir = render_demo(scene, kGoldenFrame + 2, "next_frame");
    require_rejected("next_frame_" + scene, load_png(frame_path(dir, kGoldenFrame + 1)),
                     golden(scene));
}

/// Every colour channel moved by `shift` (down where up would leave [0, 255]), for the pixels
/// `selected` picks.
template <typename Select>
render::Image shifted(const render::Image& image, int shift, Select&& selected) {
    render::Image out = image;
    for (std::size_t i = 0; i < out.rgba.size(); i += 4) {
        if (!selected(&image.rgba[i]))
            continue;
        for (int c = 0; c < 3; ++c) {
            const int v = out.rgba[i + c];
            out.rgba[i + c] = std::uint8_t(v + shift <= 255 ? v + shift : v - shift);
        }
    }
    return out;
}

/// The most frequent colour: the background of every demo frame.
render::Rgba8 most_frequent(const render::Image& image) {
    std::map<render::Rgba8, std::size_t> count;
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x)
            ++count[image.pixel(x, y)];
    }
    return std::max_element(count.begin(), count.end(),
                            [](const auto& a, const auto& b) { return a.second < b.second; })
        ->first;
}

void check_colour_shift(const std::string& scene) {
    const render::Image expected = golden(scene);
    require_rejected("colour_shift_" + scene,
                     shifted(expected, 10, [](const std::uint8_t*) { return true; }), expected);
    const render::Rgba8 background = most_frequent(expected);
    const render::Image drawn_shifted = shifted(expected, 10, [&](const std::uint8_t* p) {
        return render::rgba8(p[0], p[1], p[2], p[3]) != background;
    });
    require_rejected("colour_shift_drawn_" + scene, drawn_shifted, expected);
}

/// The golden frame's state (480 steps, drawn at alpha 0 as frame 10 at 5 frames/s is) drawn
/// here with all its particles (expected) and with 1% of them left out (actual).
struct OnePercentRemoved {
    render::Image expected;
    render::Image actual;
};

OnePercentRemoved render_one_percent_removed(const std::string& scene) {
    scene::LoadResult loaded =
        scene::load_scene(GUST_SOURCE_DIR "/assets/scenes/" + scene + ".toml");
    REQUIRE(loaded);
    const scene::SceneDesc& sc = *loaded.scene;
    World<double> world = World<double>::create(sc.world).value();
    game::ParticleView<double> view(sc.look);
    const std::uint64_t steps = std::uint64_t(kGoldenFrame) * 240 / kGoldenFps;
    while (world.steps() < steps) {
        if (world.steps() + 1 == steps)
            view.remember(world);
        REQUIRE(world.step() != StepStatus::NonFinite);
    }
    game::ParticleDraw all;
    view.build(world, 0.0, all);
    const game::ParticleDraw fewer = without_one_percent(all);
    INFO(scene << ": " << all.sizes.size() << " particles, " << fewer.sizes.size() << " drawn");
    REQUIRE(all.sizes.size() >= 100);
    ScenePainter painter;
    const double t = world.time();
    OnePercentRemoved out;
    out.expected = painter.paint(sc, world, all, t, kGoldenSize, kGoldenSize);
    out.actual = painter.paint(sc, world, fewer, t, kGoldenSize, kGoldenSize);
    return out;
}

}  // namespace

TEST_CASE("the next frame of each demo fails against its golden frame", "[golden][negative]") {
    for (const std::string& scene : kGoldenScenes) {
        SECTION(scene) {
            check_next_frame(scene);
        }
    }
}

TEST_CASE("a colour shift of 10/255 fails against each golden frame", "[golden][negative]") {
    for (const std::string& scene : kGoldenScenes) {
        SECTION(scene) {
            check_colour_shift(scene);
        }
    }
}

TEST_CASE("1% of the particles removed from the aurora or the box or the fountain fails tier B",
          "[golden][negative]") {
    for (const std::string scene : {"aurora", "box", "fountain"}) {
        SECTION(scene) {
            const OnePercentRemoved frames = render_one_percent_removed(scene);
            require_rejected("one_percent_removed_" + scene, frames.actual, frames.expected);
        }
    }
}

// A known limit, pinned so that the documentation follows any change: tier B lets through any
// change confined to fewer than 0.1% of the pixels (65 at 256x256) that stays within 64/255 and
// 40 dB. 1% of the cloth is 4 sprites of a few pixels each, under its spring lines; 1% of the
// tornado is 100 of 10000 translucent dust particles that overlap others. Tier A (the digest)
// rejects both on a renderer with approved digests; on another renderer these would pass.
// tests/README.md and docs/determinism.md say so.
TEST_CASE("1% of the particles removed from the cloth or the tornado fails tier A only",
          "[golden][negative]") {
    for (const std::string scene : {"cloth", "tornado"}) {
        SECTION(scene) {
            const OnePercentRemoved frames = render_one_percent_removed(scene);
            CHECK(render::pixel_digest(frames.actual) != render::pixel_digest(frames.expected));
            const auto r = render::compare_images(frames.actual, frames.expected);
            REQUIRE(r);
            INFO(scene << ": " << render::summary(r.value())
                       << "\nIf tier B now rejects this, move the scene to the test above and "
                          "update tests/README.md and docs/determinism.md.");
            CHECK(r.value().passed());
        }
    }
}
