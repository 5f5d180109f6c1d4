// The sphere collider: a ball, solid or hollow. Internal to gust::physics.
//
// Relative to its centre c the path is r(s) = r0 + u s + a s^2 / 2, and
//   |r(s)|^2 - R^2 = |a|^2/4 s^4 + (u.a) s^3 + (|u|^2 + r0.a) s^2 + 2 (r0.u) s + |r0|^2 - R^2,
// a quartic whose first fall through zero is the impact (its negative for a hollow sphere,
// which the path leaves).
#pragma once

#include "engine/physics/colliders/polynomial.h"
#include "engine/physics/colliders/shape.h"
#include "gust/colliders.h"

namespace gust::detail {

template <typename T>
struct Sphere : ColliderBase<T> {
    static constexpr ColliderRef::Kind kind = ColliderRef::Kind::Sphere;
    Vec3<T> center;  // at the start of the step
    T radius = 0;
    T side = 1;  // +1 solid (free outside), -1 hollow (free inside)
};

/// sign (|r|^2 - R^2) along the path r(s) = r0 + u s + a s^2 / 2.
template <typename T>
Poly<T, 4> ball_quartic(const Path<T>& r, T radius, T sign) {
    const Vec3<T>& r0 = r.x0;
    const Vec3<T>& u = r.v0;
    const Vec3<T>& a = r.a;
    Poly<T, 4> p;
    p.c = {dot(r0, r0) - radius * radius, T(2) * dot(r0, u), dot(u, u) + dot(r0, a), dot(u, a),
           dot(a, a) / T(4)};
    return sign * p;
}

/// The surface of a ball of radius R about c near x; side +1 solid, -1 hollow.
template <typename T>
Surface<T> ball_surface(const Vec3<T>& c, T radius, T side, const Vec3<T>& x) {
    const Vec3<T> r = x - c;
    const T len = length(r);
    Surface<T> s;
    const Vec3<T> out = len > T(0) ? r * (T(1) / len) : Vec3<T>{T(0), T(1), T(0)};
    s.distance = side * (len - radius);
    s.normal = side * out;
    s.point = c + radius * out;
    return s;
}

template <typename T>
Surface<T> surface(const Sphere<T>& c, const Vec3<T>& x, T t) {
    return ball_surface(c.center + t * c.velocity, c.radius, c.side, x);
}

template <typename T>
T bend(const Sphere<T>& c, const Surface<T>&, const Vec3<T>&, const Vec3<T>& vt) {
    return c.side * dot(vt, vt) / c.radius;
}

template <typename T>
T first_hit(const Sphere<T>& c, const Path<T>& path, T t0, T duration) {
    const Path<T> r = relative_path(path, c.center + t0 * c.velocity, c.velocity);
    return first_fall(ball_quartic(r, c.radius, c.side), T(0), duration, [](T) { return true; });
}

template <typename T>
bool may_touch(const Sphere<T>& c, const Vec3<T>& x0, const Vec3<T>& x1, T reach) {
    if (c.side > T(0)) {
        const T near = c.radius + reach;
        return segment_distance2(c.center, x0, x1) < near * near;
    }
    const T far = c.radius - reach;
    return far <= T(0) || length_squared(x0 - c.center) > far * far ||
           length_squared(x1 - c.center) > far * far;
}

template <typename T>
void compile(const SphereDesc& d, const Placement& at, std::vector<Sphere<T>>& out,
             std::vector<Plane<T>>& /*faces*/) {
    Sphere<T>& s = out.emplace_back();
    s.velocity = Vec3<T>(at.velocity);
    s.restitution = T(d.restitution);
    s.friction = T(d.friction);
    s.id = at.id;
    s.center = Vec3<T>(d.center + at.offset);
    s.side = d.inside ? T(-1) : T(1);
    s.radius = T(d.radius + (d.inside ? -at.margin : at.margin));
}

template <typename T>
struct CompiledKind<SphereDesc, T> {
    using type = Sphere<T>;
};

}  // namespace gust::detail
