// The instruction sets of the kernels (gust/isa.h): what GUST_ISA may ask for, and what is
// refused. That every one gives the same bits is the determinism suite's, run under each
// (tests/determinism/CMakeLists.txt).
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "gust/aligned_vector.h"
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

TEST_CASE("every particle array starts on a 64-byte boundary, for the widest vectors", "[isa]") {
    // An AVX-512 load from an array 16 bytes into a cache line spans two lines: half speed.
    WorldDesc d;
    d.settings.dt = 1.0 / 60.0;
    d.settings.seed = 3;
    for (int i = 0; i < 1000; ++i)
        d.particles.push_back({{double(i), 1, 0}, {0, 0, 0}, 1.0 + i % 3, 0.0, false});
    d.forces.push_back(GravityDesc{});
    World<float> world = World<float>::create(d).value();
    const ParticleStore<float>& s = world.particles();
    const auto aligned = [](const void* p) {
        return reinterpret_cast<std::uintptr_t>(p) % kArrayAlignment == 0;
    };
    for (const float* a :
         {s.x.data(), s.y.data(), s.z.data(), s.vx.data(), s.vy.data(), s.vz.data(), s.fx.data(),
          s.fy.data(), s.fz.data(), s.inv_mass.data(), s.mass.data()})
        CHECK(aligned(a));
    CHECK(aligned(s.id.data()));
    CHECK(kArrayAlignment == 64);
}

TEST_CASE("large arrays start at different offsets in their pages", "[isa]") {
    // Arrays at one offset in their pages share the low 12 bits of their i-th elements' address:
    // a loop that streams them fills one L1 set and sees false store-to-load matches
    // (aligned_vector.h). Blocks beyond glibc's largest mmap threshold (32 MiB) are always fresh
    // mappings, at one offset in their pages: any 8 arrays in a row must still start 512 bytes
    // apart or more in their pages. reserve() maps them untouched.
    std::vector<AlignedVector<float>> arrays(16);
    std::vector<std::size_t> offsets;
    for (AlignedVector<float>& a : arrays) {
        a.reserve((std::size_t{40} << 20) / sizeof(float));
        const auto address = reinterpret_cast<std::uintptr_t>(a.data());
        CHECK(address % kArrayAlignment == 0);
        offsets.push_back(address % 4096);
    }
    for (std::size_t i = 0; i < offsets.size(); ++i) {
        for (std::size_t j = i + 1; j < std::min(offsets.size(), i + 8); ++j) {
            const std::size_t gap = (offsets[j] - offsets[i]) % 4096;
            CAPTURE(i, j, offsets[i], offsets[j]);
            CHECK(std::min(gap, 4096 - gap) >= 512);
        }
    }

    // Every byte of a staggered array is its own: write them all, grow it, free it (the
    // sanitizer build checks the bounds).
    AlignedVector<std::uint8_t> big(detail::kStaggerBytes, 1);
    big.resize(3 * detail::kStaggerBytes, 2);
    CHECK(big.front() == 1);
    CHECK(big.back() == 2);
    CHECK(reinterpret_cast<std::uintptr_t>(big.data()) % kArrayAlignment == 0);
}

}  // namespace gust::test
