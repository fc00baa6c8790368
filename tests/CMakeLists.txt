# Framework tests. Plugin tests live beside their plugins.
add_subdirectory(plugins)
# The tests with Foxglove's and MCAP's reference clients run shipped graphs: only in a build of every plugin.
if(TARGET pushflow AND NOT PUSHFLOW_ONLY)
  add_subdirectory(js)
endif()
set(FRAMEWORK_TEST_LIBS pushflow::runtime)
pushflow_add_test(NAME validator_test SOURCES validator_test.cpp LIBS ${FRAMEWORK_TEST_LIBS})
pushflow_add_test(NAME executor_test SOURCES executor_test.cpp LIBS ${FRAMEWORK_TEST_LIBS})
pushflow_add_test(NAME profiler_test SOURCES profiler_test.cpp LIBS ${FRAMEWORK_TEST_LIBS})
pushflow_add_test(NAME loader_test SOURCES loader_test.cpp LIBS ${FRAMEWORK_TEST_LIBS})
pushflow_add_test(NAME sdk_test SOURCES sdk_test.cpp pose_geometry_test.cpp LIBS ${FRAMEWORK_TEST_LIBS} opencv_core)
pushflow_add_test(NAME assets_test SOURCES assets_test.cpp LIBS pushflow::sdk)
pushflow_add_test(NAME benchmark_helper_test SOURCES benchmark_helper_test.cpp LIBS pushflow::sdk)
pushflow_add_test(NAME graphs_test SOURCES graphs_test.cpp LIBS ${FRAMEWORK_TEST_LIBS})
pushflow_add_test(NAME graph_wiring_test SOURCES graph_wiring_test.cpp LIBS ${FRAMEWORK_TEST_LIBS})
# No plugin includes another plugin's headers (cmake/check_plugin_includes.cmake); the fixture in plugin_isolation/
# holds one breach, which the check must report.
add_test(NAME plugin_includes_stay_in_their_plugin
  COMMAND ${CMAKE_COMMAND} -DPLUGINS_DIR=${PROJECT_SOURCE_DIR}/plugins -P ${PROJECT_SOURCE_DIR}/cmake/check_plugin_includes.cmake)
add_test(NAME plugin_includes_check_reports_a_breach
  COMMAND ${CMAKE_COMMAND} -DPLUGINS_DIR=${CMAKE_CURRENT_SOURCE_DIR}/plugin_isolation/breach
          -P ${PROJECT_SOURCE_DIR}/cmake/check_plugin_includes.cmake)
set_tests_properties(plugin_includes_check_reports_a_breach PROPERTIES
  PASS_REGULAR_EXPRESSION "vision_stage_node.cpp:2: includes [.][.]/camera_stage/camera_stage_node.h, a header of plugin loop/camera_stage")
# Graphs that use the ROS plugins are validated only where they are built (PUSHFLOW_HAVE_ROS).
target_compile_definitions(graphs_test PRIVATE PUSHFLOW_BUILD_PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins"
  PUSHFLOW_HAVE_ROS=$<BOOL:${PUSHFLOW_HAVE_ROS}>)
if(TARGET pushflow)
  pushflow_add_test(NAME cli_test SOURCES cli_test.cpp LIBS ${FRAMEWORK_TEST_LIBS})
  target_compile_definitions(cli_test PRIVATE PUSHFLOW_BIN="$<TARGET_FILE:pushflow>"
    PUSHFLOW_BUILD_PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins")
  add_dependencies(cli_test pushflow)
  # The other tools' command lines (each test skips a tool this build leaves out).
  foreach(tool pushflow-pose-metrics pushflow-surface-codes pushflow-code-labels pushflow_train_pnn
               pushflow_collect_pushes pushflow_evaluate_mppi)
    if(TARGET ${tool})
      string(MAKE_C_IDENTIFIER ${tool} id)
      string(TOUPPER ${id} id)
      target_compile_definitions(cli_test PRIVATE ${id}_BIN="$<TARGET_FILE:${tool}>")
      add_dependencies(cli_test ${tool})
    endif()
  endforeach()
  pushflow_add_test(NAME plugin_readme_test SOURCES plugin_readme_test.cpp LIBS ${FRAMEWORK_TEST_LIBS})
  target_compile_definitions(plugin_readme_test PRIVATE PUSHFLOW_BIN="$<TARGET_FILE:pushflow>")
  add_dependencies(plugin_readme_test pushflow)
endif()

# Install the build into a temporary prefix, build tests/out_of_tree_plugin against it and run it with the installed
# CLI (needs the whole build: `cmake --install` installs every shipped plugin).
if(TARGET pushflow AND NOT PUSHFLOW_ONLY)
  add_test(NAME install_out_of_tree_plugin
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree_plugin/install_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_COMMAND}
            ${CMAKE_GENERATOR} ${CMAKE_CXX_COMPILER})
  set_tests_properties(install_out_of_tree_plugin PROPERTIES LABELS install TIMEOUT 300)
endif()

# A box of another size (0.40 x 0.30 x 0.25 m), end to end: assets made by the project's tools, one assets folder
# for every plugin, pushed and estimated in the vision loop (tests/other_box/other_box_test.sh).
if(TARGET pushflow AND TARGET make_box_assets AND TARGET pushflow-surface-codes AND NOT PUSHFLOW_ONLY)
  add_test(NAME other_box_end_to_end
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/other_box/other_box_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(other_box_end_to_end PROPERTIES TIMEOUT 300)
endif()

# push_vision split across two processes joined by ROS topics (tools/ros/run_split.sh: its own rosmaster on a free
# port, the perception and the robot process, all stopped afterwards): the poses come back over ROS, the push ends,
# nothing is left running. WALL clock, a push of at most 15 s.
if(TARGET pushflow AND PUSHFLOW_HAVE_ROS AND NOT PUSHFLOW_ONLY)
  add_test(NAME ros_split_push
    COMMAND ${CMAKE_COMMAND} -E env PUSHFLOW=$<TARGET_FILE:pushflow>
            bash ${PROJECT_SOURCE_DIR}/tools/ros/run_split.sh ${CMAKE_CURRENT_BINARY_DIR}/ros_split -- --duration 15)
  set_tests_properties(ros_split_push PROPERTIES LABELS "ros;integration" TIMEOUT 120 RUN_SERIAL ON
    PASS_REGULAR_EXPRESSION "leftover processes: none"
    FAIL_REGULAR_EXPRESSION "vision poses over ROS: (-|[0-9]) received|run_split: the|run_split: no")
endif()

# graphs/robot_husky_mocap_free.pbtxt over a real rosmaster (started by the test on a free port): a bag recorded by
# graphs/record_bag_mocap_free.pbtxt played into it with `rosbag play --clock` 5 s after the graph: box poses and
# moving commands on the Husky's cmd_vel topic; a bag without its IMU topic stops the run with an error naming it.
if(TARGET pushflow AND TARGET pushflow::ros_testing AND NOT PUSHFLOW_ONLY)
  find_program(PUSHFLOW_ROSBAG_BIN rosbag)
  find_program(PUSHFLOW_ROSMASTER_BIN rosmaster)
  pushflow_add_test(NAME robot_husky_mocap_free_test SOURCES robot_husky_mocap_free_test.cpp
    LIBS pushflow::ros_testing LABELS "ros;integration")
  if(TARGET robot_husky_mocap_free_test)
    target_compile_definitions(robot_husky_mocap_free_test PRIVATE PUSHFLOW_CLI="$<TARGET_FILE:pushflow>"
      PUSHFLOW_PLUGIN_DIR="${PUSHFLOW_PLUGIN_OUTPUT_DIR}" ROSBAG_BIN="$<$<BOOL:${PUSHFLOW_ROSBAG_BIN}>:${PUSHFLOW_ROSBAG_BIN}>"
      ROSMASTER_BIN="$<$<BOOL:${PUSHFLOW_ROSMASTER_BIN}>:${PUSHFLOW_ROSMASTER_BIN}>")
    add_dependencies(robot_husky_mocap_free_test pushflow)
  endif()
endif()
