// The glue from a World to what the renderer draws: interpolated positions, colours from the
// scene's gradient, sizes over life. The renderer knows nothing of physics; this is the only
// place that knows both.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/render/image.h"
#include "gust/physics.h"
#include "gust/scene_desc.h"
#include "gust/vec3.h"

namespace gust::game {

/// Per-particle spans for one draw call: positions xyz interleaved (3 floats a particle),
/// colours, world-space diameters (m).
struct ParticleDraw {
    std::vector<float> positions;
    std::vector<render::Rgba8> colors;
    std::vector<float> sizes;
};

/// The colour of a gradient at t, linear between stops, clamped outside them.
scene::Rgba sample_gradient(const std::vector<scene::ColorStop>& gradient, double t);

/// A scene colour (channels clamped to [0, 1]) as the renderer's packed RGBA8.
render::Rgba8 to_rgba8(const scene::Rgba& c);

/// The camera eye at simulated time t (s): position turned about the vertical through target
/// by orbit * t degrees.
Vec3d camera_eye(const scene::CameraDesc& camera, double t);

/// How the particles of one emitter are drawn, on top of the scene's look: the gradient's
/// colour times `tint` (channel by channel, alpha too), the diameter times `size`.
struct EmitterStyle {
    scene::Rgba tint{1.0, 1.0, 1.0, 1.0};
    double size = 1.0;
};

template <typename T>
class ParticleView {
public:
    explicit ParticleView(const scene::RenderDesc& look) : look_(look) {}

    /// Styles by emitter index (WorldDesc::emitters order, EmitterId::value); particles of other
    /// emitters, and explicit or spawned ones, keep the plain look.
    void set_emitter_styles(std::vector<EmitterStyle> styles) { styles_ = std::move(styles); }

    /// Remembers the live particles' ids and positions as the "previous" state; call before the
    /// last physics step of a frame, so that build() can blend across it.
    void remember(const World<T>& world);

    /// Fills `out` for drawing the world blended between the remembered state (weight 1 - alpha)
    /// and the current one (weight alpha). Each remembered particle that is still alive is
    /// found by id (World::find), wherever swap-removal has moved it; particles born since are
    /// drawn where they are now. Reuses out's storage.
    void build(const World<T>& world, double alpha, ParticleDraw& out) const;

private:
    scene::RenderDesc look_;
    std::vector<EmitterStyle> styles_;
    std::vector<std::uint32_t> prev_ids_;  // the remembered particles' ids
    std::vector<float> prev_pos_;          // and their positions, xyz interleaved
};

extern template class ParticleView<float>;
extern template class ParticleView<double>;

}  // namespace gust::game
