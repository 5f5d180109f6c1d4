// A fork-join pool for the step: run(parts, fn) calls fn(0) .. fn(parts - 1) on the pool's
// threads (the caller is one of them) and returns when every call has returned.
//
// The threads claim the parts in order, each taking the next one when it is free, so nothing
// may depend on which thread runs a part: callers give each part a disjoint slice of the work
// whose result does not depend on which thread computes it (World splits particles into ranges
// and every particle's update reads only its own state), so results are bit-identical for any
// thread count. A worker that is late to a job (not yet woken, or its CPU taken from it) leaves
// its part to whoever is free, the caller included, so a job never waits for a thread that has
// not started. The workers sleep on a futex between jobs (std::atomic wait/notify on a 32-bit
// word, so that a notify wakes this pool's workers and no other's), so an idle pool costs
// nothing. An empty job costs about 1.2 us back to back and 2 us when the workers have gone to
// sleep (the caller runs its parts before they are up); a woken worker started 5-54 us after
// the job was posted (medians, 2-core VM, timed with the pool before the parts were claimed;
// docs/physics.md), which is why World only splits steps with enough particles to pay for it.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace gust {

class ThreadPool {
public:
    /// threads: the threads a job runs on, the caller included (1: no worker is started).
    explicit ThreadPool(unsigned threads);
    ~ThreadPool();
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    unsigned size() const { return unsigned(workers_.size()) + 1; }

    /// Calls fn(p) for every p in [0, parts); returns when all have returned. fn must not throw.
    /// Not reentrant: one job at a time, from one thread.
    template <typename Fn>
    void run(unsigned parts, Fn&& fn) {
        using F = std::remove_reference_t<Fn>;
        run_erased(
            parts, [](void* f, unsigned p) { (*static_cast<F*>(f))(p); },
            const_cast<void*>(static_cast<const void*>(&fn)));
    }

private:
    using Call = void (*)(void*, unsigned);
    void run_erased(unsigned parts, Call call, void* fn);
    void work();
    void run_parts();

    std::vector<std::thread> workers_;
    // The job: call_ and fn_ are written before claims_ publishes it (release), and read by a
    // thread only after it has claimed a part (acquire), so while that part runs they are the
    // job's: the job cannot end, nor the next one be written, before its claimed parts are done.
    Call call_ = nullptr;
    void* fn_ = nullptr;
    std::atomic<std::uint64_t> claims_{0};      // parts (high 32 bits), next part to claim (low 32)
    std::atomic<unsigned> done_{0};             // parts of the job that have returned
    std::atomic<std::uint32_t> generation_{0};  // +1 a job, after claims_; the workers wait on it
    std::atomic<bool> stop_{false};
};

/// Splits [0, n) into at most `parts` contiguous ranges whose bounds are multiples of `align`
/// (the last one ends at n), and calls fn(begin, end) for each on the pool; with no pool, one
/// call for the whole range on the caller. fn may take a third argument, the range's index
/// p (ranges are in order of p), to write into a buffer of its own: concatenated in order of
/// p, such buffers hold their items in particle order whatever the thread count.
template <typename Fn>
void parallel_ranges(ThreadPool* pool, std::size_t n, std::size_t align, Fn&& fn) {
    auto call = [&](std::size_t begin, std::size_t end, unsigned p) {
        if constexpr (std::is_invocable_v<Fn&, std::size_t, std::size_t, unsigned>)
            fn(begin, end, p);
        else
            fn(begin, end);
    };
    const unsigned threads = pool != nullptr ? pool->size() : 1;
    const std::size_t blocks = (n + align - 1) / align;
    if (threads <= 1 || blocks <= 1) {
        call(std::size_t{0}, n, 0u);
        return;
    }
    const unsigned parts = unsigned(std::min<std::size_t>(threads, blocks));
    pool->run(parts, [&](unsigned p) {
        const std::size_t begin = std::min(n, blocks * p / parts * align);
        const std::size_t end = std::min(n, blocks * (p + 1) / parts * align);
        call(begin, end, p);
    });
}

}  // namespace gust
