// World<T>'s colliders at run time: add, set and remove by id, as planes are (world.cpp), for
// every kind of gust/colliders.h through one template each.
//
// A collider's id is its number within its kind (ColliderId<Desc>): the description's spheres
// are SphereId 0..n-1 in their order among desc.colliders, whatever other kinds lie between
// them, and add_collider gives the next of its kind. collider_state[k] holds the id of
// desc.colliders[k], so a removal keeps every other id.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <tuple>
#include <variant>

#include "engine/physics/validate_rules.h"
#include "engine/physics/world_checks.h"
#include "engine/physics/world_impl.h"

namespace gust {

template <typename T>
template <typename Desc>
std::size_t World<T>::collider_index(ColliderId<Desc> id) const {
    const Impl& im = *impl_;
    constexpr std::size_t kind = collider_kind_index<Desc>();
    for (std::size_t k = 0; k < im.desc.colliders.size(); ++k) {
        if (im.desc.colliders[k].index() == kind && im.collider_state[k].id == id.value)
            return k;
    }
    throw std::out_of_range("no " + std::string(ColliderSchema<Desc>::type) + " with id " +
                            std::to_string(id.value));
}

template <typename T>
template <typename Desc>
ColliderId<Desc> World<T>::add_collider(const Desc& collider, const Vec3d& velocity) {
    Impl& im = *impl_;
    ColliderDesc entry(std::in_place_type<Desc>, collider);
    std::vector<DescError> errors;
    const std::string path = "colliders[" + std::to_string(im.desc.colliders.size()) + "]";
    detail::check_collider(entry, path, errors);
    detail::check_velocity(velocity, path + ".velocity", errors);
    detail::throw_if(errors);
    const ColliderId<Desc> id{im.next_collider_id[collider_kind_index<Desc>()]++};
    im.desc.colliders.push_back(std::move(entry));
    im.collider_state.push_back({id.value, velocity, steps_});
    compile();
    return id;
}

template <typename T>
template <typename Desc>
void World<T>::set_collider(ColliderId<Desc> id, const Desc& collider, const Vec3d& velocity) {
    Impl& im = *impl_;
    const std::size_t k = collider_index(id);
    ColliderDesc entry(std::in_place_type<Desc>, collider);
    std::vector<DescError> errors;
    const std::string path = "colliders[" + std::to_string(k) + "]";
    detail::check_collider(entry, path, errors);
    detail::check_velocity(velocity, path + ".velocity", errors);
    detail::throw_if(errors);
    im.desc.colliders[k] = std::move(entry);
    im.collider_state[k].velocity = velocity;
    im.collider_state[k].since = steps_;
    compile();
}

template <typename T>
template <typename Desc>
void World<T>::remove_collider(ColliderId<Desc> id) {
    Impl& im = *impl_;
    const std::size_t k = collider_index(id);
    im.desc.colliders.erase(im.desc.colliders.begin() + std::ptrdiff_t(k));
    im.collider_state.erase(im.collider_state.begin() + std::ptrdiff_t(k));
    compile();
}

namespace detail {

/// The member templates above for every kind of ColliderDesc, instantiated through their
/// addresses: an explicit instantiation of this class defines `members` (an object with
/// external linkage, so it is emitted), which refers to each, so that they are emitted here for
/// the other translation units to link against. Generated from the variant, so that a new kind
/// needs no line here.
/// Rejected: `template ColliderId<SphereDesc> World<float>::add_collider(...);` once per kind
/// and precision (a list to keep in step with ColliderDesc by hand).
template <typename T, typename Kinds>
struct ColliderMembers;

template <typename T, typename... Desc>
struct ColliderMembers<T, std::variant<Desc...>> {
    static const std::tuple<ColliderId<Desc> (World<T>::*)(const Desc&, const Vec3d&)...,
                            void (World<T>::*)(ColliderId<Desc>, const Desc&, const Vec3d&)...,
                            void (World<T>::*)(ColliderId<Desc>)...>
        members;
};

template <typename T, typename... Desc>
const std::tuple<ColliderId<Desc> (World<T>::*)(const Desc&, const Vec3d&)...,
                 void (World<T>::*)(ColliderId<Desc>, const Desc&, const Vec3d&)...,
                 void (World<T>::*)(ColliderId<Desc>)...>
    ColliderMembers<T, std::variant<Desc...>>::members{
        &World<T>::template add_collider<Desc>..., &World<T>::template set_collider<Desc>...,
        &World<T>::template remove_collider<Desc>...};

template struct ColliderMembers<float, ColliderDesc>;
template struct ColliderMembers<double, ColliderDesc>;

}  // namespace detail

}  // namespace gust
