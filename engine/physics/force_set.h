// The forces of a world after the step plan merged them, in the world's scalar type, and the
// per-particle force law they make together. Internal to gust::physics.
//
// Every per-particle force is split into a part that depends on the position (and time) and a
// part linear in the velocity:
//   f(x, v) = f_pos(x) + f_lin(v),
//   f_pos(x) = m g + sum_fields m c u(x) + sum_turbulence m c u(x, t_mid)
//              + sum_attractors m s (c - x) / (|c - x|^2 + e^2)^(3/2)
//   f_lin(v) = -(k + m sum_fields c) v + q v x B.
// The split lets Verlet and Boris solve their second half-kick implicitly in the linear part
// (docs/physics.md, "Velocity-dependent forces"), which keeps them second order with drag.
#pragma once

#include <cmath>
#include <span>
#include <vector>

#include "engine/physics/curl_noise.h"
#include "engine/physics/positive_pow.h"
#include "gust/vec3.h"
#include "gust/world_desc.h"

namespace gust::detail {

template <typename T>
struct Field {
    Vec3<T> center;
    Vec3<T> axis;     // unit
    T magnitude = 0;  // rad/s * m^tightness
    T half_tightness = 0;
    T core2 = 0;     // core_radius^2, m^2
    T core = 0;      // m
    T coupling = 0;  // 1/s
    T lift = 0;      // m/s
    T inv_lift_radius2 = 0;
    T inflow = 0;  // m/s
    T spread = 0;  // m/m: how much the core widens a metre up the axis (0: a straight column)
};

template <typename T>
struct Attractor {
    Vec3<T> center;
    T strength = 0;
    T softening2 = 0;
};

/// The forces by value, with the fields and attractors by span: what a kernel captures, so that
/// the constants live in registers (a reference would let the compiler assume that every
/// store to a particle array may change them, and reload them for each particle).
template <typename T>
struct ForceView {
    Vec3<T> gravity;
    T drag = 0;
    Vec3<T> magnetic;
    T coupling_sum = 0;
    std::span<const Field<T>> fields;
    std::span<const Turbulence<T>> turbulence;
    std::span<const Attractor<T>> attractors;
};

/// What a force kind's compile() may need besides its description: the world's seed and the
/// force's id (a turbulence's noise is keyed on both).
struct ForceKey {
    std::uint64_t seed = 0;
    std::uint32_t id = 0;
};

template <typename T>
struct ForceSet {
    Vec3<T> gravity;     // m/s^2
    T drag = 0;          // kg/s
    Vec3<T> magnetic;    // T
    T coupling_sum = 0;  // 1/s, sum of the fields' and turbulences' couplings
    std::vector<Field<T>> fields;
    std::vector<Turbulence<T>> turbulence;
    std::vector<Attractor<T>> attractors;

    ForceView<T> view() const {
        return {gravity, drag, magnetic, coupling_sum, fields, turbulence, attractors};
    }
    /// The turbulences' air at time t: sampled once a step (the kernels see no time), at the
    /// time force_sample_time gives (docs/physics.md, "Turbulence").
    void set_time(double t) {
        for (Turbulence<T>& tb : turbulence)
            tb.drift = T(double(tb.frequency) * t);
    }
};

/// When in a step of h seconds from t a scheme's kernel evaluates the position forces: the time
/// at which a force that changes in time is sampled for the whole step. Verlet evaluates them
/// at the step's end only (and caches them for the next step's first half-kick), Boris at its
/// middle, symplectic and explicit Euler and implicit Euler at its start; midpoint and RK4
/// have stages at several times and get the middle one. Each scheme keeps its order but RK4,
/// which is second order in air that changes in time.
inline double force_sample_time(Integrator scheme, double t, double h) {
    switch (scheme) {
        case Integrator::Verlet:
            return t + h;
        case Integrator::Boris:
        case Integrator::Midpoint:
        case Integrator::Rk4:
            return t + 0.5 * h;
        case Integrator::Auto:
        case Integrator::Euler:
        case Integrator::SymplecticEuler:
        case Integrator::ImplicitEuler:
            break;
    }
    return t;
}

/// Which terms a kernel evaluates: template flags, so an absent force costs nothing.
struct Terms {
    bool gravity = false;
    bool drag = false;
    bool magnetic = false;
    bool fields = false;  // fields, turbulences or attractors
};

/// A field's frame at a point: the height h above the centre along the axis, the offset r from
/// the axis, and r2 = |r|^2. About any axis, or (Upright) about +y, where the axis's zero
/// components drop out of the products: the same values, but for the signs of zeros.
template <typename T>
struct AxisFrame {
    T h;
    Vec3<T> r;
    T r2;
};

template <bool Upright, typename T>
[[gnu::always_inline]] inline AxisFrame<T> axis_frame(const Field<T>& f, const Vec3<T>& x) {
    const Vec3<T> d = x - f.center;
    if constexpr (Upright) {
        return {d.y, {d.x, T(0), d.z}, d.x * d.x + d.z * d.z};
    } else {
        const T h = dot(d, f.axis);
        const Vec3<T> r = d - h * f.axis;
        return {h, r, dot(r, r)};
    }
}

/// Whether a field's axis is +y, exactly: its loops take the upright frame.
template <typename T>
bool is_upright(const Field<T>& f) {
    return f.axis.x == T(0) && f.axis.y == T(1) && f.axis.z == T(0);
}

/// The air of a field at a point, by its speeds in the field's frame:
///   u = swirl (axis x r) + up axis + out r - in r
/// (out, the funnel's outflow, only with Funnel).
template <typename T>
struct AirSpeeds {
    T swirl, up, out, in;
};

/// The speeds of a field of spread 0 (Funnel false), a straight column: the swirl
/// magnitude / (r^2 + core^2)^(tightness/2), the updraft lift / (1 + r^2 / lift_radius^2), the
/// inflow inflow / max(r, core).
///
/// A funnel (a tornado with spread) is that field with its core widened to core + spread h at
/// the height h above the centre (none below it), the updraft as wide in proportion, the inflow
/// weakened in proportion (it is the ground's), and an outflow that carries the air out with
/// the updraft along the funnel's wall: u_r = u_up R spread / core(h), so that a tracer keeps its
/// R / core(h) as it rises and the column opens upwards.
///
/// Every term is evaluated whatever the field's parameters (a lift or inflow of 0 gives a zero,
/// a tightness of 0 raises to the power 0, exactly 1), so that a loop over particles for one
/// field has no branch on them, and vectorises (FieldPass, world_fused.h).
template <bool Funnel, typename T>
[[gnu::always_inline]] inline AirSpeeds<T> air_speeds(const Field<T>& f, T h, T r2) {
    if constexpr (Funnel) {
        const T core = f.core + f.spread * std::max(h, T(0));
        const T core2 = core * core;
        const T widen = core / f.core;
        const T up = f.lift / (T(1) + r2 * f.inv_lift_radius2 / (widen * widen));
        return {f.magnitude / positive_pow(r2 + core2, f.half_tightness), up, up * f.spread / core,
                f.inflow / (widen * std::sqrt(std::max(r2, core2)))};
    } else {
        return {f.magnitude / positive_pow(r2 + f.core2, f.half_tightness),
                f.lift / (T(1) + r2 * f.inv_lift_radius2), T(0),
                f.inflow / std::sqrt(std::max(r2, f.core2))};
    }
}

/// Air velocity at x of a field of one shape: a funnel or a column (Funnel), upright or not.
/// Always inlined: only with its body in the loop does a loop over particles vectorise.
template <bool Funnel, bool Upright, typename T>
[[gnu::always_inline]] inline Vec3<T> field_velocity_as(const Field<T>& f, const Vec3<T>& x) {
    const AxisFrame<T> at = axis_frame<Upright>(f, x);
    const AirSpeeds<T> s = air_speeds<Funnel>(f, at.h, at.r2);
    const Vec3<T>& r = at.r;
    if constexpr (Upright) {
        // axis x r = (r.z, 0, -r.x)
        T ux = s.swirl * r.z, uz = -(s.swirl * r.x);
        if constexpr (Funnel)
            ux += s.out * r.x, uz += s.out * r.z;
        return {ux - s.in * r.x, s.up, uz - s.in * r.z};
    } else {
        Vec3<T> u = s.swirl * cross(f.axis, r);
        u += s.up * f.axis;
        if constexpr (Funnel)
            u += s.out * r;
        u -= s.in * r;
        return u;
    }
}

/// fn.template operator()<Funnel, Upright>(): a field's shape, for the loop over particles.
template <typename T, typename Fn>
[[gnu::always_inline]] inline decltype(auto) with_field_shape(const Field<T>& f, Fn&& fn) {
    const bool upright = is_upright(f);
    if (f.spread != T(0))
        return upright ? fn.template operator()<true, true>()
                       : fn.template operator()<true, false>();
    return upright ? fn.template operator()<false, true>() : fn.template operator()<false, false>();
}

/// Air velocity of a field at x.
template <typename T>
inline Vec3<T> field_velocity(const Field<T>& f, const Vec3<T>& x) {
    return with_field_shape(
        f, [&]<bool Funnel, bool Upright>() { return field_velocity_as<Funnel, Upright>(f, x); });
}

// The force laws take a ForceSet or a ForceView (FS): the same members, the same operations.

/// f_pos(x): the position-dependent part, N.
template <bool Gravity, bool Fields, typename FS, typename T>
inline Vec3<T> position_force(const FS& fs, const Vec3<T>& x, T m) {
    Vec3<T> f;
    if constexpr (Gravity)
        f += m * fs.gravity;
    if constexpr (Fields) {
        for (const Field<T>& field : fs.fields)
            f += (m * field.coupling) * field_velocity(field, x);
        for (const Turbulence<T>& t : fs.turbulence)
            f += (m * t.coupling) * turbulence_velocity(t, x);
        for (const Attractor<T>& a : fs.attractors) {
            const Vec3<T> d = a.center - x;
            const T s = dot(d, d) + a.softening2;
            f += (m * a.strength / (s * std::sqrt(s))) * d;
        }
    }
    return f;
}

/// The velocity-linear damping coefficient k + m sum c, kg/s.
template <bool Drag, bool Fields, typename FS, typename T>
inline T linear_damping(const FS& fs, T m) {
    T c = 0;
    if constexpr (Drag)
        c += fs.drag;
    if constexpr (Fields)
        c += m * fs.coupling_sum;
    return c;
}

/// total_force (below) with its position-dependent part f_pos = position_force(x) given: for
/// the kernels that evaluate the fields over a block of particles first.
template <bool Drag, bool Magnetic, bool Fields, typename FS, typename T>
inline Vec3<T> total_force_at(const FS& fs, const Vec3<T>& f_pos, const Vec3<T>& v, T m, T q,
                              const Vec3<T>& f_spring) {
    Vec3<T> f = f_spring + f_pos;
    if constexpr (Drag || Fields)
        f -= linear_damping<Drag, Fields>(fs, m) * v;
    if constexpr (Magnetic)
        f += q * cross(v, fs.magnetic);
    return f;
}

/// The whole per-particle force with the spring force fs already accumulated, N. The generic
/// derivative and every fused kernel call this one function (or total_force_at with the same
/// position_force), so they agree to the bit.
template <bool Gravity, bool Drag, bool Magnetic, bool Fields, typename FS, typename T>
inline Vec3<T> total_force(const FS& fs, const Vec3<T>& x, const Vec3<T>& v, T m, T q,
                           const Vec3<T>& f_spring) {
    return total_force_at<Drag, Magnetic, Fields>(fs, position_force<Gravity, Fields>(fs, x, m), v,
                                                  m, q, f_spring);
}

/// Solves a v + w x v = r for v (a > 0): the implicit half-kick with damping a and rotation w.
/// v = (a^2 r - a (w x r) + (w . r) w) / (a (a^2 + |w|^2)); with w = 0 it is r / a.
template <typename T>
inline Vec3<T> solve_damped_rotation(T a, const Vec3<T>& w, const Vec3<T>& r) {
    const T ww = dot(w, w);
    const Vec3<T> num = (a * a) * r - a * cross(w, r) + dot(w, r) * w;
    return num * (T(1) / (a * (a * a + ww)));
}

/// f_lin(v) added to the position (and spring) part, in total_force's order of operations.
template <bool D, bool M, bool F, typename T>
inline Vec3<T> add_linear(Vec3<T> f, T c, const Vec3<T>& v, T q, const Vec3<T>& field) {
    if constexpr (D || F)
        f -= c * v;
    if constexpr (M)
        f += q * cross(v, field);
    return f;
}

/// The implicit half-kick v1 = r + (h/2) (c' v1 + v1 x W) with c' = -c/m: exact 3x3 solve.
template <bool D, bool M, bool F, typename T>
inline Vec3<T> implicit_half_kick(T half_h, T inv_m, T c, T q, const Vec3<T>& field,
                                  const Vec3<T>& r) {
    if constexpr (M) {
        return solve_damped_rotation(T(1) + half_h * inv_m * c, (half_h * inv_m * q) * field, r);
    } else if constexpr (D || F) {
        return r * (T(1) / (T(1) + half_h * inv_m * c));
    } else {
        return r;
    }
}

/// Calls fn.template operator()<G, D, M, F>() with the terms as template arguments.
template <typename Fn>
decltype(auto) dispatch_terms(const Terms& t, Fn&& fn) {
    auto d3 = [&]<bool G, bool D, bool M>() -> decltype(auto) {
        if (t.fields)
            return fn.template operator()<G, D, M, true>();
        return fn.template operator()<G, D, M, false>();
    };
    auto d2 = [&]<bool G, bool D>() -> decltype(auto) {
        if (t.magnetic)
            return d3.template operator()<G, D, true>();
        return d3.template operator()<G, D, false>();
    };
    auto d1 = [&]<bool G>() -> decltype(auto) {
        if (t.drag)
            return d2.template operator()<G, true>();
        return d2.template operator()<G, false>();
    };
    if (t.gravity)
        return d1.template operator()<true>();
    return d1.template operator()<false>();
}

}  // namespace gust::detail
