// validate(WorldDesc): the rules a description must keep, in one place.
//
// The rules are those under which World<T> is well defined: every number finite (but for the
// documented infinities, an emitter's `stop` and its lifetime), every value the kernels divide
// by or normalise non-zero (masses, dt, plane normals, vortex axes, emitter directions, the
// radii that soften a field), every index in range, every enumerator one of the declared ones,
// the emitter rules that keep the spawn loop and the path lookup finite, and each force's and
// collider's fields by the rules its schema gives them (gust/schema.h), a heightfield's grid
// bounded by kMaxHeightfieldSide so that no description makes a collider's work unbounded. A
// description that passes builds a World whose first step cannot read out of bounds or compute
// a NaN from the description alone (a state can still blow up later: that is the Validate
// stage's job).
//
// Design note. Solution 1 was to check in the scene loader, where the values have locations;
// a WorldDesc filled in code then reached World unchecked (a zero normal normalised to NaN, a
// spring index read out of bounds). Solution 2, used here: the physics checks its own input
// and names each field by a path; the loader maps the path back to file:line:col.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>

#include "engine/physics/validate_rules.h"
#include "gust/step_plan.h"

namespace gust {
namespace detail {

bool Bound::contains(double v) const {
    if (finite && !std::isfinite(v))
        return false;
    const bool above = lo_open ? v > lo : v >= lo;
    const bool below = hi_open ? v < hi : v <= hi;
    return above && below;
}

std::string Bound::describe() const {
    const bool has_lo = std::isfinite(lo);
    const bool has_hi = std::isfinite(hi);
    if (has_lo && has_hi) {
        return std::string("in ") + (lo_open ? "(" : "[") + format_number(lo) + ", " +
               format_number(hi) + (hi_open ? ")" : "]");
    }
    if (has_lo)
        return std::string(lo_open ? "> " : ">= ") + format_number(lo);
    if (has_hi)
        return std::string(hi_open ? "< " : "<= ") + format_number(hi);
    return "finite";
}

std::string format_number(double value) {
    if (std::isnan(value))
        return "nan";
    if (std::isinf(value))
        return value > 0 ? "inf" : "-inf";
    char buffer[64];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    return std::string(buffer, result.ptr);
}

namespace {

constexpr Bound kLifetime{0.0, std::numeric_limits<double>::infinity(), true, false, false};
constexpr Bound kSpread{0.0, std::numbers::pi, false, false};

/// "[x, y, z]". Built by appending: GCC 12 warns falsely (-Wrestrict) on "[" + std::string.
std::string vector_text(const Vec3d& v) {
    std::string text(1, '[');
    text.append(format_number(v.x)).append(", ").append(format_number(v.y)).append(", ");
    text.append(format_number(v.z)).push_back(']');
    return text;
}

/// "there are 2 particles (indices 0 to 1)", "there is 1 emitter (index 0)", "there are no
/// particles": why an index is out of range.
std::string index_range(std::size_t count, const char* noun) {
    if (count == 0)
        return std::string("there are no ") + noun + "s";
    if (count == 1)
        return std::string("there is 1 ") + noun + " (index 0)";
    return "there are " + std::to_string(count) + " " + noun + "s (indices 0 to " +
           std::to_string(count - 1) + ")";
}

/// Appends the errors of one item (a particle, a plane, ...) at `path`.
class Checker {
public:
    Checker(std::vector<DescError>& out, std::string path) : out_(out), path_(std::move(path)) {}

    /// An error about the field `key` ("" for the item as a whole).
    void error(const std::string& key, std::string message) {
        out_.push_back(DescError{key.empty() ? path_ : path_ + "." + key, std::move(message)});
    }

    bool number(const std::string& key, double value, const Bound& bound = kAnyNumber) {
        if (bound.contains(value))
            return true;
        if (bound.finite && !std::isfinite(value)) {
            error(key, "'" + key + "' must be finite, got " + format_number(value));
        } else {
            error(key,
                  "'" + key + "' must be " + bound.describe() + ", got " + format_number(value));
        }
        return false;
    }

    /// Each component, as key[0], key[1], key[2].
    bool vector(const std::string& key, const Vec3d& v, const Bound& bound = kAnyNumber) {
        bool ok = true;
        const double c[3] = {v.x, v.y, v.z};
        for (int i = 0; i < 3; ++i)
            ok = number(key + "[" + std::to_string(i) + "]", c[i], bound) && ok;
        return ok;
    }

    /// A vector World normalises when it is built: finite, and with a length whose inverse is
    /// finite and non-zero (a length of 1e-200 squares to 0 and normalises to NaN).
    bool direction(const std::string& key, const Vec3d& v) {
        if (!vector(key, v))
            return false;
        if (v == Vec3d{}) {
            error(key, "'" + key + "' must not be the zero vector");
            return false;
        }
        // The length first: normalising a vector whose length underflows to 0 would divide
        // by zero (which the sanitizer build traps).
        const double len = length(v);
        const Vec3d unit = len > 0.0 ? v * (1.0 / len) : Vec3d{};
        if (!(len > 0.0) || !std::isfinite(unit.x) || !std::isfinite(unit.y) ||
            !std::isfinite(unit.z) || !(length(unit) > 0.5)) {
            error(key, "'" + key + "' = " + vector_text(v) +
                           " cannot be normalised: its length underflows or overflows");
            return false;
        }
        return true;
    }

    /// One number (min = max, as a scene file may write it) is checked as `key`; two
    /// different ends as key[0] and key[1], then min <= max.
    void range(const std::string& key, const Range& r, const Bound& bound) {
        if (r.min == r.max) {
            number(key, r.min, bound);
            return;
        }
        const bool lo = number(key + "[0]", r.min, bound);
        const bool hi = number(key + "[1]", r.max, bound);
        if (lo && hi && r.min > r.max) {
            error(key, "'" + key + "' must be [min, max] with min <= max, got [" +
                           format_number(r.min) + ", " + format_number(r.max) + "]");
        }
    }

private:
    std::vector<DescError>& out_;
    std::string path_;
};

const char* trigger_name(EmitterTrigger trigger) {
    return trigger == EmitterTrigger::Death ? "death" : "impact";
}

void check_spring(const SpringDesc& s, const std::vector<ParticleDesc>& particles,
                  const std::string& path, std::vector<DescError>& out) {
    Checker c(out, path);
    const std::size_t n = particles.size();
    bool ends = true;
    for (const auto& [key, index] : {std::pair{"a", s.a}, std::pair{"b", s.b}}) {
        if (index >= n) {
            c.error(key, std::string("'") + key + "' = " + std::to_string(index) +
                             " is out of range: " + index_range(n, "particle"));
            ends = false;
        }
    }
    if (ends && s.a == s.b) {
        c.error("b", "'b' must differ from 'a' (both are " + std::to_string(s.a) +
                         "): a spring joins two particles");
    } else if (ends && particles[s.a].position == particles[s.b].position) {
        // Even with a rest length given: the force's direction dx / |dx| is 0 / 0.
        c.error("", "the ends of this spring (particles " + std::to_string(s.a) + " and " +
                        std::to_string(s.b) +
                        ") start at the same position: its direction is undefined");
    }
    c.number("stiffness", s.stiffness, kNonNegative);
    c.number("damping", s.damping, kNonNegative);
    // Negative: the initial distance (any negative value says so).
    c.number("rest_length", s.rest_length);
}

// --- Forces and colliders: each field by its schema's rule (gust/schema.h) -------------------

using Grid = std::vector<std::vector<double>>;

/// The interval every number of a field with this rule must lie in (AllPositive: each
/// component; Any, Grid and Direction: finite).
constexpr Bound bound_of(FieldRule rule) {
    switch (rule) {
        case FieldRule::Positive:
        case FieldRule::AllPositive:
            return kPositive;
        case FieldRule::NonNegative:
            return kNonNegative;
        case FieldRule::UnitInterval:
            return kUnitInterval;
        case FieldRule::Any:
        case FieldRule::Grid:
        case FieldRule::Direction:
        case FieldRule::Octaves:
            break;
    }
    return kAnyNumber;
}

/// Whether check_field can keep `rule` on a value of type V: the rules of one number on double,
/// the component-wise ones on vectors (and Direction on a Vec3d), Grid on grids, Octaves on whole
/// numbers, none on bool. A
/// schema that gives a field a rule its type cannot keep (or a value type not handled below) does
/// not compile, rather than having the rule ignored.
template <typename V>
constexpr bool rule_fits(FieldRule rule) {
    if constexpr (std::is_same_v<V, double>) {
        return rule == FieldRule::Any || rule == FieldRule::Positive ||
               rule == FieldRule::NonNegative || rule == FieldRule::UnitInterval;
    } else if constexpr (std::is_same_v<V, Vec3d>) {
        return rule == FieldRule::Any || rule == FieldRule::AllPositive ||
               rule == FieldRule::Direction;
    } else if constexpr (std::is_same_v<V, std::array<double, 2>>) {
        return rule == FieldRule::Any || rule == FieldRule::AllPositive;
    } else if constexpr (std::is_same_v<V, Grid>) {
        return rule == FieldRule::Any || rule == FieldRule::Grid;
    } else if constexpr (std::is_same_v<V, bool>) {
        return rule == FieldRule::Any;
    } else if constexpr (std::is_same_v<V, std::uint32_t>) {
        return rule == FieldRule::Any || rule == FieldRule::Octaves;
    } else {
        return false;
    }
}

template <typename Desc>
constexpr bool schema_rules_fit() {
    return std::apply(
        [](const auto&... spec) {
            return (rule_fits<typename std::decay_t<decltype(spec)>::value_type>(spec.rule) && ...);
        },
        schema_of<Desc>::fields);
}

template <typename Variant>
constexpr bool every_schema_fits() {
    return []<std::size_t... I>(std::index_sequence<I...>) {
        return (schema_rules_fit<std::variant_alternative_t<I, Variant>>() && ...);
    }
    (std::make_index_sequence<std::variant_size_v<Variant>>{});
}

static_assert(every_schema_fits<ForceDesc>() && every_schema_fits<ColliderDesc>(),
              "a schema gives a field a FieldRule that its value type cannot keep");

void check_field(Checker& c, const std::string& key, FieldRule rule, double value) {
    c.number(key, value, bound_of(rule));
}
void check_field(Checker&, const std::string&, FieldRule, bool) {}
void check_field(Checker& c, const std::string& key, FieldRule rule, std::uint32_t value) {
    if (rule == FieldRule::Octaves && (value < 1 || value > kMaxOctaves)) {
        c.error(key, "'" + key + "' must be a whole number from 1 to " +
                         std::to_string(kMaxOctaves) + ", got " + std::to_string(value));
    }
}
void check_field(Checker& c, const std::string& key, FieldRule rule, const Vec3d& value) {
    if (rule == FieldRule::Direction)
        c.direction(key, value);
    else
        c.vector(key, value, bound_of(rule));
}
void check_field(Checker& c, const std::string& key, FieldRule rule,
                 const std::array<double, 2>& value) {
    for (std::size_t i = 0; i < value.size(); ++i)
        c.number(key + "[" + std::to_string(i) + "]", value[i], bound_of(rule));
}

/// With Grid: at least 2 rows and 2 columns, at most kMaxHeightfieldSide of each, every row as
/// long as row 0; always: every element finite. A shape error names the grid ("heights") or the
/// row ("heights[3]"), and only the first ragged row is reported; of the elements, the first
/// that is not finite is named ("heights[3][2]") with the count of the others, so that a grid
/// of NaNs is one error, not millions. `kind` is the collider's type, for the cap's message.
void check_grid(Checker& c, const std::string& key, FieldRule rule, const Grid& grid,
                std::string_view kind) {
    auto row = [&key](std::size_t i) { return key + "[" + std::to_string(i) + "]"; };
    const std::string side = std::to_string(kMaxHeightfieldSide);
    const std::string cap =
        ": a " + std::string(kind) + " has at most " + side + " x " + side + " samples";
    if (rule == FieldRule::Grid) {
        if (grid.size() > kMaxHeightfieldSide) {
            c.error(key, "'" + key + "' must have at most " + side + " rows, got " +
                             std::to_string(grid.size()) + cap);
            return;
        }
        if (grid.size() < 2) {
            c.error(key, "'" + key + "' needs at least 2 rows, got " + std::to_string(grid.size()));
        }
        if (!grid.empty()) {
            const std::size_t columns = grid[0].size();
            if (columns > kMaxHeightfieldSide) {
                c.error(row(0), "'" + key + "' must have at most " + side + " columns, got " +
                                    std::to_string(columns) + cap);
                return;
            }
            if (columns < 2) {
                c.error(row(0),
                        "'" + key + "' needs at least 2 columns, got " + std::to_string(columns));
            }
            for (std::size_t r = 1; r < grid.size(); ++r) {
                if (grid[r].size() != columns) {
                    const std::size_t n = grid[r].size();
                    c.error(row(r), "'" + key + "' row " + std::to_string(r) + " has " +
                                        std::to_string(n) + (n == 1 ? " sample" : " samples") +
                                        ", row 0 has " + std::to_string(columns) +
                                        ": every row must have the same length");
                    break;
                }
            }
        }
    }
    std::size_t bad = 0;
    std::string first;
    double first_value = 0.0;
    for (std::size_t r = 0; r < grid.size(); ++r) {
        for (std::size_t j = 0; j < grid[r].size(); ++j) {
            if (std::isfinite(grid[r][j]))
                continue;
            if (bad++ == 0) {
                first = row(r) + "[" + std::to_string(j) + "]";
                first_value = grid[r][j];
            }
        }
    }
    if (bad != 0) {
        std::string message = "'" + first + "' must be finite, got " + format_number(first_value);
        if (bad > 1) {
            message += " (and " + std::to_string(bad - 1) + " more element" + (bad > 2 ? "s" : "") +
                       " of '" + key + "')";
        }
        c.error(first, std::move(message));
    }
}

/// Every field of a description by its schema's rule, in schema order.
template <typename Desc>
void check_fields(Checker& c, const Desc& desc) {
    for_each_field(desc, [&c](const auto& spec, const auto& value) {
        const std::string key(spec.key);
        if constexpr (std::is_same_v<std::decay_t<decltype(value)>, Grid>)
            check_grid(c, key, spec.rule, value, schema_of<Desc>::type);
        else
            check_field(c, key, spec.rule, value);
    });
}

}  // namespace

void check_settings(const WorldSettings& s, std::size_t explicit_particles,
                    std::vector<DescError>& out) {
    Checker c(out, "settings");
    c.number("dt", s.dt, kPositive);
    if (static_cast<std::size_t>(s.integrator) >= integrator_names().size()) {
        c.error("integrator", "'integrator' = " + std::to_string(static_cast<int>(s.integrator)) +
                                  " is not one of the Integrator enumerators");
    }
    if (s.max_particles > kMaxCapacity) {
        c.error("max_particles", "'max_particles' must be <= " + std::to_string(kMaxCapacity) +
                                     ", got " + std::to_string(s.max_particles));
    } else if (s.max_particles != 0 && s.max_particles < explicit_particles) {
        c.error("max_particles", "'max_particles' = " + std::to_string(s.max_particles) +
                                     " is less than the " + std::to_string(explicit_particles) +
                                     " explicit particles");
    }
    c.number("contact_distance", s.contact_distance, kPositive);
    c.number("contact_speed", s.contact_speed, kPositive);
    // The cap keeps a step's CG solve bounded; 10^6 iterations is far past any useful solve.
    if (s.cg_max_iterations < 1 || s.cg_max_iterations > 1000000) {
        c.error("cg_max_iterations", "'cg_max_iterations' must be in [1, 1000000], got " +
                                         std::to_string(s.cg_max_iterations));
    }
    c.number("cg_tolerance", s.cg_tolerance, kPositive);
}

void check_particle(const ParticleDesc& p, bool collisions, const std::string& path,
                    std::vector<DescError>& out) {
    Checker c(out, path);
    c.vector("position", p.position);
    c.vector("velocity", p.velocity);
    // Pinned particles too: a description's mass is a mass, whatever World does with it.
    c.number("mass", p.mass, kPositive);
    c.number("charge", p.charge);
    c.number("radius", p.radius, kNonNegative);
    if (p.radius > 0.0 && !collisions) {
        c.error("radius",
                "'radius' is the ball a particle collides as: it needs [collisions] "
                "(without it particles are points)");
    }
}

void check_force(const ForceDesc& force, const std::string& path, std::vector<DescError>& out) {
    Checker c(out, path);
    std::visit([&c](const auto& desc) { check_fields(c, desc); }, force);
}

void check_plane(const PlaneDesc& p, const std::string& path, std::vector<DescError>& out) {
    Checker c(out, path);
    c.vector("point", p.point);
    c.direction("normal", p.normal);
    c.number("restitution", p.restitution, kUnitInterval);
    c.number("friction", p.friction, kNonNegative);
}

void check_collider(const ColliderDesc& collider, const std::string& path,
                    std::vector<DescError>& out) {
    Checker c(out, path);
    std::visit([&c](const auto& desc) { check_fields(c, desc); }, collider);
}

void check_emitter(const EmitterDesc& e, std::size_t emitter_count, const std::string& path,
                   std::vector<DescError>& out) {
    Checker c(out, path);
    if (static_cast<unsigned>(e.shape) > static_cast<unsigned>(EmitterShape::Box)) {
        c.error("shape", "'shape' = " + std::to_string(static_cast<int>(e.shape)) +
                             " is not one of the EmitterShape enumerators");
    }
    c.vector("position", e.position);
    c.direction("direction", e.direction);
    c.number("radius", e.radius, kNonNegative);
    c.vector("half_extents", e.half_extents, kNonNegative);
    if (!kSpread.contains(e.spread)) {
        char degrees[32];
        std::snprintf(degrees, sizeof degrees, "%.6g", e.spread * (180.0 / std::numbers::pi));
        c.error("spread", "'spread' must be in [0, pi] rad (0 to 180 degrees), got " +
                              format_number(e.spread) + " rad (" + degrees + " degrees)");
    }

    const bool sub = e.trigger == EmitterTrigger::Death || e.trigger == EmitterTrigger::Impact;
    if (sub && e.rate != 0.0) {
        c.error("rate", std::string("'rate' must be 0 for a sub-emitter (trigger '") +
                            trigger_name(e.trigger) + "'), got " + format_number(e.rate) +
                            ": it spawns only at its parent's events");
    } else {
        c.number("rate", e.rate, Bound{0.0, kMaxEmitterRate});
    }
    if (sub && !e.bursts.empty()) {
        c.error("bursts", std::string("a sub-emitter (trigger '") + trigger_name(e.trigger) +
                              "') has no 'bursts': it spawns only at its parent's events");
    }
    for (std::size_t i = 0; i < e.bursts.size(); ++i)
        c.number("bursts[" + std::to_string(i) + "].time", e.bursts[i].time, kNonNegative);
    if (c.number("start", e.start, kNonNegative)) {
        if (!(e.stop >= e.start)) {
            c.error("stop", "'stop' = " + format_number(e.stop) +
                                " must be >= 'start' = " + format_number(e.start));
        }
    } else {
        c.number("stop", e.stop, Bound{0.0, kInfinity, false, false, false});
    }
    c.range("speed", e.speed, kNonNegative);
    c.range("lifetime", e.lifetime, kLifetime);
    c.range("mass", e.mass, kPositive);
    c.range("charge", e.charge, kAnyNumber);

    if (static_cast<unsigned>(e.trigger) > static_cast<unsigned>(EmitterTrigger::Impact)) {
        c.error("trigger", "'trigger' = " + std::to_string(static_cast<int>(e.trigger)) +
                               " is not one of the EmitterTrigger enumerators");
    }
    // parent and count mean nothing to a continuous emitter: it ignores them, so they are
    // checked only on sub-emitters (rejecting them would make a continuous emitter that was
    // once a sub-emitter an error for values it never reads).
    if (sub && e.parent && e.parent->value >= emitter_count) {
        c.error("parent", "'parent' = " + std::to_string(e.parent->value) +
                              " is out of range: " + index_range(emitter_count, "emitter"));
    }
    if (sub && e.count < 1)
        c.error("count", "'count' must be >= 1 for a sub-emitter, got 0");
    c.number("inherit_velocity", e.inherit_velocity);

    for (std::size_t i = 0; i < e.path.size(); ++i) {
        const PathKey& k = e.path[i];
        const std::string key = "path[" + std::to_string(i) + "]";
        if (!std::isfinite(k.time) || !std::isfinite(k.position.x) ||
            !std::isfinite(k.position.y) || !std::isfinite(k.position.z)) {
            c.error(key, "'" + key + "' must be finite, got [t, x, y, z] = [" +
                             format_number(k.time) + ", " + format_number(k.position.x) + ", " +
                             format_number(k.position.y) + ", " + format_number(k.position.z) +
                             "]");
        } else if (i > 0 && std::isfinite(e.path[i - 1].time) && !(k.time > e.path[i - 1].time)) {
            // The path is linear between keys: equal times would divide by a zero interval.
            c.error(key, "'" + key + "' has time " + format_number(k.time) +
                             ", not after the time " + format_number(e.path[i - 1].time) +
                             " of 'path[" + std::to_string(i - 1) +
                             "]': keyframe times must increase strictly");
        }
    }
}

/// A hollow collider's key and the room it holds (its radius, its smallest half extent);
/// nothing for a solid one.
std::optional<std::pair<const char*, double>> hollow_room(const ColliderDesc& collider) {
    return std::visit(
        [](const auto& d) -> std::optional<std::pair<const char*, double>> {
            using Desc = std::decay_t<decltype(d)>;
            if constexpr (std::is_same_v<Desc, SphereDesc> || std::is_same_v<Desc, CapsuleDesc>) {
                if (d.inside)
                    return std::pair{"radius", d.radius};
            } else if constexpr (std::is_same_v<Desc, BoxDesc>) {
                if (d.inside) {
                    return std::pair{"half_extents", std::min({d.half_extents.x, d.half_extents.y,
                                                               d.half_extents.z})};
                }
            }
            return std::nullopt;
        },
        collider);
}

/// [collisions], the particles' radii of their own, and the hollow colliders they shrink by
/// the largest radius: each must keep room for a particle's ball.
void check_collisions(const WorldDesc& desc, std::vector<DescError>& out) {
    const CollisionsDesc& k = *desc.collisions;
    Checker c(out, "collisions");
    c.number("radius", k.radius, kPositive);
    c.number("restitution", k.restitution, kUnitInterval);
    c.number("friction", k.friction, kNonNegative);
    if (!(k.radius > 0.0))
        return;
    // The largest radius, and the particle that has it when it is one of its own.
    double largest = k.radius;
    std::optional<std::size_t> largest_at;
    std::vector<double> seen;
    for (std::size_t i = 0; i < desc.particles.size(); ++i) {
        const double r = desc.particles[i].radius;
        if (!(r > 0.0) || !std::isfinite(r) || r == k.radius)
            continue;
        if (r > largest)
            largest = r, largest_at = i;
        if (std::find(seen.begin(), seen.end(), r) != seen.end())
            continue;
        seen.push_back(r);
        if (seen.size() == kMaxRadii + 1) {
            Checker(out, "particles[" + std::to_string(i) + "]")
                .error("radius", "a world's particles may have at most " +
                                     std::to_string(kMaxRadii) +
                                     " radii of their own (walls are compiled for each)");
        }
    }
    for (std::size_t i = 0; i < desc.colliders.size(); ++i) {
        const auto room = hollow_room(desc.colliders[i]);
        if (!room || room->second > largest)
            continue;
        Checker at(out, "colliders[" + std::to_string(i) + "]");
        if (!largest_at) {
            at.error(room->first,
                     "a hollow collider must be larger than the [collisions] radius (" +
                         format_number(k.radius) + " m) to hold a particle");
        } else {
            at.error(room->first,
                     "a hollow collider must be larger than the largest particle "
                     "radius (" +
                         format_number(largest) + " m, particles[" + std::to_string(*largest_at) +
                         "]) to hold it");
        }
    }
}

void check_room(const WorldDesc& desc, double radius, const std::string& path,
                std::vector<DescError>& out) {
    for (std::size_t i = 0; i < desc.colliders.size(); ++i) {
        const auto room = hollow_room(desc.colliders[i]);
        if (room && room->second <= radius) {
            Checker(out, path).error("radius", "the hollow colliders[" + std::to_string(i) +
                                                   "] is not larger than this radius (" +
                                                   format_number(radius) + " m) to hold it");
        }
    }
}

}  // namespace detail

std::vector<DescError> validate(const WorldDesc& desc) {
    std::vector<DescError> out;
    auto item = [](const char* name, std::size_t i) {
        return std::string(name) + "[" + std::to_string(i) + "]";
    };
    detail::check_settings(desc.settings, desc.particles.size(), out);
    for (std::size_t i = 0; i < desc.particles.size(); ++i)
        detail::check_particle(desc.particles[i], desc.collisions.has_value(), item("particles", i),
                               out);
    for (std::size_t i = 0; i < desc.springs.size(); ++i)
        detail::check_spring(desc.springs[i], desc.particles, item("springs", i), out);
    for (std::size_t i = 0; i < desc.forces.size(); ++i)
        detail::check_force(desc.forces[i], item("forces", i), out);
    for (std::size_t i = 0; i < desc.planes.size(); ++i)
        detail::check_plane(desc.planes[i], item("planes", i), out);
    for (std::size_t i = 0; i < desc.colliders.size(); ++i)
        detail::check_collider(desc.colliders[i], item("colliders", i), out);
    if (desc.collisions)
        detail::check_collisions(desc, out);
    for (std::size_t i = 0; i < desc.emitters.size(); ++i)
        detail::check_emitter(desc.emitters[i], desc.emitters.size(), item("emitters", i), out);
    return out;
}

std::string format_errors(const std::vector<DescError>& errors) {
    std::string out;
    for (const DescError& e : errors)
        out += e.path + ": " + e.message + "\n";
    return out;
}

}  // namespace gust
