#include "engine/render/gl_api.h"

#include <cstdio>

namespace gust::render {

std::string load_gl_api(GlApi& api, GlProcLoader loader, void* user) {
    std::string missing;
#define GUST_GL_LOAD(type, name)                                 \
    api.name = reinterpret_cast<type>(loader("gl" #name, user)); \
    if (api.name == nullptr) {                                   \
        missing += missing.empty() ? "gl" #name : ", gl" #name;  \
    }
    GUST_GL_FUNCTIONS(GUST_GL_LOAD)
#undef GUST_GL_LOAD
    return missing;
}

void load_gl_api_from_epoxy(GlApi& api) {
    // epoxy_glFoo starts as a trampoline that resolves on its first call (for the context
    // current then) and rewrites itself; the copy keeps calling the trampoline, which forwards.
#define GUST_GL_EPOXY(type, name) api.name = epoxy_gl##name;
    GUST_GL_FUNCTIONS(GUST_GL_EPOXY)
#undef GUST_GL_EPOXY
}

std::string gl_error_name(GLenum error) {
    switch (error) {
        case GL_NO_ERROR:
            return "GL_NO_ERROR";
        case GL_INVALID_ENUM:
            return "GL_INVALID_ENUM";
        case GL_INVALID_VALUE:
            return "GL_INVALID_VALUE";
        case GL_INVALID_OPERATION:
            return "GL_INVALID_OPERATION";
        case GL_INVALID_FRAMEBUFFER_OPERATION:
            return "GL_INVALID_FRAMEBUFFER_OPERATION";
        case GL_OUT_OF_MEMORY:
            return "GL_OUT_OF_MEMORY";
        default: {
            char buf[16];
            std::snprintf(buf, sizeof buf, "0x%04x", unsigned(error));
            return buf;
        }
    }
}

}  // namespace gust::render
