# The fault soak (tools/soak/soak.py: Python from Debian, no build step). soak_tiny runs ten trials of the soak
# graphs, cut to 6 s each, two at a time, and fails when a trial crashes, hangs, leaves processes behind, drives
# blind or loses count of a packet (about 20 s on two cores). Label `soak`: `ctest -L soak`.
if(PUSHFLOW_BUILD_TESTS AND (NOT PUSHFLOW_ONLY OR "pushflow" IN_LIST PUSHFLOW_ONLY))
  add_test(NAME soak_tiny
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/soak.py --trials 10 --duration 6 --jobs 2
                   --timeout-s 60 --pushflow $<TARGET_FILE:pushflow> --out ${CMAKE_CURRENT_BINARY_DIR}/tiny)
  set_tests_properties(soak_tiny PROPERTIES LABELS soak TIMEOUT 150)
endif()
# With tests/pushflow_test_double.py playing pushflow (a few seconds each): soak_signals_unit stops a soak with SIGTERM,
# SIGINT and an error and checks what it wrote and that no trial's process group is left; soak_cli_unit checks the
# command line's refusals, the --jobs cap and the progress lines.
if(PUSHFLOW_BUILD_TESTS)
  add_test(NAME soak_signals_unit
           COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/tests -p "test_soak_signals.py"
                   -v)
  add_test(NAME soak_cli_unit
           COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/tests -p "test_soak_cli.py" -v)
endif()
