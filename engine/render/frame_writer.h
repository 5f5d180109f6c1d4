// Writes rendered frames as PNG files on a pool of threads, and into a video on a thread of its
// own.
//
// The render loop hands each frame over with submit(); bounded queues feed the outputs. The PNG
// writer threads encode (png_io.h) and write each frame to DIR/.frame_000042.png.tmp, then
// rename it to DIR/frame_000042.png, so a render that is killed leaves only whole frames. The
// video thread encodes the frames in the order submitted (video_writer.h); the video is renamed
// into place at finish(), and only when every output took every frame. The outputs read the
// same pixels: the last one done with a frame hands its buffer back. submit() blocks only while
// a queue is full, so memory stays bounded by the queues and the frames being encoded. Written
// frames' buffers come back through recycled_image(): after warm-up no frame buffer is
// allocated.
//
// Errors (a full disk, a missing directory) are collected, one line each, never thrown; the
// caller checks has_errors() to stop early and reads them all from finish(). After the first
// failure the frames still queued are dropped, not written: the disk that refused one frame
// would most likely refuse them too, each with its own line. Every failed frame's temporary is
// removed, and so is the unfinished video's; the frames written before stay whole.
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
#include "engine/render/video_writer.h"

namespace gust::render {

struct FrameWriterSettings {
    /// Where PNG frames go; created with its parents if missing. Empty: no PNG files (a video
    /// only).
    std::filesystem::path directory;
    /// PNG writer threads (>= 1); each encodes one frame at a time.
    int threads = 2;
    /// Frames that may wait for the PNG writers, and for the video, (>= 1) before submit()
    /// blocks.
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
    /// Frames every output took: written as a PNG file (with a directory) and encoded into the
    /// video (with one).
    std::uint64_t frames_written = 0;
    /// Frames submitted after a failure, or still queued at it, and so not written.
    std::uint64_t frames_dropped = 0;
    /// Temporary files of an earlier, killed run that create() removed.
    std::uint64_t stale_temporaries_removed = 0;
    /// Size of the PNG files written (unit: bytes).
    std::uint64_t bytes_written = 0;
    /// Frames encoded into the video.
    std::uint64_t video_frames = 0;
    /// Size of the finished video (unit: bytes); 0 without one, or when it failed.
    std::uint64_t video_bytes = 0;
    /// PNG encoding, per frame.
    StageTime encode;
    /// Writing the temporary file, flushing, closing and renaming it, per frame.
    StageTime write;
    /// Encoding into the video, per frame: colour conversion, H.264, writing its packets. The
    /// frames the encoder holds back and the index at the end (VideoWriter::finish) are in
    /// total_ms, not in count, so that mean_ms() is the whole cost of a frame.
    StageTime video;
    /// Time submit() blocked on a full queue, per submitted frame.
    StageTime wait;
    /// One line per failed frame, in the order they happened:
    /// "frame 17 (DIR/frame_000017.png): cannot write: No space left on device",
    /// "frame 17 (video out/run.mp4): cannot write: ...", "video out/run.mp4: cannot rename ...".
    std::vector<std::string> errors;
};

class FrameWriter {
public:
    /// Creates the directory, checks that it is writable, removes the temporaries an earlier
    /// killed run left in it, and starts the threads. Fails with "frame directory DIR: cannot
    /// create: Not a directory" (or "cannot write into it: ...", "cannot remove ...: ...").
    /// With `video` (opened, no frame written yet) every frame is also encoded into it. There
    /// must be a directory or a video.
    static Result<std::unique_ptr<FrameWriter>> create(const FrameWriterSettings& settings,
                                                       std::unique_ptr<VideoWriter> video = {});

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

    /// Waits until every submitted frame is written or has failed, finishes the video when
    /// nothing failed (or removes it), stops the threads and returns the totals. Later calls
    /// return the same totals.
    FrameWriterStats finish();

private:
    /// A submitted frame, shared by the outputs that have yet to take it.
    struct Frame {
        std::uint64_t index = 0;
        Image image;
        int users = 0;         // outputs still to take it: the last one recycles it
        bool failed = false;   // an output failed on it (its error is in the stats)
        bool dropped = false;  // an output dropped it after a failure elsewhere
    };
    using FramePtr = std::shared_ptr<Frame>;

    FrameWriter(const FrameWriterSettings& settings, std::uint64_t stale_temporaries_removed,
                std::unique_ptr<VideoWriter> video);
    bool writes_png() const { return !settings_.directory.empty(); }
    bool writes_video() const { return writes_video_; }
    void run_png_writer();
    void run_video_writer();
    // With mutex_ held: drop_queues() drops the queued frames after a failure; release() is an
    // output done with a frame; recycle() keeps a frame's buffer for recycled_image().
    void drop_queues();
    void release(const FramePtr& frame);
    void recycle(Image image);

    FrameWriterSettings settings_;
    // Set once at construction, so that submit() never reads video_, which the video thread
    // resets when it is done with it.
    bool writes_video_ = false;
    std::unique_ptr<VideoWriter> video_;  // used by the video thread alone
    std::string video_path_;
    // Frames (and buffers) that can be in flight at once: those kept for reuse.
    std::size_t max_in_flight_ = 0;
    mutable std::mutex mutex_;
    std::condition_variable png_ready_;
    std::condition_variable video_ready_;
    std::condition_variable space_free_;
    std::deque<FramePtr> png_queue_;
    std::deque<FramePtr> video_queue_;
    std::vector<FramePtr> spare_frames_;
    std::vector<Image> free_images_;
    bool stopping_ = false;        // the PNG writers stop once their queue is empty
    bool video_stopping_ = false;  // the video thread too; set after the PNG writers stopped
    bool finished_ = false;
    FrameWriterStats stats_;
    std::vector<std::thread> png_writers_;
    std::thread video_thread_;
};

}  // namespace gust::render
