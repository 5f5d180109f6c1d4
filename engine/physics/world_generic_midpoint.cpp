// The explicit midpoint method's kernels (world_generic.h), in a translation unit of their own.
#include "engine/physics/world_generic.h"

namespace gust::detail::generic {

template GUST_GENERIC_SCHEME(Integrator::Midpoint, float);
template GUST_GENERIC_SCHEME(Integrator::Midpoint, double);

}  // namespace gust::detail::generic
