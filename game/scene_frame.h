// One frame of a scene as `gust run` draws it: the background, the camera at the frame's time,
// the scene's planes, the springs, the trails and the particles of a ParticleDraw. `gust run`
// and the Python module's Renderer both draw through here, so the same state gives the same
// pixels in both.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/render/renderer.h"
#include "engine/render/result.h"
#include "game/particle_view.h"
#include "gust/physics.h"
#include "gust/scene_desc.h"

namespace gust::game {

/// The look's sprite texture ([render] texture) made on `renderer`: its number, or 0 when the
/// look has none; the error names why the PNG could not be read or made.
render::Result<std::uint32_t> create_look_texture(render::Renderer& renderer,
                                                  const scene::RenderDesc& look);

/// Draws one frame of `world` into the renderer's framebuffer (begin_frame to end_frame): the
/// particles as `draw` holds them (ParticleView::build), the camera where it is at `time` (s).
/// The planes drawn are the scene's ([[planes]]), the springs' ends the explicit particles'
/// slots. `spring_ends` is scratch, reused between frames.
template <typename T>
render::Status draw_scene_frame(render::Renderer& renderer, const scene::SceneDesc& scene,
                                const World<T>& world, const ParticleDraw& draw, double time,
                                int width, int height, std::uint32_t texture,
                                std::vector<float>& spring_ends);

extern template render::Status draw_scene_frame<float>(render::Renderer&, const scene::SceneDesc&,
                                                       const World<float>&, const ParticleDraw&,
                                                       double, int, int, std::uint32_t,
                                                       std::vector<float>&);
extern template render::Status draw_scene_frame<double>(render::Renderer&, const scene::SceneDesc&,
                                                        const World<double>&, const ParticleDraw&,
                                                        double, int, int, std::uint32_t,
                                                        std::vector<float>&);

}  // namespace gust::game
