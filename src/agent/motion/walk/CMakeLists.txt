# The omnidirectional walk engine's trajectory generator (issue 6): parameters and foot targets. Its
# integration into the motion manager (IK, joint control, balance feedback) lives elsewhere.
kicklab_library(agent_walk DEPS kicklab_agent_core kicklab_robot Eigen3::Eigen)
