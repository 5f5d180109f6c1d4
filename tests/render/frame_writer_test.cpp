#include "engine/render/frame_writer.h"

#include <catch2/catch.hpp>

#include <chrono>
#include <fstream>
#include <set>
#include <thread>
#include <vector>

#include "engine/core/hash.h"
#include "engine/render/png_io.h"
#include "render_fixture.h"
#include "tests/support/skip.h"
#include "tests/support/tmpfs_mount.h"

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

/// A frame of noise that PNG cannot compress (16 kB of pixels), also numbered by its index.
Image noise_frame(std::uint64_t index) {
    Image image;
    image.width = 64;
    image.height = 64;
    image.rgba.resize(image.byte_size());
    for (std::size_t i = 0; i < image.rgba.size(); ++i) {
        image.rgba[i] = std::uint8_t(gust::counter_hash(index, 0, i, 0));
    }
    return image;
}

/// Waits up to 5 s for `done`.
template <typename Done>
bool wait_for(Done&& done) {
    for (int tries = 0; tries < 1000; ++tries) {
        if (done()) {
            return true;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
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

TEST_CASE("a frame that cannot be written is reported, and the frames queued after it dropped",
          "[frame_writer]") {
    TempDir dir("writer_errors");
    // A directory squats on frame 3's name: its rename fails.
    std::filesystem::create_directory(dir.path() / "frame_000003.png");
    // Made beforehand, so that submitting is instant and the queue is full when frame 3 fails.
    std::vector<Image> images;
    for (std::uint64_t i = 0; i < 12; ++i) {
        images.push_back(numbered_frame(i));
    }
    // One thread, so that which frames are written does not depend on timing.
    auto made = FrameWriter::create({.directory = dir.path(), .threads = 1, .queue_capacity = 4});
    REQUIRE(made);
    FrameWriter& writer = *made.value();
    for (std::uint64_t i = 0; i < 12; ++i) {
        writer.submit(i, std::move(images[i]));
    }
    const FrameWriterStats stats = writer.finish();
    CHECK(writer.has_errors());
    REQUIRE(stats.errors.size() == 1);
    CHECK(stats.errors[0] == "frame 3 (" + writer.frame_path(3).string() +
                                 "): cannot rename .frame_000003.png.tmp to it: Is a directory");
    CHECK(stats.frames_written == 3);
    CHECK(stats.frames_dropped == 8);
    std::set<std::string> expected = {"frame_000003.png"};  // the squatter; no temporary
    for (std::uint64_t i = 0; i < 3; ++i) {
        expected.insert(writer.frame_path(i).filename().string());
    }
    CHECK(names_in(dir.path()) == expected);
}

TEST_CASE("a frame directory that cannot be made is an error naming it", "[frame_writer]") {
    TempDir dir("writer_no_dir");
    const auto file = dir.path() / "file";
    std::ofstream(file) << "x";
    auto made = FrameWriter::create({.directory = file / "frames"});
    REQUIRE_FALSE(made);
    CHECK(made.error() ==
          "frame directory " + (file / "frames").string() + ": cannot create: Not a directory");
}

TEST_CASE("a read-only frame directory is an error before any frame", "[frame_writer]") {
    TempDir dir("writer_read_only");
    const gust::test::TmpfsMount disk(dir.path() / "ro", 64 * 1024, /*read_only=*/true);
    if (!disk.error().empty()) {
        GUST_SKIP("cannot mount a read-only tmpfs: " << disk.error());
    }
    // The directory exists, but nothing can be written into it (not even by root).
    auto exists = FrameWriter::create({.directory = disk.path()});
    REQUIRE_FALSE(exists);
    CHECK(exists.error() == "frame directory " + disk.path().string() +
                                ": cannot write into it: Read-only file system");
    auto inside = FrameWriter::create({.directory = disk.path() / "frames"});
    REQUIRE_FALSE(inside);
    CHECK(inside.error() == "frame directory " + (disk.path() / "frames").string() +
                                ": cannot create: Read-only file system");
}

TEST_CASE(
    "a full disk fails the frame that does not fit, by name and cause, and the frames "
    "written before stay whole",
    "[frame_writer]") {
    TempDir dir("writer_full_disk");
    // About 15 noise frames of 16 kB fit.
    const gust::test::TmpfsMount disk(dir.path() / "disk", 256 * 1024);
    if (!disk.error().empty()) {
        GUST_SKIP("cannot mount a small tmpfs: " << disk.error());
    }
    auto made = FrameWriter::create({.directory = disk.path(), .threads = 2, .queue_capacity = 4});
    REQUIRE(made);
    FrameWriter& writer = *made.value();
    std::uint64_t submitted = 0;
    while (!writer.has_errors() && submitted < 100) {
        writer.submit(submitted, noise_frame(submitted));
        ++submitted;
    }
    const FrameWriterStats stats = writer.finish();
    REQUIRE_FALSE(stats.errors.empty());
    CHECK(stats.errors.size() <= 2);  // the failed frame, and perhaps the one beside it
    for (const std::string& e : stats.errors) {
        INFO(e);
        CHECK_THAT(e, Catch::StartsWith("frame ") &&
                          Catch::EndsWith(".png): cannot write: No space left on device"));
    }
    CHECK(stats.frames_written + stats.errors.size() + stats.frames_dropped == submitted);
    CHECK(stats.frames_written >= 5);
    std::size_t frames = 0;
    for (const std::string& name : names_in(disk.path())) {
        INFO(name);
        REQUIRE(name.rfind("frame_", 0) == 0);  // no temporary left
        const auto read = read_png(disk.path() / name);
        REQUIRE(read);
        CHECK(read.value() == noise_frame(std::stoull(name.substr(6))));
        ++frames;
    }
    CHECK(frames == stats.frames_written);
}

TEST_CASE("a frame directory removed mid-run fails the next frame with the cause",
          "[frame_writer]") {
    TempDir dir("writer_removed");
    const auto out = dir.path() / "frames";
    auto made = FrameWriter::create({.directory = out, .threads = 1});
    REQUIRE(made);
    FrameWriter& writer = *made.value();
    writer.submit(0, numbered_frame(0));
    REQUIRE(wait_for([&] { return writer.stats().frames_written == 1; }));
    std::filesystem::remove_all(out);
    writer.submit(1, numbered_frame(1));
    REQUIRE(wait_for([&] { return writer.has_errors(); }));
    writer.submit(2, numbered_frame(2));  // after the failure: dropped
    const FrameWriterStats stats = writer.finish();
    REQUIRE(stats.errors.size() == 1);
    CHECK(stats.errors[0] == "frame 1 (" + writer.frame_path(1).string() +
                                 "): cannot create .frame_000001.png.tmp: No such file or "
                                 "directory");
    CHECK(stats.frames_dropped == 1);
    CHECK_FALSE(std::filesystem::exists(out));
}

TEST_CASE("a new writer removes the temporaries a killed run left, and nothing else",
          "[frame_writer]") {
    TempDir dir("writer_stale");
    const std::set<std::string> stale = {".frame_000003.png.tmp", ".frame_1234567.png.tmp"};
    const std::set<std::string> kept = {
        ".frame_12.png.tmp",       // fewer digits than frame_path() writes
        ".frame_00000a.png.tmp",   // not digits
        ".frame_000003.png",       // not a temporary
        ".other_000003.png.tmp",   // another prefix
        "frame_000003.png.tmp",    // not hidden
        ".frame_000003.png.tmp~",  // another suffix
        "frame_000000.png",        // a frame of the earlier run: overwritten, not removed
        "notes.txt"};
    for (const std::string& name : stale) {
        std::ofstream(dir.path() / name) << "half a frame";
    }
    for (const std::string& name : kept) {
        std::ofstream(dir.path() / name) << "keep";
    }
    std::filesystem::create_directory(dir.path() / ".frame_000004.png.tmp");  // not a file
    auto made = FrameWriter::create({.directory = dir.path()});
    REQUIRE(made);
    CHECK(made.value()->stats().stale_temporaries_removed == 2);
    std::set<std::string> expected = kept;
    expected.insert(".frame_000004.png.tmp");
    CHECK(names_in(dir.path()) == expected);
}
