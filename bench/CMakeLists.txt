# gust_bench: the benchmarks behind `gust bench` (docs/benchmarks.md). Physics only: it links
# gust::physics and gust::scene (the stiffness warning it checks), never a GL package.
# Boost.Odeint (Debian libboost-dev, header-only) adds the odeint:* methods; without it the
# benchmarks run and say that the comparison is left out. GUST_BUILD_BENCH=ON makes it required.
if(GUST_BUILD_BENCH)
  find_package(Boost 1.74 CONFIG REQUIRED)
else()
  find_package(Boost 1.74 CONFIG QUIET)
endif()

add_library(gust_bench STATIC
  accuracy_bench.cpp
  accuracy_problem.cpp
  csv_writer.cpp
  gnuplot.cpp
  handwritten_kernels.cpp
  method_run.cpp
  odeint_methods.cpp
  stability_bench.cpp
  throughput_bench.cpp
  work_precision.cpp
)
add_library(gust::bench ALIAS gust_bench)
target_include_directories(gust_bench PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(gust_bench
  PUBLIC gust::physics
  PRIVATE gust::scene $<BUILD_INTERFACE:gust_flags>)
if(Boost_FOUND)
  target_link_libraries(gust_bench PRIVATE Boost::headers)
  target_compile_definitions(gust_bench PRIVATE GUST_BENCH_ODEINT=1)
  message(STATUS "gust bench: Boost.Odeint ${Boost_VERSION} found: odeint:* methods included")
else()
  message(STATUS "gust bench: Boost.Odeint not found: the odeint:* comparison is left out")
endif()
