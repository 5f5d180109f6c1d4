// The integrators' kernels of each instruction set this build has (kernel_isa.h), as the
// dispatchers (world_fused.cpp, world_generic.cpp) call them; the one they run in is
// kernel_isa(). Each is defined in world_fused.h or world_generic.h and instantiated, per
// scheme and precision, in a generated unit of its instruction set. Internal.
#pragma once

#include "engine/physics/kernel_isa.h"
#include "engine/physics/world_impl.h"

namespace gust::detail {

#define GUST_DECLARE_KERNELS(ns, value)                                            \
    namespace fused::ns {                                                          \
    template <Integrator I, typename T>                                            \
    bool fused_scheme(typename World<T>::Impl& im, ParticleStore<T>& store, T dt); \
    }                                                                              \
    namespace generic::ns {                                                        \
    template <Integrator I, typename T>                                            \
    bool step_scheme(typename World<T>::Impl& im, ParticleStore<T>& s, T h);       \
    }
GUST_FOR_EACH_KERNEL_ISA(GUST_DECLARE_KERNELS)
#undef GUST_DECLARE_KERNELS

}  // namespace gust::detail
