// The wall stage's entry point (collide_range, world_impl.h): the instruction set of the
// process (kernel_isa()) picks the instantiation of world_walls.h it runs.
#include "engine/physics/kernels.h"

namespace gust::detail {

template <typename T>
void collide_range(const Walls<T>& walls, T h, const StateView<T>& now, std::size_t begin,
                   std::size_t end, const StateView<const T>& s0, const T* inv_mass,
                   IndexCallback on_change, const ImpactLog<T>* log) {
    switch (kernel_isa()) {
#define GUST_ISA_CASE(ns, value) \
    case Isa::value:             \
        return walls::ns::collide_range<T>(walls, h, now, begin, end, s0, inv_mass, on_change, log);
        GUST_FOR_EACH_KERNEL_ISA(GUST_ISA_CASE)
#undef GUST_ISA_CASE
        default:
            return walls::baseline::collide_range<T>(walls, h, now, begin, end, s0, inv_mass,
                                                     on_change, log);
    }
}

template void collide_range<float>(const Walls<float>&, float, const StateView<float>&, std::size_t,
                                   std::size_t, const StateView<const float>&, const float*,
                                   IndexCallback, const ImpactLog<float>*);
template void collide_range<double>(const Walls<double>&, double, const StateView<double>&,
                                    std::size_t, std::size_t, const StateView<const double>&,
                                    const double*, IndexCallback, const ImpactLog<double>*);

}  // namespace gust::detail
