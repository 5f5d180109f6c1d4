// Command-line values parsed by hand: CLI11 2.1 reads "-4" as 2^64 - 4 for an unsigned option
// and "010" as octal, so whole numbers go through here instead.
#pragma once

#include <charconv>
#include <cstdint>
#include <optional>
#include <string>

namespace gust::game {

/// A decimal whole number, digits only; nullopt for anything else (a sign, spaces, overflow).
inline std::optional<std::uint64_t> parse_count(const std::string& text) {
    std::uint64_t value = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (text.empty() || ec != std::errc() || ptr != end)
        return std::nullopt;
    return value;
}

/// The largest --threads a command takes (0 means one per hardware thread).
inline constexpr std::uint64_t kMaxThreads = 256;

/// --threads N: a whole number in [0, kMaxThreads]; nullopt for anything else.
inline std::optional<unsigned> parse_threads(const std::string& text) {
    const std::optional<std::uint64_t> n = parse_count(text);
    if (!n || *n > kMaxThreads)
        return std::nullopt;
    return unsigned(*n);
}

/// The shortest text that reads back as `value` (1e300, 0.001), for messages.
inline std::string shortest(double value) {
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    return std::string(buffer, result.ptr);
}

inline std::string threads_error(const std::string& text) {
    return "--threads must be a whole number from 0 (one per hardware thread) to " +
           std::to_string(kMaxThreads) + " (got '" + text + "')";
}

}  // namespace gust::game
