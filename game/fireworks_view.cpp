#include "game/fireworks_view.h"

#include <algorithm>
#include <cmath>

namespace gust::game {
namespace {

using E = FireworksEmitters;

constexpr scene::Rgba kRackColour{1.0, 0.55, 0.2, 0.5};

constexpr int kStreakSprites = 8;        // sprites behind each rocket
constexpr double kStreakSpacing = 0.01;  // s of the rocket's flight between two of them
constexpr int kTailSprites = 3;          // sprites behind each spark
constexpr double kTailSpacing = 0.012;   // s

void push(ParticleDraw& out, const Vec3d& p, const scene::Rgba& colour, double size) {
    out.positions.push_back(float(p.x));
    out.positions.push_back(float(p.y));
    out.positions.push_back(float(p.z));
    out.colors.push_back(to_rgba8(colour));
    out.sizes.push_back(float(size));
}

}  // namespace

template <typename T>
void add_fireworks_sprites(const FireworksGame<T>& game, const World<T>& world, ParticleDraw& out) {
    const ParticleStore<T>& s = world.particles();
    // Streaks: the rocket's recent path, straight back along its velocity, fading; the sparks
    // get shorter tails of their own colour, drawn from the sprite build() gave them.
    const std::size_t drawn = out.sizes.size();
    for (std::size_t i = 0; i < s.size() && i < drawn && s.has_emitter(); ++i) {
        if (s.emitter[i] == 0)
            continue;
        const std::uint32_t emitter = s.emitter[i] - 1;
        const Vec3d p{double(out.positions[3 * i]), double(out.positions[3 * i + 1]),
                      double(out.positions[3 * i + 2])};
        const Vec3d v{double(s.vx[i]), double(s.vy[i]), double(s.vz[i])};
        if (E::is_spark(emitter)) {
            const render::Rgba8 c = out.colors[i];
            const double size = out.sizes[i];
            for (int j = 1; j <= kTailSprites; ++j) {
                const double u = double(j) / (kTailSprites + 1);
                const scene::Rgba tail{render::red(c) / 255.0, render::green(c) / 255.0,
                                       render::blue(c) / 255.0,
                                       render::alpha(c) / 255.0 * 0.55 * (1.0 - u)};
                push(out, p - v * (kTailSpacing * j), tail, size * (1.0 - 0.3 * u));
            }
        } else if (E::is_rocket(emitter)) {
            for (int j = 1; j <= kStreakSprites; ++j) {
                const double u = double(j) / kStreakSprites;
                scene::Rgba c = E::kRocketColour;
                c.g *= 1.0 - 0.4 * u;
                c.b *= 1.0 - 0.8 * u;
                c.a = 0.7 * (1.0 - u);
                push(out, p - v * (kStreakSpacing * j), c, 0.26 * (1.0 - 0.5 * u));
            }
        }
    }
    // Flashes: a glow on the ground that widens and fades, brighter for a faster landing.
    const double now = world.time();
    for (const Flash& f : game.flashes()) {
        const double u = std::clamp((now - f.time) / FireworksGame<T>::kFlashSeconds, 0.0, 1.0);
        scene::Rgba c = E::kTubeColour[f.emitter - E::kFirstSparks];
        c.a = 0.8 * (1.0 - u) * (1.0 - u) * std::min(1.0, f.speed / 5.0);
        push(out, f.position + Vec3d{0.0, 0.04, 0.0}, c, 0.35 + 1.3 * u);
    }
    // The rack: a dim glow where the tubes are.
    push(out, FireworksGame<T>::rack_position(now) + Vec3d{0.0, 0.1, 0.0}, kRackColour, 1.4);
}

template void add_fireworks_sprites(const FireworksGame<float>&, const World<float>&,
                                    ParticleDraw&);
template void add_fireworks_sprites(const FireworksGame<double>&, const World<double>&,
                                    ParticleDraw&);

}  // namespace gust::game
