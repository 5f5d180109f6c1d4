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

Result<std::unique_ptr<FrameWriter>> FrameWriter::create(const FrameWriterSettings& settings) {
    assert(settings.threads >= 1 && "FrameWriterSettings::threads must be >= 1");
    assert(settings.queue_capacity >= 1 && "FrameWriterSettings::queue_capacity must be >= 1");
    using Made = Result<std::unique_ptr<FrameWriter>>;
    const std::string where = "frame directory " + settings.directory.string() + ": ";
    std::error_code ec;
    std::filesystem::create_directories(settings.directory, ec);
    if (ec || !std::filesystem::is_directory(settings.directory)) {
        return Made::failure(
            where + "cannot create: " + (ec ? ec.message() : std::string("not a directory")));
    }
    // Before any frame is rendered. Root passes any permission bits, but not a read-only file
    // system (EROFS).
    if (::access(settings.directory.c_str(), W_OK | X_OK) != 0) {
        return Made::failure(where + "cannot write into it: " + std::strerror(errno));
    }
    Result<std::uint64_t> removed = remove_stale_temporaries(settings.directory, settings.prefix);
    if (!removed) {
        return Made::failure(where + removed.error());
    }
    return std::unique_ptr<FrameWriter>(new FrameWriter(settings, removed.value()));
}

FrameWriter::FrameWriter(const FrameWriterSettings& settings,
                         std::uint64_t stale_temporaries_removed)
    : settings_(settings) {
    stats_.stale_temporaries_removed = stale_temporaries_removed;
    settings_.threads = settings_.threads < 1 ? 1 : settings_.threads;
    if (settings_.queue_capacity < 1) {
        settings_.queue_capacity = 1;
    }
    workers_.reserve(std::size_t(settings_.threads));
    for (int i = 0; i < settings_.threads; ++i) {
        workers_.emplace_back([this] { run_worker(); });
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
    space_free_.wait(
        lock, [&] { return !stats_.errors.empty() || queue_.size() < settings_.queue_capacity; });
    stats_.wait.add(ms_since(start));
    ++stats_.frames_submitted;
    if (!stats_.errors.empty()) {
        ++stats_.frames_dropped;
        recycle(std::move(image));
        return;
    }
    queue_.push_back(Job{index, std::move(image)});
    lock.unlock();
    work_ready_.notify_one();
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
    work_ready_.notify_all();
    for (std::thread& worker : workers_) {
        worker.join();
    }
    workers_.clear();
    std::lock_guard lock(mutex_);
    finished_ = true;
    free_images_.clear();
    return stats_;
}

void FrameWriter::run_worker() {
    for (;;) {
        Job job;
        {
            std::unique_lock lock(mutex_);
            work_ready_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
            if (queue_.empty()) {
                return;  // stopping, and nothing left to write
            }
            job = std::move(queue_.front());
            queue_.pop_front();
        }
        space_free_.notify_one();

        const std::filesystem::path path = frame_path(job.index);
        const auto encode_start = std::chrono::steady_clock::now();
        Result<PngBytes> png = encode_png(job.image);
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
                ++stats_.frames_written;
                stats_.bytes_written += bytes;
            } else {
                stats_.errors.push_back("frame " + std::to_string(job.index) + " (" +
                                        path.string() + "): " + status.error());
                drop_queue();
            }
            recycle(std::move(job.image));
        }
        if (!status) {
            space_free_.notify_all();  // a submit() waiting for room goes on, to be dropped
        }
    }
}

void FrameWriter::drop_queue() {
    stats_.frames_dropped += queue_.size();
    for (Job& job : queue_) {
        recycle(std::move(job.image));
    }
    queue_.clear();
}

void FrameWriter::recycle(Image image) {
    // Keep at most as many spare buffers as frames can be in flight.
    if (free_images_.size() < settings_.queue_capacity + std::size_t(settings_.threads)) {
        free_images_.push_back(std::move(image));
    }
}

}  // namespace gust::render
