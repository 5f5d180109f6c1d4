#include "engine/render/renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "engine/render/gl_api.h"
#include "engine/render/gl_objects.h"
#include "gust_generated/embedded_shaders.h"

namespace gust::render {

namespace {

/// One particle as the vertex shader reads it (24 bytes).
struct ParticleVertex {
    float x, y, z;
    float size;  // m
    std::uint32_t colour;
    float softness;
};
static_assert(sizeof(ParticleVertex) == 24);

/// One line endpoint (16 bytes).
struct LineVertex {
    float x, y, z;
    std::uint32_t colour;
};
static_assert(sizeof(LineVertex) == 16);

/// Two unit axes spanning the plane with unit normal n: along world x and z for a floor or a
/// ceiling, otherwise along the horizontal and world y (projected into the plane).
void plane_axes(const Vec3f& n, Vec3f& u, Vec3f& v) {
    if (std::fabs(n.y) > 0.9f) {
        const Vec3f x{1.0f, 0.0f, 0.0f};
        u = normalized(x - n * dot(n, x));
        v = cross(n, u);
    } else {
        const Vec3f y{0.0f, 1.0f, 0.0f};
        v = normalized(y - n * dot(n, y));
        u = cross(v, n);
    }
}

void set_colour(const GlApi& gl, GLint location, Rgba8 c) {
    gl.Uniform4f(location, float(red(c)) / 255.0f, float(green(c)) / 255.0f,
                 float(blue(c)) / 255.0f, float(alpha(c)) / 255.0f);
}

void set_vec3(const GlApi& gl, GLint location, const Vec3f& v) {
    gl.Uniform3f(location, v.x, v.y, v.z);
}

/// A span of one value or one per item; the `i`-th item's value.
template <typename T>
T per_item(std::span<const T> values, std::size_t i) {
    return values.size() == 1 ? values[0] : values[i];
}

/// Binds a streaming buffer and makes it hold at least `bytes`, growing it by half again when
/// too small. Not orphaned each frame: end_frame waits for the GL (glFinish), so no draw can still
/// be reading it when the next frame's data goes in.
void reserve(const GlApi& gl, GLuint buffer, std::size_t& capacity, std::size_t bytes) {
    gl.BindBuffer(GL_ARRAY_BUFFER, buffer);
    if (bytes > capacity) {
        capacity = std::max(bytes, capacity + capacity / 2);
        gl.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(capacity), nullptr, GL_STREAM_DRAW);
    }
}

template <typename T>
void upload(const GlApi& gl, std::size_t offset_items, const std::vector<T>& items) {
    if (!items.empty()) {
        gl.BufferSubData(GL_ARRAY_BUFFER, GLintptr(offset_items * sizeof(T)),
                         GLsizeiptr(items.size() * sizeof(T)), items.data());
    }
}

}  // namespace

struct Renderer::Impl {
    explicit Impl(GlContext& context) : gl(context.gl()) {}

    const GlApi& gl;

    GlObject particle_program;
    GlObject plane_program;
    GlObject line_program;
    struct {
        GLint view, projection, pixels_per_metre, max_point_size, near_m;
    } particle_uniforms{};
    struct {
        GLint view_projection, point, axis_u, axis_v, half_size, normal, light_direction, camera,
            colour, grid_colour, grid_spacing;
    } plane_uniforms{};
    struct {
        GLint view_projection;
    } line_uniforms{};

    GlObject particle_vao, particle_vbo;
    GlObject line_vao, line_vbo;
    GlObject plane_vao, plane_vbo;
    std::size_t particle_capacity = 0;  // bytes
    std::size_t line_capacity = 0;      // bytes

    GlObject framebuffer, colour_buffer, depth_buffer;
    int framebuffer_width = 0;
    int framebuffer_height = 0;
    float max_point_size = 1.0f;  // px
    int max_renderbuffer_size = 0;

    FrameSettings frame;
    bool frame_valid = false;
    std::vector<Plane> planes;
    std::vector<ParticleVertex> additive;
    std::vector<ParticleVertex> blended;
    std::vector<ParticleVertex> sorted;
    std::vector<std::pair<float, std::uint32_t>> sort_keys;
    std::vector<LineVertex> lines;
    std::string errors;
    RenderStats stats;

    void add_error(const std::string& message) {
        if (!errors.empty()) {
            errors += "; ";
        }
        errors += message;
    }

    Status init();
    Status ensure_framebuffer(int width, int height);
    void sort_blended(const Vec3f& eye, const Vec3f& forward);
    void draw_planes(const Mat4& view_projection, const Vec3f& light);
};

Status Renderer::Impl::init() {
    struct ProgramSpec {
        GlObject* program;
        const ShaderSource& vertex;
        const ShaderSource& fragment;
    };
    const ProgramSpec specs[] = {
        {&particle_program, shaders::kParticleVert, shaders::kParticleFrag},
        {&plane_program, shaders::kPlaneVert, shaders::kPlaneFrag},
        {&line_program, shaders::kLineVert, shaders::kLineFrag},
    };
    for (const ProgramSpec& spec : specs) {
        Result<GlObject> program = build_program(gl, spec.vertex, spec.fragment);
        if (!program) {
            return Status::failure(program.error());
        }
        *spec.program = std::move(program).value();
    }
    auto loc = [&](const GlObject& program, const char* name) {
        return gl.GetUniformLocation(program.id(), name);
    };
    particle_uniforms = {loc(particle_program, "u_view"), loc(particle_program, "u_projection"),
                         loc(particle_program, "u_pixels_per_metre"),
                         loc(particle_program, "u_max_point_size"),
                         loc(particle_program, "u_near")};
    plane_uniforms = {loc(plane_program, "u_view_projection"), loc(plane_program, "u_point"),
                      loc(plane_program, "u_axis_u"),          loc(plane_program, "u_axis_v"),
                      loc(plane_program, "u_half_size"),       loc(plane_program, "u_normal"),
                      loc(plane_program, "u_light_direction"), loc(plane_program, "u_camera"),
                      loc(plane_program, "u_colour"),          loc(plane_program, "u_grid_colour"),
                      loc(plane_program, "u_grid_spacing")};
    line_uniforms = {loc(line_program, "u_view_projection")};

    // Particles: position, size, colour (an integer attribute, unpacked in the shader so that
    // 0xRRGGBBAA means the same on any byte order), softness.
    particle_vao = make_vertex_array(gl);
    particle_vbo = make_buffer(gl);
    gl.BindVertexArray(particle_vao.id());
    gl.BindBuffer(GL_ARRAY_BUFFER, particle_vbo.id());
    constexpr auto kParticleStride = GLsizei(sizeof(ParticleVertex));
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, kParticleStride,
                           reinterpret_cast<const void*>(offsetof(ParticleVertex, x)));
    gl.EnableVertexAttribArray(1);
    gl.VertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, kParticleStride,
                           reinterpret_cast<const void*>(offsetof(ParticleVertex, size)));
    gl.EnableVertexAttribArray(2);
    gl.VertexAttribIPointer(2, 1, GL_UNSIGNED_INT, kParticleStride,
                            reinterpret_cast<const void*>(offsetof(ParticleVertex, colour)));
    gl.EnableVertexAttribArray(3);
    gl.VertexAttribPointer(3, 1, GL_FLOAT, GL_FALSE, kParticleStride,
                           reinterpret_cast<const void*>(offsetof(ParticleVertex, softness)));

    line_vao = make_vertex_array(gl);
    line_vbo = make_buffer(gl);
    gl.BindVertexArray(line_vao.id());
    gl.BindBuffer(GL_ARRAY_BUFFER, line_vbo.id());
    constexpr auto kLineStride = GLsizei(sizeof(LineVertex));
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, kLineStride,
                           reinterpret_cast<const void*>(offsetof(LineVertex, x)));
    gl.EnableVertexAttribArray(1);
    gl.VertexAttribIPointer(1, 1, GL_UNSIGNED_INT, kLineStride,
                            reinterpret_cast<const void*>(offsetof(LineVertex, colour)));

    // Planes: the unit square as a triangle strip, scaled by uniforms.
    plane_vao = make_vertex_array(gl);
    plane_vbo = make_buffer(gl);
    gl.BindVertexArray(plane_vao.id());
    gl.BindBuffer(GL_ARRAY_BUFFER, plane_vbo.id());
    constexpr float kCorners[] = {-1.0f, -1.0f, 1.0f, -1.0f, -1.0f, 1.0f, 1.0f, 1.0f};
    gl.BufferData(GL_ARRAY_BUFFER, sizeof kCorners, kCorners, GL_STATIC_DRAW);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
    gl.BindVertexArray(0);

    GLfloat point_range[2] = {1.0f, 1.0f};
    gl.GetFloatv(GL_POINT_SIZE_RANGE, point_range);
    max_point_size = std::max(point_range[1], 1.0f);
    gl.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_renderbuffer_size);

    if (const GLenum e = gl.GetError(); e != GL_NO_ERROR) {
        return Status::failure("renderer setup: " + gl_error_name(e));
    }
    return {};
}

Status Renderer::Impl::ensure_framebuffer(int width, int height) {
    if (framebuffer && width == framebuffer_width && height == framebuffer_height) {
        return {};
    }
    framebuffer = make_framebuffer(gl);
    colour_buffer = make_renderbuffer(gl);
    depth_buffer = make_renderbuffer(gl);
    // Single-sampled on purpose: multisample resolve differs between drivers.
    gl.BindRenderbuffer(GL_RENDERBUFFER, colour_buffer.id());
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    gl.BindRenderbuffer(GL_RENDERBUFFER, depth_buffer.id());
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    gl.BindFramebuffer(GL_FRAMEBUFFER, framebuffer.id());
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                               colour_buffer.id());
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                               depth_buffer.id());
    const GLenum draw_buffer = GL_COLOR_ATTACHMENT0;
    gl.DrawBuffers(1, &draw_buffer);
    const GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
        framebuffer.reset();
        return Status::failure("framebuffer " + std::to_string(width) + "x" +
                               std::to_string(height) + " incomplete (" + gl_error_name(status) +
                               ")");
    }
    framebuffer_width = width;
    framebuffer_height = height;
    return {};
}

// Back to front by distance along the view direction. The key order is total (ties by
// submission index; NaN positions go last), so the frame never depends on the sort algorithm.
void Renderer::Impl::sort_blended(const Vec3f& eye, const Vec3f& forward) {
    sort_keys.resize(blended.size());
    for (std::size_t i = 0; i < blended.size(); ++i) {
        const ParticleVertex& p = blended[i];
        float depth =
            (p.x - eye.x) * forward.x + (p.y - eye.y) * forward.y + (p.z - eye.z) * forward.z;
        if (std::isnan(depth)) {
            depth = -std::numeric_limits<float>::infinity();
        }
        sort_keys[i] = {depth, std::uint32_t(i)};
    }
    std::sort(sort_keys.begin(), sort_keys.end(), [](const auto& a, const auto& b) {
        return a.first > b.first || (a.first == b.first && a.second < b.second);
    });
    sorted.resize(blended.size());
    for (std::size_t i = 0; i < sort_keys.size(); ++i) {
        sorted[i] = blended[sort_keys[i].second];
    }
}

void Renderer::Impl::draw_planes(const Mat4& view_projection, const Vec3f& light) {
    const auto& u = plane_uniforms;
    gl.UseProgram(plane_program.id());
    gl.BindVertexArray(plane_vao.id());
    gl.UniformMatrix4fv(u.view_projection, 1, GL_FALSE, view_projection.m.data());
    set_vec3(gl, u.light_direction, light);
    set_vec3(gl, u.camera, frame.camera.position);
    for (const Plane& plane : planes) {
        const Vec3f n = normalized(plane.normal);
        if (!plane.two_sided && dot(frame.camera.position - plane.point, n) <= 0.0f) {
            continue;  // seen from behind
        }
        Vec3f axis_u, axis_v;
        plane_axes(n, axis_u, axis_v);
        set_vec3(gl, u.point, plane.point);
        set_vec3(gl, u.axis_u, axis_u);
        set_vec3(gl, u.axis_v, axis_v);
        set_vec3(gl, u.normal, n);
        gl.Uniform1f(u.half_size, plane.half_size);
        set_colour(gl, u.colour, plane.colour);
        set_colour(gl, u.grid_colour, plane.grid_colour);
        gl.Uniform1f(u.grid_spacing, plane.grid_spacing);
        gl.DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
        ++stats.planes;
    }
}

Result<Renderer> Renderer::create(GlContext& context) {
    auto impl = std::make_unique<Impl>(context);
    if (Status s = impl->init(); !s) {
        return Result<Renderer>::failure(s.error());
    }
    return Renderer(std::move(impl));
}

Renderer::Renderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;
Renderer::~Renderer() = default;

void Renderer::begin_frame(const FrameSettings& settings) {
    Impl& r = *impl_;
    r.frame = settings;
    r.planes.clear();
    r.additive.clear();
    r.blended.clear();
    r.lines.clear();
    r.errors.clear();
    r.stats = {};
    const Camera& c = settings.camera;
    const Vec3f view = c.target - c.position;
    r.frame_valid = false;
    if (settings.width < 1 || settings.height < 1 || settings.width > r.max_renderbuffer_size ||
        settings.height > r.max_renderbuffer_size) {
        r.add_error("begin_frame: frame size " + std::to_string(settings.width) + "x" +
                    std::to_string(settings.height) + " outside 1.." +
                    std::to_string(r.max_renderbuffer_size));
    } else if (!is_finite(c.position) || !is_finite(c.target) || length_squared(view) == 0.0f) {
        r.add_error("begin_frame: camera position and target must be finite and differ");
    } else if (length_squared(cross(view, c.up)) == 0.0f) {
        r.add_error("begin_frame: camera up is parallel to the view direction");
    } else if (!(c.fov_y_deg > 0.0f && c.fov_y_deg < 180.0f) ||
               !(c.near_m > 0.0f && c.near_m < c.far_m)) {
        r.add_error("begin_frame: camera needs 0 < fov_y_deg < 180 and 0 < near_m < far_m");
    } else {
        r.frame_valid = true;
    }
}

void Renderer::draw_plane(const Plane& plane) {
    Impl& r = *impl_;
    if (!is_finite(plane.point) || !is_finite(plane.normal) ||
        length_squared(plane.normal) == 0.0f || !(plane.half_size > 0.0f) ||
        !(plane.grid_spacing >= 0.0f)) {
        r.add_error(
            "draw_plane: needs a finite point, a non-zero normal, half_size > 0 and "
            "grid_spacing >= 0");
        return;
    }
    r.planes.push_back(plane);
}

void Renderer::draw_lines(const LineBatch& batch) {
    Impl& r = *impl_;
    const std::size_t n = batch.endpoints.size() / 6;
    if (batch.endpoints.size() % 6 != 0) {
        r.add_error("draw_lines: " + std::to_string(batch.endpoints.size()) +
                    " endpoint floats, not a multiple of 6");
        return;
    }
    if (n == 0) {
        return;
    }
    if (batch.colours.size() != 1 && batch.colours.size() != n) {
        r.add_error("draw_lines: " + std::to_string(batch.colours.size()) + " colours for " +
                    std::to_string(n) + " segments (give 1 or one each)");
        return;
    }
    const float* e = batch.endpoints.data();
    for (std::size_t i = 0; i < n; ++i) {
        const Rgba8 colour = per_item(batch.colours, i);
        r.lines.push_back({e[6 * i], e[6 * i + 1], e[6 * i + 2], colour});
        r.lines.push_back({e[6 * i + 3], e[6 * i + 4], e[6 * i + 5], colour});
    }
}

void Renderer::draw_particles(const ParticleBatch& batch) {
    Impl& r = *impl_;
    const std::size_t n = batch.positions.size() / 3;
    if (batch.positions.size() % 3 != 0) {
        r.add_error("draw_particles: " + std::to_string(batch.positions.size()) +
                    " position floats, not a multiple of 3");
        return;
    }
    if (n == 0) {
        return;
    }
    if (batch.colours.size() != 1 && batch.colours.size() != n) {
        r.add_error("draw_particles: " + std::to_string(batch.colours.size()) + " colours for " +
                    std::to_string(n) + " particles (give 1 or one each)");
        return;
    }
    if (batch.sizes.size() != 1 && batch.sizes.size() != n) {
        r.add_error("draw_particles: " + std::to_string(batch.sizes.size()) + " sizes for " +
                    std::to_string(n) + " particles (give 1 or one each)");
        return;
    }
    const float softness = std::clamp(batch.softness, 0.0f, 1.0f);
    std::vector<ParticleVertex>& out = batch.blend == BlendMode::Additive ? r.additive : r.blended;
    const float* p = batch.positions.data();
    for (std::size_t i = 0; i < n; ++i) {
        out.push_back({p[3 * i], p[3 * i + 1], p[3 * i + 2], per_item(batch.sizes, i),
                       per_item(batch.colours, i), softness});
    }
}

Status Renderer::end_frame() {
    Impl& r = *impl_;
    const GlApi& gl = r.gl;
    if (!r.frame_valid) {
        return Status::failure(r.errors);
    }
    if (Status s = r.ensure_framebuffer(r.frame.width, r.frame.height); !s) {
        r.add_error(s.error());
        return Status::failure(r.errors);
    }
    const Camera& camera = r.frame.camera;
    const Vec3f forward = forward_direction(camera);
    const Mat4 view = view_matrix(camera);
    // Drawn upside down (clip y negated), so that glReadPixels, which returns the bottom row
    // first, gives the image top row first with no copy.
    Mat4 flip = Mat4::identity();
    flip(1, 1) = -1.0f;
    const Mat4 unflipped = projection_matrix(camera, float(r.frame.width) / float(r.frame.height));
    const float focal = unflipped(1, 1);  // 1 / tan(fov_y / 2)
    const Mat4 projection = flip * unflipped;
    const Mat4 view_projection = projection * view;
    Vec3f light = r.frame.light_direction;
    light = length_squared(light) > 0.0f ? normalized(light) : Vec3f{0.0f, 1.0f, 0.0f};

    gl.BindFramebuffer(GL_FRAMEBUFFER, r.framebuffer.id());
    gl.Viewport(0, 0, r.frame.width, r.frame.height);
    gl.Disable(GL_DITHER);
    gl.Disable(GL_CULL_FACE);
    gl.Enable(GL_DEPTH_TEST);
    gl.DepthFunc(GL_LESS);
    gl.DepthMask(GL_TRUE);
    gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    const Rgba8 clear = r.frame.clear_colour;
    gl.ClearColor(float(red(clear)) / 255.0f, float(green(clear)) / 255.0f,
                  float(blue(clear)) / 255.0f, float(alpha(clear)) / 255.0f);
    gl.ClearDepth(1.0);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

    // Opaque: planes, then lines (blended over what is behind them, writing depth). The
    // destination alpha is kept as cleared in every blended pass.
    gl.Disable(GL_BLEND);
    if (!r.planes.empty()) {
        r.draw_planes(view_projection, light);
    }
    gl.Enable(GL_BLEND);
    gl.BlendEquation(GL_FUNC_ADD);
    if (!r.lines.empty()) {
        gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
        reserve(gl, r.line_vbo.id(), r.line_capacity, r.lines.size() * sizeof(LineVertex));
        upload(gl, 0, r.lines);
        gl.UseProgram(r.line_program.id());
        gl.UniformMatrix4fv(r.line_uniforms.view_projection, 1, GL_FALSE, view_projection.m.data());
        gl.BindVertexArray(r.line_vao.id());
        gl.DrawArrays(GL_LINES, 0, GLsizei(r.lines.size()));
        r.stats.segments = r.lines.size() / 2;
    }

    // Particles: depth-tested against the opaque scene, writing no depth.
    if (!r.additive.empty() || !r.blended.empty()) {
        r.sort_blended(camera.position, forward);
        const std::size_t total = r.additive.size() + r.sorted.size();
        reserve(gl, r.particle_vbo.id(), r.particle_capacity, total * sizeof(ParticleVertex));
        upload(gl, 0, r.additive);
        upload(gl, r.additive.size(), r.sorted);

        const auto& u = r.particle_uniforms;
        gl.UseProgram(r.particle_program.id());
        gl.UniformMatrix4fv(u.view, 1, GL_FALSE, view.m.data());
        gl.UniformMatrix4fv(u.projection, 1, GL_FALSE, projection.m.data());
        gl.Uniform1f(u.pixels_per_metre, 0.5f * float(r.frame.height) * focal);
        gl.Uniform1f(u.max_point_size, r.max_point_size);
        gl.Uniform1f(u.near_m, camera.near_m);
        gl.Enable(GL_PROGRAM_POINT_SIZE);
        gl.DepthMask(GL_FALSE);
        gl.BindVertexArray(r.particle_vao.id());
        if (!r.additive.empty()) {
            gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE, GL_ZERO, GL_ONE);
            gl.DrawArrays(GL_POINTS, 0, GLsizei(r.additive.size()));
        }
        if (!r.sorted.empty()) {
            gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
            gl.DrawArrays(GL_POINTS, GLint(r.additive.size()), GLsizei(r.sorted.size()));
        }
        gl.DepthMask(GL_TRUE);
        r.stats.additive_particles = r.additive.size();
        r.stats.alpha_particles = r.sorted.size();
    }
    gl.BindVertexArray(0);
    gl.Disable(GL_BLEND);
    // Wait for the rasteriser here, so that the time of drawing is spent in end_frame and
    // read_pixels measures only the copy (llvmpipe rasterises when the commands are flushed).
    gl.Finish();

    for (GLenum e = gl.GetError(); e != GL_NO_ERROR; e = gl.GetError()) {
        r.add_error("end_frame: " + gl_error_name(e));
    }
    return r.errors.empty() ? Status() : Status::failure(r.errors);
}

void Renderer::read_pixels(Image& out) {
    Impl& r = *impl_;
    const GlApi& gl = r.gl;
    out.width = r.framebuffer_width;
    out.height = r.framebuffer_height;
    out.rgba.resize(out.byte_size());
    if (!r.framebuffer) {
        return;
    }
    gl.BindFramebuffer(GL_FRAMEBUFFER, r.framebuffer.id());
    gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl.ReadPixels(0, 0, out.width, out.height, GL_RGBA, GL_UNSIGNED_BYTE, out.rgba.data());
}

Image Renderer::read_pixels() {
    Image image;
    read_pixels(image);
    return image;
}

void Renderer::blit_to_window(int width, int height) {
    Impl& r = *impl_;
    const GlApi& gl = r.gl;
    if (!r.framebuffer) {
        return;
    }
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, r.framebuffer.id());
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    // The frame is stored upside down (see end_frame): flip it back.
    gl.BlitFramebuffer(0, 0, r.framebuffer_width, r.framebuffer_height, 0, height, width, 0,
                       GL_COLOR_BUFFER_BIT, GL_LINEAR);
    gl.BindFramebuffer(GL_FRAMEBUFFER, r.framebuffer.id());
}

const RenderStats& Renderer::stats() const {
    return impl_->stats;
}

}  // namespace gust::render
