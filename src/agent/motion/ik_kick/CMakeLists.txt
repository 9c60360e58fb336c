# UT Austin Villa's IK kick engine (paper 001 section 5.1, issue 8): the cubic Hermite spline through the
# kicking foot's waypoints and the curve's evaluation relative to the ball. The skill language reads the
# curves (agent/motion skill_parser) and the skill player follows them.
kicklab_library(agent_ik_kick DEPS kicklab_agent_core kicklab_robot Eigen3::Eigen fmt::fmt)
