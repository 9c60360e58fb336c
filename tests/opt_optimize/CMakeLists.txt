kicklab_test(opt_optimize DEPS kicklab_tasks kicklab_opt_run nlohmann_json::nlohmann_json)
# The acceptance tests run the kicklab binary (`kicklab optimize`, under mpirun too).
if(TARGET test_opt_optimize)
  add_dependencies(test_opt_optimize kicklab)
  target_compile_definitions(test_opt_optimize PRIVATE KICKLAB_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
