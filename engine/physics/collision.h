// The wall stage: one particle's step against every plane and collider of the world.
// Internal to gust::physics; see docs/physics.md, "Walls" and "Colliders".
//
// The plane logic is plane_collision.h's (swept impacts on the step's parabola, resting and
// sliding contact with Coulomb friction, moving walls). A collider takes part through the
// plane tangent to it where the particle touches it (colliders/shape.h): a contact holds the
// particle on that plane over the step and then puts it back onto the curved surface (its
// velocity turned into the new tangent plane, its speed kept); an impact is found on the
// exact surface by the kind's first_hit, and the bounce uses the tangent plane at the
// contact point. Colliders made of planes (hollow boxes) are planes here. A world without
// colliders runs the plane path alone, with the same operations as before colliders existed.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <tuple>
#include <vector>

#include "engine/physics/colliders/collider_set.h"
#include "engine/physics/plane_collision.h"

namespace gust::detail {

/// A shape of a Walls by its kind's position in ColliderSet::shapes and its index there.
struct ShapeRef {
    std::size_t kind = 0, index = 0;
    friend bool operator==(const ShapeRef&, const ShapeRef&) = default;
};

template <typename T>
struct SizedWalls;

/// Everything a particle can hit, where it is at the start of the step. With [collisions] the
/// walls are compiled moved out by the particles' radius (`radius`); particles of radii of
/// their own meet copies moved out by theirs (`sized`), chosen by the radius each has.
template <typename T>
struct Walls {
    std::vector<Plane<T>> planes;  // the world's planes
    ColliderSet<T> colliders;
    ContactTolerances<T> tol;
    T radius = T(0);  // m: how far out of the scene's walls these are (the [collisions] radius)
    std::vector<SizedWalls<T>> sized;  // by increasing radius, none at `radius`
    const T* radii = nullptr;          // per slot, with `sized`: each particle's radius

    bool any() const { return !planes.empty() || !colliders.empty(); }
    /// The walls a particle of radius r meets.
    const Walls& at_radius(T r) const;
    /// The walls the particle in slot i meets.
    const Walls& of(std::size_t i) const { return sized.empty() ? *this : at_radius(radii[i]); }
    /// The walls moved out the furthest, which every particle is at least as close to.
    const Walls& widest() const {
        return sized.empty() || !(sized.back().radius > radius) ? *this : sized.back().walls;
    }
    /// The plane of walls that are one plane (a floor, say), with no collider and no radii of
    /// their own, which the fused kernels test in their update loop; null for any other walls.
    const Plane<T>* sole_plane() const {
        return planes.size() == 1 && colliders.empty() && sized.empty() ? &planes.front() : nullptr;
    }
    /// fn(plane) for the world's planes, then the colliders' planes.
    template <typename Fn>
    [[gnu::always_inline]] void for_each_plane(Fn&& fn) const {
        for (const Plane<T>& p : planes)
            fn(p);
        for (const Plane<T>& p : colliders.faces)
            fn(p);
    }
    /// fn(shape, ref) for every collider that is not planes; ref names it in this step.
    template <typename Fn>
    void for_each_shape(Fn&& fn) const {
        std::size_t kind = 0;
        colliders.for_each_kind([&](const auto& shapes) {
            for (std::size_t k = 0; k < shapes.size(); ++k)
                fn(shapes[k], ShapeRef{kind, k});
            ++kind;
        });
    }
    /// fn(shape) for the shape that ref names.
    template <typename Fn>
    void with_shape(const ShapeRef& ref, Fn&& fn) const;
};

/// The walls a radius of its own meets.
template <typename T>
struct SizedWalls {
    T radius = T(0);
    Walls<T> walls;
};

template <typename T>
const Walls<T>& Walls<T>::at_radius(T r) const {
    const auto it = std::lower_bound(sized.begin(), sized.end(), r,
                                     [](const SizedWalls<T>& w, T x) { return w.radius < x; });
    return it != sized.end() && it->radius == r ? it->walls : *this;
}

template <typename T>
template <typename Fn>
void Walls<T>::with_shape(const ShapeRef& ref, Fn&& fn) const {
    std::size_t kind = 0;
    colliders.for_each_kind([&](const auto& shapes) {
        if (kind++ == ref.kind)
            fn(shapes[ref.index]);
    });
}

/// A collide() caller that does not record impacts.
struct NoImpacts {
    template <typename... Args>
    void operator()(const Args&...) const {}
};

/// Puts x back onto a shape's surface, t seconds into the step, with its velocity relative to
/// the shape turned into the tangent plane there: the end of a contact step on a curved
/// surface, which the tangent plane left by O(h^2). The move onto the surface is a
/// displacement that the applied acceleration `a` does work along, so the speed is corrected
/// by it, |v|^2 + 2 a.dx: under a uniform force the energy is kept to rounding (the contact
/// force, normal to the surface, does none).
template <typename K, typename T>
void onto_surface(const K& c, T t, const Vec3<T>& a, Vec3<T>& x, Vec3<T>& v) {
    const Surface<T> s = surface(c, x, t);
    if (!std::isfinite(s.distance))
        return;
    const Vec3<T> moved = s.point - x;
    x = s.point;
    const Vec3<T> rel = v - c.velocity;
    const Vec3<T> along = rel - dot(rel, s.normal) * s.normal;
    const T speed2 = std::max(dot(rel, rel) + T(2) * dot(a, moved), T(0));
    const T kept = length(along);
    v = c.velocity + (kept > T(0) ? (std::sqrt(speed2) / kept) * along : along);
}

/// fn(distance, normal, point, approach, friction) for every wall, t seconds into the step,
/// seen from x: its signed distance (> 0 on the free side), its outward normal and nearest
/// point, approach(v), the speed of a velocity v along that normal relative to the wall, and
/// its friction coefficient. fn may move x (to the point, say): each wall is seen from where
/// x is when its turn comes.
template <typename T, typename Fn>
void for_each_wall_seen(const Walls<T>& walls, T t, Vec3<T>& x, Fn&& fn) {
    walls.for_each_plane([&](const Plane<T>& p) {
        const T d = signed_distance(p, x, t);
        fn(
            d, p.normal, x - d * p.normal,
            [&](const Vec3<T>& v) { return dot(v, p.normal) - p.speed; }, p.friction);
    });
    if (walls.colliders.only_faces())
        return;
    walls.for_each_shape([&](const auto& c, ShapeRef) {
        const Surface<T> s = surface(c, x, t);
        fn(
            s.distance, s.normal, s.point,
            [&](const Vec3<T>& v) { return dot(v - c.velocity, s.normal); }, c.friction);
    });
}

/// Moves x, t seconds into the step, out of every wall it is inside, onto its nearest point;
/// a few passes, for a corner where leaving one wall enters another. on_move(normal,
/// approach) follows each move (as for_each_wall_seen gives them). Returns true when x was
/// inside a wall.
template <typename T, typename OnMove>
bool put_outside(const Walls<T>& walls, T t, Vec3<T>& x, OnMove&& on_move) {
    bool moved = false;
    for (int pass = 0; pass < 4; ++pass) {
        bool outside = true;
        for_each_wall_seen(walls, t, x,
                           [&](T d, const Vec3<T>& normal, const Vec3<T>& point,
                               const auto& approach, T /*friction*/) {
                               if (d < T(0)) {
                                   outside = false;
                                   x = point;
                                   on_move(normal, approach);
                               }
                           });
        if (outside)
            break;
        moved = true;
    }
    return moved;
}

/// Applies every wall to one particle's step. (x0, v0) is the state at the start of the step,
/// (x1, v1) the integrator's unconstrained result, replaced by the constrained one; the step
/// covers [tb, tb + h] of the world's step (tb = 0 but for a particle born inside it), which
/// is where the moving walls are measured. Returns true when a wall changed the motion.
///
/// Stage 1, contacts: every wall the particle touches (|d0| < eps, |N.v0 - speed| < eps_v)
/// and the step's acceleration presses it into (N.a < 0; on a curved collider, more than the
/// centripetal acceleration of sliding along it), up to three, together: the normal parts of
/// x0, v0 and a are removed for each (with two walls the motion left is along their common
/// line, with three there is none), the friction bounds add up, and the particle slides or
/// stays (slide()). Stage 2, impacts: the remaining path is swept against every wall,
/// earliest impact first, bouncing and flying on as often as it takes (kMaxEvents). Each
/// impact faster than eps_v is passed to on_impact(time in the step, contact point, velocity
/// before, velocity after, plane) (for a collider, its tangent plane there).
template <typename T, typename OnImpact = NoImpacts>
bool collide(const Walls<T>& walls, T h, Vec3<T> x0, Vec3<T> v0, Vec3<T>& x1, Vec3<T>& v1,
             T tb = T(0), OnImpact&& on_impact = {}) {
    constexpr int kMaxContacts = 3;
    // A particle at 1000 m/s in a 2 m box at 60 Hz meets about 25 walls a step.
    constexpr int kMaxEvents = 64;
    const ContactTolerances<T>& tol = walls.tol;
    const bool shapes = !walls.colliders.only_faces();
    Vec3<T> a = (v1 - v0) * (T(1) / h);
    const Vec3<T> applied = a;  // the forces' mean acceleration, before any contact
    bool changed = false;

    // Stage 1: resting and sliding contacts.
    Plane<T> touching[kMaxContacts] = {};
    int contacts = 0;
    T limit = T(0);
    // The shapes it rests on: put back onto them after the step, and not swept again.
    ShapeRef resting[kMaxContacts] = {};
    int rests = 0;
    const auto hold = [&](const Plane<T>& p, T d0, T an, T press) {
        touching[contacts++] = p;
        limit += p.friction * -press;  // the contact force cancels -press: Coulomb k_f |f_N|
        a -= an * p.normal;
        v0 -= dot(v0, p.normal) * p.normal;
        x0 -= d0 * p.normal;
    };
    walls.for_each_plane([&](const Plane<T>& p) {
        if (contacts == kMaxContacts)
            return;
        const T d0 = signed_distance(p, x0, tb);
        const T an = dot(a, p.normal);
        if (std::abs(d0) < contact_distance(p, x0, tol.distance) &&
            std::abs(dot(p.normal, v0) - p.speed) < tol.speed && an < T(0))
            hold(p, d0, an, an);
    });
    if (shapes) {
        walls.for_each_shape([&](const auto& c, ShapeRef ref) {
            if (contacts == kMaxContacts)
                return;
            const Surface<T> s = surface(c, x0, tb);
            if (!std::isfinite(s.distance))
                return;
            const Plane<T> p = tangent_plane(c, s, tb);
            if (!(std::abs(s.distance) < contact_distance(p, x0, tol.distance)) ||
                !(std::abs(dot(p.normal, v0) - p.speed) < tol.speed))
                return;
            const Vec3<T> rel = v0 - c.velocity;
            const T an = dot(a, p.normal);
            const T press = an + bend(c, s, x0, rel - dot(rel, p.normal) * p.normal);
            if (press < T(0)) {
                hold(p, s.distance, an, press);
                resting[rests++] = ref;
            }
        });
    }
    if (contacts > 0) {
        if (contacts == 2) {
            // Removing one normal part can bring back some of the other when the walls are not
            // perpendicular: keep the component along their common line.
            Vec3<T> line = cross(touching[0].normal, touching[1].normal);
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
                x0 = project_onto(touching[k], x0, tb);
        }
        slide(h, x0, v0, a, limit, x1, v1);
        for (int pass = 0; pass < (contacts > 1 ? 4 : 1); ++pass) {
            for (int k = 0; k < contacts; ++k)
                x1 = project_onto(touching[k], x1, tb + h);
        }
        for (int k = 0; k < contacts; ++k) {
            if (touching[k].speed != T(0)) {  // riding on a moving wall
                v0 += touching[k].speed * touching[k].normal;
                v1 += touching[k].speed * touching[k].normal;
            }
        }
        for (int k = 0; k < rests; ++k)
            walls.with_shape(resting[k],
                             [&](const auto& c) { onto_surface(c, tb + h, applied, x1, v1); });
        a = (v1 - v0) * (T(1) / h);  // the constrained path, for the impact stage
        changed = true;
    }
    const auto rests_on = [&](ShapeRef ref) {
        for (int k = 0; k < rests; ++k)
            if (resting[k] == ref)
                return true;
        return false;
    };

    // Stage 2: impacts, earliest first, flying the rest of the step after each bounce.
    T start = T(0);
    for (int event = 0; event < kMaxEvents; ++event) {
        bool found = false;
        Plane<T> hit;
        bool hit_shape = false;
        ShapeRef hit_ref;
        T hit_time = h;
        walls.for_each_plane([&](const Plane<T>& p) {
            const T d_end = signed_distance(p, x1, tb + h);
            if (d_end >= T(0))
                return;
            // Ending on the wall within the contact tolerances, slowly, is contact, not an
            // impact: the particle is put back on the wall and stops pressing into it.
            const T vn_end = dot(p.normal, v1) - p.speed;
            if (d_end > -contact_distance(p, x1, tol.distance) && vn_end > -tol.speed) {
                x1 -= d_end * p.normal;
                if (vn_end < T(0))
                    v1 -= vn_end * p.normal;
                changed = true;
                return;
            }
            const T d0 = signed_distance(p, x0, tb + start);
            const T vn = dot(p.normal, v0) - p.speed;
            const T s = time_of_impact(d0, vn, dot(p.normal, a), h - start, d_end);
            if (!found || s < hit_time) {
                found = true;
                hit = p;
                hit_time = s;
            }
        });
        if (shapes) {
            // Within `reach` of the chord: the parabola's sag |a| t^2 / 8, the collider's own
            // motion, and the contact band.
            const T rest = h - start;
            const T reach = (rest * rest / T(8)) * length(a) + tol.distance +
                            T(16) * std::numeric_limits<T>::epsilon() * (l1(x0) + l1(x1));
            walls.for_each_shape([&](const auto& c, ShapeRef ref) {
                if (rests_on(ref) || !may_touch(c, x0 - (tb + start) * c.velocity,
                                                x1 - (tb + h) * c.velocity, reach))
                    return;
                const Surface<T> e = surface(c, x1, tb + h);
                const T d_end = e.distance;
                const Plane<T> end = tangent_plane(c, e, tb + h);
                const T vn_end = dot(end.normal, v1) - end.speed;
                if (d_end < T(0) && d_end > -contact_distance(end, x1, tol.distance) &&
                    vn_end > -tol.speed) {
                    x1 -= d_end * end.normal;
                    if (vn_end < T(0))
                        v1 -= vn_end * end.normal;
                    changed = true;
                    return;
                }
                const Path<T> path{x0, v0, a};
                T s = first_hit(c, path, tb + start, rest);
                if (s < T(0) && d_end < T(0)) {
                    // Ends inside with no crossing found: it started inside (pushed out at
                    // once), or rounding hid the crossing (the chord's).
                    const T d0 = surface(c, x0, tb + start).distance;
                    if (d0 > T(0))
                        s = rest * d0 / (d0 - d_end);
                    else if (std::isfinite(d0))
                        s = T(0);
                }
                if (!(s >= T(0)) || (found && s >= hit_time))
                    return;
                const T at = tb + start + s;
                found = true;
                hit = tangent_plane(c, surface(c, path.at(s), at), at);
                hit_time = s;
                hit_shape = true;
                hit_ref = ref;
            });
        }
        if (!found)
            return changed;
        changed = true;
        const Plane<T>& p = hit;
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
                if (hit_shape && rests < kMaxContacts) {
                    walls.with_shape(
                        hit_ref, [&](const auto& c) { onto_surface(c, tb + h, applied, x1, v1); });
                    resting[rests++] = hit_ref;
                }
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
    put_outside(walls, tb + h, x1, [&](const Vec3<T>& normal, const auto& approach) {
        const T vn = approach(v1);
        if (vn < T(0))
            v1 -= vn * normal;
    });
    return changed;
}

}  // namespace gust::detail
