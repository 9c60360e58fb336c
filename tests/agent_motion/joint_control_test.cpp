// JointController on the embedded simulator: a step in the target of rle3 (thigh forward) and he1 (head
// turned right) is reached within 1 deg in under 0.5 s without overshooting more than a few degrees.
#include "agent/motion/joint_control.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "agent/core/parameters.hpp"
#include "motion_scene.hpp"

namespace kicklab::agent {
namespace {

using motion_test::kDegPerRad;

struct StepResponse {
  double settle_s = 1e9;     // from the first command until the error stays under 1 deg
  double overshoot_deg = 0;  // beyond the target, in the direction of the step
  double final_error_deg = 0;
};

TEST(JointControl, StepsOfRle3AndHe1SettleWithinHalfASecond) {
  const robot::RobotModel model = robot::load_nao(0);
  const Parameters params = load_agent_parameters(0);
  JointController controller(model, params);
  const std::size_t rle3 = model.joint_by_effector("rle3");
  const std::size_t he1 = model.joint_by_effector("he1");
  JointRequest request;
  request.resize(model.joints.size());
  std::fill(request.active.begin(), request.active.end(), true);
  request.target[rle3] = 30.0 / kDegPerRad;
  request.target[he1] = -40.0 / kDegPerRad;

  double first_command = -1.0;
  motion_test::MotionScene scene(model, [&](const BodyState& body, const GameInfo& game) {
    if (first_command < 0.0) first_command = game.server_time;
    return controller.control(request, body.joint_angles, game.dt);
  });
  // Let the first command be sent before measuring.
  scene.cycle();
  ASSERT_GE(first_command, 0.0);

  StepResponse r[2];
  const std::size_t joints[2] = {rle3, he1};
  const double step_deg[2] = {30.0, -40.0};
  const double start = scene.sim().server_time();
  for (int i = 0; i < 75; ++i) {  // 1.5 s
    scene.cycle();
    const double t = scene.sim().server_time() - start;
    for (int k = 0; k < 2; ++k) {
      const double angle = scene.world().joint_angle(scene.robot(), joints[k]) * kDegPerRad;
      const double error = angle - step_deg[k];
      const double beyond = step_deg[k] > 0 ? error : -error;
      r[k].overshoot_deg = std::max(r[k].overshoot_deg, beyond);
      if (std::abs(error) >= 1.0)
        r[k].settle_s = 1e9;
      else if (r[k].settle_s > 1e8)
        r[k].settle_s = t;
      r[k].final_error_deg = error;
    }
  }
  for (int k = 0; k < 2; ++k) {
    SCOPED_TRACE(model.joints[joints[k]].effector);
    RecordProperty(model.joints[joints[k]].effector + "_settle_s", std::to_string(r[k].settle_s));
    std::printf("%s: settled within 1 deg after %.3f s, overshoot %.2f deg, final error %.2f deg\n",
                model.joints[joints[k]].effector.c_str(), r[k].settle_s, r[k].overshoot_deg,
                r[k].final_error_deg);
    EXPECT_LT(r[k].settle_s, 0.5);
    EXPECT_LT(r[k].overshoot_deg, 3.0);
    EXPECT_LT(std::abs(r[k].final_error_deg), 1.0);
  }
}

TEST(JointControl, ClampsToMaxSpeedAndZeroesInactiveJoints) {
  const robot::RobotModel model = robot::load_nao(0);
  Parameters params = load_agent_parameters(0);
  JointController controller(model, params);
  JointRequest request;
  request.resize(model.joints.size());
  const std::size_t lle4 = model.joint_by_effector("lle4");
  const std::size_t lle3 = model.joint_by_effector("lle3");
  request.active[lle4] = true;
  request.active[lle3] = true;
  request.target[lle4] = -2.0;  // rad: 2 rad of error * 8.6 > 6.14 rad/s
  request.target[lle3] = 0.1;
  request.scale[lle3] = 2.0;
  const std::vector<double> angles(model.joints.size(), 0.0);
  const auto& v = controller.control(request, angles, 0.02);
  EXPECT_DOUBLE_EQ(v[lle4], -model.joints[lle4].max_speed);
  // First active cycle: no derivative term; v = scale * kp * e.
  EXPECT_NEAR(v[lle3], 2.0 * params.get("joint_control.kp") * 0.1, 1e-12);
  for (std::size_t j = 0; j < v.size(); ++j) {
    if (j != lle4 && j != lle3) {
      EXPECT_EQ(v[j], 0.0) << model.joints[j].effector;
    }
  }
  // A target beyond the stop: the error is measured to the stop (lle4 max is 1 deg).
  request.target[lle4] = 1.0;
  request.scale[lle4] = 1.0;
  const auto& w = controller.control(request, angles, 0.02);
  EXPECT_NEAR(w[lle4],
              controller.kp(lle4) * model.joints[lle4].max_angle +
                  params.get("joint_control.kd") * (model.joints[lle4].max_angle + 2.0) / 0.02,
              1e-9);
}

TEST(JointControl, IntegralIsBoundedByTheMaxSpeed) {
  const robot::RobotModel model = robot::load_nao(0);
  Parameters params = load_agent_parameters(0);
  params.set("joint_control.kp", 0.0);
  params.set("joint_control.ki", 10.0);
  params.set("joint_control.kd", 0.0);
  JointController controller(model, params);
  const std::size_t lle3 = model.joint_by_effector("lle3");
  JointRequest request;
  request.resize(model.joints.size());
  request.active[lle3] = true;
  request.target[lle3] = 1.0;
  const std::vector<double> angles(model.joints.size(), 0.0);
  for (int i = 0; i < 100; ++i) controller.control(request, angles, 0.02);  // 2 rad s of error, unbounded
  request.target[lle3] = -0.2;  // inside lle3's range [-25, 100] deg
  const double max_speed = model.joints[lle3].max_speed;
  // From the bound max_speed / ki, one cycle of -0.2 rad: 10 * (0.614 - 0.004) = 6.10, where a wound-up 2 rad
  // s would still ask for the full 6.14.
  EXPECT_NEAR(controller.control(request, angles, 0.02)[lle3], 10.0 * (max_speed / 10.0 - 0.004), 1e-9);
  request.active[lle3] = false;
  controller.control(request, angles, 0.02);  // inactive: the integral is cleared
  request.active[lle3] = true;
  EXPECT_NEAR(controller.control(request, angles, 0.02)[lle3], 10.0 * -0.004, 1e-9);
}

TEST(JointControl, PerJointGainsOverrideTheSharedOnes) {
  const robot::RobotModel model = robot::load_nao(0);
  Parameters params = load_agent_parameters(0);
  params.declare("joint_control.he1.kp", 3.0);
  JointController controller(model, params);
  EXPECT_DOUBLE_EQ(controller.kp(model.joint_by_effector("he1")), 3.0);
  EXPECT_DOUBLE_EQ(controller.kp(model.joint_by_effector("he2")), 8.6);
}

}  // namespace
}  // namespace kicklab::agent
