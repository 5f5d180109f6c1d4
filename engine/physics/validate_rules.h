// Internal to gust: the rules a description keeps, one item at a time, for validate() (which
// walks a whole WorldDesc) and for the run-time mutators (add_emitter, set_plane, ...), which
// check the one item they are given by the same rules.
//
// Each check appends one DescError per broken rule, in field order, to `out`. `path` is where
// the item sits ("planes[2]", "emitters[0]"); errors extend it with the field's name, which is
// also the field's key in a scene file ("planes[2].normal"), and an element index for vector
// components, range ends and array elements ("particles[0].velocity[1]",
// "emitters[0].lifetime[0]", "emitters[0].bursts[2].time", "emitters[0].path[3]"). Messages
// name the field the same way ("'restitution' must be in [0, 1], got 1.5"), so the scene
// loader shows them unchanged beside the file:line:col it finds for the path.
//
// A force's and a collider's fields are checked by their schema's FieldRule (gust/schema.h),
// walked generically: a tornado's fields are flat ("forces[1].core_radius"), as a scene writes
// them, and a grid's rows and elements extend the path as "heights[3]" and "heights[3][2]".
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "gust/world.h"

namespace gust::detail {

/// An interval a number must lie in; prints as "> 0", ">= 0", "in [0, 1]", ... With `finite`
/// (the default) an infinity is an error even where the interval would hold it; NaN never
/// passes.
struct Bound {
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    bool lo_open = false;
    bool hi_open = false;
    bool finite = true;

    bool contains(double v) const;
    std::string describe() const;
};

inline constexpr Bound kAnyNumber{};
inline constexpr Bound kPositive{0.0, std::numeric_limits<double>::infinity(), true, false};
inline constexpr Bound kNonNegative{0.0, std::numeric_limits<double>::infinity(), false, false};
inline constexpr Bound kUnitInterval{0.0, 1.0, false, false};

/// The most samples a heightfield may have along each side: a heightfield holds at most
/// 4096 x 4096 heights (128 MiB of doubles), so no description makes a collider's storage, or a
/// step's search of its cells, unbounded. validate() enforces it, and the scene loader copies no
/// grid larger.
inline constexpr std::size_t kMaxHeightfieldSide = 4096;

/// The shortest decimal text that reads back as `value`; "nan", "inf", "-inf".
std::string format_number(double value);

void check_settings(const WorldSettings& settings, std::size_t explicit_particles,
                    std::vector<DescError>& out);
/// `collisions`: whether the world has [collisions] (a particle's own radius needs it).
void check_particle(const ParticleDesc& particle, bool collisions, const std::string& path,
                    std::vector<DescError>& out);
/// Every field of the force by its schema's rule (world_desc.h), as check_collider.
void check_force(const ForceDesc& force, const std::string& path, std::vector<DescError>& out);
void check_plane(const PlaneDesc& plane, const std::string& path, std::vector<DescError>& out);
/// [collisions], the particles' radii of their own (at most kMaxRadii of them), and the room
/// the hollow colliders keep for the largest radius.
void check_collisions(const WorldDesc& desc, std::vector<DescError>& out);
/// Whether each hollow collider of desc holds a ball of this radius; `path`'s radius if not.
void check_room(const WorldDesc& desc, double radius, const std::string& path,
                std::vector<DescError>& out);
/// Every field of the collider by its schema's rule: numbers finite, then Positive, NonNegative,
/// UnitInterval, AllPositive (each component), Direction (non-zero, normalisable) and Grid (at
/// least 2 x 2 and at most kMaxHeightfieldSide a side, rows of equal length).
void check_collider(const ColliderDesc& collider, const std::string& path,
                    std::vector<DescError>& out);
/// `emitter_count`: how many emitters the world has with this one, so that parent <
/// emitter_count.
void check_emitter(const EmitterDesc& emitter, std::size_t emitter_count, const std::string& path,
                   std::vector<DescError>& out);

}  // namespace gust::detail
