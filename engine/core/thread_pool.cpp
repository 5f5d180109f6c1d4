#include "engine/core/thread_pool.h"

#include "engine/core/fp_env.h"

namespace gust {

ThreadPool::ThreadPool(unsigned threads) {
    for (unsigned t = 1; t < threads; ++t)
        workers_.emplace_back([this, t] { work(t); });
}

ThreadPool::~ThreadPool() {
    stop_.store(true, std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_release);
    generation_.notify_all();
    for (std::thread& w : workers_)
        w.join();
}

void ThreadPool::run_parts(unsigned thread) {
    for (unsigned p = thread; p < parts_; p += size())
        call_(fn_, p);
}

void ThreadPool::run_erased(unsigned parts, Call call, void* fn) {
    if (workers_.empty()) {
        for (unsigned p = 0; p < parts; ++p)
            call(fn, p);
        return;
    }
    call_ = call;
    fn_ = fn;
    parts_ = parts;
    pending_.store(unsigned(workers_.size()), std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_release);
    generation_.notify_all();
    run_parts(0);
    // Wait for the workers: spin briefly (they finish at about the same time as the caller),
    // then sleep on the counter.
    for (int spin = 0; spin < 4096; ++spin) {
        if (pending_.load(std::memory_order_acquire) == 0)
            return;
    }
    for (unsigned left = pending_.load(std::memory_order_acquire); left != 0;
         left = pending_.load(std::memory_order_acquire)) {
        pending_.wait(left, std::memory_order_acquire);
    }
}

void ThreadPool::work(unsigned thread) {
    // The step's floating-point mode, on this thread too: flush denormals as the caller does
    // (World::step sets the same guard), so every thread rounds alike.
    DenormalFlushGuard flush;
    std::uint64_t seen = 0;
    for (;;) {
        generation_.wait(seen, std::memory_order_acquire);
        const std::uint64_t now = generation_.load(std::memory_order_acquire);
        if (now == seen)
            continue;  // spurious wake-up
        seen = now;
        if (stop_.load(std::memory_order_relaxed))
            return;
        run_parts(thread);
        if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1)
            pending_.notify_one();
    }
}

}  // namespace gust
