// The inputs that reach toml++ 3.3.0's known defects (engine/scene/toml.h, docs/reliability.md
// "toml++ 3.3 defects and gust's remedy"), each through the real loader: a located error, or
// for valid TOML the right value, and never undefined behaviour. They fail without the remedy:
// in every build for the depth and nesting limits and the constant-evaluated classifier; under
// scripts/test-sanitize (UBSan, and a Debug build's asserts) for the others.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

#include "engine/scene/toml.h"
#include "gust/scene_loader.h"

namespace {

using gust::scene::Diagnostic;

/// The first error of a scene that must be rejected.
Diagnostic first_error(std::string_view text) {
    const gust::scene::LoadResult result = gust::scene::parse_scene(text, "defect.toml");
    REQUIRE_FALSE(result);
    REQUIRE_FALSE(result.errors.empty());
    return result.errors.front();
}

void require_error(std::string_view text, std::uint32_t line, std::uint32_t column,
                   std::string_view message) {
    const Diagnostic e = first_error(text);
    INFO(e.to_string());
    CHECK(e.location.line == line);
    CHECK(e.location.column == column);
    CHECK_THAT(e.message, Catch::Contains(std::string(message)));
}

std::string repeated(std::string_view piece, std::size_t n) {
    std::string out;
    out.reserve(piece.size() * n);
    for (std::size_t i = 0; i < n; ++i)
        out += piece;
    return out;
}

/// The whitespace toml++ means by non-ASCII horizontal whitespace (its other cases).
bool is_listed_whitespace(char32_t c) {
    return c == U'\u00A0' || c == U'\u1680' || c == U'\u180E' ||
           (c >= U'\u2000' && c <= U'\u200B') || c == U'\u202F' || c == U'\u205F' ||
           c == U'\u2060' || c == U'\u3000' || c == U'\uFEFF';
}

}  // namespace

// toml++ issues #190 and #295, pull request #305.
TEST_CASE("code points past the whitespace classifier's cases are not whitespace",
          "[scene][toml]") {
    using toml::impl::is_non_ascii_horizontal_whitespace;
    // Evaluated by the compiler: reaching __builtin_unreachable is not a constant expression,
    // so without the remedy this does not compile.
    STATIC_REQUIRE_FALSE(is_non_ascii_horizontal_whitespace(U'\u00A7'));  // §
    STATIC_REQUIRE_FALSE(is_non_ascii_horizontal_whitespace(U'\u032A'));  // \xcc\xaa
    STATIC_REQUIRE_FALSE(is_non_ascii_horizontal_whitespace(U'\u2C6E'));
    STATIC_REQUIRE_FALSE(is_non_ascii_horizontal_whitespace(U'\uFB46'));
    STATIC_REQUIRE(is_non_ascii_horizontal_whitespace(U'\u3000'));
    std::size_t wrong = 0;
    for (char32_t c = 0x80; c <= 0x10FFFF; ++c) {
        if (is_non_ascii_horizontal_whitespace(c) != is_listed_whitespace(c))
            ++wrong;
    }
    CHECK(wrong == 0);
}

TEST_CASE("a scene of the two bytes CC AA is a located syntax error", "[scene][toml]") {
    require_error("\xcc\xaa", 1, 1, "expected keys, tables, whitespace or comments");
    // U+FCFF: what fuzz_scene found without the remedy in 2 to 23 s, minimised.
    require_error("\xef\xb3\xbf", 1, 1, "expected keys, tables, whitespace or comments");
}

TEST_CASE("a letter outside ASCII right after a value is a located syntax error", "[scene][toml]") {
    require_error("[simulation]\ndt = 1\xc3\xa9\n", 2, 7, "expected digit");
}

TEST_CASE("a line-ending backslash before a character outside ASCII keeps the character",
          "[scene][toml]") {
    // Valid TOML: the backslash trims the newline, then the string goes on with U+00A7.
    const toml::table root = gust::scene::parse_toml("s = \"\"\"\\\n\xc2\xa7\"\"\"\n", "s.toml");
    CHECK(root["s"].value_or(std::string()) == "\xc2\xa7");
    // Through the loader it is one error, the unknown key, at its place.
    require_error("s = \"\"\"\\\n\xc2\xa7\"\"\"\n", 1, 1, "unknown top-level key 's'");
}

// toml++ pull request #301: a Debug build's assertion in parse_key.
TEST_CASE("a table header that does not start with a key is a located syntax error",
          "[scene][toml]") {
    require_error("[\x0e]\n", 1, 2, "expected bare key starting character or string delimiter");
    require_error("[[[1]]]\n", 1, 3, "expected bare key starting character or string delimiter");
    // What fuzz_scene found in 4 to 7 s with toml++'s assertions on, minimised.
    require_error("[;", 1, 2, "expected bare key starting character or string delimiter");
    require_error("[simulation]\n[=]\n", 2, 2, "expected bare key starting character");
}

// toml++ pull request #242: 3.3.0 recursed once per level in update_region_ends.
TEST_CASE("keys nested 100 000 levels deep are a located error, not a stack overflow",
          "[scene][toml]") {
    const std::string deep = repeated("a.", 99999) + "a";
    require_error("[" + deep + "]\n", 1, 258, "nested more than 256 levels deep");
    require_error(deep + " = 1\n", 1, 513, "nested more than 256 levels deep");
    require_error("x = {" + deep + " = 1}\n", 1, 516, "nested more than 256 levels deep");
    // The limit itself is fine for toml++; the loader then reports the unknown key.
    require_error("[" + repeated("a.", 127) + "a]\n", 1, 2, "unknown top-level key 'a'");
}

TEST_CASE("a syntax error before the place that nests too deep is the error reported",
          "[scene][toml]") {
    require_error("x = 1 2\n" + repeated("a.", 999) + "a = 1\n", 1, 7, "syntax error");
    // On the same line, before it.
    require_error("x = [1 2, " + repeated("[", 300) + "\n", 1, 8, "syntax error");
}

// toml++ issue #292, pull request #293.
TEST_CASE("arrays and inline tables nest at most 128 deep", "[scene][toml]") {
    require_error("x = " + repeated("[", 129) + repeated("]", 129) + "\n", 1, 133,
                  "exceeded maximum nested value depth of 128");
    require_error("x = " + repeated("{a=", 129) + "1" + repeated("}", 129) + "\n", 1, 389,
                  "exceeded maximum nested value depth of 128");
    // 128 arrays parse; the loader then reports the key.
    require_error("x = " + repeated("[", 128) + repeated("]", 128) + "\n", 1, 1,
                  "unknown top-level key 'x'");
}

TEST_CASE("the depth scan counts key segments and brackets, not dots in strings or numbers",
          "[scene][toml]") {
    using gust::scene::toml_nesting;
    CHECK(toml_nesting("a = 1.5\nb = \"x.y.z\"\n'c.d' = 2\n").depth == 1);
    CHECK(toml_nesting("a.b.c = 1 # d.e.f.g\n").depth == 3);
    // Two levels a header segment (it may name an array of tables), one a key segment, one an
    // array: the inline table is c's second element (6), its d.e at 8.
    CHECK(toml_nesting("[a.b]\nc = [[1.0], {d.e = 2}]\n").depth == 8);
    // After a byte order mark, which toml++ skips, the header is still a header.
    const gust::scene::TomlNesting after_bom = toml_nesting("\xEF\xBB\xBF[a.b]\nc.d = 1\n");
    CHECK(after_bom.depth == 6);
    CHECK(after_bom.line == 2);
    CHECK(after_bom.column == 3);
    // Multi-line strings, an escaped quote.
    CHECK(toml_nesting("s = '''\n[a.b.c.d.e]\n'''\nt = \"\"\"x\\\"\"\"\"\n").depth == 1);
    // The demo scenes stay far from the limit.
    std::ifstream in(GUST_SOURCE_DIR "/tests/scene/good/every_key.toml");
    const std::string every_key{std::istreambuf_iterator<char>(in), {}};
    REQUIRE(!every_key.empty());
    CHECK(toml_nesting(every_key).depth <= 6);
}

TEST_CASE("every input that found a toml++ defect is a located error", "[scene][toml]") {
    // The fuzzer's finds, kept in its seed corpus (tests/fuzz/corpus/scene/defect-*).
    std::vector<std::filesystem::path> files;
    for (const auto& entry :
         std::filesystem::directory_iterator(GUST_SOURCE_DIR "/tests/fuzz/corpus/scene")) {
        if (entry.path().filename().string().starts_with("defect-"))
            files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    REQUIRE(files.size() >= 4);
    for (const auto& file : files) {
        DYNAMIC_SECTION(file.filename().string()) {
            const gust::scene::LoadResult result = gust::scene::load_scene(file.string());
            REQUIRE_FALSE(result);
            for (const Diagnostic& e : result.errors) {
                INFO(e.to_string());
                CHECK(e.location.known());
            }
        }
    }
}
