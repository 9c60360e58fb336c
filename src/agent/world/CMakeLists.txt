kicklab_library(agent_world DEPS kicklab_agent_core kicklab_protocol kicklab_robot Eigen3::Eigen)
