// The one Catch2 main of every test executable (compiled once, tests/CMakeLists.txt): it runs
// the session and turns a run whose only non-passes are skips into kSkipExitCode (skip.h). A
// run under a GUST_ISA that this build or CPU does not have (the determinism suite is run under
// each, tests/determinism/CMakeLists.txt) is skipped whole.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "gust/isa.h"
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
    if (const char* requested = std::getenv("GUST_ISA"); requested != nullptr) {
        const gust::IsaChoice choice = gust::choose_isa(requested);
        if (!choice.error.empty()) {
            // A known name is a machine that lacks it: skipped. Any other name is a mistake.
            const bool known = std::any_of(
                gust::kIsas.begin(), gust::kIsas.end(),
                [&](gust::Isa i) { return gust::isa_name(i) == std::string_view(requested); });
            std::fprintf(stderr, "%s: %s\n", known ? "skipped" : "error", choice.error.c_str());
            return known ? gust::test::kSkipExitCode : 1;
        }
    }
    const int result = Catch::Session().run(argc, argv);
    if (result == 0 && gust::test::any_skipped())
        return gust::test::kSkipExitCode;
    return result;
}
