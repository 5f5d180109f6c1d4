// OSMesa backend: Mesa's off-screen renderer, loaded at run time.
//
// Why dlopen: libOSMesa exports the whole gl* API itself, as does libGL (and libOpenGL). Linked
// into one process, whichever the loader finds first wins every gl* symbol, so half the program
// would call into the other library. Loaded with RTLD_LOCAL its symbols stay private and the
// entry points come from OSMesaGetProcAddress. It also keeps OSMesa optional at run time:
// Mesa 25.1 removed it, and a build machine needs no OSMesa headers or library at all (the few
// constants below are the ABI values from Mesa's GL/osmesa.h).
//
// Why not epoxy: epoxy dispatches by asking whether a GLX or an EGL context is current, and an
// OSMesa context is neither (gl_api.h has the measurement), so the table is filled from
// OSMesaGetProcAddress, which serves core entry points too (_glapi_get_proc_address).
//
// RTLD_NODELETE: Mesa keeps llvmpipe's rasteriser threads alive after the last context is
// destroyed, so unmapping the library at dlclose would pull their code from under them.
#include <dlfcn.h>

#include <vector>

#include "engine/render/gl_api.h"
#include "engine/render/gl_context_backends.h"

namespace gust::render {

#ifdef GUST_WITH_OSMESA

namespace {

using ContextResult = Result<std::unique_ptr<GlContext>>;

// From GL/osmesa.h (Mesa 11.2 and later).
constexpr int kOsMesaFormat = 0x22;
constexpr int kOsMesaRgba = 0x1908;  // GL_RGBA
constexpr int kOsMesaDepthBits = 0x30;
constexpr int kOsMesaProfile = 0x33;
constexpr int kOsMesaCoreProfile = 0x34;
constexpr int kOsMesaContextMajorVersion = 0x36;
constexpr int kOsMesaContextMinorVersion = 0x37;

using OsMesaHandle = void*;  // OSMesaContext
using OsMesaProc = void (*)();
using CreateContextAttribsFn = OsMesaHandle (*)(const int* attribs, OsMesaHandle share);
using DestroyContextFn = void (*)(OsMesaHandle);
using MakeCurrentFn = unsigned char (*)(OsMesaHandle, void* buffer, unsigned type, int width,
                                        int height);
using GetCurrentContextFn = OsMesaHandle (*)();
using GetProcAddressFn = OsMesaProc (*)(const char* name);

class OsMesaContext final : public GlContext {
public:
    static ContextResult create(const ContextOptions& options) {
        std::unique_ptr<OsMesaContext> ctx(new OsMesaContext());
        if (Status s = ctx->init(options); !s) {
            return ContextResult::failure(s.error());
        }
        return ContextResult(std::move(ctx));
    }

    ~OsMesaContext() override {
        if (context_ != nullptr) {
            if (get_current_context_() == context_) {
                make_current_(nullptr, nullptr, 0, 0, 0);
            }
            destroy_context_(context_);
        }
        if (library_ != nullptr) {
            dlclose(library_);
        }
    }

    Backend backend() const override { return Backend::OsMesa; }

    bool make_current() override {
        return make_current_(context_, buffer_.data(), GL_UNSIGNED_BYTE, kBufferSide,
                             kBufferSide) != 0;
    }

private:
    // OSMesaMakeCurrent needs a colour buffer; frames go to the renderer's FBO, so a small one.
    static constexpr int kBufferSide = 16;

    OsMesaContext() : buffer_(std::size_t(kBufferSide) * kBufferSide * 4) {}

    template <typename Fn>
    bool resolve(Fn& fn, const char* name, std::string& missing) {
        fn = reinterpret_cast<Fn>(dlsym(library_, name));
        if (fn == nullptr) {
            missing += (missing.empty() ? "" : ", ") + std::string(name);
        }
        return fn != nullptr;
    }

    Status init(const ContextOptions& options) {
        library_ = dlopen(options.osmesa_library.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
        if (library_ == nullptr) {
            const char* e = dlerror();
            return Status::failure("dlopen(" + options.osmesa_library +
                                   ") failed: " + (e ? e : "unknown error"));
        }
        std::string missing;
        resolve(create_context_attribs_, "OSMesaCreateContextAttribs", missing);
        resolve(destroy_context_, "OSMesaDestroyContext", missing);
        resolve(make_current_, "OSMesaMakeCurrent", missing);
        resolve(get_current_context_, "OSMesaGetCurrentContext", missing);
        resolve(get_proc_address_, "OSMesaGetProcAddress", missing);
        if (!missing.empty()) {
            return Status::failure(options.osmesa_library + " lacks " + missing);
        }
        const int attribs[] = {kOsMesaFormat,
                               kOsMesaRgba,
                               kOsMesaDepthBits,
                               24,
                               kOsMesaProfile,
                               kOsMesaCoreProfile,
                               kOsMesaContextMajorVersion,
                               options.gl_major,
                               kOsMesaContextMinorVersion,
                               options.gl_minor,
                               0};
        context_ = create_context_attribs_(attribs, nullptr);
        if (context_ == nullptr) {
            return Status::failure("OSMesaCreateContextAttribs(OpenGL " +
                                   std::to_string(options.gl_major) + "." +
                                   std::to_string(options.gl_minor) + " core) failed");
        }
        if (!make_current()) {
            return Status::failure("OSMesaMakeCurrent failed");
        }
        const std::string unresolved = load_gl_api(
            *gl_,
            [](const char* name, void* user) -> void (*)() {
                return static_cast<OsMesaContext*>(user)->get_proc_address_(name);
            },
            this);
        if (!unresolved.empty()) {
            return Status::failure("OSMesaGetProcAddress has no " + unresolved);
        }
        return query_info(options.gl_major, options.gl_minor);
    }

    void* library_ = nullptr;
    OsMesaHandle context_ = nullptr;
    std::vector<unsigned char> buffer_;
    CreateContextAttribsFn create_context_attribs_ = nullptr;
    DestroyContextFn destroy_context_ = nullptr;
    MakeCurrentFn make_current_ = nullptr;
    GetCurrentContextFn get_current_context_ = nullptr;
    GetProcAddressFn get_proc_address_ = nullptr;
};

}  // namespace

Result<std::unique_ptr<GlContext>> create_osmesa_context(const ContextOptions& options) {
    return OsMesaContext::create(options);
}

#else

Result<std::unique_ptr<GlContext>> create_osmesa_context(const ContextOptions&) {
    return Result<std::unique_ptr<GlContext>>::failure(
        "not built (configure with -DGUST_WITH_OSMESA=ON)");
}

#endif

}  // namespace gust::render
