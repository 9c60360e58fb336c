#include "match/builtin_team.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>

#include "agent/agent.hpp"
#include "agent/behavior/ball_formation.hpp"
#include "agent/behavior/formation.hpp"
#include "agent/behavior/kick_ball.hpp"
#include "agent/behavior/play_ball.hpp"
#include "agent/behavior/team_play.hpp"
#include "agent/motion/ik_kicks.hpp"
#include "agent/world/field_model.hpp"
#include "agent/motion/motion_manager.hpp"
#include "referee/rules.hpp"
#include "referee/team_composition.hpp"
#include "robot/toml_reader.hpp"

namespace kicklab::match {

namespace {

constexpr int kPlayersPerTeam = 11;
constexpr int kRobotTypes = 5;
// The own half in the team frame, as the beam effector clamps it (rcssserver3d.md 2.5, 5: 30 x 20 field).
constexpr double kHalfLength = 15.0;
constexpr double kHalfWidth = 10.0;

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

}  // namespace

const PlayerSlot& TeamFormation::slot(int unum) const {
  for (const auto& p : players) {
    if (p.unum == unum) return p;
  }
  throw TeamError(fmt::format("team '{}': no player number {} (1..{})", strategy, unum, players.size()));
}

std::filesystem::path teams_dir(const std::filesystem::path& data_dir) {
  const std::filesystem::path dir = data_dir.empty() ? std::filesystem::path(KICKLAB_DATA_DIR) : data_dir;
  return dir / "teams";
}

std::vector<std::string> known_strategies(const std::filesystem::path& data_dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(teams_dir(data_dir), ec)) {
    if (e.path().extension() == ".toml") out.push_back(e.path().stem().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TeamFormation load_team(std::string_view strategy, const std::filesystem::path& data_dir) {
  if (strategy.ends_with(".toml")) {
    const std::filesystem::path file(strategy);
    if (!std::filesystem::is_regular_file(file)) throw TeamError(fmt::format("team file {}: no such file", strategy));
    TeamFormation team = load_team_file(file);
    team.data_dir = data_dir;
    return team;
  }
  const auto known = known_strategies(data_dir);
  if (std::find(known.begin(), known.end(), strategy) == known.end()) {
    // A team strategy of data/formations/ without a team file of its own: the "final" team playing it.
    if (std::filesystem::is_regular_file(agent::formations_dir(data_dir) / (std::string(strategy) + ".toml")) &&
        std::find(known.begin(), known.end(), kStrategyTeam) != known.end()) {
      TeamFormation team = load_team_file(teams_dir(data_dir) / (std::string(kStrategyTeam) + ".toml"));
      team.play = std::string(strategy);
      agent::load_named_strategy(strategy, data_dir);  // its errors now, not in every player
      team.data_dir = data_dir;
      return team;
    }
    throw TeamError(fmt::format("unknown team strategy '{}' (known: {}; files in {}; or a strategy of {})", strategy,
                                known.empty() ? "none" : join(known), teams_dir(data_dir).string(),
                                agent::formations_dir(data_dir).string()));
  }
  TeamFormation team = load_team_file(teams_dir(data_dir) / (std::string(strategy) + ".toml"));
  team.data_dir = data_dir;
  return team;
}

TeamFormation load_team_file(const std::filesystem::path& file) {
  TeamFormation team;
  team.strategy = file.stem().string();
  team.file = std::filesystem::absolute(file);
  try {
    const toml::table root = robot::parse_toml_file(file);
    robot::TomlReader r(root, file.string());
    std::string behaviour;
    r.require("behaviour", behaviour);
    if (behaviour == "stand") {
      team.behaviour = server::ScriptedAgentConfig::Behaviour::Stand;
    } else if (behaviour == "wiggle") {
      team.behaviour = server::ScriptedAgentConfig::Behaviour::Wiggle;
    } else if (behaviour == "agent") {
      team.agent = true;
    } else {
      r.fail("behaviour", fmt::format("'{}' is not stand, wiggle or agent", behaviour));
    }
    if (r.has("play")) {
      r.get("play", team.play);
      if (team.play != "stand" && team.play != "dribble") {
        // A team strategy of data/formations/ (agent/behavior/ball_formation.hpp): checked here, once.
        try {
          agent::load_named_strategy(team.play, team.data_dir);
        } catch (const agent::FormationError& e) {
          r.fail("play", fmt::format("'{}' is not stand, dribble or a strategy of {}: {}", team.play,
                                     agent::formations_dir(team.data_dir).string(), e.what()));
        }
      }
      if (!team.agent && team.play != "stand") r.fail("play", "only an agent team plays the ball");
    }
    r.strings("walk_sets", [&](const std::string& set, std::size_t) { team.walk_sets.push_back(set); });
    if (r.has("walk_layers")) {
      std::string dir;
      r.get("walk_layers", dir);
      team.walk_layers = std::filesystem::path(dir).is_absolute() ? std::filesystem::path(dir)
                                                                  : team.file.parent_path() / dir;
      if (!std::filesystem::is_directory(team.walk_layers)) {
        r.fail("walk_layers", fmt::format("{} is not a folder", team.walk_layers.string()));
      }
    }
    if (!team.agent && (!team.walk_sets.empty() || !team.walk_layers.empty())) {
      r.fail(team.walk_sets.empty() ? "walk_layers" : "walk_sets", "only an agent team walks");
    }
    if (!r.has("player")) r.fail("player", "missing: 11 [[player]] tables");
    const referee::RefereeRules limits;
    std::vector<int> types;
    r.tables("player", [&](robot::TomlReader& p, std::size_t i) {
      PlayerSlot s;
      Eigen::Vector3d beam = Eigen::Vector3d::Zero();
      p.require("unum", s.unum);
      p.require("type", s.robot_type);
      p.require("beam", beam);
      if (s.unum < 1 || s.unum > kPlayersPerTeam) p.fail("unum", fmt::format("{} is not 1..11", s.unum));
      for (const auto& other : team.players) {
        if (other.unum == s.unum) p.fail("unum", fmt::format("{} appears twice", s.unum));
      }
      if (s.robot_type < 0 || s.robot_type >= kRobotTypes)
        p.fail("type", fmt::format("{} is not a Nao type 0..4", s.robot_type));
      if (const auto why = referee::robot_type_refusal(types, s.robot_type, limits))
        p.fail("type", fmt::format("type {} breaks rcssserver3d's team limits: {}", s.robot_type, *why));
      if (!(beam.x() <= 0.0 && beam.x() >= -kHalfLength && std::abs(beam.y()) <= kHalfWidth))
        p.fail("beam",
               fmt::format("({}, {}) is not in the own half (x in [-15, 0], |y| <= 10)", beam.x(), beam.y()));
      s.beam_x = beam.x();
      s.beam_y = beam.y();
      s.beam_rot_deg = beam.z();
      types.push_back(s.robot_type);
      team.players.push_back(s);
      (void)i;
    });
    r.finish();
    if (team.players.size() != kPlayersPerTeam)
      r.fail("player", fmt::format("{} players, a team has 11", team.players.size()));
  } catch (const robot::TomlError& e) {
    throw TeamError(e.what());
  }
  std::sort(team.players.begin(), team.players.end(),
            [](const PlayerSlot& a, const PlayerSlot& b) { return a.unum < b.unum; });
  return team;
}

BuiltinPlayerConfig player_config(const TeamFormation& team, int unum, std::string team_name) {
  BuiltinPlayerConfig c;
  c.behaviour = team.behaviour;
  c.agent = team.agent;
  c.data_dir = team.data_dir;
  c.team = std::move(team_name);
  c.slot = team.slot(unum);
  c.play = team.play;
  c.walk_sets = team.walk_sets;
  c.walk_layers = team.walk_layers;
  return c;
}

std::map<std::string, std::string> walk_layers_for_type(const std::filesystem::path& dir, int robot_type) {
  std::map<std::string, std::string> layers;
  if (dir.empty()) return layers;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir / ("type" + std::to_string(robot_type)), ec)) {
    if (e.path().extension() != ".toml") continue;
    std::ifstream in(e.path());
    if (!in) throw TeamError(e.path().string() + ": cannot read the walk layer");
    layers[e.path().stem().string()] = std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return layers;
}

namespace {

// The walk sets a player may use: the team's, each checked against the robot's, or all of them.
std::vector<std::string> walk_sets_of(const agent::Agent& agent, const BuiltinPlayerConfig& config) {
  std::vector<std::string> sets = config.walk_sets;
  if (sets.empty()) sets = agent.motion().walk().set_names();
  for (const std::string& set : sets) {
    if (!agent.motion().walk().has_set(set)) {
      throw TeamError(fmt::format("team '{}': walk_sets names '{}', not a walk set of robot type {}", config.team, set,
                                  config.slot.robot_type));
    }
  }
  return sets;
}

}  // namespace

BuiltinPlayer::BuiltinPlayer(const BuiltinPlayerConfig& config) {
  if (config.agent) {
    agent::AgentConfig a;
    a.team = config.team;
    a.unum = config.slot.unum;
    a.robot_type = config.slot.robot_type;
    a.data_dir = config.data_dir;
    a.seed = static_cast<std::uint64_t>(config.slot.unum);  // distinct per player, the same every game
    a.walk_set_layers = walk_layers_for_type(config.walk_layers, config.slot.robot_type);
    agent_ = std::make_unique<agent::Agent>(std::move(a));
    if (config.play == "dribble") {
      agent_->set_task(std::make_unique<agent::PlayBall>(agent_->parameters(), walk_sets_of(*agent_, config)));
    } else if (config.play != "stand") {
      const agent::IkKicks& kicks = agent_->ik_kicks();
      agent_->set_task(std::make_unique<agent::TeamPlay>(
          agent::load_named_strategy(config.play, config.data_dir),
          agent::formation_field(agent::load_default_field_model(config.data_dir)),
          agent::load_default_kickoff_formation(config.data_dir), agent_->parameters(), walk_sets_of(*agent_, config),
          kicks.kicks(), agent::reach_test_of(kicks, agent::KickBallParams::from(agent_->parameters()).reach_samples)));
    }
  }
  server::ScriptedAgentConfig s;
  s.behaviour = config.behaviour;
  s.robot_type = config.slot.robot_type;
  s.team = config.team;
  s.unum = config.slot.unum;
  s.beam_x = config.slot.beam_x;
  s.beam_y = config.slot.beam_y;
  s.beam_rot_deg = config.slot.beam_rot_deg;
  scripted_ = server::with_effectors(std::move(s));
}

BuiltinPlayer::~BuiltinPlayer() = default;

std::string BuiltinPlayer::connect() { return agent_ ? agent_->connect() : server::scripted_scene(scripted_); }

std::string BuiltinPlayer::act(std::string_view perception) {
  if (agent_) return agent_->act(perception);
  const std::size_t i = perceptions_++;
  if (i == 0) return server::scripted_reply(scripted_, 0);  // init
  const std::string_view mode = perceived_play_mode(perception);
  const bool beamable = mode == "BeforeKickOff" || mode == "Goal_Left" || mode == "Goal_Right";
  const bool beam = i == 1 || (beamable && mode != last_mode_);
  last_mode_ = mode;
  // The scripted joint message for this cycle (its sine phase counts perceptions as the scripted agent's).
  std::string out = server::scripted_reply(scripted_, i + 1);
  if (beam) {
    out.insert(0, fmt::format("(beam {:.2f} {:.2f} {:.2f})", scripted_.beam_x, scripted_.beam_y,
                              scripted_.beam_rot_deg));
  }
  return out;
}

std::string_view perceived_play_mode(std::string_view perception) {
  const std::size_t at = perception.find("(pm ");
  if (at == std::string_view::npos) return {};
  const std::size_t begin = at + 4;
  const std::size_t end = perception.find(')', begin);
  if (end == std::string_view::npos) return {};
  return perception.substr(begin, end - begin);
}

}  // namespace kicklab::match
