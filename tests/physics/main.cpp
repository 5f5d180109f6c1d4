// The physics tests: one Catch2 executable (gust_physics_tests), label "physics" in CTest.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
