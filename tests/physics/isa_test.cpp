// The instruction sets of the kernels (gust/isa.h): what GUST_ISA may ask for, and what is
// refused. That every one gives the same bits is the determinism suite's, run under each
// (tests/determinism/CMakeLists.txt).
#include <string>

#include "gust/isa.h"
#include "tests/physics/physics_test_support.h"
#include "tests/support/skip.h"

namespace gust::test {

TEST_CASE("with no GUST_ISA the widest instruction set this CPU runs is chosen", "[isa]") {
    for (const char* nothing : {static_cast<const char*>(nullptr), ""}) {
        const IsaChoice choice = choose_isa(nothing);
        CHECK(choice.error.empty());
        CHECK(choice.isa == widest_isa());
    }
    CHECK(isa_available(Isa::Sse2));
    for (const Isa isa : kIsas)
        if (isa_available(isa))
            CHECK(isa <= widest_isa());
}

TEST_CASE("GUST_ISA names any instruction set this CPU runs", "[isa]") {
    for (const Isa isa : kIsas) {
        if (!isa_available(isa))
            continue;
        const IsaChoice choice = choose_isa(std::string(isa_name(isa)).c_str());
        INFO(isa_name(isa));
        CHECK(choice.error.empty());
        CHECK(choice.isa == isa);
    }
}

TEST_CASE("GUST_ISA naming no instruction set is an error that lists them", "[isa]") {
    const IsaChoice choice = choose_isa("avx3");
    CHECK(choice.error == "GUST_ISA=avx3: not an instruction set (use " +
                              std::string(isa_name(Isa::Sse2)) + ", avx2 or avx512)");
    CHECK_FALSE(choose_isa("AVX2").error.empty());  // the names are lower case
}

TEST_CASE("GUST_ISA naming an instruction set this machine lacks is an error", "[isa]") {
    bool any = false;
    for (const Isa isa : kIsas) {
        if (isa_available(isa))
            continue;
        any = true;
        const std::string name(isa_name(isa));
        const IsaChoice choice = choose_isa(name.c_str());
        INFO(choice.error);
        CHECK(choice.error.rfind("GUST_ISA=" + name + ": ", 0) == 0);
        CHECK((choice.error.find("this CPU does not run " + name) != std::string::npos ||
               choice.error.find("this build has no " + name) != std::string::npos));
    }
    if (!any)
        GUST_SKIP("this build and CPU have every instruction set: none to refuse");
}

}  // namespace gust::test
