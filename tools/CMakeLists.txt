# Every subfolder with a CMakeLists.txt is one tool (the `pushflow` CLI, trainers, dataset and metrics tools).
# pushflow_tool_cli: the command-line parsing they share (CLI11, common/tool_cli.h).
find_package(CLI11 REQUIRED)
add_library(pushflow_tool_cli INTERFACE)
target_include_directories(pushflow_tool_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(pushflow_tool_cli INTERFACE CLI11::CLI11)
pushflow_add_subfolders()
