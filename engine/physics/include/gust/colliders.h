// Collision geometry: the shapes a particle hits besides planes, described by plain structs as
// every other part of a WorldDesc (world_desc.h). See docs/physics.md, "Colliders".
//
// Each kind is one entry: its description here, with its schema (ColliderSchema<Desc>: the
// scene type, the event name, and every field with its key, its rule and whether a scene must
// give it), and its geometry in engine/physics/colliders/. The scene loader and writer, the
// validation, the snapshot and the description's fingerprint all walk the schema, so a new
// kind is its description, its schema, its geometry file and its place in ColliderDesc.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <tuple>
#include <utility>
#include <variant>
#include <vector>

#include "gust/events.h"
#include "gust/schema.h"
#include "gust/vec3.h"

namespace gust {

/// A ball: solid (particles stay outside) or, with `inside`, a hollow container.
struct SphereDesc {
    Vec3d center{0.0, 0.0, 0.0};  // m
    double radius = 1.0;          // m, > 0
    bool inside = false;          // true: particles are kept inside
    double restitution = 0.5;     // k_r in [0, 1], as for planes
    double friction = 0.0;        // k_f >= 0, Coulomb coefficient
};

/// An oriented box: `rotation` turns it about x, then y, then z (R = Rz Ry Rx), right-handed.
struct BoxDesc {
    Vec3d center{0.0, 0.0, 0.0};        // m
    Vec3d half_extents{0.5, 0.5, 0.5};  // m, each > 0
    Vec3d rotation{0.0, 0.0, 0.0};      // degrees about x, y and z
    bool inside = false;
    double restitution = 0.5;
    double friction = 0.0;
};

/// The points within `radius` of the segment from a to b (a == b: a ball).
struct CapsuleDesc {
    Vec3d a{0.0, 0.0, 0.0};  // m
    Vec3d b{0.0, 1.0, 0.0};  // m
    double radius = 0.5;     // m, > 0
    bool inside = false;
    double restitution = 0.5;
    double friction = 0.0;
};

/// Terrain: heights[i][j] is the surface's height above origin.y at x = origin.x + j sx/(cols-1),
/// z = origin.z + i sz/(rows-1), bilinear between the samples; solid below the surface over
/// the rectangle [origin.x, origin.x + sx] x [origin.z, origin.z + sz], open at its sides.
struct HeightfieldDesc {
    Vec3d origin{0.0, 0.0, 0.0};                 // m
    std::array<double, 2> size{1.0, 1.0};        // m, [sx, sz], each > 0
    std::vector<std::vector<double>> heights{};  // m, rows of equal length, at least 2 x 2
    double restitution = 0.5;
    double friction = 0.0;
};

using ColliderDesc = std::variant<SphereDesc, BoxDesc, CapsuleDesc, HeightfieldDesc>;

/// A collider's id within its kind: the description's colliders of one kind are ids 0..n-1 in
/// their order among [[colliders]], and add_collider returns the next. Never reused.
template <typename Desc>
struct ColliderId {
    std::uint32_t value = 0;
    friend bool operator==(const ColliderId&, const ColliderId&) = default;
};
using SphereId = ColliderId<SphereDesc>;
using BoxId = ColliderId<BoxDesc>;
using CapsuleId = ColliderId<CapsuleDesc>;
using HeightfieldId = ColliderId<HeightfieldDesc>;

// --- Schemas (the mechanism: gust/schema.h) --------------------------------------------------

/// The surface keys every kind has, after its own.
template <typename Desc>
constexpr auto surface_fields() {
    return std::tuple{field("restitution", &Desc::restitution, FieldRule::UnitInterval),
                      field("friction", &Desc::friction, FieldRule::NonNegative)};
}

template <typename Desc>
struct ColliderSchema;

template <>
struct ColliderSchema<SphereDesc> {
    static constexpr std::string_view type = "sphere";
    static constexpr ColliderRef::Kind ref = ColliderRef::Kind::Sphere;
    static constexpr auto fields =
        std::tuple_cat(std::tuple{field("center", &SphereDesc::center),
                                  field("radius", &SphereDesc::radius, FieldRule::Positive, true),
                                  field("inside", &SphereDesc::inside)},
                       surface_fields<SphereDesc>());
};

template <>
struct ColliderSchema<BoxDesc> {
    static constexpr std::string_view type = "box";
    static constexpr ColliderRef::Kind ref = ColliderRef::Kind::Box;
    static constexpr auto fields = std::tuple_cat(
        std::tuple{field("center", &BoxDesc::center),
                   field("half_extents", &BoxDesc::half_extents, FieldRule::AllPositive, true),
                   field("rotation", &BoxDesc::rotation), field("inside", &BoxDesc::inside)},
        surface_fields<BoxDesc>());
};

template <>
struct ColliderSchema<CapsuleDesc> {
    static constexpr std::string_view type = "capsule";
    static constexpr ColliderRef::Kind ref = ColliderRef::Kind::Capsule;
    static constexpr auto fields =
        std::tuple_cat(std::tuple{field("a", &CapsuleDesc::a, FieldRule::Any, true),
                                  field("b", &CapsuleDesc::b, FieldRule::Any, true),
                                  field("radius", &CapsuleDesc::radius, FieldRule::Positive, true),
                                  field("inside", &CapsuleDesc::inside)},
                       surface_fields<CapsuleDesc>());
};

template <>
struct ColliderSchema<HeightfieldDesc> {
    static constexpr std::string_view type = "heightfield";
    static constexpr ColliderRef::Kind ref = ColliderRef::Kind::Heightfield;
    static constexpr auto fields = std::tuple_cat(
        std::tuple{field("origin", &HeightfieldDesc::origin),
                   field("size", &HeightfieldDesc::size, FieldRule::AllPositive, true),
                   field("heights", &HeightfieldDesc::heights, FieldRule::Grid, true)},
        surface_fields<HeightfieldDesc>());
};

/// A collider kind's schema is its ColliderSchema (for for_each_field, gust/schema.h).
template <typename Desc>
requires is_kind_of<Desc, ColliderDesc>
struct SchemaOf<Desc> {
    using type = ColliderSchema<Desc>;
};

/// fn.template operator()<Desc>() for every kind, in ColliderDesc's order.
template <typename Fn>
void for_each_collider_kind(Fn&& fn) {
    for_each_kind<ColliderDesc>(std::forward<Fn>(fn));
}

/// The position of kind Desc in ColliderDesc.
template <typename Desc>
constexpr std::size_t collider_kind_index() {
    return kind_index<Desc, ColliderDesc>();
}

inline constexpr std::size_t kColliderKinds = std::variant_size_v<ColliderDesc>;

}  // namespace gust
