kicklab_library(protocol DEPS kicklab_sexp fmt::fmt Eigen3::Eigen)
