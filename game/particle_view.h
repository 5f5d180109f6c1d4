// The glue from a World to what the renderer draws: interpolated positions, colours from the
// scene's gradient, sizes over life. The renderer knows nothing of physics; this is the only
// place that knows both.
#pragma once

#include <cstddef>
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
    /// The flipbook frame of each particle, when the look has a texture (else empty).
    std::vector<std::uint32_t> frames;
    /// The trails (ParticleView::build_trails), as render::StripBatch takes them: vertices xyz
    /// interleaved, oldest first, a colour each, and the vertex count of each strip.
    std::vector<float> trail_positions;
    std::vector<render::Rgba8> trail_colors;
    std::vector<std::uint32_t> trail_counts;
};

/// The most samples of its path the view keeps for one particle, and the most trail vertices a
/// frame draws in all (the particles after that many go without). 64 samples hold a 2 s trail
/// at 30 frames/s; 2^18 vertices (8 MiB of the renderer's line vertices, two a segment) hold a
/// 0.3 s trail at 30 frames/s for the fountain's ~15 000 particles.
inline constexpr std::size_t kMaxTrailSamples = 64;
inline constexpr std::size_t kMaxTrailVertices = std::size_t(1) << 18;

/// The colour of a gradient at t, linear between stops, clamped outside them.
scene::Rgba sample_gradient(const std::vector<scene::ColorStop>& gradient, double t);

/// A scene colour (channels clamped to [0, 1]) as the renderer's packed RGBA8.
render::Rgba8 to_rgba8(const scene::Rgba& c);

/// The camera eye at simulated time t (s): position turned about the vertical through target
/// by orbit * t degrees.
Vec3d camera_eye(const scene::CameraDesc& camera, double t);

template <typename T>
class ParticleView {
public:
    explicit ParticleView(const scene::RenderDesc& look) : look_(look) {}

    /// Remembers the live particles' ids and positions as the "previous" state; call before the
    /// last physics step of a frame, so that build() can blend across it.
    void remember(const World<T>& world);

    /// Fills `out` for drawing the world blended between the remembered state (weight 1 - alpha)
    /// and the current one (weight alpha). Each remembered particle that is still alive is
    /// found by id (World::find), wherever swap-removal has moved it; particles born since are
    /// drawn where they are now. Reuses out's storage.
    void build(const World<T>& world, double alpha, ParticleDraw& out) const;

    /// Whether the look has a trail ([render] trail > 0).
    bool has_trails() const { return look_.trail > 0.0; }

    /// Keeps the particles' drawn positions (`draw`, as build() filled it for `world`) at
    /// simulated time `time` (s) as the newest sample of each one's path, found by id, so that
    /// swap-removal and deaths mix no paths. Call once a frame, for every frame from the first
    /// one stepped (also those --first-frame steps without drawing), at most `fps` a second:
    /// the view keeps trail * fps samples a particle (at most kMaxTrailSamples). Allocates only
    /// while the number of particles grows past what it has seen.
    void record_trails(const World<T>& world, const ParticleDraw& draw, double time, double fps);

    /// Fills draw's trail_* from the kept samples: for each particle, in slot order, its path
    /// from `look.trail` seconds ago to its drawn position, in its colour (draw.colors), the
    /// alpha falling linearly with age to 0 at `look.trail` s. Call after record_trails for the
    /// same frame. At most kMaxTrailVertices in all.
    void build_trails(ParticleDraw& draw) const;

private:
    scene::RenderDesc look_;
    std::vector<std::uint32_t> prev_ids_;  // the remembered particles' ids
    std::vector<float> prev_pos_;          // and their positions, xyz interleaved

    // Trails: one ring of samples per tracked particle. Ring r belongs to particle
    // ring_id_[r] (kNoParticle: free) and holds ring_len_[r] samples ending at ring_head_[r];
    // sample k of ring r is at [r * samples_ + k].
    static constexpr std::uint32_t kNoParticle = 0xffffffffu;
    static constexpr std::uint32_t kNoRing = 0xffffffffu;
    std::size_t samples_ = 0;  // ring capacity, samples; 0 before the first record_trails
    double now_ = 0.0;         // s, the time of the last record_trails
    std::vector<std::uint32_t> ring_id_, ring_head_, ring_len_;
    std::vector<float> ring_pos_;    // xyz per sample
    std::vector<double> ring_time_;  // s, per sample
    std::vector<std::uint32_t> free_rings_;
    std::vector<std::uint32_t> slot_ring_;  // the ring of each live particle, by slot
};

extern template class ParticleView<float>;
extern template class ParticleView<double>;

}  // namespace gust::game
