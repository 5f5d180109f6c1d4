// The instruction sets of the kernels (gust/isa.h): what this build has, what this CPU runs,
// and GUST_ISA.
#include "gust/isa.h"

#include <cstdlib>
#include <stdexcept>

#include "engine/physics/kernel_isa.h"

namespace gust {

std::string_view isa_name(Isa isa) {
    switch (isa) {
        case Isa::Sse2:
            return GUST_KERNEL_X86 ? "sse2" : "baseline";
        case Isa::Avx2:
            return "avx2";
        case Isa::Avx512:
            return "avx512";
    }
    return "?";
}

bool isa_compiled(Isa isa) {
    switch (isa) {
#define GUST_ISA_CASE(ns, value) \
    case Isa::value:             \
        return true;
        GUST_FOR_EACH_KERNEL_ISA(GUST_ISA_CASE)
#undef GUST_ISA_CASE
        default:
            return false;
    }
}

bool isa_available(Isa isa) {
    if (!isa_compiled(isa))
        return false;
    switch (isa) {
        case Isa::Sse2:
            return true;
#if GUST_KERNEL_X86
        // libgcc's and compiler-rt's CPU model checks the OS saves the wide registers (XCR0)
        // before it reports AVX2 or AVX-512.
        case Isa::Avx2:
            __builtin_cpu_init();
            return __builtin_cpu_supports("avx2");
        case Isa::Avx512:
            __builtin_cpu_init();
            return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
                   __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq");
#endif
        default:
            return false;
    }
}

Isa widest_isa() {
    Isa widest = Isa::Sse2;
    for (const Isa isa : kIsas)
        if (isa_available(isa))
            widest = isa;
    return widest;
}

namespace {

/// "sse2, avx2 and avx512": the names of the instruction sets that pass `keep`, the last two
/// joined by `last`.
template <typename Keep>
std::string list_isas(Keep keep, std::string_view last = " and ") {
    std::string names;
    std::size_t count = 0, total = 0;
    for (const Isa isa : kIsas)
        total += keep(isa) ? 1 : 0;
    for (const Isa isa : kIsas) {
        if (!keep(isa))
            continue;
        if (count > 0)
            names += count + 1 == total ? last : ", ";
        names += isa_name(isa);
        ++count;
    }
    return names;
}

}  // namespace

IsaChoice choose_isa(const char* requested) {
    if (requested == nullptr || *requested == '\0')
        return {widest_isa(), {}};
    const std::string_view name = requested;
    for (const Isa isa : kIsas) {
        if (name != isa_name(isa))
            continue;
        const std::string asked = "GUST_ISA=" + std::string(name) + ": ";
        if (!isa_compiled(isa))
            return {isa, asked + "this build has no " + std::string(name) + " kernels (it has " +
                             list_isas(isa_compiled) + ": CMake's GUST_KERNEL_ISAS)"};
        if (!isa_available(isa))
            return {isa, asked + "this CPU does not run " + std::string(name) + " (it runs " +
                             list_isas(isa_available) + ")"};
        return {isa, {}};
    }
    return {Isa::Sse2, "GUST_ISA=" + std::string(name) + ": not an instruction set (use " +
                           list_isas([](Isa) { return true; }, " or ") + ")"};
}

Isa active_isa() {
    static const IsaChoice choice = choose_isa(std::getenv("GUST_ISA"));
    if (!choice.error.empty())
        throw std::runtime_error(choice.error);
    return choice.isa;
}

}  // namespace gust
