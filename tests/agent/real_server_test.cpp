// The agent on messages recorded from a real rcssserver3d 0.7.3 (../shared/fixtures/rcssserver3d): every
// perception is understood (no fault), every reply is a well-formed action for the robot's joints, and the
// world model places itself and the ball where the recording's trainer commands put them. This is the
// agent's side of "plays on a real rcssserver3d unchanged" that needs no rcssserver3d here.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "agent/agent.hpp"
#include "agent/world/world_model.hpp"
#include "protocol/action.hpp"
#include "robot/model.hpp"
#include "shared_dir.hpp"

using namespace kicklab;

namespace {

std::vector<std::string> lines_of(const std::filesystem::path& file) {
  std::vector<std::string> lines;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

struct Replay {
  std::vector<std::string> replies;
  std::vector<agent::SelfPose> self;    // after each perception
  std::vector<agent::BallEstimate> ball;
};

Replay feed(agent::Agent& a, const std::vector<std::string>& perceptions) {
  Replay r;
  for (const std::string& p : perceptions) {
    r.replies.push_back(a.act(p));
    r.self.push_back(a.world().self());
    r.ball.push_back(a.world().ball());
  }
  return r;
}

// Every reply decodes without a fault, ends with (syn) and names only the robot's hinges.
void expect_valid_replies(const Replay& r, const robot::RobotModel& model) {
  for (std::size_t i = 0; i < r.replies.size(); ++i) {
    std::vector<protocol::ActionFault> faults;
    const protocol::Action action = protocol::decode_action(r.replies[i], faults);
    EXPECT_TRUE(faults.empty()) << "reply " << i << ": " << r.replies[i];
    EXPECT_TRUE(action.syn) << "reply " << i;
    for (const auto& h : action.hinges)
      EXPECT_NE(model.joint_by_effector(h.effector), robot::RobotModel::npos) << h.effector;
  }
}

double heading_error(double a, double b) { return std::abs(std::remainder(a - b, 2.0 * std::numbers::pi)); }

}  // namespace

TEST(AgentOnRealServerMessages, OneNaoSessionIsUnderstoodAndLocalizedWhereTheTrainerPutIt) {
  KICKLAB_SHARED_FILE_OR_SKIP(file, "fixtures/rcssserver3d/agent_msgs.txt");
  const auto perceptions = lines_of(*file_opt);
  ASSERT_GT(perceptions.size(), 300u);
  agent::AgentConfig c;
  c.team = "Test";
  c.unum = 1;
  agent::Agent a(c);
  EXPECT_EQ(a.connect(), "(scene rsg/agent/nao/nao_hetero.rsg 0)");
  const Replay r = feed(a, perceptions);
  EXPECT_EQ(a.faults(), 0u);
  EXPECT_EQ(a.world().game().unum, 1);
  EXPECT_EQ(a.world().game().side, protocol::Side::Left);
  EXPECT_NE(r.replies.front().find("(init (unum 1)(teamname Test))"), std::string::npos) << r.replies.front();
  expect_valid_replies(r, robot::load_nao(0));
  // Beamed to (-3, 0, 0) before the kick-off (rcssserver3d adds up to 0.05 m and 10 degrees of noise).
  for (std::size_t i = 25; i <= 80; ++i) {
    ASSERT_TRUE(r.self[i].localized) << i;
    EXPECT_LT((r.self[i].position - Eigen::Vector2d(-3.0, 0.0)).norm(), 0.1) << i;
    EXPECT_LT(heading_error(r.self[i].heading, 0.0), 11.0 * std::numbers::pi / 180.0) << i;
    // The ball sits on the centre spot (BeforeKickOff pins it there), 3 m ahead.
    EXPECT_LT(r.ball[i].position.norm(), 0.1) << i;
  }
  // The trainer's (agent (pos -5 1 0.4)) keeps the heading; the localizer finds the jump at the next vision.
  for (std::size_t i = 84; i <= 98; ++i) {
    EXPECT_LT((r.self[i].position - Eigen::Vector2d(-5.0, 1.0)).norm(), 0.05) << i;
    EXPECT_LT(heading_error(r.self[i].heading, r.self[80].heading), 1.0 * std::numbers::pi / 180.0) << i;
  }
  // (agent (move -6 -1 0.4 90)): yaw 90 degrees in rcssserver3d's frame faces -x.
  for (std::size_t i = 102; i < 265; ++i) {
    EXPECT_LT((r.self[i].position - Eigen::Vector2d(-6.0, -1.0)).norm(), 0.05) << i;
    EXPECT_LT(heading_error(r.self[i].heading, std::numbers::pi), 2.0 * std::numbers::pi / 180.0) << i;
  }
  // Back in BeforeKickOff the agent beams to its kick-off spot, which this recording does not honour: vision
  // brings the estimate back to where the robot is.
  EXPECT_LT((r.self.back().position - Eigen::Vector2d(-6.0, -1.0)).norm(), 0.05);
}

TEST(AgentOnRealServerMessages, ThreePlayerGameIncludingAType4RobotIsUnderstood) {
  struct Recorded {
    const char* file;
    const char* team;
    int unum;
    int type;
    protocol::Side side;
  };
  const Recorded recordings[] = {{"fixtures/rcssserver3d/rules_agent_T1.txt", "Test", 1, 0, protocol::Side::Left},
                                 {"fixtures/rcssserver3d/rules_agent_T2.txt", "Test", 2, 0, protocol::Side::Left},
                                 {"fixtures/rcssserver3d/rules_agent_O1.txt", "Opp", 1, 4, protocol::Side::Right}};
  for (const Recorded& rec : recordings) {
    KICKLAB_SHARED_FILE_OR_SKIP(file, rec.file);
    agent::AgentConfig c;
    c.team = rec.team;
    c.unum = rec.unum;
    c.robot_type = rec.type;
    agent::Agent a(c);
    const Replay r = feed(a, lines_of(*file_opt));
    EXPECT_EQ(r.replies.size(), 560u) << rec.file;
    EXPECT_EQ(a.faults(), 0u) << rec.file;
    EXPECT_EQ(a.world().game().unum, rec.unum) << rec.file;
    EXPECT_EQ(a.world().game().side, rec.side) << rec.file;
    expect_valid_replies(r, robot::load_nao(rec.type));
    // Toe joints (lj7/rlj7) reach the type-4 agent's body state.
    if (rec.type == 4) {
      EXPECT_EQ(a.world().body().joint_angles.size(), 24u);
    }
    // Localized most of the time despite beams, kills and repositions in the recording.
    int localized = 0;
    for (const auto& s : r.self) localized += s.localized ? 1 : 0;
    EXPECT_GT(localized, 400) << rec.file;
  }
}
