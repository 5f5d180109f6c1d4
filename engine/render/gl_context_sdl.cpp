// SDL2 backend: a window with a GL context (X11, Wayland, ...), or SDL's offscreen video
// driver where no display exists (SDL implements it with EGL). GL entry points through libepoxy,
// which recognises the GLX or EGL context SDL made.
#include "engine/render/gl_api.h"
#include "engine/render/gl_context_backends.h"

#ifdef GUST_WITH_SDL
#include <SDL2/SDL.h>
#endif

namespace gust::render {

#ifdef GUST_WITH_SDL

namespace {

using ContextResult = Result<std::unique_ptr<GlContext>>;

std::string sdl_error(const char* what) {
    return std::string(what) + ": " + SDL_GetError();
}

class SdlContext final : public GlContext {
public:
    static ContextResult create(const ContextOptions& options) {
        std::unique_ptr<SdlContext> ctx(new SdlContext());
        if (Status s = ctx->init(options); !s) {
            return ContextResult::failure(s.error());
        }
        return ContextResult(std::move(ctx));
    }

    ~SdlContext() override {
        if (context_ != nullptr) {
            if (SDL_GL_GetCurrentContext() == context_) {
                SDL_GL_MakeCurrent(window_, nullptr);
            }
            SDL_GL_DeleteContext(context_);
        }
        if (window_ != nullptr) {
            SDL_DestroyWindow(window_);
        }
        if (video_initialized_) {
            SDL_QuitSubSystem(SDL_INIT_VIDEO);
        }
    }

    Backend backend() const override { return Backend::Sdl; }

    bool make_current() override { return SDL_GL_MakeCurrent(window_, context_) == 0; }

    void swap_buffers() override { SDL_GL_SwapWindow(window_); }

    bool poll_events() override {
        SDL_Event event;
        while (SDL_PollEvent(&event)) {
            if (event.type == SDL_QUIT ||
                (event.type == SDL_WINDOWEVENT && event.window.event == SDL_WINDOWEVENT_CLOSE)) {
                open_ = false;
            }
        }
        return open_;
    }

    Size drawable_size() const override {
        Size s;
        SDL_GL_GetDrawableSize(window_, &s.width, &s.height);
        return s;
    }

private:
    SdlContext() = default;

    Status init_video(const ContextOptions& options) {
        if (!options.sdl_video_driver.empty()) {
            SDL_SetHintWithPriority(SDL_HINT_VIDEODRIVER, options.sdl_video_driver.c_str(),
                                    SDL_HINT_OVERRIDE);
        }
        if (SDL_InitSubSystem(SDL_INIT_VIDEO) == 0) {
            video_initialized_ = true;
            return {};
        }
        std::string first = sdl_error("SDL_InitSubSystem(SDL_INIT_VIDEO)");
        if (!options.sdl_video_driver.empty()) {
            return Status::failure(first);
        }
        SDL_SetHintWithPriority(SDL_HINT_VIDEODRIVER, "offscreen", SDL_HINT_OVERRIDE);
        if (SDL_InitSubSystem(SDL_INIT_VIDEO) == 0) {
            video_initialized_ = true;
            return {};
        }
        return Status::failure(first + ", then with the offscreen driver: " + SDL_GetError());
    }

    Status init(const ContextOptions& options) {
        if (Status s = init_video(options); !s) {
            return s;
        }
        SDL_GL_ResetAttributes();
        SDL_GL_SetAttribute(SDL_GL_CONTEXT_MAJOR_VERSION, options.gl_major);
        SDL_GL_SetAttribute(SDL_GL_CONTEXT_MINOR_VERSION, options.gl_minor);
        SDL_GL_SetAttribute(SDL_GL_CONTEXT_PROFILE_MASK, SDL_GL_CONTEXT_PROFILE_CORE);
        SDL_GL_SetAttribute(SDL_GL_DOUBLEBUFFER, 1);
        SDL_GL_SetAttribute(SDL_GL_MULTISAMPLEBUFFERS, 0);
        const Uint32 flags =
            SDL_WINDOW_OPENGL | (options.window_visible ? SDL_WINDOW_SHOWN : SDL_WINDOW_HIDDEN);
        window_ = SDL_CreateWindow("gust", SDL_WINDOWPOS_UNDEFINED, SDL_WINDOWPOS_UNDEFINED,
                                   options.window_width, options.window_height, flags);
        if (window_ == nullptr) {
            return Status::failure(sdl_error("SDL_CreateWindow"));
        }
        context_ = SDL_GL_CreateContext(window_);
        if (context_ == nullptr) {
            return Status::failure(sdl_error(
                ("SDL_GL_CreateContext(OpenGL " + std::to_string(options.gl_major) + "." +
                 std::to_string(options.gl_minor) + " core) on " + SDL_GetCurrentVideoDriver())
                    .c_str()));
        }
        if (!make_current()) {
            return Status::failure(sdl_error("SDL_GL_MakeCurrent"));
        }
        load_gl_api_from_epoxy(*gl_);
        return query_info(options.gl_major, options.gl_minor);
    }

    SDL_Window* window_ = nullptr;
    SDL_GLContext context_ = nullptr;
    bool video_initialized_ = false;
    bool open_ = true;
};

}  // namespace

Result<std::unique_ptr<GlContext>> create_sdl_context(const ContextOptions& options) {
    return SdlContext::create(options);
}

#else

Result<std::unique_ptr<GlContext>> create_sdl_context(const ContextOptions&) {
    return Result<std::unique_ptr<GlContext>>::failure(
        "not built (configure with -DGUST_WITH_SDL=ON and SDL2 installed)");
}

#endif

}  // namespace gust::render
