// rcssserver3d's automatic fouls (rcssserver3d.md 6.7) through the whole simulation: players are put where a
// foul happens with trainer commands, the cycles run, and the referee's foul records and the players' places
// are checked. The charging geometry, which needs robots running into each other (the trainer cannot give a
// robot speed), is checked on the rule itself with chosen positions and velocities.
#include "referee/fouls.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "scene.hpp"
#include "server/scripted_agent.hpp"
#include "server/simulation.hpp"

namespace kicklab::rules_test {
namespace {

using referee::Foul;
using referee::FoulType;

constexpr double kCycle = 0.02;

const std::vector<Foul>& fouls(Scene& s) { return s.sim().referee().fouls(); }

// A trainer move with the torso at z = 0 sinks the robot into the ground; ODE throws it out and it lands
// lying (measured: torso z 0.05 after 3 s). Done in BeforeKickOff, where no foul is counted.
void lay_down(Scene& s, Side side, int unum, double x, double y) {
  s.trainer(fmt::format("(agent (unum {})(team {})(move {} {} 0 0))", unum, team_word(side), x, y));
  s.run(3.0);
}

// Cycles until the referee has recorded `count` fouls (or `seconds` ran out); the number of cycles run.
std::optional<int> cycles_until_fouls(Scene& s, std::size_t count, double seconds) {
  for (int i = 1; i <= std::lround(seconds / kCycle); ++i) {
    s.run_cycles(1);
    if (fouls(s).size() >= count) return i;
  }
  return std::nullopt;
}

// --- RepositionOutsidePos
// -----------------------------------------------------------------------------------

TEST(FoulPlaces, OutsidePositionIsTheTrainersRepos) {
  const sim::SimSpec spec = sim::default_sim_spec();
  const referee::RefereeRules rules;
  // 7.3: (repos (unum 1)(team Right)) measured (3.6, -10.5, 1.0) with the ball at the centre.
  const Eigen::Vector3d r1 =
      referee::reposition_outside_position(spec, rules, Side::Right, 1, {0.0, 0.0, 0.042});
  EXPECT_NEAR(r1.x(), 3.6, 1e-9);
  EXPECT_NEAR(r1.y(), -10.5, 1e-9);
  EXPECT_NEAR(r1.z(), 1.0, 1e-9);
  // Left team on the negative side, the side line away from the ball, numbers above 7 past the centre.
  const Eigen::Vector3d l3 =
      referee::reposition_outside_position(spec, rules, Side::Left, 3, {2.0, -1.0, 0.042});
  EXPECT_NEAR(l3.x(), -2.4, 1e-9);
  EXPECT_NEAR(l3.y(), 10.5, 1e-9);
  const Eigen::Vector3d l9 =
      referee::reposition_outside_position(spec, rules, Side::Left, 9, {0.0, 4.0, 0.042});
  EXPECT_NEAR(l9.x(), 1.2, 1e-9);
  EXPECT_NEAR(l9.y(), -10.5, 1e-9);
}

// --- Incapable -------------------------------------------------------------------------------------------

// A field player on the ground is called after GroundMaxTime = 15 s, held lifted for FoulHoldTime = 0.5 s
// (z = 1 + 0.01 n) and then beamed to RepositionOutsidePos at z = AgentRadius.
TEST(FoulIncapable, FieldPlayerOnTheGroundIsCalledAfter15sLiftedThenBeamedOut) {
  Scene s({ScenePlayer(Side::Left, 2, 0, -5.0, 1.0), ScenePlayer(Side::Right, 2, 0, -5.0, 1.0)});
  lay_down(s, Side::Left, 2, -5.0, 1.0);
  const Eigen::Vector3d lying = s.torso(Side::Left, 2);
  ASSERT_LT(lying.z(), 0.15) << "the robot did not end up lying";
  ASSERT_GT(s.torso(Side::Right, 2).z(), 0.3);

  s.play_mode(PlayMode::PlayOn);
  s.run_cycles(1);  // the first cycle the referee counts
  const double t0 = s.game().time();
  ASSERT_TRUE(fouls(s).empty());
  const auto cycles = cycles_until_fouls(s, 1, 16.0);
  ASSERT_TRUE(cycles.has_value()) << "no foul within 16 s";
  // On the ground for more than 750 cycles: the 751st counted cycle calls it (measured: exactly that).
  EXPECT_NEAR(*cycles, 750, 1);
  const Foul f = fouls(s).front();
  EXPECT_EQ(f.index, 1);
  EXPECT_EQ(f.type, FoulType::Incapable);
  EXPECT_EQ(f.side, Side::Left);
  EXPECT_EQ(f.unum, 2);
  EXPECT_NEAR(f.game_time - t0, 15.0, kCycle + 1e-9);
  // Lifted where it lay, a bit higher every cycle.
  EXPECT_TRUE(s.sim().referee().foul_referee().penalised(Side::Left, 2));
  const Eigen::Vector3d held = s.torso(Side::Left, 2);
  EXPECT_NEAR(held.z(), 1.02, 0.005);
  EXPECT_NEAR(held.x(), lying.x(), 0.1);
  s.run_cycles(10);
  EXPECT_NEAR(s.torso(Side::Left, 2).z(), 1.12, 0.005);
  s.run_cycles(14);  // 24 cycles after the call: still held
  EXPECT_GT(s.torso(Side::Left, 2).z(), 1.2);
  EXPECT_TRUE(s.sim().referee().foul_referee().penalised(Side::Left, 2));
  s.run_cycles(1);  // 0.5 s after the call: beamed to x = -0.6 (7 - 2), the side line away from the ball
  const Eigen::Vector3d out = s.torso(Side::Left, 2);
  EXPECT_NEAR(out.x(), -3.0, 1e-6);
  EXPECT_NEAR(out.y(), s.ball_position().y() < 0.0 ? 10.5 : -10.5, 1e-6);
  EXPECT_NEAR(out.z(), 0.4, 1e-6);
  EXPECT_FALSE(s.sim().referee().foul_referee().penalised(Side::Left, 2));
  // Lying off the field counts for nothing: no second foul.
  s.run(16.0);
  EXPECT_EQ(fouls(s).size(), 1u);
  EXPECT_GT(s.torso(Side::Right, 2).z(), 0.3);
}

// The goalie (unum 1) may lie twice as long: GoalieGroundMaxTime = 30 s.
TEST(FoulIncapable, GoalieOnTheGroundIsCalledAfter30s) {
  Scene s({ScenePlayer(Side::Left, 5, 0, -5.0, 0.0), ScenePlayer(Side::Right, 1, 0, -9.0, 2.0)});
  lay_down(s, Side::Right, 1, 9.0, -2.0);
  ASSERT_LT(s.torso(Side::Right, 1).z(), 0.15);
  s.play_mode(PlayMode::PlayOn);
  s.run_cycles(1);
  const double t0 = s.game().time();
  const auto cycles = cycles_until_fouls(s, 1, 31.0);
  ASSERT_TRUE(cycles.has_value()) << "no foul within 31 s";
  EXPECT_NEAR(*cycles, 1500, 1);
  EXPECT_NEAR(fouls(s).front().game_time - t0, 30.0, kCycle + 1e-9);
  EXPECT_EQ(fouls(s).front().type, FoulType::Incapable);
  EXPECT_EQ(fouls(s).front().side, Side::Right);
  EXPECT_EQ(fouls(s).front().unum, 1);
  s.run_cycles(25);
  const Eigen::Vector3d out = s.torso(Side::Right, 1);
  EXPECT_NEAR(out.x(), 3.6, 1e-6);  // +0.6 (7 - 1) for the right team
  EXPECT_NEAR(std::abs(out.y()), 10.5, 1e-6);
}

// rcssserver3d resets every counter while the game is paused: lying 10 s, a pause, then lying again needs
// the full 15 s.
TEST(FoulIncapable, APauseResetsTheCounters) {
  Scene s({ScenePlayer(Side::Left, 3, 0, -4.0, -2.0)});
  lay_down(s, Side::Left, 3, -4.0, -2.0);
  ASSERT_LT(s.torso(Side::Left, 3).z(), 0.15);
  s.play_mode(PlayMode::PlayOn);
  s.run(10.0);
  s.play_mode(PlayMode::BeforeKickOff);
  s.run(0.5);
  s.play_mode(PlayMode::PlayOn);
  s.run_cycles(1);
  ASSERT_LT(s.torso(Side::Left, 3).z(), 0.15);
  const auto cycles = cycles_until_fouls(s, 1, 16.0);
  ASSERT_TRUE(cycles.has_value());
  EXPECT_NEAR(*cycles, 750, 1);
}

// Sitting (torso between 0.15 and 0.25) is "not standing" but not "on the ground": NotStandingMaxTime = 30 s.
TEST(FoulIncapable, SittingFieldPlayerIsCalledAfter30s) {
  Scene s({ScenePlayer(Side::Left, 4, 0, -6.0, 2.0)});
  // A sunk move at z = 0.02 lands the robot sitting (measured: torso z 0.19).
  s.trainer("(agent (unum 4)(team Left)(move -6 2 0.02 0))");
  s.run(3.0);
  const double z = s.torso(Side::Left, 4).z();
  ASSERT_GE(z, 0.15);
  ASSERT_LT(z, 0.25);
  s.play_mode(PlayMode::PlayOn);
  s.run_cycles(1);
  const auto cycles = cycles_until_fouls(s, 1, 31.0);
  ASSERT_TRUE(cycles.has_value()) << "no foul within 31 s";
  EXPECT_NEAR(*cycles, 1500, 1);
  EXPECT_EQ(fouls(s).front().type, FoulType::Incapable);
  EXPECT_EQ(fouls(s).front().unum, 4);
}

// --- Illegal defence ---------------------------------------------------------------------------------------

// Four players in their own penalty area: the one that entered last (not the goalie) is moved just outside
// it (edge + AgentRadius), the short way, here over the front line at x = -15 + 1.8 + 0.4.
TEST(FoulIllegalDefence, FourthPlayerEnteringTheAreaIsMovedOut) {
  Scene s({ScenePlayer(Side::Left, 1, 0, -14.0, 0.0), ScenePlayer(Side::Left, 2, 0, -10.0, -2.0),
           ScenePlayer(Side::Left, 3, 0, -10.0, 2.0), ScenePlayer(Side::Left, 4, 0, -10.0, 0.0),
           ScenePlayer(Side::Right, 2, 0, -5.0, 0.0)});
  s.move(Side::Left, 1, -14.5, 0.0);
  s.move(Side::Left, 2, -14.0, -2.0);
  s.move(Side::Left, 3, -14.0, 2.0);
  s.run(0.5);
  s.play_mode(PlayMode::PlayOn);
  s.run(0.5);
  EXPECT_TRUE(fouls(s).empty());  // three inside is allowed
  s.move(Side::Left, 4, -13.6, 0.1);
  const auto cycles = cycles_until_fouls(s, 1, 0.2);
  ASSERT_TRUE(cycles.has_value());
  EXPECT_EQ(*cycles, 1);
  EXPECT_EQ(fouls(s).front().type, FoulType::IllegalDefence);
  EXPECT_EQ(fouls(s).front().side, Side::Left);
  EXPECT_EQ(fouls(s).front().unum, 4);
  const Eigen::Vector3d moved = s.torso(Side::Left, 4);
  EXPECT_NEAR(moved.x(), -12.8, 0.01);
  EXPECT_NEAR(moved.y(), 0.1, 0.02);
  EXPECT_GT(moved.z(), 0.3);  // moved, not lifted
  EXPECT_FALSE(s.sim().referee().foul_referee().penalised(Side::Left, 4));
  EXPECT_NEAR(s.torso(Side::Left, 2).x(), -14.0, 0.02);
  EXPECT_NEAR(s.torso(Side::Left, 3).x(), -14.0, 0.02);
  s.run(1.0);
  EXPECT_EQ(fouls(s).size(), 1u);
}

// When the goalie is the one that enters last, the field player fourth by distance to the own goal goes
// (here number 2, the farthest), over the nearer side line at |y| = 3.0 + 0.4.
TEST(FoulIllegalDefence, GoalieEnteringLastPushesOutTheFarthest) {
  Scene s({ScenePlayer(Side::Left, 1, 0, -10.0, -1.0), ScenePlayer(Side::Left, 2, 0, -10.0, -2.0),
           ScenePlayer(Side::Left, 3, 0, -10.0, 2.0), ScenePlayer(Side::Left, 4, 0, -10.0, 0.0),
           ScenePlayer(Side::Right, 2, 0, -5.0, 0.0)});
  s.move(Side::Left, 2, -14.4, -2.2);  // 2.28 m from the goal centre
  s.move(Side::Left, 3, -14.5, 2.0);   // 2.06 m
  s.move(Side::Left, 4, -13.5, 0.5);   // 1.58 m
  s.run(0.5);
  s.play_mode(PlayMode::PlayOn);
  s.run(0.5);
  EXPECT_TRUE(fouls(s).empty());
  s.move(Side::Left, 1, -14.7, -0.6);
  ASSERT_TRUE(cycles_until_fouls(s, 1, 0.2).has_value());
  EXPECT_EQ(fouls(s).front().type, FoulType::IllegalDefence);
  EXPECT_EQ(fouls(s).front().unum, 2);
  EXPECT_NEAR(s.torso(Side::Left, 2).x(), -14.4, 0.02);
  EXPECT_NEAR(s.torso(Side::Left, 2).y(), -3.4, 0.01);
  EXPECT_NEAR(s.torso(Side::Left, 1).x(), -14.7, 0.02);  // the goalie stays
  s.run(1.0);
  EXPECT_EQ(fouls(s).size(), 1u);
}

// --- Touching ---------------------------------------------------------------------------------------------

// Robots facing +y, 0.15 m apart front to back, keep touching while they stand (measured: in contact every
// cycle). A third one joining a pair makes a group of 3 > MaxTouchGroupSize 2.
TEST(FoulTouching, ThirdPlayerJoiningAPairIsPushedFromTheGroup) {
  Scene s({ScenePlayer(Side::Left, 2, 0, -6.0, 0.0), ScenePlayer(Side::Left, 3, 0, -6.0, 2.0),
           ScenePlayer(Side::Left, 4, 0, -6.0, 4.0), ScenePlayer(Side::Right, 2, 0, -5.0, 0.0)});
  s.move(Side::Left, 2, -5.0, 0.0, 90.0);
  s.move(Side::Left, 3, -5.0, 0.15, 90.0);
  s.play_mode(PlayMode::PlayOn);
  s.run(1.0);
  EXPECT_TRUE(fouls(s).empty());  // two touching is allowed
  s.move(Side::Left, 4, -5.0, 0.30, 90.0);
  const auto cycles = cycles_until_fouls(s, 1, 0.2);
  ASSERT_TRUE(cycles.has_value());
  EXPECT_EQ(*cycles, 1);
  EXPECT_EQ(fouls(s).front().type, FoulType::Touching);
  EXPECT_EQ(fouls(s).front().side, Side::Left);
  EXPECT_EQ(fouls(s).front().unum, 4);
  // Pushed 0.4 m straight away from the group's centre (near the middle robot, y = 0.15).
  const Eigen::Vector3d pushed = s.torso(Side::Left, 4);
  EXPECT_NEAR(pushed.y(), 0.30 + 0.4, 0.03);
  EXPECT_NEAR(pushed.x(), -5.0, 0.03);
  EXPECT_GT(pushed.z(), 0.3);
  EXPECT_NEAR(s.torso(Side::Left, 3).y(), 0.15, 0.03);
  s.run(1.0);
  EXPECT_EQ(fouls(s).size(), 1u);
}

// An opponent joining a pair: its team is the minority, so one of the pair goes (rcssserver3d's last
// opponent in the group; here the left player with the higher connection order, number 3, at the far end).
TEST(FoulTouching, OpponentJoiningAPairPushesOneOfThePair) {
  Scene s({ScenePlayer(Side::Left, 2, 0, -6.0, 0.0), ScenePlayer(Side::Left, 3, 0, -6.0, 2.0),
           ScenePlayer(Side::Right, 2, 0, -5.0, 0.0)});
  s.move(Side::Left, 3, -5.0, 0.0, 90.0);
  s.move(Side::Left, 2, -5.0, 0.15, 90.0);
  s.play_mode(PlayMode::PlayOn);
  s.run(1.0);
  EXPECT_TRUE(fouls(s).empty());
  s.move(Side::Right, 2, -5.0, 0.30, 90.0);
  ASSERT_TRUE(cycles_until_fouls(s, 1, 0.2).has_value());
  EXPECT_EQ(fouls(s).front().type, FoulType::Touching);
  EXPECT_EQ(fouls(s).front().side, Side::Left);
  EXPECT_EQ(fouls(s).front().unum, 3);
  EXPECT_NEAR(s.torso(Side::Left, 3).y(), 0.0 - 0.4, 0.03);
  EXPECT_NEAR(s.torso(Side::Right, 2).y(), 0.30, 0.03);
}

// Two opponents standing in contact: no touching foul (2 is allowed) and no charging (nobody moves).
TEST(FoulTouching, TwoStandingOpponentsInContactAreNoFoul) {
  Scene s({ScenePlayer(Side::Left, 2, 0, -6.0, 0.0), ScenePlayer(Side::Right, 2, 0, -6.0, 0.0)});
  s.move(Side::Left, 2, -5.0, 0.0, 90.0);
  s.move(Side::Right, 2, -5.0, 0.15, 90.0);
  s.play_mode(PlayMode::PlayOn);
  int touching = 0;
  for (int i = 0; i < 100; ++i) {
    s.run_cycles(1);
    for (const auto& c : s.sim().world().contacts()) {
      if (c.other == sim::ContactEvent::Other::Robot) {
        ++touching;
        break;
      }
    }
  }
  EXPECT_GT(touching, 90);  // the scene does what it is meant to
  EXPECT_TRUE(fouls(s).empty());
}

// --- Crowding (off in 0.7.3; driven here with the 2010-2016 values) ---------------------------------------

std::vector<referee::Player> referee_players(Scene& s) {
  std::vector<referee::Player> out;
  for (const auto& a : s.sim().agents()) {
    if (a.robot) out.push_back(referee::Player{a.side, a.unum, *a.robot, a.robot_type});
  }
  return out;
}

// While an opponent is within MinOppDistance 0.8 of the ball, a team's second nearest must keep 0.4 m and
// its third nearest 1.0 m from it; the nearest may stay. The kick-off team is exempt at its kick-off.
// rcssserver3d 0.7.3 (all three distances 0) calls nothing here.
TEST(FoulCrowding, SecondAndThirdNearestTooCloseToTheBallWhenAnOpponentIsThere) {
  Scene s({ScenePlayer(Side::Left, 2, 0, -6.0, 0.0), ScenePlayer(Side::Left, 3, 0, -6.0, 2.0),
           ScenePlayer(Side::Left, 4, 0, -6.0, 4.0), ScenePlayer(Side::Right, 2, 0, -6.0, 0.0)});
  s.move(Side::Left, 2, -0.3, 0.0);   // nearest the ball at the centre
  s.move(Side::Left, 3, 0.0, -0.38);  // second, 0.38 <= 0.4
  s.move(Side::Left, 4, 0.0, 0.9);    // third, 0.9 <= 1.0
  s.move(Side::Right, 2, 0.6, 0.0, 180.0);
  s.play_mode(PlayMode::PlayOn);
  s.run(0.5);
  ASSERT_TRUE(fouls(s).empty());  // the simulation's own referee (0.7.3 values) calls nothing

  referee::RefereeRules rules;
  rules.min_opp_distance = 0.8;
  rules.min_2pl_distance = 0.4;
  rules.min_3pl_distance = 1.0;
  referee::FoulReferee off(s.sim().spec(), referee::RefereeRules{});
  referee::FoulReferee on(s.sim().spec(), rules);
  referee::GameState kick_off;
  kick_off.set_play_mode(PlayMode::KickOffLeft);
  for (int i = 0; i < 10; ++i) {
    s.run_cycles(1);
    on.update(kick_off, s.sim().world(), referee_players(s), {});
    off.update(kick_off, s.sim().world(), referee_players(s), {});
  }
  EXPECT_TRUE(on.fouls().empty());  // the left team kicks off

  referee::GameState play_on;
  play_on.set_play_mode(PlayMode::PlayOn);
  s.run_cycles(1);
  on.update(play_on, s.sim().world(), referee_players(s), {});
  off.update(play_on, s.sim().world(), referee_players(s), {});
  EXPECT_TRUE(off.fouls().empty());
  ASSERT_EQ(on.fouls().size(), 2u);
  EXPECT_EQ(on.fouls()[0].type, FoulType::Crowding);
  EXPECT_EQ(on.fouls()[0].unum, 3);
  EXPECT_EQ(on.fouls()[1].type, FoulType::Crowding);
  EXPECT_EQ(on.fouls()[1].unum, 4);
  EXPECT_EQ(on.fouls()[1].index, 2);
  EXPECT_TRUE(on.penalised(Side::Left, 3));  // held and beamed like a fallen player
  EXPECT_FALSE(on.penalised(Side::Left, 2));
  EXPECT_GT(s.torso(Side::Left, 3).z(), 1.0);
}

// --- Charging (through the physics) -----------------------------------------------------------------------

// Two standing opponents facing +x, B `gap` m ahead of A, whose agents drive only the head: the test turns
// A's ankles forward (lle5, rle5 at +1.5 rad/s), so A leans into B's back ever faster (measured: 0.36 m/s
// after 8 cycles, 0.55 m/s after 12).
class LungeScene {
 public:
  LungeScene(int unum_a, double x, double gap) {
    server::SimulationOptions o;
    o.seed = 1;
    o.noise = false;
    sim_ = std::make_unique<server::Simulation>(o);
    for (const char* team : {"L", "R"}) {
      server::ScriptedAgentConfig c;
      c.team = team;
      c.unum = team[0] == 'L' ? unum_a : 2;
      c.beam_x = -5.0;
      c.effectors = {"he1", "he2"};
      sim_->connect_inprocess(std::make_unique<server::ScriptedAgent>(c));
    }
    for (int i = 0; i < 8; ++i) sim_->cycle();
    trainer(fmt::format("(agent (unum {})(team Left)(move {} 0 0.36 -90))", unum_a, x));
    trainer(fmt::format("(agent (unum 2)(team Right)(move {} 0 0.36 -90))", x + gap));
    trainer("(playMode PlayOn)");
    for (int i = 0; i < 75; ++i) sim_->cycle();  // stand still for 1.5 s
    a_ = robot(Side::Left, unum_a);
    b_ = robot(Side::Right, 2);
  }

  // Leans A forward for up to `cycles` cycles, until a foul is called; returns A's fastest torso speed
  // along x before the first robot contact, and whether a contact happened.
  struct Result {
    double speed_before_contact = 0.0;
    bool contact = false;
    int cycles = 0;
  };
  Result lunge(int cycles) {
    const auto& model = sim_->world().model(a_);
    const std::size_t ankles[] = {model.joint_by_effector("lle5"), model.joint_by_effector("rle5")};
    Result r;
    for (int i = 0; i < cycles && sim_->referee().fouls().empty(); ++i) {
      for (const std::size_t j : ankles) sim_->world().set_joint_velocity(a_, j, 1.5);
      sim_->cycle();
      ++r.cycles;
      for (const auto& c : sim_->world().contacts())
        r.contact = r.contact || c.other == sim::ContactEvent::Other::Robot;
      if (!r.contact)
        r.speed_before_contact = std::max(r.speed_before_contact, sim_->world().torso_velocity(a_).x());
    }
    return r;
  }

  server::Simulation& sim() { return *sim_; }
  Eigen::Vector3d torso_a() const { return sim_->world().torso_pose(a_).translation(); }
  Eigen::Vector3d torso_b() const { return sim_->world().torso_pose(b_).translation(); }

 private:
  void trainer(const std::string& c) { sim_->receive_trainer(c, "rules-test"); }
  sim::RobotId robot(Side side, int unum) const {
    const auto id = sim_->find_agent(side, unum);
    EXPECT_TRUE(id.has_value());
    return id ? sim_->agent(*id)->robot.value_or(0) : 0;
  }
  std::unique_ptr<server::Simulation> sim_;
  sim::RobotId a_ = 0, b_ = 0;
};

// Running into an opponent at >= 0.4 m/s (averaged over 3 cycles), towards the contact, far from the ball:
// charging, called in the cycle of the contact (nothing reset the contact clock before), then the usual
// penalty: held 0.5 s, beamed outside.
TEST(FoulCharging, LeaningIntoAnOpponentFastIsCharging) {
  LungeScene s(2, -5.0, 0.30);
  const auto r = s.lunge(30);
  EXPECT_GE(r.speed_before_contact, 0.5);
  EXPECT_TRUE(r.contact);
  ASSERT_EQ(s.sim().referee().fouls().size(), 1u);
  const Foul f = s.sim().referee().fouls().front();
  EXPECT_EQ(f.type, FoulType::Charging);
  EXPECT_EQ(f.side, Side::Left);
  EXPECT_EQ(f.unum, 2);
  EXPECT_GT(s.torso_a().z(), 1.0);
  EXPECT_GT(s.torso_b().z(), 0.3);  // the victim stays
  for (int i = 0; i < 25; ++i) s.sim().cycle();
  EXPECT_NEAR(s.torso_a().x(), -3.0, 1e-6);
  EXPECT_NEAR(std::abs(s.torso_a().y()), 10.5, 1e-6);
  EXPECT_EQ(s.sim().referee().fouls().size(), 1u);
}

// The same lean against an opponent 5 cm nearer: the contact comes at about 0.31 m/s, under ChargingMinSpeed.
TEST(FoulCharging, LeaningIntoAnOpponentSlowlyIsNoFoul) {
  LungeScene s(2, -5.0, 0.25);
  const auto r = s.lunge(30);
  EXPECT_TRUE(r.contact);
  EXPECT_LT(r.speed_before_contact, 0.4);
  EXPECT_GT(r.speed_before_contact, 0.2);
  EXPECT_TRUE(s.sim().referee().fouls().empty());
}

// A goalie in its own penalty area is exempt: the same fast lean by the left goalie at x = -14.5 is no foul.
TEST(FoulCharging, GoalieInItsAreaIsExempt) {
  LungeScene s(1, -14.5, 0.30);
  const auto r = s.lunge(30);
  EXPECT_GE(r.speed_before_contact, 0.5);
  EXPECT_TRUE(r.contact);
  EXPECT_TRUE(s.sim().referee().fouls().empty());
}

// --- Charging (the rule's geometry) ---------------------------------------------------------------------

struct PairSpec {
  Eigen::Vector2d a, va, b, vb, ball;
};

referee::ChargingVerdict judge(const PairSpec& p) {
  referee::ChargingPair pair;
  pair.position = {p.a, p.b};
  pair.velocity = {p.va, p.vb};
  pair.contact = (p.a + p.b) / 2.0;
  pair.ball = p.ball;
  return referee::judge_charging(referee::RefereeRules{}, pair);
}

TEST(FoulCharging, FarFromTheBallTheOneRunningInCharges) {
  const Eigen::Vector2d ball(10.0, 0.0);
  // 0.6 m/s straight at a standing opponent: charging (>= 0.4 m/s, towards the contact >= 0.2 m/s).
  auto v = judge({{0.0, 0.0}, {0.6, 0.0}, {0.25, 0.0}, {0.0, 0.0}, ball});
  EXPECT_TRUE(v.charging[0]);
  EXPECT_FALSE(v.charging[1]);
  EXPECT_FALSE(v.called_off);
  // Too slow: 0.3 m/s.
  v = judge({{0.0, 0.0}, {0.3, 0.0}, {0.25, 0.0}, {0.0, 0.0}, ball});
  EXPECT_FALSE(v.charging[0]);
  // Fast but passing by (moving across the line to the opponent): no speed towards the contact.
  v = judge({{0.0, 0.0}, {0.0, 0.6}, {0.25, 0.0}, {0.0, 0.0}, ball});
  EXPECT_FALSE(v.charging[0]);
  // 0.45 m/s at 60 degrees off: 0.225 towards the contact, still charging; at 70 degrees (0.15) not.
  v = judge({{0.0, 0.0},
             {0.45 * std::cos(std::numbers::pi / 3), 0.45 * std::sin(std::numbers::pi / 3)},
             {0.25, 0.0},
             {0.0, 0.0},
             ball});
  EXPECT_TRUE(v.charging[0]);
  const double a70 = 70.0 * std::numbers::pi / 180.0;
  v = judge({{0.0, 0.0}, {0.45 * std::cos(a70), 0.45 * std::sin(a70)}, {0.25, 0.0}, {0.0, 0.0}, ball});
  EXPECT_FALSE(v.charging[0]);
  // Both running into each other: called off.
  v = judge({{0.0, 0.0}, {0.6, 0.0}, {0.25, 0.0}, {-0.6, 0.0}, ball});
  EXPECT_TRUE(v.charging[0] && v.charging[1]);
  EXPECT_TRUE(v.called_off);
}

TEST(FoulCharging, NearTheBallPlayingTheBallIsNoCharge) {
  // A runs for the ball straight ahead, B stands beside the path, farther from the ball: no charge.
  auto v = judge({{0.0, 0.0}, {0.6, 0.0}, {0.1, 0.3}, {0.0, 0.0}, {0.3, 0.0}});
  EXPECT_FALSE(v.charging[0]);
  EXPECT_FALSE(v.charging[1]);
  // A runs at B with the ball off to the side (45 degrees): charging.
  v = judge({{0.0, 0.0}, {0.6, 0.0}, {0.25, 0.0}, {0.0, 0.0}, {0.5, 0.5}});
  EXPECT_TRUE(v.charging[0]);
  // A runs through B towards the ball behind B: B is nearer the ball, A charges.
  v = judge({{0.0, 0.0}, {0.6, 0.0}, {0.25, 0.0}, {0.0, 0.0}, {0.8, 0.0}});
  EXPECT_TRUE(v.charging[0]);
  EXPECT_FALSE(v.charging[1]);
  EXPECT_FALSE(v.called_off);
  // The contact within 0.1 m of the ball: called off.
  v = judge({{0.0, 0.0}, {0.6, 0.0}, {0.25, 0.0}, {0.0, 0.0}, {0.17, 0.0}});
  EXPECT_TRUE(v.called_off);
}

}  // namespace
}  // namespace kicklab::rules_test
