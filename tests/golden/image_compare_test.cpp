// gust::render::compare_images on small synthetic images: each limit of tier B at its edge.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/render/image_compare.h"

namespace {

using namespace gust::render;

Image filled(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    Image im;
    im.width = w;
    im.height = h;
    im.rgba.resize(im.byte_size());
    for (std::size_t i = 0; i < im.rgba.size(); i += 4) {
        im.rgba[i] = r;
        im.rgba[i + 1] = g;
        im.rgba[i + 2] = b;
        im.rgba[i + 3] = 255;
    }
    return im;
}

void set(Image& im, int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    std::uint8_t* p = &im.rgba[(std::size_t(y) * std::size_t(im.width) + std::size_t(x)) * 4];
    p[0] = r, p[1] = g, p[2] = b;
}

CompareResult compared(const Image& a, const Image& e) {
    auto r = compare_images(a, e);
    INFO(r.error());
    REQUIRE(r);
    return r.value();
}

}  // namespace

TEST_CASE("identical images pass with infinite PSNR and equal digests", "[compare]") {
    const Image a = filled(40, 30, 10, 20, 30);
    const CompareResult r = compared(a, a);
    CHECK(r.passed());
    CHECK(r.failing_pixels == 0);
    CHECK(r.differing_pixels == 0);
    CHECK(r.max_error == 0);
    CHECK(std::isinf(r.psnr_db));
    CHECK(r.actual_digest == r.expected_digest);
}

TEST_CASE("the digest sees one changed byte and the image size", "[compare]") {
    Image a = filled(8, 8, 0, 0, 0);
    const std::uint64_t d = pixel_digest(a);
    a.rgba[100] = 1;
    CHECK(pixel_digest(a) != d);
    // The same bytes as 16x4 instead of 8x8.
    Image b = filled(8, 8, 0, 0, 0);
    b.width = 16;
    b.height = 4;
    CHECK(pixel_digest(b) != d);
    CHECK(digest_hex(0x0123456789abcdefULL) == "0x0123456789abcdef");
}

TEST_CASE("a difference of 5/255 in every pixel is within tolerance and one of 6/255 is not",
          "[compare]") {
    const Image e = filled(64, 64, 100, 100, 100);
    const CompareResult five = compared(filled(64, 64, 105, 95, 100), e);
    CHECK(five.failing_pixels == 0);
    CHECK(five.max_error == 5);
    // Everywhere 5/255 off is MSE (25 + 25 + 0) / 3: 35.9 dB, below the PSNR limit.
    REQUIRE(five.violations.size() == 1);
    CHECK(five.violations[0].find("PSNR") == 0);
    const CompareResult r = compared(filled(64, 64, 106, 100, 100), e);
    CHECK_FALSE(r.passed());
    CHECK(r.failing_pixels == 64 * 64);
    CHECK(r.max_error == 6);
}

TEST_CASE("an edge moved by one pixel passes, by two it fails", "[compare]") {
    // A vertical white bar 8 px wide on black, then the same bar 1 and 2 px to the right.
    auto bar = [](int left) {
        Image im = filled(100, 100, 0, 0, 0);
        for (int y = 0; y < 100; ++y) {
            for (int x = left; x < left + 8; ++x)
                set(im, x, y, 255, 255, 255);
        }
        return im;
    };
    const Image e = bar(40);
    const CompareResult one = compared(bar(41), e);
    CHECK(one.failing_pixels == 0);
    CHECK(one.differing_pixels == 200);
    // PSNR still sees the plain difference: 200 of 10000 px off by 255 is 17 dB.
    CHECK(one.psnr_db == Approx(10 * std::log10(255.0 * 255.0 / (255.0 * 255.0 * 0.02))));
    const CompareResult two = compared(bar(42), e);
    CHECK(two.failing_pixels == 400);
    CHECK_FALSE(two.passed());
}

TEST_CASE("a missing one-pixel spark is found from the expected side", "[compare]") {
    // Actual lacks the spark: every actual pixel has a black neighbour in the expected image,
    // so only the expected pixel's own search finds it.
    Image e = filled(50, 50, 0, 0, 0);
    set(e, 20, 20, 200, 200, 200);
    const CompareResult r = compared(filled(50, 50, 0, 0, 0), e);
    CHECK(r.failing_pixels == 1);
    CHECK(r.max_error == 200);
    CHECK_FALSE(r.passed());
}

TEST_CASE("failing pixels are allowed up to 0.1% and no further", "[compare]") {
    // 100x100: 10 failing pixels are 0.1%; each off by 40/255 (within the 64 limit).
    const Image e = filled(100, 100, 50, 50, 50);
    auto with_spots = [](int n) {
        Image a = filled(100, 100, 50, 50, 50);
        for (int k = 0; k < n; ++k)
            set(a, 5 + 9 * k, 50, 90, 50, 50);
        return a;
    };
    const CompareResult ten = compared(with_spots(10), e);
    CHECK(ten.failing_pixels == 10);
    CHECK(ten.psnr_db > 40.0);
    CHECK(ten.passed());
    const CompareResult eleven = compared(with_spots(11), e);
    CHECK(eleven.failing_pixels == 11);
    CHECK_FALSE(eleven.passed());
    REQUIRE(eleven.violations.size() == 1);
    CHECK(eleven.violations[0].find("failing fraction") == 0);
}

TEST_CASE("one pixel off by more than 64/255 fails however few fail", "[compare]") {
    const Image e = filled(200, 200, 0, 0, 0);
    Image a = e;
    set(a, 100, 100, 64, 0, 0);
    CHECK(compared(a, e).passed());
    set(a, 100, 100, 65, 0, 0);
    const CompareResult r = compared(a, e);
    CHECK(r.failing_fraction < 0.001);
    CHECK(r.max_error == 65);
    REQUIRE(r.violations.size() == 1);
    CHECK(r.violations[0].find("max error") == 0);
}

TEST_CASE("a PSNR below 40 dB fails even when every pixel is within tolerance", "[compare]") {
    // Alternate columns off by 5 and 0: every pixel within 5/255 of itself, MSE = 12.5.
    const Image e = filled(64, 64, 128, 128, 128);
    Image a = e;
    for (int y = 0; y < 64; ++y) {
        for (int x = 0; x < 64; x += 2)
            set(a, x, y, 133, 133, 133);
    }
    const CompareResult r = compared(a, e);
    CHECK(r.failing_pixels == 0);
    CHECK(r.mse == Approx(12.5));
    CHECK(r.psnr_db == Approx(10 * std::log10(255.0 * 255.0 / 12.5)));
    CHECK_FALSE(r.passed());
    REQUIRE(r.violations.size() == 1);
    CHECK(r.violations[0].find("PSNR") == 0);
}

TEST_CASE("images of different sizes or with truncated pixels are not compared", "[compare]") {
    CHECK_FALSE(compare_images(filled(10, 10, 0, 0, 0), filled(10, 11, 0, 0, 0)));
    Image broken = filled(10, 10, 0, 0, 0);
    broken.rgba.pop_back();
    const auto r = compare_images(broken, filled(10, 10, 0, 0, 0));
    REQUIRE_FALSE(r);
    CHECK(r.error().find("truncated") != std::string::npos);
}

TEST_CASE("the difference image amplifies small differences and marks failing pixels red",
          "[compare]") {
    const Image e = filled(10, 10, 100, 100, 100);
    Image a = e;
    set(a, 1, 1, 102, 100, 100);  // within tolerance: 2 * 32 = 64 in red
    set(a, 5, 5, 200, 100, 100);  // failing
    const Image d = difference_image(a, e);
    CHECK(d.pixel(0, 0) == rgba8(0, 0, 0));
    CHECK(d.pixel(1, 1) == rgba8(64, 0, 0));
    CHECK(d.pixel(5, 5) == rgba8(255, 0, 0));
    CHECK(d.pixel(4, 4) == rgba8(0, 0, 0));  // a neighbour: each side finds a match there
}

TEST_CASE("the JSON report carries the verdict and the limits", "[compare]") {
    const Image e = filled(10, 10, 0, 0, 0);
    const std::string j = to_json(compared(filled(10, 10, 9, 0, 0), e), CompareSettings{});
    CHECK(j.find("\"passed\": false") != std::string::npos);
    CHECK(j.find("\"failing_pixels\": 100") != std::string::npos);
    CHECK(j.find("\"channel_tolerance\": 5") != std::string::npos);
    CHECK(j.find("\"violations\": [\"failing fraction") != std::string::npos);
    CHECK(to_json(compared(e, e), CompareSettings{}).find("\"psnr_db\": null") !=
          std::string::npos);
}
