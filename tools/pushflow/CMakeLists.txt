add_executable(pushflow main.cpp cli_graph.cpp verb_run.cpp verb_trials.cpp verb_inspect.cpp verb_dot.cpp verb_bench.cpp
               output_path.cpp stop_signals.cpp)
target_link_libraries(pushflow PRIVATE pushflow::runtime pushflow_tool_cli pushflow_warnings)
add_dependencies(pushflow pushflow_plugins)
