// The number of global operator new calls so far (allocation_counter.cpp replaces them).
#pragma once

#include <cstdint>

namespace gust::test {
std::uint64_t allocation_count();
}
