kicklab_library(agent_core DEPS kicklab_robot tomlplusplus::tomlplusplus fmt::fmt)
