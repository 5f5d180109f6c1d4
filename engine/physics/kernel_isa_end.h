// Closes the region kernel_isa_begin.h opened.
#if GUST_KERNEL_LEVEL == 1 || GUST_KERNEL_LEVEL == 2
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
#endif
