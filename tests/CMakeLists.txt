include(GoogleTest)

# Test support: where the shared reference folder is (or that it is absent, so tests skip).
add_library(kicklab_testing STATIC support/shared_dir.cpp)
target_include_directories(kicklab_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(kicklab_testing PUBLIC GTest::gtest)
target_compile_definitions(kicklab_testing PRIVATE
  KICKLAB_SHARED_DIR="${KICKLAB_SHARED_DIR}"
  KICKLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  KICKLAB_BINARY_DIR="${PROJECT_BINARY_DIR}")
kicklab_warnings(kicklab_testing)

add_subdirectory(layering)
add_subdirectory(sexp)
add_subdirectory(protocol)
add_subdirectory(robot)
add_subdirectory(agent_core)
add_subdirectory(agent_motion)
add_subdirectory(sim)
add_subdirectory(referee)
add_subdirectory(server)
add_subdirectory(rules)
add_subdirectory(match)
add_subdirectory(agent_world)
add_subdirectory(viewer)
add_subdirectory(replay)
add_subdirectory(web)
add_subdirectory(fuzz)
add_subdirectory(bench)
add_subdirectory(agent)
add_subdirectory(agent_getup)
add_subdirectory(agent_walk)
add_subdirectory(agent_walk_sim)
add_subdirectory(agent_behavior)
