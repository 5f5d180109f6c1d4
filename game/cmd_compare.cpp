// `gust compare`: the golden-image comparison of the tests (engine/render/image_compare.h).
//
//   gust compare ACTUAL.png EXPECTED.png [--diff FILE.png] [--report FILE.json]
//                [--tolerance L] [--radius R] [--max-failing F] [--max-error L] [--min-psnr DB]
//
// Prints the metrics on stdout, one line, and the verdict. Exit codes: 0 within tolerance; 1 not
// (or --diff/--report could not be written); 2 an unreadable file, images of different sizes,
// or bad usage.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "engine/render/image_compare.h"
#include "engine/render/png_io.h"
#include "game/commands.h"

namespace gust::game {
namespace {

struct CompareOptions {
    std::string actual;
    std::string expected;
    std::string diff;
    std::string report;
    render::CompareSettings settings;
};

void error(const std::string& message) {
    std::fprintf(stderr, "gust compare: error: %s\n", message.c_str());
}

bool write_text(const std::string& path, const std::string& text) {
    const std::span<const std::uint8_t> bytes(reinterpret_cast<const std::uint8_t*>(text.data()),
                                              text.size());
    const render::Status s = render::write_file_atomically(path, bytes);
    if (!s)
        std::fprintf(stderr, "%s\n", s.error().c_str());
    return s.ok();
}

int compare(const CompareOptions& o) {
    const render::CompareSettings& s = o.settings;
    if (s.channel_tolerance < 0 || s.channel_tolerance > 255 || s.max_error < 0 ||
        s.max_error > 255 || s.search_radius < 0 || s.search_radius > 16 ||
        !(s.max_failing_fraction >= 0.0 && s.max_failing_fraction <= 1.0) ||
        !(s.min_psnr_db == s.min_psnr_db)) {
        error(
            "limits out of range: --tolerance and --max-error in [0, 255], --radius in [0, 16], "
            "--max-failing in [0, 1], --min-psnr a number");
        return kExitBadInput;
    }
    const auto actual = render::read_png(o.actual);
    if (!actual) {
        std::fprintf(stderr, "%s\n", actual.error().c_str());
        return kExitBadInput;
    }
    const auto expected = render::read_png(o.expected);
    if (!expected) {
        std::fprintf(stderr, "%s\n", expected.error().c_str());
        return kExitBadInput;
    }
    const auto result = render::compare_images(actual.value(), expected.value(), s);
    if (!result) {
        error(o.actual + " and " + o.expected + ": " + result.error());
        return kExitBadInput;
    }
    const render::CompareResult& r = result.value();
    std::printf("%s\n", render::summary(r).c_str());
    if (r.passed()) {
        std::printf("within tolerance%s\n",
                    r.actual_digest == r.expected_digest ? " (identical pixels)" : "");
    } else {
        std::string why;
        for (const std::string& v : r.violations)
            why += (why.empty() ? "" : "; ") + v;
        std::printf("NOT within tolerance: %s\n", why.c_str());
    }
    int status = r.passed() ? kExitOk : kExitFailure;
    if (!o.diff.empty()) {
        const render::Image d = render::difference_image(actual.value(), expected.value(), s);
        if (const render::Status w = render::write_png(o.diff, d); !w) {
            std::fprintf(stderr, "%s\n", w.error().c_str());
            status = kExitFailure;
        }
    }
    if (!o.report.empty() && !write_text(o.report, render::to_json(r, s)))
        status = kExitFailure;
    return status;
}

}  // namespace

void register_compare(CLI::App& app, std::function<int()>& run) {
    auto o = std::make_shared<CompareOptions>();
    CLI::App* sub = app.add_subcommand(
        "compare",
        "Compare a frame with a golden one: exit 0 within tolerance, 1 not, 2 bad input");
    sub->add_option("actual", o->actual, "The frame under test (PNG)")->required();
    sub->add_option("expected", o->expected, "The reference frame (PNG)")->required();
    sub->add_option("--diff", o->diff,
                    "Write the amplified difference (x32, failing pixels red) as PNG");
    sub->add_option("--report", o->report, "Write the metrics and the verdict as JSON");
    sub->add_option("--tolerance", o->settings.channel_tolerance,
                    "Per-channel tolerance, in 1/255 (default 5)");
    sub->add_option("--radius", o->settings.search_radius,
                    "How far the matching pixel may be, in px (default 1)");
    sub->add_option("--max-failing", o->settings.max_failing_fraction,
                    "Largest fraction of failing pixels (default 0.001)");
    sub->add_option("--max-error", o->settings.max_error,
                    "Largest error of any pixel, in 1/255 (default 64)");
    sub->add_option("--min-psnr", o->settings.min_psnr_db, "Smallest PSNR in dB (default 40)");
    sub->callback([o, &run] { run = [o] { return compare(*o); }; });
}

}  // namespace gust::game
