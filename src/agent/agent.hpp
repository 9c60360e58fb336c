#pragma once
// kicklab's agent: one object per player that reads the perception string of each cycle and answers with
// the action string, with nothing else between it and the server. The same object plays over TCP
// (`kicklab agent`, tcp_client.hpp) against kicklab's server or a real rcssserver3d, and in-process inside
// kicklab's server (match/ wraps it as a server::InProcessAgent), with identical behaviour.
//
// Each cycle: parse -> WorldModel::update (with last cycle's odometry) -> behaviour -> MotionManager ->
// hinge velocities of every joint (every cycle: a lost message in real-time mode then costs one cycle, not a
// joint left running); plus (init ...) on the first perception, (beam ...) when the behaviour asks and the
// play mode allows, (say ...) and (syn). The module order is checked at construction (core/module.hpp).
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "agent/core/parameters.hpp"
#include "agent/world/representations.hpp"

namespace kicklab::agent {

class WorldModel;
class MotionManager;
class BasicPlayer;
class Behavior;
class IkKicks;

struct AgentConfig {
  std::string team = "kicklab";
  int unum = 0;          // 0: the server picks
  int robot_type = 0;    // 0..4 (nao_hetero.rsg)
  std::vector<std::filesystem::path> param_files;  // overlays after the defaults (core/parameters.hpp)
  // TOML text overlaid after param_files (an optimizer's candidate: only declared keys), named "candidate"
  // in errors; empty: none.
  std::string param_overlay;
  // Walk parameter layers applied last to every walk set (motion/walk/walk_sets.hpp), e.g. an optimizer's.
  std::vector<std::filesystem::path> walk_files;
  // TOML text layered last on one walk set (set name -> text): an optimizer's candidate for the set it learns.
  std::map<std::string, std::string> walk_set_layers;
  std::filesystem::path data_dir;                  // KICKLAB_DATA_DIR when empty
  std::uint64_t seed = 0;                          // the world model's random choices
  bool sync = true;                                // append (syn) to every reply (harmless in real time)
};

class Agent {
 public:
  // Throws on a bad configuration (team name, unum, type), parameter, skill or data file (naming it), and
  // ModuleOrderError when the pipeline's modules do not fit together.
  explicit Agent(AgentConfig config);
  ~Agent();
  Agent(const Agent&) = delete;
  Agent& operator=(const Agent&) = delete;

  // The first message: (scene rsg/agent/nao/nao_hetero.rsg <type>).
  std::string connect();
  // The reply to one perception. A malformed perception is counted (faults()) and answered with (syn)
  // only, keeping the last good state.
  std::string act(std::string_view perception);

  const WorldModel& world() const;
  const MotionManager& motion() const;
  const Parameters& parameters() const;
  const BasicPlayer& behavior() const;
  // The behaviour the player runs while upright (BasicPlayer::set_task): a walk course, goToTarget, ...
  void set_task(std::unique_ptr<Behavior> task);
  // The IK kicks of this robot (built on first use from the agent's model, skills and parameters; they live
  // as long as the agent, so a task may hold them).
  const IkKicks& ik_kicks();
  const AgentConfig& config() const { return config_; }
  std::uint64_t cycles() const { return cycles_; }
  std::uint64_t faults() const { return faults_; }
  // Server cycles without a perception for us: the sum over consecutive perceptions of (gap / 0.02 s) - 1
  // (real-time mode when the agent or the network was slow; 0 in sync mode).
  std::uint64_t lost_cycles() const { return lost_cycles_; }
  // The pipeline as text (core/module.hpp describe_modules), for `kicklab agent --print-modules`.
  std::string describe_modules() const;

 private:
  struct Impl;
  AgentConfig config_;
  std::unique_ptr<Impl> impl_;
  std::uint64_t cycles_ = 0, faults_ = 0, lost_cycles_ = 0;
};

}  // namespace kicklab::agent
