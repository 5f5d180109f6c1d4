// Explicit Euler's kernels (world_generic.h), in a translation unit of their own.
#include "engine/physics/world_generic.h"

namespace gust::detail::generic {

template GUST_GENERIC_SCHEME(Integrator::Euler, float);
template GUST_GENERIC_SCHEME(Integrator::Euler, double);

}  // namespace gust::detail::generic
