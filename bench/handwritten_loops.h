// The hand-written references of bench/handwritten_kernels.h, compiled once for each
// instruction set the kernels are (bench/CMakeLists.txt generates a unit per instruction set,
// defining GUST_KERNEL_ISA and GUST_KERNEL_LEVEL as engine/physics/kernel_isa.h says), so that
// each ratio of `gust bench throughput` compares loops of the same instruction set.
#pragma once

#include <algorithm>
#include <cmath>

#include "bench/handwritten_kernels.h"
#include "engine/physics/positive_pow.h"

#include "engine/physics/kernel_isa_begin.h"

namespace gust::bench::GUST_KERNEL_ISA {
namespace {

constexpr std::size_t kAlign = 1024;  // range bounds of the split, in particles

/// The floor y = 0 as a plain reflection, written as arithmetic on 0/1 masks so that the
/// loops vectorise (GCC will not if-convert the selects under -ftrapping-math, the default).
inline void floor_bounce(float& y, float& vx, float& vy, float& vz, float restitution,
                         float friction) {
    const float below = 0.5f - 0.5f * std::copysign(1.0f, y);  // 1 where y < 0 (or -0)
    const float falling = below * (0.5f - 0.5f * std::copysign(1.0f, vy));
    y *= 1.0f - below * (1.0f + restitution);
    vy *= 1.0f - falling * (1.0f + restitution);
    const float keep = 1.0f - below * friction;
    vx *= keep;
    vz *= keep;
}

/// The air velocity of the tornado about the y axis through the origin (force_set.h).
inline Vec3<float> air(const TornadoField& f, float x, float y, float z) {
    (void)y;
    const float r2 = x * x + z * z;
    const float w = f.magnitude / detail::positive_pow(r2 + f.core2, f.half_tightness);
    // axis x r = (0, 1, 0) x (x, 0, z) = (z, 0, -x)
    const float lift = f.lift / (1.0f + r2 * f.inv_lift_radius2);
    const float in = f.inflow / std::sqrt(std::max(r2, f.core2));
    return {w * z - in * x, lift, -w * x - in * z};
}

}  // namespace

namespace {

// The loops take their arrays as restrict-qualified parameters: GCC does not trust restrict on
// local copies of vector data pointers and would not vectorise them.

void probe_loop(std::size_t n, float* __restrict x, float* __restrict y, float* __restrict z,
                float* __restrict vx, float* __restrict vy, float* __restrict vz, float h,
                float s_scale) {
    for (std::size_t i = 0; i < n; ++i) {
        x[i] += h * vx[i];
        y[i] += h * vy[i];
        z[i] += h * vz[i];
        vx[i] *= s_scale;
        vy[i] *= s_scale;
        vz[i] *= s_scale;
    }
}

void gravity_loop(std::size_t n, float* __restrict x, float* __restrict y, float* __restrict z,
                  float* __restrict vx, float* __restrict vy, float* __restrict vz, float h,
                  Vec3<float> dx, Vec3<float> dv) {
    for (std::size_t i = 0; i < n; ++i) {
        x[i] += h * vx[i] + dx.x;
        y[i] += h * vy[i] + dx.y;
        z[i] += h * vz[i] + dx.z;
        vx[i] += dv.x;
        vy[i] += dv.y;
        vz[i] += dv.z;
    }
}

/// fn(n, x, y, z, vx, vy, vz) on each range of the split, the pointers offset to its start.
template <typename Fn>
void split(ThreadPool* pool, SoaState& s, Fn&& fn) {
    parallel_ranges(pool, s.size(), kAlign, [&](std::size_t b, std::size_t e) {
        fn(e - b, s.x.data() + b, s.y.data() + b, s.z.data() + b, s.vx.data() + b, s.vy.data() + b,
           s.vz.data() + b);
    });
}

}  // namespace

void probe_pass(SoaState& s, float h, float s_scale, ThreadPool* pool) {
    split(pool, s,
          [&](std::size_t n, float* x, float* y, float* z, float* vx, float* vy, float* vz) {
              probe_loop(n, x, y, z, vx, vy, vz, h, s_scale);
          });
}

void gravity_step(SoaState& s, float h, Vec3<float> g, ThreadPool* pool) {
    const float hh = 0.5f * h * h;
    split(pool, s,
          [&](std::size_t n, float* x, float* y, float* z, float* vx, float* vy, float* vz) {
              gravity_loop(n, x, y, z, vx, vy, vz, h, hh * g, h * g);
          });
}

namespace {

void fountain_loop(std::size_t n, float* __restrict x, float* __restrict y, float* __restrict z,
                   float* __restrict vx, float* __restrict vy, float* __restrict vz, float h,
                   Vec3<float> g, float c, float restitution, float friction) {
    const float half = 0.5f * h;
    const float damp = 1.0f / (1.0f + half * c);
    for (std::size_t i = 0; i < n; ++i) {
        const float hx = vx[i] + half * (g.x - c * vx[i]);
        const float hy = vy[i] + half * (g.y - c * vy[i]);
        const float hz = vz[i] + half * (g.z - c * vz[i]);
        const float px = x[i] + h * hx;
        float py = y[i] + h * hy;
        const float pz = z[i] + h * hz;
        float ux = (hx + half * g.x) * damp;
        float uy = (hy + half * g.y) * damp;
        float uz = (hz + half * g.z) * damp;
        floor_bounce(py, ux, uy, uz, restitution, friction);
        x[i] = px, y[i] = py, z[i] = pz;
        vx[i] = ux, vy[i] = uy, vz[i] = uz;
    }
}

}  // namespace

void fountain_step(SoaState& s, float h, Vec3<float> g, float c, float restitution, float friction,
                   ThreadPool* pool) {
    split(pool, s,
          [&](std::size_t n, float* x, float* y, float* z, float* vx, float* vy, float* vz) {
              fountain_loop(n, x, y, z, vx, vy, vz, h, g, c, restitution, friction);
          });
}

namespace {

/// a = g + c (u(x) - v) at the state, for a field's first step.
template <typename Air>
void air_acceleration(const SoaState& s, AlignedVector<float>& ax, AlignedVector<float>& ay,
                      AlignedVector<float>& az, Vec3<float> g, float c, const Air& air) {
    const std::size_t n = s.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3<float> u = air(s.x[i], s.y[i], s.z[i]);
        ax[i] = g.x + c * (u.x - s.vx[i]);
        ay[i] = g.y + c * (u.y - s.vy[i]);
        az[i] = g.z + c * (u.z - s.vz[i]);
    }
}

/// Velocity Verlet in the air of `air` (x, y, z -> u), coupling c, with the cached
/// acceleration and the floor: the tornado's and the turbulence's step.
template <typename Air>
void air_loop(std::size_t n, float* __restrict x, float* __restrict y, float* __restrict z,
              float* __restrict vx, float* __restrict vy, float* __restrict vz,
              float* __restrict ax, float* __restrict ay, float* __restrict az, float h,
              Vec3<float> g, float c, const Air& air, float restitution, float friction) {
    const float half = 0.5f * h;
    const float damp = 1.0f / (1.0f + half * c);
    for (std::size_t i = 0; i < n; ++i) {
        const float hx = vx[i] + half * ax[i];
        const float hy = vy[i] + half * ay[i];
        const float hz = vz[i] + half * az[i];
        const float px = x[i] + h * hx;
        float py = y[i] + h * hy;
        const float pz = z[i] + h * hz;
        const Vec3<float> u = air(px, py, pz);
        const float fx = g.x + c * u.x;  // the position-dependent part, per unit mass
        const float fy = g.y + c * u.y;
        const float fz = g.z + c * u.z;
        float ux = (hx + half * fx) * damp;
        float uy = (hy + half * fy) * damp;
        float uz = (hz + half * fz) * damp;
        floor_bounce(py, ux, uy, uz, restitution, friction);
        x[i] = px, y[i] = py, z[i] = pz;
        vx[i] = ux, vy[i] = uy, vz[i] = uz;
        ax[i] = fx - c * ux;
        ay[i] = fy - c * uy;
        az[i] = fz - c * uz;
    }
}

template <typename Air>
void air_step(SoaState& s, AlignedVector<float>& ax, AlignedVector<float>& ay,
              AlignedVector<float>& az, float h, Vec3<float> g, float c, const Air& air,
              float restitution, float friction, ThreadPool* pool) {
    parallel_ranges(pool, s.size(), kAlign, [&](std::size_t b, std::size_t e) {
        air_loop(e - b, s.x.data() + b, s.y.data() + b, s.z.data() + b, s.vx.data() + b,
                 s.vy.data() + b, s.vz.data() + b, ax.data() + b, ay.data() + b, az.data() + b, h,
                 g, c, air, restitution, friction);
    });
}

auto tornado_air(const TornadoField& field) {
    return [&field](float x, float y, float z) { return air(field, x, y, z); };
}

auto turbulence_air(const detail::Turbulence<float>& noise) {
    return [&noise](float x, float y, float z) {
        return detail::turbulence_velocity(noise, Vec3<float>{x, y, z});
    };
}

}  // namespace

void tornado_acceleration(const SoaState& s, AlignedVector<float>& ax, AlignedVector<float>& ay,
                          AlignedVector<float>& az, Vec3<float> g, const TornadoField& field) {
    air_acceleration(s, ax, ay, az, g, field.coupling, tornado_air(field));
}

void tornado_step(SoaState& s, AlignedVector<float>& ax, AlignedVector<float>& ay,
                  AlignedVector<float>& az, float h, Vec3<float> g, const TornadoField& field,
                  float restitution, float friction, ThreadPool* pool) {
    air_step(s, ax, ay, az, h, g, field.coupling, tornado_air(field), restitution, friction, pool);
}

void turbulence_acceleration(const SoaState& s, AlignedVector<float>& ax, AlignedVector<float>& ay,
                             AlignedVector<float>& az, Vec3<float> g,
                             const detail::Turbulence<float>& noise) {
    air_acceleration(s, ax, ay, az, g, noise.coupling, turbulence_air(noise));
}

void turbulence_step(SoaState& s, AlignedVector<float>& ax, AlignedVector<float>& ay,
                     AlignedVector<float>& az, float h, Vec3<float> g,
                     const detail::Turbulence<float>& noise, float restitution, float friction,
                     ThreadPool* pool) {
    air_step(s, ax, ay, az, h, g, noise.coupling, turbulence_air(noise), restitution, friction,
             pool);
}

namespace {

/// Spring forces of the grid at the current positions, into cloth.f.
void cloth_springs(const SoaState& s, ClothGrid& cloth) {
    const std::size_t side = cloth.side;
    float* __restrict fx = cloth.fx.data();
    float* __restrict fy = cloth.fy.data();
    float* __restrict fz = cloth.fz.data();
    const float* __restrict x = s.x.data();
    const float* __restrict y = s.y.data();
    const float* __restrict z = s.z.data();
    std::fill(cloth.fx.begin(), cloth.fx.end(), 0.0f);
    std::fill(cloth.fy.begin(), cloth.fy.end(), 0.0f);
    std::fill(cloth.fz.begin(), cloth.fz.end(), 0.0f);
    const float k = cloth.stiffness, rest = cloth.rest;
    auto spring = [&](std::size_t a, std::size_t b) {
        const float dx = x[a] - x[b], dy = y[a] - y[b], dz = z[a] - z[b];
        const float len = std::sqrt(dx * dx + dy * dy + dz * dz);
        const float m = -k * (len - rest) / len;
        fx[a] += m * dx, fy[a] += m * dy, fz[a] += m * dz;
        fx[b] -= m * dx, fy[b] -= m * dy, fz[b] -= m * dz;
    };
    for (std::size_t j = 0; j < side; ++j) {
        const std::size_t row = j * side;
        for (std::size_t i = 0; i + 1 < side; ++i)
            spring(row + i, row + i + 1);
        if (j + 1 < side) {
            for (std::size_t i = 0; i < side; ++i)
                spring(row + i, row + side + i);
        }
    }
}

/// The two pinned corners keep still.
void pin(SoaState& s, AlignedVector<float>& ax, AlignedVector<float>& ay, AlignedVector<float>& az,
         const ClothGrid& cloth, const float* start_x, const float* start_y, const float* start_z) {
    for (std::size_t i : {std::size_t{0}, cloth.side - 1}) {
        s.x[i] = start_x[i == 0 ? 0 : 1], s.y[i] = start_y[i == 0 ? 0 : 1];
        s.z[i] = start_z[i == 0 ? 0 : 1];
        s.vx[i] = s.vy[i] = s.vz[i] = 0.0f;
        ax[i] = ay[i] = az[i] = 0.0f;
    }
}

}  // namespace

void cloth_acceleration(const SoaState& s, AlignedVector<float>& ax, AlignedVector<float>& ay,
                        AlignedVector<float>& az, ClothGrid& cloth, Vec3<float> g) {
    cloth_springs(s, cloth);
    const float m = cloth.inv_mass, c = cloth.drag_rate;
    for (std::size_t i = 0; i < s.size(); ++i) {
        ax[i] = cloth.fx[i] * m + g.x - c * s.vx[i];
        ay[i] = cloth.fy[i] * m + g.y - c * s.vy[i];
        az[i] = cloth.fz[i] * m + g.z - c * s.vz[i];
    }
    ax[0] = ay[0] = az[0] = 0.0f;
    ax[cloth.side - 1] = ay[cloth.side - 1] = az[cloth.side - 1] = 0.0f;
}

namespace {

void cloth_kick_drift(std::size_t n, float* __restrict x, float* __restrict y, float* __restrict z,
                      float* __restrict vx, float* __restrict vy, float* __restrict vz,
                      const float* __restrict ax, const float* __restrict ay,
                      const float* __restrict az, float h) {
    const float half = 0.5f * h;
    for (std::size_t i = 0; i < n; ++i) {
        vx[i] += half * ax[i], vy[i] += half * ay[i], vz[i] += half * az[i];
        x[i] += h * vx[i], y[i] += h * vy[i], z[i] += h * vz[i];
    }
}

void cloth_second_kick(std::size_t n, float* __restrict vx, float* __restrict vy,
                       float* __restrict vz, float* __restrict ax, float* __restrict ay,
                       float* __restrict az, const float* __restrict fx, const float* __restrict fy,
                       const float* __restrict fz, float h, Vec3<float> g, float inv_mass,
                       float c) {
    const float half = 0.5f * h;
    const float damp = 1.0f / (1.0f + half * c);
    for (std::size_t i = 0; i < n; ++i) {
        const float px = fx[i] * inv_mass + g.x;
        const float py = fy[i] * inv_mass + g.y;
        const float pz = fz[i] * inv_mass + g.z;
        const float ux = (vx[i] + half * px) * damp;
        const float uy = (vy[i] + half * py) * damp;
        const float uz = (vz[i] + half * pz) * damp;
        vx[i] = ux, vy[i] = uy, vz[i] = uz;
        ax[i] = px - c * ux, ay[i] = py - c * uy, az[i] = pz - c * uz;
    }
}

}  // namespace

void cloth_step(SoaState& s, AlignedVector<float>& ax, AlignedVector<float>& ay,
                AlignedVector<float>& az, ClothGrid& cloth, float h, Vec3<float> g,
                ThreadPool* pool) {
    const float corner_x[2] = {s.x[0], s.x[cloth.side - 1]};
    const float corner_y[2] = {s.y[0], s.y[cloth.side - 1]};
    const float corner_z[2] = {s.z[0], s.z[cloth.side - 1]};
    parallel_ranges(pool, s.size(), kAlign, [&](std::size_t b, std::size_t e) {
        cloth_kick_drift(e - b, s.x.data() + b, s.y.data() + b, s.z.data() + b, s.vx.data() + b,
                         s.vy.data() + b, s.vz.data() + b, ax.data() + b, ay.data() + b,
                         az.data() + b, h);
    });
    cloth_springs(s, cloth);
    parallel_ranges(pool, s.size(), kAlign, [&](std::size_t b, std::size_t e) {
        cloth_second_kick(e - b, s.vx.data() + b, s.vy.data() + b, s.vz.data() + b, ax.data() + b,
                          ay.data() + b, az.data() + b, cloth.fx.data() + b, cloth.fy.data() + b,
                          cloth.fz.data() + b, h, g, cloth.inv_mass, cloth.drag_rate);
    });
    pin(s, ax, ay, az, cloth, corner_x, corner_y, corner_z);
}

namespace {

/// One axis of the box's walls: a ball beyond [low, high] is put back on it, and its velocity
/// across the wall reflected with the restitution (only if it still moves outwards).
inline void clamp_axis(float& x, float& v, float low, float high, float restitution) {
    if (x < low) {
        x = low;
        v = v < 0.0f ? -restitution * v : v;
    } else if (x > high) {
        x = high;
        v = v > 0.0f ? -restitution * v : v;
    }
}

/// The grid cell of a position, clamped into the grid.
inline std::uint32_t cell_index(const BallBox& b, float x, float y, float z) {
    const auto axis = [&](float c, float low, std::size_t cells) {
        const float q = (c - low) * b.inv_cell;
        return std::size_t(std::clamp(q, 0.0f, float(cells - 1)));
    };
    const std::size_t ix = axis(x, b.low.x, b.cells_x), iy = axis(y, b.low.y, b.cells_y);
    const std::size_t iz = axis(z, b.low.z, b.cells_z);
    return std::uint32_t((ix * b.cells_y + iy) * b.cells_z + iz);
}

constexpr float kBallMargin = 0.05f;  // gust's speculative margin, of the contact distance
constexpr float kBallMaxPush = 3.0f;  // m/s, gust's cap on the position sweeps

/// fn(pair) for every pair of the slabs of one parity, the slabs on the pool.
template <typename Fn>
void sweep(BallBox& b, ThreadPool* pool, Fn&& fn) {
    const unsigned slabs = unsigned(b.slabs.size());
    for (unsigned parity = 0; parity < 2; ++parity) {
        const unsigned count = (slabs + 1 - parity) / 2;
        const auto slab = [&](unsigned k) {
            for (BallBox::Pair& c : b.slabs[2 * k + parity])
                fn(c);
        };
        if (pool != nullptr && count > 1)
            pool->run(count, slab);
        else
            for (unsigned k = 0; k < count; ++k)
                slab(k);
    }
}

}  // namespace

void collisions_step(SoaState& s, BallBox& b, float h, Vec3<float> g, ThreadPool* pool) {
    const std::size_t n = s.size();
    const float r = b.radius;
    const float reach = 2.0f * r * (1.0f + kBallMargin);
    if (b.inv_cell == 0.0f) {
        b.inv_cell = 1.0f / reach;
        const auto cells = [&](float span) { return std::size_t(std::ceil(span / reach)) + 1; };
        b.cells_x = cells(b.high.x - b.low.x);
        b.cells_y = cells(b.high.y - b.low.y);
        b.cells_z = cells(b.high.z - b.low.z);
        b.cell.resize(n), b.order.resize(n);
        b.start.resize(b.cells_x * b.cells_y * b.cells_z + 1);
        const unsigned threads = pool != nullptr ? pool->size() : 1;
        b.slabs.resize(std::min<std::size_t>(8 * threads, b.cells_x));
    }

    // The open-topped box's walls, at the radius.
    const auto walls = [&](std::size_t i) {
        clamp_axis(s.x[i], s.vx[i], b.low.x + r, b.high.x - r, b.restitution);
        clamp_axis(s.y[i], s.vy[i], b.low.y + r, INFINITY, b.restitution);
        clamp_axis(s.z[i], s.vz[i], b.low.z + r, b.high.z - r, b.restitution);
    };

    // Gravity, the walls, the cell.
    const float hh = 0.5f * h * h;
    parallel_ranges(pool, n, kAlign, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            s.x[i] += h * s.vx[i] + hh * g.x, s.vx[i] += h * g.x;
            s.y[i] += h * s.vy[i] + hh * g.y, s.vy[i] += h * g.y;
            s.z[i] += h * s.vz[i] + hh * g.z, s.vz[i] += h * g.z;
            walls(i);
            b.cell[i] = cell_index(b, s.x[i], s.y[i], s.z[i]);
        }
    });

    // Counting sort by cell.
    std::fill(b.start.begin(), b.start.end(), 0u);
    for (std::size_t i = 0; i < n; ++i)
        ++b.start[b.cell[i] + 1];
    for (std::size_t c = 1; c < b.start.size(); ++c)
        b.start[c] += b.start[c - 1];
    b.offset.assign(b.start.begin(), b.start.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
        b.order[b.offset[b.cell[i]]++] = std::uint32_t(i);
    // The particles themselves move into cell order (the box's particles have no identity to
    // keep): a slab's balls are together in memory.
    b.sorted.resize(n);
    parallel_ranges(pool, n, kAlign, [&](std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k) {
            const std::uint32_t i = b.order[k];
            b.sorted.x[k] = s.x[i], b.sorted.y[k] = s.y[i], b.sorted.z[k] = s.z[i];
            b.sorted.vx[k] = s.vx[i], b.sorted.vy[k] = s.vy[i], b.sorted.vz[k] = s.vz[i];
        }
    });
    std::swap(s, b.sorted);

    // Pairs: each cell with itself and its 13 forward neighbours, slab by slab.
    const std::size_t cy = b.cells_y, cz = b.cells_z, column = cy * cz;
    const unsigned slabs = unsigned(b.slabs.size());
    const float reach2 = reach * reach;
    const auto find = [&](unsigned k) {
        std::vector<BallBox::Pair>& out = b.slabs[k];
        out.clear();
        const std::size_t first = b.cells_x * k / slabs, last = b.cells_x * (k + 1) / slabs;
        for (std::size_t ix = first; ix < last; ++ix) {
            for (std::size_t iy = 0; iy < cy; ++iy) {
                for (std::size_t iz = 0; iz < cz; ++iz) {
                    const std::size_t c = ix * column + iy * cz + iz;
                    for (std::uint32_t i = b.start[c]; i < b.start[c + 1]; ++i) {
                        const auto test = [&](std::uint32_t j) {
                            const float dx = s.x[j] - s.x[i], dy = s.y[j] - s.y[i];
                            const float dz = s.z[j] - s.z[i];
                            const float d2 = dx * dx + dy * dy + dz * dz;
                            if (!(d2 < reach2))
                                return;
                            const float d = std::sqrt(d2);
                            const float inv = d > 0.0f ? 1.0f / d : 0.0f;
                            out.push_back({i, j, dx * inv, d > 0.0f ? dy * inv : 1.0f, dz * inv,
                                           d - 2.0f * r, 0.0f, 0.0f, 0.0f, 0.0f});
                        };
                        for (std::uint32_t j = i + 1; j < b.start[c + 1]; ++j)
                            test(j);
                        // The forward neighbours: (dx, dy, dz) after (0, 0, 0) in x-major order.
                        for (int dx = 0; dx <= 1; ++dx) {
                            for (int dy = -1; dy <= 1; ++dy) {
                                for (int dz = -1; dz <= 1; ++dz) {
                                    if (dx == 0 && (dy < 0 || (dy == 0 && dz <= 0)))
                                        continue;
                                    const std::ptrdiff_t jx = std::ptrdiff_t(ix) + dx;
                                    const std::ptrdiff_t jy = std::ptrdiff_t(iy) + dy;
                                    const std::ptrdiff_t jz = std::ptrdiff_t(iz) + dz;
                                    if (jx >= std::ptrdiff_t(b.cells_x) || jy < 0 ||
                                        jy >= std::ptrdiff_t(cy) || jz < 0 ||
                                        jz >= std::ptrdiff_t(cz))
                                        continue;
                                    const std::size_t e = std::size_t(jx) * column +
                                                          std::size_t(jy) * cz + std::size_t(jz);
                                    for (std::uint32_t j = b.start[e]; j < b.start[e + 1]; ++j)
                                        test(j);
                                }
                            }
                        }
                    }
                }
            }
        }
    };
    if (pool != nullptr)
        pool->run(slabs, find);
    else
        for (unsigned k = 0; k < slabs; ++k)
            find(k);

    // Velocity sweeps: equal masses share every impulse half and half.
    const float inv_h = 1.0f / h;
    const float margin = kBallMargin * 2.0f * r;
    for (int it = 0; it < b.iterations; ++it) {
        sweep(b, pool, [&](BallBox::Pair& c) {
            if (!(c.gap < margin))
                return;
            const float rx = s.vx[c.j] - s.vx[c.i], ry = s.vy[c.j] - s.vy[c.i];
            const float rz = s.vz[c.j] - s.vz[c.i];
            const float normal = rx * c.nx + ry * c.ny + rz * c.nz;
            const float lambda =
                std::max(c.lambda - (normal + std::max(c.gap, 0.0f) * inv_h), 0.0f);
            float cx = (lambda - c.lambda) * c.nx, cy2 = (lambda - c.lambda) * c.ny;
            float cz2 = (lambda - c.lambda) * c.nz;
            c.lambda = lambda;
            float fx = c.fx - (rx - normal * c.nx), fy = c.fy - (ry - normal * c.ny);
            float fz = c.fz - (rz - normal * c.nz);
            const float bound = b.friction * lambda;
            const float size = std::sqrt(fx * fx + fy * fy + fz * fz);
            if (size > bound) {
                const float scale = bound / size;
                fx *= scale, fy *= scale, fz *= scale;
            }
            cx += fx - c.fx, cy2 += fy - c.fy, cz2 += fz - c.fz;
            c.fx = fx, c.fy = fy, c.fz = fz;
            s.vx[c.i] -= 0.5f * cx, s.vy[c.i] -= 0.5f * cy2, s.vz[c.i] -= 0.5f * cz2;
            s.vx[c.j] += 0.5f * cx, s.vy[c.j] += 0.5f * cy2, s.vz[c.j] += 0.5f * cz2;
        });
    }

    // Position sweeps, then the walls once more.
    const float contact2 = 4.0f * r * r;
    const float most = b.iterations > 0 ? kBallMaxPush * h / float(b.iterations) : 0.0f;
    for (int it = 0; it < b.iterations; ++it) {
        sweep(b, pool, [&](BallBox::Pair& c) {
            const float dx = s.x[c.j] - s.x[c.i], dy = s.y[c.j] - s.y[c.i];
            const float dz = s.z[c.j] - s.z[c.i];
            const float d2 = dx * dx + dy * dy + dz * dz;
            if (!(d2 < contact2) || !(d2 > 0.0f))
                return;
            const float d = std::sqrt(d2);
            const float push = 0.5f * std::min(2.0f * r - d, most) / d;
            s.x[c.i] -= push * dx, s.y[c.i] -= push * dy, s.z[c.i] -= push * dz;
            s.x[c.j] += push * dx, s.y[c.j] += push * dy, s.z[c.j] += push * dz;
        });
    }
    parallel_ranges(pool, n, kAlign, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            walls(i);
        }
    });
}

/// This instruction set's references, as handwritten() hands them out.
extern const Handwritten kHandwritten;
const Handwritten kHandwritten = {
    probe_pass,           gravity_step,    fountain_step,           tornado_step,
    tornado_acceleration, turbulence_step, turbulence_acceleration, cloth_step,
    cloth_acceleration,   collisions_step,
};

}  // namespace gust::bench::GUST_KERNEL_ISA

#include "engine/physics/kernel_isa_end.h"
