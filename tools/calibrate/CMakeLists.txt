# pushflow-calibrate: the camera mount T_R_C and the box marker's offset T_M_O from a robot's bag (see README.md).
# The solver (mount_calibration) needs Eigen only; the tool reads bags, so it is built only where ROS is found.
add_library(pushflow_mount_calibration STATIC mount_calibration.cpp)
target_include_directories(pushflow_mount_calibration PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pushflow_mount_calibration PUBLIC pushflow::sdk Eigen3::Eigen PRIVATE pushflow_warnings)
pushflow_add_test(NAME mount_calibration_test SOURCES mount_calibration_test.cpp LIBS pushflow_mount_calibration)

if(NOT PUSHFLOW_HAVE_ROS)
  return()
endif()
add_executable(pushflow-calibrate calibrate_main.cpp)
target_link_libraries(pushflow-calibrate PRIVATE pushflow_mount_calibration pushflow::ros_messages
  pushflow::object_model pushflow_tool_cli pushflow_warnings)

# End to end: tests/record_calibration.pbtxt records a calibration bag from the simulated world with a mount 2 cm and
# 2 degrees off and markers 3 cm and 5 degrees off the box's frame (about 300 frames, 200 MB); the tool calibrates
# from it through the CNN, PnP and the region tracker; tests/check_calibration.py holds the result to 3 mm and
# 0.3 degrees.
if(PUSHFLOW_BUILD_TESTS AND (NOT PUSHFLOW_ONLY OR "pushflow" IN_LIST PUSHFLOW_ONLY))
  set(work ${CMAKE_CURRENT_BINARY_DIR}/e2e)
  file(MAKE_DIRECTORY ${work})
  add_test(NAME calibrate.record
           COMMAND $<TARGET_FILE:pushflow> run ${CMAKE_CURRENT_SOURCE_DIR}/tests/record_calibration.pbtxt --quiet
           WORKING_DIRECTORY ${work})
  set_tests_properties(calibrate.record PROPERTIES FIXTURES_SETUP calibration_bag)
  add_test(NAME calibrate.run
           COMMAND pushflow-calibrate --bag ${work}/calibration.bag --image-topic /camera/image
                   --camera-info-topic /camera/camera_info --robot-pose-topic /mocap/robot/pose
                   --object-pose-topic /mocap/object/pose
                   --T-R-C=0.2,0,0.75,-0.353553391,0.612372436,-0.612372436,0.353553391 --json ${work}/result.json)
  set_tests_properties(calibrate.run PROPERTIES FIXTURES_REQUIRED calibration_bag FIXTURES_SETUP calibration_result)
  add_test(NAME calibrate.recovers_the_mount
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_calibration.py ${work}/result.json
                   --max-mount-mm 3 --max-mount-deg 0.3 --max-marker-mm 3 --max-marker-deg 0.3)
  set_tests_properties(calibrate.recovers_the_mount PROPERTIES FIXTURES_REQUIRED calibration_result)
  add_test(NAME calibrate.cli
           COMMAND ${CMAKE_COMMAND} -E env TOOL=$<TARGET_FILE:pushflow-calibrate> WORK=${work}
                   /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/tests -p "test_*.py" -v)
  set_tests_properties(calibrate.cli PROPERTIES FIXTURES_REQUIRED calibration_bag)
endif()
