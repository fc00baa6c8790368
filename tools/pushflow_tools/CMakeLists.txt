# The Python tools' package (tools/pushflow_tools: Python from Debian, no build step): its tests.
#
# tools_python_unit: every tests/test_*.py, with tests/pushflow_test_double.py playing pushflow (about a minute): the
#   runs and their executors (local, a Dask LocalCluster, a worker killed under a run), the runner's run table and
#   resuming an interrupted sweep, experiment.py and soak.py stopped by SIGINT / SIGTERM / an error (what they write,
#   no process left), failed runs listed, soak.py's command line (refusals, the --jobs cap, progress lines), and
#   every entry script under tools/ answering --help.
# tools_executor_determinism: 4 runs of the real pushflow on the local executor (1 and 2 at a time) and on Dask give
#   bit-identical metrics.
# experiments_tiny: every experiment at its hidden --tiny size, then its tables, JSON and pictures (label
#   `experiments`). soak_tiny: ten soak trials cut to 6 s, two at a time; fails when a trial crashes, hangs, leaves
#   processes behind, drives blind or loses count of a packet (label `soak`).
set(tests_dir ${CMAKE_CURRENT_SOURCE_DIR}/tests)
if(PUSHFLOW_BUILD_TESTS)
  # The determinism test skips itself here (PUSHFLOW_BIN empty): it is tools_executor_determinism.
  add_test(NAME tools_python_unit
           COMMAND /usr/bin/python3 -m unittest discover -s ${tests_dir} -t ${PROJECT_SOURCE_DIR}/tools -p "test_*.py"
                   -v
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(tools_python_unit PROPERTIES TIMEOUT 600 ENVIRONMENT "PUSHFLOW_BIN=")
endif()
if(PUSHFLOW_BUILD_TESTS AND (NOT PUSHFLOW_ONLY OR "pushflow" IN_LIST PUSHFLOW_ONLY))
  add_test(NAME tools_executor_determinism
           COMMAND /usr/bin/python3 -m unittest discover -s ${tests_dir} -t ${PROJECT_SOURCE_DIR}/tools
                   -p "test_executor_determinism.py" -v
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # A few minutes in a release build; several times that under the sanitizers.
  if(PUSHFLOW_SANITIZE)
    set(determinism_timeout 2400)
  else()
    set(determinism_timeout 600)
  endif()
  set_tests_properties(tools_executor_determinism PROPERTIES TIMEOUT ${determinism_timeout}
                       ENVIRONMENT "PUSHFLOW_BIN=$<TARGET_FILE:pushflow>")

  # Each starts from an empty output folder: the same command into a folder with results would only resume.
  add_test(NAME experiments_tiny
           COMMAND /usr/bin/python3 ${tests_dir}/run_tiny.py --pushflow $<TARGET_FILE:pushflow>
                   --out ${CMAKE_CURRENT_BINARY_DIR}/experiments_tiny)
  # About 3 minutes in a release build; several times that under the sanitizers.
  if(PUSHFLOW_SANITIZE)
    set(experiments_tiny_timeout 2400)
  else()
    set(experiments_tiny_timeout 420)
  endif()
  set_tests_properties(experiments_tiny PROPERTIES LABELS experiments TIMEOUT ${experiments_tiny_timeout})

  # About 20 s on two cores.
  set(soak_out ${CMAKE_CURRENT_BINARY_DIR}/soak_tiny)
  add_test(NAME soak_tiny
           COMMAND bash -c "rm -rf '${soak_out}' && exec /usr/bin/python3 '${PROJECT_SOURCE_DIR}/tools/soak/soak.py' \
                   --trials 10 --duration 6 --jobs 2 --timeout-s 60 --pushflow '$<TARGET_FILE:pushflow>' \
                   --out '${soak_out}'")
  set_tests_properties(soak_tiny PROPERTIES LABELS soak TIMEOUT 150)
endif()
