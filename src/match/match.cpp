// play_match: one game from the first connection to GameOver. The runner plays the human at rcssserver3d's
// monitor (AutomaticKickOff is off there): it kicks off the first half for Left once every player is on
// the field and has had time to beam, the second half for Right after a pause for beaming, and stops at
// GameOver. Everything that decides what happens counts cycles, never wall time, so an in-process game is a
// pure function of its config (the replay bytes included).
#include "match/match.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <stdexcept>

#include "match/builtin_team.hpp"
#include "match/player_processes.hpp"
#include "match/replay_writer.hpp"
#include "referee/play_mode.hpp"
#include "server/server.hpp"
#include "server/simulation.hpp"

namespace kicklab::match {

namespace {

using Clock = std::chrono::steady_clock;
using protocol::Side;
using referee::PlayMode;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Cycles between every player being on the field and the kick-off: the beam goes out with the reply to
// the perception after init and lands one cycle later; external teams get the same 0.5 s.
constexpr std::uint64_t kKickOffDelayCycles = 25;
// Server time between the end of the first half and the second kick-off (the teams beam meanwhile).
constexpr double kHalfTimePause = 1.0;
// A game that has not reached GameOver this long after it should have is stopped as incomplete.
constexpr double kOverrunAllowance = 120.0;
// How long a single TCP cycle may wait for its agents before the match is declared stuck (the server
// skips silent agents after 2 s and drops them after 10 s, so this only trips when nobody is left).
constexpr double kStuckCycleSeconds = 30.0;
// Cycles run after GameOver: two monitor frames at the default monitor interval of 2.
constexpr int kCyclesAfterGameOver = 4;

bool game_over(const server::Simulation& sim) {
  return sim.game_state().play_mode() == referee::PlayMode::GameOver;
}

std::string effective_name(const TeamSpec& t, Side side) {
  if (!t.name.empty()) return t.name;
  if (t.command) return side == Side::Left ? "left" : "right";
  // A team file's path: its stem ("runs/wp/teams/goToTarget.toml" plays as "goToTarget").
  if (t.strategy.ends_with(".toml")) return std::filesystem::path(t.strategy).stem().string();
  return t.strategy;
}

// Players on the field for a side: a robot, and init accepted (side and number known).
int arrived(const server::Simulation& sim, Side side) {
  int n = 0;
  for (const auto& a : sim.agents()) {
    if (a.has_robot && !a.killed && a.side == side && a.unum > 0) ++n;
  }
  return n;
}

// The simulation, either alone (in-process teams: nothing but cycles) or inside a TCP server.
class Field {
 public:
  Field(const MatchConfig& config, bool tcp) {
    server::SimulationOptions o;
    o.seed = config.seed;
    o.noise = config.noise;
    o.physics = config.physics;
    o.data_dir = config.data_dir;
    o.rules = config.rules;
    o.monitor_interval = std::max(1, static_cast<int>(std::lround(config.replay_step / 0.02)));
    if (tcp) {
      server::ServerOptions s;
      s.sync = true;
      s.listen = true;
      s.bind = "127.0.0.1";
      s.agent_port = 0;
      s.monitor_port = 0;
      s.simulation = o;
      server_ = std::make_unique<server::Server>(s);
    } else {
      sim_ = std::make_unique<server::Simulation>(o);
    }
  }
  server::Simulation& sim() { return server_ ? server_->simulation() : *sim_; }
  std::uint16_t port() const { return server_ ? server_->agent_port() : 0; }

  // One cycle. Over TCP it waits (sync mode) for every agent; false when no cycle could run.
  bool cycle() {
    if (!server_) {
      sim_->cycle();
      return true;
    }
    const auto stats = server_->run(server::RunLimits{1, kStuckCycleSeconds, {}});
    return stats.cycles == 1;
  }
  // TCP: cycles (and connections) until `done` or the wall time is up; true when `done` held.
  bool run_until(const std::function<bool(const server::Simulation&)>& done, double wall_s) {
    server_->run(server::RunLimits{std::nullopt, wall_s, done});
    return done(server_->simulation());
  }
  void close() { server_.reset(); }  // closes every socket: TCP players exit

 private:
  std::unique_ptr<server::Simulation> sim_;
  std::unique_ptr<server::Server> server_;
};

class Progress {
 public:
  explicit Progress(bool on, double total_game_time)
      : on_(on && ::isatty(STDERR_FILENO) == 1), total_(total_game_time) {}
  void update(const server::Simulation& sim, Clock::time_point start) {
    if (!on_ || sim.cycles() % 50 != 0) return;
    const auto now = Clock::now();
    if (now - last_ < std::chrono::milliseconds(500)) return;
    last_ = now;
    const double wall = std::chrono::duration<double>(now - start).count();
    const double rate = wall > 0 ? static_cast<double>(sim.cycles()) / wall : 0.0;
    const auto& g = sim.game_state();
    const double left = total_ - g.time();
    const double eta = rate > 0 ? left / (rate * sim.spec().physics.cycle) : 0.0;
    std::fprintf(stderr, "\rgame %6.1f s  %5.0f cycles/s  ETA %4.0f s  score %d:%d  %-16s", g.time(), rate,
                 eta, g.score(Side::Left), g.score(Side::Right),
                 std::string(referee::play_mode_name(g.play_mode())).c_str());
    std::fflush(stderr);
    shown_ = true;
  }
  ~Progress() {
    if (shown_) std::fprintf(stderr, "\n");
  }

 private:
  bool on_;
  double total_;
  Clock::time_point last_{};
  bool shown_ = false;
};

}  // namespace

MatchResult play_match(const MatchConfig& config) {
  const auto start = Clock::now();
  for (const TeamSpec* t : {&config.left, &config.right}) {
    if (t->players < 1 || t->players > 11)
      throw std::runtime_error(fmt::format("a team has 1..11 players, not {}", t->players));
  }
  // Built-in teams: their formations (an unknown strategy fails here, before anything starts).
  std::optional<TeamFormation> left_team, right_team;
  if (!config.left.command) left_team = load_team(config.left.strategy, config.data_dir);
  if (!config.right.command) right_team = load_team(config.right.strategy, config.data_dir);

  std::string left_name = effective_name(config.left, Side::Left);
  std::string right_name = effective_name(config.right, Side::Right);
  if (left_name == right_name) right_name += "2";  // one name would put both teams on one side

  const bool tcp = config.tcp || config.left.command || config.right.command;
  Field field(config, tcp);
  server::Simulation& sim = field.sim();

  std::optional<ReplayWriter> replay;
  if (config.replay) {
    replay.emplace(*config.replay);
    sim.set_monitor_sink([&replay](const std::string& message, bool) { replay->write(message); });
  }

  PlayerProcesses processes;
  if (!tcp) {
    // Left first, so its init comes first and it gets the left side.
    for (int u = 1; u <= config.left.players; ++u)
      sim.connect_inprocess(std::make_unique<BuiltinPlayer>(player_config(*left_team, u, left_name)),
                            fmt::format("{}#{}", left_name, u));
    for (int u = 1; u <= config.right.players; ++u)
      sim.connect_inprocess(std::make_unique<BuiltinPlayer>(player_config(*right_team, u, right_name)),
                            fmt::format("{}#{}", right_name, u));
  } else {
    const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
    const auto start_team = [&](const TeamSpec& t, const std::string& name, Side side) {
      // A built-in team over TCP is `kicklab player` once per player; an external one its own command.
      const std::string command =
          t.command
              ? *t.command
              : fmt::format(
                    "{} player --host {{host}} --port {{port}} --team {{team}} --unum {{unum}} "
                    "--strategy {}{}",
                    shell_quote(config.player_executable.empty() ? self : config.player_executable.string()),
                    shell_quote(t.strategy),
                    config.data_dir.empty() ? "" : " --data-dir " + shell_quote(config.data_dir.string()));
      for (int u = 1; u <= t.players; ++u) {
        processes.start(substitute_player_command(command, "127.0.0.1", field.port(), u, name),
                        fmt::format("{} team '{}' player {}", protocol::side_name_lower(side), name, u));
      }
      const bool all =
          field.run_until([&](const server::Simulation& s) { return arrived(s, side) >= t.players; },
                          config.connect_timeout_s);
      if (!all) {
        std::string exits;
        for (const auto& e : processes.reap()) exits += "; " + PlayerProcesses::describe(e);
        throw std::runtime_error(fmt::format(
            "{} team '{}': {} of {} players arrived within {:.1f} s{}", protocol::side_name_lower(side), name,
            arrived(field.sim(), side), t.players, config.connect_timeout_s, exits));
      }
    };
    // Left first: the first team to init gets the left side.
    start_team(config.left, left_name, Side::Left);
    start_team(config.right, right_name, Side::Right);
    if (config.left.command) left_name = sim.game_state().team_name(Side::Left);
    if (config.right.command) right_name = sim.game_state().team_name(Side::Right);
  }

  MatchResult r;
  r.team_left = left_name;
  r.team_right = right_name;
  r.seed = config.seed;
  if (config.replay) r.replay = config.replay->string();

  const double game_length = config.rules.half_time * (config.rules.single_half ? 1.0 : 2.0);
  const double give_up_server_time =
      sim.server_time() + config.connect_timeout_s + game_length + kHalfTimePause + kOverrunAllowance;
  const double loop_start_time = sim.server_time();
  std::vector<bool> event_sent(config.trainer_events.size(), false);
  std::optional<std::uint64_t> all_here_cycle;
  bool first_kick = false, second_kick = false;
  std::optional<double> half_time_seen;
  Progress progress(config.progress, game_length);

  while (sim.game_state().play_mode() != PlayMode::GameOver) {
    if (!field.cycle()) {
      throw std::runtime_error(
          fmt::format("the game is stuck at {:.2f} s: no cycle for {:.0f} s (no player left on the field?)",
                      sim.game_state().time(), kStuckCycleSeconds));
    }
    const auto& g = sim.game_state();
    if (!first_kick) {
      if (!all_here_cycle && arrived(sim, Side::Left) >= config.left.players &&
          arrived(sim, Side::Right) >= config.right.players) {
        all_here_cycle = sim.cycles();
      }
      if (all_here_cycle && sim.cycles() >= *all_here_cycle + kKickOffDelayCycles) {
        sim.receive_trainer("(kickOff Left)", "match");
        first_kick = true;
      } else if (!all_here_cycle && sim.server_time() - loop_start_time > config.connect_timeout_s) {
        throw std::runtime_error(fmt::format(
            "players missing after {:.0f} s: left {} of {}, right {} of {}", config.connect_timeout_s,
            arrived(sim, Side::Left), config.left.players, arrived(sim, Side::Right), config.right.players));
      }
    } else if (!second_kick && g.half() == 2 && g.play_mode() == PlayMode::BeforeKickOff) {
      if (!half_time_seen) half_time_seen = sim.server_time();
      if (sim.server_time() - *half_time_seen >= kHalfTimePause - 1e-9) {
        sim.receive_trainer("(kickOff Right)", "match");
        second_kick = true;
      }
    }
    for (std::size_t k = 0; k < config.trainer_events.size(); ++k) {
      if (!event_sent[k] && first_kick && g.time() >= config.trainer_events[k].game_time - 1e-9) {
        sim.receive_trainer(config.trainer_events[k].command, "match");
        event_sent[k] = true;
      }
    }
    if (config.on_cycle) config.on_cycle(g);
    if (config.on_simulation) config.on_simulation(sim);
    progress.update(sim, start);
    if (sim.server_time() > give_up_server_time) break;  // incomplete: completed stays false
  }

  // A few more cycles so that the replay's last frames show GameOver (the clock stands still there).
  for (int k = 0; k < kCyclesAfterGameOver && game_over(sim); ++k) {
    if (!field.cycle()) break;
    if (config.on_cycle) config.on_cycle(sim.game_state());
  }
  const auto& g = sim.game_state();
  r.score_left = g.score(Side::Left);
  r.score_right = g.score(Side::Right);
  for (const auto& goal : sim.referee().goals())
    r.goals.push_back(GoalEvent{goal.game_time, goal.team, goal.unum});
  r.fouls = static_cast<int>(sim.referee().fouls().size());
  r.cycles = sim.cycles();
  r.game_time = g.time();
  r.completed = g.play_mode() == PlayMode::GameOver;

  sim.set_monitor_sink(nullptr);
  if (replay) replay->close();
  field.close();  // TCP players see the server close and exit
  processes.stop_all();
  r.wall_s = seconds_since(start);
  return r;
}

nlohmann::json to_json(const MatchResult& r) {
  nlohmann::json goals = nlohmann::json::array();
  for (const auto& g : r.goals) {
    goals.push_back(
        {{"time", g.time}, {"team", std::string(protocol::side_name_lower(g.team))}, {"unum", g.unum}});
  }
  return {{"team_left", r.team_left},
          {"team_right", r.team_right},
          {"score_left", r.score_left},
          {"score_right", r.score_right},
          {"goals", goals},
          {"replay", r.replay},
          {"seed", r.seed},
          {"cycles", r.cycles},
          {"game_time", r.game_time},
          {"wall_s", r.wall_s},
          {"realtime_ratio", r.wall_s > 0.0 ? r.game_time / r.wall_s : 0.0},
          {"fouls", r.fouls},
          {"completed", r.completed}};
}

MatchResult match_result_from_json(const nlohmann::json& j) {
  MatchResult r;
  r.team_left = j.at("team_left").get<std::string>();
  r.team_right = j.at("team_right").get<std::string>();
  r.score_left = j.at("score_left").get<int>();
  r.score_right = j.at("score_right").get<int>();
  for (const auto& g : j.at("goals")) {
    GoalEvent e;
    e.time = g.at("time").get<double>();
    const auto team = protocol::parse_side(g.at("team").get<std::string>());
    if (!team) throw nlohmann::json::other_error::create(501, "goal team is not left/right", &g);
    e.team = *team;
    e.unum = g.at("unum").get<int>();
    r.goals.push_back(e);
  }
  r.replay = j.at("replay").get<std::string>();
  r.seed = j.at("seed").get<std::uint64_t>();
  r.cycles = j.at("cycles").get<std::uint64_t>();
  r.game_time = j.at("game_time").get<double>();
  r.wall_s = j.at("wall_s").get<double>();
  r.fouls = j.at("fouls").get<int>();
  r.completed = j.at("completed").get<bool>();
  return r;
}

}  // namespace kicklab::match
