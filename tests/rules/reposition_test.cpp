// rcssserver3d's player moves around restarts (referee/reposition.hpp; rcssserver3d.md 6.3-6.5, 6.7).
// The unit tests stand real robots in a Simulation (PlayOn, where the referee moves nobody), call the
// Repositioner directly and measure where the robots' torsos went.
#include "referee/reposition.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "referee/rules.hpp"
#include "scene.hpp"

namespace kicklab::rules_test {
namespace {

using referee::Player;
using referee::Repositioner;

constexpr double kTol = 1e-6;  // a move is a rigid translation: positions are exact up to rounding

const referee::RefereeRules kRules{};  // rcssserver3d's defaults
const double kR = kRules.agent_radius;

std::vector<Player> players_of(Scene& s) {
  std::vector<Player> out;
  for (const auto& a : s.sim().agents()) {
    if (!a.robot) continue;
    out.push_back({a.side, a.unum, *a.robot, a.robot_type});
  }
  return out;
}

// A scene in PlayOn with the players put where asked (trainer moves), standing still.
struct Placed {
  Side side;
  int unum;
  double x;
  double y;
};

std::unique_ptr<Scene> scene_with(const std::vector<Placed>& placed, const Eigen::Vector2d& ball) {
  std::vector<ScenePlayer> players;
  int per_team[2] = {0, 0};
  for (const auto& p : placed) {
    // Beams 1.2 m apart along each team's own side; the trainer moves them afterwards.
    const int k = per_team[p.side == Side::Left ? 0 : 1]++;
    players.push_back(ScenePlayer(p.side, p.unum, 0, -14.0 + 1.2 * k, -9.0));
    // Up to five of type 0, then the other types in turn (a full team must mix types, 2.5).
    players.back().type = k < 5 ? 0 : 1 + (k - 5) % 4;
  }
  auto s = std::make_unique<Scene>(players);
  s->play_mode(PlayMode::PlayOn);
  s->run_cycles(1);
  for (const auto& p : placed) s->move(p.side, p.unum, p.x, p.y);
  s->ball(ball.x(), ball.y());
  s->run_cycles(3);
  return s;
}

Eigen::Vector2d xy(Scene& s, Side side, int unum) { return s.torso(side, unum).head<2>(); }

// The rules judge a player by its bounding rectangle.
Repositioner::Footprint rect(Scene& s, Side side, int unum) {
  return Repositioner::footprint(s.sim().world(), *s.robot(side, unum));
}
double distance_to(const Repositioner::Footprint& f, const Eigen::Vector2d& p) {
  const double dx = std::max({f.min.x() - p.x(), 0.0, p.x() - f.max.x()});
  const double dy = std::max({f.min.y() - p.y(), 0.0, p.y() - f.max.y()});
  return std::hypot(dx, dy);
}
bool overlaps(const Repositioner::Footprint& f, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  return f.max.x() > lo.x() && f.min.x() < hi.x() && f.max.y() > lo.y() && f.min.y() < hi.y();
}
// The left penalty area.
const Eigen::Vector2d kAreaMin(-15.0, -3.0);
const Eigen::Vector2d kAreaMax(-15.0 + 1.8, 3.0);

// No two players closer than two bounding circles.
void expect_apart(Scene& s) {
  const auto ps = players_of(s);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    for (std::size_t j = i + 1; j < ps.size(); ++j) {
      const double d = (s.torso(ps[i].side, ps[i].unum) - s.torso(ps[j].side, ps[j].unum)).head<2>().norm();
      EXPECT_GE(d, 2.0 * kR - kTol) << team_word(ps[i].side) << ps[i].unum << " and " << team_word(ps[j].side)
                                    << ps[j].unum;
    }
  }
}

TEST(Reposition, FootprintIsTheRectangleAroundTheStandingRobot) {
  auto s = scene_with({{Side::Left, 1, -5.0, 0.0}}, {0.0, 0.0});
  const auto f = rect(*s, Side::Left, 1);
  const Eigen::Vector2d size = f.max - f.min;
  EXPECT_TRUE((f.min.array() < f.centre.array()).all() && (f.centre.array() < f.max.array()).all());
  EXPECT_GT(size.y(), 0.2);  // shoulder to shoulder, across its facing (+x)
  EXPECT_LT(size.y(), 0.4);
  EXPECT_GT(size.x(), 0.15);  // heel to toe
  EXPECT_LT(size.x(), size.y());
  // Turned to face +y the rectangle turns with it.
  s->move(Side::Left, 1, -5.0, 0.0, 90.0);
  s->run_cycles(3);
  const auto g = rect(*s, Side::Left, 1);
  EXPECT_NEAR(g.max.x() - g.min.x(), size.y(), 0.01);
  EXPECT_NEAR(g.max.y() - g.min.y(), size.x(), 0.01);
}

TEST(Reposition, KickOffSendsTheOtherTeamToItsHalfAndOutOfTheCentreCircle) {
  auto s = scene_with({{Side::Left, 1, -5.0, 0.0},
                       {Side::Right, 2, -1.0, 2.0},  // in the kicking team's half
                       {Side::Right, 3, 1.5, -0.5},  // own half, but in the centre circle
                       {Side::Right, 4, 6.0, 3.0}},  // where it belongs
                      {0.0, 0.0});
  s->move(Side::Right, 2, -1.0, 2.0, 37.0);  // facing 37 degrees: the move keeps that
  s->run_cycles(3);
  const Eigen::Isometry3d before = s->sim().world().torso_pose(*s->robot(Side::Right, 2));
  Repositioner rep(s->sim().spec(), kRules, 1);
  EXPECT_EQ(rep.clear_for_kick_off(s->sim().world(), players_of(*s), Side::Left), 2);
  EXPECT_NEAR(xy(*s, Side::Right, 2).x(), kRules.kick_off_clear_x, kTol);
  EXPECT_NEAR(xy(*s, Side::Right, 2).y(), 2.0, 0.02);  // y kept
  const Eigen::Isometry3d after = s->sim().world().torso_pose(*s->robot(Side::Right, 2));
  EXPECT_NEAR(after.translation().z(), before.translation().z(), kTol);  // torso height kept
  EXPECT_LT((after.linear() - before.linear()).norm(), 1e-9);            // and orientation
  EXPECT_NEAR(xy(*s, Side::Right, 3).x(), kRules.kick_off_clear_x, kTol);
  EXPECT_GE(distance_to(rect(*s, Side::Right, 3), Eigen::Vector2d::Zero()), kRules.centre_circle_radius);
  EXPECT_NEAR(xy(*s, Side::Right, 4).x(), 6.0, 0.02);
  EXPECT_NEAR(xy(*s, Side::Left, 1).x(), -5.0, 0.02);
  // Cleared players are not moved again in the next cycle.
  EXPECT_EQ(rep.clear_for_kick_off(s->sim().world(), players_of(*s), Side::Left), 0);
}

TEST(Reposition, KickOffLetsTheKickingTeamStayCompletelyInsideTheCentreCircle) {
  auto s = scene_with({{Side::Left, 1, 0.6, 0.3},  // opponents' side, but wholly inside the circle
                       {Side::Left, 2, 1.7, 0.8},  // opponents' side, a corner pokes out of the centre circle
                       {Side::Left, 3, 4.0, -3.0},  // opponents' half
                       {Side::Right, 4, 8.0, 0.0}},
                      {0.0, 0.0});
  Repositioner rep(s->sim().spec(), kRules, 1);
  // L2's corners before the move: the one farthest from the centre spot is outside the circle.
  const auto f2 = rect(*s, Side::Left, 2);
  EXPECT_GT(std::hypot(f2.max.x(), f2.max.y()), kRules.centre_circle_radius);
  EXPECT_EQ(rep.clear_for_kick_off(s->sim().world(), players_of(*s), Side::Left), 2);
  EXPECT_NEAR(xy(*s, Side::Left, 1).x(), 0.6, 0.02);
  EXPECT_NEAR(xy(*s, Side::Left, 2).x(), -kRules.kick_off_clear_x, kTol);
  EXPECT_NEAR(xy(*s, Side::Left, 3).x(), -kRules.kick_off_clear_x, kTol);
  EXPECT_NEAR(xy(*s, Side::Left, 3).y(), -3.0, 0.02);
}

TEST(Reposition, BeforeKickOffKeepsBothTeamsInTheirHalvesUnlessAnyPositionIsAllowed) {
  // All face +x. R3's centre is in its half but its heels reach over x = 0; L4's toes stop short of it.
  const std::vector<Placed> placed{{Side::Left, 1, 0.2, 1.0},
                                   {Side::Right, 2, -0.3, -1.0},
                                   {Side::Right, 3, 0.03, 4.0},
                                   {Side::Left, 4, -0.25, -4.0}};
  {
    auto s = scene_with(placed, {0.0, 0.0});
    EXPECT_LT(rect(*s, Side::Right, 3).min.x(), 0.0);
    EXPECT_LT(rect(*s, Side::Left, 4).max.x(), 0.0);
    Repositioner rep(s->sim().spec(), kRules, 1);
    EXPECT_EQ(rep.keep_in_own_half(s->sim().world(), players_of(*s)), 3);
    EXPECT_NEAR(xy(*s, Side::Left, 1).x(), -kRules.kick_off_clear_x, kTol);
    EXPECT_NEAR(xy(*s, Side::Right, 2).x(), kRules.kick_off_clear_x, kTol);
    EXPECT_NEAR(xy(*s, Side::Right, 3).x(), kRules.kick_off_clear_x, kTol);
    EXPECT_NEAR(xy(*s, Side::Left, 4).x(), -0.25, 0.02);  // a kicker may stand right behind the line
    EXPECT_EQ(rep.keep_in_own_half(s->sim().world(), players_of(*s)), 0);
  }
  {
    auto s = scene_with(placed, {0.0, 0.0});
    referee::RefereeRules any = kRules;
    any.start_any_field_position = true;
    Repositioner rep(s->sim().spec(), any, 1);
    EXPECT_EQ(rep.keep_in_own_half(s->sim().world(), players_of(*s)), 0);
    EXPECT_NEAR(xy(*s, Side::Left, 1).x(), 0.2, 0.02);
  }
}

TEST(Reposition, KickInClearsOpponentsFromTheSpotButNotTheTakersTeam) {
  const Eigen::Vector2d spot(3.0, 10.0 - 0.042);
  auto s = scene_with({{Side::Left, 1, 2.5, 9.3},    // the taker's teammate, near the spot
                       {Side::Right, 2, 3.5, 8.8},   // its rectangle 1.1 m from the spot
                       {Side::Right, 3, 1.8, 8.5},   // 1.7 m
                       {Side::Right, 4, 7.0, 8.0}},  // 3.9 m: stays
                      spot);
  Repositioner rep(s->sim().spec(), kRules, 1);
  EXPECT_EQ(rep.clear_opponents(s->sim().world(), players_of(*s), Side::Left,
                                Eigen::Vector3d(spot.x(), spot.y(), 0.042), false),
            2);
  for (int unum : {2, 3}) {
    const Eigen::Vector2d p = xy(*s, Side::Right, unum);
    EXPECT_GE(distance_to(rect(*s, Side::Right, unum), spot), kRules.free_kick_distance) << unum;
    EXPECT_GT(p.x(), spot.x());  // towards the right team's own goal
    EXPECT_LE(std::abs(p.y()), 10.0);
  }
  EXPECT_NEAR(xy(*s, Side::Left, 1).x(), 2.5, 0.02);
  EXPECT_NEAR(xy(*s, Side::Right, 4).x(), 7.0, 0.02);
  expect_apart(*s);
}

TEST(Reposition, GoalKickClearsThePenaltyAreaOfOpponents) {
  const Eigen::Vector2d spot(-14.0, 0.0);
  // R5 is 1.7 m from the spot but clear of the area: rcssserver3d's UpdateGoalKick clears only the area,
  // not the free-kick circle, so it stays.
  auto s = scene_with({{Side::Left, 1, -14.6, 1.2},
                       {Side::Right, 2, -14.3, 2.0},   // inside the left penalty area
                       {Side::Right, 3, -13.4, -1.0},  // inside
                       {Side::Right, 4, -13.3, -3.1},  // centre outside, but the rectangle overlaps
                       {Side::Right, 5, -12.2, 0.0}},
                      spot);
  Repositioner rep(s->sim().spec(), kRules, 1);
  EXPECT_EQ(rep.clear_opponents(s->sim().world(), players_of(*s), Side::Left,
                                Eigen::Vector3d(spot.x(), spot.y(), 0.042), true),
            3);
  for (int unum : {2, 3, 4}) {
    EXPECT_FALSE(overlaps(rect(*s, Side::Right, unum), kAreaMin, kAreaMax))
        << unum << " at " << xy(*s, Side::Right, unum).transpose();
  }
  EXPECT_NEAR(xy(*s, Side::Right, 5).x(), -12.2, 0.02);
  EXPECT_NEAR(xy(*s, Side::Left, 1).x(), -14.6, 0.02);
  expect_apart(*s);
}

TEST(Reposition, RepelPushesTheTakersTeammatesOffTheBallAndKeepsThemOnTheField) {
  const Eigen::Vector2d spot(3.0, 10.0 - 0.042);
  auto s = scene_with({{Side::Left, 1, 3.25, 9.85},  // 0.27 m from the spot
                       {Side::Left, 2, 2.75, 10.3},  // off the field, 0.42 m from the spot
                       {Side::Right, 3, 5.0, 9.0}},
                      spot);
  Repositioner rep(s->sim().spec(), kRules, 1);
  EXPECT_EQ(rep.repel_for_kick(s->sim().world(), players_of(*s), Side::Left,
                               Eigen::Vector3d(spot.x(), spot.y(), 0.042)),
            2);
  for (int unum : {1, 2}) {
    const Eigen::Vector2d p = xy(*s, Side::Left, unum);
    EXPECT_GE((p - spot).norm(), kRules.kick_repel_dist - kTol) << unum;
    EXPECT_LE(std::abs(p.y()), 10.0) << unum;
  }
  // L1 goes straight out along its own direction from the ball.
  const Eigen::Vector2d dir = (Eigen::Vector2d(3.25, 9.85) - spot).normalized();
  const Eigen::Vector2d p1 = xy(*s, Side::Left, 1);
  EXPECT_NEAR((p1 - spot).normalized().dot(dir), 1.0, 0.01);
  EXPECT_NEAR(xy(*s, Side::Right, 3).x(), 5.0, 0.02);
  expect_apart(*s);
}

TEST(Reposition, DropBallMovesBothTeamsBackAndAlongTheGoalLineWhenBehindIt) {
  {
    const Eigen::Vector2d ball(5.0, 0.0);
    auto s =
        scene_with({{Side::Left, 1, 5.6, 0.6}, {Side::Right, 2, 4.2, -0.8}, {Side::Left, 3, 9.0, 0.0}}, ball);
    Repositioner rep(s->sim().spec(), kRules, 1);
    EXPECT_EQ(
        rep.clear_for_drop_ball(s->sim().world(), players_of(*s), Eigen::Vector3d(ball.x(), ball.y(), 0.042)),
        2);
    EXPECT_NEAR(xy(*s, Side::Left, 1).x(), ball.x() - kRules.drop_ball_move_dist, kTol);
    EXPECT_NEAR(xy(*s, Side::Right, 2).x(), ball.x() + kRules.drop_ball_move_dist, kTol);
    EXPECT_NEAR(xy(*s, Side::Left, 3).x(), 9.0, 0.02);
  }
  {
    // Right team near its own goal line: x + 2.5 would be behind it, so it goes 2.5 m from the ball in y.
    const Eigen::Vector2d ball(13.5, 5.0);
    auto s = scene_with({{Side::Right, 1, 14.2, 5.5}, {Side::Left, 2, 12.5, 4.0}}, ball);
    Repositioner rep(s->sim().spec(), kRules, 1);
    EXPECT_EQ(
        rep.clear_for_drop_ball(s->sim().world(), players_of(*s), Eigen::Vector3d(ball.x(), ball.y(), 0.042)),
        2);
    const Eigen::Vector2d r1 = xy(*s, Side::Right, 1);
    EXPECT_NEAR(r1.x(), 14.2, 0.02);
    EXPECT_NEAR(r1.y(), ball.y() - kRules.drop_ball_move_dist, kTol);
    for (const auto& [side, unum] : {std::pair{Side::Right, 1}, std::pair{Side::Left, 2}}) {
      EXPECT_GE(distance_to(rect(*s, side, unum), ball), kRules.drop_ball_clear_radius);
      EXPECT_LE(std::abs(xy(*s, side, unum).x()), 15.0);
    }
  }
}

TEST(Reposition, PassModeKeepsOpponentsOneMetreFromTheBall) {
  const Eigen::Vector2d ball(2.0, 1.0);
  auto s =
      scene_with({{Side::Left, 1, 1.4, 1.0}, {Side::Right, 2, 2.5, 1.2}, {Side::Right, 3, 4.0, 1.0}}, ball);
  Repositioner rep(s->sim().spec(), kRules, 1);
  EXPECT_EQ(rep.keep_opponents_away(s->sim().world(), players_of(*s), Side::Left,
                                    Eigen::Vector3d(ball.x(), ball.y(), 0.042)),
            1);
  EXPECT_NEAR((xy(*s, Side::Right, 2) - ball).norm(), kRules.pass_mode_min_opp_ball_dist, 0.01);
  EXPECT_NEAR(xy(*s, Side::Left, 1).x(), 1.4, 0.02);  // the passer's team is not pushed
  EXPECT_NEAR(xy(*s, Side::Right, 3).x(), 4.0, 0.02);
}

// Six right players in the left half on one line, and one already standing where the first would go: the
// safe reposition spreads them so that no two players' circles overlap, all in the right half and out of the
// centre circle.
std::vector<Placed> crowd() {
  return {{Side::Left, 1, -6.0, 5.0},  {Side::Right, 2, -1.0, 0.0}, {Side::Right, 3, -2.0, 0.0},
          {Side::Right, 4, -3.0, 0.0}, {Side::Right, 5, -4.0, 0.0}, {Side::Right, 6, -5.0, 0.0},
          {Side::Right, 7, -6.0, 0.0}, {Side::Right, 8, 2.5, 0.0}};
}

TEST(Reposition, SafeRepositionNeverPutsPlayersOntoOneAnother) {
  auto s = scene_with(crowd(), {0.0, 0.0});
  Repositioner rep(s->sim().spec(), kRules, 3);
  EXPECT_EQ(rep.clear_for_kick_off(s->sim().world(), players_of(*s), Side::Left), 6);
  for (int unum = 2; unum <= 7; ++unum) {
    const Eigen::Vector2d p = xy(*s, Side::Right, unum);
    const auto f = rect(*s, Side::Right, unum);
    EXPECT_GE(f.min.x(), 0.0) << unum;
    EXPECT_GE(distance_to(f, Eigen::Vector2d::Zero()), kRules.centre_circle_radius) << unum;
    EXPECT_LE(std::abs(p.x()), 15.0);
    EXPECT_LE(std::abs(p.y()), 10.0);
  }
  expect_apart(*s);
  EXPECT_EQ(rep.clear_for_kick_off(s->sim().world(), players_of(*s), Side::Left), 0);
}

TEST(Reposition, AWholeTeamInTheWrongHalfIsSpreadOverItsOwn) {
  std::vector<Placed> placed;
  for (int unum = 1; unum <= 11; ++unum) {
    placed.push_back({Side::Left, unum, -2.0 - unum, 5.0});
    placed.push_back({Side::Right, unum, -0.5 - unum, unum % 2 == 0 ? 0.5 : -0.5});
  }
  auto s = scene_with(placed, {0.0, 0.0});
  ASSERT_EQ(players_of(*s).size(), 22u);
  Repositioner rep(s->sim().spec(), kRules, 5);
  EXPECT_EQ(rep.clear_for_kick_off(s->sim().world(), players_of(*s), Side::Left), 11);
  for (int unum = 1; unum <= 11; ++unum) {
    const auto f = rect(*s, Side::Right, unum);
    EXPECT_GE(f.min.x(), 0.0) << unum;
    EXPECT_GE(distance_to(f, Eigen::Vector2d::Zero()), kRules.centre_circle_radius) << unum;
    EXPECT_LE(std::abs(f.centre.x()), 15.0);
    EXPECT_LE(std::abs(f.centre.y()), 10.0);
  }
  expect_apart(*s);
}

TEST(Reposition, SameSeedSamePlacesOtherSeedOtherPlaces) {
  auto place = [](std::uint64_t seed) {
    auto s = scene_with(crowd(), {0.0, 0.0});
    Repositioner rep(s->sim().spec(), kRules, seed);
    rep.clear_for_kick_off(s->sim().world(), players_of(*s), Side::Left);
    std::vector<Eigen::Vector2d> out;
    for (int unum = 2; unum <= 7; ++unum) out.push_back(xy(*s, Side::Right, unum));
    return out;
  };
  const auto a = place(11);
  const auto b = place(11);
  const auto c = place(12);
  double same = 0.0;
  double other = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    same = std::max(same, (a[i] - b[i]).norm());
    other = std::max(other, (a[i] - c[i]).norm());
  }
  EXPECT_EQ(same, 0.0);
  EXPECT_GT(other, 0.01);  // the crowd needs sampled spots, and they follow the seed
}

// --- End to end: the Referee moves the players, driven only by trainer commands.

// A scene in PlayOn (where nobody is moved) with the players put where asked.
std::unique_ptr<Scene> game_with(const std::vector<Placed>& placed, const Eigen::Vector2d& ball) {
  auto s = scene_with(placed, ball);
  for (const auto& p : placed) {
    EXPECT_NEAR(xy(*s, p.side, p.unum).x(), p.x, 0.05) << "PlayOn moved " << team_word(p.side) << p.unum;
  }
  return s;
}

// Robots put by the referee keep standing where they were put (within a robot's sway).
constexpr double kSway = 0.05;

TEST(RepositionGame, BeforeKickOffSendsAPlayerBackToItsHalf) {
  Scene s({ScenePlayer(Side::Left, 1, 0, -5.0, 0.0), ScenePlayer(Side::Right, 2, 0, -5.0, 0.0)});
  s.move(Side::Left, 1, 1.0, 3.0);  // the left player walks into the right half
  s.run_cycles(4);
  ASSERT_EQ(s.mode(), PlayMode::BeforeKickOff);
  EXPECT_NEAR(s.torso(Side::Left, 1).x(), -kRules.kick_off_clear_x, kSway);
  EXPECT_NEAR(s.torso(Side::Left, 1).y(), 3.0, kSway);
  EXPECT_GT(s.torso(Side::Left, 1).z(), 0.3);
}

TEST(RepositionGame, KickOffClearsTheOtherTeamFromTheKickersHalfAndTheCircle) {
  auto s = game_with({{Side::Left, 1, -5.0, 0.0}, {Side::Right, 2, -1.0, 2.0}, {Side::Right, 3, 1.2, -0.6}},
                     {0.0, 0.0});
  s->play_mode(PlayMode::KickOffLeft);
  s->run_cycles(5);
  ASSERT_EQ(s->mode(), PlayMode::KickOffLeft);
  for (int unum : {2, 3}) {
    const Eigen::Vector3d p = s->torso(Side::Right, unum);
    EXPECT_GE(p.x(), kRules.kick_off_clear_x - kSway) << unum;
    EXPECT_GE(distance_to(rect(*s, Side::Right, unum), Eigen::Vector2d::Zero()), kRules.centre_circle_radius)
        << unum;
    EXPECT_GT(p.z(), 0.3) << unum;
  }
  EXPECT_NEAR(s->torso(Side::Left, 1).x(), -5.0, kSway);
}

TEST(RepositionGame, GoalPreparesTheConcedingTeamsKickOff) {
  // Goal_Left: the right team conceded and kicks off; a left player in the right half goes home.
  auto s = game_with({{Side::Left, 1, 3.0, 1.0}, {Side::Right, 2, 5.0, 0.0}}, {0.0, 0.0});
  s->play_mode(PlayMode::GoalLeft);
  s->run_cycles(5);
  ASSERT_EQ(s->mode(), PlayMode::GoalLeft);
  EXPECT_NEAR(s->torso(Side::Left, 1).x(), -kRules.kick_off_clear_x, kSway);
  EXPECT_NEAR(s->torso(Side::Right, 2).x(), 5.0, kSway);
}

TEST(RepositionGame, KickInClearsAnOpponentAtTheSpotAfterThePause) {
  const Eigen::Vector2d spot(3.0, 9.5);
  auto s = game_with({{Side::Left, 1, 3.4, 9.5},   // the taker's teammate 0.4 m from the ball: repelled
                      {Side::Right, 2, 3.6, 8.6},  // its rectangle 0.93 m from the ball
                      {Side::Left, 3, -4.0, 0.0}},
                     spot);
  s->play_mode(PlayMode::KickInLeft);
  s->run(0.6);  // inside the 1 s pause nothing happens
  ASSERT_EQ(s->mode(), PlayMode::KickInLeft);
  EXPECT_LT((s->torso(Side::Right, 2).head<2>() - spot).norm(), 1.2);
  s->run(0.6);
  ASSERT_EQ(s->mode(), PlayMode::KickInLeft);
  const Eigen::Vector2d ball = s->ball_position().head<2>();
  EXPECT_LT((ball - spot).norm(), 0.01);
  EXPECT_GE(distance_to(rect(*s, Side::Right, 2), ball), kRules.free_kick_distance);
  EXPECT_GE((s->torso(Side::Left, 1).head<2>() - ball).norm(), kRules.kick_repel_dist - kSway);
  EXPECT_NEAR(s->torso(Side::Left, 3).x(), -4.0, kSway);
}

TEST(RepositionGame, GoalKickEmptiesThePenaltyAreaOfOpponents) {
  const Eigen::Vector2d spot(-14.0, 0.0);
  auto s = game_with(
      {{Side::Left, 1, -14.8, 1.5}, {Side::Right, 2, -13.6, 1.8}, {Side::Right, 3, -14.5, -2.0}}, spot);
  s->play_mode(PlayMode::GoalKickLeft);
  s->run(1.2);
  ASSERT_EQ(s->mode(), PlayMode::GoalKickLeft);
  for (int unum : {2, 3}) EXPECT_FALSE(overlaps(rect(*s, Side::Right, unum), kAreaMin, kAreaMax)) << unum;
  EXPECT_NEAR(s->torso(Side::Left, 1).x(), -14.8, kSway);
}

TEST(RepositionGame, TrainerDropBallClearsBothTeams) {
  const Eigen::Vector2d ball(5.0, 0.0);
  auto s =
      game_with({{Side::Left, 1, 5.8, 0.3}, {Side::Right, 2, 4.3, -0.5}, {Side::Left, 3, -4.0, 0.0}}, ball);
  s->trainer("(dropBall)");
  s->run_cycles(3);
  EXPECT_EQ(s->mode(), PlayMode::PlayOn);
  EXPECT_NEAR(s->torso(Side::Left, 1).x(), ball.x() - kRules.drop_ball_move_dist, kSway);
  EXPECT_NEAR(s->torso(Side::Right, 2).x(), ball.x() + kRules.drop_ball_move_dist, kSway);
  for (const auto& [side, unum] : {std::pair{Side::Left, 1}, std::pair{Side::Right, 2}}) {
    EXPECT_GE(distance_to(rect(*s, side, unum), ball), kRules.drop_ball_clear_radius);
  }
}

TEST(RepositionGame, PassModeKeepsAnApproachingOpponentOneMetreAway) {
  const Eigen::Vector2d ball(0.0, 0.0);
  auto s = game_with({{Side::Left, 1, -0.4, 0.0}, {Side::Right, 2, 3.0, 1.0}}, ball);
  s->play_mode(PlayMode::PassLeft);
  s->run_cycles(2);
  s->move(Side::Right, 2, 0.5, 0.3);  // the opponent steps up to the ball during the pass
  s->run_cycles(3);
  ASSERT_EQ(s->mode(), PlayMode::PassLeft);
  EXPECT_GE((s->torso(Side::Right, 2).head<2>() - ball).norm(), kRules.pass_mode_min_opp_ball_dist - kSway);
  EXPECT_NEAR(s->torso(Side::Left, 1).x(), -0.4, kSway);
}

}  // namespace
}  // namespace kicklab::rules_test
