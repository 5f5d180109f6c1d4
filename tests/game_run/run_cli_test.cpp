// `gust run` end to end: real processes, a real GL context, real PNG files.
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "engine/render/frame_writer.h"
#include "engine/render/png_io.h"
#include "tests/support/process.h"
#include "tests/support/skip.h"
#include "tests/support/tmpfs_mount.h"

namespace fs = std::filesystem;
using gust::test::run_process;

namespace {

const std::string kGust = GUST_EXE;

/// A fresh, empty directory under the build tree's temp area.
fs::path fresh_dir(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("gust_run_test_" + name);
    fs::remove_all(dir);
    return dir;
}

std::vector<fs::path> files_in(const fs::path& dir) {
    std::vector<fs::path> out;
    if (!fs::exists(dir))
        return out;
    for (const auto& e : fs::directory_iterator(dir))
        out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

/// Checks that `dir` holds frame files only (no temporary), each a whole PNG of `width`; their
/// number.
int check_whole_frames(const fs::path& dir, int width) {
    int frames = 0;
    for (const fs::path& f : files_in(dir)) {
        const std::string name = f.filename().string();
        INFO(name);
        CHECK(name.rfind("frame_", 0) == 0);
        const auto image = gust::render::read_png(f);
        CHECK(image.ok());
        if (image.ok())
            CHECK(image.value().width == width);
        ++frames;
    }
    return frames;
}

/// The frames written so far into `dir`.
int frames_in(const fs::path& dir) {
    int frames = 0;
    for (const auto& f : files_in(dir))
        frames += f.extension() == ".png";
    return frames;
}

/// Starts `gust run` of the fountain for 100 000 frames into `out` (output to `log`) and returns
/// once it has written five frames (or after a minute): a run to interrupt.
pid_t start_long_render(const fs::path& out, const std::string& log) {
    const pid_t pid =
        gust::test::spawn_process({kGust, "run", "--demo", "fountain", "--frames", "100000",
                                   "--size", "320x180", "--out", out.string(), "--quiet"},
                                  log);
    REQUIRE(pid > 0);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < deadline && frames_in(out) < 5)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return pid;
}

}  // namespace

TEST_CASE("run writes exactly N valid PNG frames of the requested size", "[run]") {
    const fs::path out = fresh_dir("frames");
    const auto r = run_process({kGust, "run", "--demo", "fountain", "--frames", "7", "--size",
                                "160x96", "--out", out.string(), "--quiet"});
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    const auto files = files_in(out);
    REQUIRE(files.size() == 7);
    for (int i = 0; i < 7; ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%06d.png", i);
        REQUIRE(files[std::size_t(i)].filename() == name);
        const auto image = gust::render::read_png(files[std::size_t(i)]);
        REQUIRE(image.ok());
        CHECK(image.value().width == 160);
        CHECK(image.value().height == 96);
    }
    // The fountain has started by the last frame: not every pixel is the background.
    const auto last = gust::render::read_png(files.back()).value();
    const auto first_pixel = last.pixel(0, 0);
    int different = 0;
    for (int y = 0; y < last.height; ++y) {
        for (int x = 0; x < last.width; ++x)
            different += last.pixel(x, y) != first_pixel;
    }
    CHECK(different > 100);
}

TEST_CASE("run of a bad scene writes no frame and exits 2 with a located error", "[run]") {
    const fs::path dir = fresh_dir("bad");
    fs::create_directories(dir);
    const fs::path scene = dir / "bad.toml";
    std::ofstream(scene) << "[simulation]\ndt = -1.0\n";
    const fs::path out = dir / "frames";
    const auto r =
        run_process({kGust, "run", scene.string(), "--frames", "3", "--out", out.string()});
    CHECK(r.exit_code == 2);
    CHECK(r.output.find(scene.string() + ":2:6: error:") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
}

TEST_CASE("the --stats file is valid JSON for a scene named with quotes and backslashes", "[run]") {
    const fs::path dir = fresh_dir("odd_name");
    fs::create_directories(dir);
    const std::string name = "say \"hi\" \\ to\tme";  // a quote, a backslash, a tab
    const fs::path scene = dir / (name + ".toml");
    std::ofstream(scene)
        << "[simulation]\ndt = 0.01\n\n[[particles]]\nposition = [0.0, 1.0, 0.0]\n";
    const fs::path stats = dir / "stats.json";
    const auto r =
        run_process({kGust, "run", scene.string(), "--frames", "2", "--size", "32x32", "--out",
                     (dir / "frames").string(), "--stats", stats.string(), "--quiet"});
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    const nlohmann::json json = nlohmann::json::parse(gust::test::read_text(stats.string()));
    CHECK(json.at("scene") == name);
    CHECK(json.at("frames") == 2);
    CHECK(json.at("particles_final") == 1);
    CHECK(json.at("ms_per_frame").size() == 6);
}

TEST_CASE("gust run --contact-sheet writes the chosen frames' pixels in a grid, each numbered",
          "[run]") {
    const fs::path dir = fresh_dir("contact_sheet");
    const fs::path sheet = dir / "sheet.png";
    // 40 frames of 64x48: 16 tiles of the frames round(i 39 / 15), four columns, at full size.
    const auto r = run_process({kGust, "run", "--demo", "fountain", "--frames", "40", "--size",
                                "64x48", "--out", (dir / "frames").string(), "--contact-sheet",
                                sheet.string(), "--quiet"});
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    const auto image = gust::render::read_png(sheet);
    REQUIRE(image);
    REQUIRE(image->width == 4 * 64);
    REQUIRE(image->height == 4 * 48);
    for (int k = 0; k < 16; ++k) {
        const int frame = (2 * k * 39 + 15) / 30;
        char name[32];
        std::snprintf(name, sizeof name, "frame_%06d.png", frame);
        const auto expected = gust::render::read_png(dir / "frames" / name);
        REQUIRE(expected);
        const int x0 = (k % 4) * 64, y0 = (k / 4) * 48;
        int same = 0, white_in_label = 0, outside_label = 0;
        for (int y = 0; y < 48; ++y) {
            for (int x = 0; x < 64; ++x) {
                const auto got = image->pixel(x0 + x, y0 + y);
                const bool in_label = y < 20 && x < 40;  // the number's box, top left
                if (in_label) {
                    white_in_label += got == gust::render::rgba8(255, 255, 255);
                } else {
                    ++outside_label;
                    same += got == expected->pixel(x, y);
                }
            }
        }
        INFO("tile " << k << ", frame " << frame);
        CHECK(same == outside_label);  // the frame itself, to the pixel
        CHECK(white_in_label > 10);    // its number
    }
}

TEST_CASE("gust run --contact-sheet into a missing directory exits 1 with the cause", "[run]") {
    const fs::path dir = fresh_dir("contact_sheet_missing");
    const fs::path sheet = dir / "missing" / "sheet.png";
    const auto r = run_process({kGust, "run", "--demo", "fountain", "--frames", "2", "--size",
                                "32x32", "--out", (dir / "frames").string(), "--contact-sheet",
                                sheet.string(), "--quiet"});
    CHECK(r.exit_code == 1);
    CHECK(r.output.find("gust run: error: --contact-sheet " + sheet.string() + ": cannot create") !=
          std::string::npos);
}

TEST_CASE("a render split with --first-frame has the pixels of the whole run", "[run]") {
    // Every demo, the code-driven fireworks too: frames 0-7 whole, then as chunks 0-2, 3-5, 6-7.
    for (const char* demo : {"fountain", "tornado", "cloth", "aurora", "box", "fireworks"}) {
        const fs::path dir = fresh_dir(std::string("split_") + demo);
        const auto render = [&](const std::string& out, const char* first, const char* frames) {
            std::vector<std::string> argv = {kGust,     "run",      "--demo", demo,    "--size",
                                             "64x48",   "--fps",    "10",     "--out", out,
                                             "--quiet", "--frames", frames};
            if (first != nullptr)
                argv.insert(argv.end(), {"--first-frame", first});
            const auto r = run_process(argv);
            INFO(r.output);
            REQUIRE(r.exit_code == 0);
        };
        render((dir / "whole").string(), nullptr, "8");
        render((dir / "chunks").string(), "0", "3");
        render((dir / "chunks").string(), "3", "3");
        render((dir / "chunks").string(), "6", "2");
        for (int frame = 0; frame < 8; ++frame) {
            char name[32];
            std::snprintf(name, sizeof name, "frame_%06d.png", frame);
            INFO(demo << " " << name);
            const auto whole = gust::render::read_png(dir / "whole" / name);
            const auto chunk = gust::render::read_png(dir / "chunks" / name);
            REQUIRE(whole);
            REQUIRE(chunk);
            CHECK(whole.value() == chunk.value());
        }
        CHECK_FALSE(fs::exists(dir / "chunks" / "frame_000008.png"));
    }
}

TEST_CASE("a render with a trail split with --first-frame has the pixels of the whole run",
          "[run][trail]") {
    // The trail of frame K is the path of frames before K, which a split render steps without
    // drawing: it must rebuild it. Frames 0-11 whole, then as chunks 0-4, 5-8, 9-11, at 20
    // frames/s, so that the 0.25 s trail spans 5 frames and every chunk starts with one.
    const std::string scene = GUST_SOURCE_DIR "/assets/looks/sparks.toml";
    const fs::path dir = fresh_dir("split_trail");
    const auto render = [&](const std::string& out, const char* first, const char* frames,
                            const std::string& file) {
        std::vector<std::string> argv = {kGust, "run",   file, "--size",  "96x64",    "--fps",
                                         "20",  "--out", out,  "--quiet", "--frames", frames};
        if (first != nullptr)
            argv.insert(argv.end(), {"--first-frame", first});
        const auto r = run_process(argv);
        INFO(r.output);
        REQUIRE(r.exit_code == 0);
    };
    render((dir / "whole").string(), nullptr, "12", scene);
    render((dir / "chunks").string(), "0", "5", scene);
    render((dir / "chunks").string(), "5", "4", scene);
    render((dir / "chunks").string(), "9", "3", scene);
    // The same scene without its trail, to show that the frames compared do draw one.
    std::string text;
    {
        std::ifstream in(scene);
        text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    const std::size_t at = text.find("trail = 0.25");
    REQUIRE(at != std::string::npos);
    text.replace(at, 12, "trail = 0.0");
    const fs::path plain = dir / "plain.toml";
    std::ofstream(plain) << text;
    render((dir / "plain").string(), nullptr, "12", plain.string());
    int with_trail = 0;
    for (int frame = 0; frame < 12; ++frame) {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%06d.png", frame);
        INFO(name);
        const auto whole = gust::render::read_png(dir / "whole" / name);
        const auto chunk = gust::render::read_png(dir / "chunks" / name);
        const auto without = gust::render::read_png(dir / "plain" / name);
        REQUIRE(whole);
        REQUIRE(chunk);
        REQUIRE(without);
        CHECK(whole.value() == chunk.value());
        with_trail += whole.value() != without.value();
    }
    CHECK(with_trail >= 10);  // frame 0 has no particle, frame 1 no path yet
}

TEST_CASE(
    "gust run with a damaged texture PNG exits 2 at the scene's texture key, rendering nothing",
    "[run][texture]") {
    const fs::path dir = fresh_dir("bad_texture");
    fs::create_directories(dir);
    // The PNG signature, so that the loader lets it through, and no image after it.
    std::ofstream(dir / "broken.png", std::ios::binary) << "\x89PNG\r\n\x1a\nnot an image";
    std::ofstream(dir / "scene.toml") << "[render]\nblend = \"alpha\"\ntexture = \"broken.png\"\n";
    const auto r = run_process({kGust, "run", (dir / "scene.toml").string(), "--frames", "2",
                                "--size", "32x32", "--out", (dir / "frames").string(), "--quiet"});
    INFO(r.output);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Catch::Contains((dir / "scene.toml").string() +
                                         ":3:11: error: cannot read texture '" +
                                         (dir / "broken.png").string() + "'"));
    CHECK(files_in(dir / "frames").empty());
}

TEST_CASE("gust run --first-frame past the end, or with --realtime, exits 2 and writes nothing",
          "[run]") {
    const fs::path dir = fresh_dir("first_frame_bad");
    const fs::path out = dir / "frames";
    // The fountain's 5 s at 30 frames/s: frames 0-149.
    auto r = run_process({kGust, "run", "--demo", "fountain", "--first-frame", "150", "--out",
                          out.string(), "--quiet"});
    CHECK(r.exit_code == 2);
    CHECK(r.output ==
          "gust run: error: --first-frame 150 is past the run's last frame (150 frames: the "
          "scene's duration at --fps)\n");
    r = run_process({kGust, "run", "--demo", "fountain", "--first-frame", "3", "--realtime",
                     "--frames", "2", "--out", out.string(), "--quiet"});
    CHECK(r.exit_code == 2);
    r = run_process({kGust, "run", "--demo", "fountain", "--first-frame", "-1", "--out",
                     out.string(), "--quiet"});
    CHECK(r.exit_code == 2);
    CHECK_FALSE(fs::exists(out));
}

TEST_CASE("a run that gets no GL context exits 1 and leaves no frame directory", "[run]") {
    // Mesa finds no driver under LIBGL_DRIVERS_PATH, so EGL (the only backend asked for) fails
    // to initialise: the error comes before the frame directory is made.
    const fs::path out = fresh_dir("no_gl") / "frames";
    const auto r =
        run_process({"/usr/bin/env", "LIBGL_DRIVERS_PATH=/nonexistent", kGust, "run", "--demo",
                     "fountain", "--backend", "egl", "--frames", "2", "--out", out.string()});
    INFO(r.output);
    CHECK(r.exit_code == 1);
    CHECK(r.output.find("gust run: error: no OpenGL 3.3 core context") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
}

TEST_CASE("run usage errors exit 2 and write nothing", "[run]") {
    const fs::path out = fresh_dir("usage");
    for (const std::vector<std::string>& args :
         std::vector<std::vector<std::string>>{{"--demo", "nosuch"},
                                               {"--demo", "fountain", "--size", "0x10"},
                                               {"--demo", "fountain", "--size", "wide"},
                                               {"--demo", "fountain", "--fps", "0"},
                                               {"--demo", "fountain", "--frames", "-3"},
                                               {"--demo", "fountain", "--backend", "vulkan"},
                                               {"--demo", "fountain", "--seed", "-4"},
                                               {"--demo", "fountain", "--threads", "x"},
                                               {}}) {
        std::vector<std::string> argv = {kGust, "run", "--out", out.string()};
        argv.insert(argv.end(), args.begin(), args.end());
        const auto r = run_process(argv);
        INFO(r.output);
        CHECK(r.exit_code == 2);
        CHECK_FALSE(fs::exists(out));
    }
}

TEST_CASE("a render killed midway leaves only whole frames", "[run]") {
    const fs::path out = fresh_dir("killed");
    const std::string log = (fs::temp_directory_path() / "gust_run_test_killed.log").string();
    // Let it write a few frames, then kill it without warning.
    const pid_t pid = start_long_render(out, log);
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    CHECK(WIFSIGNALED(status));
    int frames = 0;
    for (const fs::path& f : files_in(out)) {
        const std::string name = f.filename().string();
        if (name.rfind("frame_", 0) != 0) {
            // Only the writers' hidden temporary files may be left besides the frames.
            CHECK(name.front() == '.');
            continue;
        }
        ++frames;
        INFO(name);
        const auto image = gust::render::read_png(f);
        CHECK(image.ok());
        if (image.ok())
            CHECK(image.value().width == 320);
    }
    CHECK(frames >= 5);
}

TEST_CASE("a render stopped by SIGTERM writes the frames it rendered and exits 1", "[run]") {
    const fs::path out = fresh_dir("sigterm");
    const std::string log = (fs::temp_directory_path() / "gust_run_test_sigterm.log").string();
    const pid_t pid = start_long_render(out, log);
    kill(pid, SIGTERM);
    int status = 0;
    waitpid(pid, &status, 0);
    const std::string output = gust::test::read_text(log);
    INFO(output);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 1);
    CHECK(output.find("gust run: error: stopped by SIGTERM before frame ") != std::string::npos);
    CHECK(check_whole_frames(out, 320) >= 5);  // and no temporary
}

TEST_CASE("a new run into a killed run's directory removes its temporaries, and says so", "[run]") {
    const fs::path out = fresh_dir("stale");
    fs::create_directories(out);
    std::ofstream(out / ".frame_000007.png.tmp") << "half a frame";
    std::ofstream(out / ".frame_000008.png.tmp") << "half a frame";
    std::ofstream(out / ".notes.tmp") << "not gust's";
    const auto r = run_process({kGust, "run", "--demo", "box", "--frames", "2", "--size", "64x64",
                                "--out", out.string(), "--quiet"});
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    const std::string note =
        "gust run: removed 2 temporary files that an earlier, killed run left in " + out.string();
    CHECK(r.output.find(note) != std::string::npos);
    CHECK_FALSE(fs::exists(out / ".frame_000007.png.tmp"));
    CHECK_FALSE(fs::exists(out / ".frame_000008.png.tmp"));
    CHECK(fs::exists(out / ".notes.tmp"));
    CHECK(files_in(out).size() == 3);
}

TEST_CASE("run into a full disk exits 1 naming the frame and the cause, and leaves whole frames",
          "[run]") {
    const fs::path dir = fresh_dir("full_disk");
    // 256 kB: about 15 frames of the fountain at 320x180 (10-20 kB each).
    const gust::test::TmpfsMount disk(dir / "disk", 256 * 1024);
    if (!disk.error().empty())
        GUST_SKIP("cannot mount a small tmpfs: " << disk.error());
    const fs::path out = disk.path() / "frames";
    const fs::path stats = dir / "stats.json";  // off the full disk
    const auto r =
        run_process({kGust, "run", "--demo", "fountain", "--frames", "1000", "--size", "320x180",
                     "--out", out.string(), "--stats", stats.string(), "--quiet"});
    INFO(r.output);
    CHECK(r.exit_code == 1);
    // "gust run: error: frame 17 (DIR/frame_000017.png): cannot write: No space left on device"
    const std::string head = "gust run: error: frame ";
    const auto at = r.output.find(head);
    REQUIRE(at != std::string::npos);
    const int frame = std::stoi(r.output.substr(at + head.size()));
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", frame);
    CHECK(r.output.find(head + std::to_string(frame) + " (" + (out / name).string() +
                        "): cannot write: No space left on device\n") == at);
    const int frames = check_whole_frames(out, 320);  // and no temporary
    CHECK(frames >= 3);
    // After the failure the queued frames are dropped: the frames after the failed one that are
    // on disk are those the other writer took before the failure was recorded, and they can be
    // whole, as the failed frame's removed temporary frees room (CI once left 15 frames beside
    // a failed frame 13). How many is a matter of timing; the bound is what can be in flight at
    // once, the queue and the writer threads.
    const gust::render::FrameWriterSettings writer;
    CHECK(frames <= frame + writer.threads + int(writer.queue_capacity));
    // It stopped rendering soon after (the fountain takes 8 steps a frame at 30 fps): a few
    // frames in flight and queued, not the 1000 asked for.
    const std::string json = gust::test::read_text(stats.string());
    const auto steps_at = json.find("\"steps\": ");
    REQUIRE(steps_at != std::string::npos);
    CHECK(std::stoi(json.substr(steps_at + 9)) <= 8 * (frame + 10));
}

TEST_CASE("run into a directory it cannot create exits 1 before rendering, naming it", "[run]") {
    const fs::path dir = fresh_dir("not_a_dir");
    fs::create_directories(dir);
    std::ofstream(dir / "file") << "x";  // as root too: no directory can be made under a file
    const fs::path out = dir / "file" / "frames";
    const auto r = run_process({kGust, "run", "--demo", "box", "--frames", "3", "--size", "64x64",
                                "--out", out.string(), "--quiet"});
    INFO(r.output);
    CHECK(r.exit_code == 1);
    CHECK(r.output == "gust run: error: frame directory " + out.string() +
                          ": cannot create: Not a directory\n");
}

TEST_CASE("run into a read-only directory exits 1 before rendering, naming it", "[run]") {
    const fs::path dir = fresh_dir("read_only");
    const gust::test::TmpfsMount disk(dir / "ro", 64 * 1024, /*read_only=*/true);
    if (!disk.error().empty())
        GUST_SKIP("cannot mount a read-only tmpfs: " << disk.error());
    const auto r = run_process({kGust, "run", "--demo", "box", "--frames", "3", "--size", "64x64",
                                "--out", disk.path().string(), "--quiet"});
    INFO(r.output);
    CHECK(r.exit_code == 1);
    CHECK(r.output == "gust run: error: frame directory " + disk.path().string() +
                          ": cannot write into it: Read-only file system\n");
}

TEST_CASE("run with an unwritable --stats file exits 1 with the cause", "[run]") {
    const fs::path out = fresh_dir("stats_unwritable");
    const fs::path stats = out / "missing" / "stats.json";
    const auto r = run_process({kGust, "run", "--demo", "box", "--frames", "2", "--size", "64x64",
                                "--out", out.string(), "--stats", stats.string(), "--quiet"});
    INFO(r.output);
    CHECK(r.exit_code == 1);
    CHECK(r.output.find("gust run: error: --stats " + stats.string() +
                        ": cannot create .stats.json.tmp: No such file or directory\n") !=
          std::string::npos);
    CHECK(files_in(out).size() == 2);  // the frames, and nothing of the --stats file
}

TEST_CASE("run writes its telemetry as JSON with --stats", "[run]") {
    const fs::path out = fresh_dir("stats");
    const fs::path stats = fs::temp_directory_path() / "gust_run_test_stats.json";
    fs::remove(stats);
    // 24 frames per second of dt = 1/240: exactly 10 steps a frame after the first.
    const auto r =
        run_process({kGust, "run", "--demo", "box", "--frames", "5", "--fps", "24", "--size",
                     "64x64", "--out", out.string(), "--stats", stats.string(), "--quiet"});
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    const std::string json = gust::test::read_text(stats.string());
    CHECK(json.find("\"frames\": 5") != std::string::npos);
    CHECK(json.find("\"steps\": 40") != std::string::npos);
    CHECK(json.find("\"substeps_min\": 10") != std::string::npos);
    CHECK(json.find("\"substeps_max\": 10") != std::string::npos);
    CHECK(json.find("\"simulate\":") != std::string::npos);
    CHECK(json.find("\"encode\":") != std::string::npos);
}

TEST_CASE(
    "run of a scene with a transparent background writes straight alpha, 0 where nothing is drawn",
    "[run]") {
    const fs::path dir = fresh_dir("transparent");
    fs::create_directories(dir);
    const fs::path scene = dir / "dot.toml";
    std::ofstream(scene) << "[simulation]\ndt = 0.01\n\n[[particles]]\nposition = [0.0, 1.0, "
                            "0.0]\n\n[render]\nbackground = [0.2, 0.4, 0.6, 0.0]\nparticle_size "
                            "= 0.5\nblend = \"alpha\"\ngradient = [[0.0, 0.8, 0.4, 0.2, 0.5]]\n";
    const auto r = run_process({kGust, "run", scene.string(), "--frames", "1", "--size", "64x64",
                                "--out", (dir / "frames").string(), "--quiet"});
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    const auto image = gust::render::read_png(dir / "frames" / "frame_000000.png");
    REQUIRE(image);
    CHECK(image->pixel(0, 0) == gust::render::rgba8(0, 0, 0, 0));
    // The particle, at the camera's target, in its colour at its alpha (soft at the rim).
    const gust::render::Rgba8 centre = image->pixel(32, 32);
    INFO(std::hex << centre);
    CHECK(int(gust::render::alpha(centre)) == 128);
    CHECK(int(gust::render::red(centre)) == Approx(204).margin(2));
    CHECK(int(gust::render::green(centre)) == Approx(102).margin(2));
    CHECK(int(gust::render::blue(centre)) == Approx(51).margin(2));
}

TEST_CASE("the smoke demo draws with the texture it carries what its scene file draws from disk",
          "[run][texture]") {
    const fs::path dir = fresh_dir("demo_texture");
    const auto render = [&](std::vector<std::string> argv, const std::string& out) {
        argv.insert(argv.begin(), {kGust, "run"});
        argv.insert(argv.end(), {"--size", "96x64", "--fps", "5", "--first-frame", "10", "--frames",
                                 "1", "--out", (dir / out).string(), "--quiet"});
        const auto r = run_process(argv);
        INFO(r.output);
        REQUIRE(r.exit_code == 0);
        const auto image = gust::render::read_png(dir / out / "frame_000010.png");
        REQUIRE(image);
        return image.value();
    };
    const auto demo = render({"--demo", "smoke"}, "demo");
    const auto file = render({GUST_SOURCE_DIR "/assets/scenes/smoke.toml"}, "file");
    CHECK(demo == file);
    int drawn = 0;  // pixels not the background's: the plume, textured, is drawn
    for (int y = 0; y < demo.height; ++y) {
        for (int x = 0; x < demo.width; ++x)
            drawn += demo.pixel(x, y) != demo.pixel(0, 0);
    }
    CHECK(drawn >= 100);
}
