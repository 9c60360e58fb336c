# CMA-ES (Hansen's tutorial defaults, box bounds, IPOP restarts) behind the ask/tell interface.
kicklab_library(opt_cmaes DEPS kicklab_opt Eigen3::Eigen)
