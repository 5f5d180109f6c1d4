// `gust run`: a scene through the fixed-timestep loop into PNG frames, headless.
//
//   gust run SCENE.toml|--demo NAME [--frames N] [--fps F] [--out DIR] [--size WxH]
//            [--backend egl|osmesa|sdl] [--realtime] [--seed S] [--precision double|float]
//            [--stats FILE] [--quiet] [--threads N] [--first-frame K] [--contact-sheet F.png]
//            [--video FILE.mp4]
//
// `--demo fireworks` is the code-driven demo (game/fireworks.h): each step goes through its
// game, which moves the world first and reads its events after, and --stats adds its counts
// ("fireworks": rockets, bursts, landings, flashes).
// Offline (the default) every frame advances simulated time by exactly 1/fps, as fast as the
// machine allows; --realtime paces frames to the wall clock and renders them when due. Frames
// are written by a pool of threads, each to a temporary name and then renamed, so a killed run
// leaves only whole frames. The output directory is checked before anything is rendered, and
// temporaries a killed run left in it are removed (engine/render/frame_writer.h). A frame that
// cannot be written stops the run: "gust run: error: frame 17 (DIR/frame_000017.png): cannot
// write: No space left on device", exit 1. SIGINT and SIGTERM stop it too, after the frames
// already rendered are written (exit 1). Exit codes: 0 done; 1 no GL context, an I/O failure or
// a stop signal; 2 bad scene or usage (nothing written); 3 the simulation became unstable.
//
// --video FILE.mp4 also encodes every rendered frame, at --fps, into an H.264 video on the
// writers' side (engine/render/video_writer.h); without --out it writes the video alone. Its
// checks come before anything is rendered: an odd --size (yuv420p has no odd sizes), a name
// not ending in .mp4 or --realtime (which skips frames when late) are usage errors (exit 2), a
// libavcodec without libx264 or a file that cannot be created exit 1. The video is renamed into
// place only when every frame went into it, so a failed run leaves none.
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "engine/render/contact_sheet.h"
#include "engine/render/frame_writer.h"
#include "engine/render/gl_context.h"
#include "engine/render/png_io.h"
#include "engine/render/renderer.h"
#include "engine/render/video_writer.h"
#include "game/cli_parse.h"
#include "game/commands.h"
#include "game/demo_scenes.h"
#include "game/fireworks.h"
#include "game/fireworks_view.h"
#include "game/particle_view.h"
#include "game/scene_frame.h"
#include "gust/fixed_step_loop.h"
#include "gust/isa.h"
#include "gust/physics.h"
#include "gust/scene_loader.h"

namespace gust::game {
namespace {

struct RunOptions {
    std::string scene;
    std::string demo;
    std::string frames;       // parsed here, as in simulate: CLI11 2.1 reads "-4" as 2^64 - 4
    std::string first_frame;  // parsed here, like frames
    double fps = 30.0;
    std::string out;
    std::string size = "1280x720";
    std::string backend = "auto";
    bool realtime = false;
    std::string seed;     // parsed here, like frames
    std::string threads;  // parsed here, like frames
    std::string precision = "double";
    std::string stats;
    std::string contact_sheet;
    std::string video;
    bool quiet = false;
};

void error(const std::string& message) {
    std::fprintf(stderr, "gust run: error: %s\n", message.c_str());
}

std::optional<std::pair<int, int>> parse_size(const std::string& text) {
    const auto x = text.find('x');
    if (x == std::string::npos)
        return std::nullopt;
    const auto w = parse_count(text.substr(0, x));
    const auto h = parse_count(text.substr(x + 1));
    constexpr std::uint64_t kMax = 16384;
    if (!w || !h || *w == 0 || *h == 0 || *w > kMax || *h > kMax)
        return std::nullopt;
    return std::pair{int(*w), int(*h)};
}

/// Milliseconds spent in each stage of the loop, summed over frames.
struct StageClock {
    double simulate = 0, draw = 0, read_back = 0;
};

double ms_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

class Progress {
public:
    Progress(std::uint64_t total, bool enabled) : total_(total), enabled_(enabled && isatty(2)) {}
    void update(std::uint64_t done, double elapsed_s) {
        if (!enabled_)
            return;
        const double fps = elapsed_s > 0 ? double(done) / elapsed_s : 0.0;
        const double left = fps > 0 ? double(total_ - done) / fps : 0.0;
        constexpr int kWidth = 30;
        const int filled = total_ ? int(kWidth * done / total_) : kWidth;
        std::string bar(std::size_t(filled), '#');
        bar.resize(kWidth, '-');
        std::fprintf(stderr, "\r[%s] %llu/%llu frames  %5.1f fps  %5.1f s left ", bar.c_str(),
                     (unsigned long long)done, (unsigned long long)total_, fps, left);
        if (done == total_)
            std::fputc('\n', stderr);
    }

private:
    std::uint64_t total_;
    bool enabled_;
};

// The signal that asked the run to stop, or 0. A signal handler can reach nothing but a global:
// only the handler writes it, only the frame loop reads it.
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void on_stop_signal(int signal) {
    g_stop_signal = signal;
}

/// While alive, SIGINT and SIGTERM stop the frame loop before its next frame instead of killing
/// the process, so that the frames already rendered are written and no temporary is left. Each
/// handler runs once (SA_RESETHAND): a second Ctrl-C kills as usual. A signal the caller had
/// ignored stays ignored.
class StopSignals {
public:
    StopSignals() {
        struct sigaction action = {};
        action.sa_handler = on_stop_signal;
        action.sa_flags = SA_RESETHAND | SA_RESTART;
        sigemptyset(&action.sa_mask);
        for (std::size_t i = 0; i < kSignals.size(); ++i) {
            sigaction(kSignals[i], nullptr, &previous_[i]);
            if (previous_[i].sa_handler != SIG_IGN)
                sigaction(kSignals[i], &action, nullptr);
        }
    }
    ~StopSignals() {
        for (std::size_t i = 0; i < kSignals.size(); ++i)
            sigaction(kSignals[i], &previous_[i], nullptr);
    }
    StopSignals(const StopSignals&) = delete;
    StopSignals& operator=(const StopSignals&) = delete;

    /// "SIGINT" or "SIGTERM" once one arrived; nullptr before.
    static const char* received() {
        const int signal = g_stop_signal;
        return signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : nullptr;
    }

private:
    static constexpr std::array<int, 2> kSignals = {SIGINT, SIGTERM};
    std::array<struct sigaction, 2> previous_ = {};
};

template <typename T>
int run_scene(const RunOptions& o, const scene::SceneDesc& sc, const std::string& name, int width,
              int height, std::uint64_t first, std::uint64_t frames,
              const std::vector<render::Backend>& backends) {
    const auto step = Rational::from_double(sc.world.settings.dt);
    const auto fps = Rational::from_double(o.fps);
    if (!step || !fps) {
        error("dt and --fps must be representable as fractions with denominators below 2^31");
        return kExitBadInput;
    }
    if (!o.video.empty() && fps->num > std::numeric_limits<int>::max()) {
        error("--video needs --fps as a fraction with a numerator below 2^31");
        return kExitBadInput;
    }
    FixedStepSettings loop_settings;
    loop_settings.step = *step;
    loop_settings.frame_period = Rational::make(fps->den, fps->num);
    FixedStepLoop loop(loop_settings);

    // The GL context and the renderer first: a machine without GL gets its error before the
    // frame directory is made, and is left nothing.
    render::ContextOptions context_options;
    context_options.backends = backends;
    auto context = render::create_context(context_options);
    if (!context) {
        error(context.error());
        return kExitFailure;
    }
    render::GlContext& gl = *context.value();
    auto renderer_result = render::Renderer::create(gl);
    if (!renderer_result) {
        error(renderer_result.error());
        return kExitFailure;
    }
    // The sprite texture. The loader checked that the file is a PNG; a damaged one is reported
    // where the scene names it, as the loader would (exit 2), before any output is made.
    const auto made_texture = create_look_texture(renderer_result.value(), sc.look);
    if (!made_texture) {
        const scene::Diagnostic d{
            scene::Severity::Error, sc.source.path, sc.source.render.value("texture"),
            "cannot read texture '" + sc.look.texture + "': " + made_texture.error()};
        std::fprintf(stderr, "%s\n", d.to_string().c_str());
        return kExitBadInput;
    }
    const std::uint32_t texture = made_texture.value();

    // The video before the frame directory: a video that cannot be created leaves no directory.
    std::unique_ptr<render::VideoWriter> video;
    if (!o.video.empty()) {
        render::VideoSettings video_settings;
        video_settings.path = o.video;
        video_settings.width = width;
        video_settings.height = height;
        video_settings.fps_num = int(fps->num);
        video_settings.fps_den = int(fps->den);
        auto opened = render::VideoWriter::open(video_settings);
        if (!opened) {
            error("--video " + o.video + ": " + opened.error());
            return kExitFailure;
        }
        video = std::move(opened).value();
    }
    // A video alone needs no frame directory; otherwise the frames go to --out or out/NAME.
    const std::string out_dir = !o.out.empty() ? o.out : o.video.empty() ? "out/" + name : "";
    render::FrameWriterSettings writer_settings;
    writer_settings.directory = out_dir;
    auto writer_result = render::FrameWriter::create(writer_settings, std::move(video));
    if (!writer_result) {
        error(writer_result.error());
        return kExitFailure;
    }
    render::FrameWriter& writer = *writer_result.value();
    if (const std::uint64_t stale = writer.stats().stale_temporaries_removed; stale > 0) {
        std::fprintf(stderr,
                     "gust run: removed %llu temporary file%s that an earlier, killed run left "
                     "in %s\n",
                     (unsigned long long)stale, stale == 1 ? "" : "s", out_dir.c_str());
    }
    render::Renderer& renderer = renderer_result.value();
    if (!o.quiet)
        std::fprintf(stderr, "gust run: %s\n", gl.description().c_str());

    World<T> world = World<T>::create(sc.world).value();
    ParticleView<T> view(sc.look);
    // The code-driven demo: its game moves the world between steps and adds to the frame.
    std::optional<FireworksGame<T>> game;
    if (o.demo == kFireworksDemo)
        game.emplace();
    ParticleDraw draw;
    std::vector<float> spring_ends;

    SteadyClock wall_clock;
    StageClock stage;
    Progress progress(frames, !o.quiet);
    const auto start = std::chrono::steady_clock::now();
    int status = kExitOk;
    bool capacity_warned = false;
    const StopSignals stop_signals;
    std::optional<render::ContactSheet> sheet;
    if (!o.contact_sheet.empty())
        sheet.emplace(first, frames, width, height);
    // Frames before the first are stepped as a whole run steps them, and not drawn: a render
    // split into chunks at any frames has the pixels of the whole one.
    for (std::uint64_t frame = 0; frame < first + frames; ++frame) {
        if (const char* signal = StopSignals::received()) {
            error(std::string("stopped by ") + signal + " before frame " + std::to_string(frame));
            status = kExitFailure;
            break;
        }
        // Simulate: frame 0 shows the initial state; every later frame one frame period on.
        int steps = 0;
        if (o.realtime) {
            if (frame > 0)
                wall_clock.sleep_until_ns(loop.next_frame_due_ns());
            steps = loop.advance(wall_clock);
        } else if (frame > 0) {
            steps = loop.advance_frame();
        }
        auto t0 = std::chrono::steady_clock::now();
        for (int k = 0; k < steps; ++k) {
            if (k == steps - 1)
                view.remember(world);
            const StepStatus s = game ? game->step(world) : world.step();
            if (s == StepStatus::NonFinite) {
                const Failure& f = world.failure();
                std::fprintf(stderr,
                             "gust run: error: the simulation became unstable at step %llu: "
                             "particle %u has a non-finite %s\n",
                             (unsigned long long)f.step, f.particle_id, f.quantity.c_str());
                status = kExitUnstable;
                break;
            }
            if (s == StepStatus::CapacityReached && !capacity_warned) {
                std::fprintf(stderr,
                             "gust run: warning: particle capacity full at t = %g s; spawns are "
                             "dropped (raise [simulation] max_particles)\n",
                             world.time());
                capacity_warned = true;
            }
        }
        if (status != kExitOk)
            break;
        if (steps == 0)
            view.remember(world);
        stage.simulate += ms_since(t0);
        if (frame < first) {
            // A trail is the positions of the frames before: a split render rebuilds them as
            // the whole run saw them, drawing nothing.
            if (view.has_trails()) {
                view.build(world, loop.alpha(), draw);
                view.record_trails(world, draw, loop.simulated_seconds(), o.fps);
            }
            continue;
        }

        // Draw.
        t0 = std::chrono::steady_clock::now();
        view.build(world, loop.alpha(), draw);
        if (view.has_trails()) {
            view.record_trails(world, draw, loop.simulated_seconds(), o.fps);
            view.build_trails(draw);
        }
        if (game)
            add_fireworks_sprites(*game, world, draw);
        if (render::Status s = draw_scene_frame(renderer, sc, world, draw, loop.simulated_seconds(),
                                                width, height, texture, spring_ends);
            !s) {
            error(s.error());
            status = kExitFailure;
            break;
        }
        stage.draw += ms_since(t0);

        // Read back, then hand the frame to the writers.
        t0 = std::chrono::steady_clock::now();
        render::Image image = writer.recycled_image();
        renderer.read_pixels(image);
        if (sheet && sheet->wants(frame))
            sheet->add(frame, image);
        stage.read_back += ms_since(t0);
        writer.submit(frame, std::move(image));
        if (writer.has_errors())
            break;
        progress.update(frame + 1 - first, ms_since(start) / 1000.0);
    }
    const render::FrameWriterStats ws = writer.finish();
    const double wall = ms_since(start) / 1000.0;
    for (const std::string& e : ws.errors)
        error(e);
    if (!ws.errors.empty() && status == kExitOk)
        status = kExitFailure;

    const LoopTelemetry& tel = loop.telemetry();
    const double n = double(std::max<std::uint64_t>(ws.frames_written, 1));
    const std::string into = out_dir.empty()   ? o.video
                             : o.video.empty() ? out_dir
                                               : out_dir + " and " + o.video;
    char line[1024];
    std::snprintf(line, sizeof line,
                  "gust run: %llu frames %dx%d into %s in %.2f s (%.1f frames/s); %lld steps "
                  "(%d-%d a frame, %.3f s dropped); ms a frame: simulate %.2f, draw %.2f, read "
                  "back %.2f, encode %.2f, write %.2f, queue wait %.2f",
                  (unsigned long long)ws.frames_written, width, height, into.c_str(), wall,
                  double(ws.frames_written) / std::max(wall, 1e-9), (long long)tel.steps,
                  tel.min_substeps, tel.max_substeps, tel.dropped_seconds, stage.simulate / n,
                  stage.draw / n, stage.read_back / n, ws.encode.mean_ms(), ws.write.mean_ms(),
                  ws.wait.total_ms / n);
    std::string summary = line;
    if (!o.video.empty()) {
        std::snprintf(line, sizeof line, ", video %.2f", ws.video.mean_ms());
        summary += line;
    }
    if (!o.quiet || status != kExitOk)
        std::fprintf(stderr, "%s\n", summary.c_str());
    // The --stats document, in the order a reader expects (ordered_json keeps it).
    nlohmann::ordered_json stats;
    stats["scene"] = name;
    stats["frames"] = ws.frames_written;
    stats["width"] = width;
    stats["height"] = height;
    stats["backend"] = std::string(gl.name());
    stats["isa"] = std::string(isa_name(active_isa()));
    stats["wall_seconds"] = wall;
    stats["steps"] = tel.steps;
    stats["substeps_min"] = tel.min_substeps;
    stats["substeps_max"] = tel.max_substeps;
    stats["capped_frames"] = tel.capped_frames;
    stats["dropped_seconds"] = tel.dropped_seconds;
    stats["particles_final"] = world.size();
    stats["ms_per_frame"] = {
        {"simulate", stage.simulate / n},   {"draw", stage.draw / n},
        {"read_back", stage.read_back / n}, {"encode", ws.encode.mean_ms()},
        {"write", ws.write.mean_ms()},      {"queue_wait", ws.wait.total_ms / n}};
    stats["bytes_written"] = ws.bytes_written;
    if (!o.video.empty()) {
        stats["ms_per_frame"]["video"] = ws.video.mean_ms();
        stats["video_frames"] = ws.video_frames;
        stats["video_bytes"] = ws.video_bytes;
    }
    char hash[32];
    std::snprintf(hash, sizeof hash, "0x%016llx", (unsigned long long)world.state_hash());
    stats["state_hash"] = hash;
    if (game) {
        const FireworksStats& fs = game->stats();
        const nlohmann::ordered_json counts = {{"rockets", fs.rockets},
                                               {"bursts", fs.bursts},
                                               {"landings", fs.landings},
                                               {"flashes", fs.flashes}};
        stats["fireworks"] = counts;
        if (!o.quiet)
            std::fprintf(stderr,
                         "gust run: fireworks: %llu rockets, %llu bursts, %llu landings, "
                         "%llu flashes\n",
                         (unsigned long long)fs.rockets, (unsigned long long)fs.bursts,
                         (unsigned long long)fs.landings, (unsigned long long)fs.flashes);
    }

    if (sheet) {
        const auto png = render::encode_png(sheet->image());
        const render::Status written =
            png ? render::write_file_atomically_cause_only(o.contact_sheet, png->bytes())
                : render::Status::failure(png.error());
        if (!written) {
            error("--contact-sheet " + o.contact_sheet + ": " + written.error());
            if (status == kExitOk)
                status = kExitFailure;
        }
    }
    if (!o.stats.empty()) {
        // Two-space indent; a name that is not UTF-8 has its bad bytes replaced, not thrown.
        const std::string text =
            stats.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
        const render::Status written = render::write_file_atomically_cause_only(
            o.stats, {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
        if (!written) {
            error("--stats " + o.stats + ": " + written.error());
            if (status == kExitOk)
                status = kExitFailure;
        }
    }
    return status;
}

int run(const RunOptions& o) {
    if (o.scene.empty() == o.demo.empty()) {
        error("give exactly one of SCENE.toml and --demo NAME");
        return kExitBadInput;
    }
    const auto size = parse_size(o.size);
    if (!size) {
        error("--size must be WxH with 1 <= W, H <= 16384, e.g. 1280x720 (got '" + o.size + "')");
        return kExitBadInput;
    }
    if (!(o.fps > 0.0) || !std::isfinite(o.fps) || o.fps > 10000.0) {
        error("--fps must be in (0, 10000]");
        return kExitBadInput;
    }
    std::optional<std::uint64_t> frames;
    if (!o.frames.empty()) {
        frames = parse_count(o.frames);
        if (!frames) {
            error("--frames must be a whole number >= 0 (got '" + o.frames + "')");
            return kExitBadInput;
        }
    }
    if (!o.video.empty()) {
        const std::string mp4 = ".mp4";
        if (o.video.size() <= mp4.size() ||
            o.video.compare(o.video.size() - mp4.size(), mp4.size(), mp4) != 0) {
            error("--video writes MP4: FILE must end in .mp4 (got '" + o.video + "')");
            return kExitBadInput;
        }
        if (size->first % 2 != 0 || size->second % 2 != 0) {
            error(
                "--video needs an even width and height (yuv420p halves the colour in both), "
                "not --size " +
                o.size);
            return kExitBadInput;
        }
        if (o.realtime) {
            error(
                "--video holds every frame at --fps: it cannot go with --realtime, which "
                "skips frames that come late");
            return kExitBadInput;
        }
    }
    std::uint64_t first = 0;
    if (!o.first_frame.empty()) {
        const std::optional<std::uint64_t> k = parse_count(o.first_frame);
        if (!k) {
            error("--first-frame must be a whole number >= 0 (got '" + o.first_frame + "')");
            return kExitBadInput;
        }
        if (o.realtime) {
            error("--first-frame renders offline: it cannot go with --realtime");
            return kExitBadInput;
        }
        first = *k;
    }
    auto backends = render::parse_backends(o.backend);
    if (!backends) {
        error(backends.error());
        return kExitBadInput;
    }
    if (o.precision != "double" && o.precision != "float") {
        error("--precision must be double or float (got '" + o.precision + "')");
        return kExitBadInput;
    }

    scene::LoadOptions load_options;
    if (!o.seed.empty()) {
        load_options.seed = parse_count(o.seed);
        if (!load_options.seed) {
            error("--seed must be a whole number >= 0 (got '" + o.seed + "')");
            return kExitBadInput;
        }
    }
    if (!o.threads.empty()) {
        load_options.threads = parse_threads(o.threads);
        if (!load_options.threads) {
            error(threads_error(o.threads));
            return kExitBadInput;
        }
    }
    scene::LoadResult loaded;
    std::string name;
    if (!o.demo.empty()) {
        std::optional<scene::LoadResult> demo = load_demo_scene(o.demo, load_options);
        if (!demo) {
            error("no demo named '" + o.demo + "'; the demos are: " + demo_scene_names());
            return kExitBadInput;
        }
        name = o.demo;
        loaded = std::move(*demo);
    } else {
        name = std::filesystem::path(o.scene).stem().string();
        loaded = scene::load_scene(o.scene, load_options);
    }
    if (!loaded) {
        for (const auto& e : loaded.errors)
            std::fprintf(stderr, "%s\n", e.to_string().c_str());
        return kExitBadInput;
    }
    const scene::SceneDesc& sc = *loaded.scene;
    for (const auto& w : sc.warnings)
        std::fprintf(stderr, "%s\n", w.to_string().c_str());
    // Without --frames the run is the scene's duration, and --first-frame starts within it.
    std::uint64_t frame_count = 0;
    if (frames) {
        if (*frames > std::numeric_limits<std::uint64_t>::max() - first) {
            error("--first-frame plus --frames is beyond 2^64 frames");
            return kExitBadInput;
        }
        frame_count = *frames;
    } else {
        const auto whole = std::uint64_t(std::llround(sc.duration * o.fps));
        if (first >= whole) {
            error("--first-frame " + std::to_string(first) + " is past the run's last frame (" +
                  std::to_string(whole) + " frames: the scene's duration at --fps)");
            return kExitBadInput;
        }
        frame_count = whole - first;
    }
    // Before any work: the GL context, the frame directory, a frame.
    if (!o.video.empty()) {
        if (const render::Status s = render::VideoWriter::check_encoder(); !s) {
            error("--video: " + s.error());
            return kExitFailure;
        }
    }
    if (o.precision == "float") {
        return run_scene<float>(o, sc, name, size->first, size->second, first, frame_count,
                                backends.value());
    }
    return run_scene<double>(o, sc, name, size->first, size->second, first, frame_count,
                             backends.value());
}

}  // namespace

void register_run(CLI::App& app, std::function<int()>& run_command) {
    auto options = std::make_shared<RunOptions>();
    CLI::App* sub = app.add_subcommand("run", "Render a scene into PNG frames, headless");
    sub->add_option("scene", options->scene, "Scene file (TOML)");
    sub->add_option("--demo", options->demo, "A built-in demo: " + demo_scene_names());
    sub->add_option("--frames", options->frames,
                    "Frames to render (default: the scene's duration)");
    sub->add_option("--first-frame", options->first_frame,
                    "Render frames K.. (stepped to without drawing, the same pixels as in a "
                    "whole run; files keep their numbers)");
    sub->add_option("--fps", options->fps, "Frames per second of simulated time (default 30)");
    sub->add_option("--out", options->out,
                    "Output directory (default out/NAME; with --video, none unless given)");
    sub->add_option("--size", options->size, "Frame size WxH (default 1280x720)");
    sub->add_option("--backend", options->backend,
                    "GL backend: auto, egl, egl-surfaceless, egl-device, osmesa, sdl");
    sub->add_flag("--realtime", options->realtime, "Pace frames to the wall clock");
    sub->add_option("--seed", options->seed, "Replaces the scene's [simulation] seed");
    sub->add_option("--precision", options->precision, "double (default) or float");
    sub->add_option("--stats", options->stats, "Write the run's telemetry as JSON");
    sub->add_option("--contact-sheet", options->contact_sheet,
                    "Also write one PNG of up to 16 evenly chosen frames, numbered");
    sub->add_option("--video", options->video,
                    "Also (or, without --out, only) encode the frames into an H.264 MP4 at --fps");
    sub->add_flag("--quiet", options->quiet, "No progress bar or summary");
    sub->add_option("--threads", options->threads,
                    "Threads a physics step runs on (default 1; 0: one per hardware thread); "
                    "the frames are the same for every count");
    sub->callback([options, &run_command] { run_command = [options] { return run(*options); }; });
}

}  // namespace gust::game
