kicklab_test(opt_eval DEPS kicklab_opt_eval nlohmann_json::nlohmann_json)

# The MPI test program that test_opt_eval starts under mpirun (not globbed into the gtest binary).
add_executable(test_mpi_eval_prog mpi_prog/main.cpp)
target_include_directories(test_mpi_eval_prog PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_mpi_eval_prog PRIVATE kicklab_opt_eval nlohmann_json::nlohmann_json)
kicklab_warnings(test_mpi_eval_prog)
if(TARGET test_opt_eval)
  add_dependencies(test_opt_eval test_mpi_eval_prog)
  target_compile_definitions(test_opt_eval PRIVATE KICKLAB_MPIEXEC="${MPIEXEC_EXECUTABLE}"
                             KICKLAB_MPI_EVAL_PROG="$<TARGET_FILE:test_mpi_eval_prog>")
endif()
