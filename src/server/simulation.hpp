#pragma once
// The simulation loop without sockets: it owns the World, the GameState, the agents (their robots, queued
// actions and cached perceptions) and builds every perception. One call to cycle() runs rcssserver3d's
// cycle (rcssserver3d.md 1):
//   (1) apply what the agents and trainers sent since the last cycle: trainer commands, then each agent's
//       messages in arrival order (hinge velocities at once; scene, init and beam queued);
//   (2) hand each agent the perception built at the end of the previous cycle (an in-process agent answers
//       at once; its reply waits in its inbox for the next cycle's step 1, exactly like a TCP reply);
//   (3) scene/init/beam, the BeforeKickOff ball pin, World::step (20 ms), the game clock;
//   (4) build the perceptions for every agent with a robot; a monitor frame every 2nd cycle.
//   (5) the automatic referee (referee/referee.hpp) on the stepped ball and its touches, then the
//       BeforeKickOff ball pin: what they change shows in the next cycle's perceptions.
// So a reply to the perception stamped t first shows in the one stamped t + 0.04, on every path.
// The network layer (server.hpp) only moves bytes in and out: receive(), the perception sink and the
// monitor sink. The sync barrier is a query (sync_state) that the loop waits on.
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "protocol/action.hpp"
#include "protocol/side.hpp"
#include "protocol/trainer.hpp"
#include "referee/game_state.hpp"
#include "referee/referee.hpp"
#include "referee/rules.hpp"
#include "robot/model.hpp"
#include "server/fault_log.hpp"
#include "server/hearing.hpp"
#include "server/inprocess_agent.hpp"
#include "sim/monitor_scene.hpp"
#include "sim/spec.hpp"
#include "sim/vision.hpp"
#include "sim/world.hpp"

namespace kicklab::server {

using AgentId = std::uint64_t;

struct SimulationOptions {
  std::uint64_t seed = 0;
  bool noise = true;                        // vision noise and beam noise
  std::optional<sim::PhysicsMode> physics;  // overrides the spec's mode
  std::optional<sim::SimSpec> spec;         // default_sim_spec() when absent
  std::filesystem::path data_dir;           // robot models (KICKLAB_DATA_DIR when empty)
  std::size_t max_robots = 22;              // 11 a side
  std::optional<referee::RefereeRules> rules;  // the referee's rules (rcssserver3d's defaults when absent)
  int monitor_interval = 2;                 // cycles between monitor frames (0.04 s)
};

// How an agent stands with respect to the sync-mode barrier of the next cycle.
enum class SyncState {
  NotWaitedFor,  // no robot yet (or killed), skipped, or in-process
  Ready,         // sent (syn), or answered during its first 5 perceptor cycles
  Handshake,     // in its first 5 perceptor cycles and silent since its last perception
  Waiting,       // has a robot and has not sent (syn) since the last cycle
};

// A read-only view of one agent, for tests, tools and the benchmark.
struct AgentInfo {
  AgentId id = 0;
  std::string label;  // "127.0.0.1:5555", "inprocess#1"
  bool inprocess = false;
  bool scene_requested = false;  // a valid scene is queued or built
  bool has_robot = false;
  bool killed = false;
  std::optional<sim::RobotId> robot;
  int robot_type = 0;
  protocol::Side side = protocol::Side::None;
  int unum = 0;
  std::string team;
  std::uint64_t perceptions_sent = 0;
  std::uint64_t messages_received = 0;
};

class Simulation {
 public:
  explicit Simulation(SimulationOptions options = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // --- agents -------------------------------------------------------------------------------------------
  AgentId connect(std::string label);  // a new TCP connection: no robot until its scene is applied
  AgentId connect_inprocess(std::unique_ptr<InProcessAgent> agent, std::string label = {});
  void disconnect(AgentId id);  // removes the robot; the id is not reused
  // One framed message from an agent. Decoded and checked now (faults are logged, one line, and returned);
  // applied in the next cycle's step 1. Returns false when the agent is unknown.
  bool receive(AgentId id, std::string_view message);
  // Network-level faults (framing, timeouts) of an agent, logged with the agent's name, rate-limited.
  void report_fault(AgentId id, std::string_view what);
  std::string describe(AgentId id) const;  // label plus team and unum when known

  // --- trainer / monitor ----------------------------------------------------------------------------------
  // One framed trainer message: decoded now (faults logged against `client`), applied at the next cycle
  // start.
  void receive_trainer(std::string_view message, const std::string& client = "trainer");
  bool quit_requested() const { return quit_requested_; }  // after (killsim)
  void request_full_state() { full_state_requested_ = true; }

  // --- the cycle ------------------------------------------------------------------------------------------
  void cycle();
  SyncState sync_state(AgentId id) const;
  // Excludes an agent from the sync barrier until it sends (syn) again.
  void skip(AgentId id);
  bool skipped(AgentId id) const;
  // Every agent the next sync-mode cycle would wait for, with its state (Handshake or Waiting).
  std::vector<std::pair<AgentId, SyncState>> unsynced() const;
  // True while some agent has a robot or a queued scene: in sync mode the loop runs cycles only then.
  bool has_active_agents() const;

  // Where perceptions go (TCP agents; in-process agents are answered inside cycle()).
  using PerceptionSink = std::function<void(AgentId, const std::string&)>;
  void set_perception_sink(PerceptionSink sink) { perception_sink_ = std::move(sink); }
  // Where monitor frames go: (message, is_full_state). Without a sink no monitor text is built (the scene
  // is still kept up to date); setting one makes the next frame a full state.
  using MonitorSink = std::function<void(const std::string&, bool)>;
  void set_monitor_sink(MonitorSink sink);
  bool has_monitor() const { return monitor_ != nullptr; }

  // --- state
  // ------------------------------------------------------------------------------------------------
  double server_time() const { return server_time_; }
  std::uint64_t cycles() const { return cycles_; }
  sim::World& world() { return *world_; }
  const sim::World& world() const { return *world_; }
  referee::GameState& game_state() { return game_; }
  const referee::GameState& game_state() const { return game_; }
  const sim::SimSpec& spec() const { return spec_; }
  const referee::Referee& referee() const { return *referee_; }
  FaultLog& fault_log() { return log_; }
  std::vector<AgentInfo> agents() const;
  std::optional<AgentInfo> agent(AgentId id) const;
  std::optional<AgentId> find_agent(protocol::Side side, int unum) const;
  std::size_t robot_count() const;
  // The ball as the perceptions and the monitor frame built at the end of the last cycle show it: after the
  // step, before BeforeKickOff's pin moves it back to the centre spot (rcssserver3d shows the sunk ball).
  const Eigen::Vector3d& ball_position_shown() const { return ball_shown_; }
  // The perception that step 2 of the next cycle will send (empty before the first one is built).
  const std::string& next_perception(AgentId id) const;

 private:
  struct Agent;
  Agent* find(AgentId id);
  const Agent* find(AgentId id) const;
  const robot::RobotModel& model(int type);
  std::string label_of(const Agent& a) const;
  void fault(const Agent& a, std::string_view what);

  void apply_trainer(const protocol::TrainerCommand& command);
  void apply_actions(Agent& a);
  void send_perceptions();
  void pre_physics();
  void apply_scene(Agent& a, const protocol::SceneAction& scene);
  Eigen::Vector3d build_position() const;
  void apply_init(Agent& a, const protocol::InitAction& init);
  void apply_beam(Agent& a, const protocol::BeamAction& beam);
  void remove_robot(Agent& a);
  void build_perceptions();
  std::vector<referee::BallTouch> ball_touches() const;  // robot-ball contacts of the last step
  std::vector<referee::Player> referee_players() const;  // players with a robot that passed init
  void build_perception(Agent& a);
  void send_monitor();
  const sim::VisionScene& vision_scene();  // built once per cycle, when the first See needs it
  Agent* selected_or(std::optional<int> unum, std::optional<protocol::Side> team);

  SimulationOptions options_;
  sim::SimSpec spec_;
  std::unique_ptr<sim::World> world_;
  std::unique_ptr<sim::MonitorScene> monitor_;  // null when its data cannot be loaded
  referee::GameState game_;
  std::unique_ptr<referee::Referee> referee_;  // the automatic rules, run after the step
  std::mt19937_64 rng_;                        // beam noise
  std::array<std::unique_ptr<robot::RobotModel>, 5> models_;
  std::vector<std::unique_ptr<Agent>> agents_;  // in connection order (deterministic iteration)
  std::unordered_map<AgentId, Agent*> by_id_;
  AgentId next_id_ = 1;
  std::vector<protocol::TrainerCommand> trainer_queue_;
  std::optional<sim::VisionScene> vision_scene_;
  std::vector<Utterance> said_;  // this cycle's say messages
  std::array<int, 2> inits_per_team_{0, 0};
  std::size_t fouls_sent_ = 0;  // referee fouls already written to the monitor stream
  std::optional<AgentId> selected_;
  double server_time_ = 0.0;
  std::uint64_t cycles_ = 0;
  bool quit_requested_ = false;
  bool full_state_requested_ = true;  // the first monitor frame is a full state
  Eigen::Vector3d ball_shown_ = Eigen::Vector3d::Zero();
  PerceptionSink perception_sink_;
  MonitorSink monitor_sink_;
  FaultLog log_;
  std::string empty_;
};

}  // namespace kicklab::server
