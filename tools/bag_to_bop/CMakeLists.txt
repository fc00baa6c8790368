# pushflow-bag-to-bop: a BOP dataset from a robot's bag of images and motion-capture poses (see README.md). It runs a
# graph of rosbag_source, render_gt and bop_writer; built only where ROS is found (cmake/pushflow_ros.cmake).
if(NOT PUSHFLOW_HAVE_ROS)
  return()
endif()
add_executable(pushflow-bag-to-bop bag_to_bop_main.cpp)
target_link_libraries(pushflow-bag-to-bop PRIVATE pushflow::ros_messages pushflow_tool_cli pushflow_warnings)

# End to end, against bop_writer's dataset of the same run: tests/record_dataset.pbtxt pushes the box in the
# simulated world, writes bop_writer's dataset and records the camera and the motion capture (box markers off the
# model frame) into a bag; tests/test_bag_to_bop.py converts the bag and compares the two datasets (its tolerances
# are stated there), and checks the exit codes and messages of bad input.
if(PUSHFLOW_BUILD_TESTS AND (NOT PUSHFLOW_ONLY OR "pushflow" IN_LIST PUSHFLOW_ONLY))
  set(work ${CMAKE_CURRENT_BINARY_DIR}/e2e)
  file(MAKE_DIRECTORY ${work})
  add_test(NAME bag_to_bop.record
           COMMAND $<TARGET_FILE:pushflow> run ${CMAKE_CURRENT_SOURCE_DIR}/tests/record_dataset.pbtxt --quiet
                   --set bop.overwrite=true
           WORKING_DIRECTORY ${work})
  set_tests_properties(bag_to_bop.record PROPERTIES FIXTURES_SETUP bag_to_bop_bag)
  add_test(NAME bag_to_bop.tool
           COMMAND ${CMAKE_COMMAND} -E env TOOL=$<TARGET_FILE:pushflow-bag-to-bop> WORK=${work}
                   CODE_LABELS=$<TARGET_FILE:pushflow-code-labels>
                   /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/tests -p "test_*.py" -v)
  set_tests_properties(bag_to_bop.tool PROPERTIES FIXTURES_REQUIRED bag_to_bop_bag)
endif()
