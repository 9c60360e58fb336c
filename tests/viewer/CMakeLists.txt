# The viewer's JavaScript unit tests (monitor decoder, replay seeking), run by Node's built-in test runner.
# Skipped when node is absent. KICKLAB_SHARED_DIR tells them where the reference recordings are.
find_program(NODE node)
if(NODE)
  add_test(NAME viewer_decoder COMMAND ${NODE} --test ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(viewer_decoder PROPERTIES ENVIRONMENT "KICKLAB_SHARED_DIR=${KICKLAB_SHARED_DIR}")
else()
  message(STATUS "node not found: the viewer's JavaScript tests are skipped")
endif()
