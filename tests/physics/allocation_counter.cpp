// Counts every global allocation, so that a test can show that World::step() makes none.
#include <atomic>
#include <cstdlib>
#include <new>

#include "tests/physics/allocation_counter.h"

namespace {
std::atomic<std::uint64_t> g_allocations{0};
}

namespace gust::test {
std::uint64_t allocation_count() {
    return g_allocations.load(std::memory_order_relaxed);
}
}  // namespace gust::test

void* operator new(std::size_t size) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    if (void* p = std::malloc(size == 0 ? 1 : size))
        return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
    return operator new(size);
}
void operator delete(void* p) noexcept {
    std::free(p);
}
void operator delete[](void* p) noexcept {
    std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
    std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
    std::free(p);
}
