// The fused kernels (symplectic Euler, velocity Verlet, Boris): the acceleration cache's
// validity and the dispatch to each scheme's kernels (world_fused.h).
#include "engine/physics/world_fused.h"

namespace gust::detail {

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
            return fused::fused_scheme<Integrator::SymplecticEuler, T>(im, store, dt);
        case Integrator::Verlet:
            return fused::fused_scheme<Integrator::Verlet, T>(im, store, dt);
        default:
            return fused::fused_scheme<Integrator::Boris, T>(im, store, dt);
    }
}

template bool integrate_fused<float>(World<float>&, World<float>::Impl&, ParticleStore<float>&,
                                     Integrator, double);
template bool integrate_fused<double>(World<double>&, World<double>::Impl&, ParticleStore<double>&,
                                      Integrator, double);

}  // namespace gust::detail
