// SceneDesc: a scene file as plain data. The physics part is a gust::WorldDesc that World<T>
// is built from; the camera and the look are for the renderer; `source` remembers where in the
// file every table and key was, so later checks (and the programs that use a scene) can point
// at the line that caused them. docs/scene-format.md documents every key.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gust/diagnostic.h"
#include "gust/vec3.h"
#include "gust/world_desc.h"

namespace gust::scene {

/// The [camera] table. Angles are in degrees, as in the file.
struct CameraDesc {
    Vec3d position{0.0, 2.0, 8.0};  // m, the eye
    Vec3d target{0.0, 1.0, 0.0};    // m, the point looked at; != position
    Vec3d up{0.0, 1.0, 0.0};        // direction, not parallel to target - position
    double fov = 45.0;              // degrees in (0, 180), vertical field of view
    /// deg/s: the eye turns about the vertical line (parallel to +Y) through the target, by
    /// orbit * t at simulated time t, counter-clockwise seen from above (right-handed about +Y).
    double orbit = 0.0;
    double near = 0.05;  // m, > 0: near clipping distance
    double far = 500.0;  // m, > near: far clipping distance
};

/// A colour with straight (not premultiplied) alpha, each channel in [0, 1].
struct Rgba {
    double r = 1.0;
    double g = 1.0;
    double b = 1.0;
    double a = 1.0;
    friend bool operator==(const Rgba&, const Rgba&) = default;
};

/// One stop of a colour gradient: the colour at parameter t (see RenderDesc::color_by).
struct ColorStop {
    double t = 0.0;
    Rgba color;
    friend bool operator==(const ColorStop&, const ColorStop&) = default;
};

enum class BlendMode {
    Additive,  // sparks, water, plasma: colours add up, order does not matter
    Alpha,     // smoke, dust: "over" blending, drawn back to front
};

enum class ColorBy {
    Age,    // t = age / lifetime in [0, 1] (0 for particles that never die)
    Speed,  // t = |v| in m/s
};

/// How one emitter's particles are drawn on top of the scene's look (the `tint` and `size_scale`
/// keys of its [[emitters]] table): the gradient's colour times `tint`, channel by channel,
/// alpha too; the diameter times `size`.
struct EmitterLook {
    Rgba tint;
    double size = 1.0;  // > 0
    friend bool operator==(const EmitterLook&, const EmitterLook&) = default;
};

/// The [render] table: how the particles, walls and springs look.
struct RenderDesc {
    Rgba background{0.02, 0.02, 0.03, 1.0};
    BlendMode blend = BlendMode::Additive;
    double size_start = 0.05;  // m, > 0: particle diameter at birth
    double size_end = 0.05;    // m, > 0: at the end of its life (linear in age / lifetime)
    ColorBy color_by = ColorBy::Age;
    /// At least one stop, t non-decreasing; the colour is linear between stops and clamped to
    /// the first and last outside them.
    std::vector<ColorStop> gradient{ColorStop{0.0, Rgba{1.0, 1.0, 1.0, 1.0}}};
    Rgba plane_color{0.35, 0.37, 0.40, 1.0};
    double plane_size = 10.0;   // m, >= 0: half-width of the square drawn for each plane; 0 hides
    double grid_spacing = 1.0;  // m, >= 0: grid lines on the planes; 0: no grid
    Rgba spring_color{0.85, 0.85, 0.85, 1.0};
    /// s, in [0, kMaxTrailSeconds]: how far back each particle's path is drawn behind it, a
    /// line fading to transparent at this age; 0: no trail.
    double trail = 0.0;
    /// A PNG drawn as each particle's sprite, times its colour; empty: the soft round sprite.
    /// The path as the loader resolved it: relative ones from the scene file's directory, or
    /// as written when the load had LoadOptions::files. The loader checks that it is a PNG
    /// file; `gust run` decodes it (RGBA).
    std::string texture;
    /// The texture's bytes when the load took it from LoadOptions::files (a demo's texture,
    /// carried in the program), pointing into the bytes given there; empty when `texture` is
    /// read from the disk.
    std::span<const std::uint8_t> texture_bytes;
    /// The texture as a flipbook of columns x rows frames (each in [1, kMaxFlipbookSide]),
    /// numbered row by row from the top left, played once over each particle's life: frame =
    /// floor(age / lifetime * columns * rows); particles that never die show frame 0.
    std::uint32_t flipbook_columns = 1;
    std::uint32_t flipbook_rows = 1;
    /// By emitter index (WorldDesc::emitters order); the loader gives every emitter one. A scene
    /// built in code may give fewer: the particles of the others, and explicit or spawned ones,
    /// keep the plain look.
    std::vector<EmitterLook> emitters;
};

/// The most columns or rows of a [render] flipbook.
inline constexpr std::uint32_t kMaxFlipbookSide = 64;

/// The longest [render] trail (s). The view keeps at most 64 samples a particle, so a longer
/// trail would only be coarser, not longer, at any usual frame rate.
inline constexpr double kMaxTrailSeconds = 10.0;

/// Where one table of the file and each of its keys are.
struct TableSource {
    struct Key {
        Location key;                    // the key's first character
        Location value;                  // the value's first character
        std::vector<Location> elements;  // where each element starts, when the value is an array
        /// Where each element of element i starts, when the value is an array of arrays (a
        /// heightfield's rows): rows[i][j] is element j of row i. Empty otherwise.
        std::vector<std::vector<Location>> rows;
    };
    Location table;  // the [header] or [[header]] line, or the { of an inline table
    std::map<std::string, Key, std::less<>> keys;

    /// Where `name` was written, or the table's location when the file leaves it out.
    Location key(std::string_view name) const;
    /// Where the value of `name` starts, or the table's location when the file leaves it out.
    Location value(std::string_view name) const;
    /// Where element `index` of the array value of `name` starts ("velocity[1]", "bursts[2]"),
    /// or the value's location when it is not an array that long.
    Location element(std::string_view name, std::size_t index) const;
    /// Where element `column` of element `row` of an array of arrays starts
    /// ("heights[3][2]"), or element(name, row) when there is no such element.
    Location element(std::string_view name, std::size_t row, std::size_t column) const;
    bool has(std::string_view name) const { return keys.find(name) != keys.end(); }
};

/// The side table of locations, parallel to the descriptions: particles[i] is where
/// world.particles[i] came from, and so on.
struct SceneSource {
    std::string path;  // as given to load_scene / parse_scene
    TableSource simulation;
    TableSource collisions;
    TableSource camera;
    TableSource render;
    std::vector<TableSource> particles;
    std::vector<TableSource> springs;
    std::vector<TableSource> forces;
    std::vector<TableSource> planes;
    std::vector<TableSource> colliders;
    std::vector<TableSource> emitters;
};

/// The most steps a duration may come to (2^53: beyond it a step count is no longer exact as
/// a double, and the run would take centuries). A longer [simulation] duration is a located
/// error, a longer --duration a command-line one.
inline constexpr double kMaxDurationSteps = 9007199254740992.0;

/// The steps that cover `duration` at `dt`: the smallest N with N dt >= duration, where an N dt
/// within 1e-9 relative of it counts as reaching it (so 1 s at dt = 0.01 s is 100 steps, not
/// 101 because 0.01 is not exact in binary). nullopt when that is more than kMaxDurationSteps
/// or the numbers are not finite and >= 0 (dt > 0).
std::optional<std::uint64_t> steps_covering(double duration, double dt);

struct SceneDesc {
    WorldDesc world;
    CameraDesc camera;
    RenderDesc look;
    /// s, > 0: how long the scene is meant to run ([simulation] duration); `gust simulate`
    /// runs this long when given neither --steps nor --duration.
    double duration = 10.0;
    SceneSource source;
    std::vector<Diagnostic> warnings;  // in file order
};

}  // namespace gust::scene
