#include "engine/render/png_io.h"

#include <libdeflate.h>
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include <sys/resource.h>

#include <csignal>
#include <cstdio>
#include <fstream>

#include "engine/core/hash.h"
#include "render_fixture.h"

using namespace gust;
using namespace gust::render;
using gust::render::test::TempDir;

namespace {

Image noise_image(int width, int height, std::uint64_t seed) {
    Image image;
    image.width = width;
    image.height = height;
    image.rgba.resize(image.byte_size());
    for (std::size_t i = 0; i < image.rgba.size(); ++i) {
        image.rgba[i] = std::uint8_t(counter_hash(seed, 0, i, 0));
    }
    return image;
}

std::size_t files_in(const std::filesystem::path& dir) {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) {
        ++n;
    }
    return n;
}

}  // namespace

TEST_CASE("a PNG written and read back equals the image, alpha included", "[png]") {
    TempDir dir("png_round_trip");
    for (auto [w, h] : {std::pair{1, 1}, std::pair{37, 23}, std::pair{256, 3}}) {
        const Image image = noise_image(w, h, std::uint64_t(w * 1000 + h));
        const auto path = dir.path() / "image.png";
        const Status written = write_png(path, image);
        INFO(written.error());
        REQUIRE(written);
        auto read = read_png(path);
        INFO(read.error());
        REQUIRE(read);
        CHECK(read.value() == image);
    }
    CHECK(files_in(dir.path()) == 1);  // no temporary left beside it
}

TEST_CASE("encoded PNGs are strictly valid: chunk CRCs, zlib checksum, sizes", "[png]") {
    // stb_image checks neither chunk CRCs nor the zlib Adler-32, so the round trip alone would
    // not catch a broken stream; stricter readers would reject it.
    const Image image = noise_image(21, 13, 3);
    auto png = encode_png(image);
    REQUIRE(png);
    const auto bytes = png->bytes();
    const unsigned char signature[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    REQUIRE(bytes.size() > 8);
    CHECK(std::equal(signature, signature + 8, bytes.begin()));
    auto be32 = [&](std::size_t at) {
        return std::uint32_t(bytes[at]) << 24 | std::uint32_t(bytes[at + 1]) << 16 |
               std::uint32_t(bytes[at + 2]) << 8 | std::uint32_t(bytes[at + 3]);
    };
    std::vector<std::uint8_t> idat;
    std::vector<std::string> chunks;
    std::size_t at = 8;
    while (at + 12 <= bytes.size()) {
        const std::uint32_t length = be32(at);
        REQUIRE(at + 12 + length <= bytes.size());
        const std::string type(reinterpret_cast<const char*>(&bytes[at + 4]), 4);
        chunks.push_back(type);
        const std::uint32_t crc = be32(at + 8 + length);
        INFO("chunk " << type);
        CHECK(libdeflate_crc32(0, &bytes[at + 4], length + 4) == crc);
        if (type == "IHDR") {
            CHECK(be32(at + 8) == 21u);
            CHECK(be32(at + 12) == 13u);
            CHECK(bytes[at + 16] == 8);  // bit depth
            CHECK(bytes[at + 17] == 6);  // RGBA
        } else if (type == "IDAT") {
            idat.insert(idat.end(), &bytes[at + 8], &bytes[at + 8 + length]);
        }
        at += 12 + length;
    }
    CHECK(at == bytes.size());
    REQUIRE(chunks.size() >= 3);
    CHECK(chunks.front() == "IHDR");
    CHECK(chunks.back() == "IEND");
    // One filter byte and 4 bytes per pixel on every row; libdeflate checks the Adler-32.
    std::vector<std::uint8_t> raw(13 * (1 + 21 * 4));
    libdeflate_decompressor* d = libdeflate_alloc_decompressor();
    std::size_t raw_size = 0;
    const libdeflate_result result =
        libdeflate_zlib_decompress(d, idat.data(), idat.size(), raw.data(), raw.size(), &raw_size);
    libdeflate_free_decompressor(d);
    CHECK(result == LIBDEFLATE_SUCCESS);
    CHECK(raw_size == raw.size());
}

TEST_CASE("a rendered frame survives the PNG round trip", "[png]") {
    test::RenderFixture f;
    FrameSettings s;
    s.width = 120;
    s.height = 80;
    const float positions[] = {0.0f, 1.0f, 0.0f, 0.5f, 1.5f, 0.0f};
    const Rgba8 colour = rgba8(255, 160, 40);
    const float size = 0.6f;
    const Image frame = f.render(s, [&](Renderer& r) {
        r.draw_plane({});
        r.draw_particles({.positions = positions, .colours = {&colour, 1}, .sizes = {&size, 1}});
    });
    TempDir dir("png_frame");
    REQUIRE(write_png(dir.path() / "frame.png", frame));
    auto read = read_png(dir.path() / "frame.png");
    REQUIRE(read);
    CHECK(read.value() == frame);
}

TEST_CASE("reading a missing or corrupt PNG gives an error naming the file", "[png]") {
    auto missing = read_png("/nonexistent/gust/frame.png");
    REQUIRE_FALSE(missing);
    CHECK_THAT(missing.error(), Catch::StartsWith("/nonexistent/gust/frame.png: error: "));
    TempDir dir("png_corrupt");
    const auto path = dir.path() / "bad.png";
    std::ofstream(path) << "not a png at all";
    auto corrupt = read_png(path);
    REQUIRE_FALSE(corrupt);
    CHECK_THAT(corrupt.error(), Catch::StartsWith(path.string() + ": error: not a readable PNG"));
}

TEST_CASE("a PNG whose chunk lengths lie or whose size is beyond any frame is refused unread",
          "[png]") {
    // Found by tests/fuzz's fuzz_png: stb_image trusts a chunk's length, and a 144-byte file
    // whose second IDAT claimed 1.4e9 bytes made it reserve 2 GiB.
    TempDir dir("png_lengths");
    const Result<PngBytes> encoded = encode_png(noise_image(3, 2, 7));
    REQUIRE(encoded);
    const std::vector<unsigned char> good(encoded->bytes().begin(), encoded->bytes().end());
    auto read_bytes = [&](const std::vector<unsigned char>& bytes) {
        const auto path = dir.path() / "lying.png";
        std::ofstream(path, std::ios::binary)
            .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
        return read_png(path);
    };
    REQUIRE(read_bytes(good));
    // The chunk after the 8-byte signature and the 25-byte IHDR is the IDAT.
    std::vector<unsigned char> lying = good;
    REQUIRE(std::string(lying.begin() + 37, lying.begin() + 41) == "IDAT");
    lying[33] = 0x52, lying[34] = 0x44, lying[35] = 0x2a, lying[36] = 0x49;  // 1 380 198 985
    const auto refused = read_bytes(lying);
    REQUIRE_FALSE(refused);
    CHECK_THAT(refused.error(),
               Catch::Contains("not a readable PNG (chunk 'IDAT' at byte 33 claims 1380198985 "
                               "bytes, more than the file holds)"));
    std::vector<unsigned char> empty = good;  // the IDAT's length 0, its data left behind
    empty[33] = empty[34] = empty[35] = empty[36] = 0;
    const auto no_data = read_bytes(empty);
    REQUIRE_FALSE(no_data);
    CHECK_THAT(no_data.error(), Catch::Contains("an empty IDAT chunk at byte 33"));
    std::vector<unsigned char> huge = good;  // IHDR width 16385
    huge[16] = 0, huge[17] = 0, huge[18] = 0x40, huge[19] = 0x01;
    const auto too_wide = read_bytes(huge);
    REQUIRE_FALSE(too_wide);
    CHECK_THAT(too_wide.error(), Catch::Contains("16385x2 is larger than 16384 on a side"));
}

TEST_CASE("writing where no file can be made fails with the path, and leaves nothing", "[png]") {
    TempDir dir("png_unwritable");
    const Image image = noise_image(4, 4, 1);
    const auto missing = dir.path() / "missing" / "a.png";
    const Status no_dir = write_png(missing, image);
    REQUIRE_FALSE(no_dir);
    CHECK(no_dir.error() ==
          missing.string() + ": error: cannot create .a.png.tmp: No such file or directory");
    // A directory where the file should go: the temporary is written, the rename fails.
    const auto taken_path = dir.path() / "taken.png";
    std::filesystem::create_directory(taken_path);
    const Status taken = write_png(taken_path, image);
    REQUIRE_FALSE(taken);
    CHECK(taken.error() ==
          taken_path.string() + ": error: cannot rename .taken.png.tmp to it: Is a directory");
    CHECK(files_in(dir.path()) == 1);
    const Status empty = write_png(dir.path() / "empty.png", Image{});
    REQUIRE_FALSE(empty);
    CHECK_THAT(empty.error(), Catch::Contains("cannot encode a 0x0 image"));
}

TEST_CASE("a write cut short fails with the cause and leaves no file, not half of one", "[png]") {
    // A file size limit makes write() write part of the bytes, and the next call fail (EFBIG):
    // a real short write, even as root. SIGXFSZ would kill the process instead; ignore it.
    TempDir dir("png_short_write");
    const Image image = noise_image(64, 64, 5);  // 16 kB of noise: about as large encoded
    rlimit saved = {};
    REQUIRE(getrlimit(RLIMIT_FSIZE, &saved) == 0);
    const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
    rlimit small = saved;
    small.rlim_cur = 4096;
    REQUIRE(setrlimit(RLIMIT_FSIZE, &small) == 0);
    const auto path = dir.path() / "cut.png";
    const Status cut = write_png(path, image);
    setrlimit(RLIMIT_FSIZE, &saved);
    std::signal(SIGXFSZ, old_handler);
    REQUIRE_FALSE(cut);
    CHECK(cut.error() == path.string() + ": error: cannot write: File too large");
    CHECK(files_in(dir.path()) == 0);
}
