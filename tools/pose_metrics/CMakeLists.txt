# pushflow-pose-metrics: ADD, AUC of ADD (thesis and BOP variants) of a BOP results CSV against BOP ground truth.
add_executable(pushflow-pose-metrics pose_metrics_main.cpp)
target_link_libraries(pushflow-pose-metrics PRIVATE pushflow::pose_metrics pushflow_tool_cli pushflow_warnings)

if(PUSHFLOW_BUILD_TESTS)
  # testdata/: a 10-image scene (000002) with estimates 0, 5, ..., 40 mm off along x and image 9 not estimated, so
  # mean ADD = 20 mm, recall at 0.1 d = 9/10 and AUC over 0.02..0.10 d = 66/90 (see pose_metrics_test for the rules).
  set(data ${CMAKE_CURRENT_SOURCE_DIR}/testdata)
  add_test(NAME pose_metrics_tool.table
           COMMAND pushflow-pose-metrics --results ${data}/results.csv --scene-gt ${data}/000002/scene_gt.json
                   --model ${data}/box.ply --models-info ${data}/models_info.json)
  set_tests_properties(pose_metrics_tool.table PROPERTIES
    PASS_REGULAR_EXPRESSION "scene 2:.*1 +10 +9 +694\\.4 +20\\.00 +20\\.00 +0\\.7333 +0\\.9000 +30\\.00")
  # Boxes: identical (IoU 1), a quarter overlap (2500 / 17500) and disjoint (0) -> mIoU 0.3810.
  add_test(NAME pose_metrics_tool.miou
           COMMAND pushflow-pose-metrics --results ${data}/results.csv --scene-gt ${data}/000002/scene_gt.json
                   --model ${data}/box.ply --boxes ${data}/roi_boxes.csv
                   --scene-gt-info ${data}/000002/scene_gt_info.json)
  set_tests_properties(pose_metrics_tool.miou PROPERTIES PASS_REGULAR_EXPRESSION "mIoU 0\\.3810 over 3 images")
  # --split scores every scene folder of testdata/ (just 000002): the same figures.
  add_test(NAME pose_metrics_tool.split
           COMMAND pushflow-pose-metrics --results ${data}/results.csv --split ${data} --model ${data}/box.ply
                   --models-info ${data}/models_info.json)
  set_tests_properties(pose_metrics_tool.split PROPERTIES
    PASS_REGULAR_EXPRESSION "1 scenes of .*1 +10 +9 +694\\.4 +20\\.00 +20\\.00 +0\\.7333 +0\\.9000 +30\\.00")
  add_test(NAME pose_metrics_tool.split_and_scene COMMAND pushflow-pose-metrics --results ${data}/results.csv
           --split ${data} --scene-gt ${data}/000002/scene_gt.json --model ${data}/box.ply)
  set_tests_properties(pose_metrics_tool.split_and_scene PROPERTIES WILL_FAIL TRUE)
  add_test(NAME pose_metrics_tool.help COMMAND pushflow-pose-metrics --help)
  set_tests_properties(pose_metrics_tool.help PROPERTIES PASS_REGULAR_EXPRESSION "usage: pushflow-pose-metrics")
  add_test(NAME pose_metrics_tool.missing_argument COMMAND pushflow-pose-metrics --results ${data}/results.csv)
  set_tests_properties(pose_metrics_tool.missing_argument PROPERTIES WILL_FAIL TRUE)
  add_test(NAME pose_metrics_tool.missing_model
           COMMAND pushflow-pose-metrics --results ${data}/results.csv --scene-gt ${data}/000002/scene_gt.json
                   --model ${data}/no_such_model.ply)
  set_tests_properties(pose_metrics_tool.missing_model PROPERTIES WILL_FAIL TRUE)
endif()
