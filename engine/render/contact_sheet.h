// A contact sheet: one image of evenly chosen frames of a run, each scaled down into a tile of a
// grid and labelled with its frame number, for a CI artifact or a pull request
// (`gust run --contact-sheet FILE.png`).
#pragma once

#include <cstdint>
#include <vector>

#include "engine/render/image.h"

namespace gust::render {

class ContactSheet {
public:
    /// A sheet of at most `tiles` of the frames first .. first + count - 1, each frame_width x
    /// frame_height. The chosen frames are spread evenly, the first and the last included; a
    /// tile is the frame scaled down so that the sheet is at most kMaxWidth wide.
    ContactSheet(std::uint64_t first, std::uint64_t count, int frame_width, int frame_height,
                 int tiles = kTiles);

    static constexpr int kTiles = 16;
    static constexpr int kMaxWidth = 1920;

    /// The frames it shows, in order.
    const std::vector<std::uint64_t>& frames() const { return frames_; }
    /// Whether `frame` is one of them.
    bool wants(std::uint64_t frame) const;
    /// Puts `image` (the frame's pixels) into its tile, labelled; a frame it does not want is
    /// ignored.
    void add(std::uint64_t frame, const Image& image);

    int columns() const { return columns_; }
    int tile_width() const { return tile_width_; }
    int tile_height() const { return tile_height_; }
    /// The sheet; tiles of frames not added (a run cut short) are black.
    const Image& image() const { return sheet_; }

private:
    std::vector<std::uint64_t> frames_;
    int columns_ = 1, tile_width_ = 1, tile_height_ = 1;
    int frame_width_ = 0, frame_height_ = 0;
    Image sheet_;
};

}  // namespace gust::render
