// An H.264 video of rendered frames (`gust run --video FILE.mp4`): libswscale converts each RGBA
// frame to yuv420p, libavcodec's libx264 encodes it, libavformat puts it in an MP4 file.
//
// Frames go in one at a time, in order, each shown for 1 / fps. The file is written to a
// temporary next to it, ".NAME.mp4.tmp", and renamed to NAME.mp4 by finish(), so a reader sees
// a whole video or none: a writer destroyed before finish() (a failed or interrupted run)
// removes its temporary. The same temporary name is reused, so a killed run's is overwritten
// by the next run to the same file.
//
// The same frames give the same bytes: a fixed preset, CRF and thread count (x264's output
// depends on its thread count, not on the machine's core count), swscale in its bit-exact mode
// (its SIMD paths round differently from CPU to CPU otherwise), and no creation time in the
// file.
//
// Colour: BT.709 matrix, limited ("TV") range, tagged so that players decode it as it was
// encoded. yuv420p halves the chroma in both directions, so width and height must be even. The
// video has no alpha: a frame with alpha below 255 (a transparent [render] background) is
// composited over black, which is its premultiplied colour.
//
// Rejected: libavcodec's generic H.264 lookup (avcodec_find_encoder(AV_CODEC_ID_H264)) with
// generic options only. It may find a hardware encoder that fails at open, or one that ignores
// the CRF and preset that make the file reproducible; libx264 is asked for by name.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "engine/render/image.h"
#include "engine/render/result.h"

namespace gust::render {

struct VideoSettings {
    /// The file to write (MP4, whatever its name ends in).
    std::filesystem::path path;
    /// Frame size (unit: px), even, >= 2.
    int width = 0;
    int height = 0;
    /// Frames per second as the fraction fps_num / fps_den, both >= 1.
    int fps_num = 30;
    int fps_den = 1;
    /// x264's constant rate factor: 0 is lossless, 51 the worst; 18 is close to what the eye
    /// can tell from the frames.
    int crf = 18;
    /// x264's speed against size, "ultrafast" to "veryslow"; the quality is the CRF's.
    std::string preset = "medium";
    /// Encoder threads (>= 1). Fixed, not the machine's core count: the bytes depend on it.
    int threads = 2;
    /// The libavcodec encoder, by name.
    std::string encoder = "libx264";
};

class VideoWriter {
public:
    /// Fails, saying so, when libavcodec has no encoder named `encoder`: to be asked before
    /// any work is done.
    static Status check_encoder(const std::string& encoder = VideoSettings{}.encoder);

    /// Opens the encoder and creates the temporary file. Errors are the cause alone, as in
    /// write_file_atomically_cause_only: "cannot create .NAME.mp4.tmp: No such file or
    /// directory".
    static Result<std::unique_ptr<VideoWriter>> open(const VideoSettings& settings);

    /// Removes the temporary unless finish() succeeded.
    ~VideoWriter();
    VideoWriter(const VideoWriter&) = delete;
    VideoWriter& operator=(const VideoWriter&) = delete;

    /// Encodes the next frame, which must be settings.width x settings.height. The encoder
    /// holds some frames back (x264's lookahead); finish() writes them.
    Status write_frame(const Image& image);

    /// Encodes the frames held back, writes the index, closes the file and renames it into
    /// place. Must be called once, after the last write_frame.
    Status finish();

    const std::filesystem::path& path() const;
    /// Frames given to write_frame so far.
    std::uint64_t frames() const;
    /// The finished file's size (unit: bytes); 0 before finish().
    std::uint64_t bytes() const;

private:
    struct Impl;
    explicit VideoWriter(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace gust::render
