// The Boris scheme's kernels (world_fused.h), in a translation unit of their own.
#include "engine/physics/world_fused.h"

namespace gust::detail::fused {

template GUST_FUSED_SCHEME(Integrator::Boris, float);
template GUST_FUSED_SCHEME(Integrator::Boris, double);

}  // namespace gust::detail::fused
