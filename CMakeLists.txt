cmake_minimum_required(VERSION 3.25)
project(pushflow VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(PUSHFLOW_NATIVE "Tune for this CPU (-march=native); turn off for portable binaries" ON)
option(PUSHFLOW_WERROR "Treat compiler warnings as errors" OFF)
option(PUSHFLOW_BUILD_TESTS "Build the test suite" ON)
# For quick partial builds: a list of plugin, library and tool folder names to build (empty = all).
set(PUSHFLOW_ONLY "" CACHE STRING "Build only these plugin/lib/tool folders (semicolon list; empty = all)")
# Sanitizer builds (`make sanitize`): every target of the project, tests and plugins included, is compiled and linked
# with -fsanitize=<list>, e.g. address,undefined or thread. The runtime options and suppressions are in
# tools/sanitizers/ (the Makefile passes them through ASAN_OPTIONS, UBSAN_OPTIONS and TSAN_OPTIONS).
set(PUSHFLOW_SANITIZE "" CACHE STRING "Build with these sanitizers (-fsanitize= list: address,undefined or thread)")
# Fuzz harnesses (tests/fuzz, `make fuzz`): libFuzzer needs clang; everything is instrumented for coverage and built
# with PUSHFLOW_SANITIZE (address,undefined unless set otherwise).
option(PUSHFLOW_FUZZ "Build the libFuzzer harnesses in tests/fuzz (needs clang)" OFF)
if(PUSHFLOW_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PUSHFLOW_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ "
      "-DCMAKE_C_COMPILER=clang")
  endif()
  if(NOT PUSHFLOW_SANITIZE)
    set(PUSHFLOW_SANITIZE address,undefined)
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(PUSHFLOW_SANITIZE)
  # Frame pointers and debug info keep the reports' stacks readable (the fuzz build's line tables come from its build
  # type's flags). UBSan reports stay recoverable so that its suppression file applies (UBSAN_OPTIONS=halt_on_error=1
  # makes every report that is not suppressed fatal).
  add_compile_options(-fsanitize=${PUSHFLOW_SANITIZE} -fno-omit-frame-pointer $<$<NOT:$<BOOL:${PUSHFLOW_FUZZ}>>:-g>)
  add_link_options(-fsanitize=${PUSHFLOW_SANITIZE})
endif()

# Everything the project builds lands in one tree so plugins are found next to the CLI.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(PUSHFLOW_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/plugins)

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(Protobuf REQUIRED)
find_package(spdlog REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d dnn)
find_package(Threads REQUIRED)
# ROS 1, optional: PUSHFLOW_HAVE_ROS and pushflow::ros (the ROS plugins build only where it is found).
include(cmake/pushflow_ros.cmake)

# Warnings apply to project code only (targets opt in through pushflow_warnings).
add_library(pushflow_warnings INTERFACE)
# -Wno-maybe-uninitialized: GCC 12 reports false positives inside its own AVX-512 headers under Eigen with
# -march=native (GCC bug 105593); clang (the fuzz build) has no such option.
target_compile_options(pushflow_warnings INTERFACE -Wall -Wextra $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>
  $<$<BOOL:${PUSHFLOW_WERROR}>:-Werror>)
if(PUSHFLOW_NATIVE AND CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(pushflow_warnings INTERFACE -march=native)
endif()
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(pushflow_warnings INTERFACE -O3)
endif()

include(cmake/pushflow.cmake)

if(PUSHFLOW_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(proto)
add_subdirectory(framework)
add_subdirectory(plugins)
add_subdirectory(tools)
if(PUSHFLOW_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(PUSHFLOW_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Install rules, pushflowConfig.cmake and pushflow.pc (plugins outside the tree build against an installed pushflow).
include(cmake/pushflow_install.cmake)
