# pushflow-train-pnn: trains the box dynamics ensemble from step logs.
add_executable(pushflow_train_pnn train_pnn_main.cpp)
target_link_libraries(pushflow_train_pnn PRIVATE pushflow_pnn pushflow_tool_cli pushflow_warnings)
set_target_properties(pushflow_train_pnn PROPERTIES OUTPUT_NAME pushflow-train-pnn)

# pushflow-collect-pushes: randomized pushes in the simulated world, written as step logs for the trainer.
if(TARGET pushflow_sim)
  add_executable(pushflow_collect_pushes collect_pushes.cpp push_policies.cpp)
  target_link_libraries(pushflow_collect_pushes PRIVATE pushflow_sim pushflow_pnn pushflow_tool_cli pushflow_warnings)
  set_target_properties(pushflow_collect_pushes PROPERTIES OUTPUT_NAME pushflow-collect-pushes)
endif()

# pushflow-evaluate-mppi: closed-loop pushing trials with the controller on the ground-truth state.
if(TARGET pushflow_sim AND TARGET pushflow::mppi)
  add_executable(pushflow_evaluate_mppi evaluate_mppi.cpp)
  target_link_libraries(pushflow_evaluate_mppi PRIVATE pushflow_sim pushflow::mppi pushflow_tool_cli pushflow_warnings)
  set_target_properties(pushflow_evaluate_mppi PROPERTIES OUTPUT_NAME pushflow-evaluate-mppi)
endif()

# Command-line checks: a short training run on the held-out pushes writes a model that --evaluate can read, and bad
# arguments fail with a non-zero exit.
if(PUSHFLOW_BUILD_TESTS)
  set(heldout_log ${PROJECT_SOURCE_DIR}/plugins/loop/mppi/test_assets/pushes_heldout.csv)
  add_test(NAME train_pnn_cli_trains_a_small_model
    COMMAND pushflow_train_pnn --out ${CMAKE_CURRENT_BINARY_DIR}/cli_test.pnn --epochs 2 --hidden 8 --batch 64
            ${heldout_log})
  add_test(NAME train_pnn_cli_evaluates_the_model
    COMMAND pushflow_train_pnn --evaluate ${CMAKE_CURRENT_BINARY_DIR}/cli_test.pnn ${heldout_log})
  set_tests_properties(train_pnn_cli_evaluates_the_model PROPERTIES
    DEPENDS train_pnn_cli_trains_a_small_model PASS_REGULAR_EXPRESSION "20-step: position error mean")
  add_test(NAME train_pnn_cli_refuses_bad_arguments COMMAND pushflow_train_pnn --out x.pnn --hidden 0 ${heldout_log})
  add_test(NAME train_pnn_cli_refuses_a_missing_log COMMAND pushflow_train_pnn --out x.pnn /nonexistent.csv)
  set_tests_properties(train_pnn_cli_refuses_bad_arguments PROPERTIES PASS_REGULAR_EXPRESSION "--hidden needs")
  set_tests_properties(train_pnn_cli_refuses_a_missing_log PROPERTIES WILL_FAIL TRUE)
  if(TARGET pushflow_evaluate_mppi)
    # Two pushes to (5, 0) with the shipped model: both succeed and end, on average, within 0.1 m of the goal.
    add_test(NAME evaluate_mppi_cli_pushes_to_the_goal
      COMMAND pushflow_evaluate_mppi --model ${PROJECT_SOURCE_DIR}/plugins/assets/pnn_box.pnn --trials 2
              --goal 5,0)
    set_tests_properties(evaluate_mppi_cli_pushes_to_the_goal PROPERTIES
      PASS_REGULAR_EXPRESSION "goal \\(5.0, 0.0\\): success 2/2 \\(100.0%\\), final distance 0\\.0")
    add_test(NAME evaluate_mppi_cli_refuses_bad_numbers
      COMMAND pushflow_evaluate_mppi --model x.pnn --cost-alignment lots)
    set_tests_properties(evaluate_mppi_cli_refuses_bad_numbers PROPERTIES
      PASS_REGULAR_EXPRESSION "--cost-alignment needs a finite number, got 'lots'")
  endif()
endif()
