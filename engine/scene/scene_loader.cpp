// The scene loader: TOML (toml++) -> SceneDesc, every key checked and located.
//
// Design note. Solution 1 was to map the TOML tree onto the descriptions with a generic
// reflection table (key -> member pointer). It reads shorter, but the checks that make errors
// useful (per-shape keys, keys of another force type, warnings) end up as special cases beside
// it. Solution 2, used here: one function per table, each listing its keys once and reading
// them with TableReader, whose reads check type and shape at the value's own location.
// [[forces]] and [[colliders]] are the exception that Solution 1 suits: their kinds differ only
// in their fields, which their schemas list (gust/schema.h) with no special case beside them, so
// one function (read_kind) reads every kind from its schema and a new kind needs no code here.
//
// The values of the physics tables are not checked here: gust::validate checks the WorldDesc
// (finite numbers, bounds, non-zero vectors, indices in range, ...) and each of its errors,
// named by a field path ("springs[2].b"), is reported at the place SceneSource recorded for
// that path, so a file and a description filled in code keep the same rules. The camera and
// the look are not physics and are checked here. Parsing goes on after an error, so one run
// reports all of a file's mistakes, in file order.
#include "gust/scene_loader.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <set>
#include <span>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>

#include "engine/scene/closest_match.h"
#include "engine/scene/stiff_spring_check.h"
#include "engine/scene/toml.h"
#include "engine/scene/toml_reader.h"
#include "gust/world.h"

namespace gust::scene {
namespace {

using namespace std::string_view_literals;

constexpr std::uint64_t kMaxU32 = 0xffffffffu;
constexpr double kDegree = std::numbers::pi / 180.0;

constexpr std::array kTopLevelKeys = {"simulation"sv, "particles"sv, "springs"sv,    "forces"sv,
                                      "planes"sv,     "colliders"sv, "collisions"sv, "emitters"sv,
                                      "camera"sv,     "render"sv};
constexpr std::array kSimulationKeys = {
    "dt"sv,          "integrator"sv,       "seed"sv,          "max_particles"sv,
    "duration"sv,    "contact_distance"sv, "contact_speed"sv, "cg_max_iterations"sv,
    "cg_tolerance"sv};
constexpr std::array kParticleKeys = {"position"sv, "velocity"sv, "mass"sv,
                                      "charge"sv,   "pinned"sv,   "radius"sv};
constexpr std::array kSpringKeys = {"a"sv, "b"sv, "stiffness"sv, "damping"sv, "rest_length"sv};
constexpr std::array kPlaneKeys = {"point"sv, "normal"sv, "restitution"sv, "friction"sv};
constexpr std::array kCollisionsKeys = {"radius"sv, "restitution"sv, "friction"sv};
constexpr std::array kEmitterKeys = {
    "shape"sv, "position"sv, "direction"sv, "radius"sv, "half_extents"sv, "spread"sv,
    "rate"sv,  "bursts"sv,   "start"sv,     "stop"sv,   "speed"sv,        "lifetime"sv,
    "mass"sv,  "charge"sv,   "trigger"sv,   "parent"sv, "count"sv,        "inherit_velocity"sv,
    "path"sv,  "tint"sv,     "size_scale"sv};
constexpr std::array kBurstKeys = {"time"sv, "count"sv};
constexpr std::array kCameraKeys = {"position"sv, "target"sv, "up"sv, "fov"sv,
                                    "orbit"sv,    "near"sv,   "far"sv};
constexpr std::array kRenderKeys = {"background"sv, "blend"sv,        "particle_size"sv,
                                    "color_by"sv,   "gradient"sv,     "plane_color"sv,
                                    "plane_size"sv, "grid_spacing"sv, "spring_color"sv,
                                    "trail"sv,      "texture"sv,      "flipbook"sv};

// Force and collider types, in the order of their variant: each kind's schema names its type
// and its keys (gust/world_desc.h, gust/colliders.h), so a new kind needs nothing here.
template <typename Variant>
constexpr auto kind_types() {
    return []<std::size_t... I>(std::index_sequence<I...>) {
        return std::array<std::string_view, sizeof...(I)>{
            schema_of<std::variant_alternative_t<I, Variant>>::type...};
    }
    (std::make_index_sequence<std::variant_size_v<Variant>>{});
}
constexpr auto kForceTypes = kind_types<ForceDesc>();
constexpr auto kColliderTypes = kind_types<ColliderDesc>();

/// "type", then the keys of a kind's schema, in order.
template <typename Desc>
constexpr auto schema_keys() {
    return std::apply(
        [](const auto&... spec) {
            return std::array<std::string_view, 1 + sizeof...(spec)>{"type"sv, spec.key...};
        },
        schema_of<Desc>::fields);
}

// Emitter shapes, in the order of EmitterShape.
constexpr std::array kShapeNames = {"point"sv, "sphere"sv, "sphere_surface"sv,
                                    "disc"sv,  "cone"sv,   "box"sv};
// Emitter triggers, in the order of EmitterTrigger.
constexpr std::array kTriggerNames = {"continuous"sv, "death"sv, "impact"sv};
constexpr std::array kBlendNames = {"additive"sv, "alpha"sv};
constexpr std::array kColorByNames = {"age"sv, "speed"sv};

/// toml++ says "Error while parsing key-value pair: cannot redefine existing integer 'dt'";
/// we say "duplicate key: cannot redefine existing integer 'dt'" or "syntax error in
/// key-value pair: ...".
std::string syntax_message(std::string_view description) {
    constexpr std::string_view kPrefix = "Error while parsing ";
    std::string_view what;
    std::string_view rest = description;
    if (description.starts_with(kPrefix)) {
        const std::size_t colon = description.find(": ");
        if (colon != std::string_view::npos) {
            what = description.substr(kPrefix.size(), colon - kPrefix.size());
            rest = description.substr(colon + 2);
        }
    }
    if (rest.find("cannot redefine existing") != std::string_view::npos) {
        return "duplicate key or table: " + std::string(rest);
    }
    if (what.empty())
        return "syntax error: " + std::string(rest);
    return "syntax error in " + std::string(what) + ": " + std::string(rest);
}

class SceneParser {
public:
    SceneParser(DiagnosticSink& sink, SceneDesc& scene, const LoadOptions& options)
        : sink_(sink), scene_(scene), options_(options) {}

    void parse(const toml::table& root) {
        check_top_level(root);
        if (const toml::table* t = section_table(root, "simulation"))
            parse_simulation(*t);
        apply_overrides();
        for (const toml::table* t : section_array(root, "particles"))
            parse_particle(*t);
        for (const toml::table* t : section_array(root, "springs"))
            parse_spring(*t);
        for (const toml::table* t : section_array(root, "forces"))
            parse_force(*t);
        for (const toml::table* t : section_array(root, "planes"))
            parse_plane(*t);
        for (const toml::table* t : section_array(root, "colliders"))
            parse_collider(*t);
        if (const toml::table* t = section_table(root, "collisions"))
            parse_collisions(*t);
        for (const toml::table* t : section_array(root, "emitters"))
            parse_emitter(*t);
        if (const toml::table* t = section_table(root, "camera"))
            parse_camera(*t);
        if (const toml::table* t = section_table(root, "render"))
            parse_render(*t);
        check_whole_scene();
    }

private:
    WorldDesc& world() { return scene_.world; }

    /// A reader of a physics table: types and shapes only (values are validate()'s), failures
    /// recorded under `path` ("particles[3]").
    TableReader physics_reader(const toml::table& table, std::string name,
                               std::span<const std::string_view> keys, TableSource* source,
                               std::string path) {
        TableReader r(sink_, table, std::move(name), keys, source, TableReader::Values::Raw);
        r.track_failures(&failed_, std::move(path));
        return r;
    }

    static std::string item_path(const char* section, std::size_t index) {
        return std::string(section) + "[" + std::to_string(index) + "]";
    }

    // --- Top level --------------------------------------------------------------------------

    void check_top_level(const toml::table& root) {
        for (auto&& [key, value] : root) {
            const std::string_view name = key.str();
            if (std::find(kTopLevelKeys.begin(), kTopLevelKeys.end(), name) !=
                kTopLevelKeys.end()) {
                continue;
            }
            std::string message = "unknown top-level key '" + std::string(name) + "'";
            if (auto hint = closest_match(name, kTopLevelKeys)) {
                message += "; did you mean '" + std::string(*hint) + "'?";
            } else if (const char* home = section_of(name)) {
                message += "; did you mean to put it in " + std::string(home) + "?";
            } else {
                message += " (valid: " + quoted_list(kTopLevelKeys) + ")";
            }
            sink_.error(location_of(key.source()), std::move(message));
        }
    }

    static const char* section_of(std::string_view key) {
        auto in = [key](auto& list) {
            return std::find(list.begin(), list.end(), key) != list.end();
        };
        if (in(kSimulationKeys))
            return "[simulation]";
        if (in(kCameraKeys))
            return "[camera]";
        if (in(kRenderKeys))
            return "[render]";
        return nullptr;
    }

    /// The [name] table, or null when absent or not a table (reported).
    const toml::table* section_table(const toml::table& root, std::string_view name) {
        const toml::node* node = root.get(name);
        if (node == nullptr)
            return nullptr;
        if (const toml::table* t = node->as_table())
            return t;
        std::string message =
            "'" + std::string(name) + "' must be a table: write [" + std::string(name) + "]";
        if (node->is_array()) {
            message += ", not [[" + std::string(name) + "]]";
        } else {
            message += ", got " + describe_type(*node);
        }
        sink_.error(location_of(node->source()), std::move(message));
        return nullptr;
    }

    /// The tables of [[name]], in file order; empty when absent or malformed (reported).
    std::vector<const toml::table*> section_array(const toml::table& root, std::string_view name) {
        std::vector<const toml::table*> tables;
        const toml::node* node = root.get(name);
        if (node == nullptr)
            return tables;
        const toml::array* array = node->as_array();
        if (array == nullptr) {
            std::string message = "'" + std::string(name) +
                                  "' must be an array of tables: write [[" + std::string(name) +
                                  "]]";
            if (node->is_table()) {
                message += ", not [" + std::string(name) + "]";
            } else {
                message += ", got " + describe_type(*node);
            }
            sink_.error(location_of(node->source()), std::move(message));
            return tables;
        }
        for (const toml::node& element : *array) {
            if (const toml::table* t = element.as_table()) {
                tables.push_back(t);
            } else {
                sink_.error(location_of(element.source()), "each element of '" + std::string(name) +
                                                               "' must be a table, got " +
                                                               describe_type(element));
            }
        }
        return tables;
    }

    // --- [simulation] -----------------------------------------------------------------------

    void parse_simulation(const toml::table& table) {
        TableReader r = physics_reader(table, "[simulation]", kSimulationKeys,
                                       &scene_.source.simulation, "settings");
        WorldSettings& s = world().settings;
        r.number("dt", s.dt);
        std::size_t integrator = 0;
        if (r.choice("integrator", integrator_names(), integrator)) {
            s.integrator = *parse_integrator(integrator_names()[integrator]);
        }
        std::uint64_t seed = 0;
        if (r.integer("seed", seed, 0, std::numeric_limits<std::uint64_t>::max()))
            s.seed = seed;
        std::uint64_t max_particles = 0;
        if (r.integer("max_particles", max_particles, 0, kMaxU32)) {
            s.max_particles = static_cast<std::uint32_t>(max_particles);
        }
        // Not physics: how long `gust simulate` runs, checked here.
        double duration = 0.0;
        if (r.number("duration", duration) && r.check("duration", duration, kPositive)) {
            scene_.duration = duration;
            duration_at_ = r.value_location("duration");
        }
        r.number("contact_distance", s.contact_distance);
        r.number("contact_speed", s.contact_speed);
        std::uint64_t iterations = 0;
        if (r.integer("cg_max_iterations", iterations, 0,
                      std::uint64_t(std::numeric_limits<int>::max()))) {
            s.cg_max_iterations = static_cast<int>(iterations);
        }
        r.number("cg_tolerance", s.cg_tolerance);
    }

    void apply_overrides() {
        WorldSettings& s = world().settings;
        if (options_.dt)
            s.dt = *options_.dt;
        if (options_.integrator)
            s.integrator = *options_.integrator;
        if (options_.seed)
            s.seed = *options_.seed;
        if (options_.threads)
            s.threads = *options_.threads;
        // The duration in steps of the dt that will run (an invalid dt is validate()'s error).
        const double dt = s.dt;
        if (duration_at_ && dt > 0.0 && std::isfinite(dt) && !steps_covering(scene_.duration, dt)) {
            sink_.error(*duration_at_,
                        "'duration' = " + format_number(scene_.duration) +
                            " s is more than 2^53 steps of dt = " + format_number(dt) + " s");
        }
    }

    // --- [[particles]] ----------------------------------------------------------------------

    void parse_particle(const toml::table& table) {
        const std::string path = item_path("particles", world().particles.size());
        TableSource& source = scene_.source.particles.emplace_back();
        ParticleDesc& p = world().particles.emplace_back();
        TableReader r = physics_reader(table, "[[particles]]", kParticleKeys, &source, path);
        if (r.require("position"))
            r.vec3("position", p.position);
        r.vec3("velocity", p.velocity);
        r.number("mass", p.mass);
        r.number("charge", p.charge);
        r.boolean("pinned", p.pinned);
        r.number("radius", p.radius);
        if (p.pinned && p.velocity != Vec3d{}) {
            sink_.warning(r.value_location("velocity"),
                          "'velocity' has no effect on a pinned particle (it never moves)");
        }
    }

    // --- [[springs]] ------------------------------------------------------------------------

    void parse_spring(const toml::table& table) {
        const std::string path = item_path("springs", world().springs.size());
        TableSource& source = scene_.source.springs.emplace_back();
        SpringDesc& s = world().springs.emplace_back();
        TableReader r = physics_reader(table, "[[springs]]", kSpringKeys, &source, path);
        const bool has_a = r.require("a") && index(r, "a", s.a);
        const bool has_b = r.require("b") && index(r, "b", s.b);
        if (r.require("stiffness"))
            r.number("stiffness", s.stiffness);
        r.number("damping", s.damping);
        r.number("rest_length", s.rest_length);
        const std::size_t n = world().particles.size();
        if (has_a && has_b && s.a != s.b && s.a < n && s.b < n) {
            const ParticleDesc& pa = world().particles[s.a];
            const ParticleDesc& pb = world().particles[s.b];
            if (pa.pinned && pb.pinned) {
                sink_.warning(r.table_location(), "this spring joins two pinned particles (" +
                                                      std::to_string(s.a) + " and " +
                                                      std::to_string(s.b) + "): it does nothing");
            }
        }
    }

    /// An index into another list (a spring's particle, an emitter's parent): an integer that
    /// fits the 32-bit field; whether it is in range is validate()'s rule.
    static bool index(TableReader& r, std::string_view key, std::uint32_t& out) {
        std::uint64_t value = 0;
        if (!r.integer(key, value, 0, kMaxU32))
            return false;
        out = static_cast<std::uint32_t>(value);
        return true;
    }

    // --- [[forces]] -------------------------------------------------------------------------

    /// As a collider: its `type` picks the kind, whose schema lists its keys (check_force
    /// checks the values).
    void parse_force(const toml::table& table) {
        const std::string path = item_path("forces", world().forces.size());
        TableSource& source = scene_.source.forces.emplace_back();
        // A placeholder keeps forces[i] and source.forces[i] parallel when the type is bad.
        ForceDesc& force = world().forces.emplace_back(GravityDesc{});
        std::size_t type = 0;
        if (!read_type(table, "[[forces]]", "force", kForceTypes, type)) {
            record_source(table, source);
            return;
        }
        for_each_force_kind([&]<typename Desc>() {
            if (kind_index<Desc, ForceDesc>() == type)
                force = read_kind<Desc>(table, "[[forces]]", source, path);
        });
    }

    /// The `type` of a [[forces]] or [[colliders]] table (`section`), one of `types`: when it
    /// is missing, not a string or unknown, a located error lists the valid ones (with a "did
    /// you mean" hint for a near miss) and this returns false.
    bool read_type(const toml::table& table, std::string_view section, std::string_view noun,
                   std::span<const std::string_view> types, std::size_t& type) {
        const toml::node* node = table.get("type");
        if (node == nullptr) {
            sink_.error(location_of(table.source()),
                        "missing required key 'type' in " + std::string(section) +
                            " (valid types: " + quoted_list(types) + ")");
            return false;
        }
        const auto* text = node->as_string();
        if (text == nullptr) {
            sink_.error(location_of(node->source()), "'type' must be a string, one of " +
                                                         quoted_list(types) + ", got " +
                                                         describe_type(*node));
            return false;
        }
        const std::string_view name = text->get();
        for (std::size_t i = 0; i < types.size(); ++i) {
            if (types[i] == name) {
                type = i;
                return true;
            }
        }
        std::string message = "unknown " + std::string(noun) + " type '" + std::string(name) + "'";
        if (auto hint = closest_match(name, types)) {
            message += "; did you mean '" + std::string(*hint) + "'?";
        }
        sink_.error(location_of(node->source()),
                    message + " (valid types: " + quoted_list(types) + ")");
        return false;
    }

    // --- [[planes]] -------------------------------------------------------------------------

    void parse_plane(const toml::table& table) {
        const std::string path = item_path("planes", world().planes.size());
        TableSource& source = scene_.source.planes.emplace_back();
        PlaneDesc& p = world().planes.emplace_back();
        TableReader r = physics_reader(table, "[[planes]]", kPlaneKeys, &source, path);
        r.vec3("point", p.point);
        if (r.require("normal"))
            r.vec3("normal", p.normal);
        r.number("restitution", p.restitution);
        r.number("friction", p.friction);
    }

    // --- [collisions] -----------------------------------------------------------------------

    void parse_collisions(const toml::table& table) {
        CollisionsDesc& c = world().collisions.emplace();
        TableReader r = physics_reader(table, "[collisions]", kCollisionsKeys,
                                       &scene_.source.collisions, "collisions");
        r.number("radius", c.radius);
        r.number("restitution", c.restitution);
        r.number("friction", c.friction);
    }

    // --- [[colliders]] ----------------------------------------------------------------------

    /// Its `type` picks the kind; the kind's schema lists its keys, which of them are required,
    /// and the type of each value, which picks the read. Values are validate()'s
    /// (check_collider).
    void parse_collider(const toml::table& table) {
        const std::string path = item_path("colliders", world().colliders.size());
        TableSource& source = scene_.source.colliders.emplace_back();
        // A placeholder (a default sphere, which validates) keeps colliders[i] and
        // source.colliders[i] parallel when the type is bad.
        ColliderDesc& collider = world().colliders.emplace_back();
        std::size_t type = 0;
        if (!read_type(table, "[[colliders]]", "collider", kColliderTypes, type)) {
            record_source(table, source);
            return;
        }
        for_each_collider_kind([&]<typename Desc>() {
            if (collider_kind_index<Desc>() == type)
                collider = read_kind<Desc>(table, "[[colliders]]", source, path);
        });
    }

    /// A force or collider of kind Desc, from the table of `section` that gave its type: its
    /// schema's keys, each read by the type of its value, the required ones required.
    template <typename Desc>
    Desc read_kind(const toml::table& table, std::string_view section, TableSource& source,
                   const std::string& path) {
        static constexpr auto kKeys = schema_keys<Desc>();
        const std::string type(schema_of<Desc>::type);
        TableReader r = physics_reader(table, std::string(section) + " of type '" + type + "'",
                                       kKeys, &source, path);
        const std::string side = std::to_string(detail::kMaxHeightfieldSide);
        const std::string limit = "a " + type + " has at most " + side + " x " + side + " samples";
        Desc d;
        for_each_field(d, [&](const auto& spec, auto& value) {
            if (spec.required && !r.require(spec.key))
                return;
            if constexpr (std::is_same_v<std::decay_t<decltype(value)>, Grid>)
                r.number_grid(spec.key, detail::kMaxHeightfieldSide, limit, value);
            else
                read_field(r, spec.key, value);
        });
        return d;
    }

    using Grid = std::vector<std::vector<double>>;
    static void read_field(TableReader& r, std::string_view key, double& out) {
        r.number(key, out);
    }
    static void read_field(TableReader& r, std::string_view key, bool& out) { r.boolean(key, out); }
    static void read_field(TableReader& r, std::string_view key, std::uint32_t& out) {
        std::uint64_t value = 0;
        if (r.integer(key, value, 0, kMaxU32))
            out = std::uint32_t(value);
    }
    static void read_field(TableReader& r, std::string_view key, Vec3d& out) { r.vec3(key, out); }
    static void read_field(TableReader& r, std::string_view key, std::array<double, 2>& out) {
        r.number_array(key, out);
    }

    // --- [[emitters]] -----------------------------------------------------------------------

    void parse_emitter(const toml::table& table) {
        const std::string path = item_path("emitters", world().emitters.size());
        TableSource& source = scene_.source.emitters.emplace_back();
        EmitterDesc& e = world().emitters.emplace_back();
        TableReader r = physics_reader(table, "[[emitters]]", kEmitterKeys, &source, path);
        std::size_t shape = 0;
        if (r.choice("shape", kShapeNames, shape, "emitter shape")) {
            e.shape = static_cast<EmitterShape>(shape);
        }
        r.vec3("position", e.position);
        r.vec3("direction", e.direction);
        r.number("radius", e.radius);
        r.vec3("half_extents", e.half_extents);
        double spread_degrees = 0.0;
        if (r.number("spread", spread_degrees))
            e.spread = spread_degrees * kDegree;
        r.number("rate", e.rate);
        if (const toml::array* bursts = r.table_array("bursts")) {
            for (const toml::node& node : *bursts) {
                TableReader b =
                    physics_reader(*node.as_table(), "a burst of [[emitters]]", kBurstKeys, nullptr,
                                   path + ".bursts[" + std::to_string(e.bursts.size()) + "]");
                Burst burst;
                if (b.require("time"))
                    b.number("time", burst.time);
                std::uint64_t count = 0;
                if (b.require("count") && b.integer("count", count, 0, kMaxU32)) {
                    burst.count = static_cast<std::uint32_t>(count);
                }
                e.bursts.push_back(burst);
            }
        }
        r.number("start", e.start);
        r.number("stop", e.stop);
        r.range("speed", e.speed, kAnyNumber);
        r.range("lifetime", e.lifetime, kAnyNumber);
        r.range("mass", e.mass, kAnyNumber);
        r.range("charge", e.charge, kAnyNumber);
        std::size_t trigger = 0;
        if (r.choice("trigger", kTriggerNames, trigger, "emitter trigger")) {
            e.trigger = static_cast<EmitterTrigger>(trigger);
        }
        std::uint32_t parent = 0;
        if (index(r, "parent", parent))
            e.parent = EmitterId{parent};
        std::uint64_t count = 0;
        if (r.integer("count", count, 0, kMaxU32))
            e.count = static_cast<std::uint32_t>(count);
        r.number("inherit_velocity", e.inherit_velocity);
        constexpr std::array kPathColumns{kAnyNumber, kAnyNumber, kAnyNumber, kAnyNumber};
        std::vector<std::vector<double>> keys;
        if (r.number_rows("path", kPathColumns, "[t, x, y, z]", keys)) {
            for (const auto& k : keys)
                e.path.push_back(PathKey{k[0], Vec3d{k[1], k[2], k[3]}});
        }
        // How its particles are drawn: the renderer's, not the physics'.
        EmitterLook& look = scene_.look.emitters.emplace_back();
        r.color("tint", look.tint);
        if (r.number("size_scale", look.size))
            r.check("size_scale", look.size, kPositive);

        const bool uses_radius = e.shape == EmitterShape::Sphere ||
                                 e.shape == EmitterShape::SphereSurface ||
                                 e.shape == EmitterShape::Disc;
        const std::string shape_name(kShapeNames[static_cast<std::size_t>(e.shape)]);
        if (r.has("radius") && !uses_radius) {
            sink_.warning(r.key_location("radius"),
                          "'radius' has no effect on a '" + shape_name +
                              "' emitter (it is for 'sphere', 'sphere_surface' and 'disc')");
        }
        if (r.has("half_extents") && e.shape != EmitterShape::Box) {
            sink_.warning(
                r.key_location("half_extents"),
                "'half_extents' has no effect on a '" + shape_name + "' emitter (it is for 'box')");
        }
        if (e.trigger == EmitterTrigger::Continuous) {
            for (const std::string_view key : {"parent"sv, "count"sv, "inherit_velocity"sv}) {
                if (r.has(key)) {
                    sink_.warning(r.key_location(key),
                                  "'" + std::string(key) +
                                      "' has no effect on a continuous emitter (it is for "
                                      "trigger 'death' and 'impact')");
                }
            }
            if (e.rate == 0.0 && e.bursts.empty()) {
                sink_.warning(r.table_location(),
                              "this emitter emits nothing: give it a 'rate' > 0 or 'bursts'");
            }
        }
    }

    // --- [camera] ---------------------------------------------------------------------------

    void parse_camera(const toml::table& table) {
        CameraDesc& c = scene_.camera;
        TableReader r(sink_, table, "[camera]", kCameraKeys, &scene_.source.camera);
        const bool eye = r.vec3("position", c.position) || !r.has("position");
        const bool target = r.vec3("target", c.target) || !r.has("target");
        const bool up = r.vec3("up", c.up, true) || !r.has("up");
        r.number("fov", c.fov, Bound{0.0, 180.0, true, true});
        r.number("orbit", c.orbit);
        const bool near = r.number("near", c.near, kPositive) || !r.has("near");
        const bool far = r.number("far", c.far, kPositive) || !r.has("far");
        if (eye && target && c.position == c.target) {
            sink_.error(r.value_location(r.has("target") ? "target" : "position"),
                        "the camera's 'target' must differ from its 'position'");
        } else if (eye && target && up) {
            const Vec3d view = c.target - c.position;
            const double sine = length(cross(view, c.up)) / (length(view) * length(c.up));
            if (sine < 1e-9) {
                sink_.error(r.value_location(r.has("up") ? "up" : "target"),
                            "the camera's 'up' must not be parallel to the view direction "
                            "(target - position)");
            }
        }
        if (near && far && !(c.far > c.near)) {
            sink_.error(
                r.value_location(r.has("far") ? "far" : "near"),
                "'far' = " + format_number(c.far) + " must be > 'near' = " + format_number(c.near));
        }
    }

    // --- [render] ---------------------------------------------------------------------------

    void parse_render(const toml::table& table) {
        RenderDesc& look = scene_.look;
        TableReader r(sink_, table, "[render]", kRenderKeys, &scene_.source.render);
        r.color("background", look.background);
        std::size_t blend = 0;
        if (r.choice("blend", kBlendNames, blend, "blend mode")) {
            look.blend = static_cast<BlendMode>(blend);
        }
        r.pair("particle_size", look.size_start, look.size_end, kPositive, "[start, end]");
        std::size_t color_by = 0;
        if (r.choice("color_by", kColorByNames, color_by)) {
            look.color_by = static_cast<ColorBy>(color_by);
        }
        const Bound t_bound = look.color_by == ColorBy::Age ? kUnitInterval : kNonNegative;
        const std::array columns{t_bound, kUnitInterval, kUnitInterval, kUnitInterval,
                                 kUnitInterval};
        std::vector<std::vector<double>> rows;
        if (r.number_rows("gradient", columns, "[t, r, g, b, a]", rows)) {
            std::vector<ColorStop> stops;
            bool ordered = true;
            for (std::size_t i = 0; i < rows.size(); ++i) {
                const auto& row = rows[i];
                if (i > 0 && row[0] < stops.back().t) {
                    const toml::node& node = *r.get("gradient")->as_array()->get(i);
                    sink_.error(location_of(node.source()),
                                "the stops of 'gradient' must be in order of t: t = " +
                                    format_number(row[0]) +
                                    " comes after t = " + format_number(stops.back().t));
                    ordered = false;
                    break;
                }
                stops.push_back(ColorStop{row[0], Rgba{row[1], row[2], row[3], row[4]}});
            }
            if (ordered)
                look.gradient = std::move(stops);
        }
        r.color("plane_color", look.plane_color);
        r.number("plane_size", look.plane_size, kNonNegative);
        r.number("grid_spacing", look.grid_spacing, kNonNegative);
        r.color("spring_color", look.spring_color);
        r.number("trail", look.trail, Bound{0.0, kMaxTrailSeconds, false, false});
        if (r.string("texture", look.texture))
            check_texture(r, look);
        std::array<double, 2> flipbook{1.0, 1.0};
        const Bound side{1.0, double(kMaxFlipbookSide), false, false};
        if (r.number_array("flipbook", flipbook, side)) {
            const toml::array& elements = *r.get("flipbook")->as_array();
            bool whole = true;
            for (std::size_t i = 0; i < 2 && whole; ++i) {
                if (flipbook[i] != std::floor(flipbook[i])) {
                    sink_.error(location_of(elements.get(i)->source()),
                                "'flipbook[" + std::to_string(i) +
                                    "]' must be a whole number of frames, got " +
                                    format_number(flipbook[i]));
                    whole = false;
                }
            }
            if (whole && !r.has("texture")) {
                sink_.error(r.key_location("flipbook"),
                            "'flipbook' needs a 'texture' to cut into frames");
            } else if (whole) {
                look.flipbook_columns = std::uint32_t(flipbook[0]);
                look.flipbook_rows = std::uint32_t(flipbook[1]);
            }
        }
    }

    /// Finds the texture and checks that it starts with the PNG signature: in
    /// LoadOptions::files when the load has them (a demo's), else on the disk, a relative path
    /// from the scene file's directory. Decoding it is the renderer's (gust run), which reports
    /// a damaged PNG at the same place.
    void check_texture(TableReader& r, RenderDesc& look) {
        std::span<const std::uint8_t> head;
        std::uint8_t read[8] = {};
        if (options_.files) {
            const std::span<const SceneFile> files = *options_.files;
            const auto file = std::find_if(files.begin(), files.end(), [&](const SceneFile& f) {
                return f.path == look.texture;
            });
            if (file == files.end()) {
                std::string names;
                for (const SceneFile& f : files)
                    names += (names.empty() ? "" : ", ") + std::string(f.path);
                sink_.error(r.value_location("texture"),
                            "no texture '" + look.texture + "' among this scene's files (" +
                                (names.empty() ? "none" : names) + ")");
                return;
            }
            look.texture_bytes = file->bytes;
            head = file->bytes.first(std::min(file->bytes.size(), sizeof read));
        } else {
            const std::filesystem::path written(look.texture);
            if (written.is_relative()) {
                look.texture =
                    (std::filesystem::path(scene_.source.path).parent_path() / written).string();
            }
            std::FILE* file = std::fopen(look.texture.c_str(), "rb");
            if (file == nullptr) {
                sink_.error(r.value_location("texture"),
                            "cannot open texture '" + look.texture + "': " + std::strerror(errno));
                return;
            }
            head = std::span(read, std::fread(read, 1, sizeof read, file));
            std::fclose(file);
        }
        constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
        if (!std::equal(head.begin(), head.end(), std::begin(kSignature), std::end(kSignature))) {
            sink_.error(r.value_location("texture"),
                        "texture '" + look.texture +
                            "' is not a PNG file (it does not start with the "
                            "PNG signature)");
        }
    }

    // --- Checks across tables ---------------------------------------------------------------

    void check_whole_scene() {
        const WorldDesc& w = world();
        const SceneSource& src = scene_.source;
        for (const DescError& e : validate(w)) {
            if (!stands_for_a_failed_value(e.path))
                sink_.error(locate(e.path), e.message);
        }
        const std::uint32_t max_particles = w.settings.max_particles;
        for (std::size_t i = 0; i < w.emitters.size(); ++i) {
            const EmitterDesc& e = w.emitters[i];
            if (max_particles == 0 && e.rate > 0.0 && e.stop == kInfinity &&
                e.lifetime.max == kInfinity) {
                sink_.warning(src.emitters[i].key("rate"),
                              "this emitter never stops and its particles never die, so it "
                              "will fill the default capacity and then drop spawns: give it a "
                              "'stop' time or a 'lifetime', or set [simulation] max_particles");
            }
        }
        const bool magnetic = std::any_of(w.forces.begin(), w.forces.end(), [](const auto& f) {
            return std::holds_alternative<MagneticDesc>(f);
        });
        if (!magnetic && !sink_.has_errors()) {
            for (std::size_t i = 0; i < w.particles.size(); ++i) {
                if (w.particles[i].charge != 0.0) {
                    sink_.warning(src.particles[i].key("charge"),
                                  "'charge' has no effect: the scene has no magnetic force");
                    break;
                }
            }
            for (std::size_t i = 0; i < w.emitters.size(); ++i) {
                const Range& q = w.emitters[i].charge;
                if (q.min != 0.0 || q.max != 0.0) {
                    sink_.warning(src.emitters[i].key("charge"),
                                  "'charge' has no effect: the scene has no magnetic force");
                    break;
                }
            }
        }
        if (w.particles.empty() && w.emitters.empty() && !sink_.has_errors()) {
            sink_.warning(Location{1, 1}, "the scene has no [[particles]] and no [[emitters]]");
        }
    }

    // --- From validate()'s paths back to the file ------------------------------------------

    /// "emitters[0].bursts[2].time" -> section "emitters", item 0, key "bursts", element 2 (the
    /// rest is not located more finely than its element); "colliders[1].heights[3][2]" ->
    /// section "colliders", item 1, key "heights", element 3, column 2.
    struct FieldPath {
        std::string section;
        std::optional<std::size_t> item;
        std::string key;
        std::optional<std::size_t> element;
        std::optional<std::size_t> column;
    };

    static FieldPath split(std::string_view path) {
        FieldPath f;
        std::size_t i = 0;
        auto name = [&] {
            const std::size_t end = std::min(path.find_first_of(".[", i), path.size());
            std::string text(path.substr(i, end - i));
            i = end;
            return text;
        };
        auto subscript = [&]() -> std::optional<std::size_t> {
            if (i >= path.size() || path[i] != '[')
                return std::nullopt;
            const std::size_t close = path.find(']', i);
            if (close == std::string_view::npos)
                return std::nullopt;
            const std::size_t value = std::stoul(std::string(path.substr(i + 1, close - i - 1)));
            i = close + 1;
            return value;
        };
        f.section = name();
        f.item = subscript();
        if (i < path.size() && path[i] == '.') {
            ++i;
            f.key = name();
            f.element = subscript();
            if (f.element)
                f.column = subscript();
        }
        return f;
    }

    /// Where the file wrote the field at `path`: its value, the element of an array value, or
    /// the table when the file left the key out; unknown (printed as 1:1) for a value the
    /// command line replaced.
    Location locate(std::string_view path) const {
        const FieldPath f = split(path);
        const SceneSource& src = scene_.source;
        const TableSource* table = nullptr;
        if (f.section == "settings") {
            if ((f.key == "dt" && options_.dt) || (f.key == "integrator" && options_.integrator) ||
                (f.key == "seed" && options_.seed)) {
                return Location{};
            }
            table = &src.simulation;
        } else if (f.section == "collisions") {
            table = &src.collisions;
        } else if (f.item) {
            const std::vector<TableSource>* list = f.section == "particles"   ? &src.particles
                                                   : f.section == "springs"   ? &src.springs
                                                   : f.section == "forces"    ? &src.forces
                                                   : f.section == "planes"    ? &src.planes
                                                   : f.section == "colliders" ? &src.colliders
                                                   : f.section == "emitters"  ? &src.emitters
                                                                              : nullptr;
            if (list != nullptr && *f.item < list->size())
                table = &(*list)[*f.item];
        }
        if (table == nullptr)
            return Location{};
        if (f.key.empty())
            return table->table;
        if (f.element && f.column)
            return table->element(f.key, *f.element, *f.column);
        return f.element ? table->element(f.key, *f.element) : table->value(f.key);
    }

    /// True when the error is about a value the file gave wrong (a wrong type, a missing
    /// required key): the field then holds its default, the read already reported the file's
    /// mistake, and an error about the default would be noise. A spring's ends depend on more
    /// than their own key: the other end, and the positions of both particles.
    bool stands_for_a_failed_value(const std::string& path) const {
        for (std::size_t i = 0; i <= path.size(); ++i) {
            if ((i == path.size() || path[i] == '.' || path[i] == '[') &&
                failed_.count(path.substr(0, i)) != 0) {
                return true;
            }
        }
        const FieldPath f = split(path);
        if (f.section != "springs" || !f.item || !(f.key.empty() || f.key == "a" || f.key == "b"))
            return false;
        const std::string spring = item_path("springs", *f.item);
        if (failed_.count(spring + ".a") != 0 || failed_.count(spring + ".b") != 0)
            return true;
        if (f.key.empty() && *f.item < scene_.world.springs.size()) {
            const SpringDesc& s = scene_.world.springs[*f.item];
            return failed_.count(item_path("particles", s.a) + ".position") != 0 ||
                   failed_.count(item_path("particles", s.b) + ".position") != 0;
        }
        return false;
    }

    DiagnosticSink& sink_;
    SceneDesc& scene_;
    const LoadOptions& options_;
    std::set<std::string> failed_;         // "particles[2].position": keys whose read failed
    std::optional<Location> duration_at_;  // [simulation] duration's value, when the file gives it
};

}  // namespace

std::optional<std::uint64_t> steps_covering(double duration, double dt) {
    if (!(duration >= 0.0 && dt > 0.0 && std::isfinite(duration) && std::isfinite(dt)))
        return std::nullopt;
    const double n = duration / dt;
    if (!(n <= kMaxDurationSteps))
        return std::nullopt;
    const double nearest = std::round(n);
    if (std::abs(n - nearest) <= 1e-9 * std::max(1.0, nearest))
        return static_cast<std::uint64_t>(nearest);
    return static_cast<std::uint64_t>(std::ceil(n));
}

LoadResult parse_scene(std::string_view text, const std::string& path, const LoadOptions& options) {
    DiagnosticSink sink(path);
    toml::table root;
    try {
        root = parse_toml(text, path);
    } catch (const toml::parse_error& e) {
        sink.error(location_of(e.source()), syntax_message(e.description()));
        return LoadResult{std::nullopt, sink.take_errors()};
    }
    SceneDesc scene;
    scene.source.path = path;
    SceneParser(sink, scene, options).parse(root);
    if (sink.has_errors())
        return LoadResult{std::nullopt, sink.take_errors()};
    if (auto stiff = check_spring_stiffness(scene)) {
        sink.warning(stiff->location, std::move(stiff->message));
    }
    scene.warnings = sink.take_warnings();
    return LoadResult{std::move(scene), {}};
}

LoadResult load_scene(const std::string& path, const LoadOptions& options) {
    std::FILE* file = std::fopen(path.c_str(), "rb");
    std::string text;
    int error = 0;
    if (file == nullptr) {
        error = errno;
    } else {
        char buffer[1 << 14];
        std::size_t n = 0;
        while ((n = std::fread(buffer, 1, sizeof buffer, file)) > 0)
            text.append(buffer, n);
        if (std::ferror(file))
            error = errno != 0 ? errno : EIO;
        std::fclose(file);
    }
    if (error != 0) {
        return LoadResult{
            std::nullopt,
            {Diagnostic{Severity::Error, path, Location{1, 1},
                        std::string("cannot read the scene file: ") + std::strerror(error)}}};
    }
    return parse_scene(text, path, options);
}

}  // namespace gust::scene
