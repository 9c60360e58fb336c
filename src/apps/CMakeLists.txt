# The `kicklab` program: one binary, one subcommand per file (cmd_*.cpp).
file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(kicklab ${app_srcs})
target_link_libraries(kicklab PRIVATE kicklab_match kicklab_web kicklab_tasks kicklab_experiments kicklab_agent kicklab_opt_run kicklab_opt_plot kicklab_bench_scenarios CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt)
target_include_directories(kicklab PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR})
kicklab_warnings(kicklab)
# The built viewer page (the `viewer` target, npm run build) is served from the build folder by default.
target_compile_definitions(kicklab PRIVATE KICKLAB_VIEWER_DIR="${PROJECT_BINARY_DIR}/viewer")
set_target_properties(kicklab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
get_property(with_viewer GLOBAL PROPERTY KICKLAB_VIEWER_WITH_KICKLAB)
if(with_viewer)
  add_dependencies(kicklab viewer)
endif()
