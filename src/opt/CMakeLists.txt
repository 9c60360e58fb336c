# Black-box optimization, independent of the simulator (tasks/ supplies the trials). One library per
# concern: the shared contracts (search space, ask/tell, evaluator, task file) here, then each optimizer,
# the evaluators and the run loop in their own folders.
kicklab_library(opt DEPS nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
add_subdirectory(cmaes)
add_subdirectory(clop)
add_subdirectory(evolution)
add_subdirectory(eval)
add_subdirectory(run)
add_subdirectory(plot)
