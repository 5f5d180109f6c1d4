#include <catch2/catch.hpp>

#include <atomic>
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
