// What every collider kind gives the collision stage (collision.h), and the pieces they share.
// Internal to gust::physics; see docs/physics.md, "Colliders".
//
// A kind K<T> (sphere.h, box.h, capsule.h, heightfield.h) derives from ColliderBase<T> and
// provides, found by overloading:
//   Surface<T> surface(const K&, x, t)           the surface near x, t seconds into the step
//   T bend(const K&, const Surface<T>&, x, vt)    normal curvature times |vt|^2 at that point
//                                                 (the centripetal acceleration that keeps a
//                                                 particle sliding at vt on the surface)
//   T first_hit(const K&, const Path<T>&, t0, duration)
//                                                 the earliest s in [0, duration] at which the
//                                                 path crosses into the solid, or -1
//   bool may_touch(const K&, x0, x1, reach)       false only if no path from x0 to x1 that
//                                                 stays within `reach` of the chord meets it
// and the constant K::kind (the ColliderRef::Kind of its events). A kind is compiled from its
// description by `compile(desc, placement, set)` (collider_set.h).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

#include "engine/physics/plane_collision.h"
#include "gust/events.h"
#include "gust/vec3.h"

namespace gust::detail {

/// The compiled form of a collider description: each kind's header specialises it.
template <typename Desc, typename T>
struct CompiledKind;

/// A particle's path over part of a step: x(s) = x0 + v0 s + a s^2 / 2.
template <typename T>
struct Path {
    Vec3<T> x0, v0, a;
    Vec3<T> at(T s) const { return x0 + s * v0 + (s * s / T(2)) * a; }
};

/// A collider's surface near a point.
template <typename T>
struct Surface {
    T distance = std::numeric_limits<T>::infinity();  // signed, > 0 on the free side
    Vec3<T> normal{T(0), T(1), T(0)};                 // unit, towards the free side
    Vec3<T> point;                                    // the nearest point of the surface
};

/// What every kind has: how it moves, its surface's response, its id within its kind.
template <typename T>
struct ColliderBase {
    Vec3<T> velocity;  // m/s, a translation
    T restitution = 0;
    T friction = 0;
    std::uint32_t id = 0;
};

/// Where a compiled collider is: its description's position moved by `offset` (m), and the
/// velocity it moves at from the start of the step.
struct Placement {
    Vec3d offset;
    Vec3d velocity;
    std::uint32_t id = 0;
    /// m, the colliding particles' radius ([collisions]): the surface is moved this far into
    /// the free side, so that a particle's centre meets it where the particle's ball touches.
    double margin = 0.0;
};

/// The tangent plane of a collider at a surface point, t seconds into the step, as a Plane the
/// wall logic of plane_collision.h handles: moving with the collider's normal velocity.
template <typename K, typename T>
Plane<T> tangent_plane(const K& c, const Surface<T>& s, T t) {
    T speed = dot(c.velocity, s.normal);
    if (speed == T(0))
        speed = T(0);  // +0, as for a static plane
    Plane<T> p{s.point - (speed * t) * s.normal, s.normal, c.restitution, c.friction, speed, c.id};
    p.kind = K::kind;
    return p;
}

/// The relative path in a collider's frame that moves at w from `origin` (where it is at s = 0).
template <typename T>
Path<T> relative_path(const Path<T>& p, const Vec3<T>& origin, const Vec3<T>& w) {
    return {p.x0 - origin, p.v0 - w, p.a};
}

/// |x|_1: the scale of x for the rounding of distances measured at it.
template <typename T>
T l1(const Vec3<T>& x) {
    return std::abs(x.x) + std::abs(x.y) + std::abs(x.z);
}

/// The squared distance from c to the segment [p, q].
template <typename T>
T segment_distance2(const Vec3<T>& c, const Vec3<T>& p, const Vec3<T>& q) {
    const Vec3<T> d = q - p;
    const T dd = dot(d, d);
    T t = dd > T(0) ? dot(c - p, d) / dd : T(0);
    t = std::min(std::max(t, T(0)), T(1));
    const Vec3<T> e = p + t * d - c;
    return dot(e, e);
}

}  // namespace gust::detail
