// The force kinds, one entry each: what the step plan needs of a force (what it reads, how it
// adds into the plan's totals, and the rule by which it acts), and how World compiles it into
// the kernels' ForceSet. Internal to gust::physics.
//
// Reached through std::visit on ForceDesc (for_force_kind), so that no code names a kind by its
// position in the variant. A new kind is its description and its schema (world_desc.h: the
// scene loader and writer, the validation and the snapshot walk the schema), its entry here and
// its law in force_set.h.
#pragma once

#include <cmath>
#include <cstdint>
#include <span>
#include <variant>

#include "engine/physics/force_set.h"
#include "gust/step_plan.h"
#include "gust/world_desc.h"

namespace gust::detail {

/// Every force of a description added up, as the plan merges them: the uniform forces summed
/// (two opposite gravities cancel), and whether any field or attractor moves anything.
struct ForceTotals {
    Vec3d gravity;      // m/s^2
    double drag = 0.0;  // kg/s
    Vec3d magnetic;     // T
    bool fields = false;
    bool attractors = false;
};

template <typename Desc>
struct ForceKind;

template <>
struct ForceKind<GravityDesc> {
    static constexpr ForceReads reads{};
    static void add(const GravityDesc& f, ForceTotals& t) { t.gravity += f.acceleration; }
    static bool acts(const StepPlan& plan) { return plan.gravity; }
    template <typename T>
    static void compile(const GravityDesc&, ForceKey, ForceSet<T>&) {
    }  // ForceSet::gravity is the total
};

template <>
struct ForceKind<DragDesc> {
    static constexpr ForceReads reads{false, true, false, false};
    static void add(const DragDesc& f, ForceTotals& t) { t.drag += f.coefficient; }
    static bool acts(const StepPlan& plan) { return plan.drag; }
    template <typename T>
    static void compile(const DragDesc&, ForceKey, ForceSet<T>&) {}  // ForceSet::drag is the total
};

template <>
struct ForceKind<MagneticDesc> {
    static constexpr ForceReads reads{false, true, false, true};
    static void add(const MagneticDesc& f, ForceTotals& t) { t.magnetic += f.field; }
    static bool acts(const StepPlan& plan) { return plan.magnetic; }
    template <typename T>
    static void compile(const MagneticDesc&, ForceKey, ForceSet<T>&) {
    }  // ForceSet::magnetic is the total
};

/// The air of a vortex (or a tornado's swirl), as the kernels evaluate it.
template <typename T>
Field<T> field_of(const VortexDesc& v) {
    Field<T> f;
    f.center = Vec3<T>(v.center);
    f.axis = Vec3<T>(normalized(v.axis));
    f.magnitude = T(v.magnitude);
    f.half_tightness = T(v.tightness / 2.0);
    f.core = T(v.core_radius);
    f.core2 = T(v.core_radius * v.core_radius);
    f.coupling = T(v.coupling);
    return f;
}

template <typename T>
void add_field(const Field<T>& f, ForceSet<T>& fs) {
    fs.fields.push_back(f);
    fs.coupling_sum += f.coupling;
}

template <>
struct ForceKind<VortexDesc> {
    static constexpr ForceReads reads{true, true, false, false};
    /// The rule of a field: it acts when its air moves and particles couple to it.
    static bool moves(const VortexDesc& v) { return v.magnitude != 0.0 && v.coupling != 0.0; }
    static void add(const VortexDesc& v, ForceTotals& t) { t.fields |= moves(v); }
    static bool acts(const StepPlan& plan) { return plan.fields; }
    template <typename T>
    static void compile(const VortexDesc& v, ForceKey, ForceSet<T>& fs) {
        if (moves(v))
            add_field(field_of<T>(v), fs);
    }
};

template <>
struct ForceKind<TornadoDesc> {
    static constexpr ForceReads reads{true, true, false, false};
    static bool moves(const TornadoDesc& t) {
        const bool air = t.vortex.magnitude != 0.0 || t.lift != 0.0 || t.inflow != 0.0;
        return air && t.vortex.coupling != 0.0;
    }
    static void add(const TornadoDesc& f, ForceTotals& t) { t.fields |= moves(f); }
    static bool acts(const StepPlan& plan) { return plan.fields; }
    template <typename T>
    static void compile(const TornadoDesc& t, ForceKey, ForceSet<T>& fs) {
        if (!moves(t))
            return;
        Field<T> f = field_of<T>(t.vortex);
        f.lift = T(t.lift);
        f.inv_lift_radius2 = T(1.0 / (t.lift_radius * t.lift_radius));
        f.inflow = T(t.inflow);
        f.spread = T(t.spread);
        add_field(f, fs);
    }
};

template <>
struct ForceKind<AttractorDesc> {
    static constexpr ForceReads reads{true, false, false, false};
    static bool moves(const AttractorDesc& a) { return a.strength != 0.0; }
    static void add(const AttractorDesc& a, ForceTotals& t) { t.attractors |= moves(a); }
    static bool acts(const StepPlan& plan) { return plan.attractors; }
    template <typename T>
    static void compile(const AttractorDesc& a, ForceKey, ForceSet<T>& fs) {
        if (moves(a))
            fs.attractors.push_back(
                {Vec3<T>(a.center), T(a.strength), T(a.softening * a.softening)});
    }
};

template <>
struct ForceKind<TurbulenceDesc> {
    static constexpr ForceReads reads{true, true, false, false};
    static bool moves(const TurbulenceDesc& t) { return t.amplitude != 0.0 && t.coupling != 0.0; }
    static void add(const TurbulenceDesc& f, ForceTotals& t) { t.fields |= moves(f); }
    static bool acts(const StepPlan& plan) { return plan.fields; }
    template <typename T>
    static void compile(const TurbulenceDesc& t, ForceKey key, ForceSet<T>& fs) {
        if (!moves(t))
            return;
        // Independent octaves add in quadrature: sum_k (2^-k)^2 of one octave's mean square.
        double mean_square = 0.0;
        for (std::uint32_t k = 0; k < t.octaves; ++k)
            mean_square += std::ldexp(1.0, -2 * int(k));
        Turbulence<T> tb;
        tb.speed = T(t.amplitude / (kCurlNoiseRms * std::sqrt(mean_square)));
        tb.inv_scale = T(1.0 / t.scale);
        tb.coupling = T(t.coupling);
        tb.frequency = T(t.frequency);
        tb.seed = turbulence_seed(key.seed, key.id);
        tb.octaves = t.octaves;
        fs.turbulence.push_back(tb);
        fs.coupling_sum += tb.coupling;
    }
};

/// fn(kind, desc) with the force's entry type and its description: fn(ForceKind<D>{}, d).
template <typename Fn>
decltype(auto) for_force_kind(const ForceDesc& force, Fn&& fn) {
    return std::visit(
        [&](const auto& d) -> decltype(auto) {
            return fn(ForceKind<std::decay_t<decltype(d)>>{}, d);
        },
        force);
}

/// The forces of `desc` as the kernels evaluate them: each field, turbulence and attractor
/// compiled by its kind (keyed on the world's seed and force_ids[k], the id of desc.forces[k]),
/// the uniform forces as `plan` merged them. World::compile's, and the benchmarks' that give a
/// peer library gust's own force code.
template <typename T>
ForceSet<T> compile_forces(const WorldDesc& desc, std::span<const std::uint32_t> force_ids,
                           const StepPlan& plan) {
    ForceSet<T> fs;
    for (std::size_t k = 0; k < desc.forces.size(); ++k) {
        const ForceKey key{desc.settings.seed, force_ids[k]};
        for_force_kind(desc.forces[k],
                       [&](auto kind, const auto& f) { kind.template compile<T>(f, key, fs); });
    }
    fs.gravity = Vec3<T>(plan.gravity_acceleration);
    fs.drag = T(plan.drag_coefficient);
    fs.magnetic = Vec3<T>(plan.magnetic_field);
    return fs;
}

}  // namespace gust::detail
