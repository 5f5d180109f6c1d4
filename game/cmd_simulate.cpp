// `gust simulate`: physics only, no GL context (DESIGN.md, "The command-line contract").
//
//   gust simulate SCENE.toml [--steps N | --duration T] [--dt H] [--integrator NAME]
//                [--precision double|float] [--dump FILE.csv] [--energy FILE.csv] [--verbose]
//                [--save-state FILE] [--load-state FILE] [--hash] [--threads N]
//                [--events FILE.csv]
//
// --load-state resumes from a World::save_state snapshot of the same scene and precision (then
// --steps counts the steps after it); --save-state writes the final state as one; --hash
// prints World::state_hash() of the final state on stdout as 0x0123456789abcdef (the
// determinism tests compare it with committed values). --events turns on every event kind
// (WorldSettings::events) and writes each step's World::events() as
// step,time,kind,id,x,y,z,vx,vy,vz,nx,ny,nz,collider.
//
// Exit codes: 0 done; 1 a file could not be written (or a snapshot read); 2 bad scene or usage
// (located errors on stderr, nothing written); 3 the state became non-finite (step, particle and
// quantity named; nothing written). Output files are written under a temporary name next to
// the final one and renamed when the run has succeeded, so a file that exists is whole.
#include <unistd.h>
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/fp_env.h"
#include "game/cli_parse.h"
#include "game/commands.h"
#include "gust/physics.h"
#include "gust/scene_loader.h"

namespace gust::game {
namespace {

struct SimulateOptions {
    std::string scene;
    std::string steps;  // parsed here: CLI11 2.1 reads "-4" as 2^64 - 4 and "010" as octal
    double duration = 0.0;
    double dt = 0.0;
    std::string integrator;
    std::string precision = "double";
    std::string dump;
    std::string energy;
    std::string events;
    std::string save_state;
    std::string load_state;
    std::string threads;  // parsed here, like steps
    bool hash = false;
    bool verbose = false;
    // Which of the optional ones were given.
    bool has_steps = false;
    bool has_duration = false;
    bool has_dt = false;
    bool has_integrator = false;
};

void error(const std::string& message) {
    std::fprintf(stderr, "gust simulate: error: %s\n", message.c_str());
}

/// A file written under a temporary name in the same directory and renamed into place by
/// commit(); removed when dropped uncommitted. Nothing half-written is ever seen at `path`.
class AtomicFile {
public:
    /// Empty path: no file (every call is a no-op).
    explicit AtomicFile(std::string path) : path_(std::move(path)) {}
    ~AtomicFile() {
        if (file_ != nullptr)
            std::fclose(file_);
        if (!temp_.empty())
            std::remove(temp_.c_str());
    }
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    bool wanted() const { return !path_.empty(); }
    std::FILE* get() const { return file_; }

    /// Opens the temporary file; on failure prints the reason and returns false.
    bool open() {
        if (!wanted())
            return true;
        temp_ = path_ + ".tmp-" + std::to_string(::getpid());
        file_ = std::fopen(temp_.c_str(), "wb");
        if (file_ == nullptr) {
            error("cannot write '" + path_ + "': " + std::strerror(errno));
            temp_.clear();
            return false;
        }
        return true;
    }

    /// Flushes, closes and renames into place; on failure prints the reason and returns false.
    bool commit() {
        if (!wanted())
            return true;
        // The cause is the errno of the call that failed: fflush's, else fclose's.
        errno = 0;
        const bool written = std::fflush(file_) == 0 && !std::ferror(file_);
        const int write_errno = errno;
        errno = 0;
        const bool closed = std::fclose(file_) == 0;
        const int close_errno = errno;
        file_ = nullptr;
        if (!written || !closed) {
            const int cause = !written ? write_errno : close_errno;
            error("cannot write '" + path_ +
                  "': " + (cause != 0 ? std::strerror(cause) : "an I/O error"));
            return false;
        }
        if (std::rename(temp_.c_str(), path_.c_str()) != 0) {
            error("cannot rename '" + temp_ + "' to '" + path_ + "': " + std::strerror(errno));
            return false;
        }
        temp_.clear();
        return true;
    }

private:
    std::string path_;
    std::string temp_;
    std::FILE* file_ = nullptr;
};

void write_energy_row(std::FILE* file, std::uint64_t step, double t, const Energy& e) {
    std::fprintf(file, "%llu,%.17g,%.17g,%.17g,%.17g\n", static_cast<unsigned long long>(step), t,
                 e.kinetic, e.potential, e.total());
}

/// The final state, one row a live particle in id order, with round-trip precision for T.
template <typename T>
void write_dump(std::FILE* file, const World<T>& world) {
    const ParticleStore<T>& p = world.particles();
    std::vector<std::size_t> order(p.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(),
              [&p](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
    const char* row = sizeof(T) == sizeof(float) ? "%u,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n"
                                                 : "%u,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n";
    std::fputs("id,x,y,z,vx,vy,vz\n", file);
    for (std::size_t i : order) {
        std::fprintf(file, row, static_cast<unsigned>(p.id[i]), double(p.x[i]), double(p.y[i]),
                     double(p.z[i]), double(p.vx[i]), double(p.vy[i]), double(p.vz[i]));
    }
}

constexpr const char* kEventsHeader = "step,time,kind,id,x,y,z,vx,vy,vz,nx,ny,nz,collider\n";

/// The last step's events, one row each, in World::events() order (independent of threads).
template <typename T>
void write_events(std::FILE* file, const World<T>& world) {
    for (const Event& e : world.events()) {
        std::fprintf(file,
                     "%llu,%.17g,%s,%u,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%s\n",
                     static_cast<unsigned long long>(e.step), e.time, event_kind_name(e.kind),
                     static_cast<unsigned>(e.particle.value), e.position.x, e.position.y,
                     e.position.z, e.velocity.x, e.velocity.y, e.velocity.z, e.normal.x, e.normal.y,
                     e.normal.z, to_string(e.collider).c_str());
    }
}

/// The whole file, or nullopt with errno set.
std::optional<std::vector<std::uint8_t>> read_bytes(const std::string& path) {
    std::FILE* file = std::fopen(path.c_str(), "rb");
    if (file == nullptr)
        return std::nullopt;
    std::vector<std::uint8_t> bytes;
    std::uint8_t buffer[1 << 16];
    std::size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof buffer, file)) > 0)
        bytes.insert(bytes.end(), buffer, buffer + n);
    const bool failed = std::ferror(file) != 0;
    const int saved = errno;
    std::fclose(file);
    if (failed) {
        errno = saved != 0 ? saved : EIO;
        return std::nullopt;
    }
    return bytes;
}

template <typename T>
int run_world(const scene::SceneDesc& scene, std::uint64_t steps, const SimulateOptions& o) {
    WorldDesc desc = scene.world;
    if (!o.events.empty())
        desc.settings.events = {.birth = true, .death = true, .impact = true};
    World<T> world = World<T>::create(desc).value();
    if (o.verbose)
        std::fputs(world.plan().describe().c_str(), stderr);
    if (!o.load_state.empty()) {
        const auto bytes = read_bytes(o.load_state);
        if (!bytes) {
            error("cannot read the snapshot '" + o.load_state + "': " + std::strerror(errno));
            return kExitFailure;
        }
        if (!world.load_state(*bytes)) {
            error("'" + o.load_state + "' is not a snapshot of this scene at " +
                  (sizeof(T) == sizeof(float) ? "float" : "double") +
                  " precision (written by --save-state from the same scene)");
            return kExitBadInput;
        }
    }

    AtomicFile dump(o.dump);
    AtomicFile energy(o.energy);
    AtomicFile snapshot(o.save_state);
    AtomicFile events(o.events);
    if (!dump.open() || !energy.open() || !snapshot.open() || !events.open())
        return kExitFailure;
    if (events.wanted())
        std::fputs(kEventsHeader, events.get());
    if (energy.wanted()) {
        std::fputs("step,t,kinetic,potential,total\n", energy.get());
        write_energy_row(energy.get(), world.steps(), world.time(), world.energy());
    }

    const auto start = std::chrono::steady_clock::now();
    bool capacity_warned = false;
    {
        DenormalFlushGuard flush;
        for (std::uint64_t i = 0; i < steps; ++i) {
            const StepStatus status = world.step();
            if (status == StepStatus::NonFinite) {
                const Failure& f = world.failure();
                char where[64];
                std::snprintf(where, sizeof where, "%.9g", double(f.step) * world.settings().dt);
                error("the simulation became unstable at step " + std::to_string(f.step) +
                      " (t = " + where + " s): particle " + std::to_string(f.particle_id) +
                      " has a non-finite " + f.quantity +
                      "; try a smaller --dt or --integrator implicit_euler (nothing written)");
                return kExitUnstable;
            }
            if (status == StepStatus::CapacityReached && !capacity_warned) {
                capacity_warned = true;
                std::fprintf(stderr,
                             "gust simulate: warning: the particle capacity (%zu) is full at "
                             "step %llu: spawns are dropped from now on (raise [simulation] "
                             "max_particles)\n",
                             world.particles().capacity(),
                             static_cast<unsigned long long>(world.steps()));
            }
            if (energy.wanted()) {
                write_energy_row(energy.get(), world.steps(), world.time(), world.energy());
            }
            if (events.wanted())
                write_events(events.get(), world);
        }
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    if (dump.wanted())
        write_dump(dump.get(), world);
    if (snapshot.wanted()) {
        const std::vector<std::uint8_t> bytes = world.save_state();
        std::fwrite(bytes.data(), 1, bytes.size(), snapshot.get());
    }
    if (!dump.commit() || !energy.commit() || !snapshot.commit() || !events.commit())
        return kExitFailure;
    if (o.hash)
        std::printf("0x%016llx\n", static_cast<unsigned long long>(world.state_hash()));

    std::string dropped;
    if (world.dropped_spawns() > 0) {
        dropped = ", " + std::to_string(world.dropped_spawns()) + " spawns dropped";
    }
    std::fprintf(stderr,
                 "gust simulate: %llu steps (t = %.6g s, dt = %.6g s, %s, %s), %zu particle%s%s, "
                 "%.3f s wall (%.0f steps/s)\n",
                 static_cast<unsigned long long>(steps), world.time(), world.settings().dt,
                 std::string(integrator_name(world.plan().integrator)).c_str(),
                 sizeof(T) == sizeof(float) ? "float" : "double", world.size(),
                 world.size() == 1 ? "" : "s", dropped.c_str(), wall,
                 wall > 0.0 ? double(steps) / wall : 0.0);
    return kExitOk;
}

int simulate(const SimulateOptions& o) {
    std::uint64_t steps_given = 0;
    if (o.has_steps) {
        const auto count = parse_count(o.steps);
        if (!count) {
            error("--steps must be a whole number >= 0, got '" + o.steps + "'");
            return kExitBadInput;
        }
        steps_given = *count;
    }
    scene::LoadOptions load;
    if (o.has_dt) {
        if (!(o.dt > 0.0) || !std::isfinite(o.dt)) {
            error("--dt must be a positive, finite number of seconds, got " + shortest(o.dt));
            return kExitBadInput;
        }
        load.dt = o.dt;
    }
    if (o.has_integrator) {
        load.integrator = parse_integrator(o.integrator);
        if (!load.integrator) {
            std::string valid;
            for (std::string_view name : integrator_names()) {
                valid += valid.empty() ? "" : ", ";
                valid += name;
            }
            error("unknown integrator '" + o.integrator + "' (valid: " + valid + ")");
            return kExitBadInput;
        }
    }
    if (!o.threads.empty()) {
        load.threads = parse_threads(o.threads);
        if (!load.threads) {
            error(threads_error(o.threads));
            return kExitBadInput;
        }
    }
    if (o.has_duration && !(o.duration >= 0.0 && std::isfinite(o.duration))) {
        error("--duration must be a finite number of seconds >= 0, got " + shortest(o.duration));
        return kExitBadInput;
    }

    scene::LoadResult loaded = scene::load_scene(o.scene, load);
    if (!loaded) {
        for (const scene::Diagnostic& d : loaded.errors) {
            std::fprintf(stderr, "%s\n", d.to_string().c_str());
        }
        return kExitBadInput;
    }
    const scene::SceneDesc& scene = *loaded.scene;
    for (const scene::Diagnostic& d : scene.warnings) {
        std::fprintf(stderr, "%s\n", d.to_string().c_str());
    }
    const double dt = scene.world.settings.dt;
    // The scene's own duration was checked against 2^53 steps by the loader.
    const std::optional<std::uint64_t> covering =
        scene::steps_covering(o.has_duration ? o.duration : scene.duration, dt);
    if (!o.has_steps && !covering) {
        error("--duration " + shortest(o.duration) +
              " is more than 2^53 steps of dt = " + shortest(dt) + " s");
        return kExitBadInput;
    }
    const std::uint64_t steps = o.has_steps ? steps_given : *covering;
    try {
        return o.precision == "float" ? run_world<float>(scene, steps, o)
                                      : run_world<double>(scene, steps, o);
    } catch (const std::bad_alloc&) {
        error("out of memory building the world (lower [simulation] max_particles)");
        return kExitFailure;
    }
}

}  // namespace

void register_simulate(CLI::App& app, std::function<int()>& run) {
    auto options = std::make_shared<SimulateOptions>();
    CLI::App* sub = app.add_subcommand(
        "simulate", "Run the physics of a scene with no GL context; write its state and energy");
    sub->add_option("scene", options->scene, "Scene file (TOML, docs/scene-format.md)")->required();
    CLI::Option* steps =
        sub->add_option("--steps", options->steps, "Number of fixed steps to run (N >= 0)");
    CLI::Option* duration =
        sub->add_option("--duration", options->duration,
                        "Simulated seconds to run (default: the scene's [simulation] duration)");
    steps->excludes(duration);
    CLI::Option* dt =
        sub->add_option("--dt", options->dt, "Fixed step in seconds (overrides the scene)");
    CLI::Option* integrator = sub->add_option(
        "--integrator", options->integrator,
        "euler, symplectic_euler, midpoint, rk4, verlet, boris, implicit_euler or auto "
        "(overrides the scene)");
    sub->add_option("--precision", options->precision, "Scalar type of the simulation")
        ->check(CLI::IsMember({"double", "float"}));
    sub->add_option("--dump", options->dump,
                    "Write the final state: id,x,y,z,vx,vy,vz, one row a particle in id order");
    sub->add_option(
        "--energy", options->energy,
        "Write step,t,kinetic,potential,total for the first state and every step after");
    sub->add_option("--events", options->events,
                    "Write every step's events (births, deaths, impacts): "
                    "step,time,kind,id,x,y,z,vx,vy,vz,nx,ny,nz,collider");
    sub->add_option("--save-state", options->save_state,
                    "Write the final state as a snapshot that --load-state resumes from");
    sub->add_option("--load-state", options->load_state,
                    "Start from a snapshot of this scene (written by --save-state)");
    sub->add_flag("--hash", options->hash,
                  "Print the final state hash on stdout (0x0123456789abcdef)");
    sub->add_flag("--verbose", options->verbose, "Print the step plan to stderr");
    sub->add_option("--threads", options->threads,
                    "Threads a step runs on (default 1; 0: one per hardware thread); every count "
                    "gives the same bits");
    sub->callback([options, steps, duration, dt, integrator, &run] {
        options->has_steps = steps->count() > 0;
        options->has_duration = duration->count() > 0;
        options->has_dt = dt->count() > 0;
        options->has_integrator = integrator->count() > 0;
        run = [options] { return simulate(*options); };
    });
}

}  // namespace gust::game
