# pushflow-bag-to-steplog: the pushes in a ROS 1 bag as a step log (pnn/step_log.h). Built only where ROS is found
# (cmake/pushflow_ros.cmake).
if(NOT PUSHFLOW_HAVE_ROS)
  return()
endif()
add_library(pushflow_pushes_from_poses STATIC pushes_from_poses.cpp)
target_include_directories(pushflow_pushes_from_poses PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pushflow_pushes_from_poses PUBLIC pushflow::pnn pushflow::sdk Eigen3::Eigen PRIVATE pushflow_warnings)

add_executable(pushflow-bag-to-steplog bag_to_steplog_main.cpp)
target_link_libraries(pushflow-bag-to-steplog PRIVATE pushflow_pushes_from_poses pushflow::ros_messages pushflow::pnn
  pushflow_tool_cli pushflow_warnings)

pushflow_add_test(NAME pushes_from_poses_test SOURCES pushes_from_poses_test.cpp LIBS pushflow_pushes_from_poses)

# End to end, against the step log push_driver writes in the same run: tests/record_pushes.pbtxt drives the
# simulated world with push_driver and records the motion-capture poses and the commands into a bag;
# tests/test_bag_to_steplog.py converts it, compares the rows with push_driver's (its tolerances are stated there) and
# checks the exit codes and messages of bad input.
if(PUSHFLOW_BUILD_TESTS AND (NOT PUSHFLOW_ONLY OR "pushflow" IN_LIST PUSHFLOW_ONLY))
  set(work ${CMAKE_CURRENT_BINARY_DIR}/e2e)
  file(MAKE_DIRECTORY ${work})
  add_test(NAME bag_to_steplog.record
           COMMAND $<TARGET_FILE:pushflow> run ${CMAKE_CURRENT_SOURCE_DIR}/tests/record_pushes.pbtxt --quiet
           WORKING_DIRECTORY ${work})
  set_tests_properties(bag_to_steplog.record PROPERTIES FIXTURES_SETUP bag_to_steplog_bag)
  add_test(NAME bag_to_steplog.tool
           COMMAND ${CMAKE_COMMAND} -E env TOOL=$<TARGET_FILE:pushflow-bag-to-steplog> WORK=${work}
                   /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/tests -p "test_*.py" -v)
  set_tests_properties(bag_to_steplog.tool PROPERTIES FIXTURES_REQUIRED bag_to_steplog_bag)
  # A model trained from a recorded bag against the shipped one, on an independent held-out recording: 100 pushes to
  # train on, 20 held out (about 25 s); the README's figures come from the same script at 300 / 50.
  if(NOT PUSHFLOW_ONLY OR "train_pnn" IN_LIST PUSHFLOW_ONLY)
    add_test(NAME bag_to_steplog.model_from_bag
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/model_from_bag.py
                     --bin $<TARGET_FILE_DIR:pushflow> --work ${CMAKE_CURRENT_BINARY_DIR}/model_from_bag
                     --train-episodes 100 --heldout-episodes 20)
    set_tests_properties(bag_to_steplog.model_from_bag PROPERTIES TIMEOUT 300)
  endif()
endif()
