// gust.Renderer: frames of a world drawn as `gust run` draws them (game/scene_frame.h), read
// back into numpy. Without the render library (GUST_BUILD_RENDER=OFF) the class is there and
// raises gust.RenderError, so that a script can tell a missing renderer from a broken one.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "python/py_world.h"

#if GUST_WITH_RENDER
#include "engine/render/gl_context.h"
#include "engine/render/renderer.h"
#include "game/particle_view.h"
#include "game/scene_frame.h"
#include "gust/fixed_step_loop.h"
#endif

namespace py = pybind11;

namespace gust::python {

#if GUST_WITH_RENDER

namespace {

/// A GL context and a renderer on it; the renderer goes first (members are destroyed in
/// reverse order), with its context current.
class PyRenderer {
public:
    PyRenderer(const PyScene& scene, int width, int height, const std::string& backend)
        : scene_(scene.desc), width_(width), height_(height) {
        auto backends = render::parse_backends(backend);
        if (!backends)
            throw py::value_error("Renderer: backend: " + backends.error());
        render::ContextOptions options;
        options.backends = backends.value();
        auto context = render::create_context(options);
        if (!context)
            throw RenderError(context.error());
        context_ = std::move(context).value();
        auto renderer = render::Renderer::create(*context_);
        if (!renderer)
            throw RenderError(renderer.error());
        renderer_.emplace(std::move(renderer).value());
        const auto texture = game::create_look_texture(*renderer_, scene_->look);
        if (!texture)
            throw RenderError("cannot read texture '" + scene_->look.texture +
                              "': " + texture.error());
        texture_ = texture.value();
    }
    ~PyRenderer() {
        if (context_ && context_->make_current())
            renderer_.reset();
    }
    PyRenderer(const PyRenderer&) = delete;
    PyRenderer& operator=(const PyRenderer&) = delete;

    py::array_t<std::uint8_t> frame(PyWorld& w) {
        if (&w.scene() != scene_.get())
            throw py::value_error(
                "Renderer.frame: the world must be made from the renderer's Scene "
                "(scene.world()), not from another one");
        if (!context_->make_current())
            throw RenderError("cannot make the GL context current on this thread");
        PyWorld::Use use(w);
        render::Status drawn = std::visit(
            [&](auto& world) {
                using T = scalar_of<std::decay_t<decltype(world)>>;
                game::ParticleView<T> view(scene_->look);
                view.build(world, 0.0, draw_);
                return game::draw_scene_frame(*renderer_, *scene_, world, draw_,
                                              camera_time(world.steps(), world.settings().dt),
                                              width_, height_, texture_, spring_ends_);
            },
            w.world());
        if (!drawn)
            throw RenderError(drawn.error());
        renderer_->read_pixels(image_);
        py::array_t<std::uint8_t> out({py::ssize_t(height_), py::ssize_t(width_), py::ssize_t(4)});
        std::copy(image_.rgba.begin(), image_.rgba.end(), out.mutable_data());
        return out;
    }

    std::string description() const { return context_->description(); }
    std::string backend() const { return std::string(context_->name()); }
    py::tuple size() const { return py::make_tuple(width_, height_); }

private:
    /// The camera's time (s) as `gust run`'s loop counts it: steps times dt as the fraction it
    /// steps by (FixedStepLoop::simulated_seconds), not steps * dt rounded, so that an orbiting
    /// camera stands where the CLI's does.
    static double camera_time(std::uint64_t steps, double dt) {
        const std::optional<Rational> step = Rational::from_double(dt);
        if (!step)
            return double(steps) * dt;
        __extension__ typedef __int128 Int128;
        return double(Int128(steps) * step->num) / double(step->den);
    }

    std::shared_ptr<const scene::SceneDesc> scene_;
    int width_;
    int height_;
    std::unique_ptr<render::GlContext> context_;
    std::optional<render::Renderer> renderer_;
    std::uint32_t texture_ = 0;
    game::ParticleDraw draw_;
    std::vector<float> spring_ends_;
    render::Image image_;
};

}  // namespace

#endif  // GUST_WITH_RENDER

void bind_renderer(py::module_& m) {
    const char* doc =
        "Draws worlds of a scene off-screen, as `gust run` draws them: "
        "Renderer(scene, size=(w, h), backend='egl').frame(world) is a numpy uint8 array "
        "(h, w, 4), RGBA, rows top first. backend: auto, egl, egl-surfaceless, egl-device, "
        "osmesa, sdl. Raises gust.RenderError when no GL context can be made.";
    auto parse_size = [](py::handle size) {
        const std::string what =
            "Renderer: size must be (width, height), whole numbers from 1 "
            "to 16384";
        if (!py::isinstance<py::sequence>(size) || py::isinstance<py::str>(size) ||
            py::len(size) != 2)
            throw py::value_error(what);
        const py::sequence s = py::reinterpret_borrow<py::sequence>(size);
        std::pair<int, int> wh;
        for (int i = 0; i < 2; ++i) {
            if (!py::isinstance<py::int_>(s[i]) || py::isinstance<py::bool_>(s[i]))
                throw py::value_error(what);
            const long long v = s[i].cast<long long>();
            if (v < 1 || v > 16384)
                throw py::value_error(what + ", got " + py::str(size).cast<std::string>());
            (i == 0 ? wh.first : wh.second) = int(v);
        }
        return wh;
    };
#if GUST_WITH_RENDER
    m.attr("has_renderer") = true;
    py::class_<PyRenderer>(m, "Renderer", doc)
        .def(py::init(
                 [parse_size](const PyScene& scene, py::handle size, const std::string& backend) {
                     const auto [w, h] = parse_size(size);
                     return new PyRenderer(scene, w, h, backend);
                 }),
             py::arg("scene"), py::arg("size") = py::make_tuple(1280, 720),
             py::arg("backend") = "egl")
        .def("frame", &PyRenderer::frame, py::arg("world"),
             "The world's current state drawn as a frame: numpy uint8 (h, w, 4).")
        .def_property_readonly("backend", &PyRenderer::backend)
        .def_property_readonly("description", &PyRenderer::description)
        .def_property_readonly("size", &PyRenderer::size);
#else
    m.attr("has_renderer") = false;
    struct NoRenderer {};
    py::class_<NoRenderer>(m, "Renderer", doc)
        .def(py::init([parse_size](const PyScene&, py::handle size, const std::string&) {
                 (void)parse_size(size);
                 throw RenderError(
                     "this gust module was built without the render library "
                     "(GUST_BUILD_RENDER=OFF)");
                 return new NoRenderer();
             }),
             py::arg("scene"), py::arg("size") = py::make_tuple(1280, 720),
             py::arg("backend") = "egl");
#endif
}

}  // namespace gust::python
