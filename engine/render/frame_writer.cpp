#include "engine/render/frame_writer.h"

#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <system_error>

#include "engine/render/png_io.h"

namespace gust::render {

namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
        .count();
}

/// Whether `name` is one of the writer's temporaries: "." + prefix + digits + ".png.tmp", as
/// write_file_atomically names them for frame_path().
bool is_frame_temporary(const std::string& name, const std::string& prefix) {
    const std::string head = "." + prefix;
    const std::string tail = ".png.tmp";
    if (name.size() < head.size() + 6 + tail.size() || name.compare(0, head.size(), head) != 0 ||
        name.compare(name.size() - tail.size(), tail.size(), tail) != 0) {
        return false;
    }
    return std::all_of(name.begin() + std::ptrdiff_t(head.size()),
                       name.end() - std::ptrdiff_t(tail.size()),
                       [](unsigned char c) { return std::isdigit(c) != 0; });
}

/// Removes the temporaries a killed run left in `directory`; their count, or why not.
Result<std::uint64_t> remove_stale_temporaries(const std::filesystem::path& directory,
                                               const std::string& prefix) {
    std::uint64_t removed = 0;
    std::error_code ec;
    for (std::filesystem::directory_iterator it(directory, ec), end; !ec && it != end;
         it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (!is_frame_temporary(name, prefix) || !it->is_regular_file(ec)) {
            continue;
        }
        if (!std::filesystem::remove(it->path(), ec)) {
            return Result<std::uint64_t>::failure("cannot remove " + name + ": " + ec.message());
        }
        ++removed;
    }
    if (ec) {
        return Result<std::uint64_t>::failure("cannot list it: " + ec.message());
    }
    return removed;
}

}  // namespace

void StageTime::add(double ms) {
    ++count;
    total_ms += ms;
    max_ms = ms > max_ms ? ms : max_ms;
}

Result<std::unique_ptr<FrameWriter>> FrameWriter::create(const FrameWriterSettings& settings,
                                                         std::unique_ptr<VideoWriter> video) {
    assert(settings.threads >= 1 && "FrameWriterSettings::threads must be >= 1");
    assert(settings.queue_capacity >= 1 && "FrameWriterSettings::queue_capacity must be >= 1");
    assert((!settings.directory.empty() || video) && "FrameWriter needs a directory or a video");
    using Made = Result<std::unique_ptr<FrameWriter>>;
    std::uint64_t removed = 0;
    if (!settings.directory.empty()) {
        const std::string where = "frame directory " + settings.directory.string() + ": ";
        std::error_code ec;
        std::filesystem::create_directories(settings.directory, ec);
        if (ec || !std::filesystem::is_directory(settings.directory)) {
            return Made::failure(
                where + "cannot create: " + (ec ? ec.message() : std::string("not a directory")));
        }
        // Before any frame is rendered. Root passes any permission bits, but not a read-only
        // file system (EROFS).
        if (::access(settings.directory.c_str(), W_OK | X_OK) != 0) {
            return Made::failure(where + "cannot write into it: " + std::strerror(errno));
        }
        Result<std::uint64_t> stale = remove_stale_temporaries(settings.directory, settings.prefix);
        if (!stale) {
            return Made::failure(where + stale.error());
        }
        removed = stale.value();
    }
    return std::unique_ptr<FrameWriter>(new FrameWriter(settings, removed, std::move(video)));
}

FrameWriter::FrameWriter(const FrameWriterSettings& settings,
                         std::uint64_t stale_temporaries_removed,
                         std::unique_ptr<VideoWriter> video)
    : settings_(settings), writes_video_(video != nullptr), video_(std::move(video)) {
    stats_.stale_temporaries_removed = stale_temporaries_removed;
    settings_.threads = settings_.threads < 1 ? 1 : settings_.threads;
    if (settings_.queue_capacity < 1) {
        settings_.queue_capacity = 1;
    }
    // Each output's queue, and the frames its threads are encoding.
    if (writes_png()) {
        max_in_flight_ += settings_.queue_capacity + std::size_t(settings_.threads);
        png_writers_.reserve(std::size_t(settings_.threads));
        for (int i = 0; i < settings_.threads; ++i) {
            png_writers_.emplace_back([this] { run_png_writer(); });
        }
    }
    if (writes_video()) {
        video_path_ = video_->path().string();
        max_in_flight_ += settings_.queue_capacity + 1;
        video_thread_ = std::thread([this] { run_video_writer(); });
    }
}

FrameWriter::~FrameWriter() {
    (void)finish();
}

std::filesystem::path FrameWriter::frame_path(std::uint64_t index) const {
    char digits[32];
    std::snprintf(digits, sizeof digits, "%06llu", static_cast<unsigned long long>(index));
    return settings_.directory / (settings_.prefix + digits + ".png");
}

void FrameWriter::submit(std::uint64_t index, Image image) {
    const auto start = std::chrono::steady_clock::now();
    std::unique_lock lock(mutex_);
    assert(!stopping_ && "FrameWriter::submit after finish");
    space_free_.wait(lock, [&] {
        return !stats_.errors.empty() || (png_queue_.size() < settings_.queue_capacity &&
                                          video_queue_.size() < settings_.queue_capacity);
    });
    stats_.wait.add(ms_since(start));
    ++stats_.frames_submitted;
    if (!stats_.errors.empty()) {
        ++stats_.frames_dropped;
        recycle(std::move(image));
        return;
    }
    FramePtr frame;
    if (spare_frames_.empty()) {
        frame = std::make_shared<Frame>();
    } else {
        frame = std::move(spare_frames_.back());
        spare_frames_.pop_back();
    }
    *frame = Frame{.index = index,
                   .image = std::move(image),
                   .users = int(writes_png()) + int(writes_video())};
    if (writes_png()) {
        png_queue_.push_back(frame);
    }
    if (writes_video()) {
        video_queue_.push_back(std::move(frame));
    }
    lock.unlock();
    png_ready_.notify_one();
    video_ready_.notify_one();
}

Image FrameWriter::recycled_image() {
    std::lock_guard lock(mutex_);
    if (free_images_.empty()) {
        return {};
    }
    Image image = std::move(free_images_.back());
    free_images_.pop_back();
    return image;
}

bool FrameWriter::has_errors() const {
    std::lock_guard lock(mutex_);
    return !stats_.errors.empty();
}

FrameWriterStats FrameWriter::stats() const {
    std::lock_guard lock(mutex_);
    return stats_;
}

FrameWriterStats FrameWriter::finish() {
    {
        std::lock_guard lock(mutex_);
        if (finished_) {
            return stats_;
        }
        stopping_ = true;
    }
    png_ready_.notify_all();
    for (std::thread& writer : png_writers_) {
        writer.join();
    }
    png_writers_.clear();
    // Only now, with every PNG written or failed, does the video thread know whether the run
    // failed, and so whether to finish the video or to remove it.
    {
        std::lock_guard lock(mutex_);
        video_stopping_ = true;
    }
    video_ready_.notify_all();
    if (video_thread_.joinable()) {
        video_thread_.join();
    }
    std::lock_guard lock(mutex_);
    finished_ = true;
    free_images_.clear();
    spare_frames_.clear();
    return stats_;
}

void FrameWriter::run_png_writer() {
    for (;;) {
        FramePtr frame;
        {
            std::unique_lock lock(mutex_);
            png_ready_.wait(lock, [&] { return stopping_ || !png_queue_.empty(); });
            if (png_queue_.empty()) {
                return;  // stopping, and nothing left to write
            }
            frame = std::move(png_queue_.front());
            png_queue_.pop_front();
        }
        space_free_.notify_one();

        // The pixels are read without the lock: nothing writes them until the last output
        // releases the frame.
        const std::filesystem::path path = frame_path(frame->index);
        const auto encode_start = std::chrono::steady_clock::now();
        Result<PngBytes> png = encode_png(frame->image);
        const double encode_ms = ms_since(encode_start);
        Status status;
        double write_ms = 0.0;
        std::size_t bytes = 0;
        if (!png) {
            status = Status::failure(png.error());
        } else {
            const auto write_start = std::chrono::steady_clock::now();
            status = write_file_atomically_cause_only(path, png->bytes());
            write_ms = ms_since(write_start);
            bytes = png->bytes().size();
        }

        {
            std::lock_guard lock(mutex_);
            stats_.encode.add(encode_ms);
            if (png) {
                stats_.write.add(write_ms);
            }
            if (status) {
                stats_.bytes_written += bytes;
            } else {
                stats_.errors.push_back("frame " + std::to_string(frame->index) + " (" +
                                        path.string() + "): " + status.error());
                frame->failed = true;
                drop_queues();
            }
            release(frame);
        }
        if (!status) {
            space_free_.notify_all();  // a submit() waiting for room goes on, to be dropped
        }
    }
}

void FrameWriter::run_video_writer() {
    for (;;) {
        FramePtr frame;
        {
            std::unique_lock lock(mutex_);
            video_ready_.wait(lock, [&] { return video_stopping_ || !video_queue_.empty(); });
            if (video_queue_.empty()) {
                break;  // stopping, and nothing left to encode
            }
            frame = std::move(video_queue_.front());
            video_queue_.pop_front();
        }
        space_free_.notify_one();

        const auto start = std::chrono::steady_clock::now();
        const Status status = video_->write_frame(frame->image);
        const double ms = ms_since(start);
        {
            std::lock_guard lock(mutex_);
            stats_.video.add(ms);
            if (status) {
                ++stats_.video_frames;
            } else {
                stats_.errors.push_back("frame " + std::to_string(frame->index) + " (video " +
                                        video_path_ + "): " + status.error());
                frame->failed = true;
                drop_queues();
            }
            release(frame);
        }
        if (!status) {
            space_free_.notify_all();
        }
    }

    {
        std::lock_guard lock(mutex_);
        if (!stats_.errors.empty()) {
            video_.reset();  // a video without every frame: its temporary goes
            return;
        }
    }
    const auto start = std::chrono::steady_clock::now();
    const Status status = video_->finish();
    const double ms = ms_since(start);
    std::lock_guard lock(mutex_);
    stats_.video.total_ms += ms;
    stats_.video.max_ms = std::max(stats_.video.max_ms, ms);
    if (status) {
        stats_.video_bytes = video_->bytes();
    } else {
        stats_.errors.push_back("video " + video_path_ + ": " + status.error());
    }
    video_.reset();
}

void FrameWriter::drop_queues() {
    for (std::deque<FramePtr>* queue : {&png_queue_, &video_queue_}) {
        for (const FramePtr& frame : *queue) {
            frame->dropped = true;
            release(frame);
        }
        queue->clear();
    }
}

void FrameWriter::release(const FramePtr& frame) {
    if (--frame->users > 0) {
        return;
    }
    if (!frame->failed) {
        ++(frame->dropped ? stats_.frames_dropped : stats_.frames_written);
    }
    recycle(std::move(frame->image));
    if (spare_frames_.size() < max_in_flight_) {
        spare_frames_.push_back(frame);
    }
}

void FrameWriter::recycle(Image image) {
    // Keep at most as many spare buffers as frames can be in flight.
    if (free_images_.size() < max_in_flight_) {
        free_images_.push_back(std::move(image));
    }
}

}  // namespace gust::render
