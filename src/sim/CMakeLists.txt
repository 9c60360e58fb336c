kicklab_library(sim DEPS kicklab_protocol kicklab_robot PkgConfig::ODE Eigen3::Eigen tomlplusplus::tomlplusplus fmt::fmt)
