// Opens the region of a kernel unit's code compiled for GUST_KERNEL_LEVEL's instruction set
// (kernel_isa.h); kernel_isa_end.h closes it. No include guard: a unit opens it once.
//
// The target strings give no FMA of their own accord: -ffp-contract=off (GustWarnings.cmake)
// keeps every a * b + c two roundings, so each instruction set computes the baseline's bits.
// AVX-512 is asked for 512-bit vectors: GCC's generic tuning would otherwise keep some loops
// at 256 bits.
#ifndef GUST_KERNEL_LEVEL
#error "a kernel unit defines GUST_KERNEL_ISA and GUST_KERNEL_LEVEL (kernel_isa.h)"
#endif
#if GUST_KERNEL_LEVEL == 1
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif
#elif GUST_KERNEL_LEVEL == 2
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx512f,avx512vl,avx512bw,avx512dq"))), \
                             apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx512f,avx512vl,avx512bw,avx512dq,prefer-vector-width=512")
#endif
#endif
