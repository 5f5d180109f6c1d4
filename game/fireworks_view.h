// The fireworks show's look beyond the plain particle view (which draws each emitter in the
// colour and size fireworks_scene() gives it): the rockets' streaks, the flashes where sparks
// land and the rack on the ground. Sprites only; the renderer draws them with the particles
// (additively).
#pragma once

#include <vector>

#include "game/fireworks.h"
#include "game/particle_view.h"

namespace gust::game {

/// Appends to `out` (after ParticleView::build) the rockets' streaks, the game's flashes and
/// the rack, as of the world's current time.
template <typename T>
void add_fireworks_sprites(const FireworksGame<T>& game, const World<T>& world, ParticleDraw& out);

}  // namespace gust::game
