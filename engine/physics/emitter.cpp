#include "engine/physics/emitter.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/core/hash.h"

namespace gust {
namespace {

// The draws of one particle, by index into its counter stream.
enum Draw : std::uint64_t {
    kDirCos,
    kDirPhi,
    kPos0,
    kPos1,
    kPos2,
    kSpeed,
    kLifetime,
    kMass,
    kCharge,
};

struct Basis {
    Vec3d u, v, w;  // w is the axis
};

/// An orthonormal basis around a unit axis (Duff et al., "Building an Orthonormal Basis,
/// Revisited", JCGT 2017): continuous and branch-light.
Basis basis_around(const Vec3d& w) {
    const double sign = std::copysign(1.0, w.z);
    const double a = -1.0 / (sign + w.z);
    const double b = w.x * w.y * a;
    return {
        {1.0 + sign * w.x * w.x * a, sign * b, -sign * w.x}, {b, sign + w.y * w.y * a, -w.y}, w};
}

/// min + (max - min) u for u in [0, 1). A range that ends at infinity (an endless lifetime) is
/// infinite: evaluating the formula would compute inf - inf, an invalid operation.
double lerp(const Range& r, double u) {
    if (r.min == r.max || std::isinf(r.max))
        return r.max;
    return r.min + (r.max - r.min) * u;
}

}  // namespace

Emission sample_emission(const EmitterDesc& desc, std::uint64_t seed, std::uint64_t emitter,
                         std::uint64_t spawn_index) {
    return sample_emission(desc, desc.position, desc.direction, seed, emitter, spawn_index);
}

Emission sample_emission(const EmitterDesc& desc, const Vec3d& position, const Vec3d& direction,
                         std::uint64_t seed, std::uint64_t emitter, std::uint64_t spawn_index) {
    auto draw = [&](Draw k) { return unit_double(counter_hash(seed, emitter, spawn_index, k)); };
    constexpr double kTwoPi = 2.0 * std::numbers::pi;
    const Basis basis = basis_around(direction);

    // Direction: uniform over the spherical cap of half-angle `spread` about the axis.
    const double cos_theta = 1.0 - draw(kDirCos) * (1.0 - std::cos(desc.spread));
    const double sin_theta = std::sqrt(std::max(0.0, 1.0 - cos_theta * cos_theta));
    const double phi = kTwoPi * draw(kDirPhi);
    const Vec3d dir = (sin_theta * std::cos(phi)) * basis.u +
                      (sin_theta * std::sin(phi)) * basis.v + cos_theta * basis.w;

    Vec3d offset;
    switch (desc.shape) {
        case EmitterShape::Point:
        case EmitterShape::Cone:
            break;
        case EmitterShape::Sphere:
        case EmitterShape::SphereSurface: {
            const double z = 2.0 * draw(kPos0) - 1.0;
            const double ring = std::sqrt(std::max(0.0, 1.0 - z * z));
            const double angle = kTwoPi * draw(kPos1);
            const double r = desc.shape == EmitterShape::Sphere
                                 ? desc.radius * std::cbrt(draw(kPos2))
                                 : desc.radius;
            offset = Vec3d{r * ring * std::cos(angle), r * ring * std::sin(angle), r * z};
            break;
        }
        case EmitterShape::Disc: {
            const double r = desc.radius * std::sqrt(draw(kPos0));
            const double angle = kTwoPi * draw(kPos1);
            offset = (r * std::cos(angle)) * basis.u + (r * std::sin(angle)) * basis.v;
            break;
        }
        case EmitterShape::Box: {
            const Vec3d& e = desc.half_extents;
            offset = Vec3d{e.x * (2.0 * draw(kPos0) - 1.0), e.y * (2.0 * draw(kPos1) - 1.0),
                           e.z * (2.0 * draw(kPos2) - 1.0)};
            break;
        }
    }

    Emission out;
    out.position = position + offset;
    out.velocity = lerp(desc.speed, draw(kSpeed)) * dir;
    out.lifetime = lerp(desc.lifetime, draw(kLifetime));
    out.mass = lerp(desc.mass, draw(kMass));
    out.charge = lerp(desc.charge, draw(kCharge));
    return out;
}

// The relative 1e-12 absorbs the rounding of k * dt, so that e.g. 240 steps of 1/240 s at 100
// per second give exactly 100.
constexpr double kRateSlack = 1.0 + 1e-12;

std::uint64_t rate_emitted(const EmitterDesc& desc, double clock) {
    if (!(desc.rate > 0.0) || !(clock > 0.0))
        return 0;
    // Clamped below 2^63 (a conversion beyond 2^64 is undefined): a world drops what it cannot
    // hold at once, so such counts only ever meet a subtraction.
    return std::uint64_t(std::min(std::floor(desc.rate * clock * kRateSlack), 0x1p63));
}

double rate_release_clock(const EmitterDesc& desc, std::uint64_t j) {
    return double(j + 1) / (desc.rate * kRateSlack);
}

Vec3d path_position(std::span<const PathKey> path, double t) {
    if (t <= path.front().time)
        return path.front().position;
    if (t >= path.back().time)
        return path.back().position;
    const auto hi = std::upper_bound(path.begin(), path.end(), t,
                                     [](double v, const PathKey& k) { return v < k.time; });
    const PathKey& a = *(hi - 1);
    const PathKey& b = *hi;
    const double w = (t - a.time) / (b.time - a.time);
    return a.position + w * (b.position - a.position);
}

std::uint64_t emitted_by(const EmitterDesc& desc, double t) {
    const double window = std::max(0.0, desc.stop - desc.start);
    std::uint64_t n = rate_emitted(desc, std::clamp(t - desc.start, 0.0, window));
    for (const Burst& b : desc.bursts) {
        if (b.time < t)
            n += b.count;
    }
    return n;
}

}  // namespace gust
