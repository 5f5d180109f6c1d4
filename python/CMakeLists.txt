# The `gust` Python module (docs/python.md): build/python/gust.cpython-*.so, imported with
# PYTHONPATH=build/python. Built with Debian's pybind11-dev for Debian's python3 (python3-dev);
# its tests run with python3-pytest and need python3-numpy.
#
# The Python is /usr/bin/python3, the one Debian's python3-numpy and python3-pytest serve, even
# where another python3 comes first on PATH (pyenv, a virtual environment), unless
# Python_EXECUTABLE names another.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the gust module is built for")
endif()
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG REQUIRED)

# NO_EXTRAS: no link-time optimisation or stripping, so that the module runs the physics as
# compiled for the gust executable (the same bits) and links in seconds.
pybind11_add_module(gust_python MODULE NO_EXTRAS module.cpp py_renderer.cpp)
set_target_properties(gust_python PROPERTIES
  OUTPUT_NAME gust
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_compile_definitions(gust_python PRIVATE GUST_VERSION="${PROJECT_VERSION}")
target_link_libraries(gust_python PRIVATE gust::scene gust::physics $<BUILD_INTERFACE:gust_flags>)
if(GUST_BUILD_RENDER AND TARGET gust_game)
  target_link_libraries(gust_python PRIVATE gust_game gust::render)
  target_compile_definitions(gust_python PRIVATE GUST_WITH_RENDER=1)
endif()
