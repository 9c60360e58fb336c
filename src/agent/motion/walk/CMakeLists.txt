# The omnidirectional walk engine's trajectory generator (issue 6): parameters and foot targets. Its
# integration (IK, balance feedback, joint control) is agent/motion/walk_controller.
kicklab_library(agent_walk DEPS kicklab_agent_core kicklab_robot Eigen3::Eigen)
