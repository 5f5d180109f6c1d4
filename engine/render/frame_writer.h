// Writes rendered frames as PNG files on a pool of threads.
//
// The render loop hands each frame over with submit(); a bounded queue feeds the writer
// threads, which encode (png_io.h) and write it to DIR/.frame_000042.png.tmp, then rename it to
// DIR/frame_000042.png, so a render that is killed leaves only whole frames. submit() blocks
// only while the queue is full, so memory stays bounded by queue_capacity + threads frames.
// Written frames' buffers come back through recycled_image(): after warm-up nothing allocates.
//
// Errors (a full disk, a missing directory) are collected, one line each, never thrown; the
// caller checks has_errors() to stop early and reads them all from finish().
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "engine/render/image.h"
#include "engine/render/result.h"

namespace gust::render {

struct FrameWriterSettings {
    /// Where frames go; created with its parents if missing.
    std::filesystem::path directory;
    /// Writer threads (>= 1); each encodes one frame at a time.
    int threads = 2;
    /// Frames that may wait for a writer (>= 1) before submit() blocks.
    std::size_t queue_capacity = 4;
    /// File name: prefix, the index in at least 6 digits, ".png".
    std::string prefix = "frame_";
};

/// Time spent in one stage, over all frames (unit: ms).
struct StageTime {
    std::uint64_t count = 0;
    double total_ms = 0.0;
    double max_ms = 0.0;

    double mean_ms() const { return count ? total_ms / double(count) : 0.0; }
    void add(double ms);
};

struct FrameWriterStats {
    std::uint64_t frames_submitted = 0;
    std::uint64_t frames_written = 0;
    /// Size of the files written (unit: bytes).
    std::uint64_t bytes_written = 0;
    /// PNG encoding, per frame.
    StageTime encode;
    /// Writing the temporary file, flushing, closing and renaming it, per frame.
    StageTime write;
    /// Time submit() blocked on a full queue, per submitted frame.
    StageTime wait;
    /// One line per failed frame, "PATH: error: ...", in the order they happened.
    std::vector<std::string> errors;
};

class FrameWriter {
public:
    /// Creates the directory and starts the threads; fails with "DIR: error: ..." when the
    /// directory cannot be made.
    static Result<std::unique_ptr<FrameWriter>> create(const FrameWriterSettings& settings);

    /// Finishes the queue (as finish()).
    ~FrameWriter();
    FrameWriter(const FrameWriter&) = delete;
    FrameWriter& operator=(const FrameWriter&) = delete;

    /// DIR/frame_000042.png for index 42.
    std::filesystem::path frame_path(std::uint64_t index) const;

    /// Queues `image` to be written as frame `index`; blocks while the queue is full. Must not be
    /// called after finish().
    void submit(std::uint64_t index, Image image);

    /// The buffer of a frame already written, to read the next frame into (its size is left
    /// as it was); an empty Image when none is free yet.
    Image recycled_image();

    /// Whether any frame has failed so far.
    bool has_errors() const;

    /// A snapshot of the totals so far.
    FrameWriterStats stats() const;

    /// Waits until every submitted frame is written or has failed, stops the threads and returns
    /// the totals. Later calls return the same totals.
    FrameWriterStats finish();

private:
    explicit FrameWriter(const FrameWriterSettings& settings);
    void run_worker();

    struct Job {
        std::uint64_t index = 0;
        Image image;
    };

    FrameWriterSettings settings_;
    mutable std::mutex mutex_;
    std::condition_variable work_ready_;
    std::condition_variable space_free_;
    std::deque<Job> queue_;
    std::vector<Image> free_images_;
    bool stopping_ = false;
    bool finished_ = false;
    FrameWriterStats stats_;
    std::vector<std::thread> workers_;
};

}  // namespace gust::render
