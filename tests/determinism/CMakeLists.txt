# Determinism: committed state hashes, snapshots, pacing (in process; physics and scene only),
# and through the real `gust` executable when it is built (render rates need the renderer).
find_package(tomlplusplus REQUIRED)
set(gust_determinism_sources committed_hash_test.cpp pacing_test.cpp)
if(TARGET gust)
  list(APPEND gust_determinism_sources snapshot_file_test.cpp)
  if(GUST_BUILD_RENDER)
    list(APPEND gust_determinism_sources render_rate_test.cpp)
  endif()
endif()
gust_add_test_executable(gust_determinism_tests determinism ${gust_determinism_sources})
# The code-driven fireworks demo is compiled in (it needs only gust::physics and the scene
# descriptions), so that its hashes are checked where the game is not built too.
target_sources(gust_determinism_tests PRIVATE ${PROJECT_SOURCE_DIR}/game/fireworks.cpp)
target_link_libraries(gust_determinism_tests PRIVATE gust::scene gust::physics
  tomlplusplus::tomlplusplus)
target_compile_definitions(gust_determinism_tests PRIVATE
  GUST_DETERMINISM_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  GUST_DETERMINISM_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
if(TARGET gust)
  target_compile_definitions(gust_determinism_tests PRIVATE GUST_EXE="$<TARGET_FILE:gust>")
  add_dependencies(gust_determinism_tests gust)
endif()

# The suite again under each instruction set the kernels are compiled for (GUST_ISA,
# gust/isa.h): every committed hash must hold in each. A run under one this build or CPU does
# not have is skipped (tests/support/catch_main.cpp); the run above has the widest. Left out of
# these runs, to keep CI's minutes: the box's 10 000 steps and its resume (96 s a run; the pair
# collisions they spend them on are compiled for the baseline only, and the box's integration
# is in its 480-step hash) and the render-rate tests (the loop's, not the kernels').
# Catch's discovery names its files by its test spec and extra arguments only, so each run gets
# a suite name of its own (--name) to keep its tests apart.
foreach(isa sse2 avx2 avx512)
  catch_discover_tests(gust_determinism_tests
    TEST_SPEC [=[~"box reaches*" ~"the box saved*" ~"*rendered at*"]=]
    TEST_SUFFIX " [GUST_ISA=${isa}]"
    EXTRA_ARGS --name "determinism-${isa}"
    PROPERTIES LABELS "determinism;isa" ENVIRONMENT GUST_ISA=${isa} ${GUST_TEST_PROPERTIES})
endforeach()
