# The run loop (run folder, history, checkpoint, anytime stop, resume) and optimizers by name.
kicklab_library(opt_run DEPS kicklab_opt kicklab_opt_cmaes kicklab_opt_clop kicklab_opt_evolution kicklab_opt_eval
                spdlog::spdlog fmt::fmt)
