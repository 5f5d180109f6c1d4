// Classical RK4's kernels (world_generic.h), in a translation unit of their own.
#include "engine/physics/world_generic.h"

namespace gust::detail::generic {

template GUST_GENERIC_SCHEME(Integrator::Rk4, float);
template GUST_GENERIC_SCHEME(Integrator::Rk4, double);

}  // namespace gust::detail::generic
