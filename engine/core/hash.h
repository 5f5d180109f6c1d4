// Counter-based random numbers and state hashing.
//
// Random numbers are a pure function of (seed, stream, index, draw): the k-th number drawn for
// the i-th particle of emitter e is the same whatever the frame rate, the thread count or the
// order in which particles were spawned. The mixer is SplitMix64's finaliser (Steele, Lea and
// Flood, "Fast splittable pseudorandom number generators", OOPSLA 2014), applied to a combination
// of the counters; it passes BigCrush as a counter-based generator.
//
// Rejected alternative: a std::mt19937 per emitter with std::uniform_real_distribution. Its
// output depends on how many numbers earlier steps consumed, and the distribution's algorithm
// differs between standard libraries (libstdc++ and libc++ disagree), so replays would diverge.
#pragma once

#include <cstdint>
#include <cstring>
#include <span>

namespace gust {

constexpr std::uint64_t mix64(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

/// 64 random bits for draw `draw` of item `index` in stream `stream` under `seed`.
constexpr std::uint64_t counter_hash(std::uint64_t seed, std::uint64_t stream, std::uint64_t index,
                                     std::uint64_t draw) {
    constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ULL;
    std::uint64_t h = mix64(seed + kGolden);
    h = mix64(h ^ (stream + kGolden * 2));
    h = mix64(h ^ (index + kGolden * 3));
    return mix64(h ^ (draw + kGolden * 4));
}

/// A double uniform in [0, 1) from the top 53 bits: exact, the same on every platform.
constexpr double unit_double(std::uint64_t bits) {
    return double(bits >> 11) * (1.0 / 9007199254740992.0);
}

/// FNV-1a, 64 bit (Fowler, Noll, Vo): the state hash of the determinism tests.
class Fnv1a {
public:
    void add_bytes(const void* data, std::size_t size) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < size; ++i) {
            state_ ^= p[i];
            state_ *= 0x100000001b3ULL;
        }
    }
    template <typename T>
    void add(const T& value) {
        add_bytes(&value, sizeof(T));
    }
    template <typename T>
    void add_span(std::span<const T> values) {
        add_bytes(values.data(), values.size_bytes());
    }
    std::uint64_t value() const { return state_; }

private:
    std::uint64_t state_ = 0xcbf29ce484222325ULL;
};

}  // namespace gust
