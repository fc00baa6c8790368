# The learned object dynamics model: a probabilistic MLP ensemble (PETS style), its model file, its trainer, and
# batched propagation for sampling-based control.
add_library(pushflow_pnn STATIC
  push_features.cpp
  mlp.cpp
  ensemble.cpp
  model_file.cpp
  normal_sampler.cpp
  propagator.cpp
  step_log.cpp
  trainer.cpp
  evaluation.cpp
  push_state_msg.cpp
  robot_kinematics.cpp)
add_library(pushflow::pnn ALIAS pushflow_pnn)
target_include_directories(pushflow_pnn PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushflow_pnn PUBLIC Eigen3::Eigen pushflow::sdk PRIVATE pushflow_warnings)
# GCC 12 reports (maybe-)uninitialized values inside its own AVX-512 intrinsics headers when Eigen's vectorized
# exp/log/sin/tanh are inlined with -march=native (a false positive on _mm512_undefined_*); it must not fail -Werror
# builds, here or in code that includes these headers.
target_compile_options(pushflow_pnn PUBLIC $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized -Wno-uninitialized>)

pushflow_add_test(NAME pnn_test SOURCES pnn_test.cpp LIBS pushflow_pnn)
