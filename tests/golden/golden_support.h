// The golden frames: how they are rendered, where the approved digests are, and what a failing
// comparison leaves behind for a person to look at.
//
// A golden frame is frame 10 of `gust run --demo NAME --size 256x256 --fps 5 --backend egl`: 2 s
// of simulated time (480 steps at dt = 1/240 s), long enough for every demo to have developed,
// rendered by the real executable, so that the golden path and the demo are the same code.
#pragma once

#include <catch2/catch.hpp>

#include <toml++/toml.h>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "engine/render/gl_context.h"
#include "engine/render/image_compare.h"
#include "engine/render/png_io.h"
#include "game/demo_scenes.h"
#include "tests/determinism/approved_file.h"
#include "tests/support/process.h"

namespace gust::test {

namespace fs = std::filesystem;

inline const std::string kGust = GUST_EXE;
inline constexpr int kGoldenSize = 256;  // px, square
inline constexpr int kGoldenFps = 5;
inline constexpr int kGoldenFrame = 10;  // t = 2 s
/// Every demo of `gust run --demo` (game::demo_names()): the scene files and the code-driven
/// fireworks.
inline const std::vector<std::string> kGoldenScenes = [] {
    std::vector<std::string> names;
    for (std::string_view name : game::demo_names())
        names.emplace_back(name);
    return names;
}();
/// Scene files with golden frames that are no demo: assets/looks/, the looks the demos do not
/// use ([render] trail), rendered from the file as `gust run FILE` with the same settings as
/// the demos.
inline const std::map<std::string, std::string> kGoldenLooks = {
    {"sparks", GUST_SOURCE_DIR "/assets/looks/sparks.toml"},
};
inline const fs::path kGoldenDir = GUST_GOLDEN_DIR;
inline const std::string kDigestFile = GUST_GOLDEN_DIR "/approved_digests.toml";

inline fs::path golden_png(const std::string& scene) {
    return kGoldenDir / (scene + ".png");
}

/// GL_RENDERER and GL_VERSION of the context `gust run --backend egl` gets in this environment.
struct RendererInfo {
    std::string renderer;
    std::string version;
};

inline const RendererInfo& renderer_info() {
    static const RendererInfo info = [] {
        render::ContextOptions options;
        options.backends = render::parse_backends("egl").value();
        auto context = render::create_context(options);
        INFO(context.error());
        REQUIRE(context);
        return RendererInfo{context.value()->renderer(), context.value()->version()};
    }();
    return info;
}

/// Renders frames 0 .. frames-1 of the demo (or kGoldenLooks scene) with the golden settings into a
/// fresh directory of the build tree and returns it; the test stops if `gust run` fails.
inline fs::path render_demo(const std::string& scene, int frames, const std::string& tag) {
    const fs::path dir = fs::path(GUST_GOLDEN_OUT_DIR) / "renders" / (scene + "_" + tag);
    fs::remove_all(dir);
    const std::string size = std::to_string(kGoldenSize) + "x" + std::to_string(kGoldenSize);
    std::vector<std::string> argv = {kGust,       "run",
                                     "--demo",    scene,
                                     "--size",    size,
                                     "--fps",     std::to_string(kGoldenFps),
                                     "--frames",  std::to_string(frames),
                                     "--backend", "egl",
                                     "--out",     dir.string(),
                                     "--quiet"};
    if (const auto look = kGoldenLooks.find(scene); look != kGoldenLooks.end()) {
        argv.erase(argv.begin() + 2, argv.begin() + 4);
        argv.insert(argv.begin() + 2, look->second);
    }
    const ProcessResult r = run_process(argv);
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    return dir;
}

inline fs::path frame_path(const fs::path& dir, int frame) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", frame);
    return dir / name;
}

inline render::Image load_png(const fs::path& path) {
    auto image = render::read_png(path);
    INFO(image.error());
    REQUIRE(image);
    return std::move(image).value();
}

// --- Approved digests (tests/golden/approved_digests.toml) ---------------------------------

struct ApprovedDigest {
    std::string digest;  // digest_hex of the decoded pixels
    std::string gl_renderer;
    std::string gl_version;
};

using DigestTable = std::map<std::string, std::vector<ApprovedDigest>>;

inline DigestTable parse_digests(const std::string& text) {
    DigestTable table;
    const toml::table root = toml::parse(text, kDigestFile);
    for (const auto& [scene, value] : root) {
        const toml::array* entries = value.as_array();
        if (entries == nullptr)
            continue;
        for (const toml::node& entry : *entries) {
            const toml::table* t = entry.as_table();
            if (t == nullptr)
                continue;
            table[std::string(scene.str())].push_back({(*t)["digest"].value_or(std::string()),
                                                       (*t)["gl_renderer"].value_or(std::string()),
                                                       (*t)["gl_version"].value_or(std::string())});
        }
    }
    return table;
}

inline std::string toml_string(const std::string& s) {
    std::string out = "\"";
    for (const char c : s) {
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
            char esc[8];
            std::snprintf(esc, sizeof esc, "\\u%04x", unsigned(static_cast<unsigned char>(c)));
            out += esc;
        } else {
            out += c;
        }
    }
    return out + "\"";
}

inline std::string format_digests(const DigestTable& table) {
    std::string text =
        "# Tier A: digests (FNV-1a over width, height and RGBA pixels; "
        "gust::render::pixel_digest)\n"
        "# of the golden frames tests/golden/NAME.png, each with the GL_RENDERER and GL_VERSION\n"
        "# that produced it. A frame whose digest is listed passes exactly; a renderer listed "
        "here\n"
        "# must reproduce one of its digests. Rewritten by UPDATE_GOLDENS=1 (tests/README.md).\n";
    for (const auto& [scene, entries] : table) {
        for (const ApprovedDigest& e : entries) {
            text += "\n[[" + scene + "]]\ndigest = " + toml_string(e.digest) +
                    "\ngl_renderer = " + toml_string(e.gl_renderer) +
                    "\ngl_version = " + toml_string(e.gl_version) + "\n";
        }
    }
    return text;
}

// --- What a failure leaves behind ---------------------------------------------------------

inline std::string json_string(const std::string& s) {
    return toml_string(s);  // the same escapes are valid JSON
}

/// Writes actual.png, expected.png, diff.png (amplified difference, failing pixels red) and
/// report.json into the build tree's golden/failures/NAME/ and returns a line saying where.
inline std::string write_failure_artifacts(const std::string& name, const render::Image& actual,
                                           const render::Image& expected,
                                           const std::string& extra_json) {
    const fs::path dir = fs::path(GUST_GOLDEN_OUT_DIR) / "failures" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::string problems;
    auto keep = [&](const render::Status& s) {
        if (!s)
            problems += " (" + s.error() + ")";
    };
    keep(render::write_png(dir / "actual.png", actual));
    keep(render::write_png(dir / "expected.png", expected));
    std::string comparison = "null";
    const render::CompareSettings settings;
    if (auto r = render::compare_images(actual, expected, settings)) {
        keep(render::write_png(dir / "diff.png",
                               render::difference_image(actual, expected, settings)));
        comparison = render::to_json(r.value(), settings);
        comparison.pop_back();  // the newline
    }
    const RendererInfo& info = renderer_info();
    const std::string report = "{\n\"test\": " + json_string(name) +
                               ",\n\"gl_renderer\": " + json_string(info.renderer) +
                               ",\n\"gl_version\": " + json_string(info.version) + ",\n" +
                               extra_json + "\"comparison\": " + comparison + "\n}\n";
    const std::vector<std::uint8_t> bytes(report.begin(), report.end());
    keep(render::write_file_atomically(dir / "report.json", bytes));
    return "wrote actual.png, expected.png, diff.png and report.json to " + dir.string() + problems;
}

}  // namespace gust::test
