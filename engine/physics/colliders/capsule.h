// The capsule collider: the points within R of the segment [a, b], solid or hollow. Internal
// to gust::physics.
//
// Its surface is three pieces: the cylinder of radius R about the axis where the axial
// coordinate k = (x - a).e is in [0, L], and the balls of radius R about a (where k <= 0) and
// about b (where k >= L). The impact is the earliest fall through zero of the pieces'
// quartics (sphere.h; the cylinder's is the ball's with every vector projected normal to the
// axis) at which the path is on that piece.
#pragma once

#include <algorithm>

#include "engine/physics/colliders/polynomial.h"
#include "engine/physics/colliders/shape.h"
#include "engine/physics/colliders/sphere.h"
#include "gust/colliders.h"

namespace gust::detail {

template <typename T>
struct Capsule : ColliderBase<T> {
    static constexpr ColliderRef::Kind kind = ColliderRef::Kind::Capsule;
    Vec3<T> a;                       // at the start of the step
    Vec3<T> axis{T(0), T(1), T(0)};  // e = (b - a) / L; any unit vector when L = 0
    T length = 0;                    // L = |b - a|, m
    T radius = 0;
    T side = 1;  // +1 solid, -1 hollow
};

/// The point of the axis segment nearest x (a0: where a is now), as an axial coordinate.
template <typename T>
T axial(const Capsule<T>& c, const Vec3<T>& a0, const Vec3<T>& x) {
    return std::clamp(dot(x - a0, c.axis), T(0), c.length);
}

template <typename T>
Surface<T> surface(const Capsule<T>& c, const Vec3<T>& x, T t) {
    const Vec3<T> a0 = c.a + t * c.velocity;
    return ball_surface(a0 + axial(c, a0, x) * c.axis, c.radius, c.side, x);
}

template <typename T>
T bend(const Capsule<T>& c, const Surface<T>& s, const Vec3<T>&, const Vec3<T>& vt) {
    // On the cylinder only the motion around the axis curves; on the caps all of it.
    const bool on_cylinder = c.length > T(0) && std::abs(dot(s.normal, c.axis)) < T(1e-3);
    const Vec3<T> around = on_cylinder ? vt - dot(vt, c.axis) * c.axis : vt;
    return c.side * dot(around, around) / c.radius;
}

template <typename T>
T first_hit(const Capsule<T>& c, const Path<T>& path, T t0, T duration) {
    const Path<T> r = relative_path(path, c.a + t0 * c.velocity, c.velocity);
    const Vec3<T>& e = c.axis;
    const auto k = [&](T s) { return dot(r.at(s), e); };
    const auto flat = [&](const Vec3<T>& v) { return v - dot(v, e) * e; };
    const Path<T> across{flat(r.x0), flat(r.v0), flat(r.a)};
    T best = -T(1);
    const auto keep = [&](T s) {
        if (s >= T(0) && (best < T(0) || s < best))
            best = s;
    };
    keep(first_fall(ball_quartic(across, c.radius, c.side), T(0), duration, [&](T s) {
        const T ks = k(s);
        return ks >= T(0) && ks <= c.length;
    }));
    keep(first_fall(ball_quartic(r, c.radius, c.side), T(0), duration,
                    [&](T s) { return k(s) <= T(0); }));
    const Path<T> from_b{r.x0 - c.length * e, r.v0, r.a};
    keep(first_fall(ball_quartic(from_b, c.radius, c.side), T(0), duration,
                    [&](T s) { return k(s) >= c.length; }));
    return best;
}

template <typename T>
bool may_touch(const Capsule<T>& c, const Vec3<T>& x0, const Vec3<T>& x1, T reach) {
    const Vec3<T> b = c.a + c.length * c.axis;
    if (c.side > T(0)) {
        const T near = c.length / T(2) + c.radius + reach;
        return segment_distance2((c.a + b) * T(0.5), x0, x1) < near * near;
    }
    const T far = c.radius - reach;
    return far <= T(0) || segment_distance2(x0, c.a, b) > far * far ||
           segment_distance2(x1, c.a, b) > far * far;
}

template <typename T>
void compile(const CapsuleDesc& d, const Placement& at, std::vector<Capsule<T>>& out,
             std::vector<Plane<T>>& /*faces*/) {
    Capsule<T>& c = out.emplace_back();
    c.velocity = Vec3<T>(at.velocity);
    c.restitution = T(d.restitution);
    c.friction = T(d.friction);
    c.id = at.id;
    const Vec3d axis = d.b - d.a;
    const double len = length(axis);
    c.a = Vec3<T>(d.a + at.offset);
    if (len > 0.0)
        c.axis = Vec3<T>(axis * (1.0 / len));
    c.length = T(len);
    c.side = d.inside ? T(-1) : T(1);
    c.radius = T(d.radius + (d.inside ? -at.margin : at.margin));
}

template <typename T>
struct CompiledKind<CapsuleDesc, T> {
    using type = Capsule<T>;
};

}  // namespace gust::detail
