// The fused kernels (symplectic Euler, velocity Verlet, Boris): the acceleration cache's
// validity and the dispatch to each scheme's kernels (world_fused.h) in the instruction set of
// the process (kernels.h).
#include "engine/physics/kernels.h"

namespace gust::detail {

namespace {

template <Integrator I, typename T>
bool fused_in_isa(typename World<T>::Impl& im, ParticleStore<T>& store, T dt) {
    switch (kernel_isa()) {
#define GUST_ISA_CASE(ns, value) \
    case Isa::value:             \
        return fused::ns::fused_scheme<I, T>(im, store, dt);
        GUST_FOR_EACH_KERNEL_ISA(GUST_ISA_CASE)
#undef GUST_ISA_CASE
        default:
            return fused::baseline::fused_scheme<I, T>(im, store, dt);
    }
}

}  // namespace

template <typename T>
bool integrate_fused(World<T>&, typename World<T>::Impl& im, ParticleStore<T>& store,
                     Integrator integrator, double) {
    const T dt = T(im.dt);
    // Only Verlet with springs or fields keeps a_n in f (refresh_acceleration); after any other
    // kernel f holds no valid cache, whatever it held before.
    if (!(integrator == Integrator::Verlet && (im.springs.size() > 0 || im.terms.fields)))
        im.accel_valid = 0;
    switch (integrator) {
        case Integrator::SymplecticEuler:
            return fused_in_isa<Integrator::SymplecticEuler, T>(im, store, dt);
        case Integrator::Verlet:
            return fused_in_isa<Integrator::Verlet, T>(im, store, dt);
        default:
            return fused_in_isa<Integrator::Boris, T>(im, store, dt);
    }
}

template bool integrate_fused<float>(World<float>&, World<float>::Impl&, ParticleStore<float>&,
                                     Integrator, double);
template bool integrate_fused<double>(World<double>&, World<double>::Impl&, ParticleStore<double>&,
                                      Integrator, double);

}  // namespace gust::detail
