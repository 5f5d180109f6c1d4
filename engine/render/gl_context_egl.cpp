// EGL backends: surfaceless (EGL_MESA_platform_surfaceless) and device (EGL_EXT_platform_device).
//
// Both end in the same steps on an EGLDisplay: eglInitialize, eglBindAPI(EGL_OPENGL_API), a
// configless context (EGL_KHR_no_config_context) where the display has one or else a pbuffer
// config, eglCreateContext for a core profile of the requested version (EGL 1.5 or
// EGL_KHR_create_context), and eglMakeCurrent with no surface (EGL_KHR_surfaceless_context) or
// else a 1x1 pbuffer. The renderer draws into its own FBO, so the surface never matters.
//
// EGL and GL entry points come through libepoxy, which loads libEGL.so.1 itself; extensions are
// checked before their functions are called (epoxy aborts on a missing provider).
//
// Displays: eglGetPlatformDisplay returns the same display for the same arguments, and without
// EGL_KHR_display_reference one eglTerminate ends it for every context on it. So a context
// terminates its display only when the display tracks references; otherwise it leaves it
// initialised (the next context reuses it) and destroys only its own context and surface.
#include <dlfcn.h>
#include <epoxy/egl.h>

#include <algorithm>
#include <cstdio>
#include <string_view>

#include "engine/render/gl_api.h"
#include "engine/render/gl_context_backends.h"

namespace gust::render {

namespace {

using ContextResult = Result<std::unique_ptr<GlContext>>;

bool has_extension(const char* list, std::string_view name) {
    if (list == nullptr) {
        return false;
    }
    std::string_view rest(list);
    while (!rest.empty()) {
        const std::size_t end = std::min(rest.find(' '), rest.size());
        if (rest.substr(0, end) == name) {
            return true;
        }
        rest.remove_prefix(std::min(end + 1, rest.size()));
    }
    return false;
}

std::string egl_error_name(EGLint error) {
    switch (error) {
        case EGL_SUCCESS:
            return "EGL_SUCCESS";
        case EGL_NOT_INITIALIZED:
            return "EGL_NOT_INITIALIZED";
        case EGL_BAD_ACCESS:
            return "EGL_BAD_ACCESS";
        case EGL_BAD_ALLOC:
            return "EGL_BAD_ALLOC";
        case EGL_BAD_ATTRIBUTE:
            return "EGL_BAD_ATTRIBUTE";
        case EGL_BAD_CONFIG:
            return "EGL_BAD_CONFIG";
        case EGL_BAD_CONTEXT:
            return "EGL_BAD_CONTEXT";
        case EGL_BAD_CURRENT_SURFACE:
            return "EGL_BAD_CURRENT_SURFACE";
        case EGL_BAD_DISPLAY:
            return "EGL_BAD_DISPLAY";
        case EGL_BAD_MATCH:
            return "EGL_BAD_MATCH";
        case EGL_BAD_NATIVE_PIXMAP:
            return "EGL_BAD_NATIVE_PIXMAP";
        case EGL_BAD_NATIVE_WINDOW:
            return "EGL_BAD_NATIVE_WINDOW";
        case EGL_BAD_PARAMETER:
            return "EGL_BAD_PARAMETER";
        case EGL_BAD_SURFACE:
            return "EGL_BAD_SURFACE";
        case EGL_CONTEXT_LOST:
            return "EGL_CONTEXT_LOST";
        default: {
            char buf[16];
            std::snprintf(buf, sizeof buf, "0x%04x", unsigned(error));
            return buf;
        }
    }
}

std::string egl_failure(const std::string& what) {
    return what + " failed (" + egl_error_name(eglGetError()) + ")";
}

/// Whether `name` can be dlopen'ed; epoxy exits the process when it cannot load a library it
/// needs, so the backends look first.
bool library_loadable(const char* name, std::string& why) {
    void* handle = dlopen(name, RTLD_LAZY | RTLD_LOCAL);
    if (handle == nullptr) {
        const char* e = dlerror();
        why = std::string(name) + " not loadable (" + (e ? e : "unknown dlopen error") + ")";
        return false;
    }
    dlclose(handle);
    return true;
}

/// libEGL for EGL itself and libOpenGL (or libGL) for epoxy's GL 1.x entry points.
bool egl_libraries_present(std::string& why) {
    if (!library_loadable("libEGL.so.1", why)) {
        return false;
    }
    std::string gl_why;
    if (!library_loadable("libOpenGL.so.0", gl_why) && !library_loadable("libGL.so.1", why)) {
        why = gl_why + ", " + why;
        return false;
    }
    return true;
}

const char* client_extensions() {
    // NULL (with EGL_BAD_DISPLAY) when EGL_EXT_client_extensions is absent.
    return eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
}

class EglContext final : public GlContext {
public:
    /// Makes a context on `display` (already from eglGetPlatformDisplay, not yet initialised).
    static ContextResult create(EGLDisplay display, Backend backend, bool terminate_display,
                                const ContextOptions& options) {
        std::unique_ptr<EglContext> ctx(new EglContext(display, backend, terminate_display));
        if (Status s = ctx->init(options); !s) {
            return ContextResult::failure(s.error());
        }
        return ContextResult(std::move(ctx));
    }

    ~EglContext() override {
        if (context_ != EGL_NO_CONTEXT) {
            if (eglGetCurrentContext() == context_) {
                eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
            }
            eglDestroyContext(display_, context_);
        }
        if (surface_ != EGL_NO_SURFACE) {
            eglDestroySurface(display_, surface_);
        }
        if (initialized_ && terminate_display_) {
            eglTerminate(display_);
        }
    }

    Backend backend() const override { return backend_; }

    bool make_current() override {
        return eglBindAPI(EGL_OPENGL_API) &&
               eglMakeCurrent(display_, surface_, surface_, context_) == EGL_TRUE;
    }

private:
    EglContext(EGLDisplay display, Backend backend, bool terminate_display)
        : display_(display), backend_(backend), terminate_display_(terminate_display) {}

    Status init(const ContextOptions& options) {
        EGLint major = 0, minor = 0;
        if (!eglInitialize(display_, &major, &minor)) {
            return Status::failure(egl_failure("eglInitialize"));
        }
        initialized_ = true;
        const char* ext = eglQueryString(display_, EGL_EXTENSIONS);
        const bool egl15 = major > 1 || (major == 1 && minor >= 5);
        if (!egl15 && !has_extension(ext, "EGL_KHR_create_context")) {
            return Status::failure("EGL " + std::to_string(major) + "." + std::to_string(minor) +
                                   " without EGL_KHR_create_context cannot make a core profile");
        }
        if (!eglBindAPI(EGL_OPENGL_API)) {
            return Status::failure(egl_failure("eglBindAPI(EGL_OPENGL_API)") +
                                   ": no desktop OpenGL on this display");
        }
        const bool surfaceless = has_extension(ext, "EGL_KHR_surfaceless_context");
        const bool configless = has_extension(ext, "EGL_KHR_no_config_context") ||
                                has_extension(ext, "EGL_MESA_configless_context");
        EGLConfig config = EGL_NO_CONFIG_KHR;
        if (!(surfaceless && configless)) {
            const EGLint config_attribs[] = {EGL_SURFACE_TYPE,
                                             EGL_PBUFFER_BIT,
                                             EGL_RENDERABLE_TYPE,
                                             EGL_OPENGL_BIT,
                                             EGL_RED_SIZE,
                                             8,
                                             EGL_GREEN_SIZE,
                                             8,
                                             EGL_BLUE_SIZE,
                                             8,
                                             EGL_ALPHA_SIZE,
                                             8,
                                             EGL_NONE};
            EGLint count = 0;
            if (!eglChooseConfig(display_, config_attribs, &config, 1, &count) || count < 1) {
                return Status::failure("no EGL config with an OpenGL pbuffer (" +
                                       egl_error_name(eglGetError()) + ")");
            }
        }
        const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                          options.gl_major,
                                          EGL_CONTEXT_MINOR_VERSION,
                                          options.gl_minor,
                                          EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                          EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                          EGL_NONE};
        context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attribs);
        if (context_ == EGL_NO_CONTEXT) {
            return Status::failure(egl_failure("eglCreateContext(OpenGL " +
                                               std::to_string(options.gl_major) + "." +
                                               std::to_string(options.gl_minor) + " core)"));
        }
        if (!surfaceless) {
            const EGLint pbuffer_attribs[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
            surface_ = eglCreatePbufferSurface(display_, config, pbuffer_attribs);
            if (surface_ == EGL_NO_SURFACE) {
                return Status::failure(egl_failure("eglCreatePbufferSurface"));
            }
        }
        if (!eglMakeCurrent(display_, surface_, surface_, context_)) {
            return Status::failure(egl_failure("eglMakeCurrent"));
        }
        load_gl_api_from_epoxy(*gl_);
        return query_info(options.gl_major, options.gl_minor);
    }

    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLContext context_ = EGL_NO_CONTEXT;
    EGLSurface surface_ = EGL_NO_SURFACE;
    Backend backend_;
    bool terminate_display_ = false;
    bool initialized_ = false;
};

/// Attributes for eglGetPlatformDisplayEXT: reference tracking where EGL offers it, so that
/// eglTerminate ends only this context's use of the display.
struct DisplayAttribs {
    EGLint list[3] = {EGL_NONE, EGL_NONE, EGL_NONE};
    bool tracked = false;
};

DisplayAttribs display_attribs(const char* client_ext) {
    DisplayAttribs a;
    if (has_extension(client_ext, "EGL_KHR_display_reference")) {
        a.list[0] = EGL_TRACK_REFERENCES_KHR;
        a.list[1] = EGL_TRUE;
        a.tracked = true;
    }
    return a;
}

}  // namespace

ContextResult create_egl_surfaceless_context(const ContextOptions& options) {
    std::string why;
    if (!egl_libraries_present(why)) {
        return ContextResult::failure(why);
    }
    const char* client_ext = client_extensions();
    if (client_ext == nullptr) {
        return ContextResult::failure("EGL has no client extensions (EGL_EXT_client_extensions)");
    }
    if (!has_extension(client_ext, "EGL_EXT_platform_base") ||
        !has_extension(client_ext, "EGL_MESA_platform_surfaceless")) {
        return ContextResult::failure("EGL_MESA_platform_surfaceless not offered");
    }
    const DisplayAttribs attribs = display_attribs(client_ext);
    EGLDisplay display =
        eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, attribs.list);
    if (display == EGL_NO_DISPLAY) {
        return ContextResult::failure(egl_failure("eglGetPlatformDisplayEXT(surfaceless)"));
    }
    return EglContext::create(display, Backend::Egl, attribs.tracked, options);
}

ContextResult create_egl_device_context(const ContextOptions& options) {
    std::string why;
    if (!egl_libraries_present(why)) {
        return ContextResult::failure(why);
    }
    const char* client_ext = client_extensions();
    if (client_ext == nullptr) {
        return ContextResult::failure("EGL has no client extensions (EGL_EXT_client_extensions)");
    }
    const bool enumeration = has_extension(client_ext, "EGL_EXT_device_enumeration") ||
                             has_extension(client_ext, "EGL_EXT_device_base");
    if (!enumeration || !has_extension(client_ext, "EGL_EXT_platform_device") ||
        !has_extension(client_ext, "EGL_EXT_platform_base")) {
        return ContextResult::failure(
            "EGL_EXT_device_enumeration and EGL_EXT_platform_device not offered");
    }
    EGLint count = 0;
    if (!eglQueryDevicesEXT(0, nullptr, &count) || count <= 0) {
        return ContextResult::failure("eglQueryDevicesEXT found no device");
    }
    std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(count));
    if (!eglQueryDevicesEXT(count, devices.data(), &count)) {
        return ContextResult::failure(egl_failure("eglQueryDevicesEXT"));
    }
    devices.resize(std::size_t(count));

    struct Candidate {
        int index;
        EGLDeviceEXT device;
        bool software;
        std::string label;
    };
    std::vector<Candidate> candidates;
    for (int i = 0; i < count; ++i) {
        const char* dev_ext = eglQueryDeviceStringEXT(devices[std::size_t(i)], EGL_EXTENSIONS);
        const bool software = has_extension(dev_ext, "EGL_MESA_device_software");
        std::string label = "device " + std::to_string(i);
        if (software) {
            label += " (software)";
        } else if (has_extension(dev_ext, "EGL_EXT_device_drm")) {
            const char* file =
                eglQueryDeviceStringEXT(devices[std::size_t(i)], EGL_DRM_DEVICE_FILE_EXT);
            label += std::string(" (") + (file ? file : "drm") + ")";
        }
        candidates.push_back({i, devices[std::size_t(i)], software, std::move(label)});
    }
    if (options.egl_device >= 0) {
        if (options.egl_device >= count) {
            return ContextResult::failure("EGL device " + std::to_string(options.egl_device) +
                                          " requested, " + std::to_string(count) + " found");
        }
        candidates = {candidates[std::size_t(options.egl_device)]};
    }
    std::stable_sort(
        candidates.begin(), candidates.end(),
        [](const Candidate& a, const Candidate& b) { return !a.software && b.software; });

    const DisplayAttribs attribs = display_attribs(client_ext);
    std::string failures;
    for (const Candidate& c : candidates) {
        EGLDisplay display =
            eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, c.device, attribs.list);
        std::string error;
        if (display == EGL_NO_DISPLAY) {
            error = egl_failure("eglGetPlatformDisplayEXT(device)");
        } else {
            ContextResult made =
                EglContext::create(display, Backend::EglDevice, attribs.tracked, options);
            if (made) {
                return made;
            }
            error = made.error();
        }
        failures += (failures.empty() ? "" : ", ") + c.label + ": " + error;
    }
    return ContextResult::failure(failures);
}

}  // namespace gust::render
