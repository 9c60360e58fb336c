// The Nao models of data/robots/ against ../shared/spec/rcssserver3d.md sections 3.1-3.4 and the real
// message order of ../shared/fixtures/rcssserver3d-physics/types.txt, and the loader's errors.
#include "temp_file.hpp"
#include "robot/model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <regex>
#include <string>
#include <vector>

#include "shared_dir.hpp"

namespace kicklab::robot {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

const BodySpec& body(const RobotModel& m, std::string_view name) {
  const std::size_t i = m.body_by_name(name);
  if (i == RobotModel::npos) throw std::runtime_error("no body " + std::string(name));
  return m.bodies[i];
}

const JointSpec& joint(const RobotModel& m, std::string_view perceptor) {
  const std::size_t i = m.joint_by_perceptor(perceptor);
  if (i == RobotModel::npos) throw std::runtime_error("no joint " + std::string(perceptor));
  return m.joints[i];
}

class NaoType : public ::testing::TestWithParam<int> {};

TEST_P(NaoType, LoadsWithEveryPart) {
  const int type = GetParam();
  const RobotModel m = load_nao(type);
  EXPECT_EQ(m.type, type);
  EXPECT_EQ(m.name, "nao_type" + std::to_string(type));
  const bool toes = type == 4;
  EXPECT_EQ(m.bodies.size(), toes ? 25u : 23u);
  EXPECT_EQ(m.joints.size(), toes ? 24u : 22u);
  EXPECT_EQ(m.force_sensors.size(), toes ? 4u : 2u);
  EXPECT_EQ(m.bodies[0].name, "torso");
  EXPECT_EQ(m.bodies[m.camera_body].name, "head");
  ASSERT_EQ(m.visible_parts.size(), 5u);
  const std::vector<std::string> parts{"head", "rlowerarm", "llowerarm", "rfoot", "lfoot"};
  for (std::size_t i = 0; i < parts.size(); ++i) {
    EXPECT_EQ(m.visible_parts[i].name, parts[i]);
    EXPECT_EQ(m.bodies[m.visible_parts[i].body].name, parts[i]);
  }
  EXPECT_EQ(m.bodies[m.force_sensors[m.force_sensor_by_name("rf")].body].name, "rfoot");
  EXPECT_EQ(m.bodies[m.force_sensors[m.force_sensor_by_name("lf")].body].name, "lfoot");
  if (toes) {
    EXPECT_EQ(m.bodies[m.force_sensors[m.force_sensor_by_name("rf1")].body].name, "rtoe");
    EXPECT_EQ(m.bodies[m.force_sensors[m.force_sensor_by_name("lf1")].body].name, "ltoe");
  }
  EXPECT_DOUBLE_EQ(m.hinge.cfm, 1e-8);
  EXPECT_DOUBLE_EQ(m.hinge.stop_cfm, 1e-8);
  EXPECT_DOUBLE_EQ(m.hinge.stop_erp, 0.8);
  EXPECT_DOUBLE_EQ(m.hinge.fudge_factor, 1e-5);
  EXPECT_DOUBLE_EQ(m.hinge.bounce, 1.0);
  EXPECT_DOUBLE_EQ(m.linear_drag, 0.01);
  EXPECT_DOUBLE_EQ(m.angular_drag, 0.01);
  for (const JointSpec& j : m.joints) {
    EXPECT_DOUBLE_EQ(j.max_force, 10.0) << j.perceptor;
    EXPECT_NEAR(j.axis.norm(), 1.0, 1e-12) << j.perceptor;
    EXPECT_LT(j.min_angle, j.max_angle) << j.perceptor;
    // effector name = perceptor name with j -> e
    std::string e = j.perceptor;
    e[e.size() - 2] = 'e';
    EXPECT_EQ(j.effector, e);
  }
}

// Section 3.1: 4.6071 kg. Type 4 splits the foot's 0.2 kg between foot (1 - r) and toe (r), so the sum holds.
TEST_P(NaoType, TotalMass) { EXPECT_NEAR(load_nao(GetParam()).total_mass(), 4.6071, 1e-9); }

struct Derived {
  double hip_x, thigh_z, knee_z, ankle_z, foot_z, sole_z, elbow_y, lowerarm_y;
};

Derived derived(int type) {
  switch (type) {
    case 1:
      return {0.055, -0.17332, -0.25332, -0.37164, -0.41164, -0.42164, 0.12664, 0.17664};
    case 3:
      return {0.07295, -0.18287, -0.26287, -0.39074, -0.43074, -0.44074, 0.14574, 0.19574};
    default:
      return {0.055, -0.155, -0.235, -0.335, -0.375, -0.385, 0.09, 0.14};
  }
}

// The derived-geometry table of section 3.4 (given to 5 decimals), on both sides.
TEST_P(NaoType, DerivedGeometry) {
  const RobotModel m = load_nao(GetParam());
  const Derived d = derived(GetParam());
  constexpr double tol = 6e-6;
  for (const char side : {'r', 'l'}) {
    const double sx = side == 'r' ? 1.0 : -1.0;
    const std::string s(1, side);
    EXPECT_NEAR(body(m, s + "hip1").position.x(), sx * d.hip_x, tol);
    EXPECT_NEAR(body(m, s + "thigh").position.x(), sx * d.hip_x, tol);
    EXPECT_NEAR(body(m, s + "foot").position.x(), sx * d.hip_x, tol);
    EXPECT_NEAR(body(m, s + "thigh").position.z(), d.thigh_z, tol);
    EXPECT_NEAR(joint(m, s + "lj4").anchor.z(), d.knee_z, tol);
    EXPECT_NEAR(body(m, s + "ankle").position.z(), d.ankle_z, tol);
    EXPECT_NEAR(joint(m, s + "lj5").anchor.z(), d.ankle_z, tol);
    EXPECT_NEAR(body(m, s + "foot").position.z(), d.foot_z, tol);
    const BodySpec& foot = body(m, s + "foot");
    EXPECT_NEAR(foot.position.z() - foot.shape.box_size.z() / 2, d.sole_z, tol);
    EXPECT_NEAR(body(m, s + "elbow").position.y(), d.elbow_y, tol);
    EXPECT_NEAR(joint(m, s + "aj3").anchor.y(), d.elbow_y, tol);
    EXPECT_NEAR(body(m, s + "lowerarm").position.y(), d.lowerarm_y, tol);
    // lj6's anchor is 0.035 above the foot centre, 5 mm below the ankle centre (as the source has it).
    EXPECT_NEAR(joint(m, s + "lj6").anchor.z(), d.foot_z + 0.035, tol);
  }
}

TEST_P(NaoType, AnkleSpeeds) {
  const RobotModel m = load_nao(GetParam());
  const double standard = std::numbers::pi * 351.77 / 180.0;
  const bool fast = GetParam() == 2;
  for (const char* name : {"rlj5", "llj5"})
    EXPECT_NEAR(joint(m, name).max_speed, fast ? 8.80667 : standard, 1e-9);
  for (const char* name : {"rlj6", "llj6"})
    EXPECT_NEAR(joint(m, name).max_speed, fast ? 3.47234 : standard, 1e-9);
  EXPECT_NEAR(joint(m, "hj1").max_speed, 6.1395, 1e-4);
  EXPECT_NEAR(joint(m, "rlj4").max_speed, standard, 1e-9);
}

// The HJ/FRP order of the first percept with FRP of each type in the real recording equals message_order
// (with See where the recording has it).
TEST_P(NaoType, MessageOrderMatchesRecording) {
  KICKLAB_SHARED_FILE_OR_SKIP(types, "fixtures/rcssserver3d-physics/types.txt");
  const int type = GetParam();
  const RobotModel m = load_nao(type);
  std::ifstream in(types);
  const std::string prefix = "P " + std::to_string(type) + " ";
  std::string line;
  std::string percept;
  while (std::getline(in, line)) {
    if (line.rfind(prefix, 0) == 0 && line.find("(FRP") != std::string::npos &&
        line.find("(See") != std::string::npos) {
      percept = line;
      break;
    }
  }
  ASSERT_FALSE(percept.empty()) << "no percept with FRP and See for type " << type;
  const std::regex token(R"(\((HJ|FRP) \(n ([a-z0-9]+)\)|\((See) )");
  std::vector<std::string> recorded;
  for (auto it = std::sregex_iterator(percept.begin(), percept.end(), token); it != std::sregex_iterator();
       ++it) {
    recorded.push_back((*it)[3].matched ? "See" : (*it)[1].str() + " " + (*it)[2].str());
  }
  std::vector<std::string> model;
  for (const PerceptorSlot& s : m.message_order) {
    switch (s.kind) {
      case PerceptorSlot::Kind::Vision:
        model.push_back("See");
        break;
      case PerceptorSlot::Kind::Joint:
        model.push_back("HJ " + m.joints[s.index].perceptor);
        break;
      case PerceptorSlot::Kind::Force:
        model.push_back("FRP " + m.force_sensors[s.index].name);
        break;
    }
  }
  EXPECT_EQ(model, recorded);
}

INSTANTIATE_TEST_SUITE_P(AllTypes, NaoType, ::testing::Values(0, 1, 2, 3, 4));

TEST(NaoModel, Type0BodiesAsSection31) {
  const RobotModel m = load_nao(0);
  const BodySpec& torso = body(m, "torso");
  EXPECT_EQ(torso.shape.kind, ShapeKind::Box);
  EXPECT_TRUE(torso.shape.box_size.isApprox(Eigen::Vector3d(0.10, 0.10, 0.18)));
  EXPECT_DOUBLE_EQ(torso.mass, 1.2171);
  const BodySpec& neck = body(m, "neck");
  EXPECT_EQ(neck.shape.kind, ShapeKind::Capsule);
  EXPECT_DOUBLE_EQ(neck.shape.radius, 0.015);
  EXPECT_DOUBLE_EQ(neck.shape.length, 0.08);
  EXPECT_DOUBLE_EQ(neck.position.z(), 0.09);
  const BodySpec& head = body(m, "head");
  EXPECT_EQ(head.shape.kind, ShapeKind::Sphere);
  EXPECT_DOUBLE_EQ(head.shape.radius, 0.065);
  EXPECT_DOUBLE_EQ(head.mass, 0.35);
  EXPECT_DOUBLE_EQ(head.position.z(), 0.155);
  const BodySpec& lupper = body(m, "lupperarm");
  EXPECT_TRUE(lupper.position.isApprox(Eigen::Vector3d(-0.108, 0.02, 0.075)));
  EXPECT_TRUE(lupper.has_collider);
  EXPECT_FALSE(body(m, "rshoulder").has_collider);
  EXPECT_FALSE(body(m, "lhip2").has_collider);
  const BodySpec& shank = body(m, "rshank");
  EXPECT_TRUE(shank.position.isApprox(Eigen::Vector3d(0.055, 0.005, -0.28)));
  EXPECT_DOUBLE_EQ(shank.mass, 0.225);
  const BodySpec& foot = body(m, "lfoot");
  EXPECT_TRUE(foot.position.isApprox(Eigen::Vector3d(-0.055, 0.025, -0.375)));
  EXPECT_TRUE(foot.shape.box_size.isApprox(Eigen::Vector3d(0.08, 0.16, 0.02)));
  // Self-collision freezing: a leg box freezes its leg's 6 effectors.
  ASSERT_EQ(foot.freeze_joints.size(), 6u);
  EXPECT_EQ(m.joints[foot.freeze_joints[0]].effector, "lle1");
  EXPECT_EQ(body(m, "torso").freeze_joints.size(), 0u);
  EXPECT_EQ(m.no_self_collision.size(), 6u);
}

TEST(NaoModel, JointAxesAndLimits) {
  const RobotModel m = load_nao(0);
  const double h = std::sqrt(0.5);
  EXPECT_TRUE(joint(m, "rlj1").axis.isApprox(Eigen::Vector3d(-h, 0, h), 1e-4));
  EXPECT_TRUE(joint(m, "llj1").axis.isApprox(Eigen::Vector3d(-h, 0, -h), 1e-4));
  EXPECT_TRUE(joint(m, "hj1").axis.isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(joint(m, "hj2").axis.isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(joint(m, "raj3").axis.isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(joint(m, "llj6").axis.isApprox(Eigen::Vector3d::UnitY()));
  struct Limits {
    const char* perceptor;
    double lo, hi;
  };
  for (const Limits& l :
       {Limits{"hj1", -120, 120}, Limits{"hj2", -45, 45}, Limits{"raj2", -95, 1}, Limits{"laj2", -1, 95},
        Limits{"raj4", -1, 90}, Limits{"laj4", -90, 1}, Limits{"rlj1", -90, 1}, Limits{"llj1", -90, 1},
        Limits{"rlj2", -45, 25}, Limits{"llj2", -25, 45}, Limits{"rlj3", -25, 100}, Limits{"llj4", -130, 1},
        Limits{"rlj5", -45, 75}, Limits{"rlj6", -25, 45}, Limits{"llj6", -45, 25}}) {
    EXPECT_NEAR(joint(m, l.perceptor).min_angle, l.lo * kDeg, 1e-12) << l.perceptor;
    EXPECT_NEAR(joint(m, l.perceptor).max_angle, l.hi * kDeg, 1e-12) << l.perceptor;
  }
  const JointSpec& knee = joint(m, "llj4");
  EXPECT_EQ(m.bodies[knee.child].name, "lshank");
  EXPECT_EQ(m.bodies[knee.parent].name, "lthigh");
  EXPECT_TRUE(knee.anchor.isApprox(Eigen::Vector3d(-0.055, -0.005, -0.235)));
  EXPECT_EQ(m.joint_by_effector("rle3"), m.joint_by_perceptor("rlj3"));
  EXPECT_EQ(m.joint_by_perceptor("rlj7"), RobotModel::npos);
  EXPECT_EQ(m.body_by_name("rtoe"), RobotModel::npos);
}

TEST(NaoModel, Type4FootAndToe) {
  const RobotModel m = load_nao(4);
  const double toe_length = 0.035517656;
  const double r = toe_length / 0.16 * 0.5;
  for (const char side : {'r', 'l'}) {
    const std::string s(1, side);
    const BodySpec& foot = body(m, s + "foot");
    const BodySpec& toe = body(m, s + "toe");
    EXPECT_NEAR(foot.shape.box_size.y(), 0.124482, 1e-6);
    EXPECT_NEAR(foot.mass, 0.2 * (1 - r), 1e-9);
    EXPECT_NEAR(foot.mass, 0.1778, 1e-4);
    EXPECT_NEAR(foot.position.y(), body(m, s + "ankle").position.y() + 0.01224, 1e-5);
    EXPECT_NEAR(toe.mass, 0.0222, 1e-4);
    EXPECT_TRUE(toe.shape.box_size.isApprox(Eigen::Vector3d(0.08, toe_length, 0.01)));
    EXPECT_TRUE((toe.position - foot.position).isApprox(Eigen::Vector3d(0, 0.08, -0.005)));
    // The toe's sole is flush with the foot's, and foot + toe end where the type-0 foot ends.
    EXPECT_NEAR(toe.position.z() - 0.005, -0.385, 1e-12);
    EXPECT_NEAR(toe.position.y() + toe_length / 2, 0.105, 1e-9);
    const JointSpec& lj7 = joint(m, s + "lj7");
    EXPECT_EQ(m.bodies[lj7.child].name, s + "toe");
    EXPECT_EQ(m.bodies[lj7.parent].name, s + "foot");
    EXPECT_TRUE(lj7.anchor.isApprox(toe.position + Eigen::Vector3d(0, -toe_length / 2, -0.005)));
    EXPECT_NEAR(lj7.min_angle, -1 * kDeg, 1e-12);
    EXPECT_NEAR(lj7.max_angle, 70 * kDeg, 1e-12);
  }
}

using TempToml = kicklab::testing::TempFile;

std::string model_error(const std::string& name, const std::string& text) {
  const TempToml file(name, text);
  try {
    load_robot_model(file.path());
  } catch (const ModelError& e) {
    return e.what();
  }
  return {};
}

// A minimal valid model: torso + head on one hinge; each error test breaks one thing.
std::string tiny(const std::string& joint_extra = "", const std::string& child = "head",
                 const std::string& body_extra = "") {
  return "type = 0\nname = \"tiny\"\ncamera_body = \"head\"\nmessage_order = [\"HJ hj1\", \"See\"]\n"
         "[[bodies]]\nname = \"torso\"\nshape = \"box\"\nsize = [0.1, 0.1, 0.1]\nmass = 1.0\n"
         "position = [0, 0, 0]\ncollider = true\n" +
         body_extra +
         "[[bodies]]\nname = \"head\"\nshape = \"sphere\"\nradius = 0.05\nmass = 0.3\nposition = [0, 0, "
         "0.1]\n"
         "collider = true\n"
         "[[joints]]\nperceptor = \"hj1\"\neffector = \"he1\"\nchild = \"" +
         child +
         "\"\nparent = \"torso\"\nanchor = [0, 0, 0.05]\naxis = [0, 0, 2]\nmin_deg = -90\nmax_deg = 90\n"
         "max_speed = 6.0\nmax_force = 10.0\n" +
         joint_extra;
}

TEST(ModelLoader, TinyModelLoads) {
  const TempToml file("tiny.toml", tiny());
  const RobotModel m = load_robot_model(file.path());
  ASSERT_EQ(m.joints.size(), 1u);
  EXPECT_TRUE(m.joints[0].axis.isApprox(Eigen::Vector3d::UnitZ()));  // normalized
  EXPECT_NEAR(m.joints[0].max_angle, std::numbers::pi / 2, 1e-12);
  EXPECT_EQ(m.message_order.size(), 2u);
  EXPECT_DOUBLE_EQ(m.total_mass(), 1.3);
}

TEST(ModelLoader, UnknownKeyNamesFileAndKey) {
  const std::string e = model_error("unknown_key.toml", tiny("gear = 3\n"));
  EXPECT_NE(e.find("unknown_key.toml"), std::string::npos) << e;
  EXPECT_NE(e.find("joints[0].gear"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
  // A key that belongs to another shape is unknown too.
  const std::string b = model_error("wrong_shape_key.toml", tiny("", "head", "radius = 0.1\n"));
  EXPECT_NE(b.find("bodies[0].radius"), std::string::npos) << b;
}

TEST(ModelLoader, BadJointReferenceNamesFileAndKey) {
  const std::string e = model_error("bad_child.toml", tiny("", "hed"));
  EXPECT_NE(e.find("bad_child.toml"), std::string::npos) << e;
  EXPECT_NE(e.find("joints[0].child"), std::string::npos) << e;
  EXPECT_NE(e.find("\"hed\""), std::string::npos) << e;
  const std::string order = model_error("bad_order.toml", [] {
    std::string t = tiny();
    t.replace(t.find("\"HJ hj1\""), 8, "\"HJ hj9\"");
    return t;
  }());
  EXPECT_NE(order.find("message_order[0]"), std::string::npos) << order;
}

TEST(ModelLoader, WrongTypeAndMissingKey) {
  std::string t = tiny();
  t.replace(t.find("mass = 0.3"), 10, "mass = \"heavy\"");
  const std::string e = model_error("wrong_type.toml", t);
  EXPECT_NE(e.find("bodies[1].mass"), std::string::npos) << e;
  std::string u = tiny();
  u.erase(u.find("max_force = 10.0\n"), 17);
  const std::string missing = model_error("missing.toml", u);
  EXPECT_NE(missing.find("joints[0].max_force"), std::string::npos) << missing;
  EXPECT_NE(missing.find("missing"), std::string::npos) << missing;
}

TEST(ModelLoader, UnknownTypeAndWrongDataDir) {
  EXPECT_THROW(load_nao(5), ModelError);
  EXPECT_THROW(load_nao(0, "/nonexistent"), ModelError);
}

}  // namespace
}  // namespace kicklab::robot
