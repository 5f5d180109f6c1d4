// The wall stage (collide_range, world_impl.h), compiled for one instruction set: a generated
// unit per instruction set (engine/physics/CMakeLists.txt) instantiates it for float and double
// in walls::GUST_KERNEL_ISA (kernel_isa.h), and world_walls.cpp calls the one of kernel_isa().
//
// Once per scalar type and instruction set, not per kernel: its callers are instantiated per
// scheme, term set and mass model (32 variants a kernel unit), and when it took its callbacks
// as template parameters it was instantiated with every one of them, collide() and its
// colliders with it, which was most of each kernel unit's code and compile time. A particle
// that passes its test is rare, and a call through a pointer costs nothing there. The test
// itself runs for every particle at every step: in the baseline's SSE2 it cost 1.3 ns a
// particle-step of the tornado's 5.3 under AVX-512 (docs/benchmarks.md), hence a unit per
// instruction set.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>

#include "engine/physics/world_impl.h"

#include "engine/physics/kernel_isa_begin.h"

namespace gust::detail::walls::GUST_KERNEL_ISA {

template <typename T>
void collide_range(const Walls<T>& walls, T h, const StateView<T>& now, std::size_t begin,
                   std::size_t end, const StateView<const T>& s0, const T* inv_mass,
                   IndexCallback on_change, const ImpactLog<T>* log) {
    using Mask = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;
    constexpr std::size_t kSub = 128;
    const Walls<T>& widest = walls.widest();
    const ContactTolerances<T>& tol = walls.tol;
    const bool shapes = !walls.colliders.only_faces();
    const bool sized = !walls.sized.empty();
    std::array<Mask, kSub> near;
    for (std::size_t first = begin; first < end; first += kSub) {
        const std::size_t len = std::min(kSub, end - first);
        const std::size_t at = first - begin;  // index of `first` in s0
        std::fill_n(near.begin(), len, Mask(0));
        widest.for_each_plane([&](const Plane<T>& p) {
            // d(x1) - speed h < 0 as d(x1) < speed h: the same test but where the subtraction
            // would flush a tiny difference to zero, where it only lets one more particle by.
            const T moved = p.speed * h;
            if (sized) {
                // A particle is no further from these than from its own walls but for the
                // rounding of the two distances, within a contact distance.
                for (std::size_t k = 0; k < len; ++k) {
                    const Vec3<T> x1 = now.pos(first + k);
                    const Vec3<T> x0 = s0.pos(at + k);
                    const T band1 = contact_distance(p, x1, tol.distance);
                    const T band0 = contact_distance(p, x0, tol.distance);
                    near[k] |= Mask(signed_distance(p, x1) < moved + band1) |
                               Mask(signed_distance(p, x0) < band0 + band0);
                }
                return;
            }
            GUST_IVDEP
            for (std::size_t k = 0; k < len; ++k) {
                const Vec3<T> x1 = now.pos(first + k);
                const Vec3<T> x0 = s0.pos(at + k);
                near[k] |= Mask(signed_distance(p, x1) < moved) |
                           Mask(signed_distance(p, x0) < contact_distance(p, x0, tol.distance));
            }
        });
        if (shapes) {
            for (std::size_t k = 0; k < len; ++k) {
                if (near[k] != 0)
                    continue;
                const Vec3<T> x1 = now.pos(first + k);
                const Vec3<T> x0 = s0.pos(at + k);
                const Vec3<T> v0 = s0.vel(at + k);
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
        Mask any = 0;
        for (std::size_t k = 0; k < len; ++k)
            any |= near[k];
        if (any == 0)
            continue;  // the common case: nothing in this sub-block is at a wall
        for (std::size_t k = 0; k < len; ++k) {
            const std::size_t i = first + k;
            if (near[k] == 0 || (inv_mass != nullptr && inv_mass[i] == T(0)))
                continue;
            const std::size_t j = at + k;
            Vec3<T> x = now.pos(i);
            Vec3<T> v = now.vel(i);
            const Vec3<T> x0 = s0.pos(j);
            const Vec3<T> v0 = s0.vel(j);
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
}

}  // namespace gust::detail::walls::GUST_KERNEL_ISA

#include "engine/physics/kernel_isa_end.h"

#define GUST_WALLS_INSTANTIATE(T)                                                        \
    template void collide_range<T>(const Walls<T>&, T, const StateView<T>&, std::size_t, \
                                   std::size_t, const StateView<const T>&, const T*,     \
                                   IndexCallback, const ImpactLog<T>*);
