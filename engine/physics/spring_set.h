// Damped springs in structure-of-arrays form. Internal to gust::physics.
//
// Force law (Witkin and Baraff, "Physically Based Modeling", course notes, Particle System
// Dynamics, section 4.2 "Damped springs"), with dx = x_a - x_b, dv = v_a - v_b, L = |dx|:
//   f_a = -[k_s (L - r) + k_d (dv . dx) / L] dx / L,   f_b = -f_a.
// A spring of zero length has no direction and exerts no force.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "gust/vec3.h"

namespace gust::detail {

template <typename T>
struct SpringSet {
    std::vector<std::uint32_t> a, b;  // storage slots (explicit particles never move slot)
    std::vector<T> stiffness;         // N/m
    std::vector<T> damping;           // N s/m
    std::vector<T> rest;              // m
    bool damped = false;              // some k_d != 0

    std::size_t size() const { return a.size(); }

    /// Adds every spring's force into f, evaluated at positions p and velocities v
    /// (arrays of the store, indexed by slot).
    /// No array may alias another (restrict: the loads need not be repeated after each store).
    void accumulate(const T* __restrict px, const T* __restrict py, const T* __restrict pz,
                    const T* __restrict vx, const T* __restrict vy, const T* __restrict vz,
                    T* __restrict fx, T* __restrict fy, T* __restrict fz) const {
        for (std::size_t s = 0; s < a.size(); ++s) {
            const std::uint32_t i = a[s];
            const std::uint32_t j = b[s];
            const Vec3<T> dx{px[i] - px[j], py[i] - py[j], pz[i] - pz[j]};
            const T len = length(dx);
            if (len == T(0))
                continue;
            const Vec3<T> dv{vx[i] - vx[j], vy[i] - vy[j], vz[i] - vz[j]};
            const T inv_len = T(1) / len;
            const T magnitude = stiffness[s] * (len - rest[s]) + damping[s] * dot(dv, dx) * inv_len;
            const Vec3<T> f = (-magnitude * inv_len) * dx;
            fx[i] += f.x;
            fy[i] += f.y;
            fz[i] += f.z;
            fx[j] -= f.x;
            fy[j] -= f.y;
            fz[j] -= f.z;
        }
    }

    /// Spring potential energy sum k_s (L - r)^2 / 2, J.
    double potential(const T* px, const T* py, const T* pz) const {
        double e = 0.0;
        for (std::size_t s = 0; s < a.size(); ++s) {
            const std::uint32_t i = a[s];
            const std::uint32_t j = b[s];
            const Vec3<double> dx{double(px[i]) - px[j], double(py[i]) - py[j],
                                  double(pz[i]) - pz[j]};
            const double stretch = length(dx) - double(rest[s]);
            e += 0.5 * double(stiffness[s]) * stretch * stretch;
        }
        return e;
    }
};

/// One spring's Jacobian data at the step-start state, for implicit Euler.
template <typename T>
struct SpringJacobian {
    Vec3<T> d;    // unit direction dx / L
    T alpha = 0;  // k_s max(0, 1 - r/L), N/m
};

}  // namespace gust::detail
