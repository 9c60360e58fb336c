// Forward kinematics against the model's own zero posture, hand-computed postures, and the squat that
// rcssserver3d recorded (../shared/fixtures/rcssserver3d-physics/joints.txt).
#include "robot/kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "robot/model.hpp"
#include "shared_dir.hpp"

namespace kicklab::robot {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::vector<double> zeros(const RobotModel& m) { return std::vector<double>(m.joints.size(), 0.0); }

std::size_t B(const RobotModel& m, std::string_view name) {
  const std::size_t i = m.body_by_name(name);
  if (i == RobotModel::npos) throw std::runtime_error("no body " + std::string(name));
  return i;
}
std::size_t J(const RobotModel& m, std::string_view name) {
  const std::size_t i = m.joint_by_perceptor(name);
  if (i == RobotModel::npos) throw std::runtime_error("no joint " + std::string(name));
  return i;
}

class KinematicsType : public ::testing::TestWithParam<int> {};

TEST_P(KinematicsType, ZeroAnglesReproduceTheModel) {
  const RobotModel m = load_nao(GetParam());
  const BodyPoses poses = forward_kinematics(m, zeros(m));
  ASSERT_EQ(poses.size(), m.bodies.size());
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    EXPECT_LT((poses[b].translation() - m.bodies[b].position).norm(), 1e-12) << m.bodies[b].name;
    EXPECT_LT((poses[b].linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12) << m.bodies[b].name;
  }
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    const JointFrame f = joint_frame(m, poses, j);
    EXPECT_LT((f.anchor - m.joints[j].anchor).norm(), 1e-12) << m.joints[j].perceptor;
    EXPECT_LT((f.axis - m.joints[j].axis).norm(), 1e-12) << m.joints[j].perceptor;
  }
}

// A joint holds its two bodies together: its anchor and axis seen from the parent equal those seen from
// the child, in any posture. Random postures within the limits, fixed seed.
TEST_P(KinematicsType, JointsStayConnectedInRandomPostures) {
  const RobotModel m = load_nao(GetParam());
  std::mt19937_64 rng(20261214);
  BodyPoses poses;
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> q(m.joints.size());
    for (std::size_t j = 0; j < q.size(); ++j) {
      q[j] = std::uniform_real_distribution<double>(m.joints[j].min_angle, m.joints[j].max_angle)(rng);
    }
    forward_kinematics(m, q, poses);
    for (std::size_t j = 0; j < m.joints.size(); ++j) {
      const JointSpec& joint = m.joints[j];
      const Eigen::Isometry3d& parent = poses[joint.parent];
      const Eigen::Vector3d from_parent = parent * (joint.anchor - m.bodies[joint.parent].position);
      const JointFrame from_child = joint_frame(m, poses, j);
      EXPECT_LT((from_parent - from_child.anchor).norm(), 1e-12) << joint.perceptor;
      EXPECT_LT((parent.linear() * joint.axis - from_child.axis).norm(), 1e-12) << joint.perceptor;
      // The child's turn relative to the parent is the joint angle about the axis.
      const Eigen::Matrix3d relative = parent.linear().transpose() * poses[joint.child].linear();
      const Eigen::AngleAxisd turn(relative);
      const double signed_angle = turn.angle() * (turn.axis().dot(joint.axis) >= 0 ? 1.0 : -1.0);
      EXPECT_NEAR(signed_angle, q[j], 1e-9) << joint.perceptor;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllTypes, KinematicsType, ::testing::Values(0, 1, 2, 3, 4));

TEST(Kinematics, Type0SoleIs0385BelowTheTorso) {
  const RobotModel m = load_nao(0);
  EXPECT_NEAR(lowest_collider_z(m, forward_kinematics(m, zeros(m))), -0.385, 1e-12);
  EXPECT_NEAR(lowest_collider_z(load_nao(1), forward_kinematics(load_nao(1), zeros(load_nao(1)))), -0.42164,
              1e-5);
  EXPECT_NEAR(lowest_collider_z(load_nao(3), forward_kinematics(load_nao(3), zeros(load_nao(3)))), -0.44074,
              1e-5);
}

// Knee at -90 degrees: the shank and foot swing backwards about the knee anchor (0.055, -0.005, -0.235).
// The foot centre, 0.03 in front of and 0.14 below the knee, ends 0.14 behind and 0.03 below it.
TEST(Kinematics, BendingTheKneeMovesTheFootBack) {
  const RobotModel m = load_nao(0);
  std::vector<double> q = zeros(m);
  q[J(m, "rlj4")] = -90 * kDeg;
  const BodyPoses poses = forward_kinematics(m, q);
  const Eigen::Vector3d foot = poses[B(m, "rfoot")].translation();
  EXPECT_NEAR(foot.x(), 0.055, 1e-12);
  EXPECT_NEAR(foot.y(), -0.005 - 0.14, 1e-12);
  EXPECT_NEAR(foot.z(), -0.235 - 0.03, 1e-12);
  // The sole now faces backwards: the foot's local -z points along robot -y.
  EXPECT_TRUE(
      (poses[B(m, "rfoot")].linear() * -Eigen::Vector3d::UnitZ()).isApprox(-Eigen::Vector3d::UnitY(), 1e-12));
  // Nothing above the knee and nothing on the left moves.
  EXPECT_TRUE(poses[B(m, "rthigh")].translation().isApprox(m.bodies[B(m, "rthigh")].position, 1e-12));
  EXPECT_TRUE(poses[B(m, "lfoot")].translation().isApprox(m.bodies[B(m, "lfoot")].position, 1e-12));
}

// hj1 > 0 turns the head to the left (vision's theta is positive to the left): its forward axis (+y) goes to
// -x.
TEST(Kinematics, PositiveHeadYawLooksLeft) {
  const RobotModel m = load_nao(0);
  std::vector<double> q = zeros(m);
  q[J(m, "hj1")] = 90 * kDeg;
  const BodyPoses poses = forward_kinematics(m, q);
  const Eigen::Isometry3d& head = poses[m.camera_body];
  EXPECT_TRUE((head.linear() * Eigen::Vector3d::UnitY()).isApprox(-Eigen::Vector3d::UnitX(), 1e-12));
  EXPECT_TRUE(head.translation().isApprox(Eigen::Vector3d(0, 0, 0.155), 1e-12));  // on the yaw axis
}

// joints.txt: at the bottom of the squat (hip +28.65, knee -57.30, ankle +28.65 degrees, both legs, torso
// upright) rcssserver3d's torso centre is at z = 0.354549; standing at 0.383872 with soles at 0.385 means the
// soft contact sinks 1.128 mm. The kinematic sole depth minus that sink must give the recorded height.
TEST(Kinematics, SquatHeightMatchesRcssserver3d) {
  KICKLAB_SHARED_FILE_OR_SKIP(joints, "fixtures/rcssserver3d-physics/joints.txt");
  std::ifstream in(joints);
  std::string line;
  std::vector<std::string> columns;
  double lowest = std::numeric_limits<double>::infinity();
  double standing = 0.0;
  std::vector<double> squat_deg;
  std::vector<std::string> names;
  while (std::getline(in, line)) {
    if (line.rfind("# columns:", 0) == 0) {
      std::istringstream header(line.substr(10));
      for (std::string c; header >> c;) names.push_back(c);
      continue;
    }
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    std::vector<std::string> cells;
    for (std::string c; row >> c;) cells.push_back(c);
    const auto col = [&](const std::string& n) -> const std::string& {
      for (std::size_t i = 0; i < names.size(); ++i) {
        if (names[i] == n) return cells.at(i);
      }
      throw std::runtime_error("no column " + n);
    };
    if (cells.size() < names.size() || col("torso_z") == "-" || col("pm") != "PlayOn") continue;
    const double z = std::stod(col("torso_z"));
    if (standing == 0.0) standing = z;  // the first PlayOn frame: still standing
    if (z < lowest) {
      lowest = z;
      squat_deg.clear();
      for (const char* j : {"rlj3", "rlj4", "rlj5", "llj3", "llj4", "llj5"})
        squat_deg.push_back(std::stod(col(j)));
      EXPECT_LT(std::abs(std::stod(col("tilt"))), 0.01);
    }
  }
  ASSERT_EQ(squat_deg.size(), 6u);
  ASSERT_LT(lowest, 0.36);  // the recording does squat
  const RobotModel m = load_nao(0);
  std::vector<double> q = zeros(m);
  const char* joints_used[] = {"rlj3", "rlj4", "rlj5", "llj3", "llj4", "llj5"};
  for (std::size_t i = 0; i < 6; ++i) q[J(m, joints_used[i])] = squat_deg[i] * kDeg;
  const double sink = 0.385 - standing;
  EXPECT_NEAR(sink, 0.001128, 1e-5);
  const double predicted = -lowest_collider_z(m, forward_kinematics(m, q)) - sink;
  EXPECT_NEAR(predicted, lowest, 1e-4)
      << "squat angles (deg) " << squat_deg[0] << " " << squat_deg[1] << " " << squat_deg[2];
}

// The standing torso heights rcssserver3d measured for every type (../shared/fixtures/rcssserver3d-physics/
// README.md, "Key numbers") are the sole depth of each type's model minus the same 1.128 mm contact sink.
TEST(Kinematics, StandingHeightsOfAllTypesMatchRcssserver3d) {
  const double sink = 0.385 - 0.383872;  // type 0: soles at 0.385, torso measured at 0.383872
  const double recorded[] = {0.383872, 0.420513, 0.383872, 0.439616, 0.38388};
  for (int type = 0; type <= 4; ++type) {
    const RobotModel m = load_nao(type);
    const double predicted = -lowest_collider_z(m, forward_kinematics(m, zeros(m))) - sink;
    EXPECT_NEAR(predicted, recorded[type], 2e-5) << "type " << type;
  }
}

TEST(Kinematics, WrongNumberOfAnglesIsAnError) {
  const RobotModel m = load_nao(0);
  EXPECT_THROW(forward_kinematics(m, std::vector<double>(3, 0.0)), std::invalid_argument);
}

}  // namespace
}  // namespace kicklab::robot
