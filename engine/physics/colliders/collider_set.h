// The compiled colliders of a world, kind by kind. Internal to gust::physics.
//
// The set holds one vector per alternative of ColliderDesc, of the compiled form its kind's
// header names (CompiledKind), and the planes of the colliders made of planes. A new kind is
// its header, included here.
#pragma once

#include <tuple>
#include <variant>
#include <vector>

#include "engine/physics/colliders/box.h"
#include "engine/physics/colliders/capsule.h"
#include "engine/physics/colliders/heightfield.h"
#include "engine/physics/colliders/sphere.h"
#include "gust/colliders.h"

namespace gust::detail {

template <typename T, typename Variant>
struct ShapeVectors;
template <typename T, typename... Desc>
struct ShapeVectors<T, std::variant<Desc...>> {
    using type = std::tuple<std::vector<typename CompiledKind<Desc, T>::type>...>;
};

template <typename T>
struct ColliderSet {
    typename ShapeVectors<T, ColliderDesc>::type shapes;
    /// Colliders made of planes (hollow boxes): swept with the world's planes.
    std::vector<Plane<T>> faces;

    /// No shape but planes: the collision stage is the plane path alone.
    bool only_faces() const {
        return std::apply([](const auto&... v) { return (v.empty() && ...); }, shapes);
    }
    bool empty() const { return only_faces() && faces.empty(); }
    void clear() {
        std::apply([](auto&... v) { (v.clear(), ...); }, shapes);
        faces.clear();
    }

    /// fn(shapes) for each kind's vector of shapes (not the faces).
    template <typename Fn>
    void for_each_kind(Fn&& fn) const {
        std::apply([&](const auto&... v) { (fn(v), ...); }, shapes);
    }

    /// Compiles a description where `at` places it.
    void add(const ColliderDesc& desc, const Placement& at) {
        std::visit(
            [&](const auto& d) {
                using D = std::decay_t<decltype(d)>;
                compile<T>(d, at, std::get<collider_kind_index<D>()>(shapes), faces);
            },
            desc);
    }
};

}  // namespace gust::detail
