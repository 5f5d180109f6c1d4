#include "engine/render/renderer.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <span>
#include <vector>

#include "engine/core/hash.h"
#include "render_fixture.h"

using namespace gust;
using namespace gust::render;
using gust::render::test::covered_count;
using gust::render::test::covered_fraction;
using gust::render::test::RenderFixture;

namespace {

constexpr Rgba8 kBlack = rgba8(0, 0, 0);

/// Looking down -z at the origin from 5 m, 45 degrees vertical field of view.
FrameSettings front_view(int width, int height, Rgba8 clear = kBlack) {
    FrameSettings s;
    s.width = width;
    s.height = height;
    s.clear_colour = clear;
    s.camera.position = {0.0f, 0.0f, 5.0f};
    s.camera.target = {0.0f, 0.0f, 0.0f};
    s.camera.fov_y_deg = 45.0f;
    return s;
}

/// Expected sprite diameter in px for a particle of `size` m at `distance` m in front_view.
double expected_diameter_px(int height, double size, double distance) {
    const double focal = 1.0 / std::tan(22.5 * 3.14159265358979 / 180.0);
    return size * 0.5 * height * focal / distance;
}

struct Centroid {
    double x = 0.0;
    double y = 0.0;
};

Centroid covered_centroid(const Image& image, Rgba8 background) {
    Centroid c;
    double n = 0.0;
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            if (image.pixel(x, y) != background) {
                c.x += x + 0.5;
                c.y += y + 0.5;
                n += 1.0;
            }
        }
    }
    REQUIRE(n > 0.0);
    return {c.x / n, c.y / n};
}

bool all_opaque(const Image& image) {
    for (std::size_t i = 3; i < image.rgba.size(); i += 4) {
        if (image.rgba[i] != 255) {
            return false;
        }
    }
    return true;
}

}  // namespace

TEST_CASE("a cleared frame is the clear colour everywhere", "[renderer]") {
    RenderFixture f;
    const Rgba8 clear = rgba8(32, 64, 96);
    const Image image = f.render(front_view(64, 48, clear), [](Renderer&) {});
    REQUIRE(image.width == 64);
    REQUIRE(image.height == 48);
    REQUIRE(image.rgba.size() == 64u * 48u * 4u);
    CHECK(covered_fraction(image, clear) == 0.0);
}

TEST_CASE("a particle is a round sprite of its perspective size in its colour", "[renderer]") {
    RenderFixture f;
    const float position[] = {0.0f, 0.0f, 0.0f};
    const Rgba8 colour = rgba8(200, 100, 50);
    const float size = 1.0f;
    const Image image = f.render(front_view(200, 200), [&](Renderer& r) {
        r.draw_particles({.positions = position,
                          .colours = {&colour, 1},
                          .sizes = {&size, 1},
                          .softness = 0.0f});
    });
    const double d = expected_diameter_px(200, 1.0, 5.0);  // 48.3 px
    const double disc_area = 3.14159265358979 * d * d / 4.0;
    const double covered = double(covered_count(image, kBlack));
    INFO("covered " << covered << " px, disc " << disc_area << " px");
    CHECK(covered > 0.9 * disc_area);
    CHECK(covered < 1.1 * disc_area);
    // Round: the corners of its bounding square are empty, its centre is its colour.
    const int half = int(d / 2.0);
    CHECK(image.pixel(100 - half + 2, 100 - half + 2) == kBlack);
    CHECK(image.pixel(100 + half - 3, 100 + half - 3) == kBlack);
    CHECK(image.pixel(100, 100) == colour);
    CHECK(all_opaque(image));
}

TEST_CASE("a particle twice as far away covers a quarter of the pixels", "[renderer]") {
    RenderFixture f;
    const Rgba8 colour = rgba8(255, 255, 255);
    const float size = 1.0f;
    auto covered_at = [&](float z) {
        const float position[] = {0.0f, 0.0f, z};
        return double(covered_count(f.render(front_view(200, 200),
                                             [&](Renderer& r) {
                                                 r.draw_particles({.positions = position,
                                                                   .colours = {&colour, 1},
                                                                   .sizes = {&size, 1},
                                                                   .softness = 0.0f});
                                             }),
                                    kBlack));
    };
    const double near_px = covered_at(0.0f);  // 5 m away
    const double far_px = covered_at(-5.0f);  // 10 m away
    CHECK(near_px / far_px == Approx(4.0).epsilon(0.12));
}

TEST_CASE("frames come back top row first, x to the right", "[renderer]") {
    RenderFixture f;
    const Rgba8 colour = rgba8(255, 255, 255);
    const float size = 0.2f;
    auto centroid_of = [&](float x, float y) {
        const float position[] = {x, y, 0.0f};
        return covered_centroid(
            f.render(front_view(200, 200),
                     [&](Renderer& r) {
                         r.draw_particles(
                             {.positions = position, .colours = {&colour, 1}, .sizes = {&size, 1}});
                     }),
            kBlack);
    };
    // 1 m up at 5 m: y_ndc = focal / 5 = 0.483, i.e. row (1 - 0.483) / 2 * 200 = 51.7.
    const Centroid up = centroid_of(0.0f, 1.0f);
    CHECK(up.x == Approx(100.0).margin(1.0));
    CHECK(up.y == Approx(51.7).margin(1.5));
    const Centroid right = centroid_of(1.0f, 0.0f);
    CHECK(right.x == Approx(148.3).margin(1.5));
    CHECK(right.y == Approx(100.0).margin(1.0));
}

TEST_CASE("additive particles brighten where they overlap", "[renderer]") {
    RenderFixture f;
    const float size = 1.0f;
    const Rgba8 colour = rgba8(100, 40, 20);
    auto centre_with = [&](int count) {
        const std::vector<float> positions(std::size_t(3 * count), 0.0f);
        return f
            .render(front_view(100, 100),
                    [&](Renderer& r) {
                        r.draw_particles({.positions = positions,
                                          .colours = {&colour, 1},
                                          .sizes = {&size, 1},
                                          .blend = BlendMode::Additive});
                    })
            .pixel(50, 50);
    };
    CHECK(centre_with(1) == rgba8(100, 40, 20));
    CHECK(centre_with(2) == rgba8(200, 80, 40));
    CHECK(centre_with(3) == rgba8(255, 120, 60));  // saturates, never wraps
}

TEST_CASE("alpha particles are drawn back to front whatever the submission order", "[renderer]") {
    RenderFixture f;
    const float size = 1.0f;
    const Rgba8 near_red = rgba8(255, 0, 0, 255);
    const Rgba8 far_blue = rgba8(0, 0, 255, 255);
    const float near_position[] = {0.0f, 0.0f, 1.0f};
    const float far_position[] = {0.0f, 0.0f, -1.0f};

    SECTION("within one batch") {
        auto centre = [&](bool near_first) {
            std::vector<float> positions;
            std::vector<Rgba8> colours;
            for (int i = 0; i < 2; ++i) {
                const bool near = (i == 0) == near_first;
                const float* p = near ? near_position : far_position;
                positions.insert(positions.end(), p, p + 3);
                colours.push_back(near ? near_red : far_blue);
            }
            return f.render(front_view(100, 100), [&](Renderer& r) {
                r.draw_particles({.positions = positions,
                                  .colours = colours,
                                  .sizes = {&size, 1},
                                  .blend = BlendMode::Alpha,
                                  .softness = 0.0f});
            });
        };
        const Image a = centre(true);
        const Image b = centre(false);
        CHECK(a.pixel(50, 50) == near_red);
        CHECK(b.pixel(50, 50) == near_red);
        CHECK(a == b);
    }
    SECTION("across batches") {
        const Image image = f.render(front_view(100, 100), [&](Renderer& r) {
            r.draw_particles({.positions = near_position,
                              .colours = {&near_red, 1},
                              .sizes = {&size, 1},
                              .blend = BlendMode::Alpha});
            r.draw_particles({.positions = far_position,
                              .colours = {&far_blue, 1},
                              .sizes = {&size, 1},
                              .blend = BlendMode::Alpha});
        });
        CHECK(image.pixel(50, 50) == near_red);
    }
    SECTION("half-transparent particles composite over what is behind them") {
        const Rgba8 half_red = rgba8(255, 0, 0, 128);
        const Image image = f.render(front_view(100, 100), [&](Renderer& r) {
            r.draw_particles({.positions = near_position,
                              .colours = {&half_red, 1},
                              .sizes = {&size, 1},
                              .blend = BlendMode::Alpha,
                              .softness = 0.0f});
            r.draw_particles({.positions = far_position,
                              .colours = {&far_blue, 1},
                              .sizes = {&size, 1},
                              .blend = BlendMode::Alpha,
                              .softness = 0.0f});
        });
        const Rgba8 c = image.pixel(50, 50);
        INFO(test::to_string(c));
        CHECK(int(red(c)) == Approx(128).margin(2));
        CHECK(int(blue(c)) == Approx(127).margin(2));
        CHECK(alpha(c) == 255);
    }
}

TEST_CASE("a floor seen from above fills the frame below the horizon, shaded with a grid",
          "[renderer]") {
    RenderFixture f;
    FrameSettings s;
    s.width = 160;
    s.height = 120;
    s.clear_colour = rgba8(10, 20, 40);
    s.camera.position = {0.0f, 2.0f, 6.0f};
    s.camera.target = {0.0f, 0.0f, 0.0f};
    const Plane floor{.point = {0.0f, 0.0f, 0.0f},
                      .normal = {0.0f, 1.0f, 0.0f},
                      .half_size = 100.0f,
                      .colour = rgba8(90, 96, 110),
                      .grid_spacing = 1.0f,
                      .grid_colour = rgba8(40, 44, 52)};
    const Image image = f.render(s, [&](Renderer& r) { r.draw_plane(floor); });
    // The horizon of an infinite floor is 18.4 degrees above the view centre, 11.7 rows below
    // the top; the square ends 100 m out, a little lower.
    const double covered = covered_fraction(image, s.clear_colour);
    CHECK(covered > 0.80);
    CHECK(covered < 0.92);
    for (int x = 0; x < s.width; ++x) {
        REQUIRE(image.pixel(x, 0) == s.clear_colour);
        REQUIRE(image.pixel(x, s.height - 1) != s.clear_colour);
    }
    // Lambert with the default light: 0.4 + 0.6 * n.l = 0.893 of the base colour, (80, 86, 98);
    // it is the most common colour, and grid lines darken part of the rest.
    std::map<Rgba8, int> histogram;
    int dark = 0;
    for (int y = 0; y < s.height; ++y) {
        for (int x = 0; x < s.width; ++x) {
            const Rgba8 c = image.pixel(x, y);
            if (c != s.clear_colour) {
                ++histogram[c];
                dark += red(c) < 70;
            }
        }
    }
    auto most = histogram.begin();
    for (auto it = histogram.begin(); it != histogram.end(); ++it) {
        most = it->second > most->second ? it : most;
    }
    INFO("most common " << test::to_string(most->first));
    CHECK(int(red(most->first)) == Approx(80).margin(2));
    CHECK(int(green(most->first)) == Approx(86).margin(2));
    CHECK(int(blue(most->first)) == Approx(98).margin(2));
    CHECK(dark > s.width * 2);  // at least a couple of grid lines' worth
    CHECK(all_opaque(image));
}

TEST_CASE("a one-sided plane seen from behind is not drawn, a two-sided one is", "[renderer]") {
    RenderFixture f;
    FrameSettings s = front_view(80, 60, rgba8(0, 0, 0));
    Plane wall{.point = {0.0f, 0.0f, 0.0f}, .normal = {0.0f, 0.0f, -1.0f}, .half_size = 10.0f};
    CHECK(covered_fraction(f.render(s, [&](Renderer& r) { r.draw_plane(wall); }), kBlack) == 0.0);
    wall.two_sided = true;
    CHECK(covered_fraction(f.render(s, [&](Renderer& r) { r.draw_plane(wall); }), kBlack) == 1.0);
}

TEST_CASE("particles behind a wall are hidden, particles in front are not", "[renderer]") {
    RenderFixture f;
    const Plane wall{.point = {0.0f, 0.0f, 0.0f},
                     .normal = {0.0f, 0.0f, 1.0f},
                     .half_size = 3.0f,
                     .colour = rgba8(100, 100, 100),
                     .grid_spacing = 0.0f};
    const Rgba8 white = rgba8(255, 255, 255);
    const float size = 0.5f;
    auto centre_with_particle_at = [&](float z) {
        const float position[] = {0.0f, 0.0f, z};
        return f
            .render(front_view(100, 100),
                    [&](Renderer& r) {
                        r.draw_plane(wall);
                        r.draw_particles({.positions = position,
                                          .colours = {&white, 1},
                                          .sizes = {&size, 1},
                                          .blend = BlendMode::Alpha});
                    })
            .pixel(50, 50);
    };
    const Rgba8 behind = centre_with_particle_at(-1.0f);
    const Rgba8 in_front = centre_with_particle_at(1.0f);
    INFO("behind " << test::to_string(behind) << ", in front " << test::to_string(in_front));
    CHECK(red(behind) < 110);
    CHECK(in_front == white);
}

TEST_CASE("a particle resting on a floor is not cut in half by it", "[renderer]") {
    // The sprite's depth is that of the sphere's nearest point. For a sphere centred on the
    // floor, seen from 31 degrees above, the floor then hides only the part of the lower half
    // more than 0.6 r below the centre: 86 % of the disc shows. At the centre's depth it would
    // hide the whole lower half (50 %).
    RenderFixture f;
    FrameSettings s;
    s.width = 100;
    s.height = 100;
    s.camera.position = {0.0f, 3.0f, 5.0f};
    s.camera.target = {0.0f, 0.0f, 0.0f};
    const Plane floor{.half_size = 20.0f, .colour = rgba8(60, 60, 60), .grid_spacing = 0.0f};
    const float position[] = {0.0f, 0.0f, 0.0f};
    const Rgba8 white = rgba8(255, 255, 255);
    const float size = 1.0f;
    const Image image = f.render(s, [&](Renderer& r) {
        r.draw_plane(floor);
        r.draw_particles({.positions = position,
                          .colours = {&white, 1},
                          .sizes = {&size, 1},
                          .blend = BlendMode::Alpha,
                          .softness = 0.0f});
    });
    std::size_t white_px = 0;
    for (int y = 0; y < s.height; ++y) {
        for (int x = 0; x < s.width; ++x) {
            white_px += image.pixel(x, y) == white;
        }
    }
    const double d = expected_diameter_px(100, size, std::sqrt(34.0));
    const double disc = 3.14159265358979 * d * d / 4.0;
    INFO("white " << white_px << " px of a " << disc << " px disc");
    CHECK(double(white_px) > 0.75 * disc);
    CHECK(double(white_px) < 0.95 * disc);
}

TEST_CASE("line segments are drawn one pixel wide in their colour", "[renderer]") {
    RenderFixture f;
    const float ends[] = {-1.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f};
    const Rgba8 green_c = rgba8(0, 255, 0);
    const Image image = f.render(front_view(100, 100), [&](Renderer& r) {
        r.draw_lines({.endpoints = ends, .colours = {&green_c, 1}});
    });
    // 2 m at 5 m: 2 * 50 * focal / 5 = 48.3 px long.
    const double covered = double(covered_count(image, kBlack));
    CHECK(covered == Approx(48.3).margin(3.0));
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            const Rgba8 c = image.pixel(x, y);
            if (c != kBlack) {
                REQUIRE(c == green_c);
                REQUIRE((y == 49 || y == 50));
            }
        }
    }
    CHECK(f.renderer->stats().segments == 1);
}

TEST_CASE("a line strip blends its vertices' colours along it, one pixel wide",
          "[renderer][strip]") {
    RenderFixture f;
    // Two strips: three vertices from x = -1 (transparent) to x = 1 (opaque red), additive;
    // then one of a single vertex, which draws nothing.
    const float positions[] = {-1.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
                               1.0f,  0.0f, 0.0f, 0.0f, 1.0f, 0.0f};
    const Rgba8 colours[] = {rgba8(255, 0, 0, 0), rgba8(255, 0, 0, 128), rgba8(255, 0, 0, 255),
                             rgba8(0, 255, 0, 255)};
    const std::uint32_t counts[] = {3, 1};
    const Image image = f.render(front_view(100, 100), [&](Renderer& r) {
        r.draw_strips({.positions = positions, .colours = colours, .counts = counts});
    });
    CHECK(f.renderer->stats().strip_segments == 2);
    // 2 m at 5 m: 48.3 px long, on rows 49 or 50, red only.
    const double covered = double(covered_count(image, kBlack));
    CHECK(covered == Approx(48.3).margin(4.0));
    int brightest_left = 0, darkest_right = 255, left_x = 100, right_x = 0;
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            const Rgba8 c = image.pixel(x, y);
            if (c == kBlack)
                continue;
            REQUIRE((y == 49 || y == 50));
            REQUIRE(green(c) == 0);
            REQUIRE(blue(c) == 0);
            left_x = std::min(left_x, x);
            right_x = std::max(right_x, x);
        }
    }
    // The fade: dim at the transparent end, full red at the opaque one, half way at the middle.
    for (int y = 49; y <= 50; ++y) {
        for (int x = left_x; x < left_x + 5; ++x)
            brightest_left = std::max<int>(brightest_left, red(image.pixel(x, y)));
        for (int x = right_x - 2; x <= right_x; ++x)
            darkest_right = std::min<int>(
                darkest_right, std::max(red(image.pixel(x, 49)), red(image.pixel(x, 50))));
    }
    CHECK(brightest_left < 40);
    CHECK(darkest_right > 230);
    const int middle = std::max(red(image.pixel(50, 49)), red(image.pixel(50, 50)));
    CHECK(middle == Approx(128).margin(16));
}

TEST_CASE("strips of mismatched lengths are reported and skipped", "[renderer][strip]") {
    RenderFixture f;
    const float positions[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const Rgba8 colours[] = {rgba8(255, 0, 0), rgba8(0, 255, 0), rgba8(0, 0, 255)};
    const std::uint32_t counts[] = {2, 2};
    f.renderer->begin_frame(front_view(50, 50));
    f.renderer->draw_strips({.positions = positions, .colours = colours, .counts = counts});
    const Status status = f.renderer->end_frame();
    REQUIRE_FALSE(status);
    CHECK_THAT(status.error(), Catch::Contains("draw_strips: 3 vertices, 3 colours and strips of "
                                               "4 vertices in all"));
    CHECK(f.renderer->stats().strip_segments == 0);
}

TEST_CASE("spans of mismatched lengths are reported and their batch skipped", "[renderer]") {
    RenderFixture f;
    const float positions[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const Rgba8 colours[] = {rgba8(255, 0, 0), rgba8(0, 255, 0)};
    const float size = 1.0f;
    f.renderer->begin_frame(front_view(50, 50));
    f.renderer->draw_particles({.positions = positions, .colours = colours, .sizes = {&size, 1}});
    f.renderer->draw_particles(
        {.positions = {positions, 4}, .colours = {colours, 1}, .sizes = {&size, 1}});
    const Status status = f.renderer->end_frame();
    REQUIRE_FALSE(status);
    CHECK_THAT(status.error(), Catch::Contains("draw_particles: 2 colours for 3 particles"));
    CHECK_THAT(status.error(), Catch::Contains("4 position floats, not a multiple of 3"));
    CHECK(covered_fraction(f.renderer->read_pixels(), kBlack) == 0.0);
    CHECK(f.renderer->stats().additive_particles == 0);
}

TEST_CASE("a bad camera or frame size fails the frame with a message", "[renderer]") {
    RenderFixture f;
    FrameSettings s = front_view(50, 50);
    s.camera.target = s.camera.position;
    f.renderer->begin_frame(s);
    Status status = f.renderer->end_frame();
    REQUIRE_FALSE(status);
    CHECK_THAT(status.error(), Catch::Contains("camera position and target"));
    s = front_view(0, 50);
    f.renderer->begin_frame(s);
    status = f.renderer->end_frame();
    REQUIRE_FALSE(status);
    CHECK_THAT(status.error(), Catch::Contains("frame size 0x50"));
}

TEST_CASE("the same calls give the same pixels, frame after frame and size after size",
          "[renderer]") {
    RenderFixture f;
    std::vector<float> positions;
    std::vector<Rgba8> colours;
    std::vector<float> sizes;
    for (std::uint64_t i = 0; i < 2000; ++i) {
        for (std::uint64_t k = 0; k < 3; ++k) {
            positions.push_back(float(unit_double(counter_hash(1, 0, i, k)) * 4.0 - 2.0));
        }
        colours.push_back(Rgba8(counter_hash(1, 1, i, 0)) | 0x40u);
        sizes.push_back(float(0.02 + 0.2 * unit_double(counter_hash(1, 2, i, 0))));
    }
    const float springs[] = {-2, -1, 0, 2, 1, 0, 0, -2, 1, 0, 2, -1};
    const Rgba8 spring_colour = rgba8(250, 250, 250, 200);
    auto draw = [&](Renderer& r) {
        r.draw_plane({.point = {0, -2, 0}, .half_size = 5});
        r.draw_lines({.endpoints = springs, .colours = {&spring_colour, 1}});
        r.draw_particles({.positions = {positions.data(), 3000},
                          .colours = {colours.data(), 1000},
                          .sizes = {sizes.data(), 1000},
                          .blend = BlendMode::Additive});
        r.draw_particles({.positions = {positions.data() + 3000, 3000},
                          .colours = {colours.data() + 1000, 1000},
                          .sizes = {sizes.data() + 1000, 1000},
                          .blend = BlendMode::Alpha});
    };
    const Image first = f.render(front_view(320, 180), draw);
    const Image other_size = f.render(front_view(64, 64), draw);
    const Image second = f.render(front_view(320, 180), draw);
    CHECK(other_size.width == 64);
    CHECK(first == second);
    CHECK(covered_fraction(first, kBlack) > 0.3);
    CHECK(f.renderer->stats().additive_particles == 1000);
    CHECK(f.renderer->stats().alpha_particles == 1000);
    CHECK(f.renderer->stats().planes == 1);
    CHECK(all_opaque(first));
}

namespace {

constexpr Rgba8 kTransparent = rgba8(0, 0, 0, 0);

/// Straight-alpha `frame` composited "over" the opaque `background`, rounded:
/// out = c a + B (1 - a), per channel.
Image composite_over(const Image& frame, Rgba8 background) {
    Image out = frame;
    const std::uint8_t b[3] = {red(background), green(background), blue(background)};
    for (std::size_t i = 0; i < out.rgba.size(); i += 4) {
        const double a = frame.rgba[i + 3] / 255.0;
        for (std::size_t k = 0; k < 3; ++k) {
            out.rgba[i + k] = std::uint8_t(std::lround(frame.rgba[i + k] * a + b[k] * (1.0 - a)));
        }
        out.rgba[i + 3] = 255;
    }
    return out;
}

/// `colour` (straight alpha) composited over the opaque `background`: an opaque colour.
Rgba8 over(Rgba8 colour, Rgba8 background) {
    Image pixel{1, 1, {red(colour), green(colour), blue(colour), alpha(colour)}};
    return composite_over(pixel, background).pixel(0, 0);
}

/// How far two images are apart, channel by channel.
struct Difference {
    int max = 0;             // the largest difference (levels of 255)
    double above_one = 0.0;  // the fraction of channels off by more than 1
};

Difference difference(const Image& a, const Image& b) {
    REQUIRE(a.rgba.size() == b.rgba.size());
    Difference d;
    std::size_t above_one = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i) {
        const int levels = std::abs(int(a.rgba[i]) - int(b.rgba[i]));
        d.max = std::max(d.max, levels);
        above_one += levels > 1;
    }
    d.above_one = double(above_one) / double(a.rgba.size());
    return d;
}

void check_near(Rgba8 got, Rgba8 expected, int margin) {
    INFO("got " << test::to_string(got) << ", expected " << test::to_string(expected));
    CHECK(std::abs(int(red(got)) - int(red(expected))) <= margin);
    CHECK(std::abs(int(green(got)) - int(green(expected))) <= margin);
    CHECK(std::abs(int(blue(got)) - int(blue(expected))) <= margin);
    CHECK(std::abs(int(alpha(got)) - int(alpha(expected))) <= margin);
}

}  // namespace

TEST_CASE("on a transparent background, alpha is what was drawn and the colour stays straight",
          "[renderer][alpha]") {
    RenderFixture f;
    const float size = 0.8f;
    // 160x80 at 5 m: 19.3 px a metre, so x = -2, 0, 2 m are columns 41.4, 80, 118.6.
    const float over_position[] = {-2.0f, 0.0f, 0.0f};
    const Rgba8 half_orange = rgba8(200, 100, 50, 128);
    // Two half-transparent discs, red behind blue: coverage 1 - (1 - 0.5)^2.
    const float pair_positions[] = {0.0f, 0.0f, -0.5f, 0.0f, 0.0f, 0.5f};
    const Rgba8 pair_colours[] = {rgba8(255, 0, 0, 128), rgba8(0, 0, 255, 128)};
    const float light_position[] = {2.0f, 0.0f, 0.0f};
    const Rgba8 light = rgba8(40, 200, 120, 255);
    const Image image = f.render(front_view(160, 80, kTransparent), [&](Renderer& r) {
        r.draw_particles({.positions = over_position,
                          .colours = {&half_orange, 1},
                          .sizes = {&size, 1},
                          .blend = BlendMode::Alpha,
                          .softness = 0.0f});
        r.draw_particles({.positions = pair_positions,
                          .colours = pair_colours,
                          .sizes = {&size, 1},
                          .blend = BlendMode::Alpha,
                          .softness = 0.0f});
        r.draw_particles({.positions = light_position,
                          .colours = {&light, 1},
                          .sizes = {&size, 1},
                          .blend = BlendMode::Additive,
                          .softness = 0.0f});
    });
    // Nothing drawn: nothing there.
    for (const auto& [x, y] : {std::pair{0, 0}, {159, 79}, {60, 40}, {100, 40}, {80, 5}}) {
        CHECK(image.pixel(x, y) == kTransparent);
    }
    // "Over": the particle's colour at its alpha.
    check_near(image.pixel(41, 40), half_orange, 1);
    // Blue at 0.5 over red at 0.5: premultiplied (64, 0, 128) at coverage 0.75 (191).
    check_near(image.pixel(80, 40), rgba8(85, 0, 170, 191), 1);
    // Additive light hides nothing behind it: its alpha is its brightest channel, 200, and its
    // straight colour the light over that.
    check_near(image.pixel(118, 40), rgba8(51, 255, 153, 200), 1);
}

TEST_CASE("a frame on a transparent background composited over a colour is the frame drawn on it",
          "[renderer][alpha]") {
    RenderFixture f;
    // Soft "over" particles overlapping each other, a half-transparent line across them, an
    // opaque wall at the top left with additive light in front of it.
    std::vector<float> positions;
    std::vector<Rgba8> colours;
    std::vector<float> sizes;
    for (std::uint64_t i = 0; i < 60; ++i) {
        positions.push_back(float(unit_double(counter_hash(7, 0, i, 0)) * 5.0 - 2.5));
        positions.push_back(float(unit_double(counter_hash(7, 0, i, 1)) * 2.4 - 1.2));
        positions.push_back(float(unit_double(counter_hash(7, 0, i, 2)) * 2.0 - 1.0));
        colours.push_back(Rgba8(counter_hash(7, 1, i, 0)) | 0x20u);
        sizes.push_back(float(0.2 + 0.6 * unit_double(counter_hash(7, 2, i, 0))));
    }
    const float line[] = {-3.0f, -1.0f, 0.5f, 3.0f, 1.0f, 0.5f};
    const Rgba8 line_colour = rgba8(250, 240, 200, 160);
    const Plane wall{.point = {-2.5f, 1.0f, -1.5f},
                     .normal = {0.0f, 0.0f, 1.0f},
                     .half_size = 0.6f,
                     .colour = rgba8(90, 110, 130),
                     .grid_spacing = 0.25f};
    const float lights[] = {-2.6f, 1.0f, -1.0f, -2.3f, 1.1f, -1.0f};
    const Rgba8 light = rgba8(120, 60, 200, 180);
    const float light_size = 0.4f;
    auto draw_covering = [&](Renderer& r) {
        r.draw_plane(wall);
        r.draw_lines({.endpoints = line, .colours = {&line_colour, 1}});
        r.draw_particles({.positions = positions,
                          .colours = colours,
                          .sizes = sizes,
                          .blend = BlendMode::Alpha,
                          .softness = 0.8f});
        r.draw_particles({.positions = lights,
                          .colours = {&light, 1},
                          .sizes = {&light_size, 1},
                          .blend = BlendMode::Additive});
    };
    // Additive light on transparent pixels too: exact over black only (renderer.cpp).
    const std::vector<float> free_lights = {0.5f, -0.5f, 0.8f, 0.8f, -0.4f, 0.9f, 2.0f, 1.0f, 0.0f};
    auto draw_with_free_light = [&](Renderer& r) {
        draw_covering(r);
        r.draw_particles({.positions = free_lights,
                          .colours = {&light, 1},
                          .sizes = {&light_size, 1},
                          .blend = BlendMode::Additive,
                          .softness = 0.5f});
    };

    // Each render rounds every blend to 8 bits, half a level, and a pixel under several soft
    // layers (alpha down to 1/8 here) keeps up to a few such halves. Measured: at most 3 levels
    // apart, in single channels; 0.04 % to 0.31 % of the channels off by 2 or 3.
    auto check_composite = [](const Image& composited, const Image& drawn_on_it) {
        const Difference d = difference(composited, drawn_on_it);
        INFO("at most " << d.max << " levels apart; " << 100.0 * d.above_one
                        << " % of channels by more than 1");
        CHECK(d.max <= 3);
        CHECK(d.above_one < 0.005);
    };
    const Rgba8 black = rgba8(0, 0, 0), clay = rgba8(200, 150, 100), white = rgba8(255, 255, 255);
    for (const Rgba8 background : {kTransparent, rgba8(30, 60, 90, 100)}) {
        for (const Rgba8 under : {black, clay, white}) {
            INFO("background " << test::to_string(background) << " over "
                               << test::to_string(under));
            const Image transparent = f.render(front_view(160, 90, background), draw_covering);
            const Image opaque =
                f.render(front_view(160, 90, over(background, under)), draw_covering);
            check_composite(composite_over(transparent, under), opaque);
        }
        INFO("background " << test::to_string(background) << " with light on it, over black");
        const Image transparent = f.render(front_view(160, 90, background), draw_with_free_light);
        const Image opaque =
            f.render(front_view(160, 90, over(background, black)), draw_with_free_light);
        check_composite(composite_over(transparent, black), opaque);
    }
}

namespace {

/// A texture of `columns` x `rows` cells of `cell` px, cell k (row by row from the top left)
/// filled with colours[k]; with `split`, each cell's top half is colours[k] and its bottom half
/// colours[k + 1].
Image cell_texture(int columns, int rows, int cell, std::span<const Rgba8> colours) {
    Image image;
    image.width = columns * cell;
    image.height = rows * cell;
    image.rgba.resize(image.byte_size());
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            const Rgba8 c = colours[std::size_t((y / cell) * columns + x / cell)];
            std::uint8_t* p = &image.rgba[(std::size_t(y) * std::size_t(image.width) + x) * 4];
            p[0] = red(c);
            p[1] = green(c);
            p[2] = blue(c);
            p[3] = alpha(c);
        }
    }
    return image;
}

}  // namespace

TEST_CASE("a textured sprite shows its texture upright, times the particle's colour",
          "[renderer][texture]") {
    RenderFixture f;
    // Top half red, bottom half green: one column, two rows of 8 px, as one 1 x 1 flipbook.
    const Rgba8 halves[] = {rgba8(255, 0, 0), rgba8(0, 255, 0)};
    const auto texture = f.renderer->create_texture(cell_texture(1, 2, 8, halves));
    INFO(texture.error());
    REQUIRE(texture);
    const float position[] = {0.0f, 0.0f, 0.0f};
    const float size = 2.0f;  // 48 px at 5 m in a 100 px frame
    const Rgba8 tint[] = {rgba8(255, 255, 255), rgba8(255, 128, 255)};
    for (const Rgba8 colour : tint) {
        const Image image = f.render(front_view(100, 100), [&](Renderer& r) {
            r.draw_particles({.positions = position,
                              .colours = {&colour, 1},
                              .sizes = {&size, 1},
                              .blend = BlendMode::Alpha,
                              .texture = texture.value()});
        });
        INFO("colour " << test::to_string(colour));
        // A square, not a disc: the corners are drawn.
        CHECK(image.pixel(30, 30) == rgba8(255, 0, 0));
        CHECK(image.pixel(50, 35) == rgba8(255, 0, 0));
        CHECK(image.pixel(50, 65) == rgba8(0, green(colour), 0));
        CHECK(image.pixel(69, 69) == rgba8(0, green(colour), 0));
        CHECK(image.pixel(50, 10) == kBlack);
    }
}

TEST_CASE("a flipbook sprite shows the frame it is given, row by row from the top left",
          "[renderer][texture]") {
    RenderFixture f;
    const Rgba8 cells[] = {rgba8(255, 0, 0),     rgba8(0, 255, 0),   rgba8(0, 0, 255),
                           rgba8(255, 255, 255), rgba8(255, 255, 0), rgba8(0, 255, 255)};
    const auto texture = f.renderer->create_texture(cell_texture(3, 2, 8, cells));
    REQUIRE(texture);
    // Seven particles in a row, frames 0..5 and 7 (7 mod 6 = 1).
    std::vector<float> positions;
    for (int i = 0; i < 7; ++i)
        positions.insert(positions.end(), {-1.5f + 0.5f * float(i), 0.0f, 0.0f});
    const std::uint32_t frames[] = {0, 1, 2, 3, 4, 5, 7};
    const Rgba8 white = rgba8(255, 255, 255);
    const float size = 0.3f;
    const Image image = f.render(front_view(280, 100), [&](Renderer& r) {
        r.draw_particles({.positions = positions,
                          .colours = {&white, 1},
                          .sizes = {&size, 1},
                          .blend = BlendMode::Additive,
                          .texture = texture.value(),
                          .flipbook_columns = 3,
                          .flipbook_rows = 2,
                          .frames = frames});
    });
    const Rgba8 expected[] = {cells[0], cells[1], cells[2], cells[3], cells[4], cells[5], cells[1]};
    // Particle i at x = -1.5 + 0.5 i m, 5 m away: 50 px * focal / 5 m = 24.1 px a metre from the
    // centre column, 7 px wide.
    const double px_per_m = 50.0 / std::tan(22.5 * 3.14159265358979 / 180.0) / 5.0;
    for (int i = 0; i < 7; ++i) {
        const int x = int(std::lround(140.0 + (-1.5 + 0.5 * i) * px_per_m));
        INFO("particle " << i << " at x = " << x);
        CHECK(image.pixel(x, 50) == expected[i]);
    }
}

TEST_CASE("a texture of no pixels, or a batch naming a texture not made, is refused",
          "[renderer][texture]") {
    RenderFixture f;
    CHECK_FALSE(f.renderer->create_texture(Image{}));
    const float position[] = {0.0f, 0.0f, 0.0f};
    const Rgba8 white = rgba8(255, 255, 255);
    const float size = 1.0f;
    f.renderer->begin_frame(front_view(50, 50));
    f.renderer->draw_particles(
        {.positions = position, .colours = {&white, 1}, .sizes = {&size, 1}, .texture = 3});
    const Status status = f.renderer->end_frame();
    REQUIRE_FALSE(status);
    CHECK_THAT(status.error(), Catch::Contains("draw_particles: texture 3 of 0"));
}
