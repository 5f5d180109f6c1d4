// Explicit Euler, explicit midpoint and classical RK4: the stage times and the dispatch to each
// scheme's kernels (world_generic.h).
#include "engine/physics/world_generic.h"

namespace gust::detail {

template <typename T>
void integrate_generic(World<T>& world, typename World<T>::Impl& im, ParticleStore<T>& store,
                       Integrator integrator, double t) {
    const T h = T(im.dt);
    // No force reads the time yet (step_plan.h): the stages' times are passed as the solver
    // loop passes them, and the stage time is left where it leaves it.
    world.set_stage_time(t);
    switch (integrator) {
        case Integrator::Euler:
            generic::step_scheme<Integrator::Euler>(im, store, h);
            break;
        case Integrator::Midpoint:
            world.set_stage_time(t + 0.5 * im.dt);
            generic::step_scheme<Integrator::Midpoint>(im, store, h);
            break;
        case Integrator::Rk4:
            world.set_stage_time(t + im.dt);
            generic::step_scheme<Integrator::Rk4>(im, store, h);
            break;
        default:
            break;
    }
    im.accel_valid = 0;  // f holds forces, not the fused kernels' accelerations
}

template void integrate_generic<float>(World<float>&, World<float>::Impl&, ParticleStore<float>&,
                                       Integrator, double);
template void integrate_generic<double>(World<double>&, World<double>::Impl&,
                                        ParticleStore<double>&, Integrator, double);

}  // namespace gust::detail
