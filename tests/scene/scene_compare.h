// Field-by-field comparison of two scene descriptions, one CHECK a value, so that a failure
// names the field. `spread` is compared to 1e-15 relative (the file holds degrees).
#pragma once

#include <algorithm>
#include <catch2/catch.hpp>
#include <ostream>
#include <type_traits>
#include <variant>

#include "gust/scene_desc.h"

namespace gust::scene {

/// So that Catch prints a Location as line:column.
inline std::ostream& operator<<(std::ostream& out, const Location& at) {
    return out << at.line << ':' << at.column;
}

}  // namespace gust::scene

namespace gust::scene::testing {

inline void check_same(const Vec3d& a, const Vec3d& b) {
    CHECK(a.x == b.x);
    CHECK(a.y == b.y);
    CHECK(a.z == b.z);
}

inline void check_same(const Range& a, const Range& b) {
    CHECK(a.min == b.min);
    CHECK(a.max == b.max);
}

/// A force or a collider (`Variant`), field by field through its kind's schema (gust/schema.h),
/// each CHECK naming its kind and key.
template <typename Variant>
void check_same_kind(const Variant& a, const Variant& b) {
    REQUIRE(a.index() == b.index());
    std::visit(
        [&b](const auto& x) {
            using Desc = std::decay_t<decltype(x)>;
            const Desc& y = std::get<Desc>(b);
            INFO(schema_of<Desc>::type);
            for_each_field(x, [&y](const auto& spec, const auto& value) {
                INFO(spec.key);
                CHECK(value == spec.get(y));
            });
        },
        a);
}

inline void check_same(const ForceDesc& a, const ForceDesc& b) {
    check_same_kind(a, b);
}

inline void check_same(const ColliderDesc& a, const ColliderDesc& b) {
    check_same_kind(a, b);
}

inline void check_same(const WorldDesc& a, const WorldDesc& b) {
    const WorldSettings& s = a.settings;
    const WorldSettings& t = b.settings;
    CHECK(s.dt == t.dt);
    CHECK(s.integrator == t.integrator);
    CHECK(s.seed == t.seed);
    CHECK(s.max_particles == t.max_particles);
    CHECK(s.contact_distance == t.contact_distance);
    CHECK(s.contact_speed == t.contact_speed);
    CHECK(s.cg_max_iterations == t.cg_max_iterations);
    CHECK(s.cg_tolerance == t.cg_tolerance);

    REQUIRE(a.particles.size() == b.particles.size());
    for (std::size_t i = 0; i < a.particles.size(); ++i) {
        INFO("particle " << i);
        check_same(a.particles[i].position, b.particles[i].position);
        check_same(a.particles[i].velocity, b.particles[i].velocity);
        CHECK(a.particles[i].mass == b.particles[i].mass);
        CHECK(a.particles[i].charge == b.particles[i].charge);
        CHECK(a.particles[i].pinned == b.particles[i].pinned);
        CHECK(a.particles[i].radius == b.particles[i].radius);
    }
    REQUIRE(a.springs.size() == b.springs.size());
    for (std::size_t i = 0; i < a.springs.size(); ++i) {
        INFO("spring " << i);
        CHECK(a.springs[i].a == b.springs[i].a);
        CHECK(a.springs[i].b == b.springs[i].b);
        CHECK(a.springs[i].stiffness == b.springs[i].stiffness);
        CHECK(a.springs[i].damping == b.springs[i].damping);
        CHECK(a.springs[i].rest_length == b.springs[i].rest_length);
    }
    REQUIRE(a.forces.size() == b.forces.size());
    for (std::size_t i = 0; i < a.forces.size(); ++i) {
        INFO("force " << i);
        check_same(a.forces[i], b.forces[i]);
    }
    REQUIRE(a.planes.size() == b.planes.size());
    for (std::size_t i = 0; i < a.planes.size(); ++i) {
        INFO("plane " << i);
        check_same(a.planes[i].point, b.planes[i].point);
        check_same(a.planes[i].normal, b.planes[i].normal);
        CHECK(a.planes[i].restitution == b.planes[i].restitution);
        CHECK(a.planes[i].friction == b.planes[i].friction);
    }
    REQUIRE(a.colliders.size() == b.colliders.size());
    for (std::size_t i = 0; i < a.colliders.size(); ++i) {
        INFO("collider " << i);
        check_same(a.colliders[i], b.colliders[i]);
    }
    REQUIRE(a.collisions.has_value() == b.collisions.has_value());
    if (a.collisions) {
        CHECK(a.collisions->radius == b.collisions->radius);
        CHECK(a.collisions->restitution == b.collisions->restitution);
        CHECK(a.collisions->friction == b.collisions->friction);
    }
    REQUIRE(a.emitters.size() == b.emitters.size());
    for (std::size_t i = 0; i < a.emitters.size(); ++i) {
        INFO("emitter " << i);
        const EmitterDesc& e = a.emitters[i];
        const EmitterDesc& f = b.emitters[i];
        CHECK(e.shape == f.shape);
        check_same(e.position, f.position);
        check_same(e.direction, f.direction);
        CHECK(e.radius == f.radius);
        check_same(e.half_extents, f.half_extents);
        CHECK(e.spread == Approx(f.spread).epsilon(1e-15));
        CHECK(e.rate == f.rate);
        REQUIRE(e.bursts.size() == f.bursts.size());
        for (std::size_t k = 0; k < e.bursts.size(); ++k) {
            CHECK(e.bursts[k].time == f.bursts[k].time);
            CHECK(e.bursts[k].count == f.bursts[k].count);
        }
        CHECK(e.start == f.start);
        CHECK(e.stop == f.stop);
        check_same(e.speed, f.speed);
        check_same(e.lifetime, f.lifetime);
        check_same(e.mass, f.mass);
        check_same(e.charge, f.charge);
        CHECK(e.trigger == f.trigger);
        // A continuous emitter ignores these (and the writer leaves them out).
        if (e.trigger != EmitterTrigger::Continuous) {
            CHECK(e.parent.has_value() == f.parent.has_value());
            if (e.parent && f.parent)
                CHECK(e.parent->value == f.parent->value);
            CHECK(e.count == f.count);
            CHECK(e.inherit_velocity == f.inherit_velocity);
        }
        REQUIRE(e.path.size() == f.path.size());
        for (std::size_t k = 0; k < e.path.size(); ++k) {
            CHECK(e.path[k].time == f.path[k].time);
            check_same(e.path[k].position, f.path[k].position);
        }
    }
}

inline void check_same(const SceneDesc& a, const SceneDesc& b) {
    check_same(a.world, b.world);
    CHECK(a.duration == b.duration);
    check_same(a.camera.position, b.camera.position);
    check_same(a.camera.target, b.camera.target);
    check_same(a.camera.up, b.camera.up);
    CHECK(a.camera.fov == b.camera.fov);
    CHECK(a.camera.orbit == b.camera.orbit);
    CHECK(a.camera.near == b.camera.near);
    CHECK(a.camera.far == b.camera.far);
    const RenderDesc& r = a.look;
    const RenderDesc& s = b.look;
    CHECK(r.background == s.background);
    CHECK(r.blend == s.blend);
    CHECK(r.size_start == s.size_start);
    CHECK(r.size_end == s.size_end);
    CHECK(r.color_by == s.color_by);
    CHECK(r.gradient == s.gradient);
    CHECK(r.plane_color == s.plane_color);
    CHECK(r.plane_size == s.plane_size);
    CHECK(r.grid_spacing == s.grid_spacing);
    CHECK(r.spring_color == s.spring_color);
    CHECK(r.trail == s.trail);
    CHECK(r.texture == s.texture);
    CHECK(r.flipbook_columns == s.flipbook_columns);
    CHECK(r.flipbook_rows == s.flipbook_rows);
    // An emitter without a look of its own is drawn with the default one, which the writer
    // writes and the loader reads back.
    for (std::size_t i = 0; i < std::max(r.emitters.size(), s.emitters.size()); ++i) {
        INFO("emitter " << i);
        const EmitterLook plain;
        CHECK((i < r.emitters.size() ? r.emitters[i] : plain) ==
              (i < s.emitters.size() ? s.emitters[i] : plain));
    }
}

}  // namespace gust::scene::testing
