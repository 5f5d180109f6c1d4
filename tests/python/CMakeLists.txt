# The Python module's tests: pytest (Debian's python3-pytest) against build/python, one CTest
# test a file, labelled python. A run whose only non-passes are skips (no EGL context, a module
# without the renderer) exits 77 (conftest.py), which CTest reports as skipped.
set(gust_pytest_env
  PYTHONPATH=${PROJECT_BINARY_DIR}/python
  GUST_SOURCE_DIR=${PROJECT_SOURCE_DIR}
  PYTHONDONTWRITEBYTECODE=1)
if(TARGET gust)
  list(APPEND gust_pytest_env GUST_EXE=$<TARGET_FILE:gust>)
endif()
foreach(name world errors render example)
  add_test(NAME python.${name}
    COMMAND ${Python_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider
      --basetemp=${CMAKE_CURRENT_BINARY_DIR}/tmp-${name}
      ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(python.${name} PROPERTIES LABELS python ENVIRONMENT "${gust_pytest_env}")
  gust_test_properties(python.${name})
endforeach()
