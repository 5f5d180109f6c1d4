#include "engine/render/gl_context.h"

#include <catch2/catch.hpp>

#include "render_fixture.h"
#include "tests/support/skip.h"

using namespace gust::render;
using gust::render::test::covered_fraction;
using gust::render::test::RenderFixture;

namespace {

bool at_least_33(const GlContext& c) {
    return c.gl_major() > 3 || (c.gl_major() == 3 && c.gl_minor() >= 3);
}

/// The floor scene the backends are compared on.
Image floor_scene(RenderFixture& f) {
    FrameSettings s;
    s.width = 96;
    s.height = 64;
    s.clear_colour = rgba8(0, 0, 0);
    s.camera.position = {0.0f, 2.0f, 6.0f};
    s.camera.target = {0.0f, 0.0f, 0.0f};
    const float position[] = {0.0f, 0.5f, 0.0f};
    const Rgba8 colour = rgba8(255, 200, 80);
    const float size = 1.0f;
    return f.render(s, [&](Renderer& r) {
        r.draw_plane({.half_size = 50.0f});
        r.draw_particles({.positions = position, .colours = {&colour, 1}, .sizes = {&size, 1}});
    });
}

}  // namespace

TEST_CASE("the default order gives a GL 3.3 core context and says which backend it is",
          "[context]") {
    auto made = create_context();
    INFO(made.error());
    REQUIRE(made);
    const GlContext& c = *made.value();
    INFO(c.description());
    CHECK(c.name() == "egl");  // EGL surfaceless comes first and works with llvmpipe
    CHECK(at_least_33(c));
    CHECK_FALSE(c.renderer().empty());
    CHECK(c.description().rfind("egl: ", 0) == 0);
    CHECK(c.earlier_failures().empty());
}

TEST_CASE("EGL surfaceless gives a current core context", "[context]") {
    ContextOptions options;
    options.backends = {Backend::Egl};
    options.gl_major = 4;
    options.gl_minor = 5;
    auto made = create_context(options);
    INFO(made.error());
    REQUIRE(made);  // llvmpipe offers 4.5 core
    WARN("EGL surfaceless: " << made.value()->description());
    CHECK(made.value()->make_current());
    CHECK(made.value()->gl_major() == 4);
}

TEST_CASE("EGL device gives a context or says why, device by device", "[context]") {
    ContextOptions options;
    options.backends = {Backend::EglDevice};
    auto made = create_context(options);
    if (made) {
        WARN("EGL device: " << made.value()->description());
        CHECK(made.value()->backend() == Backend::EglDevice);
        CHECK(at_least_33(*made.value()));
    } else {
        CHECK_THAT(made.error(), Catch::StartsWith("no OpenGL 3.3 core context: egl-device: "));
    }
}

TEST_CASE("asking for a version no backend has names every backend tried and why", "[context]") {
    ContextOptions options;
    options.backends = {Backend::Egl, Backend::EglDevice};
    options.gl_major = 9;
    options.gl_minor = 9;
    auto made = create_context(options);
    REQUIRE_FALSE(made);
    INFO(made.error());
    CHECK_THAT(made.error(), Catch::StartsWith("no OpenGL 9.9 core context: egl: "));
    CHECK_THAT(made.error(), Catch::Contains("; egl-device: "));
    CHECK(made.error().find('\n') == std::string::npos);
}

TEST_CASE("an unavailable backend is skipped with its reason and the next one is used",
          "[context]") {
    ContextOptions options;
    options.backends = {Backend::OsMesa, Backend::EglDevice, Backend::Egl};
    options.osmesa_library = "libgust_no_such_osmesa.so";
    options.egl_device = 99;
    auto made = create_context(options);
    INFO(made.error());
    REQUIRE(made);
    CHECK(made.value()->backend() == Backend::Egl);
    const std::string& why = made.value()->earlier_failures();
    INFO(why);
#ifdef GUST_WITH_OSMESA
    CHECK_THAT(why, Catch::StartsWith("osmesa: dlopen(libgust_no_such_osmesa.so) failed: "));
#else
    CHECK_THAT(why, Catch::StartsWith("osmesa: not built"));
#endif
    CHECK_THAT(why, Catch::Contains("; egl-device: EGL device 99 requested, "));
}

TEST_CASE("an unknown backend name is an error that lists the valid names", "[context]") {
    auto parsed = parse_backends("vulkan");
    REQUIRE_FALSE(parsed);
    CHECK(parsed.error() ==
          "unknown backend 'vulkan' (expected auto, egl, egl-surfaceless, egl-device, osmesa or "
          "sdl)");
    auto egl = parse_backends("egl");
    REQUIRE(egl);
    CHECK(egl.value() == std::vector<Backend>{Backend::Egl, Backend::EglDevice});
    auto automatic = parse_backends("auto");
    REQUIRE(automatic);
    CHECK(automatic.value() ==
          std::vector<Backend>{Backend::Egl, Backend::EglDevice, Backend::OsMesa});
    for (Backend b : {Backend::Egl, Backend::EglDevice, Backend::OsMesa, Backend::Sdl}) {
        auto round_trip = parse_backends(backend_name(b));
        REQUIRE(round_trip);
        CHECK(round_trip.value().front() == b);
    }
}

TEST_CASE("the OSMesa backend renders the same scene when libOSMesa is loadable",
          "[context][osmesa]") {
    ContextOptions options;
    options.backends = {Backend::OsMesa};
    auto probe = create_context(options);
    if (!probe) {
        CHECK_THAT(probe.error(), Catch::Contains("osmesa: "));
        GUST_SKIP("no OSMesa context here: " << probe.error());
    }
    WARN("OSMesa: " << probe.value()->description());
    probe = Result<std::unique_ptr<GlContext>>::failure("released");
    RenderFixture f(Backend::OsMesa);
    CHECK(f.context->backend() == Backend::OsMesa);
    CHECK(at_least_33(*f.context));
    const Image image = floor_scene(f);
    const double covered = covered_fraction(image, rgba8(0, 0, 0));
    CHECK(covered > 0.80);
    CHECK(covered < 0.95);
    CHECK(image.pixel(48, image.height - 1) != rgba8(0, 0, 0));
}

TEST_CASE("the EGL device backend renders the floor scene", "[context]") {
    ContextOptions options;
    options.backends = {Backend::EglDevice};
    if (auto probe = create_context(options); !probe)
        GUST_SKIP("no EGL device context here: " << probe.error());
    RenderFixture f(Backend::EglDevice);
    const double covered = covered_fraction(floor_scene(f), rgba8(0, 0, 0));
    CHECK(covered > 0.80);
    CHECK(covered < 0.95);
}

#ifdef GUST_WITH_SDL
TEST_CASE("the SDL backend gives a context through the offscreen driver", "[context][sdl]") {
    ContextOptions options;
    options.backends = {Backend::Sdl};
    options.sdl_video_driver = "offscreen";
    auto made = create_context(options);
    INFO(made.error());
    REQUIRE(made);
    WARN("SDL: " << made.value()->description());
    CHECK(at_least_33(*made.value()));
    CHECK(made.value()->poll_events());
    CHECK(made.value()->drawable_size().width == options.window_width);
    // Draw, show the frame in the window, and draw again: no GL error on the way.
    auto renderer = Renderer::create(*made.value());
    INFO(renderer.error());
    REQUIRE(renderer);
    FrameSettings settings;
    settings.width = 64;
    settings.height = 32;
    for (int frame = 0; frame < 2; ++frame) {
        renderer->begin_frame(settings);
        renderer->draw_plane({});
        const Status status = renderer->end_frame();
        INFO(status.error());
        REQUIRE(status);
        renderer->blit_to_window(options.window_width, options.window_height);
        made.value()->swap_buffers();
    }
    CHECK(renderer->read_pixels().width == 64);
}
#else
TEST_CASE("the SDL backend says it was not built", "[context][sdl]") {
    ContextOptions options;
    options.backends = {Backend::Sdl};
    auto made = create_context(options);
    REQUIRE_FALSE(made);
    CHECK_THAT(made.error(), Catch::Contains("sdl: not built"));
}
#endif
