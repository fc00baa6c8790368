# The trial tables (tools/eval/summarize_trials.py: Python from Debian, no build step): only its tests.
if(PUSHFLOW_BUILD_TESTS)
  add_test(NAME summarize_trials_unit
           COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/tests -p "test_*.py" -v)
  set_tests_properties(summarize_trials_unit PROPERTIES ENVIRONMENT PYTHONPATH=${PROJECT_SOURCE_DIR}/tools)
endif()
