pushflow_add_plugin(NAME pose_accuracy SOURCES pose_accuracy.cpp LIBS pose_metrics pushflow_surface_codes)
target_compile_definitions(pushflow_plugin_pose_accuracy PRIVATE
  PUSHFLOW_DEFAULT_OBJECT_MODEL="${PROJECT_SOURCE_DIR}/plugins/sim_world/assets/obj_000001.ply")
