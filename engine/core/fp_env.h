// The floating-point environment of the simulation thread.
#pragma once

namespace gust {

/// Sets flush-to-zero and denormals-are-zero for the lifetime of the guard and restores the
/// previous mode after. A resting pile of particles produces denormal velocities that make the
/// same kernel 27-38x slower on x86 without it. A no-op where the CPU has no such mode.
class DenormalFlushGuard {
public:
    DenormalFlushGuard();
    ~DenormalFlushGuard();
    DenormalFlushGuard(const DenormalFlushGuard&) = delete;
    DenormalFlushGuard& operator=(const DenormalFlushGuard&) = delete;

private:
    unsigned saved_ = 0;
};

/// Traps invalid, divide-by-zero and overflow (SIGFPE) while alive; the tests run physics under
/// it so that a NaN is caught where it is made. Restores the previous mask after.
class FpTrapGuard {
public:
    FpTrapGuard();
    ~FpTrapGuard();
    FpTrapGuard(const FpTrapGuard&) = delete;
    FpTrapGuard& operator=(const FpTrapGuard&) = delete;

private:
    int saved_ = 0;
};

}  // namespace gust
