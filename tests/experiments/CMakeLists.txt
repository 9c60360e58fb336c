kicklab_test(experiments DEPS kicklab_experiments kicklab_tasks nlohmann_json::nlohmann_json)
# kick_table4_cli_test.cpp runs `kicklab experiment kick-table4 --quick --json` and `kicklab bench kick`.
if(TARGET test_experiments)
  add_dependencies(test_experiments kicklab)
endif()
