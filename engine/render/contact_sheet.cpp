#include "engine/render/contact_sheet.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wdouble-promotion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wold-style-cast"
#pragma GCC diagnostic ignored "-Wcast-qual"
#pragma GCC diagnostic ignored "-Wuseless-cast"
#endif
#define STB_IMAGE_RESIZE_IMPLEMENTATION
#define STB_IMAGE_RESIZE_STATIC
#include <stb/stb_easy_font.h>
#include <stb/stb_image_resize.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace gust::render {
namespace {

constexpr int kLabelScale = 2;   // stb_easy_font's glyphs are 7 px tall: 14 px
constexpr int kLabelMargin = 3;  // px around the label's text, on its dark box

/// Fills the rectangle [x0, x1) x [y0, y1) of `image`, clipped to `clip` (x, y, w, h).
void fill(Image& image, int x0, int y0, int x1, int y1, const std::array<int, 4>& clip,
          const std::array<std::uint8_t, 4>& colour) {
    x0 = std::max(x0, clip[0]), y0 = std::max(y0, clip[1]);
    x1 = std::min(x1, clip[0] + clip[2]), y1 = std::min(y1, clip[1] + clip[3]);
    for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
            std::uint8_t* p =
                &image.rgba[(std::size_t(y) * std::size_t(image.width) + std::size_t(x)) * 4];
            std::memcpy(p, colour.data(), 4);
        }
    }
}

/// The frame number in white on a dark box, at the tile's top left corner.
void label(Image& sheet, const std::array<int, 4>& tile, std::uint64_t frame) {
    std::string text = std::to_string(frame);
    const int w = stb_easy_font_width(text.data()) * kLabelScale;
    const int h = 7 * kLabelScale;
    const int x = tile[0] + kLabelMargin, y = tile[1] + kLabelMargin;
    fill(sheet, tile[0], tile[1], x + w + kLabelMargin, y + h + kLabelMargin, tile, {0, 0, 0, 255});
    // Each quad is four vertices of x, y, z (floats) and a colour (4 bytes): 16 bytes.
    char quads[16384];  // about 270 bytes a character: 60 digits
    const int count = stb_easy_font_print(0.0f, 0.0f, text.data(), nullptr, quads, sizeof quads);
    for (int q = 0; q < count; ++q) {
        float corner[2][2];  // the quad's first and third vertices: opposite corners
        std::memcpy(corner[0], quads + 64 * q, 8);
        std::memcpy(corner[1], quads + 64 * q + 32, 8);
        const auto at = [](float v) { return int(std::lround(v * float(kLabelScale))); };
        fill(sheet, x + at(std::min(corner[0][0], corner[1][0])),
             y + at(std::min(corner[0][1], corner[1][1])),
             x + at(std::max(corner[0][0], corner[1][0])),
             y + at(std::max(corner[0][1], corner[1][1])), tile, {255, 255, 255, 255});
    }
}

}  // namespace

ContactSheet::ContactSheet(std::uint64_t first, std::uint64_t count, int frame_width,
                           int frame_height, int tiles)
    : frame_width_(frame_width), frame_height_(frame_height) {
    const std::uint64_t shown = std::min<std::uint64_t>(std::uint64_t(std::max(tiles, 1)), count);
    for (std::uint64_t i = 0; i < shown; ++i) {
        // i (count - 1) / (shown - 1), rounded: the first and the last frame, evenly between.
        const std::uint64_t at =
            shown == 1 ? 0 : (2 * i * (count - 1) + (shown - 1)) / (2 * (shown - 1));
        frames_.push_back(first + at);
    }
    columns_ = std::max(1, int(std::ceil(std::sqrt(double(frames_.size())))));
    const int rows =
        std::max(1, int((frames_.size() + std::size_t(columns_) - 1) / std::size_t(columns_)));
    tile_width_ = std::max(1, std::min(frame_width, kMaxWidth / columns_));
    tile_height_ = std::max(
        1, int(std::lround(double(frame_height) * double(tile_width_) / double(frame_width))));
    sheet_.width = columns_ * tile_width_;
    sheet_.height = rows * tile_height_;
    sheet_.rgba.assign(sheet_.byte_size(), 0);
    for (std::size_t k = 3; k < sheet_.rgba.size(); k += 4)
        sheet_.rgba[k] = 255;
}

bool ContactSheet::wants(std::uint64_t frame) const {
    return std::binary_search(frames_.begin(), frames_.end(), frame);
}

void ContactSheet::add(std::uint64_t frame, const Image& image) {
    const auto it = std::lower_bound(frames_.begin(), frames_.end(), frame);
    if (it == frames_.end() || *it != frame || image.width != frame_width_ ||
        image.height != frame_height_) {
        return;
    }
    const int k = int(it - frames_.begin());
    const std::array<int, 4> tile = {(k % columns_) * tile_width_, (k / columns_) * tile_height_,
                                     tile_width_, tile_height_};
    std::uint8_t* out =
        &sheet_.rgba[(std::size_t(tile[1]) * std::size_t(sheet_.width) + std::size_t(tile[0])) * 4];
    const int stride = sheet_.width * 4;
    if (tile_width_ == image.width && tile_height_ == image.height) {
        for (int y = 0; y < image.height; ++y) {
            std::memcpy(out + std::size_t(y) * std::size_t(stride),
                        &image.rgba[std::size_t(y) * std::size_t(image.width) * 4],
                        std::size_t(image.width) * 4);
        }
    } else {
        stbir_resize_uint8(image.rgba.data(), image.width, image.height, image.width * 4, out,
                           tile_width_, tile_height_, stride, 4);
    }
    label(sheet_, tile, frame);
}

}  // namespace gust::render
