# The MPPI sampling core: knows control sequences and costs, nothing about robots or boxes.
add_library(pushflow_mppi_core STATIC mppi.cpp)
target_include_directories(pushflow_mppi_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushflow_mppi_core PUBLIC Eigen3::Eigen pushflow::sdk PRIVATE pushflow_warnings)

pushflow_add_test(NAME mppi_core_test SOURCES mppi_core_test.cpp LIBS pushflow_mppi_core)

