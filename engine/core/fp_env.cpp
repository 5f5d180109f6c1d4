#include "engine/core/fp_env.h"

#include <cfenv>

#if defined(__SSE2__) || defined(__x86_64__)
#include <xmmintrin.h>
#define GUST_HAS_MXCSR 1
#endif

namespace gust {

DenormalFlushGuard::DenormalFlushGuard() {
#ifdef GUST_HAS_MXCSR
    saved_ = _mm_getcsr();
    constexpr unsigned kFlushToZero = 0x8000;
    constexpr unsigned kDenormalsAreZero = 0x0040;
    _mm_setcsr(saved_ | kFlushToZero | kDenormalsAreZero);
#endif
}

DenormalFlushGuard::~DenormalFlushGuard() {
#ifdef GUST_HAS_MXCSR
    _mm_setcsr(saved_);
#endif
}

FpTrapGuard::FpTrapGuard() {
#if defined(__GLIBC__)
    saved_ = fegetexcept();
    std::feclearexcept(FE_ALL_EXCEPT);
    feenableexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW);
#endif
}

FpTrapGuard::~FpTrapGuard() {
#if defined(__GLIBC__)
    fedisableexcept(FE_ALL_EXCEPT);
    std::feclearexcept(FE_ALL_EXCEPT);
    feenableexcept(saved_);
#endif
}

}  // namespace gust
