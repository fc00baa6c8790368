# Tests against the reference clients of Foxglove and MCAP: npm packages pinned in package-lock.json, installed by
# `npm ci --prefix tests/js` (which `make test` runs). Each test is one Node.js script of this folder, run with the
# pushflow CLI and the source tree as its first two arguments. Without Node.js or the installed packages the tests
# are still registered, and report themselves skipped.
find_program(PUSHFLOW_NODE_BIN node)
function(pushflow_add_js_test name script)
  if(PUSHFLOW_NODE_BIN AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node_modules)
    add_test(NAME ${name} COMMAND ${PUSHFLOW_NODE_BIN} ${CMAKE_CURRENT_SOURCE_DIR}/${script}
             $<TARGET_FILE:pushflow> ${PROJECT_SOURCE_DIR} ${ARGN})
  else()
    add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -E echo "skipped: no node or no tests/js/node_modules")
    set_tests_properties(${name} PROPERTIES SKIP_REGULAR_EXPRESSION "skipped: ")
  endif()
  set_tests_properties(${name} PROPERTIES LABELS js TIMEOUT 240
    ENVIRONMENT "PUSHFLOW_PLUGIN_PATH=${CMAKE_BINARY_DIR}/plugins")
endfunction()

# Registered below as each script lands: pushflow_add_js_test(<ctest name> <script>.mjs [more arguments]).
pushflow_add_js_test(mcap.reference_reader mcap_reader_test.mjs)
pushflow_add_js_test(foxglove_bridge.reference_client foxglove_client_test.mjs)
