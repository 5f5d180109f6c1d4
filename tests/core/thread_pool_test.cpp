#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "engine/core/thread_pool.h"

namespace gust::test {

TEST_CASE("a pool runs every part exactly once, job after job", "[core][threads]") {
    for (unsigned threads : {1u, 2u, 3u, 8u}) {
        INFO(threads << " threads");
        ThreadPool pool(threads);
        CHECK(pool.size() == threads);
        for (unsigned parts : {0u, 1u, 2u, 5u, 17u}) {
            for (int job = 0; job < 200; ++job) {
                std::vector<std::atomic<int>> runs(parts);
                pool.run(parts, [&](unsigned p) { runs[p].fetch_add(1); });
                for (unsigned p = 0; p < parts; ++p)
                    REQUIRE(runs[p].load() == 1);
            }
        }
    }
}

TEST_CASE("a pool's parts go to whichever thread is free", "[core][threads]") {
    // Part 0 waits for the last part: whichever thread holds part 0, the other claims the rest.
    // With parts dealt to threads in turn (p % size), the holder of part 0 would hold the last
    // part too, and wait for it until the deadline.
    ThreadPool pool(2);
    for (int job = 0; job < 50; ++job) {
        std::atomic<bool> last_done{false};
        std::atomic<bool> waited_out{false};
        pool.run(3, [&](unsigned p) {
            if (p == 2) {
                last_done = true;
            } else if (p == 0) {
                const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
                while (!last_done.load()) {
                    if (std::chrono::steady_clock::now() > deadline) {
                        waited_out = true;
                        return;
                    }
                    std::this_thread::yield();
                }
            }
        });
        REQUIRE_FALSE(waited_out.load());
    }
}

TEST_CASE("parallel_ranges covers [0, n) once, in aligned contiguous ranges", "[core][threads]") {
    ThreadPool pool(3);
    for (ThreadPool* p : {static_cast<ThreadPool*>(nullptr), &pool}) {
        for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{127}, std::size_t{128},
                              std::size_t{129}, std::size_t{1000}, std::size_t{100003}}) {
            INFO("n = " << n << (p ? ", pool of 3" : ", no pool"));
            std::vector<std::atomic<int>> hits(n);
            std::atomic<int> calls{0};
            std::atomic<bool> aligned{true};
            parallel_ranges(p, n, 128, [&](std::size_t begin, std::size_t end) {
                calls.fetch_add(1);
                if (begin % 128 != 0 || (end != n && end % 128 != 0) || begin > end)
                    aligned = false;
                for (std::size_t i = begin; i < end; ++i)
                    hits[i].fetch_add(1);
            });
            CHECK(aligned.load());
            CHECK(calls.load() <= 3);
            for (std::size_t i = 0; i < n; ++i)
                REQUIRE(hits[i].load() == 1);
        }
    }
}

}  // namespace gust::test
