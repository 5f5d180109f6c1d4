// The `gust` Python module (docs/python.md): scenes, worlds and their runtime API, numpy views
// of the state, and (python/py_renderer.cpp) frames drawn as `gust run` draws them.
//
// Every bad argument is a Python exception with a message that names it: the loader's located
// errors are gust.SceneError, a broken description ValueError naming the field (World's
// std::invalid_argument), an unknown id IndexError (std::out_of_range), a blow-up
// gust.UnstableError. Nothing a Python caller passes can crash the interpreter.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/fp_env.h"
#include "gust/physics.h"
#include "gust/scene_loader.h"
#include "python/py_world.h"

namespace py = pybind11;

namespace gust::python {

void bind_renderer(py::module_& m);

namespace {

/// The loader's errors, one `path:line:col: error: ...` line each (gust.SceneError).
struct SceneError : std::runtime_error {
    using std::runtime_error::runtime_error;
};
/// A step made the state non-finite (gust.UnstableError).
struct UnstableError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

std::string type_name(py::handle h) {
    return py::str(py::type::handle_of(h).attr("__name__")).cast<std::string>();
}

/// A whole number in [0, max] (an int, or anything with __index__: numpy's integers), or
/// TypeError/ValueError naming `what`.
std::uint64_t to_count(py::handle h, const char* what, std::uint64_t max) {
    if (py::isinstance<py::bool_>(h) || !PyIndex_Check(h.ptr()))
        throw py::type_error(std::string(what) + " must be an int, got " + type_name(h));
    const py::int_ value = py::reinterpret_steal<py::int_>(PyNumber_Index(h.ptr()));
    if (!value)
        throw py::error_already_set();
    if (value < py::int_(0) || value > py::int_(max))
        throw py::value_error(std::string(what) + " must be a whole number from 0 to " +
                              std::to_string(max) + ", got " + py::str(h).cast<std::string>());
    return value.cast<std::uint64_t>();
}

std::uint32_t to_id(py::handle h, const char* what) {
    return std::uint32_t(to_count(h, what, 0xfffffffeu));
}

double to_number(py::handle h, const std::string& what) {
    if (py::isinstance<py::bool_>(h) ||
        !(py::isinstance<py::float_>(h) || py::isinstance<py::int_>(h) ||
          py::hasattr(h, "__float__")))
        throw py::type_error(what + " must be a number, got " + type_name(h));
    return h.cast<double>();
}

/// Three numbers (a tuple, a list, a numpy array), or TypeError/ValueError naming `what`.
Vec3d to_vec3(py::handle h, const std::string& what) {
    if (py::isinstance<py::str>(h) || !py::isinstance<py::sequence>(h)) {
        if (!py::isinstance<py::array>(h))
            throw py::type_error(what + " must be 3 numbers (x, y, z), got " + type_name(h));
    }
    const py::sequence s = py::reinterpret_borrow<py::sequence>(h);
    if (py::len(s) != 3)
        throw py::value_error(what + " must be 3 numbers (x, y, z), got " +
                              std::to_string(py::len(s)));
    return {to_number(s[0], what + "[0]"), to_number(s[1], what + "[1]"),
            to_number(s[2], what + "[2]")};
}

py::tuple to_tuple(const Vec3d& v) {
    return py::make_tuple(v.x, v.y, v.z);
}

template <typename Fn>
decltype(auto) visit_world(PyWorld& w, Fn&& fn) {
    return std::visit(std::forward<Fn>(fn), w.world());
}

/// A force description from its scene type and fields, by the force schemas
/// (gust/world_desc.h): the keys and the required ones are those of a scene's [[forces]].
ForceDesc make_force(const std::string& type, const py::kwargs& fields) {
    std::optional<ForceDesc> made;
    std::string types;
    for_each_force_kind([&]<typename Desc>() {
        using Schema = ForceSchema<Desc>;
        if (!types.empty())
            types += ", ";
        types += Schema::type;
        if (made || Schema::type != type)
            return;
        Desc desc{};
        std::string keys;
        std::size_t used = 0;
        for_each_field(desc, [&](const auto& spec, auto& value) {
            using Value = std::decay_t<decltype(value)>;
            const std::string key(spec.key);
            if (!keys.empty())
                keys += ", ";
            keys += key;
            if (!fields.contains(key)) {
                if (spec.required)
                    throw py::value_error("a '" + type + "' force needs " + key + "=");
                return;
            }
            ++used;
            const std::string what = type + " " + key;
            if constexpr (std::is_same_v<Value, double>)
                value = to_number(fields[key.c_str()], what);
            else if constexpr (std::is_same_v<Value, Vec3d>)
                value = to_vec3(fields[key.c_str()], what);
            else if constexpr (std::is_same_v<Value, std::uint32_t>)
                value = std::uint32_t(to_count(fields[key.c_str()], what.c_str(), 0xffffffffu));
            else
                static_assert(sizeof(Value) == 0, "a force field of a type the module lacks");
        });
        if (used != fields.size()) {
            std::string unknown;
            for (const auto& item : fields) {
                const std::string key = py::str(item.first).cast<std::string>();
                bool known = false;
                for_each_field(desc, [&](const auto& spec, auto&) { known |= spec.key == key; });
                if (!known) {
                    if (!unknown.empty())
                        unknown += ", ";
                    unknown += key;
                }
            }
            throw py::value_error("a '" + type + "' force has no field " + unknown +
                                  " (its fields: " + keys + ")");
        }
        made = desc;
    });
    if (!made)
        throw py::value_error("unknown force type '" + type + "' (the types: " + types + ")");
    return *made;
}

PlaneDesc make_plane(py::handle point, py::handle normal, py::handle restitution,
                     py::handle friction) {
    PlaneDesc p;
    p.point = to_vec3(point, "point");
    p.normal = to_vec3(normal, "normal");
    p.restitution = to_number(restitution, "restitution");
    p.friction = to_number(friction, "friction");
    return p;
}

const char* precision_name(const PyWorld& w) {
    return w.is_float() ? "float" : "double";
}

template <typename T>
py::array_t<T> vectors(const World<T>& world, bool velocity) {
    const ParticleStore<T>& p = world.particles();
    const std::size_t n = p.size();
    py::array_t<T> out({py::ssize_t(n), py::ssize_t(3)});
    auto a = out.template mutable_unchecked<2>();
    const AlignedVector<T>& x = velocity ? p.vx : p.x;
    const AlignedVector<T>& y = velocity ? p.vy : p.y;
    const AlignedVector<T>& z = velocity ? p.vz : p.z;
    for (std::size_t i = 0; i < n; ++i) {
        a(py::ssize_t(i), 0) = x[i];
        a(py::ssize_t(i), 1) = y[i];
        a(py::ssize_t(i), 2) = z[i];
    }
    return out;
}

/// Steps n times without the GIL. The floating-point mode is `gust simulate`'s (denormals
/// flushed), so the states are the CLI's bit for bit.
void step(PyWorld& w, py::handle count) {
    const std::uint64_t n = to_count(count, "step(n): n", std::uint64_t(1) << 53);
    PyWorld::Use use(w);
    StepStatus last = StepStatus::Ok;
    bool capacity = false;
    {
        py::gil_scoped_release release;
        DenormalFlushGuard flush;
        visit_world(w, [&](auto& world) {
            for (std::uint64_t i = 0; i < n; ++i) {
                last = world.step();
                if (last == StepStatus::NonFinite)
                    return;
                capacity |= last == StepStatus::CapacityReached;
            }
        });
    }
    if (last == StepStatus::NonFinite) {
        visit_world(w, [&](auto& world) {
            const Failure& f = world.failure();
            throw UnstableError("the simulation became unstable at step " + std::to_string(f.step) +
                                ": particle " + std::to_string(f.particle_id) +
                                " has a non-finite " + f.quantity +
                                "; try a smaller dt or integrator='implicit_euler'");
        });
    }
    if (capacity) {
        PyErr_WarnEx(PyExc_RuntimeWarning,
                     "the particle capacity is full: spawns were dropped (raise [simulation] "
                     "max_particles)",
                     1);
    }
}

std::string event_repr(const Event& e) {
    char text[256];
    std::snprintf(text, sizeof text, "Event(%s, id=%u, step=%llu, time=%.17g%s%s)",
                  event_kind_name(e.kind), e.particle.value, (unsigned long long)e.step, e.time,
                  e.collider.kind == ColliderRef::Kind::None ? "" : ", collider=",
                  to_string(e.collider).c_str());
    return text;
}

PyWorld* make_world(const PyScene& s, const std::string& precision, py::handle threads,
                    bool events) {
    if (precision != "float" && precision != "double")
        throw py::value_error("precision must be 'float' or 'double', got '" + precision + "'");
    WorldDesc desc = s.desc->world;
    desc.settings.threads = unsigned(to_count(threads, "threads", 256));
    if (events)
        desc.settings.events = {.birth = true, .death = true, .impact = true};
    auto build = [&]<typename T>() -> PyWorld* {
        auto made = World<T>::create(desc);
        if (!made.ok())
            throw py::value_error("invalid scene:\n" + format_errors(made.errors()));
        return new PyWorld(s.desc,
                           PyWorld::Variant(std::in_place_type<World<T>>, std::move(made).value()));
    };
    return precision == "float" ? build.template operator()<float>()
                                : build.template operator()<double>();
}

PyScene load(py::object path, std::optional<double> dt, std::optional<std::string> integrator,
             std::optional<py::object> seed) {
    const py::object fspath = py::module_::import("os").attr("fspath")(path);
    if (!py::isinstance<py::str>(fspath))
        throw py::type_error("load_scene(path): path must be a str or os.PathLike of str");
    scene::LoadOptions options;
    options.dt = dt;
    if (integrator) {
        options.integrator = parse_integrator(*integrator);
        if (!options.integrator) {
            std::string valid;
            for (std::string_view name : integrator_names()) {
                if (!valid.empty())
                    valid += ", ";
                valid += name;
            }
            throw py::value_error("unknown integrator '" + *integrator + "' (valid: " + valid +
                                  ")");
        }
    }
    if (seed)
        options.seed = to_count(*seed, "seed", ~std::uint64_t(0));
    scene::LoadResult loaded = scene::load_scene(fspath.cast<std::string>(), options);
    if (!loaded) {
        std::string lines;
        for (const scene::Diagnostic& d : loaded.errors) {
            if (!lines.empty())
                lines += "\n";
            lines += d.to_string();
        }
        throw SceneError(lines);
    }
    return PyScene{std::make_shared<const scene::SceneDesc>(std::move(*loaded.scene))};
}

}  // namespace

}  // namespace gust::python

PYBIND11_MODULE(gust, m) {
    using namespace gust;
    using namespace gust::python;
    m.doc() =
        "gust: scenes, worlds and frames of the gust particle engine (docs/python.md).\n"
        "    scene = gust.load_scene('assets/scenes/fountain.toml')\n"
        "    world = scene.world(precision='float', threads=1)\n"
        "    world.step(480); world.positions(); world.state_hash()";
    m.attr("__version__") = GUST_VERSION;

    // SceneError is a ValueError (bad input), the others RuntimeErrors.
    py::register_exception<SceneError>(m, "SceneError", PyExc_ValueError);
    py::register_exception<UnstableError>(m, "UnstableError", PyExc_RuntimeError);
    py::register_exception<RenderError>(m, "RenderError", PyExc_RuntimeError);

    py::class_<Event>(m, "Event", "One thing a step produced (World.events()).")
        .def_property_readonly("kind", [](const Event& e) { return event_kind_name(e.kind); })
        .def_property_readonly("id", [](const Event& e) { return e.particle.value; })
        .def_readonly("step", &Event::step)
        .def_readonly("time", &Event::time)
        .def_property_readonly("position", [](const Event& e) { return to_tuple(e.position); })
        .def_property_readonly("velocity", [](const Event& e) { return to_tuple(e.velocity); })
        .def_property_readonly("normal", [](const Event& e) { return to_tuple(e.normal); })
        .def_property_readonly("velocity_after",
                               [](const Event& e) { return to_tuple(e.velocity_after); })
        .def_property_readonly("collider", [](const Event& e) { return to_string(e.collider); })
        .def_property_readonly("source",
                               [](const Event& e) -> std::optional<std::uint32_t> {
                                   if (!e.source)
                                       return std::nullopt;
                                   return e.source->value;
                               })
        .def("__repr__", &event_repr);

    py::class_<PyScene>(m, "Scene", "A loaded scene file (gust.load_scene).")
        .def("world", &make_world, py::arg("precision") = "double", py::arg("threads") = 1,
             py::arg("events") = true,
             "A new World of this scene: precision 'float' or 'double', threads a step runs on "
             "(0: one per hardware thread; every count gives the same bits), events: record "
             "births, deaths and impacts for World.events().")
        .def_property_readonly("path", [](const PyScene& s) { return s.desc->source.path; })
        .def_property_readonly("dt", [](const PyScene& s) { return s.desc->world.settings.dt; })
        .def_property_readonly("duration", [](const PyScene& s) { return s.desc->duration; })
        .def_property_readonly(
            "integrator",
            [](const PyScene& s) {
                return std::string(integrator_name(s.desc->world.settings.integrator));
            })
        .def_property_readonly("warnings",
                               [](const PyScene& s) {
                                   std::vector<std::string> lines;
                                   for (const scene::Diagnostic& d : s.desc->warnings)
                                       lines.push_back(d.to_string());
                                   return lines;
                               })
        .def("__repr__",
             [](const PyScene& s) { return "<gust.Scene '" + s.desc->source.path + "'>"; });

    m.def("load_scene", &load, py::arg("path"), py::kw_only(), py::arg("dt") = py::none(),
          py::arg("integrator") = py::none(), py::arg("seed") = py::none(),
          "Loads a scene file; dt, integrator and seed replace the file's, as `gust simulate "
          "--dt --integrator` do. Raises gust.SceneError with the loader's `path:line:col: "
          "error: ...` lines.");

    py::class_<PyWorld>(m, "World", "A particle world built from a Scene (Scene.world).")
        .def("step", &step, py::arg("n") = 1,
             "Advances n fixed steps, without holding the GIL. Raises gust.UnstableError when "
             "the state becomes non-finite.")
        .def_property_readonly("time",
                               [](PyWorld& w) {
                                   PyWorld::Use use(w);
                                   return visit_world(w, [](auto& world) { return world.time(); });
                               })
        .def_property_readonly("steps",
                               [](PyWorld& w) {
                                   PyWorld::Use use(w);
                                   return visit_world(w, [](auto& world) { return world.steps(); });
                               })
        .def_property_readonly("dt",
                               [](PyWorld& w) {
                                   PyWorld::Use use(w);
                                   return visit_world(
                                       w, [](auto& world) { return world.settings().dt; });
                               })
        .def_property_readonly("precision", &precision_name)
        .def_property_readonly(
            "integrator",
            [](PyWorld& w) {
                PyWorld::Use use(w);
                return visit_world(w, [](auto& world) {
                    return std::string(integrator_name(world.plan().integrator));
                });
            },
            "The integrator the step plan uses (the scene's, or the one 'auto' picked).")
        .def("__len__",
             [](PyWorld& w) {
                 PyWorld::Use use(w);
                 return visit_world(w, [](auto& world) { return world.size(); });
             })
        .def(
            "state_hash",
            [](PyWorld& w) {
                PyWorld::Use use(w);
                return visit_world(w, [](auto& world) { return world.state_hash(); });
            },
            "The state hash `gust simulate --hash` prints (as an int).")
        .def(
            "positions",
            [](PyWorld& w) {
                PyWorld::Use use(w);
                return visit_world(w,
                                   [](auto& world) -> py::object { return vectors(world, false); });
            },
            "Positions (m) as a new numpy array (n, 3), float32 or float64 by precision, in "
            "storage order (ids() gives each row's particle).")
        .def(
            "velocities",
            [](PyWorld& w) {
                PyWorld::Use use(w);
                return visit_world(w,
                                   [](auto& world) -> py::object { return vectors(world, true); });
            },
            "Velocities (m/s), as positions().")
        .def(
            "ids",
            [](PyWorld& w) {
                PyWorld::Use use(w);
                return visit_world(w, [](auto& world) {
                    const auto& p = world.particles();
                    py::array_t<std::uint32_t> out(py::ssize_t(p.size()));
                    std::copy_n(p.id.begin(), p.size(), out.mutable_data());
                    return out;
                });
            },
            "The particles' ids (numpy uint32, (n,)), in storage order.")
        .def(
            "events",
            [](PyWorld& w) {
                PyWorld::Use use(w);
                return visit_world(w, [](auto& world) {
                    const auto events = world.events();
                    return std::vector<Event>(events.begin(), events.end());
                });
            },
            "The last step's events (births, deaths, impacts), in the order `gust simulate "
            "--events` writes them.")
        .def(
            "energy",
            [](PyWorld& w) {
                PyWorld::Use use(w);
                const Energy e = visit_world(w, [](auto& world) { return world.energy(); });
                py::dict d;
                d["kinetic"] = e.kinetic;
                d["potential"] = e.potential;
                d["total"] = e.total();
                return d;
            },
            "{'kinetic', 'potential', 'total'} in J, as `gust simulate --energy` writes them.")
        .def(
            "find",
            [](PyWorld& w, py::handle id) {
                PyWorld::Use use(w);
                const std::uint32_t value = to_id(id, "find(id): id");
                return visit_world(w, [&](auto& world) { return world.find(ParticleId{value}); });
            },
            py::arg("id"), "The particle's row in positions() while it is alive, else None.")
        .def(
            "spawn",
            [](PyWorld& w, py::handle position, py::handle velocity, py::handle mass,
               py::handle charge, bool pinned, py::handle radius) -> std::optional<std::uint32_t> {
                ParticleDesc p;
                p.position = to_vec3(position, "position");
                p.velocity = to_vec3(velocity, "velocity");
                p.mass = to_number(mass, "mass");
                p.charge = to_number(charge, "charge");
                p.pinned = pinned;
                p.radius = to_number(radius, "radius");
                PyWorld::Use use(w);
                const ParticleId id = visit_world(w, [&](auto& world) { return world.spawn(p); });
                if (!id.valid())
                    return std::nullopt;
                return id.value;
            },
            py::arg("position"), py::arg("velocity") = py::make_tuple(0.0, 0.0, 0.0),
            py::arg("mass") = 1.0, py::arg("charge") = 0.0, py::arg("pinned") = false,
            py::arg("radius") = 0.0,
            "A new particle, alive at once; its id, or None when the world is full.")
        .def(
            "kill",
            [](PyWorld& w, py::handle id) {
                const std::uint32_t value = to_id(id, "kill(id): id");
                PyWorld::Use use(w);
                return visit_world(w, [&](auto& world) { return world.kill(ParticleId{value}); });
            },
            py::arg("id"), "Removes the particle before the next step; False if it is not alive.")
        .def(
            "emit",
            [](PyWorld& w, py::handle emitter, py::handle count) {
                const std::uint32_t e = to_id(emitter, "emit(emitter, count): emitter");
                const auto n =
                    std::uint32_t(to_count(count, "emit(emitter, count): count", 0xffffffffu));
                PyWorld::Use use(w);
                visit_world(w, [&](auto& world) { world.emit(EmitterId{e}, n); });
            },
            py::arg("emitter"), py::arg("count"), "A burst of count particles in the next step.")
        .def(
            "set_emitter_transform",
            [](PyWorld& w, py::handle emitter, py::handle position, py::handle direction) {
                const std::uint32_t e = to_id(emitter, "set_emitter_transform: emitter");
                const Vec3d p = to_vec3(position, "position");
                const Vec3d d = to_vec3(direction, "direction");
                PyWorld::Use use(w);
                visit_world(w,
                            [&](auto& world) { world.set_emitter_transform(EmitterId{e}, p, d); });
            },
            py::arg("emitter"), py::arg("position"), py::arg("direction"),
            "The emitter reaches this pose at the end of the next step.")
        .def(
            "set_emitter_active",
            [](PyWorld& w, py::handle emitter, bool active) {
                const std::uint32_t e = to_id(emitter, "set_emitter_active: emitter");
                PyWorld::Use use(w);
                visit_world(w,
                            [&](auto& world) { world.set_emitter_active(EmitterId{e}, active); });
            },
            py::arg("emitter"), py::arg("active"))
        .def(
            "add_force",
            [](PyWorld& w, const std::string& type, const py::kwargs& fields) {
                const ForceDesc f = make_force(type, fields);
                PyWorld::Use use(w);
                return visit_world(w, [&](auto& world) { return world.add_force(f).value; });
            },
            py::arg("type"),
            "A new force, e.g. add_force('drag', coefficient=0.2), with a scene's [[forces]] "
            "keys; returns its id.")
        .def(
            "set_force",
            [](PyWorld& w, py::handle id, const std::string& type, const py::kwargs& fields) {
                const std::uint32_t value = to_id(id, "set_force: id");
                const ForceDesc f = make_force(type, fields);
                PyWorld::Use use(w);
                visit_world(w, [&](auto& world) { world.set_force(ForceId{value}, f); });
            },
            py::arg("id"), py::arg("type"), "Replaces the force with this id.")
        .def(
            "remove_force",
            [](PyWorld& w, py::handle id) {
                const std::uint32_t value = to_id(id, "remove_force: id");
                PyWorld::Use use(w);
                visit_world(w, [&](auto& world) { world.remove_force(ForceId{value}); });
            },
            py::arg("id"))
        .def(
            "add_plane",
            [](PyWorld& w, py::handle point, py::handle normal, py::handle restitution,
               py::handle friction, py::handle velocity) {
                const PlaneDesc p = make_plane(point, normal, restitution, friction);
                const Vec3d v = to_vec3(velocity, "velocity");
                PyWorld::Use use(w);
                return visit_world(w, [&](auto& world) { return world.add_plane(p, v).value; });
            },
            py::arg("point") = py::make_tuple(0.0, 0.0, 0.0),
            py::arg("normal") = py::make_tuple(0.0, 1.0, 0.0), py::arg("restitution") = 0.5,
            py::arg("friction") = 0.0, py::arg("velocity") = py::make_tuple(0.0, 0.0, 0.0),
            "A new wall; returns its id.")
        .def(
            "set_plane",
            [](PyWorld& w, py::handle id, py::handle point, py::handle normal,
               py::handle restitution, py::handle friction, py::handle velocity) {
                const std::uint32_t value = to_id(id, "set_plane: id");
                const PlaneDesc p = make_plane(point, normal, restitution, friction);
                const Vec3d v = to_vec3(velocity, "velocity");
                PyWorld::Use use(w);
                visit_world(w, [&](auto& world) { world.set_plane(PlaneId{value}, p, v); });
            },
            py::arg("id"), py::arg("point") = py::make_tuple(0.0, 0.0, 0.0),
            py::arg("normal") = py::make_tuple(0.0, 1.0, 0.0), py::arg("restitution") = 0.5,
            py::arg("friction") = 0.0, py::arg("velocity") = py::make_tuple(0.0, 0.0, 0.0),
            "Replaces the wall with this id from the next step on; velocity (m/s) moves it.")
        .def(
            "remove_plane",
            [](PyWorld& w, py::handle id) {
                const std::uint32_t value = to_id(id, "remove_plane: id");
                PyWorld::Use use(w);
                visit_world(w, [&](auto& world) { world.remove_plane(PlaneId{value}); });
            },
            py::arg("id"))
        .def(
            "save_state",
            [](PyWorld& w) {
                PyWorld::Use use(w);
                const std::vector<std::uint8_t> bytes =
                    visit_world(w, [](auto& world) { return world.save_state(); });
                return py::bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size());
            },
            "The whole dynamic state as bytes (what `gust simulate --save-state` writes).")
        .def(
            "load_state",
            [](PyWorld& w, const py::bytes& data) {
                const std::string_view view(data);
                const std::span<const std::uint8_t> bytes(
                    reinterpret_cast<const std::uint8_t*>(view.data()), view.size());
                PyWorld::Use use(w);
                const bool ok =
                    visit_world(w, [&](auto& world) { return world.load_state(bytes); });
                if (!ok)
                    throw py::value_error(
                        std::string("load_state: not a snapshot of this scene at ") +
                        precision_name(w) + " precision (save_state of a world of the same scene)");
            },
            py::arg("state"))
        .def("__repr__", [](PyWorld& w) {
            PyWorld::Use use(w);
            return visit_world(w, [&](auto& world) {
                return "<gust.World " + std::string(precision_name(w)) + ", " +
                       std::to_string(world.size()) + " particles, step " +
                       std::to_string(world.steps()) + ">";
            });
        });

    bind_renderer(m);
}
