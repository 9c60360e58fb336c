#include "protocol/monitor_decoder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "fixture_lines.hpp"
#include "shared_dir.hpp"

namespace kp = kicklab::protocol;
using Kind = kp::MonitorDecoder::Kind;

namespace {

// A tiny scene in rcssserver3d's form: a light, a ball under a TRF, an agent (AgentAspect TRF -> mesh TRF
// rotated (-90, 0, 180) -> naobody mesh).
const std::string kFull =
    "((FieldLength 30)(BallRadius 0.042)(play_modes BeforeKickOff KickOff_Left KickOff_Right PlayOn)(time 0)"
    "(half 1)(score_left 0)(score_right 0)(play_mode 0)(team_left Test))(RSG 0 1)("
    "(nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 -10 10 10 1)(nd Light (setDiffuse 1 1 1 1)))"
    "(nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 1 2 0.042 1)(nd StaticMesh (setVisible 1) (load "
    "models/soccerball.obj)"
    " (sSc 0.042 0.042 0.042)(resetMaterials soccerball_rcs-soccerball.png)))"
    "(nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 10 0 0 1)(nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 -3 0.5 0.38 1)"
    "(nd TRF (SLT -1 3.82137e-15 8.74228e-08 -0 8.74228e-08 4.37114e-08 1 0 0 1 -4.37114e-08 0 0 0 0 1)"
    "(nd StaticMesh (setVisible 1) (load models/naobody4.obj) (sSc 0.1 0.1 0.1)"
    "(resetMaterials matNum7 matRight naowhite))))))";

}  // namespace

TEST(MonitorDecoder, FullStateGivesPredicatesNodesBallAndAgents) {
  kp::MonitorDecoder d;
  EXPECT_FALSE(d.has_full_state());
  ASSERT_EQ(d.apply(kFull), Kind::FullState);
  const auto& p = d.predicates();
  ASSERT_NE(p.parameter("FieldLength"), nullptr);
  EXPECT_DOUBLE_EQ(*p.parameter("BallRadius"), 0.042);
  EXPECT_EQ(p.parameter("GoalWidth"), nullptr);
  EXPECT_EQ(p.play_modes.size(), 4u);
  EXPECT_EQ(p.play_mode_name(), "BeforeKickOff");
  EXPECT_EQ(p.team_left, "Test");
  ASSERT_EQ(d.nodes().size(), 8u);
  EXPECT_EQ(d.nodes()[1].type, "Light");
  EXPECT_EQ(d.nodes()[1].parent, 0);
  EXPECT_EQ(d.nodes()[3].load[0], "models/soccerball.obj");
  EXPECT_EQ(d.nodes()[7].depth, 3);
  const auto ball = d.ball_position();
  ASSERT_TRUE(ball);
  EXPECT_NEAR((*ball - Eigen::Vector3d(1, 2, 0.042)).norm(), 0.0, 1e-12);
  const auto agents = d.agents();
  ASSERT_EQ(agents.size(), 1u);
  EXPECT_EQ(agents[0].node, 5);
  EXPECT_EQ(agents[0].robot_type, 4);
  EXPECT_EQ(agents[0].unum, 7);
  EXPECT_EQ(agents[0].side, kp::Side::Right);
  // World = product of the ancestors' SLTs: the outer TRF adds (10, 0, 0).
  EXPECT_NEAR((agents[0].position() - Eigen::Vector3d(7, 0.5, 0.38)).norm(), 0.0, 1e-12);
}

TEST(MonitorDecoder, UpdatesApplyByPreOrderIndex) {
  kp::MonitorDecoder d;
  d.apply(kFull);
  const std::string update =
      "((time 0.04)(play_mode 3)(score_left 1))(RDS 0 1)((nd(nd))(nd (SLT 1 0 0 0 0 1 0 0 0 0 1 0 4 -1 0.042 "
      "1)"
      "(nd StaticMesh))(nd(nd (SLT 0 1 0 0 -1 0 0 0 0 0 1 0 -3 0.5 0.2 1)(nd(nd StaticMesh (setVisible "
      "0))))))";
  ASSERT_EQ(d.apply(update), Kind::Update);
  EXPECT_EQ(d.predicates().play_mode_name(), "PlayOn");
  EXPECT_EQ(d.predicates().score_left, 1);
  EXPECT_DOUBLE_EQ(d.predicates().time, 0.04);
  EXPECT_EQ(d.predicates().team_left, "Test");  // kept from the full state
  EXPECT_NEAR((*d.ball_position() - Eigen::Vector3d(4, -1, 0.042)).norm(), 0.0, 1e-12);
  const auto agents = d.agents();
  ASSERT_EQ(agents.size(), 1u);
  EXPECT_NEAR((agents[0].position() - Eigen::Vector3d(7, 0.5, 0.2)).norm(), 0.0, 1e-12);
  // Column-major SLT "0 1 0 0 -1 0 0 0 ...": the local x axis (column 0) now points to world +y, local y to
  // -x.
  EXPECT_NEAR(agents[0].torso(1, 0), 1.0, 1e-12);
  EXPECT_NEAR(agents[0].torso(0, 1), -1.0, 1e-12);
  EXPECT_FALSE(d.nodes()[7].visible);
  EXPECT_EQ(d.updates(), 1u);
}

TEST(MonitorDecoder, RejectsBadMessagesAndKeepsItsState) {
  kp::MonitorDecoder fresh;
  EXPECT_THROW(fresh.apply("((time 1))(RDS 0 1)((nd))"), kp::ParseError);  // update before a full state
  kp::MonitorDecoder d;
  d.apply(kFull);
  const auto before = *d.ball_position();
  // One node too few, a node too many, a wrong header, a broken SLT, unbalanced text.
  const std::string bad[] = {
      "((time 1))(RDS 0 1)((nd(nd))(nd (SLT 1 0 0 0 0 1 0 0 0 0 1 0 9 9 9 1)(nd StaticMesh))(nd(nd(nd))))",
      "((time 1))(RDS 0 1)((nd(nd))(nd(nd StaticMesh))(nd(nd(nd(nd StaticMesh))))(nd))",
      "((time 1))(XYZ 0 1)((nd))",
      "((time 1))(RDS 0 1)((nd(nd))(nd (SLT 1 0 0)(nd StaticMesh))(nd(nd(nd(nd StaticMesh)))))",
      "((time 1))(RDS 0 1)((nd(nd))",
  };
  for (const std::string& m : bad) {
    EXPECT_THROW(d.apply(m), kp::ParseError) << m;
    EXPECT_EQ(*d.ball_position(), before) << m;
    EXPECT_DOUBLE_EQ(d.predicates().time, 0.0) << m;
  }
}

// The one-agent recording: the decoded world follows the trainer commands of trainer_cmds.json.
TEST(MonitorDecoder, FollowsTheRecordedSessionOfTrainerCommands) {
  KICKLAB_SHARED_FILE_OR_SKIP(path, "fixtures/rcssserver3d/monitor_msgs.txt");
  const auto lines = kicklab::testing::read_lines(path);
  kp::MonitorDecoder d;
  std::vector<int> modes;  // play mode indices, each change once
  bool seen_pos = false, seen_move = false, seen_score = false, seen_time = false;
  double min_standing_z = 1e9, max_standing_z = -1e9;
  double ball_x_max = -1e9, last_ball_x = -1e9;
  bool ball_rolled_back = false;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    ASSERT_NO_THROW(d.apply(lines[i])) << "line " << i + 1;
    const auto& p = d.predicates();
    if (modes.empty() || modes.back() != p.play_mode) modes.push_back(p.play_mode);
    const auto ball = d.ball_position();
    ASSERT_TRUE(ball);
    // (ball (pos 1.0 2.0 0.042)) came during BeforeKickOff, where the rules pin the ball at the centre.
    if (p.play_mode_name() == "BeforeKickOff" && i < 60) {
      EXPECT_LT(ball->head<2>().norm(), 1e-6) << i + 1;
    }
    const auto agents = d.agents();
    for (const auto& a : agents) {
      if (!a.unum) continue;  // the body before init, still at the RSG's spawn point
      EXPECT_EQ(a.robot_type, 0);
      EXPECT_EQ(a.side, kp::Side::Left);
      const Eigen::Vector3d pos = a.position();
      if ((pos - Eigen::Vector3d(-5, 1, 0.4)).norm() < 1e-3) seen_pos = true;
      if ((pos - Eigen::Vector3d(-6, -1, 0.4)).norm() < 1e-3) {
        seen_move = true;
        // (move ... 90): absolute yaw 90 about z, so the robot's local forward +y points to world -x.
        const Eigen::Vector3d forward = a.torso.block<3, 1>(0, 1);
        EXPECT_NEAR(forward.x(), -1.0, 1e-3);
      }
      if (!seen_pos) {
        min_standing_z = std::min(min_standing_z, pos.z());
        max_standing_z = std::max(max_standing_z, pos.z());
      }
    }
    if (p.score_left == 2 && p.score_right == 1) seen_score = true;
    if (p.time >= 100.0) seen_time = true;
    if (p.play_mode_name() == "PlayOn" && p.time > 101.6) {
      if (ball->x() < last_ball_x - 1e-9) ball_rolled_back = true;
      last_ball_x = ball->x();
      ball_x_max = std::max(ball_x_max, ball->x());
    }
  }
  EXPECT_EQ(d.full_states(), 5u);
  EXPECT_EQ(d.full_states() + d.updates(), lines.size());
  EXPECT_TRUE(seen_pos);
  EXPECT_TRUE(seen_move);
  EXPECT_TRUE(seen_score);
  EXPECT_TRUE(seen_time);
  // Beamed and standing: the torso sits at 0.379-0.388 (rcssserver3d.md 3.1).
  EXPECT_GT(min_standing_z, 0.37);
  EXPECT_LT(max_standing_z, 0.40);
  // playMode PlayOn, kickOff Left, dropBall (-> PlayOn), playMode BeforeKickOff.
  EXPECT_EQ(modes, (std::vector<int>{0, 3, 1, 3, 0}));
  // (ball (vel 3 0 0)) in PlayOn: the ball rolls towards +x and slows down, never back.
  EXPECT_GT(ball_x_max, 1.0);
  EXPECT_FALSE(ball_rolled_back);
}

// The three-agent game: a goal, a hetero type-4 opponent, kill and repos.
TEST(MonitorDecoder, FollowsTheThreeAgentGame) {
  KICKLAB_SHARED_FILE_OR_SKIP(path, "fixtures/rcssserver3d/rules_monitor_msgs.txt");
  const auto lines = kicklab::testing::read_lines(path);
  kp::MonitorDecoder d;
  std::size_t max_agents = 0;
  bool goal = false, reposed = false, kicked_off_left = false;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    ASSERT_NO_THROW(d.apply(lines[i])) << "line " << i + 1;
    const auto& p = d.predicates();
    const auto agents = d.agents();
    max_agents = std::max(max_agents, agents.size());
    if (p.play_mode_name() == "Goal_Left" && !goal) {
      goal = true;
      EXPECT_EQ(p.score_left, 1);
      EXPECT_GT(d.ball_position()->x(), 15.0);  // the centre crossed the goal line
    }
    for (const auto& a : agents) {
      if (a.robot_type == 4 && a.unum) {
        EXPECT_EQ(a.side, kp::Side::Right);
        if ((a.position() - Eigen::Vector3d(3.6, -10.5, 1.0)).norm() < 1e-3) reposed = true;
      }
    }
    if (reposed && p.play_mode_name() == "KickOff_Left") kicked_off_left = true;
  }
  EXPECT_EQ(max_agents, 3u);
  EXPECT_EQ(d.agents().size(), 2u);  // (kill (unum 2)(team Left)) removed one
  EXPECT_EQ(d.predicates().team_left, "Test");
  EXPECT_EQ(d.predicates().team_right, "Opp");
  EXPECT_TRUE(goal);
  EXPECT_TRUE(reposed);          // (repos (unum 1)(team Right)) -> (3.6, -10.5, 1.0)
  EXPECT_TRUE(kicked_off_left);  // (kickOff None): the coin gave KickOff_Left
}
