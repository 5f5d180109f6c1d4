#include "bench/handwritten_kernels.h"

#include <algorithm>
#include <cmath>

namespace gust::bench {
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
    const float w = f.magnitude / std::pow(r2 + f.core2, f.half_tightness);
    // axis x r = (0, 1, 0) x (x, 0, z) = (z, 0, -x)
    const float lift = f.lift / (1.0f + r2 * f.inv_lift_radius2);
    const float in = f.inflow / std::sqrt(std::max(r2, f.core2));
    return {w * z - in * x, lift, -w * x - in * z};
}

}  // namespace

void SoaState::resize(std::size_t n) {
    for (std::vector<float>* a : {&x, &y, &z, &vx, &vy, &vz})
        a->assign(n, 0.0f);
}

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

void tornado_acceleration(const SoaState& s, std::vector<float>& ax, std::vector<float>& ay,
                          std::vector<float>& az, Vec3<float> g, const TornadoField& field) {
    const std::size_t n = s.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3<float> u = air(field, s.x[i], s.y[i], s.z[i]);
        ax[i] = g.x + field.coupling * (u.x - s.vx[i]);
        ay[i] = g.y + field.coupling * (u.y - s.vy[i]);
        az[i] = g.z + field.coupling * (u.z - s.vz[i]);
    }
}

namespace {

void tornado_loop(std::size_t n, float* __restrict x, float* __restrict y, float* __restrict z,
                  float* __restrict vx, float* __restrict vy, float* __restrict vz,
                  float* __restrict ax, float* __restrict ay, float* __restrict az, float h,
                  Vec3<float> g, const TornadoField& field, float restitution, float friction) {
    const float half = 0.5f * h;
    const float c = field.coupling;
    const float damp = 1.0f / (1.0f + half * c);
    for (std::size_t i = 0; i < n; ++i) {
        const float hx = vx[i] + half * ax[i];
        const float hy = vy[i] + half * ay[i];
        const float hz = vz[i] + half * az[i];
        const float px = x[i] + h * hx;
        float py = y[i] + h * hy;
        const float pz = z[i] + h * hz;
        const Vec3<float> u = air(field, px, py, pz);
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

}  // namespace

void tornado_step(SoaState& s, std::vector<float>& ax, std::vector<float>& ay,
                  std::vector<float>& az, float h, Vec3<float> g, const TornadoField& field,
                  float restitution, float friction, ThreadPool* pool) {
    parallel_ranges(pool, s.size(), kAlign, [&](std::size_t b, std::size_t e) {
        tornado_loop(e - b, s.x.data() + b, s.y.data() + b, s.z.data() + b, s.vx.data() + b,
                     s.vy.data() + b, s.vz.data() + b, ax.data() + b, ay.data() + b, az.data() + b,
                     h, g, field, restitution, friction);
    });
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
void pin(SoaState& s, std::vector<float>& ax, std::vector<float>& ay, std::vector<float>& az,
         const ClothGrid& cloth, const float* start_x, const float* start_y, const float* start_z) {
    for (std::size_t i : {std::size_t{0}, cloth.side - 1}) {
        s.x[i] = start_x[i == 0 ? 0 : 1], s.y[i] = start_y[i == 0 ? 0 : 1];
        s.z[i] = start_z[i == 0 ? 0 : 1];
        s.vx[i] = s.vy[i] = s.vz[i] = 0.0f;
        ax[i] = ay[i] = az[i] = 0.0f;
    }
}

}  // namespace

void cloth_acceleration(const SoaState& s, std::vector<float>& ax, std::vector<float>& ay,
                        std::vector<float>& az, ClothGrid& cloth, Vec3<float> g) {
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

void cloth_step(SoaState& s, std::vector<float>& ax, std::vector<float>& ay, std::vector<float>& az,
                ClothGrid& cloth, float h, Vec3<float> g, ThreadPool* pool) {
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

}  // namespace gust::bench
