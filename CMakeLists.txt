cmake_minimum_required(VERSION 3.25)
project(gust VERSION 0.1.0 LANGUAGES C CXX)

# A game that vendors gust (add_subdirectory) gets only the libraries it links: gust::core,
# gust::physics, gust::scene, and gust::render when it asks for it (GUST_BUILD_RENDER=ON). The
# executable, the benchmarks, the tests, the Python module and the install rules are built only
# when gust is the top-level project, as Box2D and Jolt gate theirs.
option(GUST_BUILD_RENDER "Build gust::render (OpenGL through EGL/OSMesa/SDL2)" ${PROJECT_IS_TOP_LEVEL})
option(GUST_BUILD_GAME "Build the gust executable" ${PROJECT_IS_TOP_LEVEL})
option(GUST_BUILD_TESTS "Build the Catch2 tests" ${PROJECT_IS_TOP_LEVEL})
# ASan's runtime must come first in a process, which a module loaded into python3 cannot
# arrange: a sanitizer build leaves the module out.
if(PROJECT_IS_TOP_LEVEL AND NOT GUST_SANITIZE)
  set(gust_python_default ON)
else()
  set(gust_python_default OFF)
endif()
option(GUST_BUILD_PYTHON "Build the gust Python module (pybind11; docs/python.md)" ${gust_python_default})
option(GUST_INSTALL "Add gust's install rules (the libraries, headers, CMake and pkg-config files)" ${PROJECT_IS_TOP_LEVEL})
option(GUST_BUILD_BENCH "Require Boost.Odeint for gust bench (else its odeint:* rows need Boost found)" OFF)
option(GUST_VALIDATE "Check after every step what the step must keep true, aborting on a violation (O(n) a step; the tests turn it on)" OFF)
option(GUST_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

include(GNUInstallDirs)
include(cmake/GustWarnings.cmake)

add_subdirectory(engine/core)
add_subdirectory(engine/physics)
add_subdirectory(engine/scene)
if(GUST_BUILD_GAME OR GUST_BUILD_TESTS)
  add_subdirectory(bench)  # gust bench and its tests
endif()
if(GUST_BUILD_RENDER)
  add_subdirectory(engine/render)
endif()
if(GUST_BUILD_GAME)
  add_subdirectory(game)
endif()
if(GUST_BUILD_PYTHON)
  add_subdirectory(python)
  # The module is a shared object, so the static libraries it links are compiled
  # position-independent (Debian's default, PIE, cannot go into one); the executable and the
  # tests link the same objects.
  foreach(lib gust_core gust_physics gust_scene gust_render gust_game)
    if(TARGET ${lib})
      set_property(TARGET ${lib} PROPERTY POSITION_INDEPENDENT_CODE ON)
    endif()
  endforeach()
endif()
if(GUST_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GUST_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(GUST_INSTALL)
  include(cmake/GustInstall.cmake)
endif()
