# bop_player: plays a BOP dataset split as a source node.
pushflow_add_plugin(NAME bop_player
  NODE_SOURCES bop_player_node.cpp bop_split.cpp
  LIBS pushflow::pose_metrics Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs
  TEST bop_player_test.cpp)

# End to end through the CLI: a small dataset from graphs/make_dataset.pbtxt, then graphs/eval_bop.pbtxt on its test
# split, scored by pushflow-pose-metrics.
pushflow_add_test(NAME eval_bop_graph_test SOURCES eval_bop_graph_test.cpp LIBS pushflow::pose_metrics LABELS integration)
if(TARGET eval_bop_graph_test)
  target_compile_definitions(eval_bop_graph_test PRIVATE PUSHFLOW_CLI="$<TARGET_FILE:pushflow>"
    PUSHFLOW_POSE_METRICS_CLI="$<TARGET_FILE:pushflow-pose-metrics>"
    PUSHFLOW_PLUGIN_DIR="${PUSHFLOW_PLUGIN_OUTPUT_DIR}")
  add_dependencies(eval_bop_graph_test pushflow pushflow-pose-metrics)
endif()
