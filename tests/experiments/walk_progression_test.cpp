// Issue 9's walk progression, the parts without the simulator: the stage plan, the held layers' TOML (a
// string that round-trips through a parser, a [settings] table whose keys are replaced or added, multi-line
// values included), and the learned set's file (the learned values first, a replaced file's other keys kept).
#include <gtest/gtest.h>

#include <toml++/toml.h>

#include <string>

#include "experiments/task_run.hpp"
#include "experiments/walk_progression.hpp"
#include "opt/task_file.hpp"

namespace kicklab::experiments {
namespace {

TEST(WalkProgression, StagesFollowThePapersFigure2) {
  const std::vector<WalkStage>& stages = walk_stages();
  ASSERT_EQ(stages.size(), 3u);
  EXPECT_STREQ(stages[0].name, "goToTarget");
  EXPECT_STREQ(stages[0].set, "initial");
  EXPECT_EQ(stages[0].from, nullptr);
  EXPECT_STREQ(stages[1].name, "sprint");
  EXPECT_STREQ(stages[1].set, "sprint");
  EXPECT_STREQ(stages[1].from, "goToTarget");
  EXPECT_STREQ(stages[2].name, "positioning");
  EXPECT_STREQ(stages[2].set, "positioning");
  EXPECT_STREQ(stages[2].task_file, "drive_ball_to_goal.toml");
  // The shipped task files are the stages' tasks, each learning its set.
  EXPECT_NO_THROW(check_walk_progression_tasks(WalkProgressionOptions{}));
  WalkProgressionOptions bad;
  bad.types = {5};
  EXPECT_THROW(check_walk_progression_tasks(bad), opt::OptError);
}

TEST(WalkProgression, TomlStringRoundTrips) {
  const std::string text = "# a \"layer\"\nmax_step_size_x = 180.5\n\tback\\slash \x01 end";
  const toml::table t = toml::parse("v = " + toml_string(text));
  EXPECT_EQ(t["v"].value_or(std::string()), text);
}

TEST(WalkProgression, SettingsKeysAreReplacedOrAdded) {
  const std::string text =
      "task = \"go-to-target\"  # top\n"
      "[settings]\n"
      "robot_type = 0   # the type\n"
      "held_layers = { initial = \"\"\"a = 1\n"
      "b = 2\"\"\" }\n"
      "noise = true\n"
      "[[parameter]]\n"
      "name = \"robot_type\"\n";
  const std::string out = replace_in_table(text, "t.toml", "settings",
                                           {{"robot_type", "3"},
                                            {"held_layers", "{ sprint = " + toml_string("c = 3\n") + " }"},
                                            {"duration_s", "12.0"}});
  const toml::table t = toml::parse(out);
  EXPECT_EQ(t["settings"]["robot_type"].value_or(-1), 3);
  EXPECT_EQ(t["settings"]["held_layers"]["sprint"].value_or(std::string()), "c = 3\n");
  EXPECT_FALSE(t["settings"]["held_layers"]["initial"]);
  EXPECT_DOUBLE_EQ(t["settings"]["duration_s"].value_or(0.0), 12.0);
  EXPECT_TRUE(t["settings"]["noise"].value_or(false));
  // Outside the table nothing changes (the parameter named like a setting, the top-level comment).
  EXPECT_EQ(t["parameter"][0]["name"].value_or(std::string()), "robot_type");
  EXPECT_NE(out.find("task = \"go-to-target\"  # top"), std::string::npos) << out;
  EXPECT_THROW(replace_in_table(text, "t.toml", "optimizer_settings", {{"x", "1"}}), opt::OptError);
}

TEST(WalkProgression, LearnedSetFileKeepsTheKeysItDidNotLearn) {
  const std::string previous = "# type 3's own\nmax_step_size_x = 50.0\nfoot_separation = 146.0\nphase_length = 0.38\n";
  const std::string file =
      learned_set_file("# learned\n", "max_step_size_x = 120.5\nphase_length = 0.25\n", previous, "type3/initial.toml");
  const toml::table t = toml::parse(file);
  EXPECT_DOUBLE_EQ(t["max_step_size_x"].value_or(0.0), 120.5);
  EXPECT_DOUBLE_EQ(t["phase_length"].value_or(0.0), 0.25);
  EXPECT_DOUBLE_EQ(t["foot_separation"].value_or(0.0), 146.0);
  EXPECT_EQ(t.size(), 3u);
  EXPECT_EQ(file.rfind("# learned\n", 0), 0u);
  EXPECT_EQ(learned_set_file("# h\n", "a = 1.0\n", "", "x"), "# h\na = 1.0\n");
  try {
    learned_set_file("", "a = 1.0\n", "a = = 2\n", "type3/initial.toml");
    ADD_FAILURE() << "no error for a bad previous file";
  } catch (const opt::OptError& e) {
    EXPECT_NE(std::string(e.what()).find("type3/initial.toml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace kicklab::experiments
