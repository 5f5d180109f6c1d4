// GUST_IVDEP: the loop's iterations are independent. Internal to gust::physics.
#pragma once

// On a loop whose iterations each read and write only their own particle's (or spring's)
// elements: GCC does not honour __restrict on struct members (Arrays<T> in world_fused.h) and
// the generic path's stage arrays may be the store's own, so without it the compiler assumes
// aliasing and keeps the loop scalar. Element-wise either way, so the results are the same bits.
#if defined(__GNUC__) && !defined(__clang__)
#define GUST_IVDEP _Pragma("GCC ivdep")
#elif defined(__clang__)
#define GUST_IVDEP _Pragma("clang loop vectorize(assume_safety)")
#else
#define GUST_IVDEP
#endif
