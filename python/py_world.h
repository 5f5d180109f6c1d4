// The Python module's scene and world (python/module.cpp binds them; python/py_renderer.cpp
// draws them). Plain C++ wrappers: a Scene holds a loaded SceneDesc, a World one World<float>
// or World<double> built from it.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <variant>

#include "gust/physics.h"
#include "gust/scene_desc.h"

namespace gust::python {

/// A loaded scene: shared by the worlds and renderers made from it, never changed.
struct PyScene {
    std::shared_ptr<const scene::SceneDesc> desc;
};

/// A world of either precision, and whether a call is using it now: step() runs without the
/// GIL, so another Python thread could reach the same world meanwhile; such a call raises
/// instead of racing the step.
class PyWorld {
public:
    using Variant = std::variant<World<float>, World<double>>;

    PyWorld(std::shared_ptr<const scene::SceneDesc> scene, Variant world)
        : scene_(std::move(scene)), world_(std::move(world)) {}

    /// While alive, the world is this call's; throws std::runtime_error when another thread's
    /// call has it.
    class Use {
    public:
        explicit Use(PyWorld& w) : w_(w) {
            if (w_.busy_.exchange(true))
                throw std::runtime_error(
                    "this World is in use by another thread (a step() that released the GIL); "
                    "wait for it to return");
        }
        ~Use() { w_.busy_.store(false); }
        Use(const Use&) = delete;
        Use& operator=(const Use&) = delete;

    private:
        PyWorld& w_;
    };

    Variant& world() { return world_; }
    const scene::SceneDesc& scene() const { return *scene_; }
    bool is_float() const { return std::holds_alternative<World<float>>(world_); }

private:
    std::shared_ptr<const scene::SceneDesc> scene_;
    Variant world_;
    std::atomic<bool> busy_{false};
};

template <typename W>
struct ScalarOf;
template <typename T>
struct ScalarOf<World<T>> {
    using type = T;
};
/// float for a World<float>, double for a World<double>.
template <typename W>
using scalar_of = typename ScalarOf<W>::type;

/// The error type behind gust.RenderError (no GL context, a texture that cannot be read).
struct RenderError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

}  // namespace gust::python
