#pragma once
// kicklab's built-in teams: named strategies from data/teams/<strategy>.toml, a formation and a behaviour:
//   stand:   each player beams to its spot, then holds every joint at 0 rad/s;
//   wiggle:  the same spots, every joint driven with the scripted sine (server/scripted_agent.hpp);
//   agent:   kicklab's own agent (agent/agent.hpp) plays each slot with its robot type: world model, stand,
//            head scan, get-up; it beams to data/agent/formation.toml's spots (the team file must list
//            the same ones; a test keeps data/teams/kicklab.toml equal to it).
// An agent team's file may also say (all optional):
//   play = "stand" | "dribble" | STRATEGY
//                                what the agent does with the ball: nothing (default), every player
//                                dribbles it toward the opponent goal (agent/behavior/play_ball.hpp), or
//                                team play with a strategy of data/formations/ (final, allball, static,
//                                defense, boxes, nokick: agent/behavior/team_play.hpp);
//   walk_sets = ["initial", ...] the walk sets the player may use (default: every set of the data);
//   walk_layers = "DIR"          walk layers per robot type and set: DIR/type<N>/<set>.toml, each layered
//                                last on that set (a walk progression's learned sets; relative to the file).
// A team is named by its strategy (data/teams/<strategy>.toml) or by the path of a team file (*.toml). A
// name with no team file but a strategy of data/formations/ (allball, static, ...) is data/teams/final.toml
// playing that strategy.
// A player is an InProcessAgent: it speaks only the agent protocol, so the same object plays in-process
// (play_match) and over TCP (`kicklab player`).
#include <cstddef>
#include <map>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <cstdint>
#include <memory>

#include "server/inprocess_agent.hpp"
#include "server/scripted_agent.hpp"

namespace kicklab::agent {
class Agent;
}

namespace kicklab::match {

// One player of a formation: where it beams (team frame, as the beam effector takes it) and its robot.
struct PlayerSlot {
  int unum = 0;
  int robot_type = 0;
  double beam_x = 0.0;
  double beam_y = 0.0;
  double beam_rot_deg = 0.0;
};

struct TeamFormation {
  std::string strategy;  // the file's stem
  server::ScriptedAgentConfig::Behaviour behaviour = server::ScriptedAgentConfig::Behaviour::Stand;
  bool agent = false;                      // behaviour "agent": kicklab's agent plays (behaviour unused)
  std::filesystem::path data_dir;          // the data folder the file came from (the agent's data)
  std::filesystem::path file;              // the team file (what a `kicklab player` process loads again)
  std::string play = "stand";              // agent teams: "stand", "dribble" or a strategy name
  std::vector<std::string> walk_sets;      // agent teams: the sets the walk may use (empty: every set)
  std::filesystem::path walk_layers;       // agent teams: DIR of type<N>/<set>.toml layers ("" none)
  std::vector<PlayerSlot> players;         // in unum order, 1..11
  const PlayerSlot& slot(int unum) const;  // throws TeamError for an unum not in the file
};

// A team file or strategy name is wrong: names the file and key, or lists the known strategies.
class TeamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The folder of team files: data_dir/teams (KICKLAB_DATA_DIR when data_dir is empty).
std::filesystem::path teams_dir(const std::filesystem::path& data_dir = {});
// The team file a data/formations/ strategy without one of its own is played with.
inline constexpr std::string_view kStrategyTeam = "final";
// The strategies with a file in teams_dir, sorted.
std::vector<std::string> known_strategies(const std::filesystem::path& data_dir = {});
// A strategy name, or a path ending in ".toml": the team file (TeamError when it does not exist).
// Loads data/teams/<strategy>.toml strictly (unknown key: error naming file and key). Checks every unum
// 1..11 once, types 0..4 within rcssserver3d's team limits (3.4), beams inside the own half. An unknown
// strategy is an error listing the known ones.
TeamFormation load_team(std::string_view strategy, const std::filesystem::path& data_dir = {});
TeamFormation load_team_file(const std::filesystem::path& file);

struct BuiltinPlayerConfig {
  server::ScriptedAgentConfig::Behaviour behaviour = server::ScriptedAgentConfig::Behaviour::Stand;
  bool agent = false;  // kicklab's agent instead of the scripted behaviour
  std::filesystem::path data_dir;
  std::string team;  // team name sent in init
  PlayerSlot slot;
  std::string play = "stand";          // TeamFormation's
  std::vector<std::string> walk_sets;  // TeamFormation's
  std::filesystem::path walk_layers;   // TeamFormation's
};

// The walk layers of DIR/type<N>/<set>.toml for one robot type (set name -> text); empty for an empty DIR.
std::map<std::string, std::string> walk_layers_for_type(const std::filesystem::path& dir, int robot_type);

BuiltinPlayerConfig player_config(const TeamFormation& team, int unum, std::string team_name);

// One built-in player: scene, then init on the first perception, then every cycle the joint velocities of
// its behaviour and (syn). It beams to its spot on the second perception and again each time the play mode
// turns into one where beaming is allowed (BeforeKickOff of the second half, Goal_Left/Right), as a real
// team does for the next kick-off.
class BuiltinPlayer : public server::InProcessAgent {
 public:
  explicit BuiltinPlayer(const BuiltinPlayerConfig& config);  // throws on the agent's bad data files
  ~BuiltinPlayer() override;
  std::string connect() override;
  std::string act(std::string_view perception) override;

 private:
  std::unique_ptr<agent::Agent> agent_;  // the "agent" behaviour; the scripted messages otherwise
  server::ScriptedAgentConfig scripted_;
  std::size_t perceptions_ = 0;
  std::string last_mode_;
};

// The play mode named in a perception's GS item ("" when absent).
std::string_view perceived_play_mode(std::string_view perception);

}  // namespace kicklab::match
