// Velocity Verlet's kernels (world_fused.h), in a translation unit of their own.
#include "engine/physics/world_fused.h"

namespace gust::detail::fused {

template GUST_FUSED_SCHEME(Integrator::Verlet, float);
template GUST_FUSED_SCHEME(Integrator::Verlet, double);

}  // namespace gust::detail::fused
