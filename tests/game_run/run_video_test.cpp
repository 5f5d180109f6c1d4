// `gust run --video`: real processes, a real GL context, the video read back with libavformat
// and libavcodec and compared with the PNG frames of the same run.
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "engine/render/png_io.h"
#include "engine/render/video_writer.h"
#include "tests/support/process.h"
#include "tests/support/skip.h"
#include "tests/support/video_reader.h"

namespace fs = std::filesystem;
using gust::test::run_process;

namespace {

const std::string kGust = GUST_EXE;

// The mean absolute luma difference (levels of 255) a decoded frame may have from its PNG.
// Measured at CRF 18: 0.40 to 0.66 for the fountain at 160x96, 0.48 to 0.56 for the tornado at
// 96x64; full range written where limited is tagged gives 12.9. A video one frame late stays
// under the bound (0.56 to 0.91: the frames are mostly background), which is why each frame
// must also be nearer its own PNG than any other.
constexpr double kMaxMeanLumaDifference = 1.0;

fs::path fresh_dir(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("gust_run_video_test_" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

std::vector<std::string> names_in(const fs::path& dir) {
    std::vector<std::string> names;
    if (fs::exists(dir)) {
        for (const auto& e : fs::directory_iterator(dir))
            names.push_back(e.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
}

fs::path frame_png(const fs::path& dir, int frame) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", frame);
    return dir / name;
}

/// Checks that the video's frames are the PNG frames first, first + 1, ... in `dir`, in order:
/// each within kMaxMeanLumaDifference of its own PNG, and nearer to it than to any other.
void check_frames(const gust::test::DecodedVideo& video, const fs::path& dir, int first) {
    std::vector<gust::render::Image> pngs;
    for (std::size_t i = 0; i < video.luma.size(); ++i) {
        auto png = gust::render::read_png(frame_png(dir, first + int(i)));
        REQUIRE(png);
        pngs.push_back(std::move(png).value());
    }
    for (std::size_t i = 0; i < video.luma.size(); ++i) {
        const double own = gust::test::mean_luma_difference(video.luma[i], pngs[i]);
        INFO("video frame " << i << " against frame " << first + int(i) << ": mean luma "
                            << "difference " << own);
        CHECK(own < kMaxMeanLumaDifference);
        for (std::size_t j = 0; j < pngs.size(); ++j) {
            if (j != i) {
                const double other = gust::test::mean_luma_difference(video.luma[i], pngs[j]);
                INFO("and against frame " << first + int(j) << ": " << other);
                CHECK(own < other);
            }
        }
    }
}

/// Skips the case (honestly: CTest reports it skipped) where libavcodec has no libx264.
#define REQUIRE_H264_ENCODER()                                                             \
    do {                                                                                   \
        if (const gust::render::Status s = gust::render::VideoWriter::check_encoder(); !s) \
            GUST_SKIP(s.error());                                                          \
    } while (false)

}  // namespace

TEST_CASE("gust run --video with --out writes both, the video H.264 yuv420p of every frame",
          "[run][video]") {
    REQUIRE_H264_ENCODER();
    const fs::path dir = fresh_dir("both");
    const fs::path video = dir / "fountain.mp4";
    const auto r = run_process({kGust, "run", "--demo", "fountain", "--frames", "12", "--size",
                                "160x96", "--fps", "24", "--out", (dir / "frames").string(),
                                "--video", video.string(), "--quiet"});
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK(names_in(dir) == std::vector<std::string>{"fountain.mp4", "frames"});
    CHECK(names_in(dir / "frames").size() == 12);

    const gust::test::DecodedVideo v = gust::test::decode_video(video);
    REQUIRE(v.error.empty());
    CHECK(v.codec == "h264");
    CHECK(v.pixel_format == "yuv420p");
    CHECK(v.width == 160);
    CHECK(v.height == 96);
    CHECK(av_cmp_q(v.frame_rate, AVRational{24, 1}) == 0);
    CHECK(v.indexed_frames == 12);
    REQUIRE(v.luma.size() == 12);
    check_frames(v, dir / "frames", 0);
}

TEST_CASE("gust run --video with --first-frame and no --out writes the frames rendered, only",
          "[run][video]") {
    REQUIRE_H264_ENCODER();
    const fs::path dir = fresh_dir("first_frame");
    const fs::path whole = dir / "whole";
    // The fountain's jets half a second in: frames that differ enough to be told apart.
    auto r = run_process({kGust, "run", "--demo", "fountain", "--frames", "34", "--size", "96x64",
                          "--out", whole.string(), "--quiet"});
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    // From an empty working directory, so that a default out/fountain would show.
    const fs::path cwd = dir / "cwd";
    fs::create_directories(cwd);
    r = run_process({"/usr/bin/env", "-C", cwd.string(), kGust, "run", "--demo", "fountain",
                     "--first-frame", "30", "--frames", "4", "--size", "96x64", "--video",
                     "chunk.mp4", "--quiet"});
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK(names_in(cwd) == std::vector<std::string>{"chunk.mp4"});

    const gust::test::DecodedVideo v = gust::test::decode_video(cwd / "chunk.mp4");
    REQUIRE(v.error.empty());
    REQUIRE(v.luma.size() == 4);
    check_frames(v, whole, 30);
}

TEST_CASE("the same run gives the same video, byte for byte", "[run][video]") {
    REQUIRE_H264_ENCODER();
    const fs::path dir = fresh_dir("same");
    for (const char* name : {"a.mp4", "b.mp4"}) {
        const auto r = run_process({kGust, "run", "--demo", "aurora", "--frames", "8", "--size",
                                    "128x72", "--video", (dir / name).string(), "--quiet"});
        INFO(r.output);
        REQUIRE(r.exit_code == 0);
    }
    const std::string a = gust::test::read_text((dir / "a.mp4").string());
    CHECK(a.size() > 1000);
    CHECK(a == gust::test::read_text((dir / "b.mp4").string()));
}

TEST_CASE("a render with --video stopped by SIGTERM finishes the video with the frames rendered",
          "[run][video]") {
    REQUIRE_H264_ENCODER();
    const fs::path dir = fresh_dir("sigterm");
    const fs::path frames = dir / "frames";
    const fs::path video = dir / "run.mp4";
    const std::string log = (dir / "log.txt").string();
    const pid_t pid = gust::test::spawn_process(
        {kGust, "run", "--demo", "fountain", "--frames", "100000", "--size", "160x96", "--out",
         frames.string(), "--video", video.string(), "--quiet"},
        log);
    REQUIRE(pid > 0);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < deadline && names_in(frames).size() < 5)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    kill(pid, SIGTERM);
    int status = 0;
    waitpid(pid, &status, 0);
    INFO(gust::test::read_text(log));
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 1);
    const std::size_t pngs = names_in(frames).size();
    CHECK(pngs >= 5);
    CHECK(names_in(dir) == std::vector<std::string>{"frames", "log.txt", "run.mp4"});
    const gust::test::DecodedVideo v = gust::test::decode_video(video);
    REQUIRE(v.error.empty());
    CHECK(v.luma.size() == pngs);
}

TEST_CASE("gust run --video into a missing directory exits 1 with the cause and leaves nothing",
          "[run][video]") {
    REQUIRE_H264_ENCODER();
    const fs::path dir = fresh_dir("missing");
    const fs::path video = dir / "missing" / "run.mp4";
    const auto r =
        run_process({kGust, "run", "--demo", "fountain", "--frames", "3", "--size", "64x48",
                     "--out", (dir / "frames").string(), "--video", video.string(), "--quiet"});
    CHECK(r.exit_code == 1);
    CHECK(r.output == "gust run: error: --video " + video.string() +
                          ": cannot create .run.mp4.tmp: No such file or directory\n");
    CHECK(names_in(dir).empty());  // before anything: no frame directory either
}

TEST_CASE("gust run --video usage errors exit 2 and write nothing", "[run][video]") {
    const fs::path dir = fresh_dir("usage");
    const std::string video = (dir / "run.mp4").string();
    const std::string out = (dir / "frames").string();
    struct Case {
        std::vector<std::string> args;
        std::string message;
    };
    const std::vector<Case> cases = {
        {{"--size", "161x96", "--video", video},
         "gust run: error: --video needs an even width and height (yuv420p halves the colour in "
         "both), not --size 161x96\n"},
        {{"--size", "160x95", "--video", video}, ""},
        {{"--video", (dir / "run.avi").string()},
         "gust run: error: --video writes MP4: FILE must end in .mp4 (got '" +
             (dir / "run.avi").string() + "')\n"},
        {{"--realtime", "--video", video},
         "gust run: error: --video holds every frame at --fps: it cannot go with --realtime, "
         "which skips frames that come late\n"},
    };
    for (const Case& c : cases) {
        std::vector<std::string> argv = {kGust,      "run", "--demo", "fountain",
                                         "--frames", "2",   "--out",  out};
        argv.insert(argv.end(), c.args.begin(), c.args.end());
        const auto r = run_process(argv);
        INFO(r.output);
        CHECK(r.exit_code == 2);
        if (!c.message.empty())
            CHECK(r.output == c.message);
        CHECK(names_in(dir).empty());
    }
}
