// libFuzzer target: arbitrary bytes -> render::read_png, the reader behind `gust compare`.
// read_png takes a path, so the bytes go into a memfd (a file in memory, reopened through
// /proc/self/fd): no disk file per input. An image it decodes is encoded again (encode_png,
// the frames' writer) and must decode to the same pixels.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <string>

#include "engine/render/png_io.h"

namespace {

/// A memfd holding one input at a time, and the path that reopens it.
class MemoryFile {
public:
    explicit MemoryFile(const char* name) : fd_(memfd_create(name, 0)) {
        if (fd_ < 0)
            std::abort();
        path_ = "/proc/self/fd/" + std::to_string(fd_);
    }
    const std::string& hold(std::span<const std::uint8_t> bytes) {
        if (ftruncate(fd_, 0) != 0 ||
            pwrite(fd_, bytes.data(), bytes.size(), 0) != ssize_t(bytes.size()))
            std::abort();
        return path_;
    }

private:
    int fd_;
    std::string path_;
};

// Round trips cost a deflate of the whole image; beyond this many pixels the input is only read.
constexpr std::size_t kMaxRoundTripPixels = std::size_t(1) << 18;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static MemoryFile input("fuzz_png_input");
    static MemoryFile encoded("fuzz_png_encoded");
    const auto image = gust::render::read_png(input.hold({data, size}));
    if (!image || std::size_t(image->width) * std::size_t(image->height) > kMaxRoundTripPixels)
        return 0;

    const auto png = gust::render::encode_png(image.value());
    if (!png)
        __builtin_trap();  // a decoded image must encode
    const auto back = gust::render::read_png(encoded.hold(png->bytes()));
    if (!back || back->width != image->width || back->height != image->height ||
        back->rgba != image->rgba)
        __builtin_trap();  // encode_png then read_png changed the pixels
    return 0;
}
