# Installs gust into a prefix with a space in its name, moves it (the .pc file finds its prefix
# from its own directory), and compiles and runs tests/consumer/main.cpp with the flags of
# `pkg-config --cflags --libs gust-physics` from the moved tree. Exit 77 (skipped) when there is
# no pkg-config.
file(REMOVE_RECURSE ${WORK_DIR})
set(installed "${WORK_DIR}/pc install")
set(prefix "${WORK_DIR}/pc moved")
find_program(pkg_config NAMES pkg-config pkgconf)
if(NOT pkg_config)
  message("no pkg-config here: skipped")
  cmake_language(EXIT 77)
endif()
include(${CMAKE_CURRENT_LIST_DIR}/run_command.cmake)
run(${CMAKE_COMMAND} --install ${GUST_BUILD_DIR} --prefix ${installed})
file(RENAME ${installed} ${prefix})
file(GLOB pc_files "${prefix}/*/pkgconfig/gust-physics.pc" "${prefix}/*/*/pkgconfig/gust-physics.pc")
list(LENGTH pc_files found)
if(NOT found EQUAL 1)
  message(FATAL_ERROR "expected one gust-physics.pc under ${prefix}, found: ${pc_files}")
endif()
get_filename_component(pc_dir ${pc_files} DIRECTORY)
# The user's own pkg-config search path is kept out: only the moved tree's file can be found.
set(ENV{PKG_CONFIG_PATH} "${pc_dir}")
set(ENV{PKG_CONFIG_LIBDIR} "${pc_dir}")
execute_process(COMMAND ${pkg_config} --cflags --libs gust-physics
  RESULT_VARIABLE rc OUTPUT_VARIABLE flags ERROR_VARIABLE err OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pkg-config --cflags --libs gust-physics failed (${rc}): ${err}")
endif()
message(STATUS "pkg-config --cflags --libs gust-physics: ${flags}")
# The flags as a shell reads them (pkg-config escapes the space in the prefix with a backslash).
separate_arguments(flags UNIX_COMMAND "${flags}")
separate_arguments(extra UNIX_COMMAND "${CONSUMER_FLAGS}")
run(${CXX} -std=c++20 ${extra} ${CONSUMER_SOURCE}/main.cpp -o ${WORK_DIR}/consumer ${flags})
execute_process(COMMAND ${WORK_DIR}/consumer RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message(STATUS "consumer (exit ${rc}): ${out}")
if(NOT rc EQUAL 0 OR NOT out MATCHES "^y=5\\.000000000000")
  message(FATAL_ERROR "the pkg-config consumer exited ${rc} and printed '${out}'")
endif()
