# The agent: one library per concern, lowest first. core < world < motion < behavior < agent (the runtime
# that wires them and speaks the protocol). The agent never includes the simulator (tests/layering).
add_subdirectory(core)
add_subdirectory(world)
add_subdirectory(motion/walk)
add_subdirectory(motion/param_kick)
add_subdirectory(motion/ik_kick)
add_subdirectory(motion)
add_subdirectory(behavior)
# The runtime: Agent (perception string in, action string out) and its TCP client (standalone asio, as the
# server uses).
kicklab_library(agent DEPS kicklab_agent_behavior kicklab_agent_motion kicklab_agent_world kicklab_agent_core
                kicklab_protocol Threads::Threads)
