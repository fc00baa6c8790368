# A plugin built outside the pushflow tree: find the installed SDK, add the plugin, done.
cmake_minimum_required(VERSION 3.25)
project(moving_average_plugin LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(pushflow 0.1 REQUIRED)

# -> build/plugins/libpushflow_moving_average.so (target pushflow_plugin_moving_average); `cmake --install`
# puts it into <prefix>/lib/pushflow/plugins, where an installed `pushflow` in that prefix finds it by itself.
pushflow_add_plugin(NAME moving_average NODE_SOURCES moving_average_node.cpp)
target_compile_options(pushflow_moving_average_core PRIVATE -Wall -Wextra)
