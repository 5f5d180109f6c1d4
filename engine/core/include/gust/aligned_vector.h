// AlignedVector<T>: a std::vector whose storage starts on a 64-byte boundary, a cache line and
// one AVX-512 vector. The particle arrays are kept in it: a 64-byte load from an array that
// starts 16 bytes into a line (where glibc's malloc puts a large block) spans two lines every
// time, and a streaming loop in AVX-512 then runs at half speed (docs/benchmarks.md,
// "Instruction sets").
//
// A large array also starts at an offset within a page of its own, one of eight in turn. A large
// block from glibc's malloc is a fresh mapping, so every particle array would start at the same
// offset in its page: the i-th elements of x, v and f then share their address's low 12 bits, so
// they fall in one set of the L1 cache (whose set is those bits' upper six) and the core's check of
// a load against earlier stores, by those bits, sees false matches (4K aliasing). The tornado's
// step at 1M particles took 1.15x as long under AVX-512 (docs/benchmarks.md, "Arrays a page apart",
// with what it costs elsewhere). jemalloc staggers its large allocations likewise
// (opt.cache_oblivious).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <new>
#include <vector>

namespace gust {

inline constexpr std::size_t kArrayAlignment = 64;

namespace detail {

inline constexpr std::size_t kPageBytes = 4096;
/// Arrays of at least this many bytes are staggered: glibc's malloc maps blocks this large
/// (its default mmap threshold) a page at a time. Each costs a page more, 3.1% of the
/// smallest.
inline constexpr std::size_t kStaggerBytes = std::size_t{128} << 10;

/// Large arrays start at one of a page's eighths, each 5/8 of a page on from the last one's
/// (0, 5, 2, 7, 4, 1, 6, 3 eighths): any 8 in a row start 512 bytes apart or more, and of
/// ten in a row (a world's hot arrays) an L1 set holds the i-th elements of two at most. (A step of
/// 39 cache lines, which visits all 64 but puts some arrays 192 bytes apart, was no faster.)
inline std::size_t next_page_offset() {
    static std::atomic<std::size_t> arrays{0};
    return arrays.fetch_add(1, std::memory_order_relaxed) * 5 % 8 * (kPageBytes / 8);
}

/// bytes at a 64-byte boundary, at the offset next_page_offset() in a page when bytes is
/// kStaggerBytes or more; the block's own address is kept in the pointer before them. The
/// array starts 64 to 4096 bytes into its block (both are 64-byte aligned), so a page more
/// holds it.
inline void* allocate_array(std::size_t bytes) {
    constexpr std::align_val_t kAlign{kArrayAlignment};
    if (bytes < kStaggerBytes)
        return ::operator new(bytes, kAlign);
    if (bytes > std::numeric_limits<std::size_t>::max() - kPageBytes)
        throw std::bad_array_new_length();
    auto* block = static_cast<std::byte*>(::operator new(bytes + kPageBytes, kAlign));
    const std::uintptr_t first = reinterpret_cast<std::uintptr_t>(block) + kArrayAlignment;
    std::byte* array = block + kArrayAlignment + (next_page_offset() - first) % kPageBytes;
    std::memcpy(array - sizeof(block), &block, sizeof(block));
    return array;
}

inline void deallocate_array(void* array, std::size_t bytes) noexcept {
    constexpr std::align_val_t kAlign{kArrayAlignment};
    if (bytes >= kStaggerBytes)
        std::memcpy(&array, static_cast<std::byte*>(array) - sizeof(array), sizeof(array));
    // The unsized form: Clang before 19 leaves the sized deallocation functions undeclared
    // unless -fsized-deallocation is given.
    ::operator delete(array, kAlign);
}

}  // namespace detail

template <typename T>
struct CacheAlignedAllocator {
    using value_type = T;

    CacheAlignedAllocator() = default;
    template <typename U>
    CacheAlignedAllocator(const CacheAlignedAllocator<U>&) noexcept {}  // NOLINT: rebinding

    T* allocate(std::size_t n) {
        if (n > std::numeric_limits<std::size_t>::max() / sizeof(T))
            throw std::bad_array_new_length();
        return static_cast<T*>(detail::allocate_array(n * sizeof(T)));
    }
    void deallocate(T* p, std::size_t n) noexcept { detail::deallocate_array(p, n * sizeof(T)); }

    template <typename U>
    bool operator==(const CacheAlignedAllocator<U>&) const noexcept {
        return true;
    }
};

template <typename T>
using AlignedVector = std::vector<T, CacheAlignedAllocator<T>>;

}  // namespace gust
