# tests/vendored, a game with gust in its tree (add_subdirectory): configured and built as a game
# would (Debug at -O0, to compile quickly), it must build gust's libraries and nothing else, and
# its game must run. With RENDER=ON, a second tree asking for gust::render is configured too.
file(REMOVE_RECURSE ${WORK_DIR})
include(${CMAKE_CURRENT_LIST_DIR}/run_command.cmake)
# The baseline kernels only (GUST_KERNEL_ISAS empty): the test checks what a vendoring game
# gets built, and each instruction set more compiles every kernel again.
set(common -G ${GENERATOR} -DGUST_SOURCE_DIR=${GUST_SOURCE_DIR} -DCMAKE_BUILD_TYPE=Debug
  -DCMAKE_CXX_FLAGS_DEBUG=-O0 -DGUST_KERNEL_ISAS=)
if(LAUNCHER)
  list(APPEND common -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER} -DCMAKE_C_COMPILER_LAUNCHER=${LAUNCHER})
endif()
run(${CMAKE_COMMAND} -S ${GAME_SOURCE} -B ${WORK_DIR}/game ${common})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/game)
execute_process(COMMAND ${WORK_DIR}/game/game RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message(STATUS "game (exit ${rc}): ${out}")
if(NOT rc EQUAL 0 OR NOT out MATCHES "^y=5\\.000000000000")
  message(FATAL_ERROR "the vendoring game exited ${rc} and printed '${out}'")
endif()
# What was built: gust's three libraries and the game, no executable, test or module of gust's.
file(GLOB_RECURSE built LIST_DIRECTORIES false RELATIVE ${WORK_DIR}/game
  ${WORK_DIR}/game/*.a ${WORK_DIR}/game/*.so ${WORK_DIR}/game/bin/*)
list(SORT built)
set(expected third_party/gust/engine/core/libgust_core.a
  third_party/gust/engine/physics/libgust_physics.a third_party/gust/engine/scene/libgust_scene.a)
if(NOT built STREQUAL expected)
  message(FATAL_ERROR "the vendored build made: ${built}\nexpected only: ${expected}")
endif()
if(RENDER)
  run(${CMAKE_COMMAND} -S ${GAME_SOURCE} -B ${WORK_DIR}/game-render ${common} -DGUST_BUILD_RENDER=ON)
endif()
