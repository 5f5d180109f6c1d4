// The hand-written references of the instruction set gust's kernels run in
// (handwritten_kernels.h; the loops are in handwritten_loops.h).
#include "bench/handwritten_kernels.h"

#include "engine/physics/kernel_isa.h"

namespace gust::bench {

#define GUST_DECLARE_HANDWRITTEN(ns, value) \
    namespace ns {                          \
    extern const Handwritten kHandwritten;  \
    }
GUST_FOR_EACH_KERNEL_ISA(GUST_DECLARE_HANDWRITTEN)
#undef GUST_DECLARE_HANDWRITTEN

void SoaState::resize(std::size_t n) {
    for (AlignedVector<float>* a : {&x, &y, &z, &vx, &vy, &vz})
        a->assign(n, 0.0f);
}

const Handwritten& handwritten() {
    switch (detail::kernel_isa()) {
#define GUST_ISA_CASE(ns, value) \
    case Isa::value:             \
        return ns::kHandwritten;
        GUST_FOR_EACH_KERNEL_ISA(GUST_ISA_CASE)
#undef GUST_ISA_CASE
        default:
            return baseline::kHandwritten;
    }
}

}  // namespace gust::bench
