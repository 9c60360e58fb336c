# Paper reproductions: one command runs an experiment end to end (optimizations, test trials) and prints the
# paper's table beside kicklab's, writing its figures and a results file under a run folder.
kicklab_library(experiments DEPS kicklab_tasks kicklab_opt_run kicklab_opt_plot kicklab_opt nlohmann_json::nlohmann_json fmt::fmt)
