#include <array>
#include <catch2/catch.hpp>
#include <string_view>

#include "engine/scene/closest_match.h"

using gust::scene::closest_match;
using gust::scene::edit_distance;
using namespace std::string_view_literals;

TEST_CASE("edit distance counts insertions, deletions, substitutions and swaps", "[scene]") {
    CHECK(edit_distance("", "") == 0);
    CHECK(edit_distance("mass", "mass") == 0);
    CHECK(edit_distance("", "abc") == 3);
    CHECK(edit_distance("velocty", "velocity") == 1);    // insertion
    CHECK(edit_distance("velocitty", "velocity") == 1);  // deletion
    CHECK(edit_distance("nurmal", "normal") == 1);       // substitution
    CHECK(edit_distance("ca", "abc") == 3);              // optimal string alignment: no edit twice
    CHECK(edit_distance("gravtiy", "gravity") == 1);     // adjacent swap
    CHECK(edit_distance("kitten", "sitting") == 3);
}

TEST_CASE("a close candidate is suggested and a far one is not", "[scene]") {
    constexpr std::array keys = {"position"sv, "velocity"sv, "mass"sv, "charge"sv, "pinned"sv};
    CHECK(closest_match("velocty", keys) == "velocity");
    CHECK(closest_match("postion", keys) == "position");
    CHECK(closest_match("mas", keys) == "mass");
    CHECK(closest_match("colour", keys) == std::nullopt);
    CHECK(closest_match("x", keys) == std::nullopt);
    constexpr std::array names = {"rk4"sv, "euler"sv};
    CHECK(closest_match("rk5", names) == "rk4");
}
