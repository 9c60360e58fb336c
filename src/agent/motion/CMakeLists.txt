# Joint control, the skill language and its player, the walk's integration (walk_controller), the motion
# manager. Uses the world's representations
# (plain structs in agent/world/representations.hpp) only as headers, so it does not link agent_world.
kicklab_library(agent_motion DEPS kicklab_agent_walk kicklab_agent_param_kick kicklab_agent_ik_kick kicklab_agent_core kicklab_robot kicklab_protocol Eigen3::Eigen fmt::fmt)
