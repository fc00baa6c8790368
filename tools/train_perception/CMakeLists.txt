# The perception trainers (Python, PyTorch from Debian, CPU): no build step, only their tests.
if(PUSHFLOW_BUILD_TESTS)
  # The tests import pushflow_tools.perception (tools/pushflow_tools); the scripts they run find it through their
  # folder's link.
  add_test(NAME train_perception_unit
           COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/tests -p "test_*.py" -v)
  set_tests_properties(train_perception_unit PROPERTIES ENVIRONMENT PYTHONPATH=${PROJECT_SOURCE_DIR}/tools)
  add_test(NAME train_perception_end_to_end
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/end_to_end.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(train_perception_end_to_end PROPERTIES TIMEOUT 600)
  # finetune_study.py at a tiny size (130 images, 2 iterations a run): that the study's steps still fit together.
  set(study ${CMAKE_CURRENT_BINARY_DIR}/finetune_tiny)
  add_test(NAME finetune_study_tiny
           COMMAND bash -c "rm -rf '${study}' && /usr/bin/python3 '${CMAKE_CURRENT_SOURCE_DIR}/finetune_study.py' \
                   --out '${study}' --sizes 5 --iterations 2 --images 130 --threads 1 --build-dir '${PROJECT_BINARY_DIR}'")
  set_tests_properties(finetune_study_tiny PROPERTIES TIMEOUT 600 PASS_REGULAR_EXPRESSION "\\| fine-tuned \\| 5 \\| [0-9]+/[0-9]+ \\|")
  # clutter_study.py at a tiny size (130 images a set, 2 iterations): its renders, fine-tune, scores and detector
  # counts still fit together, and its table has every row.
  set(clutter ${CMAKE_CURRENT_BINARY_DIR}/clutter_tiny)
  add_test(NAME clutter_study_tiny
           COMMAND bash -c "rm -rf '${clutter}' && /usr/bin/python3 '${CMAKE_CURRENT_SOURCE_DIR}/clutter_study.py' \
                   --out '${clutter}' --eval-images 130 --train-images 130 --iterations 2 --threads 1 \
                   --build-dir '${PROJECT_BINARY_DIR}'")
  set_tests_properties(clutter_study_tiny PROPERTIES TIMEOUT 600
                       PASS_REGULAR_EXPRESSION "\\| fine-tuned with clutter \\| unseen \\| [0-9]+/[0-9]+ \\|.*\\| full frame \\| unseen \\| [0-9]+ \\| [0-9]+ \\|")
endif()
