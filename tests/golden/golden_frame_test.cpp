// Each demo scene's golden frame: tier A (the digest is one approved for this renderer) and
// tier B (within tolerance of tests/golden/NAME.png), or UPDATE_GOLDENS=1 rewrites both.
#include <catch2/catch.hpp>

#include <algorithm>

#include "tests/golden/golden_support.h"

namespace {

using namespace gust;
using namespace gust::test;

void update_golden(const std::string& scene, const render::Image& actual) {
    const std::string digest = render::digest_hex(render::pixel_digest(actual));
    const RendererInfo& info = renderer_info();
    bool rewrote_png = false;
    rewrite_approved(kDigestFile, [&](const std::string& old) {
        DigestTable table = parse_digests(old);
        std::vector<ApprovedDigest>& entries = table[scene];
        const auto old_golden = render::read_png(golden_png(scene));
        const bool same_pixels =
            old_golden && render::digest_hex(render::pixel_digest(old_golden.value())) == digest;
        if (!same_pixels) {
            // New pixels: every other renderer's digest was of the old frame.
            entries.clear();
            const render::Status s = render::write_png(golden_png(scene), actual);
            INFO(s.error());
            REQUIRE(s);
            rewrote_png = true;
        }
        std::erase_if(entries, [&](const ApprovedDigest& e) {
            return e.gl_renderer == info.renderer && e.gl_version == info.version;
        });
        entries.push_back({digest, info.renderer, info.version});
        return format_digests(table);
    });
    WARN("UPDATE_GOLDENS=1: " << (rewrote_png ? "rewrote " : "kept ") << golden_png(scene).string()
                              << ", approved " << digest << " for " << info.renderer << ", "
                              << info.version);
}

void check_golden(const std::string& scene) {
    const fs::path dir = render_demo(scene, kGoldenFrame + 1, "golden");
    const render::Image actual = load_png(frame_path(dir, kGoldenFrame));
    if (update_goldens()) {
        update_golden(scene, actual);
        return;
    }
    const std::string digest = render::digest_hex(render::pixel_digest(actual));
    const RendererInfo& info = renderer_info();

    const auto golden = render::read_png(golden_png(scene));
    if (!golden)
        FAIL(golden.error()
             << "\nNo golden frame: render it with UPDATE_GOLDENS=1 (tests/README.md).");
    const render::Image& expected = golden.value();
    const std::vector<ApprovedDigest> approved = parse_digests(read_approved(kDigestFile))[scene];
    const std::string golden_digest = render::digest_hex(render::pixel_digest(expected));
    {
        INFO(golden_png(scene).string()
             << " has digest " << golden_digest << ", which " << kDigestFile
             << " does not approve: the PNG and the digests were changed apart. Re-bless with "
                "UPDATE_GOLDENS=1.");
        REQUIRE(std::any_of(approved.begin(), approved.end(),
                            [&](const ApprovedDigest& e) { return e.digest == golden_digest; }));
    }

    const bool tier_a = std::any_of(approved.begin(), approved.end(),
                                    [&](const ApprovedDigest& e) { return e.digest == digest; });
    const bool renderer_known =
        std::any_of(approved.begin(), approved.end(), [&](const ApprovedDigest& e) {
            return e.gl_renderer == info.renderer && e.gl_version == info.version;
        });
    const auto compared = render::compare_images(actual, expected);
    INFO(compared.error());
    REQUIRE(compared);
    const render::CompareResult& r = compared.value();
    const bool passed = r.passed() && (tier_a || !renderer_known);

    std::string approved_json;
    for (const ApprovedDigest& e : approved)
        approved_json += (approved_json.empty() ? "" : ", ") + json_string(e.digest);
    const std::string tier_a_json =
        "\"scene\": " + json_string(scene) + ",\n\"frame\": " + std::to_string(kGoldenFrame) +
        ",\n\"tier_a\": {\"actual_digest\": " + json_string(digest) + ", \"approved\": [" +
        approved_json + "], \"passed\": " + (tier_a ? "true" : "false") + "},\n";
    std::string where;
    if (!passed)
        where = write_failure_artifacts("golden_" + scene, actual, expected, tier_a_json);
    INFO(scene << " frame " << kGoldenFrame << " on " << info.renderer << ", " << info.version
               << "\ntier A: digest " << digest
               << (tier_a           ? " is approved"
                   : renderer_known ? " is NOT one approved for this renderer"
                                    : " is new (no digest approved for this renderer)")
               << "\ntier B: " << render::summary(r)
               << (r.passed() ? " (within tolerance)" : " (NOT within tolerance)") << "\n"
               << where);
    CHECK(passed);
    if (passed && !tier_a) {
        WARN(scene << ": tier B passed on a renderer with no approved digest. To approve this "
                      "one, add to "
                   << kDigestFile << ":\n[[" << scene << "]]\ndigest = " << json_string(digest)
                   << "\ngl_renderer = " << json_string(info.renderer)
                   << "\ngl_version = " << json_string(info.version));
    }
}

}  // namespace

TEST_CASE("the demos with golden frames are every demo, the code-driven fireworks too",
          "[golden]") {
    CHECK(kGoldenScenes.size() == 7);
    for (const char* demo : {"fireworks", "smoke"}) {  // code-driven; textured
        INFO(demo);
        CHECK(std::find(kGoldenScenes.begin(), kGoldenScenes.end(), demo) != kGoldenScenes.end());
    }
}

TEST_CASE("every demo's frame at 2 s matches its golden frame", "[golden]") {
    for (const std::string& scene : kGoldenScenes) {
        DYNAMIC_SECTION(scene) {
            check_golden(scene);
        }
    }
}

TEST_CASE("every look scene's frame at 2 s matches its golden frame", "[golden]") {
    for (const auto& [scene, path] : kGoldenLooks) {
        DYNAMIC_SECTION(scene) {
            check_golden(scene);
        }
    }
}
