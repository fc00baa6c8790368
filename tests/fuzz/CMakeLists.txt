# libFuzzer harnesses (-DPUSHFLOW_FUZZ=ON with clang; `make fuzz` configures build/fuzz and runs them through
# run.sh). One <name>_fuzz.cpp each, linked against the project's own reader code; corpus/<name>/ holds its seeds.
set(PUSHFLOW_FUZZ_HARNESSES graph_file set_override image_codec ply_mesh pnn_model code_book bop_json bop_csv mcap_file
  foxglove_client_op)

# The validator harnesses check graphs against the test doubles too (tests/ adds them when the tests are built).
if(NOT PUSHFLOW_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/plugins ${CMAKE_BINARY_DIR}/tests/plugins)
endif()

add_custom_target(pushflow_fuzz)
foreach(name ${PUSHFLOW_FUZZ_HARNESSES})
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name}_fuzz PRIVATE pushflow_warnings)
  add_dependencies(pushflow_fuzz ${name}_fuzz)
endforeach()

target_link_libraries(graph_file_fuzz PRIVATE pushflow::runtime)
target_link_libraries(set_override_fuzz PRIVATE pushflow::runtime)
foreach(name graph_file set_override)
  target_compile_definitions(${name}_fuzz PRIVATE PUSHFLOW_FUZZ_PLUGIN_DIR="${PUSHFLOW_PLUGIN_OUTPUT_DIR}"
    PUSHFLOW_FUZZ_TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/tests/plugins")
  add_dependencies(${name}_fuzz pushflow_plugins)
endforeach()
target_link_libraries(image_codec_fuzz PRIVATE pushflow::sdk opencv_core)
target_link_libraries(ply_mesh_fuzz PRIVATE pushflow::object_model pushflow::pose_metrics)
target_link_libraries(code_book_fuzz PRIVATE pushflow::surface_codes)
target_link_libraries(pnn_model_fuzz PRIVATE pushflow::pnn)
target_link_libraries(bop_json_fuzz PRIVATE pushflow::pose_metrics)
target_link_libraries(bop_csv_fuzz PRIVATE pushflow::pose_metrics)
target_link_libraries(mcap_file_fuzz PRIVATE pushflow::mcap)
# The live view's parser of what a WebSocket client sends (the plugin's own code, from its folder).
target_include_directories(foxglove_client_op_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/plugins/taps/foxglove_bridge)
target_link_libraries(foxglove_client_op_fuzz PRIVATE pushflow_foxglove_bridge_core)

# Writes the binary seeds of corpus/ (a tiny PNN model, code books, images) from the project's own writers:
# `build/fuzz/bin/fuzz_make_seeds tests/fuzz/corpus`.
add_executable(fuzz_make_seeds make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE pushflow_warnings pushflow::pnn pushflow::surface_codes pushflow::sdk
  pushflow::mcap)
add_dependencies(pushflow_fuzz fuzz_make_seeds)
