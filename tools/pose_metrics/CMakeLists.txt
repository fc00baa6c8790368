# pushflow-pose-metrics: ADD, AUC of ADD (thesis and BOP variants) of a BOP results CSV against BOP ground truth.
add_executable(pushflow-pose-metrics pose_metrics_main.cpp)
target_link_libraries(pushflow-pose-metrics PRIVATE pose_metrics pushflow_warnings)
