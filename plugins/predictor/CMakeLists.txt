# The one-step box pose predictor (thesis eq. 1-2); shares its model file with the mppi plugin.
get_filename_component(PUSHFLOW_MPPI_ASSETS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../mppi/assets ABSOLUTE)

add_library(pushflow_predictor_core STATIC object_pose_prediction.cpp)
target_include_directories(pushflow_predictor_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pushflow_predictor_core PUBLIC pushflow_pnn PRIVATE pushflow_warnings)

pushflow_add_plugin(NAME predictor SOURCES predictor_node.cpp LIBS pushflow_predictor_core)
target_compile_definitions(pushflow_plugin_predictor PRIVATE PUSHFLOW_MPPI_ASSETS="${PUSHFLOW_MPPI_ASSETS_DIR}")

# The node source is compiled into the test as well, which reaches it through its plugin entry point.
pushflow_add_test(NAME predictor_test SOURCES predictor_test.cpp predictor_node.cpp
  LIBS pushflow_predictor_core pushflow::sdk)
if(TARGET predictor_test)
  target_compile_definitions(predictor_test PRIVATE PUSHFLOW_MPPI_ASSETS="${PUSHFLOW_MPPI_ASSETS_DIR}")
endif()
