// The box collider: an oriented box, solid or hollow. Internal to gust::physics.
//
// A hollow box is the intersection of six half-spaces, so it is compiled into six inward
// planes (its events still name the box): the exact swept plane collision of
// plane_collision.h, with contacts in its corners and along its edges. A solid box is
// entered through one of its faces: in the box's frame the path is a parabola p(s), and the
// impact is the earliest s at which some s_i p_i(s) falls through h_i while the other two
// coordinates are within the face.
#pragma once

#include <cmath>
#include <numbers>
#include <vector>

#include "engine/physics/colliders/polynomial.h"
#include "engine/physics/colliders/shape.h"
#include "gust/colliders.h"

namespace gust::detail {

template <typename T>
struct Box : ColliderBase<T> {
    static constexpr ColliderRef::Kind kind = ColliderRef::Kind::Box;
    Vec3<T> center;               // at the start of the step
    std::array<Vec3<T>, 3> axes;  // the box's x, y and z axes in the world, unit
    Vec3<T> half;                 // half extents along them, m
};

/// R = Rz Ry Rx for rotation (degrees about x, then y, then z): its columns, the box's axes.
inline std::array<Vec3d, 3> box_axes(const Vec3d& degrees) {
    const double k = std::numbers::pi / 180.0;
    const double cx = std::cos(degrees.x * k), sx = std::sin(degrees.x * k);
    const double cy = std::cos(degrees.y * k), sy = std::sin(degrees.y * k);
    const double cz = std::cos(degrees.z * k), sz = std::sin(degrees.z * k);
    // Rz Ry Rx, column by column.
    return {Vec3d{cz * cy, sz * cy, -sy},
            Vec3d{cz * sy * sx - sz * cx, sz * sy * sx + cz * cx, cy * sx},
            Vec3d{cz * sy * cx + sz * sx, sz * sy * cx - cz * sx, cy * cx}};
}

template <typename T>
Vec3<T> to_box(const Box<T>& b, const Vec3<T>& v) {
    return {dot(v, b.axes[0]), dot(v, b.axes[1]), dot(v, b.axes[2])};
}

template <typename T>
Vec3<T> from_box(const Box<T>& b, const Vec3<T>& p) {
    return p.x * b.axes[0] + p.y * b.axes[1] + p.z * b.axes[2];
}

template <typename T>
T& coord(Vec3<T>& v, int i) {
    return i == 0 ? v.x : i == 1 ? v.y : v.z;
}
template <typename T>
T coord(const Vec3<T>& v, int i) {
    return i == 0 ? v.x : i == 1 ? v.y : v.z;
}

template <typename T>
Surface<T> surface(const Box<T>& b, const Vec3<T>& x, T t) {
    const Vec3<T> c = b.center + t * b.velocity;
    const Vec3<T> p = to_box(b, x - c);
    Vec3<T> clamped = p;
    for (int i = 0; i < 3; ++i)
        coord(clamped, i) = std::clamp(coord(p, i), -coord(b.half, i), coord(b.half, i));
    const Vec3<T> out = p - clamped;
    const T len = length(out);
    Surface<T> s;
    if (len > T(0)) {
        s.distance = len;
        s.normal = from_box(b, out * (T(1) / len));
        s.point = c + from_box(b, clamped);
        return s;
    }
    // Inside (or on the surface): the nearest face.
    int face = 0;
    T margin = coord(b.half, 0) - std::abs(p.x);
    for (int i = 1; i < 3; ++i) {
        const T m = coord(b.half, i) - std::abs(coord(p, i));
        if (m < margin)
            margin = m, face = i;
    }
    const T sign = coord(p, face) < T(0) ? T(-1) : T(1);
    Vec3<T> n{};
    coord(n, face) = sign;
    Vec3<T> on = p;
    coord(on, face) = sign * coord(b.half, face);
    s.distance = -margin;
    s.normal = from_box(b, n);
    s.point = c + from_box(b, on);
    return s;
}

template <typename T>
T bend(const Box<T>&, const Surface<T>&, const Vec3<T>&, const Vec3<T>&) {
    return T(0);  // flat faces
}

template <typename T>
T first_hit(const Box<T>& b, const Path<T>& path, T t0, T duration) {
    const Path<T> r = relative_path(path, b.center + t0 * b.velocity, b.velocity);
    const Path<T> p{to_box(b, r.x0), to_box(b, r.v0), to_box(b, r.a)};
    // Within a face, with the rounding of the coordinates allowed for, so that a path into an
    // edge is not let through between two faces.
    const T slack = T(8) * std::numeric_limits<T>::epsilon();
    T best = -T(1);
    for (int i = 0; i < 3; ++i) {
        for (const T sign : {T(1), T(-1)}) {
            Poly<T, 2> f;
            f.c = {sign * coord(p.x0, i) - coord(b.half, i), sign * coord(p.v0, i),
                   sign * coord(p.a, i) / T(2)};
            const T s = first_fall(f, T(0), duration, [&](T s) {
                const Vec3<T> at = p.at(s);
                for (int j = 0; j < 3; ++j) {
                    const T h = coord(b.half, j);
                    if (j != i && std::abs(coord(at, j)) > h + slack * (h + std::abs(coord(at, j))))
                        return false;
                }
                return true;
            });
            if (s >= T(0) && (best < T(0) || s < best))
                best = s;
        }
    }
    return best;
}

template <typename T>
bool may_touch(const Box<T>& b, const Vec3<T>& x0, const Vec3<T>& x1, T reach) {
    const Vec3<T> p0 = to_box(b, x0 - b.center);
    const Vec3<T> p1 = to_box(b, x1 - b.center);
    for (int i = 0; i < 3; ++i) {
        const T lo = std::min(coord(p0, i), coord(p1, i)) - reach;
        const T hi = std::max(coord(p0, i), coord(p1, i)) + reach;
        if (lo > coord(b.half, i) || hi < -coord(b.half, i))
            return false;
    }
    return true;
}

/// A solid box goes to `boxes`; a hollow one becomes six inward planes in `faces`.
template <typename T>
void compile(const BoxDesc& d, const Placement& at, std::vector<Box<T>>& boxes,
             std::vector<Plane<T>>& faces) {
    const std::array<Vec3d, 3> axes = box_axes(d.rotation);
    const Vec3d center = d.center + at.offset;
    if (d.inside) {
        for (int i = 0; i < 3; ++i) {
            for (const double sign : {1.0, -1.0}) {
                const Vec3d normal = -sign * axes[i];
                T speed = T(dot(at.velocity, normal));
                if (speed == T(0))
                    speed = T(0);
                const double half = coord(d.half_extents, i) - at.margin;
                Plane<T> face{Vec3<T>(center + (sign * half) * axes[i]),
                              Vec3<T>(normal),
                              T(d.restitution),
                              T(d.friction),
                              speed,
                              at.id};
                face.kind = Box<T>::kind;
                faces.push_back(face);
            }
        }
        return;
    }
    Box<T>& b = boxes.emplace_back();
    b.velocity = Vec3<T>(at.velocity);
    b.restitution = T(d.restitution);
    b.friction = T(d.friction);
    b.id = at.id;
    b.center = Vec3<T>(center);
    for (int i = 0; i < 3; ++i)
        b.axes[i] = Vec3<T>(axes[i]);
    // Grown by the margin face by face: exact on the faces; at an edge or a corner, where the
    // particles' ball would round it, the grown box's corner stands out by up to (sqrt(3) - 1)
    // margins.
    b.half = Vec3<T>(d.half_extents + Vec3d{at.margin, at.margin, at.margin});
}

template <typename T>
struct CompiledKind<BoxDesc, T> {
    using type = Box<T>;
};

}  // namespace gust::detail
