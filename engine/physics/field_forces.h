// The position forces of a block of particles, field by field: what the fused kernels'
// FieldPass (world_fused.h) and the generic kernels with fields (world_generic.h) evaluate
// before a block's update loop. A kernel header includes it inside its instruction set's region
// (after kernel_isa_begin.h), so that it is compiled, the loops of its lambdas included, in the
// kernels' instruction set, in a namespace of that instruction set's own.
#pragma once

#ifndef GUST_KERNEL_ISA
#error "field_forces.h is included by a kernel header, inside kernel_isa_begin.h's region"
#endif

// What it calls (world_impl.h, force_set.h) the kernel header includes before the region.

namespace gust::detail::block::GUST_KERNEL_ISA {

/// Three components of N values: the points or the forces of a block's particles.
template <typename T, std::size_t N>
struct BlockVectors {
    std::array<T, N> x, y, z;

    Vec3<T> at(std::size_t k) const { return {x[k], y[k], z[k]}; }
    void set(std::size_t k, const Vec3<T>& v) { x[k] = v.x, y[k] = v.y, z[k] = v.z; }
};

/// The sum position_force (force_set.h) starts from, for a particle of mass m: +0 + m g with
/// gravity (G), +0 without.
template <bool G, typename T>
inline Vec3<T> gravity_part(T m, const Vec3<T>& gravity) {
    return G ? Vec3<T>{} + m * gravity : Vec3<T>{};
}

/// position_force<G, true> (force_set.h) of a block's particles, field by field: f[k] holds
/// the gravity part of the particle of mass mass(k) at the point p[k] (m g, or +0 without
/// gravity), and each field, turbulence and attractor is added over the block in turn, in
/// position_force's order: the same bits. A field's loop has the field's parameters invariant
/// and calls no library function (positive_pow, not std::pow), so it vectorises; position_force
/// called for each particle loops over the world's fields and keeps the particle's loop scalar.
template <typename FS, typename T, std::size_t N, typename Mass>
inline void add_field_forces(const FS& fs, std::size_t len, const Mass& mass,
                             const BlockVectors<T, N>& p, BlockVectors<T, N>& f) {
    for (const Field<T>& field : fs.fields) {
        const Field<T> fl = field;
        with_field_shape(fl, [&]<bool Funnel, bool Upright>() {
            GUST_IVDEP
            for (std::size_t k = 0; k < len; ++k) {
                const T mc = mass(k) * fl.coupling;
                f.set(k, f.at(k) + mc * field_velocity_as<Funnel, Upright>(fl, p.at(k)));
            }
        });
    }
    for (const Turbulence<T>& t : fs.turbulence) {
        for (std::size_t k = 0; k < len; ++k) {
            const T mc = mass(k) * t.coupling;
            f.set(k, f.at(k) + mc * turbulence_velocity(t, p.at(k)));
        }
    }
    for (const Attractor<T>& at_c : fs.attractors) {
        const Attractor<T> c = at_c;
        GUST_IVDEP
        for (std::size_t k = 0; k < len; ++k) {
            const Vec3<T> d = c.center - p.at(k);
            const T s = dot(d, d) + c.softening2;
            f.set(k, f.at(k) + (mass(k) * c.strength / (s * std::sqrt(s))) * d);
        }
    }
}

}  // namespace gust::detail::block::GUST_KERNEL_ISA
