#include "game/particle_view.h"

#include <algorithm>
#include <cmath>
#include <numbers>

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
    prev_id_.assign(s.id.begin(), s.id.begin() + std::ptrdiff_t(n));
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
    const float a = float(alpha);
    const bool by_speed = look_.color_by == scene::ColorBy::Speed;
    for (std::size_t i = 0; i < n; ++i) {
        const float cur[3] = {float(s.x[i]), float(s.y[i]), float(s.z[i])};
        const bool blend = i < prev_id_.size() && prev_id_[i] == s.id[i];
        for (int k = 0; k < 3; ++k) {
            out.positions[3 * i + k] =
                blend ? prev_pos_[3 * i + k] + (cur[k] - prev_pos_[3 * i + k]) * a : cur[k];
        }
        double life = 0.0;  // age / lifetime in [0, 1]; 0 for particles that never die
        if (s.has_age() && std::isfinite(double(s.lifetime[i]))) {
            life = std::clamp(double(s.age[i]) / double(s.lifetime[i]), 0.0, 1.0);
        }
        double param = life;
        if (by_speed) {
            param = std::sqrt(double(s.vx[i]) * s.vx[i] + double(s.vy[i]) * s.vy[i] +
                              double(s.vz[i]) * s.vz[i]);
        }
        out.colors[i] = to_rgba8(sample_gradient(look_.gradient, param));
        out.sizes[i] = float(look_.size_start + (look_.size_end - look_.size_start) * life);
    }
}

template class ParticleView<float>;
template class ParticleView<double>;

}  // namespace gust::game
