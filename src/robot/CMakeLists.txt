kicklab_library(robot DEPS kicklab_sexp Eigen3::Eigen tomlplusplus::tomlplusplus fmt::fmt)
