// The goalie dive (issue 5): from the stand, dive_left puts the robot on the ground on its left side within
// 1.5 s, and its mirror dive_right on its right side, for every robot type. The skills are played through
// the agent's own skill library, player and joint controller by a minimal in-process agent; the outcome is
// the simulator's ground truth.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "agent/core/parameters.hpp"
#include "agent/motion/joint_control.hpp"
#include "agent/motion/joint_request.hpp"
#include "agent/motion/skill.hpp"
#include "agent/motion/skill_player.hpp"
#include "protocol/perception.hpp"
#include "robot/model.hpp"
#include "server/inprocess_agent.hpp"
#include "server/simulation.hpp"

namespace kicklab {
namespace {

constexpr double kCycle = 0.02;

// Plays one skill at a time with the agent's motion classes; nothing else.
class SkillAgent : public server::InProcessAgent {
 public:
  SkillAgent(int type, const robot::RobotModel& model, const agent::Parameters& params)
      : type_(type), model_(model), controller_(model, params), skills_(model, params) {
    skills_.load_dir(agent::skills_dir());
    angles_.assign(model.joints.size(), 0.0);
  }
  std::string connect() override {
    return type_ == 0 ? "(scene rsg/agent/nao/nao.rsg)" : "(scene rsg/agent/nao/nao_hetero.rsg " + std::to_string(type_) + ")";
  }
  std::string act(std::string_view perception) override {
    ++perceptions_;
    if (perceptions_ == 1) return "(init (unum 1)(teamname dive))(syn)";
    if (perceptions_ == 2) return "(beam -10 0 0)(syn)";
    const protocol::Perception& p = parser_.parse(perception);
    for (const auto& j : p.joints) angles_[model_.joint_by_perceptor(j.name)] = j.angle_deg * M_PI / 180.0;
    if (!next_.empty()) {
      player_.start(skills_.get(next_), angles_, request_);
      next_.clear();
    } else {
      player_.execute(kCycle, request_);
    }
    std::string out;
    if (request_.target.empty()) {
      for (const auto& j : model_.joints) out += "(" + j.effector + " 0)";
    } else {
      const std::vector<double>& v = controller_.control(request_, angles_, kCycle);
      for (std::size_t i = 0; i < v.size(); ++i) out += "(" + model_.joints[i].effector + " " + std::to_string(v[i]) + ")";
    }
    return out + "(syn)";
  }
  void play(std::string name) { next_ = std::move(name); }
  const agent::SkillLibrary& skills() const { return skills_; }

 private:
  int type_;
  const robot::RobotModel& model_;
  agent::JointController controller_;
  agent::SkillLibrary skills_;
  agent::SkillPlayer player_;
  agent::JointRequest request_;
  std::vector<double> angles_;
  protocol::PerceptionParser parser_;
  std::string next_;
  int perceptions_ = 0;
};

struct DiveOutcome {
  bool down = false;          // lying (torso z-axis within 30 deg of horizontal, torso low) within the limit
  double time = 0.0;          // s from the dive's start to lying
  double right_axis_z = 0.0;  // world z of the torso's right axis when down: > 0 on the left side
  double sideways = 0.0;      // m the torso moved along its starting left direction
};

DiveOutcome dive(int type, const std::string& skill, double limit) {
  const robot::RobotModel model = robot::load_nao(type);
  const agent::Parameters params = agent::load_agent_parameters(type);
  server::SimulationOptions options;
  options.seed = 7;
  server::Simulation sim(options);
  auto owned = std::make_unique<SkillAgent>(type, model, params);
  SkillAgent& agent = *owned;
  const server::AgentId id = sim.connect_inprocess(std::move(owned), "dive");
  for (int i = 0; i < 4; ++i) sim.cycle();
  agent.play("stand");
  for (int i = 0; i < 75; ++i) sim.cycle();  // 1.5 s: beamed and standing still
  const auto robot = sim.agent(id)->robot;
  EXPECT_TRUE(robot.has_value());
  if (!robot) return {};
  const Eigen::Isometry3d start = sim.world().torso_pose(*robot);
  EXPECT_GT((start.rotation() * Eigen::Vector3d::UnitZ()).z(), std::cos(20.0 * M_PI / 180.0)) << "not standing";
  const Eigen::Vector3d left = -(start.rotation() * Eigen::Vector3d::UnitX());
  agent.play(skill);
  DiveOutcome out;
  for (int c = 1; c <= std::lround(limit / kCycle); ++c) {
    sim.cycle();
    const Eigen::Isometry3d torso = sim.world().torso_pose(*robot);
    const double up_z = (torso.rotation() * Eigen::Vector3d::UnitZ()).z();
    if (std::abs(up_z) < std::sin(30.0 * M_PI / 180.0) && torso.translation().z() < 0.2) {
      out.down = true;
      out.time = c * kCycle;
      out.right_axis_z = (torso.rotation() * Eigen::Vector3d::UnitX()).z();
      out.sideways = (torso.translation() - start.translation()).dot(left);
      break;
    }
  }
  return out;
}

void expect_dives(int type) {
  for (const bool to_left : {true, false}) {
    const std::string skill = to_left ? "dive_left" : "dive_right";
    const DiveOutcome o = dive(type, skill, 1.5);
    EXPECT_TRUE(o.down) << "type " << type << " " << skill << ": not on the ground within 1.5 s";
    if (!o.down) continue;
    EXPECT_LE(o.time, 1.5);
    // On the side it dived to: that side's shoulder lowest (the other side's axis points up), and the torso
    // moved that way.
    if (to_left) {
      EXPECT_GT(o.right_axis_z, 0.3) << "type " << type << " " << skill;
      EXPECT_GT(o.sideways, 0.05) << "type " << type << " " << skill;
    } else {
      EXPECT_LT(o.right_axis_z, -0.3) << "type " << type << " " << skill;
      EXPECT_LT(o.sideways, -0.05) << "type " << type << " " << skill;
    }
    std::printf("type %d %s: down after %.2f s, right axis z %.2f, %.2f m sideways\n", type, skill.c_str(), o.time,
                o.right_axis_z, o.sideways);
  }
}

TEST(GoalieDive, Type0) { expect_dives(0); }
TEST(GoalieDive, Type1) { expect_dives(1); }
TEST(GoalieDive, Type2) { expect_dives(2); }
TEST(GoalieDive, Type3) { expect_dives(3); }
TEST(GoalieDive, Type4) { expect_dives(4); }

}  // namespace
}  // namespace kicklab
