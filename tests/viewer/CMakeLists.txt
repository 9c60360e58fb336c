# The viewer's JavaScript unit tests (monitor decoder, replay seeking), run by Node's built-in test runner.
# Skipped when node is absent. KICKLAB_SHARED_DIR tells them where the reference recordings are.
find_program(NODE node)
if(NODE)
  add_test(NAME viewer_decoder COMMAND ${NODE} --test ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(viewer_decoder PROPERTIES ENVIRONMENT "KICKLAB_SHARED_DIR=${KICKLAB_SHARED_DIR}")
else()
  message(STATUS "node not found: the viewer's JavaScript tests are skipped")
endif()

# The viewer end to end in Debian's headless Chromium (playwright-core): replay, live and a damaged replay.
# Skipped (exit 77) when Chromium, playwright-core or the built page is missing.
if(NODE AND TARGET kicklab)
  add_test(NAME viewer_end_to_end
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e_test.sh $<TARGET_FILE:kicklab> ${CMAKE_CURRENT_BINARY_DIR}/e2e)
  set_tests_properties(viewer_end_to_end PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
