#include "engine/render/video_writer.h"

#include <cassert>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <system_error>
#include <vector>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/dict.h>
#include <libavutil/error.h>
#include <libavutil/log.h>
#include <libswscale/swscale.h>
}

namespace gust::render {

namespace {

std::string av_error(int code) {
    char text[AV_ERROR_MAX_STRING_SIZE] = {};
    av_make_error_string(text, sizeof text, code);
    return text;
}

std::string libavcodec_version() {
    const unsigned v = avcodec_version();
    return std::to_string(v >> 16) + "." + std::to_string((v >> 8) & 0xff) + "." +
           std::to_string(v & 0xff);
}

}  // namespace

struct VideoWriter::Impl {
    VideoSettings settings;
    std::filesystem::path temp;
    std::string temp_name;
    bool created = false;   // the temporary exists, and is ours to remove
    bool finished = false;  // renamed into place
    AVCodecContext* codec = nullptr;
    AVFormatContext* format = nullptr;
    AVStream* stream = nullptr;
    SwsContext* scale = nullptr;
    AVFrame* frame = nullptr;
    AVPacket* packet = nullptr;
    std::vector<std::uint8_t> over_black;  // a frame with alpha, composited over black
    std::uint64_t frames = 0;
    std::uint64_t bytes = 0;

    ~Impl();
    /// Writes the packets the encoder has ready into the file.
    Status drain();
};

VideoWriter::Impl::~Impl() {
    if (format != nullptr) {
        avio_closep(&format->pb);
        avformat_free_context(format);
    }
    avcodec_free_context(&codec);
    sws_freeContext(scale);
    av_frame_free(&frame);
    av_packet_free(&packet);
    if (created && !finished) {
        std::error_code ignored;
        std::filesystem::remove(temp, ignored);
    }
}

Status VideoWriter::Impl::drain() {
    for (;;) {
        int r = avcodec_receive_packet(codec, packet);
        if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) {
            return {};
        }
        if (r < 0) {
            return Status::failure("cannot encode: " + av_error(r));
        }
        av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
        packet->stream_index = stream->index;
        // Takes the packet's data, and leaves it blank for the next one.
        r = av_interleaved_write_frame(format, packet);
        if (r < 0) {
            return Status::failure("cannot write: " + av_error(r));
        }
    }
}

Status VideoWriter::check_encoder(const std::string& encoder) {
    const AVCodec* codec = avcodec_find_encoder_by_name(encoder.c_str());
    if (codec == nullptr) {
        return Status::failure("no H.264 encoder: this libavcodec (" + libavcodec_version() +
                               ") has no '" + encoder +
                               "' (Debian's libavcodec is built with libx264)");
    }
    if (codec->id != AV_CODEC_ID_H264) {
        return Status::failure("'" + encoder + "' is not an H.264 encoder");
    }
    return {};
}

Result<std::unique_ptr<VideoWriter>> VideoWriter::open(const VideoSettings& settings) {
    using Made = Result<std::unique_ptr<VideoWriter>>;
    if (Status s = check_encoder(settings.encoder); !s) {
        return Made::failure(s.error());
    }
    if (settings.width < 2 || settings.height < 2 || settings.width % 2 != 0 ||
        settings.height % 2 != 0) {
        return Made::failure("yuv420p needs an even width and height, not " +
                             std::to_string(settings.width) + "x" +
                             std::to_string(settings.height));
    }
    assert(settings.fps_num >= 1 && settings.fps_den >= 1 && "VideoSettings::fps_* must be >= 1");
    assert(settings.threads >= 1 && "VideoSettings::threads must be >= 1");
    // libav logs to stderr, process-wide, from every encoder it opens: x264's banner and its
    // statistics at the end would be mixed into gust's own output. Errors still show.
    av_log_set_level(AV_LOG_ERROR);

    auto impl = std::make_unique<Impl>();
    Impl& v = *impl;
    v.settings = settings;
    // Appended piecewise, as write_file_atomically does (GCC 12's false -Wrestrict).
    std::string temp_name = ".";
    temp_name += settings.path.filename().string();
    temp_name += ".tmp";
    v.temp = settings.path.parent_path() / temp_name;
    v.temp_name = std::move(temp_name);

    const AVCodec* encoder = avcodec_find_encoder_by_name(settings.encoder.c_str());
    v.codec = avcodec_alloc_context3(encoder);
    v.frame = av_frame_alloc();
    v.packet = av_packet_alloc();
    if (v.codec == nullptr || v.frame == nullptr || v.packet == nullptr) {
        return Made::failure("out of memory");
    }
    AVCodecContext& c = *v.codec;
    c.width = settings.width;
    c.height = settings.height;
    c.pix_fmt = AV_PIX_FMT_YUV420P;
    c.time_base = AVRational{settings.fps_den, settings.fps_num};
    c.framerate = AVRational{settings.fps_num, settings.fps_den};
    c.sample_aspect_ratio = AVRational{1, 1};
    c.thread_count = settings.threads;
    c.color_range = AVCOL_RANGE_MPEG;
    c.colorspace = AVCOL_SPC_BT709;
    c.color_primaries = AVCOL_PRI_BT709;
    c.color_trc = AVCOL_TRC_BT709;

    int r = avformat_alloc_output_context2(&v.format, nullptr, "mp4", v.temp.c_str());
    if (r < 0 || v.format == nullptr) {
        return Made::failure("cannot set up the MP4 muxer: " + av_error(r));
    }
    if ((v.format->oformat->flags & AVFMT_GLOBALHEADER) != 0) {
        c.flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    }
    AVDictionary* options = nullptr;
    av_dict_set(&options, "preset", settings.preset.c_str(), 0);
    av_dict_set(&options, "crf", std::to_string(settings.crf).c_str(), 0);
    r = avcodec_open2(v.codec, encoder, &options);
    // What the encoder did not take is left in `options`: without its preset and CRF the
    // file would be neither the quality asked for nor reproducible.
    const bool ignored_options = av_dict_count(options) > 0;
    av_dict_free(&options);
    if (r < 0) {
        return Made::failure("cannot open the encoder " + settings.encoder + ": " + av_error(r));
    }
    if (ignored_options) {
        return Made::failure("the encoder " + settings.encoder +
                             " takes no 'preset' and 'crf' options");
    }

    v.stream = avformat_new_stream(v.format, nullptr);
    if (v.stream == nullptr) {
        return Made::failure("out of memory");
    }
    r = avcodec_parameters_from_context(v.stream->codecpar, v.codec);
    if (r < 0) {
        return Made::failure("cannot set up the video stream: " + av_error(r));
    }
    v.stream->time_base = c.time_base;
    v.stream->avg_frame_rate = c.framerate;

    v.frame->format = AV_PIX_FMT_YUV420P;
    v.frame->width = settings.width;
    v.frame->height = settings.height;
    r = av_frame_get_buffer(v.frame, 0);
    if (r < 0) {
        return Made::failure("cannot allocate a frame: " + av_error(r));
    }
    // Bit-exact: swscale's SIMD paths round differently from CPU to CPU otherwise.
    v.scale =
        sws_getContext(settings.width, settings.height, AV_PIX_FMT_RGBA, settings.width,
                       settings.height, AV_PIX_FMT_YUV420P,
                       SWS_BICUBIC | SWS_ACCURATE_RND | SWS_BITEXACT, nullptr, nullptr, nullptr);
    if (v.scale == nullptr) {
        return Made::failure("cannot set up the RGBA to yuv420p conversion");
    }
    // Full-range RGB in, BT.709 limited-range YUV out, as the stream is tagged.
    const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
    sws_setColorspaceDetails(v.scale, bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16);

    r = avio_open(&v.format->pb, v.temp.c_str(), AVIO_FLAG_WRITE);
    if (r < 0) {
        return Made::failure("cannot create " + v.temp_name + ": " + av_error(r));
    }
    v.created = true;
    // The index first, so that a browser plays the file as it downloads (the muxer moves it
    // in a second pass over the file at the end).
    AVDictionary* muxer_options = nullptr;
    av_dict_set(&muxer_options, "movflags", "+faststart", 0);
    r = avformat_write_header(v.format, &muxer_options);
    av_dict_free(&muxer_options);
    if (r < 0) {
        return Made::failure("cannot write: " + av_error(r));
    }
    return std::unique_ptr<VideoWriter>(new VideoWriter(std::move(impl)));
}

VideoWriter::VideoWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

VideoWriter::~VideoWriter() = default;

Status VideoWriter::write_frame(const Image& image) {
    Impl& v = *impl_;
    assert(!v.finished && "VideoWriter::write_frame after finish");
    if (image.width != v.settings.width || image.height != v.settings.height ||
        image.rgba.size() != image.byte_size()) {
        return Status::failure("a frame of " + std::to_string(image.width) + "x" +
                               std::to_string(image.height) + " for a video of " +
                               std::to_string(v.settings.width) + "x" +
                               std::to_string(v.settings.height));
    }
    const std::uint8_t* rgba = image.rgba.data();
    bool opaque = true;
    for (std::size_t i = 3; i < image.rgba.size() && opaque; i += 4) {
        opaque = image.rgba[i] == 255;
    }
    if (!opaque) {
        v.over_black.resize(image.rgba.size());
        for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
            const unsigned a = image.rgba[i + 3];
            for (std::size_t k = 0; k < 3; ++k) {
                v.over_black[i + k] = std::uint8_t((image.rgba[i + k] * a + 127) / 255);
            }
            v.over_black[i + 3] = 255;
        }
        rgba = v.over_black.data();
    }
    // The encoder may still hold a reference to the last frame's planes; then this gives the
    // frame new ones.
    int r = av_frame_make_writable(v.frame);
    if (r < 0) {
        return Status::failure("cannot allocate a frame: " + av_error(r));
    }
    const int stride = image.width * 4;
    sws_scale(v.scale, &rgba, &stride, 0, image.height, v.frame->data, v.frame->linesize);
    v.frame->pts = std::int64_t(v.frames);
    r = avcodec_send_frame(v.codec, v.frame);
    if (r < 0) {
        return Status::failure("cannot encode: " + av_error(r));
    }
    ++v.frames;
    return v.drain();
}

Status VideoWriter::finish() {
    Impl& v = *impl_;
    assert(!v.finished && "VideoWriter::finish called twice");
    int r = avcodec_send_frame(v.codec, nullptr);  // no more frames: the held-back ones come out
    if (r < 0) {
        return Status::failure("cannot encode: " + av_error(r));
    }
    if (Status s = v.drain(); !s) {
        return s;
    }
    r = av_write_trailer(v.format);
    if (r < 0) {
        return Status::failure("cannot write: " + av_error(r));
    }
    // A write that failed in the buffer's last flush is only in the context's error.
    avio_flush(v.format->pb);
    if (v.format->pb->error < 0) {
        return Status::failure("cannot write: " + av_error(v.format->pb->error));
    }
    r = avio_closep(&v.format->pb);
    if (r < 0) {
        return Status::failure("cannot close: " + av_error(r));
    }
    if (std::rename(v.temp.c_str(), v.settings.path.c_str()) != 0) {
        return Status::failure("cannot rename " + v.temp_name + " to it: " + std::strerror(errno));
    }
    v.finished = true;
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(v.settings.path, ec);
    v.bytes = ec ? 0 : std::uint64_t(size);
    return {};
}

const std::filesystem::path& VideoWriter::path() const {
    return impl_->settings.path;
}

std::uint64_t VideoWriter::frames() const {
    return impl_->frames;
}

std::uint64_t VideoWriter::bytes() const {
    return impl_->bytes;
}

}  // namespace gust::render
