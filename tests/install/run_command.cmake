# run(COMMAND...): runs a command in a test script (cmake -P), failing the test with the command
# line and its exit code if it fails. Included by the install, pkg-config and vendoring scripts.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}")
  endif()
endfunction()
