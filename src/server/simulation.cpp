#include "server/simulation.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <type_traits>
#include <variant>

#include "protocol/perception.hpp"
#include "referee/team_composition.hpp"
#include "server/placement.hpp"
#include "sim/vision.hpp"

namespace kicklab::server {

using protocol::Side;

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr const char* kNaoRsg = "rsg/agent/nao/nao.rsg";
constexpr const char* kNaoHeteroRsg = "rsg/agent/nao/nao_hetero.rsg";
// rcssserver3d counts an agent as synced during its first 5 perceptor cycles (IsSynced), leaving room for
// the scene/init/beam handshake.
constexpr std::uint64_t kHandshakeCycles = 5;
// Where the RSG builds a robot before init moves it (rcssserver3d.md 2.2).
const Eigen::Vector3d kBuildPosition(0.0, -1.0, 1.5);

// A generator per robot, derived from the seed and the robot's creation number, so the noise one robot sees
// does not depend on the others.
std::mt19937_64 derived_rng(std::uint64_t seed, std::uint64_t stream) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(stream), static_cast<std::uint32_t>(stream >> 32), 0x5eedu};
  return std::mt19937_64(seq);
}

std::string join_faults(const std::vector<protocol::ActionFault>& faults) {
  std::string out;
  const std::size_t shown = std::min<std::size_t>(faults.size(), 3);
  for (std::size_t i = 0; i < shown; ++i) {
    if (i) out += "; ";
    out += fmt::format("at byte {}: {}", faults[i].offset, faults[i].what);
  }
  if (faults.size() > shown) out += fmt::format("; and {} more", faults.size() - shown);
  return out;
}

}  // namespace

struct Simulation::Agent {
  AgentId id = 0;
  std::string label;
  std::unique_ptr<InProcessAgent> inprocess;

  std::vector<protocol::Action> inbox;  // checked messages since the last cycle, in arrival order
  bool syn = false;
  bool message_since_perception = false;
  bool skipped = false;
  std::uint64_t perceptions_sent = 0;
  std::uint64_t perceptions_built = 0;
  std::uint64_t messages_received = 0;

  // Deferred to the next PrePhysicsUpdate, in order.
  using Deferred = std::variant<protocol::SceneAction, protocol::InitAction, protocol::BeamAction>;
  std::vector<Deferred> deferred;
  bool scene_requested = false;  // a valid scene is queued or built
  int robot_type = 0;
  std::optional<sim::RobotId> robot;
  bool killed = false;
  std::optional<sim::VisionPerceptor> vision;
  std::mt19937_64 vision_rng;

  Side side = Side::None;
  int unum = 0;
  std::string team;
  bool announce_team = false;  // the next GS carries unum and team
  double battery = 100.0;

  HearingCapacity hearing;
  std::optional<std::string> say;

  std::string next_perception;  // built at the end of the previous cycle, sent in step 2
  // rcssserver3d builds a robot one step before its first perception: none is built in the cycle of the
  // scene.
  bool built_this_cycle = false;
};

Simulation::Simulation(SimulationOptions options)
    : options_(std::move(options)),
      spec_(options_.spec ? *options_.spec : sim::default_sim_spec()),
      rng_(derived_rng(options_.seed, 0)) {
  if (options_.physics) spec_.physics.mode = *options_.physics;
  if (!options_.noise) spec_.vision.noise = false;
  world_ = std::make_unique<sim::World>(spec_, options_.seed);
  const referee::RefereeRules rules = options_.rules.value_or(referee::RefereeRules{});
  game_ = referee::GameState(referee::GameRules{rules.half_time, rules.single_half});
  referee_ = std::make_unique<referee::Referee>(spec_, rules, derived_rng(options_.seed, 1)());
  try {
    monitor_ = std::make_unique<sim::MonitorScene>(sim::default_monitor_scene_data(options_.data_dir));
    // The header's rule parameters say the rules this game is played with (e.g. a shorter half).
    for (auto& [name, value] : monitor_->game().parameters) {
      if (name == "RuleHalfTime") value = rules.half_time;
      if (name == "RuleGoalPauseTime") value = rules.goal_pause;
      if (name == "RuleKickInPauseTime") value = rules.kick_in_pause;
      if (name == "FreeKickDistance") value = rules.free_kick_distance;
      if (name == "AgentRadius") value = rules.agent_radius;
      if (name == "PassModeMinOppBallDist") value = rules.pass_mode_min_opp_ball_dist;
      if (name == "PassModeDuration") value = rules.pass_mode_duration;
    }
  } catch (const std::exception& e) {
    spdlog::error("monitor scene data: {}; the monitor port sends nothing", e.what());
  }
}

Simulation::~Simulation() = default;

// --- agents
// --------------------------------------------------------------------------------------------------

Simulation::Agent* Simulation::find(AgentId id) {
  auto it = by_id_.find(id);
  return it == by_id_.end() ? nullptr : it->second;
}

const Simulation::Agent* Simulation::find(AgentId id) const {
  auto it = by_id_.find(id);
  return it == by_id_.end() ? nullptr : it->second;
}

const robot::RobotModel& Simulation::model(int type) {
  auto& slot = models_.at(static_cast<std::size_t>(type));
  if (!slot) slot = std::make_unique<robot::RobotModel>(robot::load_nao(type, options_.data_dir));
  return *slot;
}

AgentId Simulation::connect(std::string label) {
  auto a = std::make_unique<Agent>();
  a->id = next_id_++;
  a->label = std::move(label);
  by_id_[a->id] = a.get();
  agents_.push_back(std::move(a));
  return agents_.back()->id;
}

AgentId Simulation::connect_inprocess(std::unique_ptr<InProcessAgent> agent, std::string label) {
  const AgentId id = connect(label.empty() ? fmt::format("inprocess#{}", next_id_) : std::move(label));
  Agent* a = find(id);
  a->inprocess = std::move(agent);
  receive(id, a->inprocess->connect());
  return id;
}

void Simulation::disconnect(AgentId id) {
  Agent* a = find(id);
  if (!a) return;
  remove_robot(*a);
  if (selected_ == id) selected_.reset();
  log_.forget(a->label);
  by_id_.erase(id);
  agents_.erase(std::remove_if(agents_.begin(), agents_.end(), [id](const auto& p) { return p->id == id; }),
                agents_.end());
}

std::string Simulation::label_of(const Agent& a) const {
  if (a.side == Side::None) return a.label;
  return fmt::format("{} ({} {} #{})", a.label, a.team, protocol::side_name_lower(a.side), a.unum);
}

std::string Simulation::describe(AgentId id) const {
  const Agent* a = find(id);
  return a ? label_of(*a) : fmt::format("agent#{}", id);
}

void Simulation::fault(const Agent& a, std::string_view what) { log_.report(label_of(a), what); }

void Simulation::report_fault(AgentId id, std::string_view what) {
  if (const Agent* a = find(id)) {
    fault(*a, what);
  } else {
    log_.report(fmt::format("agent#{}", id), what);
  }
}

bool Simulation::receive(AgentId id, std::string_view message) {
  Agent* a = find(id);
  if (!a) return false;
  ++a->messages_received;
  a->message_since_perception = true;
  std::vector<protocol::ActionFault> faults;
  protocol::Action action = protocol::decode_action(message, faults);

  // Checks that need the agent's state (decode_action knows no robot model).
  if (action.scene) {
    const auto& s = *action.scene;
    int type = -1;
    if (s.rsg == kNaoRsg) {
      type = 0;
    } else if (s.rsg == kNaoHeteroRsg) {
      type = s.type.value_or(0);
    }
    if (a->scene_requested) {
      faults.push_back({0, "scene: the robot already exists; ignored"});
      action.scene.reset();
    } else if (type < 0 || type > 4) {
      faults.push_back({0, s.rsg == kNaoHeteroRsg
                               ? fmt::format("scene: robot type {} is not 0..4", type)
                               : fmt::format("scene: unknown robot description '{}'", s.rsg)});
      action.scene.reset();
    } else if (robot_count() + static_cast<std::size_t>(std::count_if(
                                   agents_.begin(), agents_.end(),
                                   [](const auto& o) { return o->scene_requested && !o->robot; })) >=
               options_.max_robots) {
      faults.push_back({0, fmt::format("scene: the server is full ({} robots)", options_.max_robots)});
      action.scene.reset();
    } else {
      a->scene_requested = true;
      a->robot_type = type;
    }
  }
  if (!a->scene_requested || a->killed) {
    const bool has_effectors = !action.hinges.empty() || action.init || action.beam || action.say;
    if (has_effectors) {
      faults.push_back({0, a->killed ? "effectors after the robot was killed; ignored"
                                     : "effectors before a valid scene; ignored"});
    }
    action.hinges.clear();
    action.init.reset();
    action.beam.reset();
    action.say.reset();
  } else if (!action.hinges.empty()) {
    const robot::RobotModel& m = model(a->robot_type);
    std::vector<protocol::HingeAction> known;
    known.reserve(action.hinges.size());
    for (auto& h : action.hinges) {
      if (m.joint_by_effector(h.effector) == robot::RobotModel::npos) {
        faults.push_back(
            {0, fmt::format("unknown effector '{}' for robot type {}", h.effector, a->robot_type)});
      } else if (!std::isfinite(h.velocity)) {
        faults.push_back({0, fmt::format("effector '{}': value is not a finite number", h.effector)});
      } else {
        known.push_back(std::move(h));
      }
    }
    action.hinges = std::move(known);
  }
  if (!faults.empty()) fault(*a, join_faults(faults));

  if (action.syn) {
    a->syn = true;
    a->skipped = false;
  }
  a->inbox.push_back(std::move(action));
  return true;
}

// --- trainer
// ---------------------------------------------------------------------------------------------------

void Simulation::receive_trainer(std::string_view message, const std::string& client) {
  std::vector<protocol::ActionFault> faults;
  auto commands = protocol::decode_trainer(message, faults);
  if (!faults.empty()) log_.report(client, join_faults(faults));
  for (auto& c : commands) {
    // (killsim) takes effect at once: in sync mode without agents no cycle would come to apply it.
    if (std::holds_alternative<protocol::TrainerKillSim>(c)) quit_requested_ = true;
    trainer_queue_.push_back(std::move(c));
  }
}

Simulation::Agent* Simulation::selected_or(std::optional<int> unum, std::optional<Side> team) {
  if (unum && team) {
    auto id = find_agent(*team, *unum);
    return id ? find(*id) : nullptr;
  }
  return selected_ ? find(*selected_) : nullptr;
}

void Simulation::apply_trainer(const protocol::TrainerCommand& command) {
  std::visit(
      [this](const auto& c) {
        using T = std::decay_t<decltype(c)>;
        if constexpr (std::is_same_v<T, protocol::TrainerAgent>) {
          Agent* a = selected_or(c.unum, c.team);
          if (!a || !a->robot) return;
          if (!c.unum || !c.team) {  // (agent) alone: move the selected player away
            const Eigen::Vector3d p = referee::reposition_outside_position(spec_, referee_->rules(), a->side,
                                                                         a->unum, world_->ball_position());
            world_->place_robot(*a->robot, p, team_yaw(a->side));
            return;
          }
          if (c.pos) world_->translate_robot(*a->robot, *c.pos);
          if (c.move_pos) {
            world_->place_robot(*a->robot, *c.move_pos, c.move_rot_deg.value_or(0.0) / kRadToDeg);
          }
          if (c.battery) a->battery = *c.battery;
          if (c.temperature) a->battery = *c.temperature;  // rcssserver3d's bug: temperature sets the battery
        } else if constexpr (std::is_same_v<T, protocol::TrainerBall>) {
          if (c.pos) world_->set_ball_position(*c.pos);
          if (c.vel) world_->set_ball_velocity(*c.vel);
        } else if constexpr (std::is_same_v<T, protocol::TrainerPlayMode>) {
          if (auto m = referee::parse_play_mode(c.name)) game_.set_play_mode(*m);  // unknown names: ignored
        } else if constexpr (std::is_same_v<T, protocol::TrainerKickOff>) {
          // None is a coin toss on rcssserver3d (measured KickOff_Left in half 1); kicklab keeps it
          // deterministic: Left kicks off the first half, Right the second (CoinTossForKickOff false).
          const Side side = c.side == Side::None ? game_.kick_off_side() : c.side;
          game_.set_play_mode(side == Side::Right ? referee::PlayMode::KickOffRight
                                                  : referee::PlayMode::KickOffLeft);
        } else if constexpr (std::is_same_v<T, protocol::TrainerDropBall>) {
          referee_->drop_ball(game_, *world_, referee_players());
        } else if constexpr (std::is_same_v<T, protocol::TrainerTime>) {
          game_.set_time(c.time);
        } else if constexpr (std::is_same_v<T, protocol::TrainerScore>) {
          if (c.left) game_.set_score(Side::Left, *c.left);
          if (c.right) game_.set_score(Side::Right, *c.right);
        } else if constexpr (std::is_same_v<T, protocol::TrainerSelect>) {
          if (c.unum && *c.unum < 0) {
            selected_.reset();
          } else if (c.unum && c.team) {
            selected_ = find_agent(*c.team, *c.unum);
          } else {  // the next player with a robot, in connection order
            std::vector<AgentId> ids;
            for (const auto& a : agents_) {
              if (a->robot && a->side != Side::None) ids.push_back(a->id);
            }
            if (ids.empty()) return;
            auto it = selected_ ? std::upper_bound(ids.begin(), ids.end(), *selected_) : ids.begin();
            selected_ = it == ids.end() ? ids.front() : *it;
          }
          if (monitor_) {
            const Agent* sel = selected_ ? find(*selected_) : nullptr;
            monitor_->select_robot(sel && sel->robot ? std::optional<std::size_t>(*sel->robot)
                                                     : std::nullopt);
          }
        } else if constexpr (std::is_same_v<T, protocol::TrainerKill>) {
          Agent* a = selected_or(c.unum, c.team);
          if (!a || !a->robot) return;
          remove_robot(*a);
          a->killed = true;  // the connection stays and keeps getting its last perception
        } else if constexpr (std::is_same_v<T, protocol::TrainerRepos>) {
          Agent* a = selected_or(c.unum, c.team);
          if (!a || !a->robot) return;
          const Eigen::Vector3d p = referee::reposition_outside_position(spec_, referee_->rules(), a->side, a->unum,
                                                                       world_->ball_position());
          world_->place_robot(*a->robot, p, team_yaw(a->side));
        } else if constexpr (std::is_same_v<T, protocol::TrainerReqFullState>) {
          full_state_requested_ = true;
        } else if constexpr (std::is_same_v<T, protocol::TrainerKillSim>) {
          quit_requested_ = true;
        } else if constexpr (std::is_same_v<T, protocol::TrainerGetAck>) {
          // SparkMonitor does not answer (rcssserver3d.md 7.3).
        }
      },
      command);
}

// --- the cycle
// -------------------------------------------------------------------------------------------------

SyncState Simulation::sync_state(AgentId id) const {
  const Agent* a = find(id);
  if (!a || a->inprocess || !a->robot || a->killed || a->skipped) return SyncState::NotWaitedFor;
  if (a->perceptions_sent == 0) return SyncState::NotWaitedFor;  // nothing to answer yet
  if (a->syn) return SyncState::Ready;
  if (a->perceptions_sent <= kHandshakeCycles) {
    // rcssserver3d does not wait at all here; kicklab waits (briefly, see server.hpp) for an answer, so a
    // prompt agent gets the same cycles over TCP as in-process.
    return a->message_since_perception ? SyncState::Ready : SyncState::Handshake;
  }
  return SyncState::Waiting;
}

std::vector<std::pair<AgentId, SyncState>> Simulation::unsynced() const {
  std::vector<std::pair<AgentId, SyncState>> out;
  for (const auto& a : agents_) {
    const SyncState st = sync_state(a->id);
    if (st == SyncState::Handshake || st == SyncState::Waiting) out.emplace_back(a->id, st);
  }
  return out;
}

void Simulation::skip(AgentId id) {
  if (Agent* a = find(id)) a->skipped = true;
}

bool Simulation::skipped(AgentId id) const {
  const Agent* a = find(id);
  return a && a->skipped;
}

bool Simulation::has_active_agents() const {
  return std::any_of(agents_.begin(), agents_.end(),
                     [](const auto& a) { return !a->killed && (a->robot || a->scene_requested); });
}

void Simulation::apply_actions(Agent& a) {
  for (auto& action : a.inbox) {
    if (a.robot) {
      const robot::RobotModel& m = world_->model(*a.robot);
      for (const auto& h : action.hinges) {
        const std::size_t j = m.joint_by_effector(h.effector);
        if (j == robot::RobotModel::npos) continue;
        // A joint frozen by a self-collision foul stays at 0 rad/s whatever the agent asks (6.7).
        world_->set_joint_velocity(*a.robot, j, referee_->joint_frozen(a.side, a.unum, j) ? 0.0 : h.velocity);
      }
    }
    if (action.scene) a.deferred.emplace_back(std::move(*action.scene));
    if (action.init) a.deferred.emplace_back(std::move(*action.init));
    if (action.beam) a.deferred.emplace_back(*action.beam);
    if (action.say) a.say = std::move(*action.say);
    if (action.pass && a.robot && a.side != Side::None) {
      referee_->request_pass(game_, *world_, referee_players(), a.side, a.unum);
    }
  }
  a.inbox.clear();
  a.syn = false;
}

void Simulation::send_perceptions() {
  for (auto& p : agents_) {
    Agent& a = *p;
    if (a.next_perception.empty()) continue;
    ++a.perceptions_sent;
    a.message_since_perception = false;
    if (a.inprocess) {
      const std::string reply = a.inprocess->act(a.next_perception);
      receive(a.id, reply);
    } else if (perception_sink_) {
      perception_sink_(a.id, a.next_perception);
    }
  }
}

Eigen::Vector3d Simulation::build_position() const {
  // rcssserver3d builds every robot at the same spot; agents that connect together then collide there
  // before init moves them, which makes ODE's step explode (hundreds of deep contacts). kicklab builds a
  // robot beside the spot while another robot occupies it: 1 m steps along x, alternating sides.
  constexpr double kClearance = 0.8;
  for (int k = 0; k < 64; ++k) {
    const double dx = (k % 2 == 1 ? 1.0 : -1.0) * static_cast<double>((k + 1) / 2);
    const Eigen::Vector3d p = kBuildPosition + Eigen::Vector3d(dx, 0.0, 0.0);
    bool free = true;
    for (const auto& o : agents_) {
      if (!o->robot) continue;
      const Eigen::Vector3d q = world_->torso_pose(*o->robot).translation();
      if ((q - p).head<2>().norm() < kClearance) {
        free = false;
        break;
      }
    }
    if (free) return p;
  }
  return kBuildPosition;
}

void Simulation::apply_scene(Agent& a, const protocol::SceneAction&) {
  if (a.robot) return;
  const robot::RobotModel& m = model(a.robot_type);
  a.robot = world_->add_robot(m, build_position(), 0.0);
  a.built_this_cycle = true;
  if (monitor_) monitor_->add_robot(*a.robot, m);
  a.vision_rng = derived_rng(options_.seed, 1000 + a.id);
  if (spec_.vision.noise) {
    a.vision.emplace(spec_.vision, a.vision_rng);
  } else {
    a.vision.emplace(spec_.vision);
  }
}

void Simulation::apply_init(Agent& a, const protocol::InitAction& init) {
  if (!a.robot) return;
  if (a.side != Side::None) {
    fault(a, "init: already initialised; ignored");
    return;
  }
  if (!init.team || init.team->empty()) {
    fault(a, "init: no team name; ignored");
    return;
  }
  const int wanted = init.unum.value_or(0);
  if (wanted < 0 || wanted > 11) {
    fault(a, fmt::format("init: player number {} is not 0..11; ignored", wanted));
    return;
  }
  const auto side_known = game_.side_of(*init.team);
  if (!side_known && !game_.team_name(Side::Left).empty() && !game_.team_name(Side::Right).empty()) {
    fault(a, fmt::format("init: both sides are taken, team '{}' refused", *init.team));
    return;
  }
  const Side side =
      side_known ? *side_known : (game_.team_name(Side::Left).empty() ? Side::Left : Side::Right);
  auto taken = [&](int n) { return find_agent(side, n).has_value(); };
  int unum = wanted;
  if (unum == 0) {
    for (int n = 1; n <= 11 && unum == 0; ++n) {
      if (!taken(n)) unum = n;
    }
    if (unum == 0) {
      fault(a, fmt::format("init: team '{}' has no free player number", *init.team));
      return;
    }
  } else if (taken(unum)) {
    fault(a, fmt::format("init: player number {} of team '{}' is taken; ignored", unum, *init.team));
    return;
  }
  std::vector<int> team_types;
  for (const auto& o : agents_) {
    if (o->robot && o->side == side) team_types.push_back(o->robot_type);
  }
  if (static_cast<int>(team_types.size()) >= referee_->rules().players_per_team) {
    fault(a, fmt::format("init: team '{}' already has {} players; refused", *init.team, team_types.size()));
    return;
  }
  if (auto refusal = referee::robot_type_refusal(team_types, a.robot_type, referee_->rules())) {
    fault(a, fmt::format("init: {} (team '{}'); refused", *refusal, *init.team));
    return;
  }
  game_.join_team(*init.team);
  a.side = side;
  a.team = *init.team;
  a.unum = unum;
  a.announce_team = true;
  if (monitor_) monitor_->set_robot_team(*a.robot, side, unum);
  int& count = inits_per_team_[side == Side::Right ? 1 : 0];
  const Placement p = init_placement(side, count++, spec_);
  world_->place_robot(*a.robot, p.torso, p.yaw);
}

void Simulation::apply_beam(Agent& a, const protocol::BeamAction& beam) {
  if (!a.robot) return;
  if (!referee::beam_allowed(game_.play_mode())) return;  // silently ignored, as rcssserver3d
  if (a.side == Side::None) {
    fault(a, "beam before init; ignored");
    return;
  }
  const Placement p = beam_placement(beam, a.side, spec_, spec_.vision.noise, rng_);
  // The beam runs after the accelerometer's sample of this step (init and trainer moves run before it), so
  // its teleport spike shows one cycle later, as rcssserver3d's 29.42 after a beam.
  world_->place_robot(*a.robot, p.torso, p.yaw, sim::World::MoveTiming::AfterAccelSample);
}

void Simulation::remove_robot(Agent& a) {
  if (!a.robot) return;
  if (monitor_) monitor_->remove_robot(*a.robot);
  world_->remove_robot(*a.robot);
  a.robot.reset();
  a.vision.reset();
}

void Simulation::pre_physics() {
  for (auto& p : agents_) {
    Agent& a = *p;
    for (const auto& d : a.deferred) {
      std::visit(
          [&](const auto& x) {
            using T = std::decay_t<decltype(x)>;
            if constexpr (std::is_same_v<T, protocol::SceneAction>) {
              apply_scene(a, x);
            } else if constexpr (std::is_same_v<T, protocol::InitAction>) {
              apply_init(a, x);
            } else {
              apply_beam(a, x);
            }
          },
          d);
    }
    a.deferred.clear();
  }
}

void Simulation::cycle() {
  // (1) collect: trainer commands first, then every agent's messages in arrival order.
  for (const auto& c : trainer_queue_) apply_trainer(c);
  trainer_queue_.clear();
  said_.clear();
  for (auto& p : agents_) {
    apply_actions(*p);
    if (p->say && p->robot && p->side != Side::None) {
      said_.push_back(Utterance{p->id, p->team, world_->torso_pose(*p->robot).translation(), *p->say});
    }
    p->say.reset();
  }
  // (2) sense: the perceptions built at the end of the previous cycle.
  send_perceptions();
  // (3) act and step.
  pre_physics();
  world_->step();
  game_.advance(spec_.physics.cycle);
  server_time_ += spec_.physics.cycle;
  ++cycles_;
  // (4) perceptions for the next cycle, and the monitor.
  ball_shown_ = world_->ball_position();
  build_perceptions();
  if (options_.monitor_interval > 0 && cycles_ % static_cast<std::uint64_t>(options_.monitor_interval) == 0) {
    send_monitor();
  }
  // In BeforeKickOff the game is paused and the ball pinned at the centre (rcssserver3d.md 6.3). rcssserver3d
  // pins it in its rules update after the step, once the scene graph (what vision and monitors show) has
  // taken the ball's sunk pose: so the pin is the cycle's last act, the step in which PlayOn arrives starts
  // from the pinned ball, and a trainer's ball command of the next cycle still overrides it.
  // The automatic referee (goals, outs, set pieces, kick-off, drop ball) runs at the same point, in
  // rcssserver3d's GameControlServer::Update: its mode changes show in the next cycle's perceptions.
  referee_->update(game_, *world_, referee_players(), ball_touches());
  // A joint a self-collision freezes stops at once, not with the agent's next message.
  for (const auto& p : agents_) {
    if (!p->robot || p->side == Side::None) continue;
    for (const std::size_t j : referee_->frozen_joints(p->side, p->unum)) {
      world_->set_joint_velocity(*p->robot, j, 0.0);
    }
  }
  if (game_.play_mode() == referee::PlayMode::BeforeKickOff) {
    world_->set_ball_position(Eigen::Vector3d(0.0, 0.0, spec_.ball.radius));
    world_->set_ball_velocity(Eigen::Vector3d::Zero());
  }
}

std::vector<referee::Player> Simulation::referee_players() const {
  std::vector<referee::Player> out;
  for (const auto& p : agents_) {
    if (p->robot && p->side != Side::None) out.push_back(referee::Player{p->side, p->unum, *p->robot, p->robot_type});
  }
  return out;
}

std::vector<referee::BallTouch> Simulation::ball_touches() const {
  std::vector<referee::BallTouch> touches;
  for (const auto& e : world_->contacts()) {
    if (e.other != sim::ContactEvent::Other::Ball) continue;
    for (const auto& p : agents_) {
      if (p->robot && *p->robot == e.robot && p->side != Side::None) {
        touches.push_back(referee::BallTouch{p->side, p->unum});
        break;
      }
    }
  }
  return touches;
}

void Simulation::build_perceptions() {
  vision_scene_.reset();
  for (auto& p : agents_) {
    if (p->robot && p->built_this_cycle) {
      p->built_this_cycle = false;
      continue;
    }
    if (p->robot) build_perception(*p);
  }
}

const sim::VisionScene& Simulation::vision_scene() {
  if (!vision_scene_) {
    // Players in robot creation order (RobotIds grow), as rcssserver3d lists them.
    std::vector<sim::VisionRobot> robots;
    for (const auto& o : agents_) {
      if (o->robot) robots.push_back(sim::VisionRobot{*o->robot, o->team, o->unum});
    }
    std::sort(robots.begin(), robots.end(), [](const auto& x, const auto& y) { return x.id < y.id; });
    vision_scene_ = sim::vision_scene(*world_, robots);
  }
  return *vision_scene_;
}

void Simulation::build_perception(Agent& a) {
  const sim::RobotId rid = *a.robot;
  const robot::RobotModel& m = world_->model(rid);
  const sim::RobotSensors& s = world_->sensors(rid);
  std::string& out = a.next_perception;
  out.clear();
  protocol::PerceptionWriter w(out);
  w.time(server_time_);

  protocol::GameStatePercept gs;
  if (a.announce_team) {
    gs.unum = a.unum;
    gs.team = a.side;
    a.announce_team = false;
  }
  gs.score_left = game_.score(Side::Left);
  gs.score_right = game_.score(Side::Right);
  gs.game_time = game_.time();
  gs.play_mode = std::string(referee::play_mode_name(game_.play_mode()));
  w.game_state(gs);

  if (a.side != Side::None) {
    Listener l{a.id, a.team, a.side, world_->torso_pose(rid).translation()};
    for (const auto& h : hear(l, said_, a.hearing, game_.time(), spec_.agents.audio_cut_distance)) w.hear(h);
  }
  a.hearing.regenerate();

  w.gyro("torso", s.gyro * kRadToDeg);
  w.accel("torso", s.accel);
  const bool vision_now = sim::has_vision(static_cast<std::int64_t>(a.perceptions_built), spec_.vision);
  for (const auto& slot : m.message_order) {
    switch (slot.kind) {
      case robot::PerceptorSlot::Kind::Joint:
        w.joint(m.joints[slot.index].perceptor, s.joint_angles[slot.index] * kRadToDeg);
        break;
      case robot::PerceptorSlot::Kind::Force: {
        const sim::ForceReading& f = s.forces[slot.index];
        if (f.touching) w.force(m.force_sensors[slot.index].name, f.center, f.force);
        break;
      }
      case robot::PerceptorSlot::Kind::Vision:
        if (vision_now && a.vision)
          w.see(a.vision->see(sim::camera_pose(*world_, rid), vision_scene(), a.vision_rng));
        break;
    }
  }
  ++a.perceptions_built;
}

// --- monitor
// ----------------------------------------------------------------------------------------------------

void Simulation::set_monitor_sink(MonitorSink sink) {
  monitor_sink_ = std::move(sink);
  full_state_requested_ = true;
}

void Simulation::send_monitor() {
  if (!monitor_ || !monitor_sink_) return;
  auto& g = monitor_->game();
  g.time = game_.time();
  g.half = game_.half();
  g.score_left = game_.score(Side::Left);
  g.score_right = game_.score(Side::Right);
  g.play_mode = static_cast<int>(game_.play_mode());
  g.team_left = game_.team_name(Side::Left);
  g.team_right = game_.team_name(Side::Right);
  g.pass_mode_score_wait_left = referee_->pass_score_wait(Side::Left);
  g.pass_mode_score_wait_right = referee_->pass_score_wait(Side::Right);
  const auto& fouls = referee_->fouls();
  g.new_fouls.clear();
  for (; fouls_sent_ < fouls.size(); ++fouls_sent_) {
    const auto& f = fouls[fouls_sent_];
    g.new_fouls.push_back(protocol::MonitorFoul{f.index, static_cast<int>(f.type), f.side == Side::Left ? 1 : 2,
                                                f.unum});
  }
  if (full_state_requested_) monitor_->request_full_state();
  const bool full = monitor_->full_state_pending();
  const std::string message = monitor_->next_message(*world_);
  full_state_requested_ = false;
  monitor_sink_(message, full);
}

// --- queries
// ---------------------------------------------------------------------------------------------------

std::vector<AgentInfo> Simulation::agents() const {
  std::vector<AgentInfo> out;
  for (const auto& a : agents_) out.push_back(*agent(a->id));
  return out;
}

std::optional<AgentInfo> Simulation::agent(AgentId id) const {
  const Agent* a = find(id);
  if (!a) return std::nullopt;
  AgentInfo i;
  i.id = a->id;
  i.label = a->label;
  i.inprocess = a->inprocess != nullptr;
  i.scene_requested = a->scene_requested;
  i.has_robot = a->robot.has_value();
  i.killed = a->killed;
  i.robot = a->robot;
  i.robot_type = a->robot_type;
  i.side = a->side;
  i.unum = a->unum;
  i.team = a->team;
  i.perceptions_sent = a->perceptions_sent;
  i.messages_received = a->messages_received;
  return i;
}

std::optional<AgentId> Simulation::find_agent(Side side, int unum) const {
  for (const auto& a : agents_) {
    if (a->side == side && a->unum == unum && !a->killed) return a->id;
  }
  return std::nullopt;
}

std::size_t Simulation::robot_count() const {
  return static_cast<std::size_t>(
      std::count_if(agents_.begin(), agents_.end(), [](const auto& a) { return a->robot.has_value(); }));
}

const std::string& Simulation::next_perception(AgentId id) const {
  const Agent* a = find(id);
  return a ? a->next_perception : empty_;
}

}  // namespace kicklab::server
