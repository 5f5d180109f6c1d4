// The one header a game includes: the particle world, its descriptions, ids and events.
//
//     #include <gust/physics.h>
//     auto made = gust::World<float>::create(desc);   // every error of desc, by field path
//     gust::World<float> world = std::move(made).value();
//     world.emit(gust::EmitterId{0}, 200);
//     (void)world.step();
//     for (const gust::Event& e : world.events()) ...
#pragma once

#include "gust/events.h"
#include "gust/integrator.h"
#include "gust/isa.h"
#include "gust/particle_store.h"
#include "gust/step_plan.h"
#include "gust/vec3.h"
#include "gust/world.h"
#include "gust/world_desc.h"
