# Installs gust into a prefix with a space in its name, moves the installed tree to another
# prefix (also with a space), checks that no installed text file names the first one (the
# package is relocatable), then configures, builds and runs tests/consumer against the moved
# tree with find_package.
file(REMOVE_RECURSE ${WORK_DIR})
set(installed "${WORK_DIR}/install prefix")
set(prefix "${WORK_DIR}/moved prefix")
include(${CMAKE_CURRENT_LIST_DIR}/run_command.cmake)
run(${CMAKE_COMMAND} --install ${GUST_BUILD_DIR} --prefix ${installed})
file(RENAME ${installed} ${prefix})
# No absolute path baked in: no installed text file names the prefix it was installed to.
file(GLOB_RECURSE installed_files LIST_DIRECTORIES false "${prefix}/*")
foreach(f IN LISTS installed_files)
  if(f MATCHES "\\.(cmake|pc|h)$")
    file(READ ${f} text)
    string(FIND "${text}" "${installed}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "${f} names the install prefix '${installed}': not relocatable")
    endif()
  endif()
endforeach()
run(${CMAKE_COMMAND} -S ${CONSUMER_SOURCE} -B ${WORK_DIR}/build -G ${GENERATOR}
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
    "-DCMAKE_CXX_FLAGS=${CONSUMER_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${CONSUMER_FLAGS}")
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
# The consumer must exit 0 and print the closed-form answer: both are checked here, since
# CTest's PASS_REGULAR_EXPRESSION alone would ignore the exit code.
execute_process(COMMAND ${WORK_DIR}/build/consumer RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message(STATUS "consumer (exit ${rc}): ${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the consumer exited with ${rc}")
endif()
if(NOT out MATCHES "^y=5\\.000000000000")
  message(FATAL_ERROR "the consumer printed '${out}', not y=5.000000000000")
endif()
# Only the public headers are installed, under include/gust/: nothing internal, no engine/ tree.
foreach(internal gust/world_impl.h gust/plane_collision.h gust/toml_reader.h gust/hash.h engine gust/engine)
  if(EXISTS ${prefix}/include/${internal})
    message(FATAL_ERROR "internal header installed: ${prefix}/include/${internal}")
  endif()
endforeach()
if(NOT EXISTS ${prefix}/include/gust/physics.h)
  message(FATAL_ERROR "public header missing: ${prefix}/include/gust/physics.h")
endif()
