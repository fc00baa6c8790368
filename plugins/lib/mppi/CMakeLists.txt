# MPPI: the sampling core (mppi/mppi.h: control sequences and costs, nothing about robots or boxes) and the pushing
# problem the mppi plugin and pushflow-evaluate-mppi solve with it (mppi/push_rollout.h: unicycle robot kinematics
# and the learned box ensemble; mppi/planned_rollout.h: the plan as the plugin's `rollout` output).
add_library(pushflow_mppi STATIC contact.cpp mppi.cpp push_rollout.cpp)
add_library(pushflow::mppi ALIAS pushflow_mppi)
target_include_directories(pushflow_mppi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushflow_mppi PUBLIC pushflow::pnn pushflow::sdk Eigen3::Eigen PRIVATE pushflow_warnings)

pushflow_add_test(NAME mppi_core_test SOURCES mppi_core_test.cpp contact_test.cpp LIBS pushflow::mppi)
