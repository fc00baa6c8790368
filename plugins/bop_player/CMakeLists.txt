# bop_player: plays a BOP dataset split as a source node. The frame list reader and the node are a static library so
# the unit test can drive the node without loading the plugin.
add_library(pushflow_bop_player_core STATIC
  bop_split.cpp
  bop_player_node.cpp)
target_include_directories(pushflow_bop_player_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pushflow_bop_player_core
  PUBLIC pushflow::sdk pose_metrics Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs
  PRIVATE pushflow_warnings)

pushflow_add_plugin(NAME bop_player SOURCES plugin.cpp LIBS pushflow_bop_player_core)

pushflow_add_test(NAME bop_player_test SOURCES bop_player_test.cpp LIBS pushflow_bop_player_core)

# End to end through the CLI: a small dataset from graphs/make_dataset.pbtxt, then graphs/eval_bop.pbtxt on its test
# split, scored by pushflow-pose-metrics.
pushflow_add_test(NAME eval_bop_graph_test SOURCES eval_bop_graph_test.cpp LIBS pose_metrics LABELS integration)
if(TARGET eval_bop_graph_test)
  target_compile_definitions(eval_bop_graph_test PRIVATE PUSHFLOW_CLI="$<TARGET_FILE:pushflow>"
    PUSHFLOW_POSE_METRICS_CLI="$<TARGET_FILE:pushflow-pose-metrics>"
    PUSHFLOW_PLUGIN_DIR="${PUSHFLOW_PLUGIN_OUTPUT_DIR}")
  add_dependencies(eval_bop_graph_test pushflow pushflow-pose-metrics)
endif()
