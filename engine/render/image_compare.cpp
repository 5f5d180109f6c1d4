#include "engine/render/image_compare.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "engine/core/hash.h"

namespace gust::render {
namespace {

bool consistent(const Image& image) {
    return image.width > 0 && image.height > 0 && image.rgba.size() == image.byte_size();
}

const std::uint8_t* at(const Image& image, int x, int y) {
    return &image.rgba[(std::size_t(y) * std::size_t(image.width) + std::size_t(x)) * 4];
}

int channel_distance(const std::uint8_t* p, const std::uint8_t* q) {
    int d = 0;
    for (int c = 0; c < 4; ++c)
        d = std::max(d, std::abs(int(p[c]) - int(q[c])));
    return d;
}

/// error(p, R) of the header for the pixel of `from` at (x, y) against image `to`.
int neighbourhood_error(const Image& from, const Image& to, int x, int y, int radius) {
    const std::uint8_t* p = at(from, x, y);
    int best = std::numeric_limits<int>::max();
    for (int qy = std::max(0, y - radius); qy <= std::min(to.height - 1, y + radius); ++qy) {
        for (int qx = std::max(0, x - radius); qx <= std::min(to.width - 1, x + radius); ++qx) {
            best = std::min(best, channel_distance(p, at(to, qx, qy)));
            if (best == 0)
                return 0;
        }
    }
    return best;
}

/// Per position: the larger of the two directions' errors.
std::vector<int> position_errors(const Image& actual, const Image& expected, int radius) {
    std::vector<int> errors(std::size_t(actual.width) * std::size_t(actual.height));
    for (int y = 0; y < actual.height; ++y) {
        for (int x = 0; x < actual.width; ++x) {
            const int forward = neighbourhood_error(actual, expected, x, y, radius);
            const int backward = neighbourhood_error(expected, actual, x, y, radius);
            errors[std::size_t(y) * std::size_t(actual.width) + std::size_t(x)] =
                std::max(forward, backward);
        }
    }
    return errors;
}

std::string format(const char* fmt, double a, double b) {
    char text[128];
    std::snprintf(text, sizeof text, fmt, a, b);
    return text;
}

}  // namespace

std::uint64_t pixel_digest(const Image& image) {
    Fnv1a h;
    const std::uint32_t size[2] = {std::uint32_t(image.width), std::uint32_t(image.height)};
    for (std::uint32_t v : size) {
        const std::uint8_t le[4] = {std::uint8_t(v), std::uint8_t(v >> 8), std::uint8_t(v >> 16),
                                    std::uint8_t(v >> 24)};
        h.add_bytes(le, 4);
    }
    h.add_bytes(image.rgba.data(), image.rgba.size());
    return h.value();
}

std::string digest_hex(std::uint64_t digest) {
    char text[24];
    std::snprintf(text, sizeof text, "0x%016llx", static_cast<unsigned long long>(digest));
    return text;
}

Result<CompareResult> compare_images(const Image& actual, const Image& expected,
                                     const CompareSettings& settings) {
    if (!consistent(actual) || !consistent(expected))
        return Result<CompareResult>::failure("an image is empty or its pixel data is truncated");
    if (actual.width != expected.width || actual.height != expected.height) {
        return Result<CompareResult>::failure("the sizes differ: " + std::to_string(actual.width) +
                                              "x" + std::to_string(actual.height) + " against " +
                                              std::to_string(expected.width) + "x" +
                                              std::to_string(expected.height));
    }
    CompareResult r;
    r.width = actual.width;
    r.height = actual.height;
    r.pixels = std::size_t(actual.width) * std::size_t(actual.height);
    r.actual_digest = pixel_digest(actual);
    r.expected_digest = pixel_digest(expected);

    const std::vector<int> errors = position_errors(actual, expected, settings.search_radius);
    for (int e : errors) {
        r.failing_pixels += e > settings.channel_tolerance;
        r.max_error = std::max(r.max_error, e);
    }
    r.failing_fraction = double(r.failing_pixels) / double(r.pixels);

    double sum = 0.0;
    for (std::size_t i = 0; i < r.pixels; ++i) {
        bool differs = false;
        for (int c = 0; c < 4; ++c) {
            const int d = int(actual.rgba[4 * i + c]) - int(expected.rgba[4 * i + c]);
            differs = differs || d != 0;
            if (c < 3)
                sum += double(d) * double(d);
        }
        r.differing_pixels += differs;
    }
    r.mse = sum / (3.0 * double(r.pixels));
    r.psnr_db = r.mse > 0.0 ? 10.0 * std::log10(255.0 * 255.0 / r.mse)
                            : std::numeric_limits<double>::infinity();

    if (r.failing_fraction > settings.max_failing_fraction) {
        r.violations.push_back(format("failing fraction %.6g > %.6g", r.failing_fraction,
                                      settings.max_failing_fraction));
    }
    if (r.max_error > settings.max_error) {
        r.violations.push_back(format("max error %.0f/255 > %.0f/255", double(r.max_error),
                                      double(settings.max_error)));
    }
    if (r.psnr_db < settings.min_psnr_db) {
        r.violations.push_back(format("PSNR %.2f dB < %.2f dB", r.psnr_db, settings.min_psnr_db));
    }
    return r;
}

Image difference_image(const Image& actual, const Image& expected, const CompareSettings& settings,
                       int amplification) {
    assert(consistent(actual) && consistent(expected) && actual.width == expected.width &&
           actual.height == expected.height && "difference_image needs two images of one size");
    const std::vector<int> errors = position_errors(actual, expected, settings.search_radius);
    Image out;
    out.width = actual.width;
    out.height = actual.height;
    out.rgba.resize(out.byte_size());
    for (std::size_t i = 0; i < errors.size(); ++i) {
        std::uint8_t* o = &out.rgba[4 * i];
        if (errors[i] > settings.channel_tolerance) {
            o[0] = 255, o[1] = 0, o[2] = 0;
        } else {
            for (int c = 0; c < 3; ++c) {
                const int d = std::abs(int(actual.rgba[4 * i + c]) - int(expected.rgba[4 * i + c]));
                o[c] = std::uint8_t(std::min(255, d * amplification));
            }
        }
        o[3] = 255;
    }
    return out;
}

std::string to_json(const CompareResult& r, const CompareSettings& s) {
    std::string psnr;
    if (std::isinf(r.psnr_db)) {
        psnr = "null";
    } else {
        char text[32];
        std::snprintf(text, sizeof text, "%.4f", r.psnr_db);
        psnr = text;
    }
    std::string violations;
    for (const std::string& v : r.violations)
        violations += (violations.empty() ? "\"" : ", \"") + v + "\"";
    char json[1536];
    std::snprintf(
        json, sizeof json,
        "{\n  \"passed\": %s,\n  \"width\": %d,\n  \"height\": %d,\n  \"pixels\": %zu,\n"
        "  \"failing_pixels\": %zu,\n  \"failing_fraction\": %.9g,\n  \"max_error\": %d,\n"
        "  \"differing_pixels\": %zu,\n  \"mse\": %.9g,\n  \"psnr_db\": %s,\n"
        "  \"actual_digest\": \"%s\",\n  \"expected_digest\": \"%s\",\n"
        "  \"limits\": {\"channel_tolerance\": %d, \"search_radius\": %d, "
        "\"max_failing_fraction\": %.9g, \"max_error\": %d, \"min_psnr_db\": %.9g},\n"
        "  \"violations\": [%s]\n}\n",
        r.passed() ? "true" : "false", r.width, r.height, r.pixels, r.failing_pixels,
        r.failing_fraction, r.max_error, r.differing_pixels, r.mse, psnr.c_str(),
        digest_hex(r.actual_digest).c_str(), digest_hex(r.expected_digest).c_str(),
        s.channel_tolerance, s.search_radius, s.max_failing_fraction, s.max_error, s.min_psnr_db,
        violations.c_str());
    return json;
}

std::string summary(const CompareResult& r) {
    char text[512];
    std::snprintf(text, sizeof text,
                  "failing %zu of %zu px (%.4f%%), max error %d/255, %zu px differ, PSNR %s dB",
                  r.failing_pixels, r.pixels, 100.0 * r.failing_fraction, r.max_error,
                  r.differing_pixels,
                  std::isinf(r.psnr_db) ? "inf" : format("%.2f", r.psnr_db, 0).c_str());
    return text;
}

}  // namespace gust::render
