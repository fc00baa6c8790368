# pushflow-train-pnn: trains the box dynamics ensemble from step logs.
add_executable(pushflow_train_pnn train_pnn_main.cpp)
target_link_libraries(pushflow_train_pnn PRIVATE pushflow_pnn pushflow_warnings)
set_target_properties(pushflow_train_pnn PROPERTIES OUTPUT_NAME pushflow-train-pnn)

# pushflow-collect-pushes: randomized pushes in the simulated world, written as step logs for the trainer.
if(TARGET pushflow_sim)
  add_executable(pushflow_collect_pushes collect_pushes.cpp push_policies.cpp)
  target_link_libraries(pushflow_collect_pushes PRIVATE pushflow_sim pushflow_pnn pushflow_warnings)
  set_target_properties(pushflow_collect_pushes PROPERTIES OUTPUT_NAME pushflow-collect-pushes)
endif()

# pushflow-evaluate-mppi: closed-loop pushing trials with the controller on the ground-truth state.
if(TARGET pushflow_sim AND TARGET pushflow_mppi_push)
  add_executable(pushflow_evaluate_mppi evaluate_mppi.cpp)
  target_link_libraries(pushflow_evaluate_mppi PRIVATE pushflow_sim pushflow_mppi_push pushflow_warnings)
  set_target_properties(pushflow_evaluate_mppi PROPERTIES OUTPUT_NAME pushflow-evaluate-mppi)
endif()
