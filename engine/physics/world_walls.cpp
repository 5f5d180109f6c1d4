// The wall stage's rare path (collide_near, world_impl.h): once per scalar type, out of the
// kernels. Its callers are instantiated per scheme, term set, mass model and instruction set
// (32 variants a kernel unit); when the whole wall stage took its callbacks as template
// parameters it was instantiated with every one of them, collide() and its colliders with it,
// which was most of each kernel unit's code (3.5 MB) and compile time (77 s of a fused unit's).
// What every particle pays, the test against the planes (near_planes), stays inlined in the
// kernels, in their instruction set, and what a particle resting on a lone plane pays
// (rest_on_plane_slots, world_fused.h), which is not rare once a scene's dust lies on its floor,
// is compiled in their instruction set too, once per kernel unit and precision.
#include <limits>

#include "engine/physics/world_impl.h"

namespace gust::detail {

template <typename T>
void collide_near(const Walls<T>& walls, T h, const StateView<T>& now, std::size_t first,
                  std::size_t len, const StateView<const T>& s0, WallMask<T>* near,
                  const T* inv_mass, IndexCallback on_change, const ImpactLog<T>* log) {
    const Walls<T>& widest = walls.widest();
    const ContactTolerances<T>& tol = walls.tol;
    const bool shapes = !walls.colliders.only_faces();
    const bool sized = !walls.sized.empty();
    if (shapes) {
        for (std::size_t k = 0; k < len; ++k) {
            if (near[k] != 0)
                continue;
            const Vec3<T> x1 = now.pos(first + k);
            const Vec3<T> x0 = s0.pos(k);
            const Vec3<T> v0 = s0.vel(k);
            // The parabola's sag |v1 - v0| h / 8, and the contact band with its rounding.
            const T rounding = T(16) * std::numeric_limits<T>::epsilon() * (l1(x0) + l1(x1));
            const T reach = (h / T(8)) * length(now.vel(first + k) - v0) + tol.distance +
                            (sized ? T(2) * rounding : rounding);
            widest.for_each_shape([&](const auto& c, ShapeRef) {
                if (near[k] == 0 && may_touch(c, x0, x1 - h * c.velocity, reach))
                    near[k] = 1;
            });
        }
    }
    for (std::size_t k = 0; k < len; ++k) {
        const std::size_t i = first + k;
        if (near[k] == 0 || (inv_mass != nullptr && inv_mass[i] == T(0)))
            continue;
        Vec3<T> x = now.pos(i);
        Vec3<T> v = now.vel(i);
        const Vec3<T> x0 = s0.pos(k);
        const Vec3<T> v0 = s0.vel(k);
        const auto impact = [&](T t, const Vec3<T>& xc, const Vec3<T>& vb, const Vec3<T>& va,
                                const Plane<T>& p) {
            if (log != nullptr)
                log->record(i, t, xc, vb, va, p);
        };
        if (collide(walls.of(i), h, x0, v0, x, v, T(0), impact)) {
            now.set(i, x, v);
            if (on_change)
                on_change(i);
        }
    }
}

template void collide_near<float>(const Walls<float>&, float, const StateView<float>&, std::size_t,
                                  std::size_t, const StateView<const float>&, WallMask<float>*,
                                  const float*, IndexCallback, const ImpactLog<float>*);
template void collide_near<double>(const Walls<double>&, double, const StateView<double>&,
                                   std::size_t, std::size_t, const StateView<const double>&,
                                   WallMask<double>*, const double*, IndexCallback,
                                   const ImpactLog<double>*);

}  // namespace gust::detail
