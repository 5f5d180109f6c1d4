// `gust compare` as a real process: exit 0 within tolerance, 1 not, 2 unreadable or mismatched.
#include <catch2/catch.hpp>

#include <fstream>

#include "tests/golden/golden_support.h"

namespace {

using namespace gust;
using namespace gust::test;

render::Image filled(int w, int h, std::uint8_t v) {
    render::Image im;
    im.width = w;
    im.height = h;
    im.rgba.assign(im.byte_size(), v);
    for (std::size_t i = 3; i < im.rgba.size(); i += 4)
        im.rgba[i] = 255;
    return im;
}

fs::path scratch(const std::string& name) {
    const fs::path dir = fs::path(GUST_GOLDEN_OUT_DIR) / "scratch" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

fs::path write(const fs::path& path, const render::Image& image) {
    const render::Status s = render::write_png(path, image);
    INFO(s.error());
    REQUIRE(s);
    return path;
}

}  // namespace

TEST_CASE("gust compare exits 0 for frames within tolerance and prints the metrics", "[compare]") {
    const fs::path dir = scratch("compare_ok");
    const auto a = write(dir / "a.png", filled(32, 32, 100));
    const auto b = write(dir / "b.png", filled(32, 32, 102));  // MSE 4: 42.1 dB
    const auto r = run_process({kGust, "compare", a.string(), b.string()});
    INFO(r.output);
    CHECK(r.exit_code == 0);
    CHECK(r.output.find("failing 0 of 1024 px") != std::string::npos);
    CHECK(r.output.find("PSNR 42.11 dB") != std::string::npos);
    CHECK(r.output.find("within tolerance") != std::string::npos);
}

TEST_CASE("gust compare exits 1 beyond tolerance and writes the diff and the report", "[compare]") {
    const fs::path dir = scratch("compare_fail");
    const auto a = write(dir / "a.png", filled(32, 32, 100));
    const auto b = write(dir / "b.png", filled(32, 32, 110));
    const auto r =
        run_process({kGust, "compare", a.string(), b.string(), "--diff",
                     (dir / "diff.png").string(), "--report", (dir / "report.json").string()});
    INFO(r.output);
    CHECK(r.exit_code == 1);
    CHECK(r.output.find("NOT within tolerance: failing fraction 1 > 0.001") != std::string::npos);
    const render::Image diff = load_png(dir / "diff.png");
    CHECK(diff.pixel(0, 0) == render::rgba8(255, 0, 0));
    CHECK(read_text((dir / "report.json").string()).find("\"passed\": false") != std::string::npos);
}

TEST_CASE("gust compare limits can be loosened and tightened from the command line", "[compare]") {
    const fs::path dir = scratch("compare_limits");
    const auto a = write(dir / "a.png", filled(32, 32, 100));
    const auto b = write(dir / "b.png", filled(32, 32, 110));
    CHECK(run_process(
              {kGust, "compare", a.string(), b.string(), "--tolerance", "10", "--min-psnr", "20"})
              .exit_code == 0);
    CHECK(run_process({kGust, "compare", a.string(), a.string(), "--min-psnr", "1e9"}).exit_code ==
          0);  // equal images: infinite PSNR
    CHECK(run_process({kGust, "compare", a.string(), b.string(), "--tolerance", "300"}).exit_code ==
          2);
}

TEST_CASE("gust compare exits 2 on an unreadable file or images of different sizes", "[compare]") {
    const fs::path dir = scratch("compare_bad");
    const auto a = write(dir / "a.png", filled(32, 32, 100));
    const auto wide = write(dir / "wide.png", filled(33, 32, 100));
    std::ofstream(dir / "text.png") << "not a png";

    const auto missing = run_process({kGust, "compare", a.string(), (dir / "nope.png").string()});
    CHECK(missing.exit_code == 2);
    CHECK(missing.output.find("nope.png: error:") != std::string::npos);
    const auto text = run_process({kGust, "compare", (dir / "text.png").string(), a.string()});
    CHECK(text.exit_code == 2);
    const auto sizes = run_process({kGust, "compare", a.string(), wide.string()});
    INFO(sizes.output);
    CHECK(sizes.exit_code == 2);
    CHECK(sizes.output.find("the sizes differ: 32x32 against 33x32") != std::string::npos);
    CHECK(run_process({kGust, "compare", a.string()}).exit_code == 2);
}
