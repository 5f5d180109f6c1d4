// OpenGL contexts: one small interface, one file per backend.
//
//   gl_context_egl.cpp     EGL surfaceless (EGL_MESA_platform_surfaceless; Mesa's llvmpipe) and
//                          EGL device (EGL_EXT_platform_device; a headless GPU)
//   gl_context_osmesa.cpp  OSMesa, loaded at run time with dlopen (see there why)
//   gl_context_sdl.cpp     an SDL2 window, or SDL's offscreen driver (GUST_WITH_SDL)
//
// Every backend gives an OpenGL core-profile context of at least the requested version (3.3 by
// default) and leaves it current on the calling thread. The renderer draws into its own
// framebuffer object, so no backend needs a default framebuffer of the frame's size.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engine/render/result.h"

namespace gust::render {

struct GlApi;

enum class Backend { Egl, EglDevice, OsMesa, Sdl };

/// The order tried when ContextOptions::backends is empty: EGL surfaceless, EGL device, OSMesa.
inline constexpr Backend kDefaultBackends[] = {Backend::Egl, Backend::EglDevice, Backend::OsMesa};

/// "egl", "egl-device", "osmesa", "sdl".
std::string_view backend_name(Backend backend);

/// Parses a --backend value: "auto" (the default order), "egl" (EGL surfaceless, then EGL
/// device), "egl-surfaceless", "egl-device", "osmesa", "sdl". The error lists the valid names.
Result<std::vector<Backend>> parse_backends(std::string_view name);

struct ContextOptions {
    /// Backends to try, in order; empty: kDefaultBackends.
    std::vector<Backend> backends;
    /// Lowest acceptable core-profile version.
    int gl_major = 3;
    int gl_minor = 3;
    /// EGL device to use, as an index into eglQueryDevicesEXT's list; -1: every device in
    /// turn, hardware devices before software ones.
    int egl_device = -1;
    /// The OSMesa library passed to dlopen.
    std::string osmesa_library = "libOSMesa.so.8";
    /// SDL window size (unit: px). Frames are drawn into an FBO of their own size regardless.
    int window_width = 640;
    int window_height = 360;
    /// SDL: show the window. Hidden windows still need a video driver; see sdl_video_driver.
    bool window_visible = false;
    /// SDL video driver ("x11", "wayland", "offscreen", ...); empty: SDL's choice, then
    /// "offscreen" if that fails. Sets SDL's process-wide SDL_VIDEODRIVER hint.
    std::string sdl_video_driver;
};

class GlContext {
public:
    virtual ~GlContext();
    GlContext(const GlContext&) = delete;
    GlContext& operator=(const GlContext&) = delete;

    virtual Backend backend() const = 0;
    std::string_view name() const { return backend_name(backend()); }

    /// Binds the context to the calling thread. create_context leaves it current already.
    [[nodiscard]] virtual bool make_current() = 0;

    /// SDL: shows the window's back buffer. Headless backends: nothing.
    virtual void swap_buffers() {}

    /// SDL: handles window events; false once the window was asked to close. Headless: true.
    virtual bool poll_events() { return true; }

    /// Size of the window's drawable (unit: px); {0, 0} for headless backends.
    struct Size {
        int width = 0;
        int height = 0;
    };
    virtual Size drawable_size() const { return {}; }

    /// GL_RENDERER, GL_VERSION, GL_VENDOR of the context.
    const std::string& renderer() const { return renderer_; }
    const std::string& version() const { return version_; }
    const std::string& vendor() const { return vendor_; }
    int gl_major() const { return major_; }
    int gl_minor() const { return minor_; }

    /// One line: "egl: llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 (Core Profile) Mesa 22.3.6".
    std::string description() const;

    /// Why the backends tried before this one failed ("" when it was the first).
    const std::string& earlier_failures() const { return earlier_failures_; }

    /// The GL entry points of this context (gl_api.h; internal to gust::render).
    const GlApi& gl() const { return *gl_; }

protected:
    GlContext();

    /// Fills the strings and version from the (current) context; fails when the version is below
    /// the requested one. Called by each backend once its context is current.
    Status query_info(int want_major, int want_minor);

    std::unique_ptr<GlApi> gl_;

private:
    friend Result<std::unique_ptr<GlContext>> create_context(const ContextOptions&);

    std::string renderer_;
    std::string version_;
    std::string vendor_;
    int major_ = 0;
    int minor_ = 0;
    std::string earlier_failures_;
};

/// Tries the requested backends in order and returns the first context made, current on the
/// calling thread. On failure the message names every backend tried and why, on one line:
/// "no OpenGL 3.3 core context: egl: ...; egl-device: ...; osmesa: ...".
Result<std::unique_ptr<GlContext>> create_context(const ContextOptions& options = {});

}  // namespace gust::render
