#pragma once
// A rules scene: a Simulation with standing in-process players, driven by trainer commands as a person at
// rcssserver3d's monitor port would (rcssserver3d.md 7.3). Every rule test builds one, moves players and the
// ball with (agent ...) / (ball ...) / (playMode ...), runs cycles and checks play mode, score and places.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "protocol/side.hpp"
#include "referee/play_mode.hpp"
#include "server/scripted_agent.hpp"
#include "server/simulation.hpp"

namespace kicklab::rules_test {

using protocol::Side;
using referee::PlayMode;

struct ScenePlayer {
  ScenePlayer() = default;
  ScenePlayer(Side side_, int unum_, int type_ = 0, double beam_x_ = -3.0, double beam_y_ = 0.0,
              std::shared_ptr<std::string> say_next_ = {})
      : side(side_), unum(unum_), type(type_), beam_x(beam_x_), beam_y(beam_y_), say_next(std::move(say_next_)) {}
  Side side = Side::Left;
  int unum = 1;
  int type = 0;
  double beam_x = -3.0;  // own-side beam coordinates, as the agent sends them
  double beam_y = 0.0;
  // When set, the next reply of this player carries *say_next in addition (e.g. "(pass)"), once.
  std::shared_ptr<std::string> say_next;
};

// The scripted stand agent, plus a one-off extra effector message on demand.
class SceneAgent : public server::InProcessAgent {
 public:
  SceneAgent(server::ScriptedAgentConfig c, std::shared_ptr<std::string> extra)
      : agent_(std::move(c)), extra_(std::move(extra)) {}
  std::string connect() override { return agent_.connect(); }
  std::string act(std::string_view perception) override {
    std::string reply = agent_.act(perception);
    if (extra_ && !extra_->empty()) {
      reply.insert(0, *extra_);
      extra_->clear();
    }
    return reply;
  }

 private:
  server::ScriptedAgent agent_;
  std::shared_ptr<std::string> extra_;
};

inline const char* team_word(Side s) { return s == Side::Left ? "Left" : "Right"; }

class Scene {
 public:
  // Connects the players (left ones first, so the left team name gets the left side) and runs the
  // handshake: after the constructor every player has its robot, its number and its beam, in BeforeKickOff.
  explicit Scene(const std::vector<ScenePlayer>& players, std::uint64_t seed = 1, bool noise = false,
                 std::optional<referee::RefereeRules> rules = std::nullopt) {
    server::SimulationOptions o;
    o.seed = seed;
    o.noise = noise;
    o.rules = rules;
    sim_ = std::make_unique<server::Simulation>(o);
    for (int pass = 0; pass < 2; ++pass) {
      for (const auto& p : players) {
        if ((pass == 0) != (p.side == Side::Left)) continue;
        server::ScriptedAgentConfig c;
        c.team = p.side == Side::Left ? "L" : "R";
        c.unum = p.unum;
        c.robot_type = p.type;
        c.beam_x = p.beam_x;
        c.beam_y = p.beam_y;
        sim_->connect_inprocess(std::make_unique<SceneAgent>(c, p.say_next));
      }
    }
    run_cycles(8);
  }

  server::Simulation& sim() { return *sim_; }
  referee::GameState& game() { return sim_->game_state(); }
  PlayMode mode() const { return sim_->game_state().play_mode(); }

  // One trainer message; applied at the start of the next cycle.
  void trainer(const std::string& command) { sim_->receive_trainer(command, "rules-test"); }
  void play_mode(PlayMode m) { trainer(fmt::format("(playMode {})", referee::play_mode_name(m))); }
  // Puts a player upright at (x, y) facing world yaw `yaw_deg` (0 = +x, unlike the trainer's move).
  void move(Side side, int unum, double x, double y, double yaw_deg = 0.0, double z = 0.36) {
    trainer(fmt::format("(agent (unum {})(team {})(move {} {} {} {}))", unum, team_word(side), x, y, z,
                        yaw_deg - 90.0));
  }
  void ball(double x, double y, double z = 0.042, double vx = 0.0, double vy = 0.0, double vz = 0.0) {
    trainer(fmt::format("(ball (pos {} {} {})(vel {} {} {}))", x, y, z, vx, vy, vz));
  }

  void run_cycles(int n) {
    for (int i = 0; i < n; ++i) sim_->cycle();
  }
  void run(double seconds) { run_cycles(static_cast<int>(std::lround(seconds / 0.02))); }
  // Runs until pred() or `seconds` of simulation; true when pred() became true.
  template <class Pred>
  bool run_until(Pred pred, double seconds) {
    for (long i = 0; i < std::lround(seconds / 0.02); ++i) {
      sim_->cycle();
      if (pred()) return true;
    }
    return false;
  }

  std::optional<sim::RobotId> robot(Side side, int unum) const {
    const auto id = sim_->find_agent(side, unum);
    if (!id) return std::nullopt;
    const auto info = sim_->agent(*id);
    if (!info || !info->robot) return std::nullopt;
    return info->robot;
  }
  Eigen::Vector3d torso(Side side, int unum) const {
    const auto r = robot(side, unum);
    EXPECT_TRUE(r.has_value()) << "no robot for " << team_word(side) << " " << unum;
    if (!r) return Eigen::Vector3d::Constant(NAN);
    return sim_->world().torso_pose(*r).translation();
  }
  Eigen::Vector3d ball_position() const { return sim_->world().ball_position(); }

  // Puts the ball on the player's feet, sweeping along its torso's x, until the referee records a touch by
  // it (true) or by someone else / nobody within 30 cycles (false). The ball is left where it touched.
  bool touch(Side side, int unum) {
    const auto r = robot(side, unum);
    if (!r) return false;
    const std::uint64_t before = sim_->referee().touch_count();
    for (int k = 0; k < 30; ++k) {
      const Eigen::Vector3d t = sim_->world().torso_pose(*r).translation();
      ball(t.x() + 0.1 - 0.01 * k, t.y() + 0.055);
      sim_->cycle();
      if (sim_->referee().touch_count() > before) {
        const auto& last = sim_->referee().last_touch();
        return last.side == side && last.unum == unum;
      }
    }
    return false;
  }

 private:
  std::unique_ptr<server::Simulation> sim_;
};

}  // namespace kicklab::rules_test
