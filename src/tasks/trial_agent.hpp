#pragma once
// The one kicklab agent a task runs on the embedded simulator: number 1 of a named team, of the task's
// robot type, data folder and seed (its world model's random choices follow the task's seed).
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>

#include "agent/agent.hpp"

namespace kicklab::tasks {

inline agent::AgentConfig trial_agent_config(std::string team, int robot_type,
                                             const std::filesystem::path& data_dir, std::uint64_t seed) {
  agent::AgentConfig config;
  config.team = std::move(team);
  config.unum = 1;
  config.robot_type = robot_type;
  config.data_dir = data_dir;
  config.seed = seed;
  return config;
}

}  // namespace kicklab::tasks
