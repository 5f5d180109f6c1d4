// The golden-image comparison: an exact digest (tier A) and a tolerant comparison (tier B).
//
// Tier A is a digest of the decoded pixels: two frames with equal digests are equal pixel for
// pixel. A renderer that is deterministic (llvmpipe on one machine is) reproduces its digest
// exactly, so a golden test on that renderer can demand equality.
//
// Tier B is for another renderer, or a new digest on the same one. It tolerates what differs
// between correct rasterisers (rounding of a blend, an edge one pixel over) and nothing more:
//
//   match(p, R)   pixel p of one image matches image R when some pixel q of R at most
//                 search_radius pixels away (Chebyshev distance: the 3x3 block for radius 1)
//                 has |p_c - q_c| <= channel_tolerance in every channel c of R, G, B, A;
//   error(p, R)   the smallest, over those q, of max_c |p_c - q_c| (unit: 1/255);
//   failing       a position fails when the actual pixel does not match the expected image or
//                 the expected pixel does not match the actual image. Both directions: a
//                 one-pixel spark missing from the actual frame is found by the expected
//                 pixel's search, which a one-way search would miss;
//   passed        failing / pixels <= max_failing_fraction, every error <= max_error, and the
//                 PSNR of the plain pixel-by-pixel difference over R, G, B is >= min_psnr_db.
//
//   PSNR = 10 log10(255^2 / MSE), MSE the mean of (a_c - e_c)^2 over the pixels and the three
//   colour channels; infinite for equal images.
//
// Rejected alternative: SSIM. It is insensitive to a uniform shift of a few levels, which is
// exactly the colour-shift control (issue 5) that must fail, and its threshold has no unit one can
// reason about; per-channel levels with a one-pixel search have both.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/render/image.h"
#include "engine/render/result.h"

namespace gust::render {

struct CompareSettings {
    /// A pixel matches a neighbour whose every channel is within this (unit: 1/255).
    int channel_tolerance = 5;
    /// How far the matching neighbour may be (unit: px, Chebyshev distance).
    int search_radius = 1;
    /// Largest fraction of pixel positions allowed to fail, in [0, 1].
    double max_failing_fraction = 0.001;
    /// Largest allowed error of any pixel (unit: 1/255).
    int max_error = 64;
    /// Smallest allowed PSNR of the plain difference over R, G, B (unit: dB).
    double min_psnr_db = 40.0;
};

struct CompareResult {
    int width = 0;
    int height = 0;
    std::size_t pixels = 0;
    /// Positions where either image has no matching pixel in the other (see above).
    std::size_t failing_pixels = 0;
    double failing_fraction = 0.0;
    /// The largest error(p, R) over both directions (unit: 1/255); 0 for equal images.
    int max_error = 0;
    /// Positions whose plain pixel-by-pixel difference is not zero.
    std::size_t differing_pixels = 0;
    /// Mean squared difference over R, G, B (unit: (1/255)^2) and its PSNR (dB; +inf if 0).
    double mse = 0.0;
    double psnr_db = 0.0;
    /// Digests (pixel_digest) of the two images.
    std::uint64_t actual_digest = 0;
    std::uint64_t expected_digest = 0;
    /// Every limit of CompareSettings that was broken, as "failing fraction 0.0123 > 0.001".
    std::vector<std::string> violations;

    bool passed() const { return violations.empty(); }
};

/// The tier A digest: FNV-1a 64 over the width and height (as 32-bit little-endian integers)
/// and the RGBA bytes, rows top first.
std::uint64_t pixel_digest(const Image& image);

/// "0x" and 16 lower-case hex digits.
std::string digest_hex(std::uint64_t digest);

/// Compares `actual` with `expected` (the reference). Fails, with a message, when the sizes
/// differ or an image is empty or inconsistent (rgba.size() != width * height * 4).
Result<CompareResult> compare_images(const Image& actual, const Image& expected,
                                     const CompareSettings& settings = {});

/// |actual - expected| per colour channel times `amplification`, clamped to 255, opaque: a
/// difference of 1/255 shows at amplification 32. Positions that failed the comparison are drawn
/// with full red so that they can be found even where the difference is small. The images must
/// have the same size.
Image difference_image(const Image& actual, const Image& expected,
                       const CompareSettings& settings = {}, int amplification = 32);

/// The metrics, the limits and the verdict as one JSON object (ending in a newline).
std::string to_json(const CompareResult& result, const CompareSettings& settings);

/// The metrics as one line of text: "failing 12 of 65536 px (0.0183%), max error 9/255, ...".
std::string summary(const CompareResult& result);

}  // namespace gust::render
