// Draws particles, planes and line segments into an off-screen frame. Knows nothing of physics:
// it takes spans of positions, colours and sizes.
//
// A frame:
//
//     renderer.begin_frame({.width = 1280, .height = 720, .camera = camera});
//     renderer.draw_plane({.point = {0, 0, 0}, .normal = {0, 1, 0}, .half_size = 10});
//     renderer.draw_lines({.endpoints = spring_ends, .colours = {&white, 1}});
//     renderer.draw_particles({.positions = xyz, .colours = colours, .sizes = sizes});
//     if (Status s = renderer.end_frame(); !s) { ... }
//     renderer.read_pixels(image);
//
// draw_* copy what they are given (the spans need to live only for the call); end_frame draws it
// all in a fixed order, whatever the order of the calls: planes and lines first (opaque, writing
// depth), then strips (additive ones, then "over" ones, each in submission order), then additive
// particles in submission order, then alpha-blended particles of every batch together, sorted
// back to front. Strips and particles test depth but do not write it.
//
// A clear colour with alpha below 1 gives frames with straight alpha: coverage where something
// was drawn, 0 where nothing was (premultiplied inside, turned straight on reading; end_frame).
//
// Pixels are a pure function of the calls: no clock, no multisampling, dithering off, and every
// sort has a total order. The context must be current on the calling thread; the Renderer must be
// destroyed before its GlContext.
#pragma once

#include <cstdint>
#include <memory>
#include <span>

#include "engine/render/camera.h"
#include "engine/render/gl_context.h"
#include "engine/render/image.h"
#include "engine/render/result.h"
#include "gust/vec3.h"

namespace gust::render {

struct FrameSettings {
    /// Frame size (unit: px), >= 1.
    int width = 1280;
    int height = 720;
    /// The background, straight alpha. With alpha below 255 the frame is transparent there:
    /// read_pixels gives straight alpha that shows what was drawn, so that the frame composited
    /// "over" an image is what would have been drawn over it (end_frame says where exactly).
    Rgba8 clear_colour = rgba8(16, 18, 24);
    Camera camera;
    /// Direction towards the light that shades planes (normalised by the renderer).
    Vec3f light_direction{0.35f, 1.0f, 0.6f};
};

enum class BlendMode {
    /// colour * alpha added to the frame: sparks, water. Order-independent.
    Additive,
    /// Composited "over" the frame, back to front: smoke, dust.
    Alpha,
};

struct ParticleBatch {
    /// x, y, z per particle, interleaved (unit: m); size() / 3 particles.
    std::span<const float> positions;
    /// One colour per particle, or a single colour for all.
    std::span<const Rgba8> colours;
    /// Diameter per particle (unit: m), or a single diameter for all. Drawn with perspective,
    /// at least one pixel (smaller particles fade by their area), at most the largest point
    /// size the GL allows (255 px on llvmpipe).
    std::span<const float> sizes;
    BlendMode blend = BlendMode::Additive;
    /// Fraction of the radius over which a sprite fades to transparent at its rim, in [0, 1]:
    /// 0 is a hard disc, 1 fades from the centre. Not used by textured sprites.
    float softness = 0.6f;
    /// A texture of Renderer::create_texture, or 0 for the soft round sprite. A textured sprite
    /// is the texture (its square) times the particle's colour, channel by channel, alpha too.
    std::uint32_t texture = 0;
    /// The texture as a flipbook of columns x rows frames of equal size, numbered row by row
    /// from the top left (>= 1 each; 1 x 1: the whole texture).
    int flipbook_columns = 1;
    int flipbook_rows = 1;
    /// One frame number per particle, or one for all, or none (frame 0); taken modulo the
    /// flipbook's frame count.
    std::span<const std::uint32_t> frames{};
};

struct Plane {
    /// A point on the plane, the centre of the drawn square (unit: m).
    Vec3f point{0.0f, 0.0f, 0.0f};
    /// Unit normal, the side the plane is seen (and collided) from.
    Vec3f normal{0.0f, 1.0f, 0.0f};
    /// Half the side of the drawn square (unit: m). Its edges run along world x and z for a
    /// floor (normal near y); otherwise along world y and the horizontal in the plane.
    float half_size = 10.0f;
    Rgba8 colour = rgba8(90, 96, 110);
    /// Distance between grid lines (unit: m); 0 for none. Lines pass through `point`.
    float grid_spacing = 1.0f;
    Rgba8 grid_colour = rgba8(40, 44, 52);
    /// Drawn from behind too. One-sided planes vanish when the camera is behind them, so the
    /// camera can look into a box through its near wall.
    bool two_sided = false;
};

struct LineBatch {
    /// Segments as x0 y0 z0 x1 y1 z1, interleaved (unit: m); size() / 6 segments. One pixel
    /// wide.
    std::span<const float> endpoints;
    /// One colour per segment, or a single colour for all.
    std::span<const Rgba8> colours;
};

/// Line strips with a colour per vertex, linear between vertices (trails behind particles):
/// strip k is the next counts[k] vertices. One pixel wide; blended like particles (additive or
/// "over", in submission order), depth-tested, writing no depth.
struct StripBatch {
    /// x, y, z per vertex, interleaved (unit: m); size() / 3 vertices.
    std::span<const float> positions;
    /// One colour per vertex, straight alpha.
    std::span<const Rgba8> colours;
    /// Vertices of each strip, in order; their sum is the vertex count. A strip of fewer than
    /// two vertices draws nothing.
    std::span<const std::uint32_t> counts;
    BlendMode blend = BlendMode::Additive;
};

/// Counts of what the last end_frame drew.
struct RenderStats {
    std::uint64_t additive_particles = 0;
    std::uint64_t alpha_particles = 0;
    std::uint64_t planes = 0;
    std::uint64_t segments = 0;
    std::uint64_t strip_segments = 0;
};

class Renderer {
public:
    /// Compiles the shaders and sets up buffers on `context`, which must be current. Fails with
    /// the shader's file name and the driver's log.
    static Result<Renderer> create(GlContext& context);

    /// Keeps `image` (straight alpha, rows top first) as a sprite texture for ParticleBatch and
    /// returns its number (>= 1), valid as long as the renderer. Sampled bilinearly, without
    /// mipmaps (the same pixels on any driver that filters exactly), clamped at each flipbook
    /// frame's edge. Fails on an empty image or one larger than the GL allows.
    Result<std::uint32_t> create_texture(const Image& image);

    Renderer(Renderer&&) noexcept;
    Renderer& operator=(Renderer&&) noexcept;
    ~Renderer();

    /// Starts a frame: forgets what earlier frames drew, sets size, clear colour and camera.
    void begin_frame(const FrameSettings& settings);

    void draw_plane(const Plane& plane);
    void draw_lines(const LineBatch& lines);
    void draw_particles(const ParticleBatch& particles);
    void draw_strips(const StripBatch& strips);

    /// Draws the frame into the renderer's framebuffer. Fails on spans of mismatched lengths
    /// given to draw_* (those batches are skipped), or on a GL error.
    Status end_frame();

    /// The last frame's pixels, rows top first; reuses `out`'s buffer when it is large enough.
    void read_pixels(Image& out);
    Image read_pixels();

    /// Copies the last frame to the window (SDL), scaled to width x height px; then call
    /// GlContext::swap_buffers.
    void blit_to_window(int width, int height);

    const RenderStats& stats() const;

private:
    struct Impl;
    explicit Renderer(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace gust::render
