// A demo frame drawn in this process, the way `gust run` draws it (game/cmd_run.cpp): planes,
// springs, then the particles of game/particle_view.h. The negative control that removes 1% of
// the particles needs the draw spans in hand, which a `gust run` process does not give.
#pragma once

#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

#include "gust/world.h"
#include "engine/render/gl_context.h"
#include "engine/render/renderer.h"
#include "gust/scene_desc.h"
#include "game/particle_view.h"

namespace gust::test {

class ScenePainter {
public:
    ScenePainter() {
        render::ContextOptions options;
        options.backends = render::parse_backends("egl").value();
        auto context = render::create_context(options);
        INFO(context.error());
        REQUIRE(context);
        context_ = std::move(context).value();
        auto renderer = render::Renderer::create(*context_);
        INFO(renderer.error());
        REQUIRE(renderer);
        renderer_.emplace(std::move(renderer).value());
    }

    /// The frame of `sc` with `world` drawn as `particles`, at simulated time t (s).
    template <typename T>
    render::Image paint(const scene::SceneDesc& sc, const World<T>& world,
                        const game::ParticleDraw& particles, double t, int width, int height) {
        const scene::RenderDesc& look = sc.look;
        auto f = [](const Vec3d& v) { return Vec3f(v); };
        render::FrameSettings fs;
        fs.width = width;
        fs.height = height;
        fs.clear_colour = game::to_rgba8(look.background);
        fs.camera.position = f(game::camera_eye(sc.camera, t));
        fs.camera.target = f(sc.camera.target);
        fs.camera.up = f(sc.camera.up);
        fs.camera.fov_y_deg = float(sc.camera.fov);
        fs.camera.near_m = float(sc.camera.near);
        fs.camera.far_m = float(sc.camera.far);
        render::Renderer& r = *renderer_;
        r.begin_frame(fs);
        if (look.plane_size > 0) {
            const scene::Rgba grid{look.plane_color.r * 0.6, look.plane_color.g * 0.6,
                                   look.plane_color.b * 0.6, 1.0};
            for (const PlaneDesc& p : sc.world.planes) {
                render::Plane plane;
                plane.point = f(p.point);
                plane.normal = f(normalized(p.normal));
                plane.half_size = float(look.plane_size);
                plane.colour = game::to_rgba8(look.plane_color);
                plane.grid_spacing = float(look.grid_spacing);
                plane.grid_colour = game::to_rgba8(grid);
                r.draw_plane(plane);
            }
        }
        std::vector<float> ends;
        const ParticleStore<T>& ps = world.particles();
        for (const SpringDesc& s : sc.world.springs) {
            for (const std::uint32_t i : {s.a, s.b}) {
                ends.push_back(float(ps.x[i]));
                ends.push_back(float(ps.y[i]));
                ends.push_back(float(ps.z[i]));
            }
        }
        const render::Rgba8 spring_colour = game::to_rgba8(look.spring_color);
        if (!ends.empty())
            r.draw_lines({.endpoints = ends, .colours = {&spring_colour, 1}});
        if (!particles.sizes.empty()) {
            r.draw_particles({.positions = particles.positions,
                              .colours = particles.colors,
                              .sizes = particles.sizes,
                              .blend = look.blend == scene::BlendMode::Alpha
                                           ? render::BlendMode::Alpha
                                           : render::BlendMode::Additive});
        }
        const render::Status status = r.end_frame();
        INFO(status.error());
        REQUIRE(status);
        return r.read_pixels();
    }

private:
    std::unique_ptr<render::GlContext> context_;
    std::optional<render::Renderer> renderer_;  // destroyed before its context
};

/// `draw` less every particle whose index is 50 mod 100: 1% of them, spread over the storage
/// order (which mixes ages and emitters).
inline game::ParticleDraw without_one_percent(const game::ParticleDraw& draw) {
    game::ParticleDraw out;
    for (std::size_t i = 0; i < draw.sizes.size(); ++i) {
        if (i % 100 == 50)
            continue;
        out.positions.insert(out.positions.end(), draw.positions.begin() + std::ptrdiff_t(3 * i),
                             draw.positions.begin() + std::ptrdiff_t(3 * i + 3));
        out.colors.push_back(draw.colors[i]);
        out.sizes.push_back(draw.sizes[i]);
    }
    return out;
}

}  // namespace gust::test
