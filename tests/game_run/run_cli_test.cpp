// `gust run` end to end: real processes, a real GL context, real PNG files.
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "engine/render/png_io.h"
#include "tests/support/process.h"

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
    const pid_t pid =
        gust::test::spawn_process({kGust, "run", "--demo", "fountain", "--frames", "100000",
                                   "--size", "320x180", "--out", out.string(), "--quiet"},
                                  log);
    REQUIRE(pid > 0);
    // Let it write a few frames, then kill it without warning.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < deadline) {
        int frames = 0;
        for (const auto& f : files_in(out))
            frames += f.extension() == ".png";
        if (frames >= 5)
            break;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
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
