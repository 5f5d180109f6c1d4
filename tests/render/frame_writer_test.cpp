#include "engine/render/frame_writer.h"

#include <catch2/catch.hpp>

#include <chrono>
#include <fstream>
#include <set>
#include <thread>

#include "engine/render/png_io.h"
#include "render_fixture.h"

using namespace gust::render;
using gust::render::test::TempDir;

namespace {

/// A small frame whose pixels encode its index.
Image numbered_frame(std::uint64_t index) {
    Image image;
    image.width = 48;
    image.height = 32;
    image.rgba.resize(image.byte_size());
    for (std::size_t i = 0; i < image.rgba.size(); ++i) {
        image.rgba[i] = std::uint8_t((i * 7 + index * 31) & 0xff);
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

}  // namespace

TEST_CASE("the frame writer writes N frames with sequential names and no temporary files",
          "[frame_writer]") {
    TempDir dir("writer_frames");
    const auto out = dir.path() / "nested" / "out";  // created with its parents
    auto made = FrameWriter::create({.directory = out, .threads = 2, .queue_capacity = 2});
    INFO(made.error());
    REQUIRE(made);
    FrameWriter& writer = *made.value();
    constexpr std::uint64_t kFrames = 12;
    for (std::uint64_t i = 0; i < kFrames; ++i) {
        writer.submit(i, numbered_frame(i));
    }
    const FrameWriterStats stats = writer.finish();
    CHECK(stats.errors.empty());
    CHECK(stats.frames_submitted == kFrames);
    CHECK(stats.frames_written == kFrames);
    CHECK(stats.encode.count == kFrames);
    CHECK(stats.write.count == kFrames);
    CHECK(stats.wait.count == kFrames);
    CHECK(stats.encode.total_ms > 0.0);
    CHECK(stats.bytes_written > 0);

    std::set<std::string> expected;
    for (std::uint64_t i = 0; i < kFrames; ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%06llu.png", static_cast<unsigned long long>(i));
        expected.insert(name);
    }
    CHECK(names_in(out) == expected);
    for (std::uint64_t i = 0; i < kFrames; ++i) {
        auto read = read_png(writer.frame_path(i));
        INFO(read.error());
        REQUIRE(read);
        CHECK(read.value() == numbered_frame(i));
    }
    CHECK(writer.frame_path(1234567).filename() == "frame_1234567.png");
}

TEST_CASE("written frames' buffers come back for reuse, no more than can be in flight",
          "[frame_writer]") {
    TempDir dir("writer_recycle");
    auto made = FrameWriter::create({.directory = dir.path(), .threads = 1, .queue_capacity = 2});
    REQUIRE(made);
    FrameWriter& writer = *made.value();
    CHECK(writer.recycled_image().rgba.empty());
    for (std::uint64_t i = 0; i < 6; ++i) {
        writer.submit(i, numbered_frame(i));
    }
    for (int tries = 0; writer.stats().frames_written < 6 && tries < 1000; ++tries) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    REQUIRE(writer.stats().frames_written == 6);
    int recycled = 0;
    for (Image image = writer.recycled_image(); !image.rgba.empty();
         image = writer.recycled_image()) {
        CHECK(image.rgba.capacity() >= 48u * 32u * 4u);
        ++recycled;
    }
    CHECK(recycled == 3);  // queue_capacity + threads
}

TEST_CASE("a frame that cannot be written is reported and the others are written",
          "[frame_writer]") {
    TempDir dir("writer_errors");
    // A directory squats on frame 3's name: its rename fails.
    std::filesystem::create_directory(dir.path() / "frame_000003.png");
    auto made = FrameWriter::create({.directory = dir.path()});
    REQUIRE(made);
    FrameWriter& writer = *made.value();
    for (std::uint64_t i = 0; i < 6; ++i) {
        writer.submit(i, numbered_frame(i));
    }
    const FrameWriterStats stats = writer.finish();
    CHECK(writer.has_errors());
    REQUIRE(stats.errors.size() == 1);
    CHECK_THAT(stats.errors[0], Catch::Contains("frame_000003.png: error: cannot rename"));
    CHECK(stats.frames_written == 5);
    CHECK(names_in(dir.path()).size() == 6);  // five frames and the squatter, no temporaries
}

TEST_CASE("a frame directory that cannot be made is an error naming it", "[frame_writer]") {
    TempDir dir("writer_no_dir");
    const auto file = dir.path() / "file";
    std::ofstream(file) << "x";
    auto made = FrameWriter::create({.directory = file / "frames"});
    REQUIRE_FALSE(made);
    CHECK_THAT(made.error(), Catch::StartsWith((file / "frames").string() +
                                               ": error: cannot create the frame directory"));
}
