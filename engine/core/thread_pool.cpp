#include "engine/core/thread_pool.h"

#include "engine/core/fp_env.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace gust {

namespace {

/// A spin-wait hint to the core (x86 pause), so that spinning costs its sibling less.
inline void relax() {
#if defined(__x86_64__) || defined(__i386__)
    _mm_pause();
#endif
}

}  // namespace

ThreadPool::ThreadPool(unsigned threads) {
    for (unsigned t = 1; t < threads; ++t)
        workers_.emplace_back([this] { work(); });
}

ThreadPool::~ThreadPool() {
    stop_.store(true, std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_release);
    generation_.notify_all();
    for (std::thread& w : workers_)
        w.join();
}

void ThreadPool::run_parts() {
    std::uint64_t c = claims_.load(std::memory_order_acquire);
    for (;;) {
        const auto parts = unsigned(c >> 32), p = unsigned(c);
        if (p >= parts)
            return;
        if (!claims_.compare_exchange_weak(c, c + 1, std::memory_order_acq_rel,
                                           std::memory_order_acquire)) {
            continue;
        }
        call_(fn_, p);
        if (done_.fetch_add(1, std::memory_order_acq_rel) + 1 == parts)
            done_.notify_one();
        c = claims_.load(std::memory_order_acquire);
    }
}

void ThreadPool::run_erased(unsigned parts, Call call, void* fn) {
    if (parts == 0)
        return;
    if (workers_.empty()) {
        for (unsigned p = 0; p < parts; ++p)
            call(fn, p);
        return;
    }
    call_ = call;
    fn_ = fn;
    done_.store(0, std::memory_order_relaxed);
    claims_.store(std::uint64_t{parts} << 32, std::memory_order_release);
    generation_.fetch_add(1, std::memory_order_release);
    generation_.notify_all();
    run_parts();
    // The parts the workers claimed: spin briefly (they finish at about the same time as the
    // caller), then sleep on the counter.
    for (int spin = 0; spin < 4096; ++spin) {
        if (done_.load(std::memory_order_acquire) == parts)
            return;
        relax();
    }
    for (unsigned d = done_.load(std::memory_order_acquire); d != parts;
         d = done_.load(std::memory_order_acquire)) {
        done_.wait(d, std::memory_order_acquire);
    }
}

void ThreadPool::work() {
    // The step's floating-point mode, on this thread too: flush denormals as the caller does
    // (World::step sets the same guard), so every thread rounds alike.
    DenormalFlushGuard flush;
    std::uint32_t seen = 0;
    for (;;) {
        generation_.wait(seen, std::memory_order_acquire);
        const std::uint32_t now = generation_.load(std::memory_order_acquire);
        if (now == seen)
            continue;  // spurious wake-up
        seen = now;
        if (stop_.load(std::memory_order_relaxed))
            return;
        run_parts();
    }
}

}  // namespace gust
