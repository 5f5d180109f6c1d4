// The integrators' kernels and the wall stage of each instruction set this build has
// (kernel_isa.h), as the dispatchers (world_fused.cpp, world_generic.cpp, world_walls.cpp)
// call them; the one they run in is kernel_isa(). Each is defined in world_fused.h,
// world_generic.h or world_walls.h and instantiated, per scheme (the walls: for both) and
// precision, in a generated unit of its instruction set. Internal.
#pragma once

#include "engine/physics/kernel_isa.h"
#include "engine/physics/world_impl.h"

namespace gust::detail {

#define GUST_DECLARE_KERNELS(ns, value)                                                        \
    namespace fused::ns {                                                                      \
    template <Integrator I, typename T>                                                        \
    bool fused_scheme(typename World<T>::Impl& im, ParticleStore<T>& store, T dt);             \
    }                                                                                          \
    namespace generic::ns {                                                                    \
    template <Integrator I, typename T>                                                        \
    void step_scheme(typename World<T>::Impl& im, ParticleStore<T>& s, T h);                   \
    }                                                                                          \
    namespace walls::ns {                                                                      \
    template <typename T>                                                                      \
    void collide_range(const Walls<T>& walls, T h, const StateView<T>& now, std::size_t begin, \
                       std::size_t end, const StateView<const T>& s0, const T* inv_mass,       \
                       IndexCallback on_change, const ImpactLog<T>* log);                      \
    }
GUST_FOR_EACH_KERNEL_ISA(GUST_DECLARE_KERNELS)
#undef GUST_DECLARE_KERNELS

}  // namespace gust::detail
