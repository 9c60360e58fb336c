#include "agent/core/parameters.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "temp_file.hpp"

namespace ka = kicklab::agent;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ka::ParameterError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(Parameters, TablesFlattenToDottedNamesAndOverlaysChangeDeclaredValues) {
  ka::Parameters p;
  p.declare_text("top = 1\n[pid]\nkp = 0.15\nki = 0\n[pid.head]\nkp = 2.5\n", "base.toml");
  EXPECT_DOUBLE_EQ(p.get("top"), 1.0);
  EXPECT_DOUBLE_EQ(p.get("pid.kp"), 0.15);
  EXPECT_DOUBLE_EQ(p.get("pid.head.kp"), 2.5);
  p.overlay_text("[pid]\nkp = 0.3\n", "type1.toml");
  EXPECT_DOUBLE_EQ(p.get("pid.kp"), 0.3);
  EXPECT_DOUBLE_EQ(p.get("pid.ki"), 0.0);  // untouched by the overlay
  EXPECT_EQ(p.origin("pid.kp"), "type1.toml");
  EXPECT_EQ(p.origin("pid.ki"), "base.toml");
  EXPECT_EQ(p.all().size(), 4u);
}

TEST(Parameters, AnOverlayKeyTheBaseDoesNotDeclareIsAnErrorNamingFileLineAndKey) {
  ka::Parameters p;
  p.declare_text("[pid]\nkp = 0.15\n", "base.toml");
  const std::string e = error_of([&] { p.overlay_text("[pid]\nkp = 1\nkpp = 0.2\n", "mine.toml"); });
  EXPECT_NE(e.find("mine.toml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("'pid.kpp'"), std::string::npos) << e;
  // The failed overlay changed nothing, not even the key it could have set.
  EXPECT_DOUBLE_EQ(p.get("pid.kp"), 0.15);
}

TEST(Parameters, BadValuesDoubleDeclarationsAndSyntaxErrorsAreNamed) {
  ka::Parameters p;
  p.declare_text("a = 1\n", "base.toml");
  EXPECT_NE(error_of([&] { p.declare_text("a = 2\n", "other.toml"); }).find("already declared in base.toml"),
            std::string::npos);
  EXPECT_NE(error_of([&] { p.overlay_text("a = \"x\"\n", "s.toml"); }).find("must be a number"), std::string::npos);
  EXPECT_NE(error_of([&] { p.overlay_text("a = = 1\n", "syntax.toml"); }).find("syntax.toml:1"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)p.get("b"); }).find("unknown parameter 'b'"), std::string::npos);
  EXPECT_NE(error_of([&] { p.set("b", 1); }).find("unknown parameter 'b'"), std::string::npos);
  p.set("a", 5);
  EXPECT_DOUBLE_EQ(p.get("a"), 5.0);
  p.overlay_text("a = true\n", "bool.toml");
  EXPECT_DOUBLE_EQ(p.get("a"), 1.0);
}

TEST(Parameters, AgentParametersLayerDefaultsTypeFolderAndUserFiles) {
  const auto root = kicklab::testing::unique_temp_path("agent_params");
  std::filesystem::create_directories(root / "agent" / "defaults");
  std::filesystem::create_directories(root / "agent" / "type2");
  std::ofstream(root / "agent" / "defaults" / "a.toml") << "[x]\nv = 1\nw = 1\n";
  std::ofstream(root / "agent" / "defaults" / "b.toml") << "[y]\nv = 1\n";
  std::ofstream(root / "agent" / "type2" / "a.toml") << "[x]\nv = 2\n";
  const auto user = root / "user.toml";
  std::ofstream(user) << "[x]\nw = 3\n";
  const std::vector<std::filesystem::path> users{user};
  const ka::Parameters t0 = ka::load_agent_parameters(0, users, root);
  EXPECT_DOUBLE_EQ(t0.get("x.v"), 1.0);
  EXPECT_DOUBLE_EQ(t0.get("x.w"), 3.0);
  EXPECT_DOUBLE_EQ(t0.get("y.v"), 1.0);
  const ka::Parameters t2 = ka::load_agent_parameters(2, users, root);
  EXPECT_DOUBLE_EQ(t2.get("x.v"), 2.0);
  const auto bad = root / "bad.toml";
  std::ofstream(bad) << "[x]\nz = 3\n";
  const std::vector<std::filesystem::path> bads{bad};
  EXPECT_NE(error_of([&] { (void)ka::load_agent_parameters(0, bads, root); }).find("'x.z'"), std::string::npos);
  std::filesystem::remove_all(root);
}

TEST(Parameters, TheRepositoryDefaultsLoadForEveryRobotType) {
  for (int type = 0; type <= 4; ++type) {
    const ka::Parameters p = ka::load_agent_parameters(type);
    EXPECT_GT(p.all().size(), 0u) << "type " << type;
  }
}

TEST(Parameters, CheckedGettersNameTheKeyTheValueAndTheFile) {
  ka::Parameters p;
  p.declare_text("gain = 0.5\nzero = 0\nbig = 1.5\n", "base.toml");
  EXPECT_DOUBLE_EQ(p.get_positive("gain"), 0.5);
  EXPECT_DOUBLE_EQ(p.get_fraction("gain"), 0.5);
  EXPECT_DOUBLE_EQ(p.get_fraction("zero"), 0.0);
  const std::string not_positive = error_of([&] { p.get_positive("zero"); });
  EXPECT_NE(not_positive.find("zero must be positive, is 0"), std::string::npos) << not_positive;
  EXPECT_NE(not_positive.find("base.toml"), std::string::npos) << not_positive;
  p.overlay_text("big = 2.5\n", "user.toml");
  const std::string not_fraction = error_of([&] { p.get_fraction("big"); });
  EXPECT_NE(not_fraction.find("big must be in [0, 1], is 2.5"), std::string::npos) << not_fraction;
  EXPECT_NE(not_fraction.find("user.toml"), std::string::npos) << not_fraction;
}
