// data/sim/rcssserver3d.toml against the numbers of ../shared/spec/rcssserver3d.md (sections 2.4, 3-5),
// and the loader's errors. Pair mixing is tested with the contact code; here only per-collider values.
#include "temp_file.hpp"
#include "sim/spec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

namespace kicklab::sim {
namespace {

using TempToml = kicklab::testing::TempFile;

// The message of the SpecError that loading `text` throws (empty if it loads).
std::string load_error(const std::string& name, const std::string& text) {
  const TempToml file(name, text);
  try {
    load_sim_spec(file.path());
  } catch (const SpecError& e) {
    return e.what();
  }
  return {};
}

const NamedPoint* flag(const FieldSpec& f, const std::string& name) {
  for (const auto& p : f.flags) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

TEST(SimSpec, PhysicsMatchesRcssserver3d) {
  const SimSpec s = default_sim_spec();
  EXPECT_DOUBLE_EQ(s.physics.cycle, 0.02);
  EXPECT_DOUBLE_EQ(s.physics.gravity.z(), -9.81);
  EXPECT_DOUBLE_EQ(s.physics.gravity.x(), 0.0);
  EXPECT_DOUBLE_EQ(s.physics.world_cfm, 1e-5);
  EXPECT_DOUBLE_EQ(s.physics.world_erp, 0.2);
  EXPECT_DOUBLE_EQ(s.physics.contact_surface_layer, 0.001);
  EXPECT_TRUE(s.physics.auto_disable);
  EXPECT_EQ(s.physics.max_contacts, 4);
  EXPECT_EQ(s.physics.mode, PhysicsMode::Exact);
}

TEST(SimSpec, RobotSurface) {
  const ContactSurface r = default_sim_spec().robot_surface;
  EXPECT_FALSE(r.bounce_enabled);
  EXPECT_TRUE(r.soft_erp_enabled);
  EXPECT_DOUBLE_EQ(r.soft_erp, 0.6);
  EXPECT_TRUE(r.soft_cfm_enabled);
  EXPECT_DOUBLE_EQ(r.soft_cfm, 1e-4);
  EXPECT_TRUE(r.slip_enabled);
  EXPECT_DOUBLE_EQ(r.slip, 5e-3);
}

TEST(SimSpec, GroundSurfaceHasNoSoftCfm) {
  const ContactSurface g = default_sim_spec().field.ground;
  EXPECT_FALSE(g.bounce_enabled);
  EXPECT_TRUE(g.soft_erp_enabled);
  EXPECT_DOUBLE_EQ(g.soft_erp, 0.2);
  EXPECT_FALSE(g.soft_cfm_enabled);  // the RSG typo: the value is stored, the mode is not set
  EXPECT_TRUE(g.slip_enabled);
  EXPECT_DOUBLE_EQ(g.slip, 5e-3);
  // Robot-ground mixes to soft ERP 0.4 (average) and soft CFM 1e-4 (robot only): table of section 4.
  const ContactSurface r = default_sim_spec().robot_surface;
  EXPECT_DOUBLE_EQ(0.5 * (g.soft_erp + r.soft_erp), 0.4);
}

TEST(SimSpec, BallAndItsSurface) {
  const BallSpec b = default_sim_spec().ball;
  EXPECT_DOUBLE_EQ(b.radius, 0.042);
  EXPECT_DOUBLE_EQ(b.mass, 0.026);
  EXPECT_DOUBLE_EQ(b.linear_drag, 0.01);
  EXPECT_DOUBLE_EQ(b.angular_drag, 5e-5);
  EXPECT_TRUE(b.surface.bounce_enabled);
  EXPECT_DOUBLE_EQ(b.surface.bounce, 0.8);
  EXPECT_DOUBLE_EQ(b.surface.bounce_vel, 0.8);
  EXPECT_TRUE(b.surface.soft_erp_enabled);
  EXPECT_DOUBLE_EQ(b.surface.soft_erp, 0.5);
  EXPECT_TRUE(b.surface.soft_cfm_enabled);
  EXPECT_DOUBLE_EQ(b.surface.soft_cfm, 0.05);
  EXPECT_TRUE(b.surface.slip_enabled);
  EXPECT_DOUBLE_EQ(b.surface.slip, 0.6);
}

TEST(SimSpec, ObstaclesUseTheDefaultHandler) {
  const SimSpec s = default_sim_spec();
  const ContactSurface& o = s.field.obstacles;
  EXPECT_TRUE(o.bounce_enabled);
  EXPECT_DOUBLE_EQ(o.bounce, 0.8);
  EXPECT_DOUBLE_EQ(o.bounce_vel, 2.0);
  EXPECT_FALSE(o.soft_erp_enabled);
  EXPECT_FALSE(o.soft_cfm_enabled);
  EXPECT_FALSE(o.slip_enabled);
  // Ball-post in the resulting-pair table: bounce vel 1.4 = average of 0.8 and 2.0; soft ERP 0.5 = ball's.
  EXPECT_DOUBLE_EQ(0.5 * (o.bounce_vel + s.ball.surface.bounce_vel), 1.4);
}

TEST(SimSpec, FieldDimensions) {
  const FieldSpec f = default_sim_spec().field;
  EXPECT_DOUBLE_EQ(f.length, 30.0);
  EXPECT_DOUBLE_EQ(f.width, 20.0);
  EXPECT_DOUBLE_EQ(f.height, 40.0);
  EXPECT_DOUBLE_EQ(f.goal_width, 2.1);
  EXPECT_DOUBLE_EQ(f.goal_depth, 0.6);
  EXPECT_DOUBLE_EQ(f.goal_height, 0.8);
  EXPECT_DOUBLE_EQ(f.penalty_length, 1.8);
  EXPECT_DOUBLE_EQ(f.penalty_width, 3.9);
  EXPECT_DOUBLE_EQ(f.free_kick_distance, 2.0);
  EXPECT_DOUBLE_EQ(f.border_size, 0.0);
}

TEST(SimSpec, FlagsAndGoalPostTops) {
  const FieldSpec f = default_sim_spec().field;
  ASSERT_EQ(f.flags.size(), 8u);
  struct Expected {
    const char* name;
    double x, y, z;
  };
  for (const Expected& e :
       {Expected{"F1L", -15, 10, 0}, Expected{"F2L", -15, -10, 0}, Expected{"F1R", 15, 10, 0},
        Expected{"F2R", 15, -10, 0}, Expected{"G1L", -15, 1.05, 0.8}, Expected{"G2L", -15, -1.05, 0.8},
        Expected{"G1R", 15, 1.05, 0.8}, Expected{"G2R", 15, -1.05, 0.8}}) {
    const NamedPoint* p = flag(f, e.name);
    ASSERT_NE(p, nullptr) << e.name;
    EXPECT_DOUBLE_EQ(p->position.x(), e.x) << e.name;
    EXPECT_DOUBLE_EQ(p->position.y(), e.y) << e.name;
    EXPECT_DOUBLE_EQ(p->position.z(), e.z) << e.name;
  }
}

TEST(SimSpec, FieldLines) {
  const FieldSpec f = default_sim_spec().field;
  // halfway + 2 goal lines + 2 side lines + 2 x 3 penalty-box segments + 10 centre-circle chords
  ASSERT_EQ(f.lines.size(), 21u);
  int chords = 0;
  int on_boundary = 0;
  double chord_length = 0.0;
  for (const LineSegment& l : f.lines) {
    EXPECT_DOUBLE_EQ(l.a.z(), 0.0);
    EXPECT_DOUBLE_EQ(l.b.z(), 0.0);
    const double ra = l.a.head<2>().norm();
    const double rb = l.b.head<2>().norm();
    if (std::abs(ra - 2.0) < 1e-6 && std::abs(rb - 2.0) < 1e-6) {
      ++chords;
      chord_length += (l.a - l.b).norm();
    }
    if (std::abs(std::abs(l.a.x()) - 15.0) < 1e-9 && std::abs(std::abs(l.b.x()) - 15.0) < 1e-9 &&
        std::abs(l.a.x() - l.b.x()) < 1e-9) {
      ++on_boundary;  // goal lines
      EXPECT_DOUBLE_EQ(std::abs(l.a.y() - l.b.y()), 20.0);
    }
  }
  EXPECT_EQ(chords, 10);
  EXPECT_EQ(on_boundary, 2);
  // 10 equal chords of a circle of radius 2: each 2 * 2 * sin(18 deg).
  EXPECT_NEAR(chord_length, 10 * 4.0 * std::sin(std::numbers::pi / 10), 1e-6);
  // The penalty box front line of the right side: x = 15 - 1.8, y from -3 to 3.
  int fronts = 0;
  for (const LineSegment& l : f.lines) {
    if (std::abs(std::abs(l.a.x()) - 13.2) < 1e-9 && std::abs(l.a.x() - l.b.x()) < 1e-9) {
      ++fronts;
      EXPECT_DOUBLE_EQ(std::abs(l.a.y() - l.b.y()), 6.0);
    }
  }
  EXPECT_EQ(fronts, 2);
}

TEST(SimSpec, GoalGeometry) {
  const FieldSpec f = default_sim_spec().field;
  EXPECT_DOUBLE_EQ(f.goal.centre_x, 15.3);
  EXPECT_DOUBLE_EQ(f.goal.centre_z, 0.4);
  ASSERT_EQ(f.goal.colliders.size(), 4u);
  const BoxSpec* crossbar = nullptr;
  int posts = 0;
  for (const BoxSpec& b : f.goal.colliders) {
    if (b.name == "crossbar") crossbar = &b;
    if (b.size.isApprox(Eigen::Vector3d(0.6, 0.04, 0.8))) {
      ++posts;
      EXPECT_DOUBLE_EQ(std::abs(b.position.y()), 1.07);
    }
  }
  EXPECT_EQ(posts, 2);
  ASSERT_NE(crossbar, nullptr);
  EXPECT_DOUBLE_EQ(crossbar->position.z(), 0.42);
  EXPECT_DOUBLE_EQ(crossbar->size.y(), 2.18);
  // Detector: goal box shrunk by the ball radius on each side.
  EXPECT_NEAR(f.goal.detector.size.x(), 0.6 - 2 * 0.042, 1e-12);
  EXPECT_NEAR(f.goal.detector.size.y(), 2.1 - 2 * 0.042, 1e-12);
  ASSERT_EQ(f.walls.size(), 4u);
  for (const BoxSpec& w : f.walls) {
    EXPECT_TRUE(std::abs(std::abs(w.position.x()) - 24.99) < 1e-9 ||
                std::abs(std::abs(w.position.y()) - 25.0) < 1e-9)
        << w.name;
  }
}

TEST(SimSpec, VisionAndAgentRules) {
  const SimSpec s = default_sim_spec();
  EXPECT_EQ(s.vision.interval, 3);
  EXPECT_DOUBLE_EQ(s.vision.horizontal_cone_deg, 120.0);
  EXPECT_DOUBLE_EQ(s.vision.vertical_cone_deg, 120.0);
  EXPECT_TRUE(s.vision.noise);
  EXPECT_DOUBLE_EQ(s.vision.sigma_dist_percent, 0.0965);
  EXPECT_DOUBLE_EQ(s.vision.sigma_theta_deg, 0.1480);
  EXPECT_DOUBLE_EQ(s.vision.sigma_phi_deg, 0.1225);
  EXPECT_DOUBLE_EQ(s.vision.calibration_error, 0.005);
  EXPECT_DOUBLE_EQ(s.vision.min_distance, 0.1);
  EXPECT_DOUBLE_EQ(s.agents.agent_radius, 0.4);
  EXPECT_DOUBLE_EQ(s.agents.beam_noise_xy, 0.05);
  EXPECT_DOUBLE_EQ(s.agents.beam_noise_angle_deg, 10.0);
  EXPECT_EQ(s.agents.max_say_length, 20);
  EXPECT_DOUBLE_EQ(s.agents.audio_cut_distance, 50.0);
}

TEST(SimSpecLoader, UnknownKeyIsNamedWithItsPathAndFile) {
  const std::string e = load_error("unknown_key.toml", "[physics]\ncycle = 0.02\ncycel = 0.03\n");
  EXPECT_NE(e.find("physics.cycel"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown_key.toml"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
  const std::string nested =
      load_error("unknown_nested.toml", "[ball.surface]\nbounce = 0.8\nbounse_vel = 1\n");
  EXPECT_NE(nested.find("ball.surface.bounse_vel"), std::string::npos) << nested;
  const std::string top = load_error("unknown_top.toml", "[physic]\ncycle = 0.02\n");
  EXPECT_NE(top.find("'physic'"), std::string::npos) << top;
  const std::string in_array =
      load_error("unknown_array.toml", "[[field.flags]]\nname = \"F1L\"\nposition = [0, 0, 0]\ncolour = 1\n");
  EXPECT_NE(in_array.find("field.flags[0].colour"), std::string::npos) << in_array;
}

TEST(SimSpecLoader, WrongTypeIsNamed) {
  const std::string e = load_error("wrong_type.toml", "[ball]\nradius = \"big\"\n");
  EXPECT_NE(e.find("ball.radius"), std::string::npos) << e;
  EXPECT_NE(e.find("wrong_type.toml"), std::string::npos) << e;
  EXPECT_NE(e.find("number"), std::string::npos) << e;
  const std::string i = load_error("wrong_int.toml", "[physics]\nmax_contacts = 4.5\n");
  EXPECT_NE(i.find("physics.max_contacts"), std::string::npos) << i;
  const std::string v = load_error("wrong_vec.toml", "[physics]\ngravity = [0, -9.81]\n");
  EXPECT_NE(v.find("physics.gravity"), std::string::npos) << v;
  const std::string t = load_error("wrong_table.toml", "physics = 3\n");
  EXPECT_NE(t.find("'physics'"), std::string::npos) << t;
  const std::string m = load_error("wrong_mode.toml", "[physics]\nmode = \"turbo\"\n");
  EXPECT_NE(m.find("physics.mode"), std::string::npos) << m;
}

TEST(SimSpecLoader, SyntaxErrorAndMissingFileNameTheFile) {
  const std::string e = load_error("syntax.toml", "[physics\ncycle = 0.02\n");
  EXPECT_NE(e.find("syntax.toml"), std::string::npos) << e;
  EXPECT_THROW(load_sim_spec("/nonexistent/kicklab.toml"), SpecError);
}

TEST(SimSpecLoader, MissingKeysKeepTheBase) {
  const TempToml file("override.toml",
                      "[physics]\nmode = \"fast\"\nfast_substeps = 2\n[ball]\nmass = 0.03\n");
  const SimSpec base = default_sim_spec();
  const SimSpec s = load_sim_spec(file.path(), base);
  EXPECT_EQ(s.physics.mode, PhysicsMode::Fast);
  EXPECT_EQ(s.physics.fast_substeps, 2);
  EXPECT_DOUBLE_EQ(s.ball.mass, 0.03);
  EXPECT_DOUBLE_EQ(s.ball.radius, 0.042);                    // untouched key
  EXPECT_DOUBLE_EQ(s.ball.surface.soft_cfm, 0.05);           // untouched table
  EXPECT_EQ(s.field.lines.size(), base.field.lines.size());  // untouched array
}

}  // namespace
}  // namespace kicklab::sim
