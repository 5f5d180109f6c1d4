// The scalar curl noise as it was before it was vectorised (engine/physics/curl_noise.cpp at
// 02d7f15), kept as the reference the vectorised noise must equal bit for bit. Do not edit: it
// is the definition of the bits, not an implementation to improve.
#pragma once

#include <cmath>
#include <cstdint>

#include "engine/physics/curl_noise.h"

namespace gust::test::reference {

inline std::uint32_t mix(std::uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

template <typename T>
std::uint32_t cell(T floored) {
    constexpr T kBound = T(1 << 30);
    floored = floored > -kBound ? floored : -kBound;
    floored = floored < kBound ? floored : kBound;
    return std::uint32_t(std::int32_t(floored));
}

template <typename T>
T fade(T t) {
    return t * t * t * (t * (t * T(6) - T(15)) + T(10));
}
template <typename T>
T fade_slope(T t) {
    const T s = t * (t - T(1));
    return T(30) * s * s;
}

template <typename T>
T lerp(T t, T a, T b) {
    return a + t * (b - a);
}

template <typename T>
Vec3<T> gradient(const Vec3<T>& q, std::uint32_t seed) {
    const T fx0 = std::floor(q.x), fy0 = std::floor(q.y), fz0 = std::floor(q.z);
    const std::uint32_t i = cell(fx0), j = cell(fy0), k = cell(fz0);
    const T fx = q.x - fx0, fy = q.y - fy0, fz = q.z - fz0;
    T n[8], gx[8], gy[8], gz[8];
    for (int c = 0; c < 8; ++c) {
        const std::uint32_t a = std::uint32_t(c & 1), b = std::uint32_t((c >> 1) & 1),
                            e = std::uint32_t(c >> 2);
        const std::uint32_t h =
            mix(seed + (i + a) * 0x8da6b343u + (j + b) * 0xd8163841u + (k + e) * 0xcb1ab31fu);
        constexpr T kUnit = T(2) / T(1023);
        gx[c] = T(std::int32_t(h & 1023u)) * kUnit - T(1);
        gy[c] = T(std::int32_t((h >> 10) & 1023u)) * kUnit - T(1);
        gz[c] = T(std::int32_t((h >> 20) & 1023u)) * kUnit - T(1);
        n[c] = gx[c] * (fx - T(a)) + gy[c] * (fy - T(b)) + gz[c] * (fz - T(e));
    }
    const T u = fade(fx), v = fade(fy), w = fade(fz);
    const auto blend = [&](const T* s) {
        return lerp(w, lerp(v, lerp(u, s[0], s[1]), lerp(u, s[2], s[3])),
                    lerp(v, lerp(u, s[4], s[5]), lerp(u, s[6], s[7])));
    };
    const T along_x = lerp(w, lerp(v, n[1] - n[0], n[3] - n[2]), lerp(v, n[5] - n[4], n[7] - n[6]));
    const T along_y = lerp(w, lerp(u, n[2] - n[0], n[3] - n[1]), lerp(u, n[6] - n[4], n[7] - n[5]));
    const T along_z = lerp(v, lerp(u, n[4] - n[0], n[5] - n[1]), lerp(u, n[6] - n[2], n[7] - n[3]));
    return {fade_slope(fx) * along_x + blend(gx), fade_slope(fy) * along_y + blend(gy),
            fade_slope(fz) * along_z + blend(gz)};
}

inline std::uint32_t component_seed(std::uint32_t seed, std::uint32_t octave, std::uint32_t c) {
    return mix(seed ^ mix(octave * 3u + c + 1u));
}

template <typename T>
Vec3<T> curl(const Vec3<T>& xi, T drift, std::uint32_t seed, std::uint32_t octave) {
    const Vec3<T> px = gradient(Vec3<T>{xi.x + drift, xi.y, xi.z}, component_seed(seed, octave, 0));
    const Vec3<T> py = gradient(Vec3<T>{xi.x, xi.y + drift, xi.z}, component_seed(seed, octave, 1));
    const Vec3<T> pz = gradient(Vec3<T>{xi.x, xi.y, xi.z + drift}, component_seed(seed, octave, 2));
    return {pz.y - py.z, px.z - pz.x, py.x - px.y};
}

template <typename T>
Vec3<T> turbulence_velocity(const detail::Turbulence<T>& t, const Vec3<T>& x) {
    Vec3<T> u = curl(x * t.inv_scale, t.drift, t.seed, 0u);
    T zoom = T(1), weight = T(1);
    for (std::uint32_t k = 1; k < t.octaves; ++k) {
        zoom *= T(2);
        weight *= T(0.5);
        u += weight * curl(x * (t.inv_scale * zoom), t.drift, t.seed, k);
    }
    return t.speed * u;
}

}  // namespace gust::test::reference
