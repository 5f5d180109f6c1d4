// AlignedVector<T>: a std::vector whose storage starts on a 64-byte boundary, a cache line and
// one AVX-512 vector. The particle arrays are kept in it: a 64-byte load from an array that
// starts 16 bytes into a line (where glibc's malloc puts a large block) spans two lines every
// time, and a streaming loop in AVX-512 then runs at half speed (docs/benchmarks.md,
// "Instruction sets").
#pragma once

#include <cstddef>
#include <limits>
#include <new>
#include <vector>

namespace gust {

inline constexpr std::size_t kArrayAlignment = 64;

template <typename T>
struct CacheAlignedAllocator {
    using value_type = T;

    CacheAlignedAllocator() = default;
    template <typename U>
    CacheAlignedAllocator(const CacheAlignedAllocator<U>&) noexcept {}  // NOLINT: rebinding

    T* allocate(std::size_t n) {
        if (n > std::numeric_limits<std::size_t>::max() / sizeof(T))
            throw std::bad_array_new_length();
        return static_cast<T*>(::operator new (n * sizeof(T), std::align_val_t{kArrayAlignment}));
    }
    // The unsized form: Clang before 19 leaves the sized deallocation functions undeclared
    // unless -fsized-deallocation is given.
    void deallocate(T* p, std::size_t) noexcept {
        ::operator delete (p, std::align_val_t{kArrayAlignment});
    }

    template <typename U>
    bool operator==(const CacheAlignedAllocator<U>&) const noexcept {
        return true;
    }
};

template <typename T>
using AlignedVector = std::vector<T, CacheAlignedAllocator<T>>;

}  // namespace gust
