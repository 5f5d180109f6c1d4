#include "engine/render/png_io.h"

#include <fcntl.h>
#include <libdeflate.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <system_error>
#include <vector>

namespace {

// libdeflate level 1: the fastest; see png_io.h for the measurement.
constexpr int kDeflateLevel = 1;

// stb_image_write's zlib hook: zlib-format (RFC 1950) data in a malloc'ed buffer that stb
// frees. `quality` is stb's global compression level, which this hook does not use. A
// compressor is a few hundred kB of tables; allocating one per frame costs about 4 us, and keeps
// the hook free of shared state, so that writer threads need no locks.
unsigned char* gust_deflate_compress(unsigned char* data, int data_len, int* out_len,
                                     int /*quality*/) {
    libdeflate_compressor* compressor = libdeflate_alloc_compressor(kDeflateLevel);
    if (compressor == nullptr) {
        return nullptr;
    }
    const std::size_t bound = libdeflate_zlib_compress_bound(compressor, std::size_t(data_len));
    auto* out = static_cast<unsigned char*>(std::malloc(bound));
    std::size_t size = 0;
    if (out != nullptr) {
        size = libdeflate_zlib_compress(compressor, data, std::size_t(data_len), out, bound);
    }
    libdeflate_free_compressor(compressor);
    if (size == 0) {
        std::free(out);
        return nullptr;
    }
    *out_len = int(size);
    return out;
}

}  // namespace

#define STBIW_ZLIB_COMPRESS gust_deflate_compress
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>

#define STBI_ONLY_PNG
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

namespace gust::render {

void PngBytes::Free::operator()(std::uint8_t* p) const {
    STBIW_FREE(p);
}

Result<PngBytes> encode_png(const Image& image) {
    if (image.width <= 0 || image.height <= 0 || image.rgba.size() != image.byte_size()) {
        return Result<PngBytes>::failure("cannot encode a " + std::to_string(image.width) + "x" +
                                         std::to_string(image.height) + " image from " +
                                         std::to_string(image.rgba.size()) + " bytes");
    }
    int size = 0;
    unsigned char* png = stbi_write_png_to_mem(image.rgba.data(), image.width * 4, image.width,
                                               image.height, 4, &size);
    if (png == nullptr) {
        return Result<PngBytes>::failure("PNG encoding failed (out of memory)");
    }
    PngBytes out;
    out.data_.reset(png);
    out.size_ = std::size_t(size);
    return out;
}

Status write_file_atomically_cause_only(const std::filesystem::path& path,
                                        std::span<const std::uint8_t> bytes) {
    // Appended piecewise: "." + name + ".tmp" trips GCC 12's false -Wrestrict (bug 105329).
    std::string temp_name = ".";
    temp_name += path.filename().string();
    temp_name += ".tmp";
    const std::filesystem::path temp = path.parent_path() / temp_name;
    auto fail = [&](const std::string& what, int err) {
        std::error_code ignored;
        std::filesystem::remove(temp, ignored);
        return Status::failure(what + ": " + std::strerror(err));
    };
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) {
        return fail("cannot create " + temp_name, errno);
    }
    // write() may write less than asked (a disk filling up, a file size limit); the rest is
    // retried, and the call after a short one reports why it stopped.
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n <= 0) {
            const int err = n < 0 ? errno : EIO;
            ::close(fd);
            return fail("cannot write", err);
        }
        done += std::size_t(n);
    }
    if (::close(fd) != 0) {
        return fail("cannot close", errno);
    }
    if (std::rename(temp.c_str(), path.c_str()) != 0) {
        return fail("cannot rename " + temp_name + " to it", errno);
    }
    return {};
}

Status write_file_atomically(const std::filesystem::path& path,
                             std::span<const std::uint8_t> bytes) {
    const Status status = write_file_atomically_cause_only(path, bytes);
    if (!status) {
        return Status::failure(path.string() + ": error: " + status.error());
    }
    return {};
}

Status write_png(const std::filesystem::path& path, const Image& image) {
    Result<PngBytes> png = encode_png(image);
    if (!png) {
        return Status::failure(path.string() + ": error: " + png.error());
    }
    return write_file_atomically(path, png->bytes());
}

namespace {

/// The largest side of a PNG that read_png decodes: the largest frame gust writes (gust run
/// --size), 1 GiB of RGBA.
constexpr std::uint32_t kMaxReadSide = 16384;
/// The largest PNG file read_png reads.
constexpr std::size_t kMaxReadBytes = std::size_t(1) << 30;

std::uint32_t big_endian32(const unsigned char* p) {
    return std::uint32_t(p[0]) << 24 | std::uint32_t(p[1]) << 16 | std::uint32_t(p[2]) << 8 |
           std::uint32_t(p[3]);
}

/// Why the chunk structure of `png` is not one read_png decodes, or "" when it is: every
/// chunk's length must fit in the bytes left, since stb_image trusts it (a second IDAT whose
/// length read 1.4e9 made it reserve 2 GiB before it found the data missing; found by
/// tests/fuzz's fuzz_png), no IDAT may be empty, and the image must be at most kMaxReadSide on
/// a side.
std::string chunk_problem(std::span<const std::uint8_t> png) {
    static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (png.size() < 8 || std::memcmp(png.data(), kSignature, 8) != 0)
        return "no PNG signature";
    for (std::size_t at = 8;;) {
        if (png.size() - at < 12)
            return "the file ends inside the chunk at byte " + std::to_string(at);
        const std::uint32_t length = big_endian32(&png[at]);
        const std::string type(reinterpret_cast<const char*>(&png[at + 4]), 4);
        if (length > png.size() - at - 12) {
            return "chunk '" + type + "' at byte " + std::to_string(at) + " claims " +
                   std::to_string(length) + " bytes, more than the file holds";
        }
        if (at == 8) {
            if (type != "IHDR" || length < 8)
                return "the first chunk is not a header (IHDR)";
            const std::uint32_t w = big_endian32(&png[at + 8]), h = big_endian32(&png[at + 12]);
            if (w > kMaxReadSide || h > kMaxReadSide) {
                return std::to_string(w) + "x" + std::to_string(h) + " is larger than " +
                       std::to_string(kMaxReadSide) + " on a side";
            }
        }
        // stb_image copies a zero-length IDAT into its still unallocated buffer (memcpy from
        // a null pointer, undefined; found by fuzz_png). An encoder never needs one.
        if (type == "IDAT" && length == 0)
            return "an empty IDAT chunk at byte " + std::to_string(at);
        at += 12 + std::size_t(length);
        if (type == "IEND")
            return "";
    }
}

}  // namespace

Result<Image> read_png(const std::filesystem::path& path) {
    auto fail = [&](const std::string& why) {
        return Result<Image>::failure(path.string() + ": error: " + why);
    };
    std::FILE* file = std::fopen(path.c_str(), "rb");
    if (file == nullptr)
        return fail(std::string("cannot open: ") + std::strerror(errno));
    // Read to one chunk past the limit at most: decode_png refuses what is over it.
    std::vector<unsigned char> png;
    unsigned char chunk[1 << 16];
    for (std::size_t n;
         png.size() <= kMaxReadBytes && (n = std::fread(chunk, 1, sizeof chunk, file)) > 0;)
        png.insert(png.end(), chunk, chunk + n);
    const bool read_error = std::ferror(file) != 0;
    const int read_errno = errno;
    std::fclose(file);
    if (read_error)
        return fail(std::string("cannot read: ") + std::strerror(read_errno));
    return decode_png(png, path.string());
}

Result<Image> decode_png(std::span<const std::uint8_t> png, std::string_view name) {
    auto fail = [&](const std::string& why) {
        return Result<Image>::failure(std::string(name) + ": error: " + why);
    };
    if (png.size() > kMaxReadBytes)
        return fail("not a readable PNG (larger than 1 GiB)");
    if (const std::string problem = chunk_problem(png); !problem.empty())
        return fail("not a readable PNG (" + problem + ")");
    int width = 0, height = 0, channels = 0;
    stbi_uc* pixels =
        stbi_load_from_memory(png.data(), int(png.size()), &width, &height, &channels, 4);
    if (pixels == nullptr)
        return fail(std::string("not a readable PNG (") + stbi_failure_reason() + ")");
    Image image;
    image.width = width;
    image.height = height;
    image.rgba.assign(pixels, pixels + image.byte_size());
    stbi_image_free(pixels);
    return image;
}

}  // namespace gust::render
