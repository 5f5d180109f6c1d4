// RAII handles for GL objects, and shader program building. Internal to gust::render.
//
// A handle remembers the GlApi of its context and deletes its object when destroyed; the
// context must still exist then (the Renderer that owns the handles is destroyed before its
// GlContext) and be current.
#pragma once

#include <string_view>
#include <utility>

#include "engine/render/gl_api.h"
#include "engine/render/result.h"

namespace gust::render {

class GlObject {
public:
    using DeleteFn = void (*)(const GlApi&, GLuint);

    GlObject() = default;
    GlObject(const GlApi& gl, GLuint id, DeleteFn del) : gl_(&gl), id_(id), delete_(del) {}
    ~GlObject() { reset(); }
    GlObject(GlObject&& o) noexcept
        : gl_(o.gl_), id_(std::exchange(o.id_, 0)), delete_(o.delete_) {}
    GlObject& operator=(GlObject&& o) noexcept {
        if (this != &o) {
            reset();
            gl_ = o.gl_;
            id_ = std::exchange(o.id_, 0);
            delete_ = o.delete_;
        }
        return *this;
    }
    GlObject(const GlObject&) = delete;
    GlObject& operator=(const GlObject&) = delete;

    GLuint id() const { return id_; }
    explicit operator bool() const { return id_ != 0; }

    void reset() {
        if (id_ != 0) {
            delete_(*gl_, id_);
            id_ = 0;
        }
    }

private:
    const GlApi* gl_ = nullptr;
    GLuint id_ = 0;
    DeleteFn delete_ = nullptr;
};

GlObject make_buffer(const GlApi& gl);
GlObject make_vertex_array(const GlApi& gl);
GlObject make_framebuffer(const GlApi& gl);
GlObject make_renderbuffer(const GlApi& gl);
GlObject make_texture(const GlApi& gl);

/// A GLSL source and the file it came from (for messages).
struct ShaderSource {
    std::string_view path;  ///< e.g. "shaders/particle.vert"
    std::string_view text;
};

/// Compiles and links a program; the error carries the file name and the driver's log, e.g.
/// "shaders/particle.frag: error: 0:12(3): error: `foo' undeclared".
Result<GlObject> build_program(const GlApi& gl, const ShaderSource& vertex,
                               const ShaderSource& fragment);

}  // namespace gust::render
