#include "engine/render/gl_objects.h"

#include <string>

namespace gust::render {

namespace {

GlObject make_named(const GlApi& gl, PFNGLGENBUFFERSPROC gen, GlObject::DeleteFn del) {
    GLuint id = 0;
    gen(1, &id);
    return GlObject(gl, id, del);
}

/// The driver's log, trimmed and on one line.
std::string one_line(std::string log) {
    while (!log.empty() && (log.back() == '\n' || log.back() == ' ' || log.back() == '\0')) {
        log.pop_back();
    }
    for (char& c : log) {
        if (c == '\n') {
            c = ' ';
        }
    }
    return log;
}

Result<GlObject> compile(const GlApi& gl, GLenum type, const ShaderSource& source) {
    GlObject shader(gl, gl.CreateShader(type),
                    [](const GlApi& g, GLuint id) { g.DeleteShader(id); });
    const GLchar* text = source.text.data();
    const auto length = GLint(source.text.size());
    gl.ShaderSource(shader.id(), 1, &text, &length);
    gl.CompileShader(shader.id());
    GLint ok = GL_FALSE;
    gl.GetShaderiv(shader.id(), GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
        GLint size = 0;
        gl.GetShaderiv(shader.id(), GL_INFO_LOG_LENGTH, &size);
        std::string log(std::size_t(size > 0 ? size : 1), '\0');
        gl.GetShaderInfoLog(shader.id(), GLsizei(log.size()), nullptr, log.data());
        return Result<GlObject>::failure(std::string(source.path) +
                                         ": error: " + one_line(std::move(log)));
    }
    return shader;
}

}  // namespace

GlObject make_buffer(const GlApi& gl) {
    return make_named(gl, gl.GenBuffers,
                      [](const GlApi& g, GLuint id) { g.DeleteBuffers(1, &id); });
}

GlObject make_vertex_array(const GlApi& gl) {
    return make_named(gl, gl.GenVertexArrays,
                      [](const GlApi& g, GLuint id) { g.DeleteVertexArrays(1, &id); });
}

GlObject make_texture(const GlApi& gl) {
    return make_named(gl, gl.GenTextures,
                      [](const GlApi& g, GLuint id) { g.DeleteTextures(1, &id); });
}

GlObject make_framebuffer(const GlApi& gl) {
    return make_named(gl, gl.GenFramebuffers,
                      [](const GlApi& g, GLuint id) { g.DeleteFramebuffers(1, &id); });
}

GlObject make_renderbuffer(const GlApi& gl) {
    return make_named(gl, gl.GenRenderbuffers,
                      [](const GlApi& g, GLuint id) { g.DeleteRenderbuffers(1, &id); });
}

Result<GlObject> build_program(const GlApi& gl, const ShaderSource& vertex,
                               const ShaderSource& fragment) {
    Result<GlObject> vs = compile(gl, GL_VERTEX_SHADER, vertex);
    if (!vs) {
        return vs;
    }
    Result<GlObject> fs = compile(gl, GL_FRAGMENT_SHADER, fragment);
    if (!fs) {
        return fs;
    }
    GlObject program(gl, gl.CreateProgram(),
                     [](const GlApi& g, GLuint id) { g.DeleteProgram(id); });
    gl.AttachShader(program.id(), vs->id());
    gl.AttachShader(program.id(), fs->id());
    gl.LinkProgram(program.id());
    GLint ok = GL_FALSE;
    gl.GetProgramiv(program.id(), GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
        GLint size = 0;
        gl.GetProgramiv(program.id(), GL_INFO_LOG_LENGTH, &size);
        std::string log(std::size_t(size > 0 ? size : 1), '\0');
        gl.GetProgramInfoLog(program.id(), GLsizei(log.size()), nullptr, log.data());
        return Result<GlObject>::failure(std::string(vertex.path) + " + " +
                                         std::string(fragment.path) +
                                         ": error: link: " + one_line(std::move(log)));
    }
    return program;
}

}  // namespace gust::render
