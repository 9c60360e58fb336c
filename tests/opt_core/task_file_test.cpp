// parse_task_file / load_task_file (src/opt/task_file.cpp): a valid file, and errors that name the origin
// and line of the bad key.
#include "opt/task_file.hpp"

#include <gtest/gtest.h>

#include "temp_file.hpp"

namespace kicklab::opt {
namespace {

const char* kValid = R"(task = "arm-swing"
trials = 3
optimizer = "cmaes"
[settings]
robot_type = 2
[optimizer_settings.cmaes]
sigma0 = 0.3
[optimizer_settings.evolution]
alpha = 2.5
[[parameter]]
name = "shoulder_pitch_deg"
min = -120.0
max = 0.0
initial = -90.0
[[parameter]]
name = "elbow_deg"
min = 0
max = 90
initial = 45
)";

TEST(TaskFile, ParsesAValidFile) {
  const TaskFile f = parse_task_file(kValid, "tasks/arm.toml");
  EXPECT_EQ(f.path, "tasks/arm.toml");
  EXPECT_EQ(f.task, "arm-swing");
  EXPECT_EQ(f.trials, 3);
  EXPECT_EQ(f.optimizer, "cmaes");
  EXPECT_EQ(f.settings["robot_type"].value<int>(), 2);
  EXPECT_EQ(f.optimizer_settings["cmaes"]["sigma0"].value<double>(), 0.3);
  EXPECT_EQ(f.optimizer_settings["evolution"]["alpha"].value<double>(), 2.5);
  EXPECT_FALSE(f.optimizer_settings.contains("clop"));
  ASSERT_EQ(f.space.size(), 2u);
  EXPECT_EQ(f.space.names(), (std::vector<std::string>{"shoulder_pitch_deg", "elbow_deg"}));
  EXPECT_EQ(f.space[0].min, -120.0);
  EXPECT_EQ(f.space[1].initial, 45.0);
}

// The optimizers' and tasks' settings parsers name the line of a bad key: the tables keep their sources.
TEST(TaskFile, SettingsTablesKeepTheirLines) {
  const TaskFile f = parse_task_file(kValid, "tasks/arm.toml");
  EXPECT_EQ(f.settings["robot_type"].node()->source().begin.line, 5u);
  EXPECT_EQ(f.optimizer_settings["cmaes"]["sigma0"].node()->source().begin.line, 7u);
  EXPECT_EQ(f.optimizer_settings["evolution"]["alpha"].node()->source().begin.line, 9u);
}

// [subsets] name lists of parameters (a run searches one, the others held at their initial values).
TEST(TaskFile, SubsetsNameParametersOfTheSpace) {
  const std::string head = "task = \"t\"\ntrials = 1\noptimizer = \"clop\"\n";
  const std::string params =
      "[[parameter]]\nname = \"a\"\nmin = 0\nmax = 1\ninitial = 0\n"
      "[[parameter]]\nname = \"b\"\nmin = 0\nmax = 1\ninitial = 0\n";
  const TaskFile f = parse_task_file(head + "subset = \"B\"\n[subsets]\nA = [\"a\", \"b\"]\nB = [\"b\"]\n" + params, "t");
  ASSERT_EQ(f.subsets.size(), 2u);
  EXPECT_EQ(f.subsets.at("A"), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(f.subsets.at("B"), (std::vector<std::string>{"b"}));
  EXPECT_EQ(f.subset, "B");
  EXPECT_TRUE(parse_task_file(head + params, "t").subsets.empty());
  const auto message = [&](const std::string& text) {
    try {
      parse_task_file(text, "k.toml");
    } catch (const OptError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(head + "[subsets]\nA = [\"c\"]\n" + params), "k.toml:5: subsets.A: 'c' is not a [[parameter]]");
  EXPECT_EQ(message(head + "[subsets]\nA = [\"a\", \"a\"]\n" + params), "k.toml:5: subsets.A: 'a' twice");
  EXPECT_EQ(message(head + "[subsets]\nA = []\n" + params),
            "k.toml:5: subsets.A must be a non-empty list of parameter names");
  EXPECT_EQ(message(head + "subset = \"Z\"\n[subsets]\nA = [\"a\"]\n" + params),
            "k.toml:4: 'subset' must name one of the [subsets]");
}

TEST(TaskFile, SettingsTablesAreOptional) {
  const TaskFile f = parse_task_file(
      "task = \"t\"\ntrials = 1\noptimizer = \"clop\"\n[[parameter]]\nname = \"a\"\nmin = 0\nmax = 1\ninitial = 0\n", "t");
  EXPECT_TRUE(f.settings.empty());
  EXPECT_TRUE(f.optimizer_settings.empty());
}

void expect_error(const std::string& text, const std::string& needle) {
  try {
    parse_task_file(text, "tasks/arm.toml");
    ADD_FAILURE() << "no error, expected: " << needle;
  } catch (const OptError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(TaskFile, ErrorsNameTheOriginLineAndKey) {
  expect_error(replaced(kValid, "optimizer = \"cmaes\"\n", "optimizer = \"cmaes\"\nbudget = 10\n"),
               "tasks/arm.toml:4: unknown key 'budget'");
  expect_error(replaced(kValid, "trials = 3\n", ""), "tasks/arm.toml: missing key 'trials'");
  expect_error(replaced(kValid, "trials = 3", "trials = 0"), "tasks/arm.toml:2: 'trials' must be a whole number");
  expect_error(replaced(kValid, "trials = 3", "trials = 2.5"), "tasks/arm.toml:2: 'trials' must be a whole number");
  expect_error(replaced(kValid, "task = \"arm-swing\"", "task = \"\""), "tasks/arm.toml:1: 'task' must be a non-empty");
  expect_error(replaced(kValid, "task = \"arm-swing\"\n", ""), "tasks/arm.toml: missing key 'task'");
  expect_error(replaced(kValid, "optimizer = \"cmaes\"", "optimizer = 3"), "tasks/arm.toml:3: 'optimizer' must be");
  expect_error(replaced(kValid, "[settings]\nrobot_type = 2\n", "settings = 2\n"), "tasks/arm.toml:4: 'settings' must be a table");
  expect_error(replaced(kValid, "[optimizer_settings.cmaes]\nsigma0 = 0.3\n", "[optimizer_settings]\ncmaes = 0.3\n"),
               "tasks/arm.toml:7: optimizer_settings.cmaes must be a table");
  // A [[parameter]] error names the line of its table's header.
  expect_error(replaced(kValid, "name = \"elbow_deg\"\n", "name = \"elbow_deg\"\nstep = 1\n"),
               "tasks/arm.toml:15: [[parameter]] #2: unknown key 'step'");
  expect_error(replaced(kValid, "trials = 3", "trials = = 3"), "tasks/arm.toml:2: ");
}

TEST(TaskFile, LoadNamesTheFile) {
  const kicklab::testing::TempFile file("arm.toml", kValid);
  const TaskFile f = load_task_file(file.path());
  EXPECT_EQ(f.path, file.path());
  EXPECT_EQ(f.task, "arm-swing");
  const kicklab::testing::TempFile bad("bad.toml", replaced(kValid, "trials = 3\n", "trials = 3\ntrails = 4\n"));
  try {
    load_task_file(bad.path());
    ADD_FAILURE() << "no error";
  } catch (const OptError& e) {
    EXPECT_NE(std::string(e.what()).find(bad.path().string() + ":3: unknown key 'trails'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_task_file(kicklab::testing::unique_temp_path("absent.toml")), OptError);
}

}  // namespace
}  // namespace kicklab::opt
