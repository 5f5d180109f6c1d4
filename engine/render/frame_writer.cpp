#include "engine/render/frame_writer.h"

#include <cassert>
#include <chrono>
#include <cstdio>
#include <system_error>

#include "engine/render/png_io.h"

namespace gust::render {

namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
        .count();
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
    std::error_code ec;
    std::filesystem::create_directories(settings.directory, ec);
    if (ec || !std::filesystem::is_directory(settings.directory)) {
        const std::string why = ec ? ec.message() : "not a directory";
        return Result<std::unique_ptr<FrameWriter>>::failure(
            settings.directory.string() + ": error: cannot create the frame directory: " + why);
    }
    return std::unique_ptr<FrameWriter>(new FrameWriter(settings));
}

FrameWriter::FrameWriter(const FrameWriterSettings& settings) : settings_(settings) {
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
    space_free_.wait(lock, [&] { return queue_.size() < settings_.queue_capacity; });
    stats_.wait.add(ms_since(start));
    ++stats_.frames_submitted;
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
            status = Status::failure(path.string() + ": error: " + png.error());
        } else {
            const auto write_start = std::chrono::steady_clock::now();
            status = write_file_atomically(path, png->bytes());
            write_ms = ms_since(write_start);
            bytes = png->bytes().size();
        }

        std::lock_guard lock(mutex_);
        stats_.encode.add(encode_ms);
        if (png) {
            stats_.write.add(write_ms);
        }
        if (status) {
            ++stats_.frames_written;
            stats_.bytes_written += bytes;
        } else {
            stats_.errors.push_back(status.error());
        }
        // Keep at most as many spare buffers as frames can be in flight.
        if (free_images_.size() < settings_.queue_capacity + std::size_t(settings_.threads)) {
            free_images_.push_back(std::move(job.image));
        }
    }
}

}  // namespace gust::render
