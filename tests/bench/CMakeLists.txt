# Smoke configurations of `gust bench` (seconds each): the CSV columns and a few invariants of
# the measured numbers, never a timing.
gust_add_test_executable(gust_bench_tests bench bench_test.cpp)
target_link_libraries(gust_bench_tests PRIVATE gust::bench)

if(TARGET gust)
  # The command line: a bad benchmark name is a usage error (exit 2), and a quick run writes
  # its CSV files.
  add_test(NAME "gust bench rejects an unknown benchmark with exit code 2"
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:gust> -DEXPECT=2
            "-DARGS=bench;nonsense;--out;${CMAKE_CURRENT_BINARY_DIR}/cli_bad"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_expect.cmake)
  add_test(NAME "gust bench throughput --quick writes throughput.csv"
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:gust> -DEXPECT=0
            "-DARGS=bench;throughput;--quick;--sizes;500;--quiet;--out;${CMAKE_CURRENT_BINARY_DIR}/cli_quick"
            -DFILE=${CMAKE_CURRENT_BINARY_DIR}/cli_quick/throughput.csv
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_expect.cmake)
  add_test(NAME "gust bench implicit --quick writes implicit.csv"
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:gust> -DEXPECT=0
            "-DARGS=bench;implicit;--quick;--sizes;100;--quiet;--out;${CMAKE_CURRENT_BINARY_DIR}/cli_implicit"
            -DFILE=${CMAKE_CURRENT_BINARY_DIR}/cli_implicit/implicit.csv
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_expect.cmake)
  add_test(NAME "gust bench implicit refuses a cloth of more than a million particles"
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:gust> -DEXPECT=2
            "-DARGS=bench;implicit;--sizes;1000001;--quiet;--out;${CMAKE_CURRENT_BINARY_DIR}/cli_implicit_big"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_expect.cmake)
  set(gust_bench_cli_tests
    "gust bench rejects an unknown benchmark with exit code 2"
    "gust bench throughput --quick writes throughput.csv"
    "gust bench implicit --quick writes implicit.csv"
    "gust bench implicit refuses a cloth of more than a million particles")
  set_tests_properties(${gust_bench_cli_tests} PROPERTIES LABELS bench)
  gust_test_properties(${gust_bench_cli_tests})
endif()
