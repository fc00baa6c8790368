# RANSAC PnP (P3P hypotheses + Levenberg-Marquardt refinement) for calibrated pinhole cameras.
add_library(pushflow_pnp_solver STATIC
  p3p.cpp
  pose_refiner.cpp
  inlier_scoring.cpp
  configuration_check.cpp
  pnp_ransac.cpp)
add_library(pushflow::pnp_solver ALIAS pushflow_pnp_solver)
target_include_directories(pushflow_pnp_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushflow_pnp_solver PUBLIC Eigen3::Eigen pushflow::camera PRIVATE pushflow_warnings)

pushflow_add_test(NAME pnp_solver_test SOURCES pnp_solver_test.cpp LIBS pushflow_pnp_solver)

# Speed and accuracy against OpenCV's solvePnPRansac on identical data (prints a table; not a ctest test).
add_executable(pnp_solver_benchmark pnp_solver_benchmark.cpp)
target_link_libraries(pnp_solver_benchmark PRIVATE pushflow_pnp_solver pushflow::sdk pushflow_warnings opencv_core opencv_calib3d)
