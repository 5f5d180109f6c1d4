// Skipping a test case honestly: a case whose input or backend is missing calls GUST_SKIP, which
// says why and ends the case. The shared test main (catch_main.cpp) then exits with
// kSkipExitCode instead of 0, and CTest (SKIP_RETURN_CODE, tests/CMakeLists.txt) reports the
// case as skipped, never as passed. A failure in the same run still exits as a failure.
#pragma once

#include <catch2/catch.hpp>

namespace gust::test {

/// The exit code of a run in which every case that ran passed and at least one skipped.
inline constexpr int kSkipExitCode = 77;

/// Records that the running case skipped (read by the test main).
void mark_skipped();
/// True when any case of this run skipped.
bool any_skipped();

}  // namespace gust::test

/// Ends the current TEST_CASE as skipped, with the reason in the output (WARN).
#define GUST_SKIP(reason)             \
    do {                              \
        ::gust::test::mark_skipped(); \
        WARN("SKIPPED: " << reason);  \
        return;                       \
    } while (false)
