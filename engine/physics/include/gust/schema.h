// Schemas: each kind of a description family (a collider, a force) lists its fields once, with
// the key a scene file gives each one (also its name in validate()'s error paths), its rule and
// whether a scene must give it. The scene loader and writer, the validation, the snapshot and
// the description's fingerprint walk the schema (for_each_field), so none of them names a kind
// or a field. The families' schemas are in gust/colliders.h (ColliderSchema) and
// gust/world_desc.h (ForceSchema).
//
// Design note. A field nested in a part of its description (a tornado's swirl is a VortexDesc,
// tornado.vortex.center, while a scene writes it flat: center = [...]) is a NestedFieldSpec: the
// part's member pointer, then the field's. Solution 1 was a getter lambda per field: it reaches
// any depth, but every nested field repeats its key and rule beside a lambda, and a spec stops
// being plain data one can compare or print. Solution 2, used here: nested_fields() turns the
// part's own schema into specs reached through the part, so the tornado reuses the vortex's
// keys and rules instead of restating them; one level is all a description has needed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>

namespace gust {

/// What validate() requires of a field (the loader reads types only; the physics checks).
enum class FieldRule : std::uint8_t {
    Any,           // finite (every number is)
    Positive,      // > 0
    NonNegative,   // >= 0
    UnitInterval,  // in [0, 1]
    AllPositive,   // every component > 0
    Grid,          // rows of equal length, at least 2 x 2, every height finite
    Direction,     // finite, non-zero and normalisable (World normalises it when built)
    Octaves,       // a whole number from 1 to kMaxOctaves (a turbulence's)
};

/// One field of a description: its key in a scene file (and in error paths), the member, its
/// rule, and whether a scene must give it (a description filled in code always has a value).
template <typename Desc, typename Value>
struct FieldSpec {
    using value_type = Value;
    std::string_view key;
    Value Desc::*member;
    FieldRule rule = FieldRule::Any;
    bool required = false;

    constexpr Value& get(Desc& desc) const { return desc.*member; }
    constexpr const Value& get(const Desc& desc) const { return desc.*member; }
};

template <typename Desc, typename Value>
constexpr FieldSpec<Desc, Value> field(std::string_view key, Value Desc::*member,
                                       FieldRule rule = FieldRule::Any, bool required = false) {
    return {key, member, rule, required};
}

/// A field of a part of a description, reached as (desc.*part).*member under a flat key.
template <typename Desc, typename Part, typename Value>
struct NestedFieldSpec {
    using value_type = Value;
    std::string_view key;
    Part Desc::*part;
    Value Part::*member;
    FieldRule rule = FieldRule::Any;
    bool required = false;

    constexpr Value& get(Desc& desc) const { return (desc.*part).*member; }
    constexpr const Value& get(const Desc& desc) const { return (desc.*part).*member; }
};

/// The fields of a part's schema, reached through desc.*part with their keys, rules and
/// requirements unchanged.
template <typename Desc, typename Part, typename... Value>
constexpr auto nested_fields(Part Desc::*part,
                             const std::tuple<FieldSpec<Part, Value>...>& fields) {
    return std::apply(
        [part](const auto&... spec) {
            return std::tuple{
                NestedFieldSpec<Desc, Part, typename std::decay_t<decltype(spec)>::value_type>{
                    spec.key, part, spec.member, spec.rule, spec.required}...};
        },
        fields);
}

/// The schema type of a description kind (its `type` and its `fields`): each family maps its
/// kinds to its own schema template with one partial specialisation (colliders.h,
/// world_desc.h).
template <typename Desc>
struct SchemaOf;

template <typename Desc>
using schema_of = typename SchemaOf<std::remove_const_t<Desc>>::type;

/// A description kind that has a schema.
template <typename Desc>
concept described = requires {
    schema_of<Desc>::fields;
};

/// Whether Desc is one of the alternatives of Variant (a ColliderDesc, a ForceDesc).
template <typename Desc, typename Variant>
inline constexpr bool is_kind_of = false;
template <typename Desc, typename... Alt>
inline constexpr bool is_kind_of<Desc, std::variant<Alt...>> = (std::is_same_v<Desc, Alt> || ...);

/// fn(spec, value) for every field of a description, in schema order.
template <typename Desc, typename Fn>
requires described<Desc>
void for_each_field(Desc& desc, Fn&& fn) {
    std::apply([&](const auto&... spec) { (fn(spec, spec.get(desc)), ...); },
               schema_of<Desc>::fields);
}

/// fn.template operator()<Desc>() for every alternative of Variant, in its order.
template <typename Variant, typename Fn>
void for_each_kind(Fn&& fn) {
    [&]<std::size_t... I>(std::index_sequence<I...>) {
        (fn.template operator()<std::variant_alternative_t<I, Variant>>(), ...);
    }
    (std::make_index_sequence<std::variant_size_v<Variant>>{});
}

/// The position of kind Desc in Variant.
template <typename Desc, typename Variant, std::size_t I = 0>
constexpr std::size_t kind_index() {
    static_assert(I < std::variant_size_v<Variant>, "not a kind of this variant");
    if constexpr (std::is_same_v<std::variant_alternative_t<I, Variant>, Desc>)
        return I;
    else
        return kind_index<Desc, Variant, I + 1>();
}

}  // namespace gust
