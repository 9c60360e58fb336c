# Benchmarks: Google Benchmark micro-benchmarks and whole-scenario runs (kicklab bench ...).

# The timed scenarios behind `kicklab bench sim` (linked by src/apps).
file(GLOB bench_scenario_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/*.cpp)
add_library(kicklab_bench_scenarios STATIC ${bench_scenario_srcs})
target_include_directories(kicklab_bench_scenarios PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(kicklab_bench_scenarios PUBLIC kicklab_server nlohmann_json::nlohmann_json fmt::fmt
                                              Threads::Threads)
# The build type goes into the report: a Debug build is no measurement.
target_compile_definitions(kicklab_bench_scenarios PRIVATE KICKLAB_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
kicklab_warnings(kicklab_bench_scenarios)

# Micro-benchmarks of the hot paths (built, not run by `make test`): ./bench/bench_micro
find_package(benchmark QUIET)
if(benchmark_FOUND)
  file(GLOB bench_micro_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/micro/*.cpp)
  add_executable(bench_micro ${bench_micro_srcs})
  target_include_directories(bench_micro PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(bench_micro PRIVATE kicklab_server kicklab_agent_behavior benchmark::benchmark
                                            benchmark::benchmark_main)
  kicklab_warnings(bench_micro)
else()
  message(STATUS "Google Benchmark not found: bench_micro is not built (scripts/install-deps.sh installs it)")
endif()
