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
        if (emitter > 0 && emitter <= styles_.size()) {
            const EmitterStyle& style = styles_[emitter - 1];
            colour = {colour.r * style.tint.r, colour.g * style.tint.g, colour.b * style.tint.b,
                      colour.a * style.tint.a};
            size *= style.size;
        }
        out.colors[i] = to_rgba8(colour);
        out.sizes[i] = float(size);
    }
}

template class ParticleView<float>;
template class ParticleView<double>;

}  // namespace gust::game
