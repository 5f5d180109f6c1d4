// The instruction sets this build compiles the kernels for (gust/isa.h). Internal.
//
// Each kernel unit (engine/physics/CMakeLists.txt, gust_kernel_units) is generated once per
// instruction set in GUST_KERNEL_ISAS: it defines GUST_KERNEL_ISA, the namespace its kernels go
// in (baseline, avx2 or avx512), and GUST_KERNEL_LEVEL (0, 1 or 2), then includes its kernels'
// header, which compiles its templates for that instruction set between
// kernel_isa_begin.h and kernel_isa_end.h. The headers those templates call into are included
// before the region, so whatever they emit out of line is baseline code, the same in every
// unit (the linker keeps one copy of an inline function, and it must run on every CPU); what
// they inline into a kernel is compiled with the kernel's instruction set.
#pragma once

#include "gust/isa.h"

#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
#define GUST_KERNEL_X86 1
#else
#define GUST_KERNEL_X86 0
#endif

// X(namespace, gust::Isa value) for each instruction set with kernels in this build: the
// dispatchers' switches and the kernels' declarations are written once over it.
#define GUST_KERNEL_ISA_BASELINE(X) X(baseline, Sse2)
#if GUST_KERNEL_X86 && defined(GUST_KERNELS_AVX2)
#define GUST_KERNEL_ISA_AVX2(X) X(avx2, Avx2)
#else
#define GUST_KERNEL_ISA_AVX2(X)
#endif
#if GUST_KERNEL_X86 && defined(GUST_KERNELS_AVX512)
#define GUST_KERNEL_ISA_AVX512(X) X(avx512, Avx512)
#else
#define GUST_KERNEL_ISA_AVX512(X)
#endif
#define GUST_FOR_EACH_KERNEL_ISA(X) \
    GUST_KERNEL_ISA_BASELINE(X) GUST_KERNEL_ISA_AVX2(X) GUST_KERNEL_ISA_AVX512(X)

namespace gust::detail {

/// The instruction set the kernels run in (gust::active_isa, decided once a process).
inline Isa kernel_isa() {
    static const Isa isa = active_isa();
    return isa;
}

}  // namespace gust::detail
