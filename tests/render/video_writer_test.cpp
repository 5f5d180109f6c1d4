#include "engine/render/video_writer.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <memory>
#include <set>
#include <string>

#include "engine/render/frame_writer.h"
#include "render_fixture.h"
#include "tests/support/skip.h"
#include "tests/support/video_reader.h"

using namespace gust::render;
using gust::render::test::TempDir;

namespace {

/// A frame of one colour.
Image flat_frame(int width, int height, Rgba8 colour) {
    Image image;
    image.width = width;
    image.height = height;
    image.rgba.resize(image.byte_size());
    for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
        image.rgba[i] = red(colour);
        image.rgba[i + 1] = green(colour);
        image.rgba[i + 2] = blue(colour);
        image.rgba[i + 3] = alpha(colour);
    }
    return image;
}

std::set<std::string> names_in(const std::filesystem::path& dir) {
    std::set<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        names.insert(entry.path().filename().string());
    }
    return names;
}

double mean(const std::vector<std::uint8_t>& plane) {
    double sum = 0.0;
    for (const std::uint8_t v : plane) {
        sum += v;
    }
    return sum / double(plane.size());
}

std::unique_ptr<VideoWriter> open_video(const std::filesystem::path& path, int width, int height) {
    VideoSettings settings;
    settings.path = path;
    settings.width = width;
    settings.height = height;
    auto made = VideoWriter::open(settings);
    INFO(made.error());
    REQUIRE(made);
    return std::move(made).value();
}

}  // namespace

#define REQUIRE_H264_ENCODER()                                   \
    do {                                                         \
        if (const Status s = VideoWriter::check_encoder(); !s) { \
            GUST_SKIP(s.error());                                \
        }                                                        \
    } while (false)

TEST_CASE("a missing H.264 encoder is an error naming it, and opens no file", "[video]") {
    TempDir dir("video_no_encoder");
    const Status missing = VideoWriter::check_encoder("gust_no_such_encoder");
    REQUIRE_FALSE(missing);
    CHECK_THAT(missing.error(), Catch::StartsWith("no H.264 encoder: this libavcodec ("));
    CHECK_THAT(missing.error(), Catch::Contains("has no 'gust_no_such_encoder'"));
    // libavcodec's own MPEG-4 part 2 encoder is always there, and is not H.264.
    CHECK(VideoWriter::check_encoder("mpeg4").error() == "'mpeg4' is not an H.264 encoder");

    VideoSettings settings;
    settings.path = dir.path() / "run.mp4";
    settings.width = 64;
    settings.height = 32;
    settings.encoder = "gust_no_such_encoder";
    const auto made = VideoWriter::open(settings);
    REQUIRE_FALSE(made);
    CHECK(made.error() == missing.error());
    CHECK(names_in(dir.path()).empty());
}

TEST_CASE("an odd frame size, or a frame of another size, is an error", "[video]") {
    REQUIRE_H264_ENCODER();
    TempDir dir("video_sizes");
    VideoSettings settings;
    settings.path = dir.path() / "run.mp4";
    settings.width = 63;
    settings.height = 32;
    const auto odd = VideoWriter::open(settings);
    REQUIRE_FALSE(odd);
    CHECK(odd.error() == "yuv420p needs an even width and height, not 63x32");
    CHECK(names_in(dir.path()).empty());

    std::unique_ptr<VideoWriter> video = open_video(dir.path() / "run.mp4", 64, 32);
    const Status wrong = video->write_frame(flat_frame(32, 32, rgba8(0, 0, 0)));
    REQUIRE_FALSE(wrong);
    CHECK(wrong.error() == "a frame of 32x32 for a video of 64x32");
}

TEST_CASE("a video is a temporary until finish renames it, and destroyed before leaves nothing",
          "[video]") {
    REQUIRE_H264_ENCODER();
    TempDir dir("video_temporary");
    {
        std::unique_ptr<VideoWriter> video = open_video(dir.path() / "run.mp4", 64, 32);
        for (int i = 0; i < 3; ++i) {
            REQUIRE(video->write_frame(flat_frame(64, 32, rgba8(40, 80, 120))));
        }
        CHECK(names_in(dir.path()) == std::set<std::string>{".run.mp4.tmp"});
    }
    CHECK(names_in(dir.path()).empty());

    std::unique_ptr<VideoWriter> video = open_video(dir.path() / "run.mp4", 64, 32);
    REQUIRE(video->write_frame(flat_frame(64, 32, rgba8(40, 80, 120))));
    const Status finished = video->finish();
    INFO(finished.error());
    REQUIRE(finished);
    CHECK(names_in(dir.path()) == std::set<std::string>{"run.mp4"});
    CHECK(video->frames() == 1);
    CHECK(video->bytes() == std::filesystem::file_size(dir.path() / "run.mp4"));
}

TEST_CASE("a frame with alpha goes into the video composited over black", "[video]") {
    REQUIRE_H264_ENCODER();
    TempDir dir("video_alpha");
    const auto path = dir.path() / "alpha.mp4";
    std::unique_ptr<VideoWriter> video = open_video(path, 64, 32);
    // White at alpha 0, 128 and 255: black, mid grey, white over black.
    for (const std::uint8_t a : {0, 128, 255}) {
        REQUIRE(video->write_frame(flat_frame(64, 32, rgba8(255, 255, 255, a))));
    }
    REQUIRE(video->finish());
    const gust::test::DecodedVideo decoded = gust::test::decode_video(path);
    REQUIRE(decoded.error.empty());
    REQUIRE(decoded.luma.size() == 3);
    // Limited range: black is luma 16, white 235; 128/255 of white is 126.
    CHECK(mean(decoded.luma[0]) == Approx(16.0).margin(1.0));
    CHECK(mean(decoded.luma[1]) == Approx(16.0 + 219.0 * 128.0 / 255.0).margin(1.0));
    CHECK(mean(decoded.luma[2]) == Approx(235.0).margin(1.0));
}

TEST_CASE("a frame writer with a video alone encodes every frame in order, and no PNG",
          "[video][frame_writer]") {
    REQUIRE_H264_ENCODER();
    TempDir dir("video_writer_only");
    const auto path = dir.path() / "run.mp4";
    auto made =
        FrameWriter::create({.directory = {}, .queue_capacity = 2}, open_video(path, 64, 32));
    INFO(made.error());
    REQUIRE(made);
    FrameWriter& writer = *made.value();
    constexpr int kFrames = 10;
    for (int i = 0; i < kFrames; ++i) {
        const auto level = std::uint8_t(20 * i);
        writer.submit(std::uint64_t(i), flat_frame(64, 32, rgba8(level, level, level)));
    }
    const FrameWriterStats stats = writer.finish();
    CHECK(stats.errors.empty());
    CHECK(stats.frames_written == kFrames);
    CHECK(stats.video_frames == kFrames);
    CHECK(stats.video.count == kFrames);
    CHECK(stats.bytes_written == 0);
    CHECK(stats.video_bytes == std::filesystem::file_size(path));
    CHECK(names_in(dir.path()) == std::set<std::string>{"run.mp4"});

    const gust::test::DecodedVideo decoded = gust::test::decode_video(path);
    REQUIRE(decoded.luma.size() == kFrames);
    for (int i = 0; i < kFrames; ++i) {
        INFO("frame " << i);
        CHECK(mean(decoded.luma[std::size_t(i)]) ==
              Approx(16.0 + 219.0 * 20.0 * i / 255.0).margin(1.0));
    }
}

TEST_CASE("a PNG frame that cannot be written leaves no video", "[video][frame_writer]") {
    REQUIRE_H264_ENCODER();
    TempDir dir("video_writer_png_fails");
    const auto frames = dir.path() / "frames";
    std::filesystem::create_directories(frames / "frame_000003.png");  // its rename fails
    auto made = FrameWriter::create({.directory = frames, .threads = 1},
                                    open_video(dir.path() / "run.mp4", 64, 32));
    REQUIRE(made);
    FrameWriter& writer = *made.value();
    for (std::uint64_t i = 0; i < 8; ++i) {
        writer.submit(i, flat_frame(64, 32, rgba8(10, 20, 30)));
    }
    const FrameWriterStats stats = writer.finish();
    REQUIRE(stats.errors.size() == 1);
    CHECK_THAT(stats.errors[0], Catch::StartsWith("frame 3 ("));
    CHECK(stats.video_bytes == 0);
    CHECK(names_in(dir.path()) == std::set<std::string>{"frames"});  // no video, no temporary
}
