// Writes rendered frames as PNG files on a pool of threads.
//
// The render loop hands each frame over with submit(); a bounded queue feeds the writer
// threads, which encode (png_io.h) and write it to DIR/.frame_000042.png.tmp, then rename it to
// DIR/frame_000042.png, so a render that is killed leaves only whole frames. submit() blocks
// only while the queue is full, so memory stays bounded by queue_capacity + threads frames.
// Written frames' buffers come back through recycled_image(): after warm-up nothing allocates.
//
// Errors (a full disk, a missing directory) are collected, one line each, never thrown; the
// caller checks has_errors() to stop early and reads them all from finish(). After the first
// failure the frames still queued are dropped, not written: the disk that refused one frame
// would most likely refuse them too, each with its own line. Every failed frame's temporary is
// removed; the frames written before stay whole.
//
// A killed run can leave temporaries behind; create() removes those of an earlier run (names
// ".PREFIX<digits>.png.tmp" only, never anything else), so two runs must not share a directory
// at the same time.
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
    /// Frames submitted after a failure, or still queued at it, and so not written.
    std::uint64_t frames_dropped = 0;
    /// Temporary files of an earlier, killed run that create() removed.
    std::uint64_t stale_temporaries_removed = 0;
    /// Size of the files written (unit: bytes).
    std::uint64_t bytes_written = 0;
    /// PNG encoding, per frame.
    StageTime encode;
    /// Writing the temporary file, flushing, closing and renaming it, per frame.
    StageTime write;
    /// Time submit() blocked on a full queue, per submitted frame.
    StageTime wait;
    /// One line per failed frame, in the order they happened:
    /// "frame 17 (DIR/frame_000017.png): cannot write: No space left on device".
    std::vector<std::string> errors;
};

class FrameWriter {
public:
    /// Creates the directory, checks that it is writable, removes the temporaries an earlier
    /// killed run left in it, and starts the threads. Fails with "frame directory DIR: cannot
    /// create: Not a directory" (or "cannot write into it: ...", "cannot remove ...: ...").
    static Result<std::unique_ptr<FrameWriter>> create(const FrameWriterSettings& settings);

    /// Finishes the queue (as finish()).
    ~FrameWriter();
    FrameWriter(const FrameWriter&) = delete;
    FrameWriter& operator=(const FrameWriter&) = delete;

    /// DIR/frame_000042.png for index 42.
    std::filesystem::path frame_path(std::uint64_t index) const;

    /// Queues `image` to be written as frame `index`; blocks while the queue is full. After a
    /// failure the frame is dropped instead. Must not be called after finish().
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
    FrameWriter(const FrameWriterSettings& settings, std::uint64_t stale_temporaries_removed);
    void run_worker();
    // With mutex_ held: drop_queue() drops the queued frames after a failure; recycle() keeps
    // a frame's buffer for recycled_image().
    void drop_queue();
    void recycle(Image image);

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
