// The scene loader: TOML (toml++) -> SceneDesc, every key checked and located.
//
// Design note. Solution 1 was to map the TOML tree onto the descriptions with a generic
// reflection table (key -> member pointer). It reads shorter, but the checks that make errors
// useful (ranges that depend on other keys, per-shape keys, indices into the particle list) end
// up as special cases beside it. Solution 2, used here: one function per table, each listing
// its keys once and reading them with TableReader, whose reads check type, finiteness and
// bounds at the value's own location. Parsing goes on after an error, so one run reports all
// of a file's mistakes, in file order.
#include "engine/scene/scene_loader.h"

#include <toml++/toml.h>
#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>

#include "engine/scene/closest_match.h"
#include "engine/scene/stiff_spring_check.h"
#include "engine/scene/toml_reader.h"

namespace gust::scene {
namespace {

using namespace std::string_view_literals;

constexpr std::uint64_t kMaxU32 = 0xffffffffu;
constexpr double kDegree = std::numbers::pi / 180.0;

constexpr std::array kTopLevelKeys = {"simulation"sv, "particles"sv, "springs"sv, "forces"sv,
                                      "planes"sv,     "emitters"sv,  "camera"sv,  "render"sv};
constexpr std::array kSimulationKeys = {
    "dt"sv,          "integrator"sv,       "seed"sv,          "max_particles"sv,
    "duration"sv,    "contact_distance"sv, "contact_speed"sv, "cg_max_iterations"sv,
    "cg_tolerance"sv};
constexpr std::array kParticleKeys = {"position"sv, "velocity"sv, "mass"sv, "charge"sv, "pinned"sv};
constexpr std::array kSpringKeys = {"a"sv, "b"sv, "stiffness"sv, "damping"sv, "rest_length"sv};
constexpr std::array kPlaneKeys = {"point"sv, "normal"sv, "restitution"sv, "friction"sv};
constexpr std::array kEmitterKeys = {
    "shape"sv,  "position"sv, "direction"sv, "radius"sv, "half_extents"sv, "spread"sv, "rate"sv,
    "bursts"sv, "start"sv,    "stop"sv,      "speed"sv,  "lifetime"sv,     "mass"sv,   "charge"sv};
constexpr std::array kBurstKeys = {"time"sv, "count"sv};
constexpr std::array kCameraKeys = {"position"sv, "target"sv, "up"sv, "fov"sv,
                                    "orbit"sv,    "near"sv,   "far"sv};
constexpr std::array kRenderKeys = {"background"sv, "blend"sv,        "particle_size"sv,
                                    "color_by"sv,   "gradient"sv,     "plane_color"sv,
                                    "plane_size"sv, "grid_spacing"sv, "spring_color"sv};

// Force types, in the order of the ForceDesc variant.
constexpr std::array kForceTypes = {"gravity"sv, "drag"sv,    "magnetic"sv,
                                    "vortex"sv,  "tornado"sv, "attractor"sv};
constexpr std::array kGravityKeys = {"type"sv, "acceleration"sv};
constexpr std::array kDragKeys = {"type"sv, "coefficient"sv};
constexpr std::array kMagneticKeys = {"type"sv, "field"sv};
constexpr std::array kVortexKeys = {"type"sv,      "center"sv,      "axis"sv,    "magnitude"sv,
                                    "tightness"sv, "core_radius"sv, "coupling"sv};
constexpr std::array kTornadoKeys = {"type"sv,        "center"sv,      "axis"sv,     "magnitude"sv,
                                     "tightness"sv,   "core_radius"sv, "coupling"sv, "lift"sv,
                                     "lift_radius"sv, "inflow"sv};
constexpr std::array kAttractorKeys = {"type"sv, "center"sv, "strength"sv, "softening"sv};

// Emitter shapes, in the order of EmitterShape.
constexpr std::array kShapeNames = {"point"sv, "sphere"sv, "sphere_surface"sv,
                                    "disc"sv,  "cone"sv,   "box"sv};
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
        TableReader r(sink_, table, "[simulation]", kSimulationKeys, &scene_.source.simulation);
        WorldSettings& s = world().settings;
        r.number("dt", s.dt, kPositive);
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
        r.number("duration", scene_.duration, kPositive);
        r.number("contact_distance", s.contact_distance, kPositive);
        r.number("contact_speed", s.contact_speed, kPositive);
        std::uint64_t iterations = 0;
        if (r.integer("cg_max_iterations", iterations, 1, 1000000)) {
            s.cg_max_iterations = static_cast<int>(iterations);
        }
        r.number("cg_tolerance", s.cg_tolerance, kPositive);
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
    }

    // --- [[particles]] ----------------------------------------------------------------------

    void parse_particle(const toml::table& table) {
        TableSource& source = scene_.source.particles.emplace_back();
        ParticleDesc& p = world().particles.emplace_back();
        TableReader r(sink_, table, "[[particles]]", kParticleKeys, &source);
        if (r.require("position"))
            r.vec3("position", p.position);
        r.vec3("velocity", p.velocity);
        r.number("mass", p.mass, kPositive);
        r.number("charge", p.charge);
        r.boolean("pinned", p.pinned);
        if (p.pinned && p.velocity != Vec3d{}) {
            sink_.warning(r.value_location("velocity"),
                          "'velocity' has no effect on a pinned particle (it never moves)");
        }
    }

    // --- [[springs]] ------------------------------------------------------------------------

    void parse_spring(const toml::table& table) {
        TableSource& source = scene_.source.springs.emplace_back();
        SpringDesc& s = world().springs.emplace_back();
        TableReader r(sink_, table, "[[springs]]", kSpringKeys, &source);
        const bool has_a = r.require("a") && particle_index(r, "a", s.a);
        const bool has_b = r.require("b") && particle_index(r, "b", s.b);
        if (r.require("stiffness"))
            r.number("stiffness", s.stiffness, kNonNegative);
        r.number("damping", s.damping, kNonNegative);
        r.number("rest_length", s.rest_length, kNonNegative);
        if (!has_a || !has_b)
            return;
        if (s.a == s.b) {
            sink_.error(r.value_location("b"), "'b' must differ from 'a' (both are " +
                                                   std::to_string(s.a) +
                                                   "): a spring joins two particles");
            return;
        }
        const ParticleDesc& pa = world().particles[s.a];
        const ParticleDesc& pb = world().particles[s.b];
        if (pa.position == pb.position) {
            sink_.error(r.table_location(),
                        "the ends of this spring (particles " + std::to_string(s.a) + " and " +
                            std::to_string(s.b) +
                            ") start at the same position: its direction is undefined");
        } else if (pa.pinned && pb.pinned) {
            sink_.warning(r.table_location(), "this spring joins two pinned particles (" +
                                                  std::to_string(s.a) + " and " +
                                                  std::to_string(s.b) + "): it does nothing");
        }
    }

    bool particle_index(TableReader& r, std::string_view key, std::uint32_t& out) {
        std::uint64_t index = 0;
        if (!r.integer(key, index, 0, std::numeric_limits<std::uint64_t>::max()))
            return false;
        const std::size_t count = world().particles.size();
        if (index >= count) {
            std::string message =
                "'" + std::string(key) + "' = " + std::to_string(index) + " is out of range: ";
            if (count == 0) {
                message += "the scene has no [[particles]]";
            } else {
                message +=
                    "the scene has " + std::to_string(count) +
                    (count == 1 ? " particle (index 0)"
                                : " particles (indices 0 to " + std::to_string(count - 1) + ")");
            }
            sink_.error(r.value_location(key), std::move(message));
            return false;
        }
        out = static_cast<std::uint32_t>(index);
        return true;
    }

    // --- [[forces]] -------------------------------------------------------------------------

    void parse_force(const toml::table& table) {
        TableSource& source = scene_.source.forces.emplace_back();
        // A placeholder keeps forces[i] and source.forces[i] parallel when the type is bad.
        ForceDesc& force = world().forces.emplace_back(GravityDesc{});
        const toml::node* type_node = table.get("type");
        std::size_t type = 0;
        bool known = false;
        if (type_node == nullptr) {
            sink_.error(location_of(table.source()),
                        "missing required key 'type' in [[forces]] (valid types: " +
                            quoted_list(kForceTypes) + ")");
        } else {
            known = read_force_type(table, type);
        }
        if (!known) {
            record_keys(table, source);
            return;
        }
        const std::string name = "[[forces]] of type '" + std::string(kForceTypes[type]) + "'";
        switch (type) {
            case 0: {
                TableReader r(sink_, table, name, kGravityKeys, &source);
                GravityDesc g;
                r.vec3("acceleration", g.acceleration);
                force = g;
                break;
            }
            case 1: {
                TableReader r(sink_, table, name, kDragKeys, &source);
                DragDesc d;
                if (r.require("coefficient"))
                    r.number("coefficient", d.coefficient, kNonNegative);
                force = d;
                break;
            }
            case 2: {
                TableReader r(sink_, table, name, kMagneticKeys, &source);
                MagneticDesc m;
                if (r.require("field"))
                    r.vec3("field", m.field);
                force = m;
                break;
            }
            case 3: {
                TableReader r(sink_, table, name, kVortexKeys, &source);
                VortexDesc v;
                read_vortex(r, v);
                force = v;
                break;
            }
            case 4: {
                TableReader r(sink_, table, name, kTornadoKeys, &source);
                TornadoDesc t;
                read_vortex(r, t.vortex);
                r.number("lift", t.lift);
                r.number("lift_radius", t.lift_radius, kPositive);
                r.number("inflow", t.inflow);
                force = t;
                break;
            }
            case 5: {
                TableReader r(sink_, table, name, kAttractorKeys, &source);
                AttractorDesc a;
                r.vec3("center", a.center);
                if (r.require("strength"))
                    r.number("strength", a.strength);
                r.number("softening", a.softening, kPositive);
                force = a;
                break;
            }
            default:
                break;
        }
    }

    bool read_force_type(const toml::table& table, std::size_t& type) {
        const toml::node& node = *table.get("type");
        const auto* text = node.as_string();
        if (text == nullptr) {
            sink_.error(location_of(node.source()), "'type' must be a string, one of " +
                                                        quoted_list(kForceTypes) + ", got " +
                                                        describe_type(node));
            return false;
        }
        const std::string_view name = text->get();
        for (std::size_t i = 0; i < kForceTypes.size(); ++i) {
            if (kForceTypes[i] == name) {
                type = i;
                return true;
            }
        }
        std::string message = "unknown force type '" + std::string(name) + "'";
        if (auto hint = closest_match(name, kForceTypes)) {
            message += "; did you mean '" + std::string(*hint) + "'?";
        }
        sink_.error(location_of(node.source()),
                    message + " (valid types: " + quoted_list(kForceTypes) + ")");
        return false;
    }

    static void record_keys(const toml::table& table, TableSource& source) {
        source.table = location_of(table.source());
        for (auto&& [key, value] : table) {
            source.keys[std::string(key.str())] =
                TableSource::Key{location_of(key.source()), location_of(value.source())};
        }
    }

    void read_vortex(TableReader& r, VortexDesc& v) {
        r.vec3("center", v.center);
        r.vec3("axis", v.axis, true);
        if (r.require("magnitude"))
            r.number("magnitude", v.magnitude);
        r.number("tightness", v.tightness, kNonNegative);
        r.number("core_radius", v.core_radius, kPositive);
        r.number("coupling", v.coupling, kNonNegative);
    }

    // --- [[planes]] -------------------------------------------------------------------------

    void parse_plane(const toml::table& table) {
        TableSource& source = scene_.source.planes.emplace_back();
        PlaneDesc& p = world().planes.emplace_back();
        TableReader r(sink_, table, "[[planes]]", kPlaneKeys, &source);
        r.vec3("point", p.point);
        if (r.require("normal"))
            r.vec3("normal", p.normal, true);
        r.number("restitution", p.restitution, kUnitInterval);
        r.number("friction", p.friction, kNonNegative);
    }

    // --- [[emitters]] -----------------------------------------------------------------------

    void parse_emitter(const toml::table& table) {
        TableSource& source = scene_.source.emitters.emplace_back();
        EmitterDesc& e = world().emitters.emplace_back();
        TableReader r(sink_, table, "[[emitters]]", kEmitterKeys, &source);
        std::size_t shape = 0;
        if (r.choice("shape", kShapeNames, shape, "emitter shape")) {
            e.shape = static_cast<EmitterShape>(shape);
        }
        r.vec3("position", e.position);
        r.vec3("direction", e.direction, true);
        r.number("radius", e.radius, kNonNegative);
        r.vec3("half_extents", e.half_extents, false, kNonNegative);
        double spread_degrees = 0.0;
        if (r.number("spread", spread_degrees, Bound{0.0, 180.0, false, false})) {
            e.spread = spread_degrees * kDegree;
        }
        r.number("rate", e.rate, kNonNegative);
        if (const toml::array* bursts = r.table_array("bursts")) {
            for (const toml::node& node : *bursts) {
                TableReader b(sink_, *node.as_table(), "a burst of [[emitters]]", kBurstKeys,
                              nullptr);
                Burst burst;
                if (b.require("time"))
                    b.number("time", burst.time, kNonNegative);
                std::uint64_t count = 0;
                if (b.require("count") && b.integer("count", count, 0, kMaxU32)) {
                    burst.count = static_cast<std::uint32_t>(count);
                }
                e.bursts.push_back(burst);
            }
        }
        r.number("start", e.start, kNonNegative);
        if (r.number("stop", e.stop, kNonNegative) && e.stop < e.start) {
            sink_.error(r.value_location("stop"),
                        "'stop' = " + format_number(e.stop) +
                            " must be >= 'start' = " + format_number(e.start));
        }
        r.range("speed", e.speed, kNonNegative);
        r.range("lifetime", e.lifetime, kPositive);
        r.range("mass", e.mass, kPositive);
        r.range("charge", e.charge, kAnyNumber);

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
        if (e.rate == 0.0 && e.bursts.empty()) {
            sink_.warning(r.table_location(),
                          "this emitter emits nothing: give it a 'rate' > 0 or 'bursts'");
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
    }

    // --- Checks across tables ---------------------------------------------------------------

    void check_whole_scene() {
        const WorldDesc& w = world();
        const SceneSource& src = scene_.source;
        const std::uint32_t max_particles = w.settings.max_particles;
        if (max_particles != 0 && max_particles < w.particles.size()) {
            sink_.error(src.simulation.value("max_particles"),
                        "'max_particles' = " + std::to_string(max_particles) +
                            " is less than the " + std::to_string(w.particles.size()) +
                            " explicit particles");
        }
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

    DiagnosticSink& sink_;
    SceneDesc& scene_;
    const LoadOptions& options_;
};

}  // namespace

LoadResult parse_scene(std::string_view text, const std::string& path, const LoadOptions& options) {
    DiagnosticSink sink(path);
    toml::table root;
    try {
        root = toml::parse(text, path);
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
