// Explicit Euler, explicit midpoint and classical RK4: the stage times and the dispatch to each
// scheme's kernels (world_generic.h) in the instruction set of the process (kernels.h).
#include "engine/physics/kernels.h"

namespace gust::detail {

namespace {

template <Integrator I, typename T>
bool generic_in_isa(typename World<T>::Impl& im, ParticleStore<T>& store, T h) {
    switch (kernel_isa()) {
#define GUST_ISA_CASE(ns, value) \
    case Isa::value:             \
        return generic::ns::step_scheme<I, T>(im, store, h);
        GUST_FOR_EACH_KERNEL_ISA(GUST_ISA_CASE)
#undef GUST_ISA_CASE
        default:
            return generic::baseline::step_scheme<I, T>(im, store, h);
    }
}

}  // namespace

template <typename T>
bool integrate_generic(World<T>& world, typename World<T>::Impl& im, ParticleStore<T>& store,
                       Integrator integrator, double t) {
    const T h = T(im.dt);
    bool finite = false;
    // No force reads the time yet (step_plan.h): the stages' times are passed as the solver
    // loop passes them, and the stage time is left where it leaves it.
    world.set_stage_time(t);
    switch (integrator) {
        case Integrator::Euler:
            finite = generic_in_isa<Integrator::Euler, T>(im, store, h);
            break;
        case Integrator::Midpoint:
            world.set_stage_time(t + 0.5 * im.dt);
            finite = generic_in_isa<Integrator::Midpoint, T>(im, store, h);
            break;
        case Integrator::Rk4:
            world.set_stage_time(t + im.dt);
            finite = generic_in_isa<Integrator::Rk4, T>(im, store, h);
            break;
        default:
            break;
    }
    im.accel_valid = 0;  // f holds forces, not the fused kernels' accelerations
    return finite;
}

template bool integrate_generic<float>(World<float>&, World<float>::Impl&, ParticleStore<float>&,
                                       Integrator, double);
template bool integrate_generic<double>(World<double>&, World<double>::Impl&,
                                        ParticleStore<double>&, Integrator, double);

}  // namespace gust::detail
