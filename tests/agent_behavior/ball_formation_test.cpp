// The ball-relative formation (issue 10; paper 001 section 6.1): the shipped strategies load with their
// bases, the roles stand where the paper puts them for a ball at the centre, no role leaves the field or
// lands on another wherever the ball is, the backs stay on the goal -> ball line, and bad files are errors
// naming the file and the key.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "agent/behavior/ball_formation.hpp"

namespace kicklab::agent {
namespace {

const FormationField kField;

Eigen::Vector2d position_of(const Strategy& s, const std::string& role, const Eigen::Vector2d& ball) {
  const std::vector<Eigen::Vector2d> p = role_positions(s, ball, kField);
  for (std::size_t i = 0; i < s.roles.size(); ++i) {
    if (s.roles[i].name == role) return p[i];
  }
  ADD_FAILURE() << "no role " << role << " in " << s.name;
  return Eigen::Vector2d::Zero();
}

TEST(BallFormation, EveryShippedStrategyLoadsWithTenRolesAndOneOnBall) {
  for (const std::string_view name : kStrategyNames) {
    const Strategy s = load_named_strategy(name);
    EXPECT_EQ(s.name, name);
    ASSERT_EQ(s.roles.size(), kFieldPlayers) << name;
    ASSERT_LT(s.on_ball_role(), s.roles.size()) << name;
    EXPECT_EQ(s.roles[s.on_ball_role()].name, "onBall") << name;
  }
  // The variants differ from final only in what their files say.
  const Strategy final_ = load_named_strategy("final");
  EXPECT_EQ(final_.assignment, Strategy::Assignment::Dynamic);
  EXPECT_FALSE(final_.all_ball);
  EXPECT_TRUE(final_.kick);
  EXPECT_EQ(load_named_strategy("static").assignment, Strategy::Assignment::Static);
  EXPECT_TRUE(load_named_strategy("allball").all_ball);
  EXPECT_FALSE(load_named_strategy("nokick").kick);
  const Strategy nokick = load_named_strategy("nokick");
  for (std::size_t i = 0; i < kFieldPlayers; ++i) {
    EXPECT_EQ(nokick.roles[i].name, final_.roles[i].name);
    EXPECT_EQ(nokick.roles[i].offset, final_.roles[i].offset);
  }
  EXPECT_DOUBLE_EQ(nokick.goalie.distance, final_.goalie.distance);
  // Defense: two in the offensive group (the ball and one directly behind it).
  const Strategy defense = load_named_strategy("defense");
  int offensive = 0;
  for (const FormationRole& r : defense.roles) {
    offensive += r.kind == FormationRole::Kind::Ball || r.kind == FormationRole::Kind::Offset ? 1 : 0;
  }
  EXPECT_EQ(offensive, 2);
}

// Figure 5 with the ball at the centre: forwards beside it, stopper and wings behind, backs on the line
// from the own goal centre, the goalie in front of its goal.
TEST(BallFormation, RolesForABallAtTheCentre) {
  const Strategy s = load_named_strategy("final");
  const Eigen::Vector2d ball(0.0, 0.0);
  EXPECT_TRUE(position_of(s, "onBall", ball).isApprox(ball));
  EXPECT_TRUE(position_of(s, "forwardLeft", ball).isApprox(Eigen::Vector2d(0.0, 2.5)));
  EXPECT_TRUE(position_of(s, "forwardRight", ball).isApprox(Eigen::Vector2d(0.0, -2.5)));
  EXPECT_TRUE(position_of(s, "stopper", ball).isApprox(Eigen::Vector2d(-2.5, 0.0)));
  EXPECT_LT(position_of(s, "wingLeft", ball).x(), 0.0);
  EXPECT_GT(position_of(s, "wingLeft", ball).y(), 2.5);
  EXPECT_TRUE(position_of(s, "backLeft", ball).isApprox(Eigen::Vector2d(-10.5, 1.2)));
  EXPECT_TRUE(position_of(s, "backRight", ball).isApprox(Eigen::Vector2d(-10.5, -1.2)));
  EXPECT_TRUE(goalie_position(s.goalie, ball, kField).isApprox(Eigen::Vector2d(-14.5, 0.0)));
  // The formation follows the ball: moved by (3, 2), the offensive roles move by (3, 2).
  const Eigen::Vector2d moved(3.0, 2.0);
  EXPECT_TRUE(position_of(s, "stopper", moved).isApprox(Eigen::Vector2d(0.5, 2.0)));
}

// The backs stand on the goal centre -> ball line (shifted by their side), `distance` in front of the goal
// line, and the goalie on the same line within its posts.
TEST(BallFormation, BacksAndGoalieStayOnTheLineFromTheOwnGoalToTheBall) {
  const Strategy s = load_named_strategy("final");
  const Eigen::Vector2d goal(-15.0, 0.0);
  const Eigen::Vector2d balls[] = {{0.0, 6.0}, {-3.0, -4.0}, {10.0, 3.0}};  // nothing crowds the backs there
  for (const Eigen::Vector2d& ball : balls) {
    const Eigen::Vector2d dir = (ball - goal).normalized();
    const Eigen::Vector2d left(-dir.y(), dir.x());
    const Eigen::Vector2d l = position_of(s, "backLeft", ball), r = position_of(s, "backRight", ball);
    const Eigen::Vector2d mid = 0.5 * (l + r);
    EXPECT_NEAR(mid.x(), -15.0 + 4.5, 1e-9);
    EXPECT_NEAR((mid - goal).x() * dir.y() - (mid - goal).y() * dir.x(), 0.0, 1e-9);  // on the line
    EXPECT_NEAR((l - mid).dot(left), 1.2, 1e-9);
    const Eigen::Vector2d g = goalie_position(s.goalie, ball, kField);
    EXPECT_NEAR(g.x(), -14.5, 1e-12);
    EXPECT_LE(std::abs(g.y()), 0.8 + 1e-12);
    EXPECT_EQ(g.y() > 0.0, ball.y() > 0.0);
  }
  // A ball nearer the goal line than the backs' distance brings them to half its distance.
  EXPECT_NEAR(position_of(s, "backLeft", Eigen::Vector2d(-13.0, 0.0)).x(), -14.0, 1e-9);
}

// Wherever the ball is, even in a corner or on a touchline: every role inside the field by the margin. And
// no two roles closer than min_spacing (the paper's assumption that no two role positions coincide) nor on the ball,
// except a box role that holds the ball inside its box (the Boxes opponent's home positions are fixed
// boxes): the spacing pass keeps them apart even where the group behind the ball meets the backs, but
// for a ball within 1 m of a corner flag (a role may be wedged between the ball and both lines).
TEST(BallFormation, NoRoleLeavesTheFieldOrLandsOnAnotherWhereverTheBallIs) {
  for (const std::string_view name : kStrategyNames) {
    const Strategy s = load_named_strategy(name);
    double closest = 1e9;
    for (double x = -15.0; x <= 15.0; x += 0.5) {
      for (double y = -10.0; y <= 10.0; y += 0.5) {
        const Eigen::Vector2d ball(x, y);
        const std::vector<Eigen::Vector2d> p = role_positions(s, ball, kField);
        for (std::size_t i = 0; i < p.size(); ++i) {
          if (s.roles[i].kind == FormationRole::Kind::Ball) continue;
          ASSERT_LE(std::abs(p[i].x()), 15.0 - s.field_margin + 1e-9) << name << " " << s.roles[i].name << " ball " << x << "," << y;
          ASSERT_LE(std::abs(p[i].y()), 10.0 - s.field_margin + 1e-9) << name << " " << s.roles[i].name << " ball " << x << "," << y;
          if (std::abs(x) >= 14.0 && std::abs(y) >= 9.0) continue;
          for (std::size_t j = i + 1; j < p.size(); ++j) {
            closest = std::min(closest, (p[i] - p[j]).norm());
            ASSERT_GE((p[i] - p[j]).norm(), s.min_spacing - 0.05)
                << name << ": " << s.roles[i].name << " and " << s.roles[j].name << " for the ball at " << x << ", " << y;
          }
          if (s.roles[i].kind != FormationRole::Kind::Box) {
            EXPECT_GE((p[i] - ball).norm(), s.min_spacing - 0.05) << name << " " << s.roles[i].name << " on the ball at " << x << "," << y;
          }
        }
      }
    }
    std::printf("%s: closest two roles %.2f m\n", std::string(name).c_str(), closest);
  }
  // On the left touchline the offensive group slides inward together: forwardLeft stays 2.5 m left of the
  // group's centre and inside the field.
  const Strategy s = load_named_strategy("final");
  const Eigen::Vector2d ball(0.0, 9.8);
  const Eigen::Vector2d fl = position_of(s, "forwardLeft", ball), st = position_of(s, "stopper", ball);
  EXPECT_NEAR(fl.y() - st.y(), 2.5, 1e-9);
  EXPECT_NEAR(position_of(s, "wingLeft", ball).y(), 9.5, 1e-9);
}

// The agent's field file gives the formation's field: the struct's defaults are the same numbers.
TEST(BallFormation, FieldFromTheAgentsFieldFile) {
  const FormationField f = formation_field(load_default_field_model());
  EXPECT_DOUBLE_EQ(f.half_length, kField.half_length);
  EXPECT_DOUBLE_EQ(f.half_width, kField.half_width);
  EXPECT_DOUBLE_EQ(f.goal_half_width, kField.goal_half_width);
  EXPECT_DOUBLE_EQ(f.penalty_length, kField.penalty_length);
  EXPECT_DOUBLE_EQ(f.penalty_half_width, kField.penalty_half_width);
}

TEST(BallFormation, BadFilesAreErrorsNamingTheFileAndTheKey) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "kicklab_formation_test";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(formations_dir() / "final.toml", dir / "final.toml",
                             std::filesystem::copy_options::overwrite_existing);
  const auto expect_error = [&](const std::string& text, const std::string& what) {
    const std::filesystem::path f = dir / "bad.toml";
    std::ofstream(f) << text;
    try {
      load_strategy(f);
      ADD_FAILURE() << "no error for " << what;
    } catch (const FormationError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.toml"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect_error("base = \"final\"\nkik = false\n", "kik");
  expect_error("base = \"fnal\"\n", "no strategy 'fnal'");
  expect_error("base = \"final\"\nassignment = \"random\"\n", "assignment");
  expect_error("base = \"final\"\n[[role]]\nname = \"a\"\nkind = \"ball\"\n", "1 roles");
  expect_error("base = \"final\"\n[[role]]\nname = \"a\"\nkind = \"circle\"\n", "kind");
  expect_error("base = \"final\"\n[[role]]\nname = \"a\"\nkind = \"offset\"\noffset = [1.0]\n", "offset");
  expect_error("base = \"final\"\n[goalie]\nmax_y = -1.0\n", "max_y");
  expect_error("assignment = \"dynamic\"\n", "all_ball");  // no base: every key required
  try {
    load_named_strategy("attack");
    ADD_FAILURE() << "no error for an unknown strategy";
  } catch (const FormationError& e) {
    EXPECT_NE(std::string(e.what()).find("attack"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace kicklab::agent
