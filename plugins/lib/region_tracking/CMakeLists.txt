# The region tracker (Stoiber et al., SRT3D, written here from the paper): its sparse viewpoint contour model, built
# from the object's mesh by ray casting and kept as a .pfcontour asset, and the tracker that refines a seed pose from
# the colour statistics along correspondence lines across the projected contour.
add_library(pushflow_region_tracking STATIC src/contour_model.cpp src/region_tracker.cpp)
add_library(pushflow::region_tracking ALIAS pushflow_region_tracking)
target_include_directories(pushflow_region_tracking PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushflow_region_tracking
  PUBLIC pushflow::sdk pushflow::object_model pushflow::camera Eigen3::Eigen opencv_core
  PRIVATE opencv_imgproc pushflow_warnings)

pushflow_add_test(NAME region_tracking_test
  SOURCES test/contour_model_test.cpp test/region_tracker_test.cpp
  LIBS pushflow_region_tracking pushflow_sim)
