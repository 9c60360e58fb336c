# CLOP (Coulom 2011): quadratic regression with confidence weights, logistic and real-valued outcomes.
kicklab_library(opt_clop DEPS kicklab_opt Eigen3::Eigen)
