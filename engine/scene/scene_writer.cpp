#include "gust/scene_writer.h"

#include <array>
#include <filesystem>
#include <initializer_list>
#include <numbers>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "engine/scene/toml_reader.h"

namespace gust::scene {
namespace {

constexpr const char* kShapeNames[] = {"point", "sphere", "sphere_surface", "disc", "cone", "box"};
constexpr const char* kTriggerNames[] = {"continuous", "death", "impact"};

/// A TOML float: the shortest round-trip text, with ".0" where it would read as an integer.
std::string number(double value) {
    std::string text = format_number(value);
    if (text.find_first_of(".eEn") == std::string::npos)
        text += ".0";
    return text;
}

/// "[a, b, ...]". Built by appending: GCC 12 warns falsely (-Wrestrict) on "[" + std::string.
std::string list(std::initializer_list<std::string> items) {
    std::string text(1, '[');
    for (const std::string& item : items) {
        if (text.size() > 1)
            text.append(", ");
        text.append(item);
    }
    text.push_back(']');
    return text;
}

std::string vec(const Vec3d& v) {
    return list({number(v.x), number(v.y), number(v.z)});
}

std::string color(const Rgba& c) {
    return list({number(c.r), number(c.g), number(c.b), number(c.a)});
}

std::string range(const Range& r) {
    return list({number(r.min), number(r.max)});
}

// A schema field's value, by its type (the types of the schemas' fields, gust/schema.h).
std::string value(double v) {
    return number(v);
}
std::string value(bool v) {
    return v ? "true" : "false";
}
std::string value(std::uint32_t v) {
    return std::to_string(v);
}
std::string value(const Vec3d& v) {
    return vec(v);
}
std::string value(const std::array<double, 2>& v) {
    return list({number(v[0]), number(v[1])});
}
/// A grid, one row a line: "[\n    [0.0, 1.0],\n    [1.0, 2.0],\n]".
std::string value(const std::vector<std::vector<double>>& rows) {
    std::string text(1, '[');
    for (const std::vector<double>& row : rows) {
        text.append("\n    [");
        for (std::size_t j = 0; j < row.size(); ++j)
            text.append(j > 0 ? ", " : "").append(number(row[j]));
        text.append("],");
    }
    text.append(rows.empty() ? "]" : "\n]");
    return text;
}

std::string quoted(std::string_view text) {
    std::string out(1, '"');
    out.append(text);
    out.push_back('"');
    return out;
}

class Writer {
public:
    void table(const char* header) {
        if (!out_.empty())
            out_.push_back('\n');
        out_.append(header);
        out_.push_back('\n');
    }
    void key(std::string_view name, const std::string& value) {
        out_ += name;
        out_ += " = ";
        out_ += value;
        out_ += '\n';
    }
    std::string take() { return std::move(out_); }

private:
    std::string out_;
};

/// A force or collider (`variant`) under `header`: its type, then every field of its kind's
/// schema, as the loader reads them.
template <typename Variant>
void write_kind(Writer& w, const char* header, const Variant& variant) {
    w.table(header);
    std::visit(
        [&w](const auto& desc) {
            w.key("type", quoted(schema_of<std::decay_t<decltype(desc)>>::type));
            for_each_field(desc,
                           [&w](const auto& spec, const auto& v) { w.key(spec.key, value(v)); });
        },
        variant);
}

}  // namespace

std::string format_scene(const SceneDesc& scene) {
    Writer w;
    const WorldDesc& world = scene.world;
    const WorldSettings& s = world.settings;
    w.table("[simulation]");
    w.key("dt", number(s.dt));
    w.key("integrator", quoted(integrator_name(s.integrator)));
    w.key("seed", std::to_string(s.seed));
    w.key("max_particles", std::to_string(s.max_particles));
    w.key("duration", number(scene.duration));
    w.key("contact_distance", number(s.contact_distance));
    w.key("contact_speed", number(s.contact_speed));
    w.key("cg_max_iterations", std::to_string(s.cg_max_iterations));
    w.key("cg_tolerance", number(s.cg_tolerance));

    for (const ParticleDesc& p : world.particles) {
        w.table("[[particles]]");
        w.key("position", vec(p.position));
        w.key("velocity", vec(p.velocity));
        w.key("mass", number(p.mass));
        w.key("charge", number(p.charge));
        w.key("pinned", p.pinned ? "true" : "false");
        if (p.radius != 0.0)
            w.key("radius", number(p.radius));
    }
    for (const SpringDesc& sp : world.springs) {
        w.table("[[springs]]");
        w.key("a", std::to_string(sp.a));
        w.key("b", std::to_string(sp.b));
        w.key("stiffness", number(sp.stiffness));
        w.key("damping", number(sp.damping));
        if (sp.rest_length >= 0.0)
            w.key("rest_length", number(sp.rest_length));
    }
    for (const ForceDesc& force : world.forces)
        write_kind(w, "[[forces]]", force);
    for (const PlaneDesc& p : world.planes) {
        w.table("[[planes]]");
        w.key("point", vec(p.point));
        w.key("normal", vec(p.normal));
        w.key("restitution", number(p.restitution));
        w.key("friction", number(p.friction));
    }
    for (const ColliderDesc& collider : world.colliders)
        write_kind(w, "[[colliders]]", collider);
    if (world.collisions) {
        w.table("[collisions]");
        w.key("radius", number(world.collisions->radius));
        w.key("restitution", number(world.collisions->restitution));
        w.key("friction", number(world.collisions->friction));
    }
    for (std::size_t i = 0; i < world.emitters.size(); ++i) {
        const EmitterDesc& e = world.emitters[i];
        w.table("[[emitters]]");
        w.key("shape", quoted(kShapeNames[static_cast<int>(e.shape)]));
        w.key("position", vec(e.position));
        w.key("direction", vec(e.direction));
        w.key("radius", number(e.radius));
        w.key("half_extents", vec(e.half_extents));
        w.key("spread", number(e.spread * (180.0 / std::numbers::pi)));
        w.key("rate", number(e.rate));
        std::string bursts(1, '[');
        for (std::size_t i = 0; i < e.bursts.size(); ++i) {
            if (i > 0)
                bursts.append(", ");
            bursts.append("{ time = ").append(number(e.bursts[i].time));
            bursts.append(", count = ").append(std::to_string(e.bursts[i].count)).append(" }");
        }
        bursts.push_back(']');
        w.key("bursts", bursts);
        w.key("start", number(e.start));
        if (e.stop != kInfinity)
            w.key("stop", number(e.stop));
        w.key("speed", range(e.speed));
        // Infinite ends are written as TOML's inf; both infinite is the default, left out.
        if (e.lifetime.min != kInfinity || e.lifetime.max != kInfinity)
            w.key("lifetime", range(e.lifetime));
        w.key("mass", range(e.mass));
        w.key("charge", range(e.charge));
        // A continuous emitter ignores parent, count and inherit_velocity: they are left out,
        // so a written continuous emitter gives no "has no effect" warnings.
        if (e.trigger != EmitterTrigger::Continuous) {
            w.key("trigger", quoted(kTriggerNames[static_cast<int>(e.trigger)]));
            if (e.parent)
                w.key("parent", std::to_string(e.parent->value));
            w.key("count", std::to_string(e.count));
            w.key("inherit_velocity", number(e.inherit_velocity));
        }
        if (!e.path.empty()) {
            std::string path(1, '[');
            for (std::size_t i = 0; i < e.path.size(); ++i) {
                const PathKey& k = e.path[i];
                if (i > 0)
                    path.append(", ");
                path.append(list({number(k.time), number(k.position.x), number(k.position.y),
                                  number(k.position.z)}));
            }
            path.push_back(']');
            w.key("path", path);
        }
        if (i < scene.look.emitters.size()) {
            const EmitterLook& look = scene.look.emitters[i];
            w.key("tint", color(look.tint));
            w.key("size_scale", number(look.size));
        }
    }

    const CameraDesc& c = scene.camera;
    w.table("[camera]");
    w.key("position", vec(c.position));
    w.key("target", vec(c.target));
    w.key("up", vec(c.up));
    w.key("fov", number(c.fov));
    w.key("orbit", number(c.orbit));
    w.key("near", number(c.near));
    w.key("far", number(c.far));

    const RenderDesc& r = scene.look;
    w.table("[render]");
    w.key("background", color(r.background));
    w.key("blend", quoted(r.blend == BlendMode::Additive ? "additive" : "alpha"));
    w.key("particle_size", list({number(r.size_start), number(r.size_end)}));
    w.key("color_by", quoted(r.color_by == ColorBy::Age ? "age" : "speed"));
    std::string gradient(1, '[');
    for (std::size_t i = 0; i < r.gradient.size(); ++i) {
        const ColorStop& stop = r.gradient[i];
        if (i > 0)
            gradient.append(", ");
        gradient.append(list({number(stop.t), number(stop.color.r), number(stop.color.g),
                              number(stop.color.b), number(stop.color.a)}));
    }
    gradient.push_back(']');
    w.key("gradient", gradient);
    w.key("plane_color", color(r.plane_color));
    w.key("plane_size", number(r.plane_size));
    w.key("grid_spacing", number(r.grid_spacing));
    w.key("spring_color", color(r.spring_color));
    if (r.trail > 0.0)  // absent means none: scenes without a trail write what they always did
        w.key("trail", number(r.trail));
    if (!r.texture.empty()) {
        // Absolute: the written file may be read from another directory. A texture held in
        // memory (LoadOptions::files) keeps its name, which only those files resolve.
        const std::string path =
            r.texture_bytes.empty() ? std::filesystem::absolute(r.texture).string() : r.texture;
        w.key("texture", quoted(std::string_view(path)));  // not ADL's std::quoted
        w.key("flipbook",
              list({number(double(r.flipbook_columns)), number(double(r.flipbook_rows))}));
    }
    return w.take();
}

}  // namespace gust::scene
