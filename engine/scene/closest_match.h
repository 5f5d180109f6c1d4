// "Did you mean ...?" for unknown keys, tables, force types and integrator names.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string_view>

namespace gust::scene {

/// Optimal string alignment distance (Levenshtein with adjacent transpositions): the number of
/// insertions, deletions, substitutions and swaps of neighbours that turn a into b.
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate closest to `word`, if it is close enough to be a likely typo: distance at most
/// max(1, |word| / 3) (so "velocty" -> "velocity", but "foo" suggests nothing). Ties go to the
/// earlier candidate.
std::optional<std::string_view> closest_match(std::string_view word,
                                              std::span<const std::string_view> candidates);

}  // namespace gust::scene
