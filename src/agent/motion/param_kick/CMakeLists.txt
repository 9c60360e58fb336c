# Jouandeau & Hugel's parametrised three-position kick (paper 000, issue 8): its parameters (Table II) and
# the trajectory generator of its phases (Table I). Joint control and the motion layer's integration are in
# agent/motion.
kicklab_library(agent_param_kick DEPS kicklab_agent_core kicklab_robot Eigen3::Eigen fmt::fmt)
