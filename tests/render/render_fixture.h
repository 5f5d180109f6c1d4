// Helpers for the render tests: a real GL context with a renderer, image statistics and a
// scratch directory.
#pragma once

#include <catch2/catch.hpp>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <system_error>

#include <unistd.h>

#include "engine/render/gl_context.h"
#include "engine/render/image.h"
#include "engine/render/renderer.h"

namespace gust::render::test {

/// A context of the given backend (EGL surfaceless by default: the real llvmpipe context the
/// tests are about) and a renderer on it. Members are destroyed in reverse order, so the
/// renderer's GL objects go before their context.
class RenderFixture {
public:
    explicit RenderFixture(Backend backend = Backend::Egl) {
        ContextOptions options;
        options.backends = {backend};
        auto made = create_context(options);
        INFO(made.error());
        REQUIRE(made);
        context = std::move(made).value();
        auto r = Renderer::create(*context);
        INFO(r.error());
        REQUIRE(r);
        renderer.emplace(std::move(r).value());
    }

    /// Renders what `draw` draws with `settings` and returns the frame; the frame must succeed.
    template <typename Draw>
    Image render(const FrameSettings& settings, Draw&& draw) {
        renderer->begin_frame(settings);
        draw(*renderer);
        const Status status = renderer->end_frame();
        INFO(status.error());
        REQUIRE(status);
        return renderer->read_pixels();
    }

    std::unique_ptr<GlContext> context;
    std::optional<Renderer> renderer;
};

/// Pixels that differ from `background`, as a fraction of all.
inline double covered_fraction(const Image& image, Rgba8 background) {
    std::size_t covered = 0;
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            covered += image.pixel(x, y) != background;
        }
    }
    return double(covered) / double(std::size_t(image.width) * std::size_t(image.height));
}

inline std::size_t covered_count(const Image& image, Rgba8 background) {
    return std::size_t(
        covered_fraction(image, background) * double(image.width) * double(image.height) + 0.5);
}

/// "(r, g, b, a)" for messages.
inline std::string to_string(Rgba8 c) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "(%d, %d, %d, %d)", red(c), green(c), blue(c), alpha(c));
    return buf;
}

/// A fresh, empty directory under the system temp dir, removed when the test ends.
class TempDir {
public:
    explicit TempDir(const std::string& name)
        : path_(std::filesystem::temp_directory_path() /
                ("gust_render_test_" + std::to_string(getpid()) + "_" + name)) {
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ignored;
        std::filesystem::remove_all(path_, ignored);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
};

}  // namespace gust::render::test
