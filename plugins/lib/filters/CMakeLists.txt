# Planar pose filters (Kalman and unscented Kalman) used by the state estimator; Eigen only, no SDK types.
add_library(pushflow_filters STATIC
  angles.cpp
  planar_motion_model.cpp
  planar_pose_filter.cpp
  constant_velocity_kf.cpp
  body_velocity_ukf.cpp)
# Included as "filters/<header>.h".
target_include_directories(pushflow_filters PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(pushflow_filters PUBLIC Eigen3::Eigen PRIVATE pushflow_warnings)

pushflow_add_test(NAME filters_test SOURCES filters_test.cpp LIBS pushflow_filters)
