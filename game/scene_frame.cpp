#include "game/scene_frame.h"

#include "engine/render/png_io.h"

namespace gust::game {

render::Result<std::uint32_t> create_look_texture(render::Renderer& renderer,
                                                  const scene::RenderDesc& look) {
    if (look.texture.empty())
        return std::uint32_t{0};
    const auto image = look.texture_bytes.empty()
                           ? render::read_png(look.texture)
                           : render::decode_png(look.texture_bytes, look.texture);
    if (!image)
        return render::Result<std::uint32_t>::failure(image.error());
    return renderer.create_texture(image.value());
}

template <typename T>
render::Status draw_scene_frame(render::Renderer& renderer, const scene::SceneDesc& sc,
                                const World<T>& world, const ParticleDraw& draw, double time,
                                int width, int height, std::uint32_t texture,
                                std::vector<float>& spring_ends) {
    const render::Rgba8 spring_colour = to_rgba8(sc.look.spring_color);
    const render::Rgba8 plane_colour = to_rgba8(sc.look.plane_color);
    const render::Rgba8 grid_colour =
        to_rgba8({sc.look.plane_color.r * 0.6, sc.look.plane_color.g * 0.6,
                  sc.look.plane_color.b * 0.6, 1.0});
    const render::BlendMode blend = sc.look.blend == scene::BlendMode::Alpha
                                        ? render::BlendMode::Alpha
                                        : render::BlendMode::Additive;
    render::FrameSettings fs;
    fs.width = width;
    fs.height = height;
    fs.clear_colour = to_rgba8(sc.look.background);
    fs.camera.position = Vec3f(camera_eye(sc.camera, time));
    fs.camera.target = Vec3f(sc.camera.target);
    fs.camera.up = Vec3f(sc.camera.up);
    fs.camera.fov_y_deg = float(sc.camera.fov);
    fs.camera.near_m = float(sc.camera.near);
    fs.camera.far_m = float(sc.camera.far);
    renderer.begin_frame(fs);
    if (sc.look.plane_size > 0) {
        for (const PlaneDesc& p : sc.world.planes) {
            render::Plane plane;
            plane.point = Vec3f(p.point);
            plane.normal = Vec3f(normalized(p.normal));
            plane.half_size = float(sc.look.plane_size);
            plane.colour = plane_colour;
            plane.grid_spacing = float(sc.look.grid_spacing);
            plane.grid_colour = grid_colour;
            renderer.draw_plane(plane);
        }
    }
    if (!sc.world.springs.empty()) {
        const ParticleStore<T>& ps = world.particles();
        spring_ends.resize(6 * sc.world.springs.size());
        for (std::size_t k = 0; k < sc.world.springs.size(); ++k) {
            const std::uint32_t ends[2] = {sc.world.springs[k].a, sc.world.springs[k].b};
            for (int e = 0; e < 2; ++e) {
                // Explicit particles never change slot, so a spring's ends are its slots.
                spring_ends[6 * k + 3 * e] = float(ps.x[ends[e]]);
                spring_ends[6 * k + 3 * e + 1] = float(ps.y[ends[e]]);
                spring_ends[6 * k + 3 * e + 2] = float(ps.z[ends[e]]);
            }
        }
        renderer.draw_lines({.endpoints = spring_ends, .colours = {&spring_colour, 1}});
    }
    if (!draw.trail_counts.empty()) {
        renderer.draw_strips({.positions = draw.trail_positions,
                              .colours = draw.trail_colors,
                              .counts = draw.trail_counts,
                              .blend = blend});
    }
    if (!draw.sizes.empty()) {
        renderer.draw_particles({.positions = draw.positions,
                                 .colours = draw.colors,
                                 .sizes = draw.sizes,
                                 .blend = blend,
                                 .texture = texture,
                                 .flipbook_columns = int(sc.look.flipbook_columns),
                                 .flipbook_rows = int(sc.look.flipbook_rows),
                                 .frames = draw.frames});
    }
    return renderer.end_frame();
}

template render::Status draw_scene_frame<float>(render::Renderer&, const scene::SceneDesc&,
                                                const World<float>&, const ParticleDraw&, double,
                                                int, int, std::uint32_t, std::vector<float>&);
template render::Status draw_scene_frame<double>(render::Renderer&, const scene::SceneDesc&,
                                                 const World<double>&, const ParticleDraw&, double,
                                                 int, int, std::uint32_t, std::vector<float>&);

}  // namespace gust::game
