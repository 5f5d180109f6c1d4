// Walls: swept point-plane collision and resting contact for one particle over one step, the
// pieces of the wall stage (collide(), in collision.h, which applies them to the planes and
// to the colliders' tangent planes). Internal to gust::physics; see docs/physics.md, "Walls".
//
// The integrator first moves the particle as if no wall existed, from (x0, v0) to (x1, v1).
// Over the step the motion is taken as the parabola x(s) = x0 + v0 s + a s^2 / 2 with
// a = (v1 - v0) / h, the step's mean acceleration (exact for velocity Verlet under constant
// forces). Then, following Witkin and Baraff's notes (section 6, "Collisions"):
//  * contact: a wall with |(x0 - P).N| < eps and |N.v0| < eps_v holds the particle (eps
//    widened to the rounding of the coordinates, contact_distance()). The inward
//    normal part of a is cancelled (the contact force), and Coulomb friction of magnitude
//    k_f (-N.a) opposes the tangential velocity; when it would reverse it, the particle stops
//    at the exact stopping point, and a particle at rest stays at rest while |a_T| <= k_f (-N.a)
//    (static stop, no jitter). Up to three walls hold a particle at once (a corner, an edge):
//    each cancels its own inward part and adds its own friction bound.
//  * collision: a wall the parabola crosses is hit at the time of impact s* (the smallest root
//    of d(s) = 0 in [0, h]); there V' = V_T - k_r V_N, and the rest of the step h - s* is flown
//    on the same parabola from the bounce. Nothing tunnels at any speed. A bounce slower than
//    eps_v comes to rest on the wall instead (no endless micro-bounces).
//  * moving walls: a plane may move along its normal at `speed` (World::set_plane). Distances
//    are measured to where it is at each moment, d(x, t) = (x - P).N - speed t, normal
//    velocities are taken relative to it, and the bounce reverses the relative normal velocity:
//    V' = V_T + (speed - k_r (V.N - speed)) N. A particle resting on it rides along. With
//    speed 0 every expression is the static one, to the bit.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>

#include "gust/events.h"
#include "gust/vec3.h"

namespace gust::detail {

template <typename T>
struct Plane {
    Vec3<T> point;   // where it is at the start of the step
    Vec3<T> normal;  // unit
    T restitution = 0;
    T friction = 0;
    T speed = 0;           // m/s along the normal (+0 for a wall that does not move)
    std::uint32_t id = 0;  // PlaneId (or the collider's id, for a collider's plane), for events
    ColliderRef::Kind kind = ColliderRef::Kind::Plane;  // what its impact events name
};

template <typename T>
struct ContactTolerances {
    T distance = T(1e-6);  // m
    T speed = T(1e-3);     // m/s
};

/// (x - P).N, the distance to the plane where it is at the start of the step.
template <typename T>
inline T signed_distance(const Plane<T>& p, const Vec3<T>& x) {
    return dot(x - p.point, p.normal);
}

/// The distance to the plane where it is t seconds into the step. With speed +0 the
/// subtraction of +0 leaves every value, -0 included, as it was.
template <typename T>
inline T signed_distance(const Plane<T>& p, const Vec3<T>& x, T t) {
    return dot(x - p.point, p.normal) - p.speed * t;
}

/// The contact distance for wall p at x: `distance` (WorldSettings::contact_distance), widened
/// to the rounding of the signed distance itself, 8 eps (|x|_1 + |P|_1). In double the
/// setting of 1e-6 m governs within 100 000 km of the origin; in float this is about 2e-4 m at
/// 100 m and 2e-3 m at 1 km, where a fixed 1e-6 m is below the resolution of the coordinates:
/// a particle resting on a tilted wall 1 km out was never seen as touching it and slid away
/// (6 km in 170 s) through static friction.
template <typename T>
inline T contact_distance(const Plane<T>& p, const Vec3<T>& x, T distance) {
    const T scale = std::abs(x.x) + std::abs(x.y) + std::abs(x.z) + std::abs(p.point.x) +
                    std::abs(p.point.y) + std::abs(p.point.z);
    return std::max(distance, T(8) * std::numeric_limits<T>::epsilon() * scale);
}

/// Moves x onto the plane (where it is t seconds into the step) along its normal.
template <typename T>
inline Vec3<T> project_onto(const Plane<T>& p, const Vec3<T>& x, T t) {
    return x - signed_distance(p, x, t) * p.normal;
}

/// Motion over [0, h] constrained to the walls a particle rests or slides on, from `start` (on
/// the walls) with tangential velocity vt and tangential acceleration at, under Coulomb
/// friction whose deceleration is bounded by `limit` (m/s^2, sum of k_f times the normal force
/// per unit mass of each wall). Kinetic friction opposes the velocity, its direction taken
/// fixed over the step; when it would reverse the velocity the particle stops at the exact
/// stopping point, and from rest it stays while |at| <= limit (static stop, no jitter), else
/// it slides along at with the friction against it.
template <typename T>
void slide(T h, const Vec3<T>& start, const Vec3<T>& vt, const Vec3<T>& at, T limit, Vec3<T>& x1,
           Vec3<T>& v1) {
    auto from_rest = [&](const Vec3<T>& p, T remaining) {
        const T pull = length(at);
        if (pull <= limit) {
            x1 = p;
            v1 = Vec3<T>{};
            return;
        }
        const Vec3<T> acc = at - (limit / pull) * at;
        x1 = p + (remaining * remaining / T(2)) * acc;
        v1 = remaining * acc;
    };
    const T speed = length(vt);
    if (speed == T(0)) {
        from_rest(start, h);
        return;
    }
    const Vec3<T> dir = vt * (T(1) / speed);
    const Vec3<T> acc = at - limit * dir;  // kinetic friction against the motion
    const T along = dot(acc, dir);
    if (along < T(0) && speed + along * h <= T(0)) {
        const T stop = speed / -along;  // time at which the sliding stops
        from_rest(start + stop * vt + (stop * stop / T(2)) * acc, h - stop);
        return;
    }
    x1 = start + h * vt + (h * h / T(2)) * acc;
    v1 = vt + h * acc;
}

/// Contact with one wall over [t0, t0 + h] of the step from (x0, v0) under the mean
/// acceleration a; a moving wall carries the particle along. Returns false when a pulls away
/// from the wall (no contact).
template <typename T>
bool contact_motion(const Plane<T>& p, T h, const Vec3<T>& x0, const Vec3<T>& v0, const Vec3<T>& a,
                    Vec3<T>& x1, Vec3<T>& v1, T t0) {
    const T an = dot(a, p.normal);
    if (an >= T(0))
        return false;
    const Vec3<T> vt = v0 - dot(v0, p.normal) * p.normal;
    slide(h, project_onto(p, x0, t0), vt, a - an * p.normal, p.friction * -an, x1, v1);
    x1 = project_onto(p, x1, t0 + h);
    if (p.speed != T(0))
        v1 += p.speed * p.normal;
    return true;
}

/// Earliest s in [0, h] with d0 + vn s + an s^2 / 2 = 0 for a path that ends inside (d(h) < 0);
/// falls back to the chord when rounding hides the root.
template <typename T>
T time_of_impact(T d0, T vn, T an, T h, T d_end) {
    if (d0 <= T(0))
        return T(0);
    T s = -T(1);
    if (an == T(0)) {
        if (vn < T(0))
            s = -d0 / vn;
    } else {
        const T disc = vn * vn - T(2) * an * d0;
        if (disc >= T(0)) {
            // Stable quadratic roots (Numerical Recipes 5.6): q = -(b + sign(b) sqrt(disc)).
            const T root = std::sqrt(disc);
            const T q = vn < T(0) ? -vn + root : -vn - root;  // = -(vn + sign(vn) root)
            const T s1 = q / an;
            const T s2 = q != T(0) ? T(2) * d0 / q : s1;  // = 2 d0 / q (c / q)
            const T lo = std::min(s1, s2);
            const T hi = std::max(s1, s2);
            s = lo >= T(0) ? lo : hi;
        }
    }
    if (!(s >= T(0) && s <= h))
        s = h * d0 / (d0 - d_end);  // chord
    return std::clamp(s, T(0), h);
}

}  // namespace gust::detail
