// The real `gust` executable in the determinism tests: hashes from `gust simulate --hash` and
// from the state_hash of `gust run --stats`.
#pragma once

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/determinism/approved_file.h"
#include "tests/support/process.h"

namespace gust::test {

inline const std::string kGust = GUST_EXE;

/// A fresh, empty scratch directory under the build tree.
inline std::filesystem::path scratch_dir(const std::string& name) {
    const std::filesystem::path dir =
        std::filesystem::path(GUST_DETERMINISM_OUT_DIR) / "scratch" / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

/// Runs the command; the test stops unless it exits 0.
inline std::string run_ok(const std::vector<std::string>& argv) {
    std::string line;
    for (const std::string& a : argv)
        line += (line.empty() ? "" : " ") + a;
    const ProcessResult r = run_process(argv);
    INFO(line << "\n" << r.output);
    REQUIRE(r.exit_code == 0);
    return r.output;
}

/// The hash `gust simulate ... --hash` printed: its one line of the form 0x0123456789abcdef.
inline std::uint64_t printed_hash(const std::string& output) {
    std::optional<std::uint64_t> hash;
    std::size_t begin = 0;
    while (begin < output.size()) {
        const std::size_t end = std::min(output.find('\n', begin), output.size());
        if (auto h = parse_hex64(output.substr(begin, end - begin)))
            hash = h;
        begin = end + 1;
    }
    INFO(output);
    REQUIRE(hash);
    return *hash;
}

/// The value of `"key": ...` in a flat JSON text (as `gust run --stats` writes it), unquoted.
inline std::string json_value(const std::string& json, const std::string& key) {
    const std::string needle = "\"" + key + "\": ";
    const std::size_t at = json.find(needle);
    INFO(json);
    REQUIRE(at != std::string::npos);
    std::size_t begin = at + needle.size();
    std::size_t end = json.find_first_of(",\n}", begin);
    if (json[begin] == '"') {
        ++begin;
        end = json.find('"', begin);
    }
    return json.substr(begin, end - begin);
}

}  // namespace gust::test
