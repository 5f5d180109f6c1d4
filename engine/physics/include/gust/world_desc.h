// Plain descriptions of everything a World simulates. A scene file is parsed into these (by
// gust::scene), a game fills them in code, and World<T> compiles them once into a StepPlan.
// Every quantity is SI; every field's comment gives its unit. Descriptions are always double:
// World<float> rounds them once, when it is built.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>
#include <tuple>
#include <utility>
#include <variant>
#include <vector>

#include "gust/colliders.h"
#include "gust/events.h"
#include "gust/integrator.h"
#include "gust/schema.h"
#include "gust/vec3.h"

namespace gust {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct ParticleDesc {
    Vec3d position;       // m
    Vec3d velocity;       // m/s
    double mass = 1.0;    // kg, > 0
    double charge = 0.0;  // C
    bool pinned = false;  // fixed in space: infinite mass, never moves
    double radius = 0.0;  // m, with [collisions]: its own radius; 0: the [collisions] radius
};

/// Damped spring between two particles (Witkin-Baraff course notes, "Damped springs"):
///   f_a = -[k_s (|dx| - r) + k_d (dv . dx) / |dx|] dx / |dx|,  f_b = -f_a,  dx = x_a - x_b.
struct SpringDesc {
    std::uint32_t a = 0;        // index into the explicit particles
    std::uint32_t b = 1;        // index into the explicit particles
    double stiffness = 100.0;   // k_s, N/m
    double damping = 0.0;       // k_d, N s/m
    double rest_length = -1.0;  // r, m; negative: the initial distance
};

/// f = m a, for every particle.
struct GravityDesc {
    Vec3d acceleration{0.0, -9.81, 0.0};  // m/s^2
};

/// Linear (Stokes) drag f = -k v.
struct DragDesc {
    double coefficient = 0.1;  // k, kg/s
};

/// Lorentz force of a uniform magnetic field f = q v x B.
struct MagneticDesc {
    Vec3d field{0.0, 0.0, 1.0};  // B, tesla
};

/// A swirl of air about an axis; particles are entrained by it (see docs/physics.md, "Vortex").
/// The air moves with u(x) = w(R) (axis x r), r the offset of x from the axis, R = |r| and
///   w(R) = magnitude / (R^2 + core_radius^2)^(tightness / 2)
/// (the seed lecture's angular speed magnitude / R^tightness, softened inside the core so that
/// R -> 0 stays finite). The force is a relaxation towards the air's velocity:
///   f = m coupling (u(x) - v).
struct VortexDesc {
    Vec3d center{0.0, 0.0, 0.0};  // m, a point on the axis
    Vec3d axis{0.0, 1.0, 0.0};    // direction, normalised when built; non-zero
    double magnitude = 1.0;       // rad/s * m^tightness
    double tightness = 1.0;       // dimensionless exponent
    double core_radius = 0.05;    // m, > 0: softening radius
    double coupling = 1.0;        // 1/s: inverse response time of a particle to the air
};

/// A vortex whose air also rises along the axis, fastest at the centre:
///   u(x) = w(R) (axis x r) + lift / (1 + (R / lift_radius)^2) axis - inflow r / max(R, core)
/// and f = m coupling (u(x) - v) as for the vortex. With spread, a funnel: at the height h
/// above the centre the core is c(h) = core_radius + spread max(h, 0), the updraft's radius
/// and the swirl's core widen with it, the inflow weakens as core_radius / c(h), and the air
/// also flows out along the funnel, u_r = u_up R spread / c(h) (docs/physics.md, "Tornado").
struct TornadoDesc {
    VortexDesc vortex;
    double lift = 2.0;         // m/s, axial air speed on the axis
    double lift_radius = 1.0;  // m, radius at which the axial speed has halved
    double inflow = 0.0;       // m/s, radial air speed towards the axis
    double spread = 0.0;       // m/m, >= 0: the core's widening a metre up (0: a column)
};

/// A softened point attractor: f = m strength (c - x) / (|c - x|^2 + softening^2)^(3/2).
struct AttractorDesc {
    Vec3d center{0.0, 0.0, 0.0};  // m
    double strength = 1.0;        // m^3/s^2 (G M); negative repels
    double softening = 0.1;       // m, > 0
};

/// A turbulence's octaves at most: the eighth eddy is 1/128 of the scale.
inline constexpr std::uint32_t kMaxOctaves = 8;

/// Turbulence: the air of curl noise, u = curl psi for a smooth seeded potential psi (so the air
/// is divergence-free), pulling particles as a vortex does, f = m coupling (u - v). Its RMS speed
/// over space is `amplitude`; its eddies are `scale` across, with `octaves` ever smaller ones
/// (each half the size and half the speed of the last); it changes in time at `frequency`
/// (its pattern moves a feature a second per 1/s; 0 freezes it). Seeded by the world's seed and
/// the force's id (docs/physics.md, "Turbulence").
struct TurbulenceDesc {
    double amplitude = 1.0;     // m/s
    double scale = 1.0;         // m, > 0
    double coupling = 1.0;      // 1/s, >= 0
    double frequency = 0.0;     // 1/s, >= 0
    std::uint32_t octaves = 1;  // 1 to kMaxOctaves
};

using ForceDesc = std::variant<GravityDesc, DragDesc, MagneticDesc, VortexDesc, TornadoDesc,
                               AttractorDesc, TurbulenceDesc>;

// --- Force schemas (the mechanism: gust/schema.h) ---------------------------------------------
//
// Each force kind is one entry: its description above, its schema here (the scene type and every
// field with its key, its rule and whether a scene must give it), its step-plan entry
// (engine/physics/force_kinds.h) and its law (engine/physics/force_set.h). The scene loader and
// writer, the validation, the snapshot and the fingerprint walk the schema.

template <typename Desc>
struct ForceSchema;

template <>
struct ForceSchema<GravityDesc> {
    static constexpr std::string_view type = "gravity";
    static constexpr auto fields = std::tuple{field("acceleration", &GravityDesc::acceleration)};
};

template <>
struct ForceSchema<DragDesc> {
    static constexpr std::string_view type = "drag";
    static constexpr auto fields =
        std::tuple{field("coefficient", &DragDesc::coefficient, FieldRule::NonNegative, true)};
};

template <>
struct ForceSchema<MagneticDesc> {
    static constexpr std::string_view type = "magnetic";
    static constexpr auto fields =
        std::tuple{field("field", &MagneticDesc::field, FieldRule::Any, true)};
};

template <>
struct ForceSchema<VortexDesc> {
    static constexpr std::string_view type = "vortex";
    static constexpr auto fields =
        std::tuple{field("center", &VortexDesc::center),
                   field("axis", &VortexDesc::axis, FieldRule::Direction),
                   field("magnitude", &VortexDesc::magnitude, FieldRule::Any, true),
                   field("tightness", &VortexDesc::tightness, FieldRule::NonNegative),
                   field("core_radius", &VortexDesc::core_radius, FieldRule::Positive),
                   field("coupling", &VortexDesc::coupling, FieldRule::NonNegative)};
};

/// A tornado's swirl is a vortex, written flat: its keys are the vortex's ("center", not
/// "vortex.center"), reached through TornadoDesc::vortex, then its own.
template <>
struct ForceSchema<TornadoDesc> {
    static constexpr std::string_view type = "tornado";
    static constexpr auto fields = std::tuple_cat(
        nested_fields(&TornadoDesc::vortex, ForceSchema<VortexDesc>::fields),
        std::tuple{field("lift", &TornadoDesc::lift),
                   field("lift_radius", &TornadoDesc::lift_radius, FieldRule::Positive),
                   field("inflow", &TornadoDesc::inflow),
                   field("spread", &TornadoDesc::spread, FieldRule::NonNegative)});
};

template <>
struct ForceSchema<AttractorDesc> {
    static constexpr std::string_view type = "attractor";
    static constexpr auto fields =
        std::tuple{field("center", &AttractorDesc::center),
                   field("strength", &AttractorDesc::strength, FieldRule::Any, true),
                   field("softening", &AttractorDesc::softening, FieldRule::Positive)};
};

template <>
struct ForceSchema<TurbulenceDesc> {
    static constexpr std::string_view type = "turbulence";
    static constexpr auto fields =
        std::tuple{field("amplitude", &TurbulenceDesc::amplitude, FieldRule::Any, true),
                   field("scale", &TurbulenceDesc::scale, FieldRule::Positive),
                   field("coupling", &TurbulenceDesc::coupling, FieldRule::NonNegative),
                   field("frequency", &TurbulenceDesc::frequency, FieldRule::NonNegative),
                   field("octaves", &TurbulenceDesc::octaves, FieldRule::Octaves)};
};

/// A force kind's schema is its ForceSchema (for for_each_field, gust/schema.h).
template <typename Desc>
requires is_kind_of<Desc, ForceDesc>
struct SchemaOf<Desc> {
    using type = ForceSchema<Desc>;
};

/// fn.template operator()<Desc>() for every kind, in ForceDesc's order.
template <typename Fn>
void for_each_force_kind(Fn&& fn) {
    for_each_kind<ForceDesc>(std::forward<Fn>(fn));
}

inline constexpr std::size_t kForceKinds = std::variant_size_v<ForceDesc>;

/// A wall: the half space (x - point) . normal >= 0 is free, the other side is solid. A plane
/// set at run time may move (World::set_plane): collisions then see it where it is at each
/// moment of the step.
struct PlaneDesc {
    Vec3d point{0.0, 0.0, 0.0};
    Vec3d normal{0.0, 1.0, 0.0};  // normalised when built; non-zero
    double restitution = 0.5;     // k_r in [0, 1]: V' = V_T - k_r V_N
    double friction = 0.0;        // k_f >= 0, Coulomb coefficient
};

enum class EmitterShape {
    Point,          // at position
    Sphere,         // uniformly inside a ball of radius about position
    SphereSurface,  // uniformly on a sphere of radius about position
    Disc,           // uniformly on a disc of radius about position, normal to direction
    Cone,           // at position (the apex); velocities within spread of direction
    Box,            // uniformly inside position +- half_extents
};

struct Range {
    double min = 0.0;
    double max = 0.0;
};

/// What makes an emitter spawn.
enum class EmitterTrigger {
    Continuous,  // its rate and bursts, and World::emit
    Death,       // a sub-emitter: `count` particles at each death of a parent particle
    Impact,      // a sub-emitter: `count` particles at each impact of a parent particle
};

/// A keyframe of an emitter's path: the emitter is at `position` at simulated time `time`.
struct PathKey {
    double time = 0.0;  // s
    Vec3d position;     // m
};

struct Burst {
    double time = 0.0;        // s, simulated time at which the burst fires
    std::uint32_t count = 0;  // particles
};

/// particles/s: the most an emitter's rate may be. Its count of due spawns (an exact integer
/// below 2^63) then holds for 292 years of simulated time, and a world (at most 2^27 particles)
/// is full within a step at any rate near it: a higher one could only drop more.
inline constexpr double kMaxEmitterRate = 1e9;

/// Spawns particles. Every random choice is counter_hash(seed, emitter index, spawn index, draw),
/// so the k-th particle of an emitter is the same whatever the step size or frame rate.
/// Velocities point within `spread` of `direction` (uniform over the spherical cap), for every
/// shape; speed, lifetime, mass and charge are uniform in their ranges. A particle due at time
/// t_k inside a step starts where the emitter is at t_k and is advanced by the rest of the step.
///
/// A sub-emitter (trigger Death or Impact) has no rate or bursts: at each such event of a
/// particle of emitter `parent` (of any particle when absent) it spawns `count` particles, its
/// shape placed at the event's position, with its own velocity distribution plus
/// inherit_velocity times the parent's velocity (after the bounce, for impacts). Its randomness
/// is keyed on (seed, emitter, parent id, event), so replays stay exact.
struct EmitterDesc {
    EmitterShape shape = EmitterShape::Point;
    Vec3d position{0.0, 0.0, 0.0};         // m, centre (apex for a cone)
    Vec3d direction{0.0, 1.0, 0.0};        // normalised when built; non-zero
    double radius = 0.0;                   // m, for sphere, sphere surface and disc
    Vec3d half_extents{0.5, 0.5, 0.5};     // m, for box
    double spread = 0.0;                   // rad in [0, pi], half-angle of the velocity cone
    double rate = 0.0;                     // particles/s, <= kMaxEmitterRate; fraction carried
    std::vector<Burst> bursts;             // extra particles at given times
    double start = 0.0;                    // s, emission begins
    double stop = kInfinity;               // s, emission ends
    Range speed{1.0, 1.0};                 // m/s
    Range lifetime{kInfinity, kInfinity};  // s; an infinite max: the particle never dies
    Range mass{1.0, 1.0};                  // kg, > 0
    Range charge{0.0, 0.0};                // C
    EmitterTrigger trigger = EmitterTrigger::Continuous;
    std::optional<EmitterId> parent;  // sub-emitters: the emitter whose particles trigger it
    std::uint32_t count = 1;          // sub-emitters: particles per event
    double inherit_velocity = 0.0;    // sub-emitters: times the parent's velocity
    /// Keyframes, in increasing time: the position is piecewise linear in time between them and
    /// clamped outside; empty: `position` (moved by World::set_emitter_transform).
    std::vector<PathKey> path;
};

struct WorldSettings {
    double dt = 1.0 / 240.0;  // s, fixed step, > 0
    Integrator integrator = Integrator::Auto;
    std::uint64_t seed = 1;           // emitter randomness
    std::uint32_t max_particles = 0;  // capacity; 0: explicit + what the emitters can keep alive
    /// Threads a step runs on, the caller included (World splits the particles between them);
    /// 0: one per hardware thread. Every count gives bit-identical results.
    unsigned threads = 1;
    /// The Validate stage: every step checks that positions and velocities are finite and stops
    /// with StepStatus::NonFinite naming the step and particle. false skips the check, for a
    /// game that trusts its scene (on the cheapest kernel, gravity alone, it is 26-44% of the
    /// step in cache, 3% at 10M particles); a blow-up then goes unseen.
    bool check_finite = true;
    /// Which events a step records (World::events()); all off by default, at no cost.
    EventSelection events;
    double contact_distance = 1e-6;  // m: |(x - p) . n| below this counts as touching a wall
    double contact_speed = 1e-3;     // m/s: |n . v| below this counts as resting on a wall
    int cg_max_iterations = 500;     // implicit Euler: conjugate-gradient iteration cap
    double cg_tolerance = 1e-5;      // implicit Euler: relative residual at which CG stops
};

/// Particles as spheres that collide with each other, and meet the planes and colliders at
/// their radius ([collisions]). Without it particles are points that pass through each other.
struct CollisionsDesc {
    double radius = 0.05;      // m, > 0: every particle's radius but those of their own
    double restitution = 0.5;  // in [0, 1]: of an impact faster than resting
    double friction = 0.3;     // >= 0: Coulomb coefficient between two particles
};

struct WorldDesc {
    WorldSettings settings;
    std::vector<ParticleDesc> particles;
    std::vector<SpringDesc> springs;
    std::vector<ForceDesc> forces;
    std::vector<PlaneDesc> planes;
    std::vector<ColliderDesc> colliders;  // gust/colliders.h
    std::vector<EmitterDesc> emitters;
    std::optional<CollisionsDesc> collisions;  // absent: particles do not meet each other
};

}  // namespace gust
