// Reads a video back for the tests: its stream's codec, pixel format, size and frame rate, and
// the luma of every frame, decoded with libavformat and libavcodec (not with gust's own code).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/pixdesc.h>
}

#include "engine/render/image.h"

namespace gust::test {

struct DecodedVideo {
    std::string error;         // empty when the file was read
    std::string codec;         // "h264"
    std::string pixel_format;  // "yuv420p"
    int width = 0;
    int height = 0;
    AVRational frame_rate{0, 1};
    /// Frames as the muxer counted them (the MP4 index).
    std::int64_t indexed_frames = 0;
    /// The luma plane of every decoded frame, width * height bytes each, rows top first.
    std::vector<std::vector<std::uint8_t>> luma;
};

inline DecodedVideo decode_video(const std::filesystem::path& path) {
    DecodedVideo out;
    AVFormatContext* format = nullptr;
    AVCodecContext* codec = nullptr;
    AVPacket* packet = av_packet_alloc();
    AVFrame* frame = av_frame_alloc();
    auto take = [&](AVFrame* f) {
        std::vector<std::uint8_t> plane(std::size_t(f->width) * std::size_t(f->height));
        for (int y = 0; y < f->height; ++y) {
            const std::uint8_t* row = f->data[0] + std::ptrdiff_t(y) * f->linesize[0];
            std::copy(row, row + f->width, plane.begin() + std::ptrdiff_t(y) * f->width);
        }
        out.luma.push_back(std::move(plane));
    };
    auto receive = [&]() {
        while (avcodec_receive_frame(codec, frame) == 0) {
            take(frame);
            av_frame_unref(frame);
        }
    };
    int stream = -1;
    if (avformat_open_input(&format, path.c_str(), nullptr, nullptr) < 0 ||
        avformat_find_stream_info(format, nullptr) < 0) {
        out.error = "cannot open " + path.string();
    } else if ((stream = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0)) < 0) {
        out.error = "no video stream in " + path.string();
    } else {
        const AVStream* s = format->streams[stream];
        const AVCodecParameters* p = s->codecpar;
        out.codec = avcodec_get_name(p->codec_id);
        const char* pixel_format = av_get_pix_fmt_name(AVPixelFormat(p->format));
        out.pixel_format = pixel_format != nullptr ? pixel_format : "";
        out.width = p->width;
        out.height = p->height;
        out.frame_rate = s->avg_frame_rate;
        out.indexed_frames = s->nb_frames;
        const AVCodec* decoder = avcodec_find_decoder(p->codec_id);
        codec = decoder != nullptr ? avcodec_alloc_context3(decoder) : nullptr;
        if (codec == nullptr || avcodec_parameters_to_context(codec, p) < 0 ||
            avcodec_open2(codec, decoder, nullptr) < 0) {
            out.error = "no decoder for " + out.codec;
        } else {
            while (av_read_frame(format, packet) >= 0) {
                if (packet->stream_index == stream && avcodec_send_packet(codec, packet) >= 0)
                    receive();
                av_packet_unref(packet);
            }
            avcodec_send_packet(codec, nullptr);  // the frames the decoder holds back
            receive();
        }
    }
    av_frame_free(&frame);
    av_packet_free(&packet);
    avcodec_free_context(&codec);
    avformat_close_input(&format);
    return out;
}

/// The BT.709 limited-range luma of an RGBA image, as the video's encoder computes it:
/// Y = 16 + 219 (0.2126 R + 0.7152 G + 0.0722 B) / 255.
inline std::vector<double> bt709_luma(const render::Image& image) {
    std::vector<double> luma(std::size_t(image.width) * std::size_t(image.height));
    for (std::size_t i = 0; i < luma.size(); ++i) {
        const std::uint8_t* p = &image.rgba[4 * i];
        luma[i] = 16.0 + 219.0 * (0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]) / 255.0;
    }
    return luma;
}

/// Mean absolute difference between a decoded luma plane and an image's luma (unit: levels of
/// 255).
inline double mean_luma_difference(const std::vector<std::uint8_t>& decoded,
                                   const render::Image& image) {
    const std::vector<double> expected = bt709_luma(image);
    if (decoded.size() != expected.size())
        return 255.0;
    double sum = 0.0;
    for (std::size_t i = 0; i < decoded.size(); ++i)
        sum += std::fabs(double(decoded[i]) - expected[i]);
    return sum / double(decoded.size());
}

}  // namespace gust::test
