#include "game/particle_view.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

namespace gust::game {

scene::Rgba sample_gradient(const std::vector<scene::ColorStop>& gradient, double t) {
    if (gradient.empty())
        return {};
    if (t <= gradient.front().t)
        return gradient.front().color;
    if (t >= gradient.back().t)
        return gradient.back().color;
    const auto hi = std::upper_bound(gradient.begin(), gradient.end(), t,
                                     [](double v, const scene::ColorStop& s) { return v < s.t; });
    const auto lo = hi - 1;
    const double span = hi->t - lo->t;
    const double w = span > 0.0 ? (t - lo->t) / span : 1.0;
    auto mix = [w](double a, double b) { return a + (b - a) * w; };
    return {mix(lo->color.r, hi->color.r), mix(lo->color.g, hi->color.g),
            mix(lo->color.b, hi->color.b), mix(lo->color.a, hi->color.a)};
}

render::Rgba8 to_rgba8(const scene::Rgba& c) {
    auto byte = [](double v) { return std::uint8_t(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); };
    return render::rgba8(byte(c.r), byte(c.g), byte(c.b), byte(c.a));
}

Vec3d camera_eye(const scene::CameraDesc& camera, double t) {
    const double angle = camera.orbit * t * std::numbers::pi / 180.0;
    const Vec3d d = camera.position - camera.target;
    const double c = std::cos(angle), s = std::sin(angle);
    // Counter-clockwise seen from above: a right-handed turn about +Y.
    return camera.target + Vec3d{c * d.x + s * d.z, d.y, -s * d.x + c * d.z};
}

template <typename T>
void ParticleView<T>::remember(const World<T>& world) {
    const ParticleStore<T>& s = world.particles();
    const std::size_t n = s.size();
    prev_ids_.assign(s.id.begin(), s.id.begin() + std::ptrdiff_t(n));
    prev_pos_.resize(3 * n);
    for (std::size_t i = 0; i < n; ++i) {
        prev_pos_[3 * i] = float(s.x[i]);
        prev_pos_[3 * i + 1] = float(s.y[i]);
        prev_pos_[3 * i + 2] = float(s.z[i]);
    }
}

template <typename T>
void ParticleView<T>::build(const World<T>& world, double alpha, ParticleDraw& out) const {
    const ParticleStore<T>& s = world.particles();
    const std::size_t n = s.size();
    out.positions.resize(3 * n);
    out.colors.resize(n);
    out.sizes.resize(n);
    const bool textured = !look_.texture.empty();
    const std::uint32_t frame_count = look_.flipbook_columns * look_.flipbook_rows;
    out.frames.resize(textured ? n : 0);
    // Where each particle is now; then the remembered ones that are still alive are moved back
    // towards where they were, at their current slots.
    for (std::size_t i = 0; i < n; ++i) {
        out.positions[3 * i] = float(s.x[i]);
        out.positions[3 * i + 1] = float(s.y[i]);
        out.positions[3 * i + 2] = float(s.z[i]);
    }
    const float a = float(alpha);
    for (std::size_t j = 0; j < prev_ids_.size(); ++j) {
        const std::optional<std::size_t> slot = world.find(ParticleId{prev_ids_[j]});
        if (!slot)
            continue;
        for (std::size_t k = 0; k < 3; ++k) {
            float& p = out.positions[3 * *slot + k];
            p = prev_pos_[3 * j + k] + (p - prev_pos_[3 * j + k]) * a;
        }
    }
    const bool by_speed = look_.color_by == scene::ColorBy::Speed;
    for (std::size_t i = 0; i < n; ++i) {
        double life = 0.0;  // age / lifetime in [0, 1]; 0 for particles that never die
        if (s.has_age() && std::isfinite(double(s.lifetime[i]))) {
            life = std::clamp(double(s.age[i]) / double(s.lifetime[i]), 0.0, 1.0);
        }
        double param = life;
        if (by_speed) {
            param = std::sqrt(double(s.vx[i]) * s.vx[i] + double(s.vy[i]) * s.vy[i] +
                              double(s.vz[i]) * s.vz[i]);
        }
        scene::Rgba colour = sample_gradient(look_.gradient, param);
        double size = look_.size_start + (look_.size_end - look_.size_start) * life;
        // ParticleStore::emitter is the emitter's index + 1 (0: explicit or spawned).
        const std::uint32_t emitter = s.has_emitter() ? s.emitter[i] : 0;
        if (emitter > 0 && emitter <= look_.emitters.size()) {
            const scene::EmitterLook& style = look_.emitters[emitter - 1];
            colour = {colour.r * style.tint.r, colour.g * style.tint.g, colour.b * style.tint.b,
                      colour.a * style.tint.a};
            size *= style.size;
        }
        out.colors[i] = to_rgba8(colour);
        out.sizes[i] = float(size);
        if (textured) {
            // floor(life * frames), life in [0, 1]; the end of life shows the last frame.
            const auto frame = std::uint32_t(life * double(frame_count));
            out.frames[i] = std::min(frame, frame_count - 1);
        }
    }
}

template <typename T>
void ParticleView<T>::record_trails(const World<T>& world, const ParticleDraw& draw, double time,
                                    double fps) {
    if (!has_trails())
        return;
    if (samples_ == 0) {
        // One sample past the trail's length, so that the oldest segment can be cut exactly at
        // `trail` seconds; one for the newest.
        const double wanted = std::ceil(look_.trail * fps) + 2.0;
        samples_ = std::size_t(std::clamp(wanted, 2.0, double(kMaxTrailSamples)));
    }
    now_ = time;
    const ParticleStore<T>& s = world.particles();
    const std::size_t n = s.size();
    // Each tracked particle that is still alive gets its slot's ring; the rings of the dead are
    // freed. Ids are never reused (World), so a ring is one particle's path.
    slot_ring_.assign(n, kNoRing);
    for (std::size_t r = 0; r < ring_id_.size(); ++r) {
        if (ring_id_[r] == kNoParticle)
            continue;
        if (const std::optional<std::size_t> slot = world.find(ParticleId{ring_id_[r]})) {
            slot_ring_[*slot] = std::uint32_t(r);
        } else {
            ring_id_[r] = kNoParticle;
            free_rings_.push_back(std::uint32_t(r));
        }
    }
    for (std::size_t i = 0; i < n; ++i) {
        std::uint32_t r = slot_ring_[i];
        if (r == kNoRing) {
            if (!free_rings_.empty()) {
                r = free_rings_.back();
                free_rings_.pop_back();
            } else {
                r = std::uint32_t(ring_id_.size());
                ring_id_.push_back(kNoParticle);
                ring_head_.push_back(0);
                ring_len_.push_back(0);
                ring_pos_.resize(ring_pos_.size() + 3 * samples_);
                ring_time_.resize(ring_time_.size() + samples_);
            }
            ring_id_[r] = s.id[i];
            ring_len_[r] = 0;
            ring_head_[r] = std::uint32_t(samples_ - 1);
            slot_ring_[i] = r;
        }
        const std::uint32_t head = std::uint32_t((ring_head_[r] + 1) % samples_);
        const std::size_t k = r * samples_ + head;
        ring_pos_[3 * k] = draw.positions[3 * i];
        ring_pos_[3 * k + 1] = draw.positions[3 * i + 1];
        ring_pos_[3 * k + 2] = draw.positions[3 * i + 2];
        ring_time_[k] = time;
        ring_head_[r] = head;
        ring_len_[r] = std::min<std::uint32_t>(ring_len_[r] + 1, std::uint32_t(samples_));
    }
}

template <typename T>
void ParticleView<T>::build_trails(ParticleDraw& draw) const {
    draw.trail_positions.clear();
    draw.trail_colors.clear();
    draw.trail_counts.clear();
    if (!has_trails() || samples_ == 0)
        return;
    const double trail = look_.trail;
    auto push = [&](const float* p, render::Rgba8 colour, double age) {
        const double fade = std::clamp(1.0 - age / trail, 0.0, 1.0);
        const auto a = std::uint8_t(std::lround(double(render::alpha(colour)) * fade));
        draw.trail_positions.insert(draw.trail_positions.end(), p, p + 3);
        draw.trail_colors.push_back((colour & 0xffffff00u) | a);
    };
    std::size_t vertices = 0;
    // slot_ring_ is from the last record_trails, so it matches draw's slots.
    for (std::size_t i = 0; i < slot_ring_.size() && i < draw.colors.size(); ++i) {
        const std::uint32_t r = slot_ring_[i];
        const std::size_t len = ring_len_[r];
        // Newest first: the samples younger than the trail, then the one older sample (if kept)
        // cut back to exactly `trail` seconds old, where the fade reaches 0.
        std::size_t count = 0;
        while (count < len) {
            const std::size_t k = r * samples_ + (ring_head_[r] + samples_ - count) % samples_;
            ++count;
            if (now_ - ring_time_[k] >= trail)
                break;
        }
        if (count < 2 || vertices + count > kMaxTrailVertices)
            continue;
        vertices += count;
        const render::Rgba8 colour = draw.colors[i];
        // Oldest first.
        for (std::size_t c = count; c-- > 0;) {
            const std::size_t k = r * samples_ + (ring_head_[r] + samples_ - c) % samples_;
            const double age = now_ - ring_time_[k];
            if (age > trail && c + 1 == count) {
                const std::size_t next =
                    r * samples_ + (ring_head_[r] + samples_ - c + 1) % samples_;
                const double next_age = now_ - ring_time_[next];
                const float w = float((age - trail) / (age - next_age));
                float cut[3];
                for (int d = 0; d < 3; ++d) {
                    const float a = ring_pos_[3 * k + std::size_t(d)];
                    cut[d] = a + (ring_pos_[3 * next + std::size_t(d)] - a) * w;
                }
                push(cut, colour, trail);
            } else {
                push(&ring_pos_[3 * k], colour, age);
            }
        }
        draw.trail_counts.push_back(std::uint32_t(count));
    }
}

template class ParticleView<float>;
template class ParticleView<double>;

}  // namespace gust::game
