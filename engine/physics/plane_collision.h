// Walls: swept point-plane collision and resting contact for one particle over one step.
// Internal to gust::physics; see docs/physics.md, "Walls".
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

#include "gust/vec3.h"

namespace gust::detail {

template <typename T>
struct Plane {
    Vec3<T> point;   // where it is at the start of the step
    Vec3<T> normal;  // unit
    T restitution = 0;
    T friction = 0;
    T speed = 0;           // m/s along the normal (+0 for a wall that does not move)
    std::uint32_t id = 0;  // PlaneId, for impact events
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

/// A collide() caller that does not record impacts.
struct NoImpacts {
    template <typename... Args>
    void operator()(const Args&...) const {}
};

/// Applies every wall to one particle's step. (x0, v0) is the state at the start of the step,
/// (x1, v1) the integrator's unconstrained result, replaced by the constrained one; the step
/// covers [tb, tb + h] of the world's step (tb = 0 but for a particle born inside it), which
/// is where the moving walls are measured. Returns true when a wall changed the motion.
///
/// Stage 1, contacts: every wall the particle touches (|d0| < eps, |N.v0 - speed| < eps_v)
/// and the step's acceleration presses it into (N.a < 0), up to three, together: the normal
/// parts of x0, v0 and a are removed for each (with two walls the motion left is along their
/// common line, with three there is none), the friction bounds add up, and the particle slides
/// or stays (slide()). Stage 2, impacts: the remaining path is swept against every wall,
/// earliest impact first, bouncing and flying on as often as it takes (kMaxEvents). Each
/// impact faster than eps_v is passed to on_impact(time in the step, contact point, velocity
/// before, velocity after, plane).
template <typename T, typename OnImpact = NoImpacts>
bool collide(std::span<const Plane<T>> planes, const ContactTolerances<T>& tol, T h, Vec3<T> x0,
             Vec3<T> v0, Vec3<T>& x1, Vec3<T>& v1, T tb = T(0), OnImpact&& on_impact = {}) {
    constexpr int kMaxContacts = 3;
    // A particle at 1000 m/s in a 2 m box at 60 Hz meets about 25 walls a step.
    constexpr int kMaxEvents = 64;
    Vec3<T> a = (v1 - v0) * (T(1) / h);
    bool changed = false;

    // Stage 1: resting and sliding contacts.
    const Plane<T>* touching[kMaxContacts] = {};
    int contacts = 0;
    T limit = T(0);
    for (const Plane<T>& p : planes) {
        if (contacts == kMaxContacts)
            break;
        const T d0 = signed_distance(p, x0, tb);
        const T an = dot(a, p.normal);
        if (std::abs(d0) < contact_distance(p, x0, tol.distance) &&
            std::abs(dot(p.normal, v0) - p.speed) < tol.speed && an < T(0)) {
            touching[contacts++] = &p;
            limit += p.friction * -an;  // the contact force cancels -an: Coulomb bound k_f |f_N|
            a -= an * p.normal;
            v0 -= dot(v0, p.normal) * p.normal;
            x0 -= d0 * p.normal;
        }
    }
    if (contacts > 0) {
        if (contacts == 2) {
            // Removing one normal part can bring back some of the other when the walls are not
            // perpendicular: keep the component along their common line.
            Vec3<T> line = cross(touching[0]->normal, touching[1]->normal);
            const T len = length(line);
            if (len > T(1e-6)) {
                line = line * (T(1) / len);
                a = dot(a, line) * line;
                v0 = dot(v0, line) * line;
            }
        } else if (contacts == 3) {
            a = Vec3<T>{};
            v0 = Vec3<T>{};
        }
        for (int pass = 0; pass < (contacts > 1 ? 4 : 1); ++pass) {
            for (int k = 0; k < contacts; ++k)
                x0 = project_onto(*touching[k], x0, tb);
        }
        slide(h, x0, v0, a, limit, x1, v1);
        for (int pass = 0; pass < (contacts > 1 ? 4 : 1); ++pass) {
            for (int k = 0; k < contacts; ++k)
                x1 = project_onto(*touching[k], x1, tb + h);
        }
        for (int k = 0; k < contacts; ++k) {
            if (touching[k]->speed != T(0)) {  // riding on a moving wall
                v0 += touching[k]->speed * touching[k]->normal;
                v1 += touching[k]->speed * touching[k]->normal;
            }
        }
        a = (v1 - v0) * (T(1) / h);  // the constrained path, for the impact stage
        changed = true;
    }

    // Stage 2: impacts, earliest first, flying the rest of the step after each bounce.
    T start = T(0);
    for (int event = 0; event < kMaxEvents; ++event) {
        const Plane<T>* hit = nullptr;
        T hit_time = h;
        for (const Plane<T>& p : planes) {
            const T d_end = signed_distance(p, x1, tb + h);
            if (d_end >= T(0))
                continue;
            // Ending on the wall within the contact tolerances, slowly, is contact, not an
            // impact: the particle is put back on the wall and stops pressing into it.
            const T vn_end = dot(p.normal, v1) - p.speed;
            if (d_end > -contact_distance(p, x1, tol.distance) && vn_end > -tol.speed) {
                x1 -= d_end * p.normal;
                if (vn_end < T(0))
                    v1 -= vn_end * p.normal;
                changed = true;
                continue;
            }
            const T d0 = signed_distance(p, x0, tb + start);
            const T vn = dot(p.normal, v0) - p.speed;
            const T s = time_of_impact(d0, vn, dot(p.normal, a), h - start, d_end);
            if (hit == nullptr || s < hit_time) {
                hit = &p;
                hit_time = s;
            }
        }
        if (hit == nullptr)
            return changed;
        changed = true;
        const Plane<T>& p = *hit;
        const T at = tb + start + hit_time;  // the time of impact in the step
        const Vec3<T> xc =
            project_onto(p, x0 + hit_time * v0 + (hit_time * hit_time / T(2)) * a, at);
        const Vec3<T> vc = v0 + hit_time * a;
        const T vn = dot(vc, p.normal);
        const T approach = vn - p.speed;  // the normal velocity relative to the wall
        const Vec3<T> vt = vc - vn * p.normal;
        Vec3<T> bounced = vc;
        if (approach < T(0)) {
            bounced = p.speed == T(0) ? vt - p.restitution * vn * p.normal
                                      : vt + (p.speed - p.restitution * approach) * p.normal;
        }
        const T remaining = (h - start) - hit_time;
        if (std::abs(dot(bounced, p.normal) - p.speed) < tol.speed) {
            // Too slow to leave: it comes to rest on (or slides along) the wall instead of
            // bouncing ever smaller; the contact force cancels the push into the wall.
            bounced = p.speed == T(0) ? vt : vt + p.speed * p.normal;
            if (contact_motion(p, remaining, xc, bounced, a, x1, v1, at)) {
                a -= dot(a, p.normal) * p.normal;
            } else {
                x1 = xc + remaining * bounced + (remaining * remaining / T(2)) * a;
                v1 = bounced + remaining * a;
            }
        } else {
            x1 = xc + remaining * bounced + (remaining * remaining / T(2)) * a;
            v1 = bounced + remaining * a;
        }
        if (approach <= -tol.speed)
            on_impact(at, xc, vc, bounced, p);
        x0 = xc;
        v0 = bounced;
        start += hit_time;
    }
    // Out of events (a particle wedged in an acute corner at huge speed): put it back outside
    // every wall and take away the velocity into them.
    for (int pass = 0; pass < 4; ++pass) {
        bool outside = true;
        for (const Plane<T>& p : planes) {
            const T d = signed_distance(p, x1, tb + h);
            if (d < T(0)) {
                outside = false;
                x1 -= d * p.normal;
                const T vn = dot(v1, p.normal) - p.speed;
                if (vn < T(0))
                    v1 -= vn * p.normal;
            }
        }
        if (outside)
            break;
    }
    return changed;
}

}  // namespace gust::detail
