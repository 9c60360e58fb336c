kicklab_test(bench DEPS kicklab_bench_scenarios nlohmann_json::nlohmann_json)
# The JSON smoke test runs the kicklab binary itself.
if(TARGET test_bench)
  add_dependencies(test_bench kicklab)
endif()
