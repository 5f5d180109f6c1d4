// The one Catch2 main of every test executable (compiled once, tests/CMakeLists.txt): it runs
// the session and turns a run whose only non-passes are skips into kSkipExitCode (skip.h).
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <atomic>

#include "tests/support/skip.h"

namespace gust::test {
namespace {
std::atomic<bool> g_skipped{false};
}  // namespace

void mark_skipped() {
    g_skipped.store(true);
}
bool any_skipped() {
    return g_skipped.load();
}

}  // namespace gust::test

int main(int argc, char* argv[]) {
    const int result = Catch::Session().run(argc, argv);
    if (result == 0 && gust::test::any_skipped())
        return gust::test::kSkipExitCode;
    return result;
}
