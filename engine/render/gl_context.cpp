#include "engine/render/gl_context.h"

#include <cstdio>

#include "engine/render/gl_api.h"
#include "engine/render/gl_context_backends.h"

namespace gust::render {

std::string_view backend_name(Backend backend) {
    switch (backend) {
        case Backend::Egl:
            return "egl";
        case Backend::EglDevice:
            return "egl-device";
        case Backend::OsMesa:
            return "osmesa";
        case Backend::Sdl:
            return "sdl";
    }
    return "unknown";
}

Result<std::vector<Backend>> parse_backends(std::string_view name) {
    if (name == "auto" || name.empty()) {
        return std::vector<Backend>(std::begin(kDefaultBackends), std::end(kDefaultBackends));
    }
    if (name == "egl") {
        return std::vector<Backend>{Backend::Egl, Backend::EglDevice};
    }
    if (name == "egl-surfaceless") {
        return std::vector<Backend>{Backend::Egl};
    }
    if (name == "egl-device") {
        return std::vector<Backend>{Backend::EglDevice};
    }
    if (name == "osmesa") {
        return std::vector<Backend>{Backend::OsMesa};
    }
    if (name == "sdl") {
        return std::vector<Backend>{Backend::Sdl};
    }
    return Result<std::vector<Backend>>::failure(
        "unknown backend '" + std::string(name) +
        "' (expected auto, egl, egl-surfaceless, egl-device, osmesa or sdl)");
}

GlContext::GlContext() : gl_(std::make_unique<GlApi>()) {}

GlContext::~GlContext() = default;

std::string GlContext::description() const {
    return std::string(name()) + ": " + renderer_ + ", OpenGL " + version_;
}

Status GlContext::query_info(int want_major, int want_minor) {
    const GlApi& gl = *gl_;
    auto str = [&](GLenum e) {
        const GLubyte* s = gl.GetString(e);
        return s ? std::string(reinterpret_cast<const char*>(s)) : std::string();
    };
    renderer_ = str(GL_RENDERER);
    version_ = str(GL_VERSION);
    vendor_ = str(GL_VENDOR);
    if (version_.empty()) {
        return Status::failure("glGetString(GL_VERSION) returned nothing: context not current");
    }
    // GL_MAJOR_VERSION exists from 3.0; parse the string so that an older context is reported.
    if (std::sscanf(version_.c_str(), "%d.%d", &major_, &minor_) != 2) {
        return Status::failure("unreadable GL_VERSION '" + version_ + "'");
    }
    if (major_ < want_major || (major_ == want_major && minor_ < want_minor)) {
        return Status::failure("got OpenGL " + version_ + " (" + renderer_ + "), need " +
                               std::to_string(want_major) + "." + std::to_string(want_minor) +
                               " core");
    }
    return {};
}

Result<std::unique_ptr<GlContext>> create_context(const ContextOptions& options) {
    std::vector<Backend> order = options.backends;
    if (order.empty()) {
        order.assign(std::begin(kDefaultBackends), std::end(kDefaultBackends));
    }
    std::string failures;
    for (Backend backend : order) {
        Result<std::unique_ptr<GlContext>> made = [&] {
            switch (backend) {
                case Backend::Egl:
                    return create_egl_surfaceless_context(options);
                case Backend::EglDevice:
                    return create_egl_device_context(options);
                case Backend::OsMesa:
                    return create_osmesa_context(options);
                case Backend::Sdl:
                    return create_sdl_context(options);
            }
            return Result<std::unique_ptr<GlContext>>::failure("unknown backend");
        }();
        if (made) {
            made.value()->earlier_failures_ = failures;
            return made;
        }
        if (!failures.empty()) {
            failures += "; ";
        }
        failures += std::string(backend_name(backend)) + ": " + made.error();
    }
    return Result<std::unique_ptr<GlContext>>::failure(
        "no OpenGL " + std::to_string(options.gl_major) + "." + std::to_string(options.gl_minor) +
        " core context: " + failures);
}

}  // namespace gust::render
