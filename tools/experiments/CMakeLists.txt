# The experiment runners (tools/experiments/experiment.py: Python with numpy/matplotlib from Debian, no build step).
# One end-to-end test runs every runner at its hidden --tiny size (1-2 runs per configuration, 2 sweep points) and
# checks the tables, JSON and pictures they leave. Label `experiments`: `ctest -L experiments`.
# experiment_signals_unit stops a runner with SIGINT and SIGTERM, tests/pushflow_test_double.py playing pushflow
# (a few seconds).
if(PUSHFLOW_BUILD_TESTS)
  add_test(NAME experiment_signals_unit
           COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/tests -p "test_*.py" -v)
endif()
if(PUSHFLOW_BUILD_TESTS AND (NOT PUSHFLOW_ONLY OR "pushflow" IN_LIST PUSHFLOW_ONLY))
  add_test(NAME experiments_tiny
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_tiny.py
                   --pushflow $<TARGET_FILE:pushflow> --out ${CMAKE_CURRENT_BINARY_DIR}/tiny)
  # About 3 minutes in a release build; several times that under the sanitizers.
  if(PUSHFLOW_SANITIZE)
    set(experiments_tiny_timeout 2400)
  else()
    set(experiments_tiny_timeout 420)
  endif()
  set_tests_properties(experiments_tiny PROPERTIES LABELS experiments TIMEOUT ${experiments_tiny_timeout})
endif()
