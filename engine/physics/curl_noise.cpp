// Curl noise: the air of a turbulence force (curl_noise.h; docs/physics.md, "Turbulence").
//
// Vectorised with the GCC/Clang vector extensions: each lane does the scalar noise's operations
// in its order (tests/physics/curl_noise_reference.h keeps that scalar noise; a test compares
// the bits in each instruction set). A pass evaluates the gradient noise of the potential's
// three components for G octaves at once: the 8 corners of its 3 G evaluations hash and take
// their dot products in one vector of 32 G lanes, and the fade-weighted blends run on vectors
// of 4 G lanes, each corner's a slice of the 32 G. An octave's fourth component lane repeats
// its first (same inputs, same operations: it raises nothing the first does not) and is never
// read. G is 1, 2 or 4: as many octaves as fill one register of the blends' vectors (SSE2: 1,
// AVX2: 2 of float, 1 of double; AVX-512: 4 and 2), at most as many as there are. A pass is a
// chain of some hundred dependent operations (floor, cell, hash, gradient, dot product, three
// levels of lerps) that the core does not overlap with the next octave's (some 400
// instructions later); side by side in one vector, the octaves' chains run together. Three
// octaves of float on AVX-512F: 142 ns a call one octave a pass, 73 ns four a pass
// (docs/benchmarks.md, "Turbulence").
//
// Rejected: the 8 corners of one component as the lanes (3 hashes of 8 lanes an octave). The
// blends then reduce across lanes (7 lerps of 8, 4, 2, 1 corners), a shuffle at every level,
// or need the 24 values transposed to 8 of 4 components; here a corner's components are
// already a slice. Not done: lanes across particles (every lane busy, no padding). The kernels
// call the force once a particle inside each integrator's loop, so it would restructure every
// kernel; docs/benchmarks.md ("Turbulence") gives what it would gain.
//
// No FMA: -ffp-contract=off (cmake/GustWarnings.cmake) keeps a * b + c two roundings in every
// variant, AVX-512F's included (it implies FMA in GCC's target options). floor, which SSE2 has
// no vector instruction for, is computed exactly from + - and compares (floor_lanes).
#include "engine/physics/curl_noise.h"

#include <algorithm>
#include <cstddef>
#include <limits>
#include <type_traits>
#include <utility>

#include "engine/physics/kernel_isa.h"

namespace gust::detail {

namespace {

#define GUST_NOISE_INLINE [[gnu::always_inline]] inline

template <typename T, int N>
using Lanes [[gnu::vector_size(N * sizeof(T))]] = T;

/// The lane type of a vector and its number of lanes.
template <typename V>
using LaneOf = std::remove_cvref_t<decltype(std::declval<V>()[0])>;
template <typename V>
inline constexpr int kLanes = int(sizeof(V) / sizeof(LaneOf<V>));

template <typename V>
GUST_NOISE_INLINE V splat(LaneOf<V> s) {
    return V{} + s;
}

/// Chris Wellons' lowbias32: a 32-bit integer mix with no bad bits (of a word, or lane by lane).
template <typename U>
GUST_NOISE_INLINE U mix(U x) {
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

/// floor, lane by lane, bit for bit std::floor's (-0 to -0, a NaN to itself) in the
/// round-to-nearest mode the simulation runs in: below 2^23 (float) or 2^52 (double) the
/// magnitude is rounded to a whole number by adding and taking away that power, given back its
/// sign, and one is taken away where that rounded above q; from there on every value is whole.
template <typename V>
GUST_NOISE_INLINE V floor_lanes(V q) {
    using T = LaneOf<V>;
    using Bits = decltype(q < q);
    using Bit = LaneOf<Bits>;
    constexpr T kWhole = T(1) / std::numeric_limits<T>::epsilon();
    const Bits bits = __builtin_bit_cast(Bits, q);
    const Bits sign = bits & std::numeric_limits<Bit>::min();
    const V magnitude = __builtin_bit_cast(V, bits ^ sign);
    const V rounded = (magnitude + kWhole) - kWhole;
    V r = __builtin_bit_cast(V, __builtin_bit_cast(Bits, rounded) | sign);
    r -= __builtin_bit_cast(V, (r > q) & __builtin_bit_cast(Bits, splat<V>(T(1))));
    return magnitude < kWhole ? r : q;
}

/// The lattice cell of a coordinate, as an integer: floor(q) clamped to +-2^30 (NaN to the
/// lower bound), so that the conversion is defined for any q; beyond the clamp the noise is
/// that of the last cell.
template <typename V>
GUST_NOISE_INLINE Lanes<std::uint32_t, kLanes<V>> cell(V floored) {
    const V bound = splat<V>(LaneOf<V>(1 << 30));
    floored = floored > -bound ? floored : -bound;
    floored = floored < bound ? floored : bound;
    return __builtin_convertvector(__builtin_convertvector(floored, Lanes<std::int32_t, kLanes<V>>),
                                   Lanes<std::uint32_t, kLanes<V>>);
}

/// Perlin's quintic fade 6t^5 - 15t^4 + 10t^3 and its derivative 30 t^2 (t - 1)^2.
template <typename V>
GUST_NOISE_INLINE V fade(V t) {
    using T = LaneOf<V>;
    return t * t * t * (t * (t * T(6) - T(15)) + T(10));
}
template <typename V>
GUST_NOISE_INLINE V fade_slope(V t) {
    using T = LaneOf<V>;
    const V s = t * (t - T(1));
    return T(30) * s * s;
}

template <typename V>
GUST_NOISE_INLINE V lerp(V t, V a, V b) {
    return a + t * (b - a);
}

/// The fade-weighted trilinear blend of eight corners' values.
template <typename S, typename V>
GUST_NOISE_INLINE V blend(const S& s, V u, V v, V w) {
    return lerp(w, lerp(v, lerp(u, s[0], s[1]), lerp(u, s[2], s[3])),
                lerp(v, lerp(u, s[4], s[5]), lerp(u, s[6], s[7])));
}

/// A pass evaluates G octaves (a group) at once. Its lanes: the blends' vectors have one lane
/// per potential component of each octave, lane 4 g + p component p of the group's octave g
/// (lane 4 g + 3 a copy of lane 4 g); the hashes' have one per corner of those, corner c's
/// in lanes 4 G c to 4 G c + 4 G - 1.
template <typename T, int G>
using Components = Lanes<T, 4 * G>;
template <typename T, int G>
using Corners = Lanes<T, 32 * G>;

/// Each component lane, repeated for the eight corners.
template <typename V, std::size_t... L>
GUST_NOISE_INLINE auto spread(V c, std::index_sequence<L...>) {
    return __builtin_shufflevector(c, c, (L % kLanes<V>)...);
}
template <typename V>
GUST_NOISE_INLINE auto spread(V c) {
    return spread(c, std::make_index_sequence<8 * kLanes<V>>{});
}

/// Bit b of each lane's corner: its offset (0 or 1) along axis b.
template <int G, std::uint32_t... L>
GUST_NOISE_INLINE Corners<std::uint32_t, G> corner_bit(int b,
                                                       std::integer_sequence<std::uint32_t, L...>) {
    return ((Corners<std::uint32_t, G>{L...} / std::uint32_t(4 * G)) >> b) & 1u;
}
template <int G>
GUST_NOISE_INLINE Corners<std::uint32_t, G> corner_bit(int b) {
    return corner_bit<G>(b, std::make_integer_sequence<std::uint32_t, 32 * G>{});
}

/// A corner lane's integer, as T (exact: the values are below 2^10).
template <typename T, int G>
GUST_NOISE_INLINE Corners<T, G> to_real(Corners<std::uint32_t, G> i) {
    return __builtin_convertvector(__builtin_convertvector(i, Corners<std::int32_t, G>),
                                   Corners<T, G>);
}

/// A value of each corner, corner c's component lanes in [c].
template <typename T, int G>
struct ByCorner {
    Components<T, G> at[8];
    const Components<T, G>& operator[](int c) const { return at[c]; }
};
template <typename T, int G>
GUST_NOISE_INLINE ByCorner<T, G> by_corner(Corners<T, G> k) {
    return __builtin_bit_cast(ByCorner<T, G>, k);
}

/// The gradients of the potential's components, lane by lane.
template <typename T, int G>
struct Gradients {
    Components<T, G> x, y, z;
};

/// The gradient of seeded gradient noise at each lane's q, with each lane's seed: the
/// fade-weighted trilinear blend of the corners' g . (q - corner), each corner's gradient g from
/// its hash (three 10-bit fields, each in [-1, 1]).
template <typename T, int G>
GUST_NOISE_INLINE Gradients<T, G> gradients(Components<T, G> qx, Components<T, G> qy,
                                            Components<T, G> qz,
                                            Components<std::uint32_t, G> seeds) {
    using C = Components<T, G>;
    using K = Corners<T, G>;
    using U = Components<std::uint32_t, G>;
    const C fx0 = floor_lanes(qx), fy0 = floor_lanes(qy), fz0 = floor_lanes(qz);
    const U i = cell(fx0), j = cell(fy0), k = cell(fz0);
    const C fx = qx - fx0, fy = qy - fy0, fz = qz - fz0;

    // Corner (a, b, e)'s hash of seed + (i + a) Px + (j + b) Py + (k + e) Pz, summed as
    // seed + i Px + j Py + k Pz, then a Px + b Py + e Pz: the same word (modulo 2^32).
    constexpr std::uint32_t kPx = 0x8da6b343u, kPy = 0xd8163841u, kPz = 0xcb1ab31fu;
    const Corners<std::uint32_t, G> a = corner_bit<G>(0), b = corner_bit<G>(1),
                                    e = corner_bit<G>(2);
    const Corners<std::uint32_t, G> h =
        mix(spread(seeds + i * kPx + j * kPy + k * kPz) + (a * kPx + b * kPy + e * kPz));
    constexpr T kUnit = T(2) / T(1023);
    const K gx = to_real<T, G>(h & 1023u) * kUnit - T(1);
    const K gy = to_real<T, G>((h >> 10) & 1023u) * kUnit - T(1);
    const K gz = to_real<T, G>((h >> 20) & 1023u) * kUnit - T(1);
    const ByCorner<T, G> n = by_corner<T, G>(gx * (spread(fx) - to_real<T, G>(a)) +
                                             gy * (spread(fy) - to_real<T, G>(b)) +
                                             gz * (spread(fz) - to_real<T, G>(e)));

    const C u = fade(fx), v = fade(fy), w = fade(fz);
    // d/du, d/dv, d/dw of the blend of the corner values, times the fades' slopes.
    const C along_x = lerp(w, lerp(v, n[1] - n[0], n[3] - n[2]), lerp(v, n[5] - n[4], n[7] - n[6]));
    const C along_y = lerp(w, lerp(u, n[2] - n[0], n[3] - n[1]), lerp(u, n[6] - n[4], n[7] - n[5]));
    const C along_z = lerp(v, lerp(u, n[4] - n[0], n[5] - n[1]), lerp(u, n[6] - n[2], n[7] - n[3]));
    return {fade_slope(fx) * along_x + blend(by_corner<T, G>(gx), u, v, w),
            fade_slope(fy) * along_y + blend(by_corner<T, G>(gy), u, v, w),
            fade_slope(fz) * along_z + blend(by_corner<T, G>(gz), u, v, w)};
}

/// The air velocity of a turbulence at x, m/s, G octaves a pass, in the instruction set of its
/// caller. Octave k is the curl of psi at 2^k xi (xi = x / scale, in lattice units), psi_p
/// sliding along axis p by `drift` cells, each component's seed apart from the others' and
/// from the other octaves'; its velocity weighted 2^-k. The octaves add up one by one, in
/// order, the first not added to zero (so that a -0 stays -0). A slot past the last octave
/// repeats the slot before it (same inputs: it raises nothing new) and is not added.
template <typename T, int G>
GUST_NOISE_INLINE Vec3<T> velocity(const Turbulence<T>& t, const Vec3<T>& x) {
    const std::uint32_t octaves = std::max(t.octaves, 1u);  // none is one, as it always was
    Vec3<T> u;
    T zoom = T(1), weight = T(1);
    for (std::uint32_t first = 0; first < octaves; first += G) {
        Components<T, G> qx, qy, qz;
        Components<std::uint32_t, G> octave3;  // 3 k + p + 1, the component's seed's salt
        T weights[G] = {};
        for (int g = 0; g < G; ++g) {
            const std::uint32_t k = std::min(first + std::uint32_t(g), octaves - 1);
            if (k == first + std::uint32_t(g) && k > 0) {
                zoom *= T(2);
                weight *= T(0.5);
            }
            weights[g] = weight;
            const Vec3<T> xi = x * (t.inv_scale * zoom);
            const T slid_x = xi.x + t.drift, slid_y = xi.y + t.drift, slid_z = xi.z + t.drift;
            const T lanes_x[4] = {slid_x, xi.x, xi.x, slid_x},
                    lanes_y[4] = {xi.y, slid_y, xi.y, xi.y},
                    lanes_z[4] = {xi.z, xi.z, slid_z, xi.z};
            constexpr std::uint32_t kComponent[4] = {0u, 1u, 2u, 0u};
            for (int p = 0; p < 4; ++p) {
                qx[4 * g + p] = lanes_x[p];
                qy[4 * g + p] = lanes_y[p];
                qz[4 * g + p] = lanes_z[p];
                octave3[4 * g + p] = k * 3u + kComponent[p] + 1u;
            }
        }
        const Gradients<T, G> d = gradients<T, G>(qx, qy, qz, mix(t.seed ^ mix(octave3)));
        for (int g = 0; g < G && first + std::uint32_t(g) < octaves; ++g) {
            // Lane 4 g + p holds grad psi_p: curl psi = (d_y psi_z - d_z psi_y, ...).
            const int l = 4 * g;
            const Vec3<T> c{d.y[l + 2] - d.z[l + 1], d.z[l] - d.x[l + 2], d.x[l + 1] - d.y[l]};
            if (first + std::uint32_t(g) == 0)
                u = c;
            else
                u += weights[g] * c;
        }
    }
    return t.speed * u;
}

/// The air velocity in an instruction set whose vectors are `bytes` wide: as many octaves a
/// pass as fill the blends' vectors (4 component lanes an octave), but no more than there are
/// octaves to fill them (one octave of float on AVX-512F: 48 ns a call alone in its pass, 68 ns
/// in a pass of four).
template <int bytes, typename T>
GUST_NOISE_INLINE Vec3<T> velocity_in(const Turbulence<T>& t, const Vec3<T>& x) {
    constexpr int kFill = bytes / int(4 * sizeof(T));
    if constexpr (kFill >= 4) {
        if (t.octaves > 2)
            return velocity<T, 4>(t, x);
    }
    if constexpr (kFill >= 2) {
        if (t.octaves > 1)
            return velocity<T, 2>(t, x);
    }
    return velocity<T, 1>(t, x);
}

template <typename T>
Vec3<T> velocity_baseline(const Turbulence<T>& t, const Vec3<T>& x) {
    return velocity_in<16>(t, x);
}
#if GUST_KERNEL_X86
template <typename T>
[[gnu::target("avx2")]] Vec3<T> velocity_avx2(const Turbulence<T>& t, const Vec3<T>& x) {
    return velocity_in<32>(t, x);
}
template <typename T>
[[gnu::target("avx512f")]] Vec3<T> velocity_avx512(const Turbulence<T>& t, const Vec3<T>& x) {
    return velocity_in<64>(t, x);
}
#endif

}  // namespace

std::uint32_t turbulence_seed(std::uint64_t world_seed, std::uint32_t force_id) {
    return mix(std::uint32_t(world_seed) ^ mix(std::uint32_t(world_seed >> 32)) ^
               mix(force_id + 0x9e3779b9u));
}

template <typename T>
Vec3<T> turbulence_velocity(const Turbulence<T>& t, const Vec3<T>& x, Isa isa) {
    switch (isa) {
        case Isa::Sse2:
            break;
#if GUST_KERNEL_X86
        case Isa::Avx2:
            return velocity_avx2(t, x);
        case Isa::Avx512:
            return velocity_avx512(t, x);
#else
        case Isa::Avx2:
        case Isa::Avx512:
            break;
#endif
    }
    return velocity_baseline(t, x);
}

template <typename T>
Vec3<T> turbulence_velocity(const Turbulence<T>& t, const Vec3<T>& x) {
    return turbulence_velocity(t, x, kernel_isa());
}

template Vec3<float> turbulence_velocity(const Turbulence<float>&, const Vec3<float>&);
template Vec3<double> turbulence_velocity(const Turbulence<double>&, const Vec3<double>&);
template Vec3<float> turbulence_velocity(const Turbulence<float>&, const Vec3<float>&, Isa);
template Vec3<double> turbulence_velocity(const Turbulence<double>&, const Vec3<double>&, Isa);

}  // namespace gust::detail
