# Paper reproductions: one command runs an experiment end to end (optimizations, test trials) and prints the
# paper's table beside kicklab's, writing its figures and a results file under a run folder.
kicklab_library(experiments DEPS kicklab_tasks kicklab_opt_run kicklab_opt_plot kicklab_opt nlohmann_json::nlohmann_json fmt::fmt)
# Until the kick-distance task is built (issue 8 lands it beside this), the kick experiment reports that it
# is missing instead of failing to link the binary.
if(EXISTS ${PROJECT_SOURCE_DIR}/src/tasks/kick_distance_task.cpp)
  target_compile_definitions(kicklab_experiments PRIVATE KICKLAB_HAVE_KICK_DISTANCE_TASK=1)
endif()
