// data/referee/rcssserver3d.toml: it names every rule, agrees with the struct defaults (rcssserver3d's
// values), and the loader rejects unknown keys and bad values with the file and key named.
#include "referee/rules.hpp"

#include <gtest/gtest.h>

#include <toml++/toml.h>

#include "temp_file.hpp"

using namespace kicklab;

TEST(RefereeRulesFile, NamesEveryRule) {
  const toml::table root = toml::parse_file(referee::default_rules_file().string());
  for (const auto& [section, key] : referee::referee_rule_keys()) {
    const toml::table* t = root[section].as_table();
    ASSERT_NE(t, nullptr) << "missing [" << section << "]";
    EXPECT_TRUE(t->contains(key)) << section << "." << key << " missing from the data file";
  }
}

TEST(RefereeRulesFile, AgreesWithRcssserver3dsDefaults) {
  referee::RefereeRules poisoned;  // every value differs from the defaults, so the file must set them
  poisoned.half_time = 1.0;
  poisoned.goal_pause = 99.0;
  poisoned.ground_max_time = 99.0;
  poisoned.max_robot_type_count = 99;
  poisoned.use_charging = false;
  const auto r = referee::load_referee_rules(referee::default_rules_file(), poisoned);
  const referee::RefereeRules d;
  EXPECT_EQ(r.half_time, 300.0);
  EXPECT_EQ(r.goal_pause, d.goal_pause);
  EXPECT_EQ(r.ground_max_time, 15.0);
  EXPECT_EQ(r.goalie_ground_max_time, 30.0);
  EXPECT_EQ(r.max_robot_type_count, 7);
  EXPECT_EQ(r.max_sum_two_robot_types, 9);
  EXPECT_TRUE(r.use_charging);
  EXPECT_EQ(r.pass_mode_duration, 4.0);
  EXPECT_EQ(r.max_players_inside_own_area, 3);
}

TEST(RefereeRulesFile, AnOverrideChangesOnlyWhatItNames) {
  kicklab::testing::TempFile f("rules.toml", "[clock]\nhalf_time = 20\n[fouls]\nground_max_time = 5\n");
  const auto r = referee::load_referee_rules(f.path());
  EXPECT_EQ(r.half_time, 20.0);
  EXPECT_EQ(r.ground_max_time, 5.0);
  EXPECT_EQ(r.goal_pause, 3.0);
}

TEST(RefereeRulesFile, UnknownKeysAndBadValuesAreErrorsNamingFileAndKey) {
  kicklab::testing::TempFile unknown("rules.toml", "[clock]\nhalf_tim = 20\n");
  try {
    referee::load_referee_rules(unknown.path());
    FAIL() << "an unknown key was accepted";
  } catch (const referee::RulesError& e) {
    EXPECT_NE(std::string(e.what()).find("half_tim"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rules.toml"), std::string::npos) << e.what();
  }
  kicklab::testing::TempFile negative("rules.toml", "[restarts]\ndrop_ball_time = -1\n");
  EXPECT_THROW(referee::load_referee_rules(negative.path()), referee::RulesError);
  kicklab::testing::TempFile wrong_type("rules.toml", "[fouls]\nuse_charging = 3\n");
  EXPECT_THROW(referee::load_referee_rules(wrong_type.path()), referee::RulesError);
  kicklab::testing::TempFile unknown_section("rules.toml", "[offside]\nuse = true\n");
  EXPECT_THROW(referee::load_referee_rules(unknown_section.path()), referee::RulesError);
}
