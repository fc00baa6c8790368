# The perception trainers (Python, PyTorch from Debian, CPU): no build step, only their tests.
if(PUSHFLOW_BUILD_TESTS)
  add_test(NAME train_perception_unit
           COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/tests -p "test_*.py" -v)
  add_test(NAME train_perception_end_to_end
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/end_to_end.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(train_perception_end_to_end PROPERTIES TIMEOUT 600)
endif()
