// An RGBA8 image in memory, and the packed colour type of the renderer's API.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gust::render {

/// A colour packed as 0xRRGGBBAA (red in the top byte), the same on every byte order:
/// 0xff8000ff is opaque orange. Channels are 8-bit, written to the frame as given (no sRGB
/// conversion).
using Rgba8 = std::uint32_t;

constexpr Rgba8 rgba8(std::uint8_t r, std::uint8_t g, std::uint8_t b, std::uint8_t a = 255) {
    return (Rgba8(r) << 24) | (Rgba8(g) << 16) | (Rgba8(b) << 8) | Rgba8(a);
}
constexpr std::uint8_t red(Rgba8 c) {
    return std::uint8_t(c >> 24);
}
constexpr std::uint8_t green(Rgba8 c) {
    return std::uint8_t(c >> 16);
}
constexpr std::uint8_t blue(Rgba8 c) {
    return std::uint8_t(c >> 8);
}
constexpr std::uint8_t alpha(Rgba8 c) {
    return std::uint8_t(c);
}

/// Pixels as bytes R, G, B, A, rows top first, no padding: rgba.size() == width * height * 4.
struct Image {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgba;

    std::size_t byte_size() const { return std::size_t(width) * std::size_t(height) * 4; }
    /// The pixel at column x, row y (row 0 at the top).
    Rgba8 pixel(int x, int y) const {
        const std::uint8_t* p = &rgba[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4];
        return rgba8(p[0], p[1], p[2], p[3]);
    }
    friend bool operator==(const Image&, const Image&) = default;
};

}  // namespace gust::render
