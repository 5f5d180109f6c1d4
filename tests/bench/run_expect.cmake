# Runs EXE with ARGS (a list) and fails unless it exits with EXPECT; with FILE, also unless that
# file exists afterwards (removed first).
if(DEFINED FILE)
  file(REMOVE "${FILE}")
endif()
execute_process(COMMAND "${EXE}" ${ARGS} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT code STREQUAL "${EXPECT}")
  message(FATAL_ERROR "expected exit code ${EXPECT}, got ${code}\nstdout:\n${out}\nstderr:\n${err}")
endif()
if(DEFINED FILE AND NOT EXISTS "${FILE}")
  message(FATAL_ERROR "${FILE} was not written\nstdout:\n${out}\nstderr:\n${err}")
endif()
