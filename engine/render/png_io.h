// PNG encoding, decoding and whole-file writes.
//
// Encoding is stb_image_write's PNG writer (filters chosen per row) with its zlib stage
// (STBIW_ZLIB_COMPRESS) routed to libdeflate at level 1: on a 1280x720 frame stb's own deflate
// took 213 ms and libdeflate 45 ms, with smaller files. Decoding is stb_image.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string_view>

#include "engine/render/image.h"
#include "engine/render/result.h"

namespace gust::render {

/// An encoded PNG file in memory.
class PngBytes {
public:
    std::span<const std::uint8_t> bytes() const { return {data_.get(), size_}; }

private:
    friend Result<PngBytes> encode_png(const Image& image);
    struct Free {
        void operator()(std::uint8_t* p) const;
    };
    std::unique_ptr<std::uint8_t, Free> data_;
    std::size_t size_ = 0;
};

/// 8-bit RGBA PNG of `image`; fails on an empty or inconsistent image or when out of memory.
Result<PngBytes> encode_png(const Image& image);

/// Writes `bytes` to a temporary file next to `path` (".NAME.tmp"), checks every write and the
/// close, then renames it to `path`: readers see the whole file or none, and a failure removes
/// the temporary. Errors: "PATH: error: cannot write: No space left on device".
///
/// Not flushed to the disk (no fsync): the file is whole for a process that is killed, not
/// necessarily for a machine that loses power. Rejected: fsync per file, for a disk flush on
/// every frame.
Status write_file_atomically(const std::filesystem::path& path,
                             std::span<const std::uint8_t> bytes);

/// write_file_atomically for a caller that names the file in its own words: the message of a
/// failure is the cause alone, "cannot write: No space left on device".
Status write_file_atomically_cause_only(const std::filesystem::path& path,
                                        std::span<const std::uint8_t> bytes);

/// encode_png + write_file_atomically.
Status write_png(const std::filesystem::path& path, const Image& image);

/// Reads a PNG as 8-bit RGBA, whatever its colour type. Errors: "PATH: error: ...".
Result<Image> read_png(const std::filesystem::path& path);

/// Decodes a PNG in memory as read_png does a file; `name` stands for the file in the errors
/// ("NAME: error: ..."), and the checks and limits are read_png's.
Result<Image> decode_png(std::span<const std::uint8_t> png, std::string_view name);

}  // namespace gust::render
