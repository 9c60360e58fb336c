kicklab_test(experiments DEPS kicklab_experiments kicklab_tasks nlohmann_json::nlohmann_json)
# kick_table4_cli_test.cpp runs `kicklab experiment kick-table4 --quick --json` and `kicklab bench kick`.
# walk_progression_cli_test.cpp runs `kicklab experiment walk-progression --quick`, under mpirun too.
if(TARGET test_experiments)
  add_dependencies(test_experiments kicklab)
  target_compile_definitions(test_experiments PRIVATE KICKLAB_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
