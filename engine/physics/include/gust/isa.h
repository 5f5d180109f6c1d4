// The instruction sets gust's kernels are compiled for, and the one they run in.
//
// A build for x86-64 needs no -march: the kernels (the integrators' loops, the curl noise) are
// compiled for SSE2, AVX2 and AVX-512 side by side, and the widest one this CPU runs is chosen
// when the first world steps. GUST_ISA=sse2|avx2|avx512 in the environment forces one (tests,
// benchmarks). Every one gives the same bits: the same operations in the same order, no FMA
// contraction, no approximate reciprocal (docs/physics.md, "Instruction sets").
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace gust {

enum class Isa : std::uint8_t {
    Sse2,    // the x86-64 baseline (on another architecture: its baseline, named "baseline")
    Avx2,    // AVX2, 256-bit vectors
    Avx512,  // AVX-512 F, VL, BW and DQ, 512-bit vectors
};

inline constexpr std::array<Isa, 3> kIsas = {Isa::Sse2, Isa::Avx2, Isa::Avx512};

/// "sse2", "avx2" or "avx512": the names GUST_ISA takes.
std::string_view isa_name(Isa isa);

/// Whether this build has kernels for isa (GUST_KERNEL_ISAS, engine/physics/CMakeLists.txt).
bool isa_compiled(Isa isa);

/// Whether this build has kernels for isa and this CPU and its OS run them.
bool isa_available(Isa isa);

/// The widest instruction set isa_available() accepts.
Isa widest_isa();

/// What GUST_ISA asks for: `requested` (null or empty: nothing) resolved against this build
/// and this CPU. `error` is empty when it can be honoured, and otherwise says why, naming the
/// instruction sets that are there.
struct IsaChoice {
    Isa isa = Isa::Sse2;
    std::string error;
};
IsaChoice choose_isa(const char* requested);

/// The instruction set the kernels run in: GUST_ISA's, or else the widest available. Decided
/// at the first call, for the process. Throws std::runtime_error with choose_isa's message
/// when GUST_ISA asks for one that is unknown or not available.
Isa active_isa();

}  // namespace gust
